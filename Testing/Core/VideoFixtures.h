#pragma once
// Frames that look like renderings (smooth background, a shaded sphere that
// moves, thin lines) for the video tests, and small helpers.
#include "TileStreamClient.h"
#include "TileStreamServer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace raysuite::video::testing {

inline std::vector<std::uint8_t> RenderedLikeFrame(int width, int height, int frame) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  const double cx = width * (0.3 + 0.02 * frame), cy = height * 0.5, radius = height * 0.3;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      double r = 40 + 60.0 * j / height, g = 50 + 50.0 * j / height, b = 80 + 90.0 * j / height;
      const double dx = (i - cx) / radius, dy = (j - cy) / radius, d2 = dx * dx + dy * dy;
      if (d2 < 1) {
        const double shade = 0.2 + 0.8 * std::max(0.0, (-dx - dy + std::sqrt(1 - d2)) / std::sqrt(3.0));
        r = 230 * shade;
        g = 120 * shade;
        b = 40 * shade;
      }
      if ((i + frame) % 97 == 0 || j % 89 == 0) {
        r = g = b = 250;  // grid lines: edges the codec must keep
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

// Collects log lines of a server or client (they log on their own threads).
struct LogCollector {
  std::mutex mutex;
  std::vector<std::string> lines;
  std::function<void(const std::string&)> Sink() {
    return [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(line);
    };
  }
  int Count(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<int>(std::count_if(lines.begin(), lines.end(),
      [&](const std::string& l) { return l.find(text) != std::string::npos; }));
  }
  // Within 3 s.
  bool Contains(const std::string& text) {
    for (int tries = 0; tries < 150; ++tries) {
      if (Count(text) > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
};

inline std::size_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// A server of one encoder thread, logging to stderr.
inline StreamServerOptions SmallServer(int bitRate = 2'000'000) {
  StreamServerOptions o;
  o.encoder.bitRate = bitRate;
  o.encoder.threads = 1;
  o.encoder.conversionThreads = 1;
  o.log = [](const std::string& line) { std::fprintf(stderr, "server: %s\n", line.c_str()); };
  return o;
}

// A client of that server, one decoder thread.
inline StreamClientOptions ClientOf(const TileStreamServer& server) {
  StreamClientOptions o;
  o.port = server.Port();
  o.decoderThreads = 1;
  o.decoder = "h264";
  o.log = [](const std::string& line) { std::fprintf(stderr, "client: %s\n", line.c_str()); };
  return o;
}

}  // namespace raysuite::video::testing
