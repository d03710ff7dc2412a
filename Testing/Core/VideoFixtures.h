#pragma once
// Frames that look like renderings (smooth background, a shaded sphere that
// moves, thin lines) for the video tests, and small helpers.
#include "TileStreamClient.h"
#include "TileStreamServer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <unistd.h>
#include <utility>
#include <vector>

namespace raysuite::video::testing
{

inline std::vector<std::uint8_t> RenderedLikeFrame(int width, int height, int frame)
{
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  const double cx = width * (0.3 + 0.02 * frame), cy = height * 0.5, radius = height * 0.3;
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      double r = 40 + 60.0 * j / height, g = 50 + 50.0 * j / height, b = 80 + 90.0 * j / height;
      const double dx = (i - cx) / radius, dy = (j - cy) / radius, d2 = dx * dx + dy * dy;
      if (d2 < 1)
      {
        const double shade =
          0.2 + 0.8 * std::max(0.0, (-dx - dy + std::sqrt(1 - d2)) / std::sqrt(3.0));
        r = 230 * shade;
        g = 120 * shade;
        b = 40 * shade;
      }
      if ((i + frame) % 97 == 0 || j % 89 == 0)
      {
        r = g = b = 250; // grid lines: edges the codec must keep
      }
      std::uint8_t* p = rgba.data() + (static_cast<std::size_t>(j) * width + i) * 4;
      p[0] = static_cast<std::uint8_t>(r);
      p[1] = static_cast<std::uint8_t>(g);
      p[2] = static_cast<std::uint8_t>(b);
      p[3] = 255;
    }
  }
  return rgba;
}

// Plausible wrong pictures of RenderedLikeFrame(width, height, frame), the
// negative controls of every quality threshold in the video tests (issue
// 22): mirrored, background only (the sky without sphere or lines), the
// previous frame, half the tiles missing (the right half background) and
// 10% darker.
inline std::vector<std::pair<std::string, std::vector<std::uint8_t>>> WrongPictures(
  int width, int height, int frame)
{
  const auto good = RenderedLikeFrame(width, height, frame);
  auto sky = good;
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      std::uint8_t* p = sky.data() + (static_cast<std::size_t>(j) * width + i) * 4;
      p[0] = static_cast<std::uint8_t>(40 + 60.0 * j / height);
      p[1] = static_cast<std::uint8_t>(50 + 50.0 * j / height);
      p[2] = static_cast<std::uint8_t>(80 + 90.0 * j / height);
    }
  }
  auto mirrored = good, half = good, darker = good;
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const std::size_t at = (static_cast<std::size_t>(j) * width + i) * 4;
      const std::size_t from = (static_cast<std::size_t>(j) * width + (width - 1 - i)) * 4;
      std::copy_n(good.data() + from, 4, mirrored.data() + at);
      if (i >= width / 2)
      {
        std::copy_n(sky.data() + at, 4, half.data() + at);
      }
      for (int c = 0; c < 3; ++c)
      {
        darker[at + c] = static_cast<std::uint8_t>(0.9 * good[at + c]);
      }
    }
  }
  return { { "mirrored", mirrored }, { "background only", sky },
    { "previous frame", RenderedLikeFrame(width, height, frame - 1) },
    { "half the tiles missing", half }, { "10% darker", darker } };
}

// Each wrong picture of the frame scores below `threshold` by `score`
// (score(picture, good frame), higher is better), else the test fails.
template <typename Score>
void ExpectWrongPicturesFail(int width, int height, int frame, double threshold, Score score,
  const std::vector<std::string>& skip = {})
{
  const auto good = RenderedLikeFrame(width, height, frame);
  for (const auto& [what, picture] : WrongPictures(width, height, frame))
  {
    if (std::find(skip.begin(), skip.end(), what) == skip.end())
    {
      const double wrong = score(picture.data(), good.data());
      std::printf(
        "  negative control '%s': %.4f (threshold %.4f)\n", what.c_str(), wrong, threshold);
      EXPECT_LT(wrong, threshold) << "negative control '" << what << "' passes";
    }
  }
}

// Collects log lines of a server or client (they log on their own threads).
struct LogCollector
{
  std::mutex Mutex;
  std::vector<std::string> Lines;
  std::function<void(const std::string&)> Sink()
  {
    return [this](const std::string& line)
    {
      std::lock_guard<std::mutex> lock(Mutex);
      Lines.push_back(line);
    };
  }
  int Count(const std::string& text)
  {
    std::lock_guard<std::mutex> lock(Mutex);
    return static_cast<int>(std::count_if(Lines.begin(), Lines.end(),
      [&](const std::string& l) { return l.find(text) != std::string::npos; }));
  }
  // Within 3 s.
  bool Contains(const std::string& text)
  {
    for (int tries = 0; tries < 150; ++tries)
    {
      if (Count(text) > 0)
      {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
};

inline std::size_t ResidentBytes()
{
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// A server of one encoder thread, logging to stderr.
inline StreamServerOptions SmallServer(int bitRate = 2'000'000)
{
  StreamServerOptions o;
  o.Encoder.BitRate = bitRate;
  o.Encoder.Threads = 1;
  o.Encoder.ConversionThreads = 1;
  o.Log = [](const std::string& line) { std::fprintf(stderr, "server: %s\n", line.c_str()); };
  return o;
}

// A client of that server, one decoder thread.
inline StreamClientOptions ClientOf(const TileStreamServer& server)
{
  StreamClientOptions o;
  o.Port = server.GetPort();
  o.DecoderThreads = 1;
  o.Decoder = "h264";
  o.Log = [](const std::string& line) { std::fprintf(stderr, "client: %s\n", line.c_str()); };
  return o;
}

/// Waits until condition() holds, at most `limit`: for what the server
/// records after the client already saw it (a refusal is counted after the
/// 403 is sent). Synchronisation, not a bound on speed: on time it returns
/// at once, and a slow machine only waits longer.
template <typename Condition>
bool Eventually(Condition condition, std::chrono::milliseconds limit = std::chrono::seconds(10))
{
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!condition())
  {
    if (std::chrono::steady_clock::now() > end)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

} // namespace raysuite::video::testing
