#include "StageStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raysuite::video {

void StageStatistics::Add(const std::string& stage, double milliseconds) {
  std::lock_guard<std::mutex> lock(Mutex_);
  Ring& ring = Stages_[stage];
  if (ring.samples.size() < Window_) {
    ring.samples.push_back(milliseconds);
  } else {
    ring.samples[ring.next] = milliseconds;
  }
  ring.next = (ring.next + 1) % Window_;
  ++ring.total;
}

double StageStatistics::Percentile(const std::string& stage, double fraction) const {
  std::vector<double> copy;
  {
    std::lock_guard<std::mutex> lock(Mutex_);
    auto found = Stages_.find(stage);
    if (found == Stages_.end() || found->second.samples.empty()) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    copy = found->second.samples;
  }
  const auto k = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(copy.size() - 1)));
  std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(k), copy.end());
  return copy[k];
}

double StageStatistics::Median(const std::string& stage) const { return Percentile(stage, 0.5); }

std::size_t StageStatistics::Count(const std::string& stage) const {
  std::lock_guard<std::mutex> lock(Mutex_);
  auto found = Stages_.find(stage);
  return found == Stages_.end() ? 0 : found->second.total;
}

std::vector<std::string> StageStatistics::Stages() const {
  std::lock_guard<std::mutex> lock(Mutex_);
  std::vector<std::string> names;
  for (const auto& entry : Stages_) {
    names.push_back(entry.first);
  }
  return names;
}

void StageStatistics::Clear() {
  std::lock_guard<std::mutex> lock(Mutex_);
  Stages_.clear();
}

}  // namespace raysuite::video
