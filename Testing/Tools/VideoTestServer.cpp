// A stand-alone video stream server for the browser client's tests (and for
// trying the page by hand): renders a shaded, textured globe whose rotation is
// an angle that left-button drags change, and streams it with TileStreamServer.
//
// stdout, one JSON object a line: {"port":P,"token":T,"url":U} first (U is
// the page with ?token=T), then once a second (and on "status")
// {"port":P,"frame":N,"angle":deg,"clients":k,"inputs":n}.
// Clients must present a token: --token T, else a random one (128 bits);
// --no-token opts out, on a loopback --address only.
// stdin commands, one a line:
//   dump N PATH   writes frame N's source picture as binary PPM (one of the
//                 last 64 frames) and answers {"dumped":N,"path":PATH}
//                 or {"dump_error":"...","frame":N}
//   size W H      renders at W x H from the next frame on (the view's resize);
//                 answers {"size":[W,H]}
//   status        prints the status line now
//   quit          stops
#include "StreamToken.h"
#include "TileStreamServer.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace raysuite::video;

namespace
{

constexpr double Pi = 3.14159265358979323846;
constexpr std::size_t KeptFrames = 64;

std::atomic<bool> Stop{ false };
std::mutex OutputMutex;

void OnSignal(int)
{
  Stop = true;
}

void PrintLine(const std::string& line)
{
  std::lock_guard<std::mutex> lock(OutputMutex);
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout); // the test reads it through a pipe, line by line
}

std::string JsonString(const std::string& text)
{
  std::string out = "\"";
  for (char c : text)
  {
    if (c == '"' || c == '\\')
    {
      out += '\\';
      out += c;
    }
    else if (static_cast<unsigned char>(c) < 0x20)
    {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out += escaped;
    }
    else
    {
      out += c;
    }
  }
  return out + "\"";
}

struct Options
{
  std::string Address = "127.0.0.1";
  int Port = 0;
  std::string WebRoot;
  std::string Token; // empty: drawn at start, unless NoToken
  bool NoToken = false;
  std::string ConnectionFile;
  double Seconds = 0; // 0: until "quit" or a signal
  std::string Codec = "h264";
  std::string Encoder;
  int Width = 640, Height = 360, Fps = 30;
  std::int64_t BitRate = 8'000'000;
  bool Animate = true; // false: the picture changes only when dragged
};

bool SizeAllowed(int width, int height)
{
  return width >= 16 && height >= 16 && width <= 4096 && height <= 4096;
}

[[noreturn]] void Usage(const char* program, const std::string& problem)
{
  std::fprintf(stderr,
    "%s\nusage: %s [--port P] [--address A] [--web-root DIR] [--token T | --no-token] [--seconds "
    "S]\n"
    "       [--connection-file F]\n"
    "       [--codec h264|hevc] [--encoder NAME] [--width W] [--height H] [--fps F] [--bitrate "
    "BPS]\n"
    "       [--animate 0|1]\n",
    problem.c_str(), program);
  std::exit(2);
}

Options Parse(int argc, char** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string name = argv[i];
    if (name == "--no-token")
    {
      o.NoToken = true;
      continue;
    }
    if (i + 1 >= argc)
    {
      Usage(argv[0], "missing value after " + name);
    }
    const std::string value = argv[++i];
    try
    {
      if (name == "--port")
      {
        o.Port = std::stoi(value);
      }
      else if (name == "--address")
      {
        o.Address = value;
      }
      else if (name == "--web-root")
      {
        o.WebRoot = value;
      }
      else if (name == "--token")
      {
        o.Token = value;
      }
      else if (name == "--connection-file")
      {
        o.ConnectionFile = value;
      }
      else if (name == "--seconds")
      {
        o.Seconds = std::stod(value);
      }
      else if (name == "--codec")
      {
        o.Codec = value;
      }
      else if (name == "--encoder")
      {
        o.Encoder = value;
      }
      else if (name == "--width")
      {
        o.Width = std::stoi(value);
      }
      else if (name == "--height")
      {
        o.Height = std::stoi(value);
      }
      else if (name == "--fps")
      {
        o.Fps = std::stoi(value);
      }
      else if (name == "--bitrate")
      {
        o.BitRate = std::stoll(value);
      }
      else if (name == "--animate")
      {
        o.Animate = std::stoi(value) != 0;
      }
      else
      {
        Usage(argv[0], "unknown option " + name);
      }
    }
    catch (const std::logic_error&)
    {
      Usage(argv[0], "bad value for " + name + ": " + value);
    }
  }
  if (!SizeAllowed(o.Width, o.Height) || o.Fps < 1 || o.Fps > 240)
  {
    Usage(argv[0], "size or frame rate out of range");
  }
  if (o.NoToken && !o.Token.empty())
  {
    Usage(argv[0], "--no-token and --token contradict each other");
  }
  if (o.NoToken && !IsLoopbackAddress(o.Address))
  {
    Usage(argv[0], "--no-token is allowed on a loopback --address only, not " + o.Address);
  }
  return o;
}

double Smooth(double edge, double x)
{
  return std::clamp(0.5 + x / edge, 0.0, 1.0);
}

// A lit globe with a checker texture turned by `angle` degrees about the
// vertical axis, over a gradient. Unless `animate` is false, its 16-bit frame
// code (bottom left) and an orbiting dot make every frame differ, so the
// encoder never idles and a picture's frame can be told by eye (and by tests).
void Render(std::vector<std::uint8_t>& rgba, int width, int height, double angle,
  std::uint64_t frame, bool animate)
{
  const double cx = width * 0.5, cy = height * 0.5;
  const double radius = 0.4 * std::min(width, height);
  const double turn = angle * Pi / 180.0;
  const double light[3] = { -0.45, 0.55, 0.70 };
  const double dotAngle = static_cast<double>(frame % 120) / 120.0 * 2 * Pi;
  const double dotX = cx + 1.3 * radius * std::cos(dotAngle),
               dotY = cy + 1.1 * radius * std::sin(dotAngle);
  for (int j = 0; j < height; ++j)
  {
    const double v = static_cast<double>(j) / height;
    for (int i = 0; i < width; ++i)
    {
      std::uint8_t* p = &rgba[(static_cast<std::size_t>(j) * width + i) * 4];
      double r = 30 + 50 * v, g = 40 + 60 * v, b = 90 + 70 * (1 - v);
      // A faint grid: texture the SSIM can see outside the globe too.
      if (i % 40 == 0 || j % 40 == 0)
      {
        r += 25, g += 25, b += 25;
      }
      const double dx = (i + 0.5 - cx) / radius, dy = (j + 0.5 - cy) / radius;
      const double d2 = dx * dx + dy * dy;
      if (d2 < 1.0)
      {
        const double nx = dx, ny = -dy, nz = std::sqrt(1.0 - d2);
        const double lon = std::atan2(nx, nz) + turn;
        const double lat = std::asin(ny);
        // Anti-aliased checker: 12 x 6 cells.
        const double su = std::sin(lon * 6), sv = std::sin(lat * 6);
        const double check = Smooth(0.1, su * sv);
        const double base[3] = { 200 * check + 40 * (1 - check), 120 * check + 150 * (1 - check),
          60 * check + 200 * (1 - check) };
        const double diffuse = std::max(0.0, nx * light[0] + ny * light[1] + nz * light[2]);
        const double shade = 0.25 + 0.75 * diffuse;
        const double specular = 90 * std::pow(std::max(0.0, nz * 0.9 + diffuse * 0.1), 40);
        const double edge = Smooth(0.02, 1.0 - std::sqrt(d2)); // soft silhouette
        r = (1 - edge) * r + edge * (base[0] * shade + specular);
        g = (1 - edge) * g + edge * (base[1] * shade + specular);
        b = (1 - edge) * b + edge * (base[2] * shade + specular);
      }
      const double ddx = i + 0.5 - dotX, ddy = j + 0.5 - dotY;
      if (animate && ddx * ddx + ddy * ddy < 100)
      {
        r = 250, g = 240, b = 80;
      }
      p[0] = static_cast<std::uint8_t>(std::clamp(r, 0.0, 255.0));
      p[1] = static_cast<std::uint8_t>(std::clamp(g, 0.0, 255.0));
      p[2] = static_cast<std::uint8_t>(std::clamp(b, 0.0, 255.0));
      p[3] = 255;
    }
  }
  // Frame code: 16 cells of 12x12 pixels, bit 0 first, white = 1.
  const int cell = 12, left = 8, top = height - cell - 8;
  for (int bit = 0; animate && bit < 16 && left + (bit + 1) * cell <= width && top >= 0; ++bit)
  {
    const std::uint8_t value = (frame >> bit) & 1 ? 235 : 20;
    for (int j = top; j < top + cell; ++j)
    {
      for (int i = left + bit * cell; i < left + (bit + 1) * cell; ++i)
      {
        std::uint8_t* p = &rgba[(static_cast<std::size_t>(j) * width + i) * 4];
        p[0] = p[1] = p[2] = value;
      }
    }
  }
}

struct KeptFrame
{
  std::uint64_t Number = 0;
  int Width = 0, Height = 0;
  std::vector<std::uint8_t> Rgba;
};

class FrameStore
{
public:
  void Keep(std::uint64_t number, int width, int height, const std::vector<std::uint8_t>& rgba)
  {
    std::lock_guard<std::mutex> lock(Mutex);
    if (Frames.size() == KeptFrames)
    {
      KeptFrame oldest = std::move(Frames.front()); // reuse its buffer
      Frames.pop_front();
      oldest.Rgba = rgba;
      Frames.push_back(std::move(oldest));
    }
    else
    {
      Frames.push_back({ 0, 0, 0, rgba });
    }
    Frames.back().Number = number;
    Frames.back().Width = width;
    Frames.back().Height = height;
  }
  bool Find(std::uint64_t number, KeptFrame& out) const
  {
    std::lock_guard<std::mutex> lock(Mutex);
    for (const auto& f : Frames)
    {
      if (f.Number == number)
      {
        out = f;
        return true;
      }
    }
    return false;
  }

private:
  mutable std::mutex Mutex;
  std::deque<KeptFrame> Frames;
};

struct State
{
  std::atomic<std::uint32_t> Size{ 0 }; // width << 16 | height, as "size" asks; the loop follows
  std::atomic<std::uint64_t> Frame{ 0 };
  std::atomic<double> Angle{ 0 };
  std::atomic<int> Clients{ 0 };
  std::atomic<std::uint64_t> Inputs{ 0 };
};

std::string StatusLine(int port, const State& s)
{
  std::ostringstream out;
  out.precision(10);
  out << "{\"port\":" << port << ",\"frame\":" << s.Frame.load() << ",\"angle\":" << s.Angle.load()
      << ",\"clients\":" << s.Clients.load() << ",\"inputs\":" << s.Inputs.load() << "}";
  return out.str();
}

void Dump(const FrameStore& store, std::uint64_t number, const std::string& path)
{
  KeptFrame kept;
  if (!store.Find(number, kept))
  {
    PrintLine("{\"dump_error\":\"frame not kept (only the last 64 are)\",\"frame\":" +
      std::to_string(number) + "}");
    return;
  }
  std::ofstream file(path, std::ios::binary);
  file << "P6\n" << kept.Width << " " << kept.Height << "\n255\n";
  std::vector<char> rgb(static_cast<std::size_t>(kept.Width) * kept.Height * 3);
  for (std::size_t k = 0, n = rgb.size() / 3; k < n; ++k)
  {
    std::memcpy(&rgb[k * 3], &kept.Rgba[k * 4], 3);
  }
  file.write(rgb.data(), static_cast<std::streamsize>(rgb.size()));
  file.close();
  if (!file)
  {
    PrintLine("{\"dump_error\":" + JsonString("cannot write " + path) +
      ",\"frame\":" + std::to_string(number) + "}");
    return;
  }
  PrintLine("{\"dumped\":" + std::to_string(number) + ",\"path\":" + JsonString(path) + "}");
}

// Polls stdin so the thread can be joined; EOF just ends the commands.
void CommandLoop(const FrameStore& store, State& state, int port)
{
  std::string pending;
  char buffer[4096];
  while (!Stop)
  {
    pollfd fd{ STDIN_FILENO, POLLIN, 0 };
    if (poll(&fd, 1, 100) <= 0)
    {
      continue;
    }
    const ssize_t got = read(STDIN_FILENO, buffer, sizeof(buffer));
    if (got <= 0)
    {
      return;
    }
    pending.append(buffer, static_cast<std::size_t>(got));
    std::size_t end;
    while ((end = pending.find('\n')) != std::string::npos)
    {
      std::istringstream line(pending.substr(0, end));
      pending.erase(0, end + 1);
      std::string command;
      line >> command;
      if (command == "dump")
      {
        std::uint64_t number = 0;
        std::string path;
        if (line >> number >> path)
        {
          Dump(store, number, path);
        }
        else
        {
          PrintLine("{\"dump_error\":\"usage: dump N PATH\"}");
        }
      }
      else if (command == "size")
      {
        int width = 0, height = 0;
        if (line >> width >> height && SizeAllowed(width, height))
        {
          state.Size = static_cast<std::uint32_t>(width) << 16 | static_cast<std::uint32_t>(height);
          PrintLine("{\"size\":[" + std::to_string(width) + "," + std::to_string(height) + "]}");
        }
        else
        {
          PrintLine("{\"error\":\"usage: size W H (16..4096)\"}");
        }
      }
      else if (command == "status")
      {
        PrintLine(StatusLine(port, state));
      }
      else if (command == "quit")
      {
        Stop = true;
      }
      else if (!command.empty())
      {
        PrintLine("{\"error\":" + JsonString("unknown command " + command) + "}");
      }
    }
  }
}

} // namespace

int main(int argc, char** argv)
{
  const Options o = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);

  StreamServerOptions server;
  server.Address = o.Address;
  server.Port = o.Port;
  server.WebRoot = o.WebRoot;
  server.Encoder.FrameRate = o.Fps;
  server.Encoder.BitRate = o.BitRate;
  server.Encoder.Encoder = o.Encoder;
  server.Log = [](const std::string& line)
  { std::fprintf(stderr, "video test server: %s\n", line.c_str()); };
  std::unique_ptr<TileStreamServer> stream;
  ConnectionInfo info;
  try
  {
    server.Token = o.NoToken ? std::string() : o.Token.empty() ? GenerateToken() : o.Token;
    server.Encoder.Codec = ParseCodec(o.Codec);
    stream = std::make_unique<TileStreamServer>(server);
    info.Servers = { o.Address + ":" + std::to_string(stream->GetPort()) };
    info.Token = server.Token;
    info.Url = StreamUrl(o.Address, stream->GetPort(), server.Token);
    if (!o.ConnectionFile.empty())
    {
      WriteConnectionFile(o.ConnectionFile, info);
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "video test server: %s\n", e.what());
    return 1;
  }
  const int port = stream->GetPort();
  PrintLine("{\"port\":" + std::to_string(port) + ",\"token\":" + JsonString(info.Token) +
    ",\"url\":" + JsonString(info.Url) + "}");

  State state;
  state.Size = static_cast<std::uint32_t>(o.Width) << 16 | static_cast<std::uint32_t>(o.Height);
  FrameStore store;
  std::thread commands(CommandLoop, std::cref(store), std::ref(state), port);

  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  const auto period = std::chrono::nanoseconds(1'000'000'000LL / o.Fps);
  const auto start = std::chrono::steady_clock::now();
  auto due = start;
  auto nextStatus = start;
  bool dragging = false;
  float lastX = 0;
  double angle = 0;
  for (std::uint64_t frame = 1; !Stop; ++frame)
  {
    const auto now = std::chrono::steady_clock::now();
    if (o.Seconds > 0 && now - start >= std::chrono::duration<double>(o.Seconds))
    {
      break;
    }
    for (const InputEventMessage& e : stream->TakeInputEvents())
    {
      ++state.Inputs;
      if (e.Kind == InputKind::MousePress && (e.Buttons & 1))
      {
        dragging = true;
        lastX = e.X;
      }
      else if (e.Kind == InputKind::MouseRelease && !(e.Buttons & 1))
      {
        dragging = false;
      }
      else if (e.Kind == InputKind::MouseMove && dragging && (e.Buttons & 1))
      {
        angle += (e.X - lastX) * 360.0;
        lastX = e.X;
      }
    }
    state.Angle = angle;
    const std::uint32_t size = state.Size;
    if (static_cast<int>(size >> 16) != width || static_cast<int>(size & 0xffff) != height)
    {
      width = static_cast<int>(size >> 16);
      height = static_cast<int>(size & 0xffff);
      rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
    }
    Render(rgba, width, height, angle, frame, o.Animate);
    store.Keep(frame, width, height, rgba);
    stream->PushFrame(rgba.data(), width, height, width * 4, frame);
    state.Frame = frame;
    state.Clients = stream->Counters().Clients;
    if (now >= nextStatus)
    {
      PrintLine(StatusLine(port, state));
      nextStatus += std::chrono::seconds(1);
    }
    due += period;
    // Behind by more than a frame (a slow machine): skip ahead, do not race.
    if (std::chrono::steady_clock::now() > due + period)
    {
      due = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_until(due);
  }
  Stop = true;
  commands.join();
  stream.reset();
  PrintLine(StatusLine(port, state));
  return 0;
}
