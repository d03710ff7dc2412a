// SPDX-License-Identifier: BSD-3-Clause
#include "HashGrid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <utility>

namespace raysuite::fluid
{

namespace
{
struct Bounds
{
  std::array<double, 3> Lo{ std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity() };
  std::array<double, 3> Hi{ -std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  bool Finite = true;

  void Join(const Bounds& o)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Lo[a] = std::min(this->Lo[a], o.Lo[a]);
      this->Hi[a] = std::max(this->Hi[a], o.Hi[a]);
    }
    this->Finite = this->Finite && o.Finite;
  }
};

/// Numbers every Build of any grid: a cached query box of a grid that has
/// been built again (or of another grid at the same address) is never used.
std::atomic<std::uint64_t> Builds{ 0 };
} // namespace

template <typename Real>
std::uint64_t HashGrid<Real>::Mix(Key key)
{
  // splitmix64 finaliser: neighbouring cells land in unrelated slots.
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  key ^= key >> 31;
  return key;
}

template <typename Real>
std::array<std::int64_t, 3> HashGrid<Real>::CellOf(const Real p[3]) const
{
  std::array<std::int64_t, 3> c;
  for (int a = 0; a < 3; ++a)
  {
    const double f = std::floor((double(p[a]) - this->Origin[a]) * this->InverseCellSize);
    c[a] = std::min<std::int64_t>(std::max<std::int64_t>(std::int64_t(f), 0), this->MaxCell[a]);
  }
  return c;
}

template <typename Real>
std::uint32_t HashGrid<Real>::FindCell(Key key) const
{
  for (std::uint64_t slot = Mix(key) & this->TableMask;; slot = (slot + 1) & this->TableMask)
  {
    const std::uint32_t cell = this->Table[slot];
    if (cell == EmptySlot || this->CellKeys[cell] == key)
    {
      return cell;
    }
  }
}

template <typename Real>
void HashGrid<Real>::Build(const Real* xyz, std::size_t count, double cellSize)
{
  this->BuildFrom(xyz, count, cellSize, nullptr);
}

template <typename Real>
void HashGrid<Real>::Build(
  const Real* xyz, std::size_t count, double cellSize, const std::array<double, 3>& origin)
{
  this->BuildFrom(xyz, count, cellSize, &origin);
}

template <typename Real>
void HashGrid<Real>::BuildFrom(
  const Real* xyz, std::size_t count, double cellSize, const std::array<double, 3>* origin)
{
  if (!(cellSize > 0.0) || !std::isfinite(cellSize))
  {
    throw std::invalid_argument(
      "HashGrid: the cell size must be positive and finite, got " + std::to_string(cellSize));
  }
  if (count >= std::size_t(std::numeric_limits<Index>::max()))
  {
    throw std::invalid_argument(
      "HashGrid: too many points (" + std::to_string(count) + "); at most 2^32 - 2 are supported");
  }
  this->Order.clear();
  this->SortedPosition.clear();
  this->SortedXYZ.clear();
  this->CellKeys.clear();
  this->CellStart.assign(1, 0);
  this->Table.clear();
  this->TableMask = 0;
  this->BuildId = ++Builds;
  this->CellSize = cellSize;
  this->InverseCellSize = 1.0 / cellSize;
  if (count == 0)
  {
    return;
  }

  Bounds box = tbb::parallel_reduce(
    tbb::blocked_range<std::size_t>(0, count), Bounds{},
    [xyz](const tbb::blocked_range<std::size_t>& r, Bounds b)
    {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        for (int a = 0; a < 3; ++a)
        {
          const double v = double(xyz[3 * i + a]);
          b.Finite = b.Finite && std::isfinite(v);
          b.Lo[a] = std::min(b.Lo[a], v);
          b.Hi[a] = std::max(b.Hi[a], v);
        }
      }
      return b;
    },
    [](Bounds a, const Bounds& b)
    {
      a.Join(b);
      return a;
    });
  if (!box.Finite)
  {
    throw std::invalid_argument("HashGrid: the points contain NaN or infinite coordinates");
  }
  if (origin)
  {
    for (int a = 0; a < 3; ++a)
    {
      box.Lo[a] = std::min(box.Lo[a], (*origin)[a]); // points below it: cells from the lowest
    }
  }

  // Keys pack 21 bits per axis: widen the cells if the box is too long.
  double longest = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    longest = std::max(longest, box.Hi[a] - box.Lo[a]);
  }
  if (longest * this->InverseCellSize >= double(AxisCells))
  {
    this->CellSize = longest / double(AxisCells - 1);
    this->InverseCellSize = 1.0 / this->CellSize;
  }
  this->Origin = box.Lo;
  for (int a = 0; a < 3; ++a)
  {
    this->MaxCell[a] = std::int64_t(std::floor((box.Hi[a] - box.Lo[a]) * this->InverseCellSize));
  }

  LargeVector<std::pair<Key, Index>> keyed(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        const auto c = this->CellOf(xyz + 3 * i);
        keyed[i] = { PackKey(c[0], c[1], c[2]), Index(i) };
      }
    });
  // Sorting by (key, index) keeps the order deterministic for equal keys.
  tbb::parallel_sort(keyed.begin(), keyed.end());

  this->Order.resize(count);
  this->SortedPosition.resize(count);
  this->SortedXYZ.resize(3 * count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t s = r.begin(); s < r.end(); ++s)
      {
        const Index i = keyed[s].second;
        this->Order[s] = i;
        this->SortedPosition[i] = Index(s);
        for (int a = 0; a < 3; ++a)
        {
          this->SortedXYZ[3 * s + a] = xyz[3 * std::size_t(i) + a];
        }
      }
    });

  for (std::size_t s = 0; s < count; ++s)
  {
    if (s == 0 || keyed[s].first != keyed[s - 1].first)
    {
      if (s > 0)
      {
        this->CellStart.push_back(Index(s));
      }
      this->CellKeys.push_back(keyed[s].first);
    }
  }
  this->CellStart.push_back(Index(count));

  std::size_t tableSize = 16;
  while (tableSize < 2 * this->CellKeys.size())
  {
    tableSize *= 2;
  }
  this->Table.assign(tableSize, EmptySlot);
  this->TableMask = tableSize - 1;
  for (std::uint32_t c = 0; c < this->CellKeys.size(); ++c)
  {
    std::uint64_t slot = Mix(this->CellKeys[c]) & this->TableMask;
    while (this->Table[slot] != EmptySlot)
    {
      slot = (slot + 1) & this->TableMask;
    }
    this->Table[slot] = c;
  }
}

template <typename Real>
typename HashGrid<Real>::BoxRuns& HashGrid<Real>::KeptBox()
{
  thread_local BoxRuns kept;
  return kept;
}

template <typename Real>
void HashGrid<Real>::FindRuns(
  const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi, BoxRuns& box) const
{
  box.Build = this->BuildId, box.Low = lo, box.High = hi;
  box.Runs.clear();
  // Cells are sorted by key with x in the lowest bits, so the non-empty
  // cells of one row (j, k) that follow each other in x are adjacent in
  // CellKeys and their points contiguous: one hash lookup per run of cells.
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
  {
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
    {
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
      {
        const std::uint32_t cell = this->FindCell(PackKey(i, j, k));
        if (cell == EmptySlot)
        {
          continue;
        }
        std::uint32_t end = cell + 1;
        while (
          i < hi[0] && end < this->CellKeys.size() && this->CellKeys[end] == PackKey(i + 1, j, k))
        {
          ++i;
          ++end;
        }
        box.Runs.emplace_back(this->CellStart[cell], this->CellStart[end]);
      }
    }
  }
}

template <typename Real>
std::size_t HashGrid<Real>::CountInRadius(const Real q[3], double radius) const
{
  // Counted without visiting: no branch per point at all.
  std::size_t n = 0;
  if (!(radius >= 0.0))
  {
    return n;
  }
  const double r2 = radius * radius;
  this->ForEachRun(q, radius,
    [&](Index begin, Index end)
    {
      for (Index s = begin; s < end; ++s)
      {
        n += std::size_t(this->SquaredDistance(s, q) <= r2);
      }
    });
  return n;
}

template <typename Real>
std::array<Real, 3> HashGrid<Real>::GetPoint(Index i) const
{
  const Real* p = &this->SortedXYZ[3 * std::size_t(this->SortedPosition[i])];
  return { p[0], p[1], p[2] };
}

template <typename Real>
double HashGrid<Real>::NearestNeighborDistance(Index self) const
{
  const std::size_t n = this->Order.size();
  if (n < 2)
  {
    return std::numeric_limits<double>::infinity();
  }
  const auto q = this->GetPoint(self);
  // Grow the radius until another point shows up; every point nearer than
  // that radius was visited, so the minimum found is exact.
  double radius = this->CellSize;
  for (;;)
  {
    double best2 = std::numeric_limits<double>::infinity();
    this->ForEachInRadius(q.data(), radius,
      [&](Index j, double d2)
      {
        if (j != self && d2 < best2)
        {
          best2 = d2;
        }
      });
    if (best2 < std::numeric_limits<double>::infinity())
    {
      return std::sqrt(best2);
    }
    radius *= 2.0;
  }
}

template class HashGrid<float>;
template class HashGrid<double>;

} // namespace raysuite::fluid
