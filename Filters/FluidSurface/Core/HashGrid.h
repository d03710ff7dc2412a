// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "HugePages.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace raysuite::fluid
{

/// Fixed-radius neighbour search over a static point set.
///
/// Points are sorted by cell so that a cell's points are contiguous (cache
/// friendly), and non-empty cells are found through an open-addressing hash
/// table, so memory grows with the number of points and not with the volume of
/// the bounding box (isolated particles far away cost nothing). Queries accept
/// any radius, also radii much larger than the cell (variable smoothing length,
/// thesis 3.4.2: the cell is the average h). Building uses TBB; queries are
/// const and may run concurrently.
template <typename Real>
class HashGrid
{
public:
  using Index = std::uint32_t;

  /// Builds the grid over `count` points stored as xyz triples. The caller
  /// keeps `xyz` alive only for the call: the grid keeps a sorted copy.
  /// Throws std::invalid_argument for a non-positive or non-finite cell size
  /// and for non-finite coordinates.
  void Build(const Real* xyz, std::size_t count, double cellSize);
  /// Build() with cells counted from a given lower corner (at or below every
  /// point) instead of the points' own: grids of different subsets of one
  /// point set then share their cells, so queries visit common points in
  /// the same order (ranks holding pieces of the particles).
  void Build(
    const Real* xyz, std::size_t count, double cellSize, const std::array<double, 3>& origin);

private:
  void BuildFrom(
    const Real* xyz, std::size_t count, double cellSize, const std::array<double, 3>* origin);

public:
  std::size_t GetNumberOfPoints() const { return this->Order.size(); }
  std::size_t GetNumberOfCells() const { return this->CellKeys.size(); }
  /// The cell size actually used: it grows above the requested one only when
  /// the bounding box spans more than 2^20 requested cells on an axis.
  double GetCellSize() const { return this->CellSize; }

  /// Calls `visit(index, squaredDistance)` for every point with
  /// |p - q| <= radius (the index is the one given to Build).
  template <typename Visitor>
  void ForEachInRadius(const Real q[3], double radius, Visitor&& visit) const;

  /// Number of points with |p - q| <= radius.
  std::size_t CountInRadius(const Real q[3], double radius) const;

  /// Distance from point `self` (an index given to Build) to its nearest other
  /// point, duplicates counting as 0; +infinity when it is alone.
  double NearestNeighborDistance(Index self) const;

  /// Renumbers the points by their sorted position and returns the previous
  /// index of each: a caller that permutes its per-point arrays the same way
  /// gets neighbours next to each other in memory. Points of one cell are
  /// ordered by `less` (on previous indices): with a total order on the
  /// points' data the numbering no longer depends on the input order.
  template <typename Less>
  std::vector<Index> AdoptSortedOrder(Less less);

  /// The key of the cell of an input point: cells ascend in key order, the
  /// order in which AdoptSortedOrder numbers the points.
  std::uint64_t GetCellKey(Index i) const
  {
    const auto c = this->CellOf(&this->SortedXYZ[3 * std::size_t(this->SortedPosition[i])]);
    return PackKey(c[0], c[1], c[2]);
  }

  /// Position of an input point (from the sorted copy).
  std::array<Real, 3> GetPoint(Index i) const;
  /// The sorted copy itself, 3 per point: after AdoptSortedOrder point i is
  /// at 3 i, so a caller needs no copy of its own.
  const Real* GetSortedPoints() const { return this->SortedXYZ.data(); }

private:
  using Key = std::uint64_t;
  static constexpr int AxisBits = 21;
  static constexpr std::int64_t AxisCells = std::int64_t(1) << (AxisBits - 1);
  static constexpr std::uint32_t EmptySlot = std::numeric_limits<std::uint32_t>::max();

  std::array<std::int64_t, 3> CellOf(const Real p[3]) const;
  static Key PackKey(std::int64_t i, std::int64_t j, std::int64_t k)
  {
    return Key(i) | (Key(j) << AxisBits) | (Key(k) << (2 * AxisBits));
  }
  static std::uint64_t Mix(Key key);
  /// Index into CellKeys of the cell with this key, or EmptySlot.
  std::uint32_t FindCell(Key key) const;

  /// The runs of sorted points of the non-empty cells in a box of cells,
  /// and the Build they belong to (build numbers are unique over all grids).
  struct BoxRuns
  {
    std::uint64_t Build = 0;
    std::array<std::int64_t, 3> Low{}, High{};
    std::vector<std::pair<Index, Index>> Runs;
    bool Busy = false; ///< a query is walking these runs
  };
  /// This thread's kept box (one for all grids of this point type).
  static BoxRuns& KeptBox();
  /// Fills `box` with the runs of cells [lo, hi] (one hash lookup per run).
  void FindRuns(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi,
    BoxRuns& box) const;
  /// Calls `run(begin, end)` for each run of sorted points whose cells
  /// meet the box of the query (q +- radius).
  template <typename RunVisitor>
  void ForEachRun(const Real q[3], double radius, RunVisitor&& run) const;
  /// Squared distance from q to sorted point s.
  double SquaredDistance(Index s, const Real q[3]) const
  {
    const Real* p = &this->SortedXYZ[3 * std::size_t(s)];
    const double dx = double(p[0]) - double(q[0]);
    const double dy = double(p[1]) - double(q[1]);
    const double dz = double(p[2]) - double(q[2]);
    return dx * dx + dy * dy + dz * dz;
  }
  /// Visits the sorted points [begin, end) within sqrt(r2) of q.
  template <typename Visitor>
  void VisitPoints(Index begin, Index end, const Real q[3], double r2, Visitor& visit) const;

  std::uint64_t BuildId = 0; ///< unique per Build: what a query's cached box belongs to
  double CellSize = 1.0;
  double InverseCellSize = 1.0;
  std::array<double, 3> Origin{ 0, 0, 0 };
  std::array<std::int64_t, 3> MaxCell{ 0, 0, 0 }; // cell coordinates are in [0, MaxCell]

  LargeVector<Index> Order;          // sorted position -> input index
  LargeVector<Index> SortedPosition; // input index -> sorted position
  LargeVector<Real> SortedXYZ;       // coordinates in sorted order
  std::vector<Key> CellKeys;         // one per non-empty cell, ascending
  std::vector<Index> CellStart;      // CellKeys.size() + 1 offsets into Order
  std::vector<std::uint32_t> Table;  // hash slot -> cell, EmptySlot when free
  std::uint64_t TableMask = 0;
};

template <typename Real>
template <typename Visitor>
void HashGrid<Real>::VisitPoints(
  Index begin, Index end, const Real q[3], double r2, Visitor& visit) const
{
  // Filter first, without a branch per point, then visit: whether a point
  // of a query's outer cells lies within the radius is close to a coin toss,
  // and a mispredicted branch per point cost more than its distance. The
  // points are visited in the same order either way.
  constexpr Index Chunk = 64;
  Index hit[Chunk];
  double hitD2[Chunk];
  for (Index s0 = begin; s0 < end; s0 += Chunk)
  {
    const Index s1 = end - s0 > Chunk ? s0 + Chunk : end;
    Index hits = 0;
    for (Index s = s0; s < s1; ++s)
    {
      const double d2 = this->SquaredDistance(s, q);
      hit[hits] = s;
      hitD2[hits] = d2;
      hits += Index(d2 <= r2);
    }
    for (Index h = 0; h < hits; ++h)
    {
      visit(this->Order[hit[h]], hitD2[h]);
    }
  }
}

template <typename Real>
template <typename RunVisitor>
void HashGrid<Real>::ForEachRun(const Real q[3], double radius, RunVisitor&& run) const
{
  if (this->Order.empty() || !(radius >= 0.0))
  {
    return;
  }
  // Cell range of the query box, clamped to the occupied cells so that a
  // radius larger than the whole data set stays cheap.
  std::array<std::int64_t, 3> lo, hi;
  for (int a = 0; a < 3; ++a)
  {
    const double l = std::floor((double(q[a]) - radius - this->Origin[a]) * this->InverseCellSize);
    const double h = std::floor((double(q[a]) + radius - this->Origin[a]) * this->InverseCellSize);
    if (h < 0.0 || l > double(this->MaxCell[a]))
    {
      return; // the query box misses every point
    }
    lo[a] = l < 0.0 ? 0 : std::int64_t(l);
    hi[a] = h > double(this->MaxCell[a]) ? this->MaxCell[a] : std::int64_t(h);
  }
  const double rangeCells =
    double(hi[0] - lo[0] + 1) * double(hi[1] - lo[1] + 1) * double(hi[2] - lo[2] + 1);
  if (rangeCells > double(this->CellKeys.size()))
  {
    // Fewer non-empty cells than cells in the range: scan the non-empty ones.
    const Key mask = (Key(1) << AxisBits) - 1;
    for (std::uint32_t c = 0; c < this->CellKeys.size(); ++c)
    {
      const Key key = this->CellKeys[c];
      const std::int64_t i = std::int64_t(key & mask);
      const std::int64_t j = std::int64_t((key >> AxisBits) & mask);
      const std::int64_t k = std::int64_t(key >> (2 * AxisBits));
      if (i >= lo[0] && i <= hi[0] && j >= lo[1] && j <= hi[1] && k >= lo[2] && k <= hi[2])
      {
        run(this->CellStart[c], this->CellStart[c + 1]);
      }
    }
    return;
  }
  // Queries in the points' sorted order mostly repeat the last box: its
  // runs are kept per thread. A query made from inside another's visitor
  // finds the kept box busy and makes its own.
  BoxRuns& kept = KeptBox();
  BoxRuns own;
  BoxRuns& box = kept.Busy ? own : kept;
  if (&box == &own || box.Build != this->BuildId || box.Low != lo || box.High != hi)
  {
    this->FindRuns(lo, hi, box);
  }
  struct Walking // busy until the walk ends, also when a visitor throws
  {
    bool& Busy;
    ~Walking() { this->Busy = false; }
  };
  box.Busy = true;
  const Walking walking{ box.Busy };
  for (const auto& r : box.Runs)
  {
    run(r.first, r.second);
  }
}

template <typename Real>
template <typename Visitor>
void HashGrid<Real>::ForEachInRadius(const Real q[3], double radius, Visitor&& visit) const
{
  if (!(radius >= 0.0))
  {
    return;
  }
  const double r2 = radius * radius;
  this->ForEachRun(
    q, radius, [&](Index begin, Index end) { this->VisitPoints(begin, end, q, r2, visit); });
}

template <typename Real>
template <typename Less>
std::vector<typename HashGrid<Real>::Index> HashGrid<Real>::AdoptSortedOrder(Less less)
{
  const std::size_t n = this->Order.size();
  LargeVector<Real> xyz(3 * n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, this->CellKeys.size()),
    [&](const tbb::blocked_range<std::size_t>& cells)
    {
      for (std::size_t c = cells.begin(); c < cells.end(); ++c)
      {
        const auto begin = this->Order.begin() + this->CellStart[c];
        const auto end = this->Order.begin() + this->CellStart[c + 1];
        std::sort(begin, end, less);
        for (auto it = begin; it != end; ++it)
        {
          const std::size_t to = std::size_t(it - this->Order.begin());
          const std::size_t from = this->SortedPosition[*it];
          std::copy_n(&this->SortedXYZ[3 * from], 3, &xyz[3 * to]);
        }
      }
    });
  this->SortedXYZ.swap(xyz);
  std::vector<Index> previous(this->Order.begin(), this->Order.end());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n),
    [this](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t s = r.begin(); s < r.end(); ++s)
      {
        this->Order[s] = Index(s);
        this->SortedPosition[s] = Index(s);
      }
    });
  return previous;
}

extern template class HashGrid<float>;
extern template class HashGrid<double>;

} // namespace raysuite::fluid
