#pragma once
// Latency samples per pipeline stage (milliseconds), thread safe, bounded:
// the most recent `window` samples of each stage are kept.
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace raysuite::video
{

class StageStatistics
{
public:
  explicit StageStatistics(std::size_t window = 4096)
    : Window(window)
  {
  }
  void Add(const std::string& stage, double milliseconds);
  /// Median, or NaN without samples.
  double Median(const std::string& stage) const;
  double Percentile(const std::string& stage, double fraction) const;
  std::size_t Count(const std::string& stage) const;
  std::vector<std::string> GetStages() const;
  void Clear();

private:
  std::size_t Window;
  mutable std::mutex Mutex;
  struct Ring
  {
    std::vector<double> Samples;
    std::size_t Next = 0;
    std::size_t Total = 0;
  };
  std::map<std::string, Ring> Stages;
};

} // namespace raysuite::video
