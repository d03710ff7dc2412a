// raysuite-video-client: shows a RaySuite video stream from one or many tile
// servers in a window, or runs headless writing frames, the raw bitstream and
// statistics. Mouse and keys go back to the servers (the view's camera moves).
#include "ClientSession.h"
#include "FrameAgreement.h"
#include "PngFile.h"
#include "StreamToken.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#ifdef RAYSUITE_VIDEO_CLIENT_WINDOW
#include "VideoWindow.h"
#include <QApplication>
#endif

using namespace raysuite::video;

namespace
{

struct Arguments
{
  std::vector<Endpoint> Servers;
  std::string Token;
  bool Headless = false;
  long Frames = -1;
  double Seconds = -1;
  std::string Output;
  long SaveEvery = 0; // 0: the last frame only
  std::string Bitstream;
  std::string Stats;
  bool Reconnect = false;
  double DragX = 0, DragY = 0;
  long DragAfter = 10;
  bool Mpi = false;
  std::uint64_t MaximumViewPixels = 8192ull * 8192;
};

void Usage()
{
  std::cerr
    << "usage: raysuite-video-client --connect HOST:PORT [--connect HOST:PORT ...] [options]\n"
       "  --connect HOST:PORT  a tile server (several: one per tile of the view)\n"
       "  --connection-file F  the servers and their token, as stream_view(connection_file=F) "
       "wrote them\n"
       "  --token TOKEN        the servers' token (RAYSUITE_VIDEO_TOKEN also works)\n"
       "  --headless           no window: write frames and statistics\n"
       "  --frames N           stop after N frames; --seconds S: after S seconds\n"
       "  --output DIR         PNG frames (the last, or every K-th with --save-every K)\n"
       "  --bitstream FILE     the raw H.264/HEVC stream (one file per tile), for ffprobe/ffplay\n"
       "  --stats FILE         JSON: frames/s, latency per stage (medians), counters\n"
       "  --reconnect          keep reconnecting when a server leaves or restarts\n"
       "  --max-view-pixels N  refuse servers announcing larger views (default 8192x8192)\n"
       "  --drag DX,DY         headless: drag the left button by DX,DY (view fractions)\n"
       "  --drag-after N       ... after N frames (default 10)\n"
       "  --mpi                under mpiexec: rank r shows the tiles of servers r, r+n, ... and "
       "all\n"
       "                       ranks show the same frame (a tiled display); headless\n";
}

Arguments Parse(int argc, char** argv)
{
  Arguments a;
  if (const char* token = std::getenv("RAYSUITE_VIDEO_TOKEN"))
  {
    a.Token = token;
  }
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        throw std::invalid_argument(arg + " needs a value");
      }
      return argv[++i];
    };
    if (arg == "--connect")
    {
      a.Servers.push_back(ParseEndpoint(value()));
    }
    else if (arg == "--connection-file")
    {
      const ConnectionInfo info = ReadConnectionFile(value());
      for (const std::string& server : info.Servers)
      {
        a.Servers.push_back(ParseEndpoint(server));
      }
      a.Token = info.Token;
    }
    else if (arg == "--token")
    {
      a.Token = value();
    }
    else if (arg == "--headless")
    {
      a.Headless = true;
    }
    else if (arg == "--frames")
    {
      a.Frames = std::stol(value());
    }
    else if (arg == "--seconds")
    {
      a.Seconds = std::stod(value());
    }
    else if (arg == "--output")
    {
      a.Output = value();
    }
    else if (arg == "--save-every")
    {
      a.SaveEvery = std::stol(value());
    }
    else if (arg == "--bitstream")
    {
      a.Bitstream = value();
    }
    else if (arg == "--stats")
    {
      a.Stats = value();
    }
    else if (arg == "--reconnect")
    {
      a.Reconnect = true;
    }
    else if (arg == "--max-view-pixels")
    {
      a.MaximumViewPixels = std::stoull(value());
    }
    else if (arg == "--drag")
    {
      const std::string v = value();
      if (std::sscanf(v.c_str(), "%lf,%lf", &a.DragX, &a.DragY) != 2)
      {
        throw std::invalid_argument("--drag wants DX,DY");
      }
    }
    else if (arg == "--drag-after")
    {
      a.DragAfter = std::stol(value());
    }
    else if (arg == "--mpi")
    {
      a.Mpi = true;
      a.Headless = true;
    }
    else if (arg == "--help" || arg == "-h")
    {
      Usage();
      std::exit(0);
    }
    else
    {
      throw std::invalid_argument("unknown option " + arg);
    }
  }
  if (a.Servers.empty())
  {
    throw std::invalid_argument("no --connect HOST:PORT given");
  }
  return a;
}

std::string Json(double value)
{
  if (std::isnan(value) || std::isinf(value))
  {
    return "null";
  }
  std::ostringstream s;
  s << value;
  return s.str();
}

void WriteStats(const std::string& path, const ClientSession& session, long frames, double seconds,
  std::uint64_t lastFrame)
{
  const ClientCounters c = session.Totals();
  std::ostringstream s;
  s << "{\n  \"frames\": " << frames << ",\n  \"seconds\": " << Json(seconds)
    << ",\n  \"frames_per_second\": " << Json(seconds > 0 ? frames / seconds : 0)
    << ",\n  \"last_frame_number\": " << lastFrame
    << ",\n  \"frame_grab_to_displayable_ms\": {\"median\": "
    << Json(session.GetFrameLatency().Median("frame.grab_to_displayable")) << ", \"p95\": "
    << Json(session.GetFrameLatency().Percentile("frame.grab_to_displayable", 0.95)) << "}"
    << ",\n  \"stage_median_ms\": {";
  bool first = true;
  for (const std::string& stage : session.Stages())
  {
    s << (first ? "" : ", ") << "\"" << stage << "\": " << Json(session.StageMedian(stage));
    first = false;
  }
  s << "},\n  \"tiles_received\": " << c.TilesReceived
    << ",\n  \"tiles_decoded\": " << c.TilesDecoded
    << ",\n  \"tiles_unchanged\": " << c.TilesUnchanged
    << ",\n  \"tiles_dropped\": " << c.TilesDropped
    << ",\n  \"bytes_received\": " << c.BytesReceived
    << ",\n  \"decode_errors\": " << c.DecodeErrors << ",\n  \"frames_assembled\": "
    << (session.GetAssembler() ? session.GetAssembler()->FramesAssembled() : 0)
    << ",\n  \"tiles_dropped_outdated\": "
    << (session.GetAssembler() ? session.GetAssembler()->TilesDropped() : 0)
    << ",\n  \"reconnections\": " << session.GetReconnections() << "\n}\n";
  std::ofstream(path) << s.str();
}

void Drag(ClientSession& session, double dx, double dy)
{
  InputEventMessage e;
  e.Buttons = 1;
  e.X = 0.5f;
  e.Y = 0.5f;
  e.Kind = InputKind::MousePress;
  session.SendInput(e);
  for (int step = 1; step <= 10; ++step)
  {
    e.Kind = InputKind::MouseMove;
    e.X = static_cast<float>(0.5 + dx * step / 10);
    e.Y = static_cast<float>(0.5 + dy * step / 10);
    session.SendInput(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  e.Kind = InputKind::MouseRelease;
  e.Buttons = 0;
  session.SendInput(e);
}

// Several processes, one display: each shows its tiles of the frame all agree on.
int RunTiledDisplay(const Arguments& a, ClientSession& session, int rank)
{
  FrameAgreement agreement(MPI_COMM_WORLD);
  std::vector<std::uint8_t> rgba;
  int width = 0, height = 0;
  long frames = 0;
  std::vector<std::uint64_t> shown;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&]
  { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (;;)
  {
    const bool done =
      (a.Frames >= 0 && frames >= a.Frames) || (a.Seconds >= 0 && elapsed() >= a.Seconds);
    if (agreement.AnyWants(done))
    {
      break;
    }
    session.Poll(std::chrono::milliseconds(5));
    auto frame = agreement.Agree(
      session.NewestComplete(), [&](std::uint64_t f) { return session.IsComplete(f); });
    if (frame && session.Take(*frame, rgba, width, height))
    {
      ++frames;
      shown.push_back(*frame);
    }
  }
  if (!a.Output.empty() && !rgba.empty())
  {
    WritePng(
      a.Output + "/last_frame.rank" + std::to_string(rank) + ".png", rgba.data(), width, height);
  }
  if (!a.Stats.empty())
  {
    const std::string path = a.Stats + ".rank" + std::to_string(rank);
    WriteStats(path, session, frames, elapsed(), shown.empty() ? 0 : shown.back());
    std::ofstream(path + ".frames") << [&]
    {
      std::ostringstream s;
      for (std::uint64_t f : shown)
      {
        s << f << "\n";
      }
      return s.str();
    }();
  }
  std::cout << "rank " << rank << ": " << frames << " frames\n";
  return frames > 0 ? 0 : 1;
}

int RunHeadless(const Arguments& a, ClientSession& session)
{
  std::vector<std::uint8_t> rgba;
  int width = 0, height = 0;
  std::uint64_t number = 0, last = 0;
  long frames = 0;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&]
  { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  bool dragged = a.DragX == 0 && a.DragY == 0;
  while ((a.Frames < 0 || frames < a.Frames) && (a.Seconds < 0 || elapsed() < a.Seconds))
  {
    if (!session.NextFrame(rgba, width, height, number, std::chrono::milliseconds(200)))
    {
      if (!a.Reconnect && session.Connected() == 0)
      {
        break;
      }
      continue;
    }
    ++frames;
    last = number;
    if (!a.Output.empty() && a.SaveEvery > 0 && frames % a.SaveEvery == 0)
    {
      WritePng(a.Output + "/frame_" + std::to_string(number) + ".png", rgba.data(), width, height);
    }
    if (!dragged && frames >= a.DragAfter)
    {
      Drag(session, a.DragX, a.DragY);
      dragged = true;
    }
  }
  const double seconds = elapsed();
  if (!a.Output.empty() && !rgba.empty())
  {
    WritePng(a.Output + "/last_frame.png", rgba.data(), width, height);
  }
  if (!a.Stats.empty())
  {
    WriteStats(a.Stats, session, frames, seconds, last);
  }
  std::cout << "frames " << frames << " in " << seconds << " s, grab to displayable median "
            << session.GetFrameLatency().Median("frame.grab_to_displayable") << " ms\n";
  return frames > 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    Arguments a = Parse(argc, argv);
    int rank = 0, size = 1;
    if (a.Mpi)
    {
      MPI_Init(&argc, &argv);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
    std::vector<int> localTiles;
    if (a.Mpi)
    {
      std::vector<Endpoint> mine;
      for (std::size_t i = 0; i < a.Servers.size(); ++i)
      {
        if (static_cast<int>(i % static_cast<std::size_t>(size)) == rank)
        {
          mine.push_back(a.Servers[i]);
          localTiles.push_back(static_cast<int>(i));
        }
      }
      a.Servers = mine;
    }
    StreamClientOptions options;
    options.Token = a.Token;
    options.MaximumViewPixels = a.MaximumViewPixels;
    options.Log = [](const std::string& line)
    { std::cerr << "raysuite-video-client: " << line << "\n"; };
    ClientSession session(a.Servers, options, a.Reconnect);
    session.SetLocalTiles(localTiles);
    if (!a.Bitstream.empty())
    {
      session.WriteBitstreams(a.Bitstream);
    }
    if (a.Mpi)
    {
      const int code = RunTiledDisplay(a, session, rank);
      MPI_Finalize();
      return code;
    }
    if (a.Headless)
    {
      return RunHeadless(a, session);
    }
#ifdef RAYSUITE_VIDEO_CLIENT_WINDOW
    QApplication app(argc, argv);
    VideoWindow window(session);
    window.show();
    return app.exec();
#else
    std::cerr << "raysuite-video-client: built without Qt, use --headless\n";
    return 2;
#endif
  }
  catch (const std::exception& e)
  {
    std::cerr << "raysuite-video-client: " << e.what() << "\n";
    Usage();
    return 2;
  }
}
