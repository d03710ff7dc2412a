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

namespace raysuite::video
{

class RefusalLog
{
public:
  using LogFunction = std::function<void(const std::string&)>;
  explicit RefusalLog(LogFunction log, std::chrono::milliseconds quiet = std::chrono::seconds(10))
    : Log(std::move(log))
    , Quiet(quiet)
  {
  }

  void Refuse(const std::string& peer, const std::string& reason);

private:
  struct Kind
  {
    std::chrono::steady_clock::time_point Logged;
    std::uint64_t Unlogged = 0;
  };
  LogFunction Log;
  std::chrono::milliseconds Quiet;
  std::mutex Mutex;
  std::map<std::string, Kind> Kinds;
};

} // namespace raysuite::video
