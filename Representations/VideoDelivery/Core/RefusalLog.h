#pragma once
// Logs why connections were refused without letting a flood of them flood
// the log: the first refusal of each kind (the reason without its numbers)
// is logged at once, later ones of that kind at most once per quiet period,
// with how many went unlogged.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace raysuite::video {

class RefusalLog {
public:
  using Log = std::function<void(const std::string&)>;
  explicit RefusalLog(Log log, std::chrono::milliseconds quiet = std::chrono::seconds(10))
    : Log_(std::move(log)), Quiet_(quiet) {}

  void Refuse(const std::string& peer, const std::string& reason);

private:
  struct Kind {
    std::chrono::steady_clock::time_point logged;
    std::uint64_t unlogged = 0;
  };
  Log Log_;
  std::chrono::milliseconds Quiet_;
  std::mutex Mutex_;
  std::map<std::string, Kind> Kinds_;
};

}  // namespace raysuite::video
