// SPDX-License-Identifier: BSD-3-Clause
#include "ParticleNeighborhoods.h"

#include "OrderStatistics.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace raysuite::fluid
{

namespace
{
template <typename Predicate>
std::size_t FindFirst(std::size_t count, Predicate bad)
{
  return tbb::parallel_reduce(
    tbb::blocked_range<std::size_t>(0, count), ParticleNeighborhoods::NoInvalid,
    [&](const tbb::blocked_range<std::size_t>& r, std::size_t found)
    {
      for (std::size_t i = r.begin(); i < r.end() && i < found; ++i)
      {
        if (bad(i))
        {
          return i;
        }
      }
      return found;
    },
    [](std::size_t a, std::size_t b) { return std::min(a, b); });
}
} // namespace

std::size_t ParticleNeighborhoods::FindNonFiniteCoordinate(const double* xyz, std::size_t count)
{
  return FindFirst(count,
    [xyz](std::size_t i)
    {
      return !(std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) &&
        std::isfinite(xyz[3 * i + 2]));
    });
}

std::size_t ParticleNeighborhoods::FindInvalidSmoothingLength(const double* h, std::size_t count)
{
  return FindFirst(count, [h](std::size_t i) { return !(std::isfinite(h[i]) && h[i] > 0.0); });
}

double ParticleNeighborhoods::CoarseCellSize(const double* xyz, std::size_t count)
{
  double extent = 0.0;
  for (int a = 0; a < 3 && count > 0; ++a)
  {
    double lo = xyz[a], hi = xyz[a];
    for (std::size_t i = 1; i < count; ++i)
    {
      lo = std::min(lo, xyz[3 * i + a]);
      hi = std::max(hi, xyz[3 * i + a]);
    }
    extent = std::max(extent, hi - lo);
  }
  // Spacing of a cube of this extent filled evenly: an upper bound on the
  // spacing of denser parts. All points at one place: any positive size.
  const double cell = extent / std::cbrt(double(std::max<std::size_t>(count, 1)));
  return cell > 0.0 ? cell : 1.0;
}

double ParticleNeighborhoods::SampledSpacing(
  const HashGrid<double>& grid, std::size_t owned, std::size_t stride)
{
  stride = std::max<std::size_t>(stride, 1);
  std::vector<double> d;
  for (std::size_t i = 0; i < owned; i += stride)
  {
    const double v = grid.NearestNeighborDistance(HashGrid<double>::Index(i));
    if (std::isfinite(v))
    {
      d.push_back(v);
    }
  }
  if (d.empty())
  {
    return 0.0;
  }
  std::nth_element(d.begin(), d.begin() + (d.size() - 1) / 2, d.end());
  return d[(d.size() - 1) / 2];
}

std::vector<double> ParticleNeighborhoods::NearestNeighborDistances(
  const HashGrid<double>& grid, std::size_t owned, double trustedDistance)
{
  std::vector<double> d(owned);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, owned),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        const double v = grid.NearestNeighborDistance(HashGrid<double>::Index(i));
        d[i] = v <= trustedDistance ? v : std::numeric_limits<double>::infinity();
      }
    });
  return d;
}

double ParticleNeighborhoods::EstimateSmoothingLength(const HashGrid<double>& grid,
  std::size_t owned, double trustedDistance, const NeighborhoodSettings& settings,
  const RankReduction& ranks)
{
  std::vector<double> d = NearestNeighborDistances(grid, owned, trustedDistance);
  // A single point on its own rank has no finite distance either; only the
  // global median decides.
  const double median = OrderStatistics::Median(d, ranks);
  if (std::isnan(median))
  {
    return median;
  }
  return median / settings.SpacingFactor;
}

double ParticleNeighborhoods::SmoothingLengthFromDensity(
  double h0, double referenceCount, const NeighborhoodSettings& settings)
{
  if (!(referenceCount > 0.0))
  {
    return h0;
  }
  const double fourThirdsPi = 4.0 * std::acos(-1.0) / 3.0;
  const double spacing = h0 * std::cbrt(fourThirdsPi / (referenceCount + 1.0));
  return spacing / settings.SpacingFactor;
}

std::vector<std::uint32_t> ParticleNeighborhoods::CountNeighbors(
  const HashGrid<double>& grid, std::size_t owned, const double* h)
{
  std::vector<std::uint32_t> counts(owned);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, owned),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        const auto p = grid.GetPoint(HashGrid<double>::Index(i));
        // The point itself is always within its own radius.
        counts[i] = std::uint32_t(grid.CountInRadius(p.data(), h[i]) - 1);
      }
    });
  return counts;
}

double ParticleNeighborhoods::ReferenceNeighborCount(const std::vector<std::uint32_t>& counts,
  const NeighborhoodSettings& settings, const RankReduction& ranks)
{
  std::vector<double> full;
  for (const std::uint32_t c : counts)
  {
    if (c >= settings.IsolatedNeighborThreshold)
    {
      full.push_back(double(c));
    }
  }
  const std::uint64_t n = OrderStatistics::GlobalCount(full.size(), ranks);
  if (n == 0)
  {
    return 0.0;
  }
  // The upper quartile: splashes and thin sheets may hold fewer than half of
  // the particles in full neighbourhoods, rarely fewer than a quarter.
  return OrderStatistics::KthSmallest(full, (3 * (n - 1)) / 4, ranks);
}

std::vector<BoundaryKind> ParticleNeighborhoods::Classify(const std::vector<std::uint32_t>& counts,
  double referenceCount, const NeighborhoodSettings& settings)
{
  std::vector<BoundaryKind> kinds(counts.size());
  const double boundaryBelow = settings.BoundaryNeighborRatio * referenceCount;
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    if (counts[i] < settings.IsolatedNeighborThreshold)
    {
      kinds[i] = BoundaryKind::Isolated;
    }
    else if (double(counts[i]) < boundaryBelow)
    {
      kinds[i] = BoundaryKind::Boundary;
    }
    else
    {
      kinds[i] = BoundaryKind::Inner;
    }
  }
  return kinds;
}

} // namespace raysuite::fluid
