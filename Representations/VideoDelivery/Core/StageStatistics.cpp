#include "StageStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raysuite::video
{

void StageStatistics::Add(const std::string& stage, double milliseconds)
{
  std::lock_guard<std::mutex> lock(Mutex);
  Ring& ring = Stages[stage];
  if (ring.Samples.size() < Window)
  {
    ring.Samples.push_back(milliseconds);
  }
  else
  {
    ring.Samples[ring.Next] = milliseconds;
  }
  ring.Next = (ring.Next + 1) % Window;
  ++ring.Total;
}

double StageStatistics::Percentile(const std::string& stage, double fraction) const
{
  std::vector<double> copy;
  {
    std::lock_guard<std::mutex> lock(Mutex);
    auto found = Stages.find(stage);
    if (found == Stages.end() || found->second.Samples.empty())
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    copy = found->second.Samples;
  }
  const auto k =
    static_cast<std::size_t>(std::lround(fraction * static_cast<double>(copy.size() - 1)));
  std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(k), copy.end());
  return copy[k];
}

double StageStatistics::Median(const std::string& stage) const
{
  return Percentile(stage, 0.5);
}

std::size_t StageStatistics::Count(const std::string& stage) const
{
  std::lock_guard<std::mutex> lock(Mutex);
  auto found = Stages.find(stage);
  return found == Stages.end() ? 0 : found->second.Total;
}

std::vector<std::string> StageStatistics::GetStages() const
{
  std::lock_guard<std::mutex> lock(Mutex);
  std::vector<std::string> names;
  for (const auto& entry : Stages)
  {
    names.push_back(entry.first);
  }
  return names;
}

void StageStatistics::Clear()
{
  std::lock_guard<std::mutex> lock(Mutex);
  Stages.clear();
}

} // namespace raysuite::video
