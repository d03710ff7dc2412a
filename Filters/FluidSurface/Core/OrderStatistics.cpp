// SPDX-License-Identifier: BSD-3-Clause
#include "OrderStatistics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace raysuite::fluid
{

namespace
{
// Maps doubles to unsigned integers with the same order (negatives flipped).
std::uint64_t OrderedBits(double v)
{
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return (u & 0x8000000000000000ULL) ? ~u : (u | 0x8000000000000000ULL);
}

double FromOrderedBits(std::uint64_t u)
{
  u = (u & 0x8000000000000000ULL) ? (u & ~0x8000000000000000ULL) : ~u;
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}
} // namespace

std::uint64_t OrderStatistics::GlobalCount(std::size_t localCount, const RankReduction& ranks)
{
  std::vector<std::uint64_t> n{ std::uint64_t(localCount) };
  ranks.Sum(n);
  return n[0];
}

double OrderStatistics::KthSmallest(
  std::vector<double>& local, std::uint64_t k, const RankReduction& ranks)
{
  if (std::any_of(local.begin(), local.end(), [](double v) { return std::isnan(v); }))
  {
    throw std::invalid_argument("OrderStatistics: NaN values have no order");
  }
  // One order for sorting and searching (it also separates -0 from +0).
  const auto less = [](double a, double b) { return OrderedBits(a) < OrderedBits(b); };
  std::sort(local.begin(), local.end(), less);
  if (k >= GlobalCount(local.size(), ranks))
  {
    throw std::out_of_range("OrderStatistics: k is not smaller than the number of values");
  }
  // Smallest bit pattern t with count(values <= t) > k.
  std::uint64_t lo = 0, hi = std::numeric_limits<std::uint64_t>::max();
  while (lo < hi)
  {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    const double t = FromOrderedBits(mid);
    std::vector<std::uint64_t> n{ std::uint64_t(
      std::upper_bound(local.begin(), local.end(), t, less) - local.begin()) };
    ranks.Sum(n);
    if (n[0] > k)
    {
      hi = mid;
    }
    else
    {
      lo = mid + 1;
    }
  }
  return FromOrderedBits(lo);
}

double OrderStatistics::Median(std::vector<double>& local, const RankReduction& ranks)
{
  const std::uint64_t n = GlobalCount(local.size(), ranks);
  if (n == 0)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return KthSmallest(local, (n - 1) / 2, ranks);
}

} // namespace raysuite::fluid
