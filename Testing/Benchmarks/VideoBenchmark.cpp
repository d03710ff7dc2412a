// raysuite_video_benchmark: what video delivery costs and buys, on frames
// rendered by ParaView (video_frames_and_peers.py writes them).
//
//   codecs   FRAMES W H COUNT OUT.json  codec x preset x bit rate sweep: SSIM, PSNR,
//                                       bytes per frame, convert/encode/decode ms
//   pipeline FRAMES W H COUNT OUT.json  server + client over loopback: latency per
//                                       stage (one frame at a time), throughput,
//                                       and the bare libavcodec loop on the same frames
//   convert  FRAMES W H COUNT OUT.json  RGBA <-> I420: libyuv (PixelConverter) against
//                                       libswscale (bilinear, 1 and 2 slice threads)
//   tiles    FRAMES W H COUNT OUT.json  4 server processes, one tile each, one client
//   serve    FRAMES W H COUNT PORT TILE TILES START_NS SECONDS RATE  (a tile server, for "tiles")
#include "ClientSession.h"
#include "ImageQuality.h"
#include "PixelConverter.h"
#include "TileStreamClient.h"
#include "TileStreamServer.h"
#include "VideoDecoder.h"
#include "VideoEncoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

extern "C"
{
#include <libavutil/pixfmt.h>
}

using namespace raysuite::video;
using Clock = std::chrono::steady_clock;

namespace
{

std::vector<std::vector<std::uint8_t>> ReadFrames(const std::string& path, int w, int h, int count)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error("cannot read " + path);
  }
  std::vector<std::vector<std::uint8_t>> frames;
  const std::size_t size = static_cast<std::size_t>(w) * h * 4;
  for (int i = 0; i < count; ++i)
  {
    std::vector<std::uint8_t> f(size);
    if (!in.read(reinterpret_cast<char*>(f.data()), static_cast<std::streamsize>(size)))
    {
      break;
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty())
  {
    throw std::runtime_error(
      path + " holds no " + std::to_string(w) + "x" + std::to_string(h) + " frame");
  }
  return frames;
}

double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct LoopResult
{
  double Convert = 0, Encode = 0, Decode = 0, ToRgba = 0, Bytes = 0, Ssim = 0, Psnr = 0, Total = 0;
  std::string Encoder;
};

// The bare libavcodec loop: convert, encode, decode, convert back, one thread.
LoopResult BareLoop(const std::vector<std::vector<std::uint8_t>>& frames, int w, int h, Codec codec,
  const std::string& preset, std::int64_t bitRate, bool quality)
{
  EncoderSettings s;
  s.Codec = codec;
  s.Width = w;
  s.Height = h;
  s.BitRate = bitRate;
  s.Preset = preset;
  VideoEncoder encoder(s);
  VideoDecoder decoder(codec, codec == Codec::HEVC ? "hevc" : "h264");
  PixelConverter toYuv(w, h, AV_PIX_FMT_RGBA, encoder.InputPixelFormat());
  std::vector<double> convert, encode, decode, toRgba, bytes, ssim, psnr, total;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    const auto t0 = Clock::now();
    VideoFrame yuv =
      toYuv.Convert(*WrapRgba(const_cast<std::uint8_t*>(frames[i].data()), w, h, w * 4));
    const auto t1 = Clock::now();
    EncodedFrame packet = encoder.Encode(*yuv);
    const auto t2 = Clock::now();
    VideoFrame picture = decoder.Decode(packet.Data.data(), packet.Data.size());
    const auto t3 = Clock::now();
    decoder.ToRgba(*picture, out.data(), w * 4);
    const auto t4 = Clock::now();
    if (i == 0)
    {
      continue; // the IDR and the encoder's warm-up
    }
    convert.push_back(Ms(t0, t1));
    encode.push_back(Ms(t1, t2));
    decode.push_back(Ms(t2, t3));
    toRgba.push_back(Ms(t3, t4));
    total.push_back(Ms(t0, t4));
    bytes.push_back(static_cast<double>(packet.Data.size()));
    if (quality && i % 3 == 1)
    {
      ssim.push_back(Ssim(frames[i].data(), out.data(), w, h, w * 4));
      psnr.push_back(Psnr(frames[i].data(), out.data(), w, h, w * 4));
    }
  }
  LoopResult r;
  r.Convert = Median(convert);
  r.Encode = Median(encode);
  r.Decode = Median(decode);
  r.ToRgba = Median(toRgba);
  r.Total = Median(total);
  r.Bytes = Median(bytes);
  r.Ssim = Median(ssim);
  r.Psnr = Median(psnr);
  r.Encoder = encoder.EncoderName();
  return r;
}

std::string Json(double v)
{
  if (std::isnan(v) || std::isinf(v))
  {
    return "null";
  }
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

int Codecs(
  const std::vector<std::vector<std::uint8_t>>& frames, int w, int h, const std::string& out)
{
  std::ofstream json(out);
  json << "{\"width\": " << w << ", \"height\": " << h << ", \"frames\": " << frames.size()
       << ", \"runs\": [\n";
  bool first = true;
  for (Codec codec : { Codec::H264, Codec::HEVC })
  {
    for (const char* preset : { "ultrafast", "veryfast" })
    {
      for (int mbps : { 1, 2, 4, 8, 16, 32, 64 })
      {
        LoopResult r = BareLoop(frames, w, h, codec, preset, mbps * 1'000'000LL, true);
        json << (first ? "" : ",\n") << "{\"codec\": \"" << CodecName(codec)
             << "\", \"encoder\": \"" << r.Encoder << "\", \"preset\": \"" << preset
             << "\", \"mbps\": " << mbps << ", \"bytes_per_frame\": " << Json(r.Bytes)
             << ", \"ssim\": " << Json(r.Ssim) << ", \"psnr\": " << Json(r.Psnr)
             << ", \"convert_ms\": " << Json(r.Convert) << ", \"encode_ms\": " << Json(r.Encode)
             << ", \"decode_ms\": " << Json(r.Decode) << ", \"to_rgba_ms\": " << Json(r.ToRgba)
             << "}";
        first = false;
        std::cerr << CodecName(codec) << " " << preset << " " << mbps << " Mb/s: " << r.Bytes
                  << " B, SSIM " << r.Ssim << ", encode " << r.Encode << " ms\n";
      }
    }
  }
  json << "\n]}\n";
  return 0;
}

int Pipeline(
  const std::vector<std::vector<std::uint8_t>>& frames, int w, int h, const std::string& out)
{
  LoopResult bare = BareLoop(frames, w, h, Codec::H264, "ultrafast", 16'000'000, false);
  std::vector<double> bareTotals;
  StreamServerOptions options;
  // Threads per stage (0: one per core), to weigh latency against throughput.
  const char* threads = std::getenv("RAYSUITE_VIDEO_STAGE_THREADS");
  int encodeThreads = 0, convertThreads = 0, decodeThreads = 0;
  if (threads)
  {
    std::sscanf(threads, "%d,%d,%d", &encodeThreads, &convertThreads, &decodeThreads);
  }
  options.Encoder.Threads = encodeThreads;
  options.Encoder.ConversionThreads = convertThreads;
  TileStreamServer server(options);
  StreamClientOptions clientOptions;
  clientOptions.Port = server.GetPort();
  clientOptions.Decoder = "h264";
  clientOptions.DecoderThreads = decodeThreads;
  TileStreamClient client(clientOptions);
  server.WaitForClients(1, std::chrono::seconds(5));
  // Latency: one frame at a time, so that no stage waits behind another frame.
  std::vector<double> latency;
  std::uint64_t number = 0;
  // Rounds of the bare loop and of the pipeline alternate, so that both see
  // the same machine (2 shared cores: its speed drifts within a minute).
  for (int round = 0; round < 3; ++round)
  {
    if (round > 0)
    {
      bare = BareLoop(frames, w, h, Codec::H264, "ultrafast", 16'000'000, false);
    }
    bareTotals.push_back(bare.Total);
    for (std::size_t i = 0; i < frames.size(); ++i, ++number)
    {
      server.PushFrame(frames[i].data(), w, h, w * 4, number);
      while (auto tile = client.Next(std::chrono::milliseconds(2000)))
      {
        if (tile->FrameNumber == number)
        {
          if (number > 0)
          {
            latency.push_back(
              static_cast<double>(tile->DisplayableNs - tile->Server.Grabbed) * 1e-6);
          }
          break;
        }
      }
    }
  }
  StageStatistics& stages = client.GetStatistics();
  std::ostringstream lockstep;
  bool first = true;
  for (const std::string& stage : stages.GetStages())
  {
    lockstep << (first ? "" : ", ") << "\"" << stage << "\": " << Json(stages.Median(stage));
    first = false;
  }
  const double p95 = stages.Percentile("grab_to_displayable", 0.95);
  // Throughput: frames offered at 240 Hz for 4 s; count what is shown.
  const std::uint64_t shownBefore = client.Counters().TilesDecoded;
  const auto start = Clock::now();
  std::thread reader(
    [&]
    {
      while (Ms(start, Clock::now()) < 4500)
      {
        client.Next(std::chrono::milliseconds(50));
      }
    });
  std::size_t pushed = 0;
  while (Ms(start, Clock::now()) < 4000)
  {
    server.PushFrame(frames[pushed % frames.size()].data(), w, h, w * 4, ++number);
    ++pushed;
    std::this_thread::sleep_until(
      start + std::chrono::microseconds(static_cast<long>(pushed * 1e6 / 240)));
  }
  reader.join();
  const double shown = static_cast<double>(client.Counters().TilesDecoded - shownBefore) / 4.0;
  std::ofstream json(out);
  json << "{\"width\": " << w << ", \"height\": " << h << ", \"encoder\": \"" << bare.Encoder
       << "\",\n"
       << " \"bare_loop_ms\": {\"convert\": " << Json(bare.Convert)
       << ", \"encode\": " << Json(bare.Encode) << ", \"decode\": " << Json(bare.Decode)
       << ", \"to_rgba\": " << Json(bare.ToRgba) << ", \"total\": " << Json(bare.Total) << "},\n"
       << " \"pipeline_grab_to_displayable_ms\": {\"median\": " << Json(Median(latency))
       << ", \"p95\": " << Json(p95) << "},\n \"pipeline_stage_median_ms\": {" << lockstep.str();
  bare.Total = Median(bareTotals);
  json << "},\n \"overhead_vs_bare_loop\": " << Json(Median(latency) / bare.Total - 1.0)
       << ",\n \"throughput_offered_hz\": 240, \"throughput_shown_hz\": " << Json(shown)
       << ", \"frames_dropped\": " << server.Counters().FramesDropped << "}\n";
  std::cerr << "latency median " << Median(latency) << " ms (bare loop " << bare.Total
            << " ms), throughput " << shown << " Hz\n";
  return 0;
}

int Convert(
  const std::vector<std::vector<std::uint8_t>>& frames, int w, int h, const std::string& out)
{
  VideoFrame yuv = AllocateVideoFrame(w, h, AV_PIX_FMT_YUV420P);
  std::vector<std::uint8_t> back(static_cast<std::size_t>(w) * h * 4);
  VideoFrame rgba = WrapRgba(back.data(), w, h, w * 4);
  // Each route converts every frame 5 times, routes interleaved per frame.
  PixelConverter yuvToI420(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P),
    yuvToRgba(w, h, AV_PIX_FMT_YUV420P, AV_PIX_FMT_RGBA);
  // The peer: libswscale as PixelConverter used it before (bilinear chroma,
  // slice threads through sws_scale_frame).
  const auto sws = ConversionLibrary::Libswscale;
  PixelConverter sws1(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P, 1, sws),
    sws2(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P, 2, sws);
  PixelConverter back1(w, h, AV_PIX_FMT_YUV420P, AV_PIX_FMT_RGBA, 1, sws);
  std::vector<double> libyuv, swscale1, swscale2, libyuvBack, swscaleBack;
  auto time = [](std::vector<double>& into, auto&& work)
  {
    const auto t0 = Clock::now();
    work();
    into.push_back(Ms(t0, Clock::now()));
  };
  for (int repeat = 0; repeat < 5; ++repeat)
  {
    for (const auto& f : frames)
    {
      VideoFrame source = WrapRgba(const_cast<std::uint8_t*>(f.data()), w, h, w * 4);
      time(swscale1, [&] { sws1.Convert(*source, *yuv); });
      time(swscale2, [&] { sws2.Convert(*source, *yuv); });
      time(libyuv, [&] { yuvToI420.Convert(*source, *yuv); });
      time(swscaleBack, [&] { back1.Convert(*yuv, *rgba); });
      time(libyuvBack, [&] { yuvToRgba.Convert(*yuv, *rgba); });
    }
  }
  std::ofstream(out) << "{\"width\": " << w << ", \"height\": " << h
                     << ", \"conversions\": " << libyuv.size()
                     << ",\n \"rgba_to_i420_ms\": {\"libyuv\": " << Json(Median(libyuv))
                     << ", \"libswscale_1_thread\": " << Json(Median(swscale1))
                     << ", \"libswscale_2_threads\": " << Json(Median(swscale2))
                     << "},\n \"i420_to_rgba_ms\": {\"libyuv\": " << Json(Median(libyuvBack))
                     << ", \"libswscale_1_thread\": " << Json(Median(swscaleBack)) << "}}\n";
  std::cerr << w << "x" << h << " RGBA->I420: libyuv " << Median(libyuv) << " ms, libswscale "
            << Median(swscale1) << " ms (1 thread), " << Median(swscale2)
            << " ms (2 threads); back: libyuv " << Median(libyuvBack) << " ms, libswscale "
            << Median(swscaleBack) << " ms\n";
  return 0;
}

int Serve(const std::vector<std::vector<std::uint8_t>>& frames, int w, int h, int port, int tile,
  int tiles, std::int64_t startNs, double seconds, double rate)
{
  StreamServerOptions options;
  options.Port = port;
  options.TileIndex = tile;
  options.TileCount = tiles;
  const int columns = tiles == 4 ? 2 : tiles;
  const int rows = tiles / columns;
  options.Tile =
    TileRect{ (tile % columns) * w / columns, (tile / columns) * h / rows, w / columns, h / rows };
  options.Encoder.Threads = 1;
  options.Encoder.ConversionThreads = 1;
  options.Encoder.BitRate = 16'000'000 / tiles;
  TileStreamServer server(options);
  std::cout << "ready " << server.GetPort() << std::endl;
  server.WaitForClients(1, std::chrono::seconds(20));
  // Frame k leaves every server at the same time: startNs + k / rate.
  for (std::uint64_t k = 0;; ++k)
  {
    const std::int64_t due =
      startNs + static_cast<std::int64_t>(static_cast<double>(k) * 1e9 / rate);
    if (static_cast<double>(due - startNs) > seconds * 1e9)
    {
      break;
    }
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, due - NowNs())));
    server.PushFrame(frames[k % frames.size()].data(), w, h, w * 4, k);
  }
  return 0;
}

int Tiles(
  const std::string& self, const std::string& path, int w, int h, int count, const std::string& out)
{
  const int tiles = 4;
  const double seconds = 6;
  const double rate =
    std::getenv("RAYSUITE_TILES_HZ") ? std::atof(std::getenv("RAYSUITE_TILES_HZ")) : 100;
  const std::int64_t start = NowNs() + 3'000'000'000LL;
  std::vector<pid_t> children;
  std::vector<Endpoint> endpoints;
  for (int t = 0; t < tiles; ++t)
  {
    int pipe[2];
    if (::pipe(pipe) != 0)
    {
      throw std::runtime_error("pipe");
    }
    pid_t child = ::fork();
    if (child == 0)
    {
      ::dup2(pipe[1], 1);
      const std::vector<std::string> args{ self, "serve", path, std::to_string(w),
        std::to_string(h), std::to_string(count), "0", std::to_string(t), std::to_string(tiles),
        std::to_string(start), std::to_string(seconds + 1), std::to_string(rate) };
      std::vector<char*> argv;
      for (const auto& a : args)
      {
        argv.push_back(const_cast<char*>(a.c_str()));
      }
      argv.push_back(nullptr);
      ::execv(self.c_str(), argv.data());
      std::_Exit(127);
    }
    ::close(pipe[1]);
    char line[64] = {};
    FILE* from = ::fdopen(pipe[0], "r");
    if (!std::fgets(line, sizeof(line), from))
    {
      throw std::runtime_error("a tile server did not start");
    }
    std::fclose(from);
    endpoints.push_back(ParseEndpoint(std::string(line + 6)));
    children.push_back(child);
  }
  StreamClientOptions options;
  options.Decoder = "h264";
  options.DecoderThreads = 1;
  ClientSession session(endpoints, options, false);
  std::vector<std::uint8_t> rgba;
  int vw = 0, vh = 0;
  std::uint64_t number = 0;
  long frames = 0;
  Clock::time_point first, last;
  // The servers stream a second longer than the client counts.
  while (NowNs() < start + static_cast<std::int64_t>(seconds * 1e9))
  {
    if (session.NextFrame(rgba, vw, vh, number, std::chrono::milliseconds(100)))
    {
      if (NowNs() > start + 1'000'000'000LL)
      { // after a second of warm-up
        if (frames++ == 0)
        {
          first = Clock::now();
        }
        last = Clock::now();
      }
    }
  }
  for (pid_t c : children)
  {
    ::waitpid(c, nullptr, 0);
  }
  const double hz = frames > 1 ? (frames - 1) / (Ms(first, last) / 1000) : 0;
  std::ofstream(out) << "{\"tiles\": " << tiles << ", \"tile_width\": " << w / 2
                     << ", \"tile_height\": " << h / 2 << ", \"offered_hz\": " << rate
                     << ", \"assembled_hz\": " << Json(hz) << ", \"frames_assembled\": " << frames
                     << ", \"tiles_dropped_outdated\": "
                     << (session.GetAssembler() ? session.GetAssembler()->TilesDropped() : 0)
                     << ", \"frame_grab_to_displayable_ms_median\": "
                     << Json(session.GetFrameLatency().Median("frame.grab_to_displayable"))
                     << "}\n";
  std::cerr << "4 tiles assembled at " << hz << " Hz\n";
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    if (argc < 7)
    {
      std::cerr << "usage: raysuite_video_benchmark codecs|pipeline|convert|tiles FRAMES W H COUNT "
                   "OUT.json\n";
      return 2;
    }
    const std::string mode = argv[1], path = argv[2];
    const int w = std::stoi(argv[3]), h = std::stoi(argv[4]), count = std::stoi(argv[5]);
    if (mode == "serve")
    {
      return Serve(ReadFrames(path, w, h, count), w, h, std::stoi(argv[6]), std::stoi(argv[7]),
        std::stoi(argv[8]), std::stoll(argv[9]), std::stod(argv[10]), std::stod(argv[11]));
    }
    if (mode == "tiles")
    {
      return Tiles(argv[0], path, w, h, count, argv[6]);
    }
    const auto frames = ReadFrames(path, w, h, count);
    if (mode == "codecs")
    {
      return Codecs(frames, w, h, argv[6]);
    }
    if (mode == "pipeline")
    {
      return Pipeline(frames, w, h, argv[6]);
    }
    if (mode == "convert")
    {
      return Convert(frames, w, h, argv[6]);
    }
    std::cerr << "unknown mode " << mode << "\n";
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "raysuite_video_benchmark: " << e.what() << "\n";
    return 1;
  }
}
