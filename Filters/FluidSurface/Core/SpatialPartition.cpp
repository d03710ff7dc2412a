// SPDX-License-Identifier: BSD-3-Clause
#include "SpatialPartition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace raysuite::fluid
{

namespace
{
/// A box still to be split among domains [First, First + Count).
struct Node
{
  SpatialPartition::Box Box;
  int First = 0, Count = 1;
};

/// Where a node's cut on one axis may still lie: [Low, High), with Below of
/// the node's points (all ranks) under Low, Left under High and Total in
/// the node.
struct CutWindow
{
  double Low = 0.0, High = 0.0;
  std::uint64_t Below = 0, Left = 0, Total = 0;

  /// How far the cut is from the left domains' share, in points.
  double Imbalance(const Node& n) const
  {
    return std::abs(
      double(this->Left) - double(this->Total) * double(n.Count / 2) / double(n.Count));
  }
};

int BinOf(double v, double lo, double hi, int bins)
{
  const double u = hi > lo ? (v - lo) / (hi - lo) : 0.0;
  return std::clamp(int(std::floor(u * bins)), 0, bins - 1);
}

/// Narrows w to the bin in which the left domains' share of the points is
/// reached, from the summed histogram of the points in the window.
void Narrow(CutWindow& w, const Node& n, const std::uint64_t* histogram, int bins)
{
  const double target = double(w.Total) * double(n.Count / 2) / double(n.Count);
  const double width = (w.High - w.Low) / double(bins);
  std::uint64_t before = w.Below;
  for (int b = 0; b < bins; ++b)
  {
    if (double(before + histogram[b]) >= target || b == bins - 1)
    {
      w.Low += width * double(b);
      w.High = w.Low + width;
      w.Below = before;
      w.Left = before + histogram[b];
      return;
    }
    before += histogram[b];
  }
}

/// The cut of window w: its upper edge, or with no points at all an even
/// geometric split of the node.
double CutOf(const CutWindow& w, const Node& n, int axis)
{
  const double lo = n.Box[2 * axis], hi = n.Box[2 * axis + 1];
  return w.Total ? w.High : lo + (hi - lo) * double(n.Count / 2) / double(n.Count);
}

/// The weighted-median cut of every splitting node on every axis
/// (windows[3 k + axis]): a histogram over the node, then a second one
/// inside the chosen bin; every node's and axis' histogram summed over the
/// ranks in one reduction per pass.
std::vector<CutWindow> MedianCuts(const std::vector<Node>& nodes, const std::vector<int>& nodeOf,
  const double* xyz, const RankReduction& ranks, int bins)
{
  constexpr int Refinements = 2;
  std::vector<CutWindow> windows(3 * nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      windows[3 * k + std::size_t(a)].Low = nodes[k].Box[2 * a];
      windows[3 * k + std::size_t(a)].High = nodes[k].Box[2 * a + 1];
    }
  }
  const std::size_t width = std::size_t(bins);
  for (int pass = 0; pass < Refinements; ++pass)
  {
    std::vector<std::uint64_t> histograms(windows.size() * width, 0);
    for (std::size_t i = 0; i < nodeOf.size(); ++i)
    {
      const std::size_t k = std::size_t(nodeOf[i]);
      for (std::size_t a = 0; nodes[k].Count > 1 && a < 3; ++a)
      {
        const CutWindow& w = windows[3 * k + a];
        const double v = xyz[3 * i + a];
        // Points outside a narrowed window are counted in its Below already.
        if (pass == 0 || (v >= w.Low && v < w.High))
        {
          histograms[(3 * k + a) * width + std::size_t(BinOf(v, w.Low, w.High, bins))] += 1;
        }
      }
    }
    ranks.Sum(histograms);
    for (std::size_t c = 0; c < windows.size(); ++c)
    {
      if (nodes[c / 3].Count < 2)
      {
        continue;
      }
      if (pass == 0)
      {
        windows[c].Total =
          std::accumulate(&histograms[c * width], &histograms[c * width] + width, std::uint64_t(0));
      }
      Narrow(windows[c], nodes[c / 3], &histograms[c * width], bins);
    }
  }
  return windows;
}

/// For every splitting node and axis, how many points (all ranks) would
/// change rank if the node were cut there: a point on a rank of the left
/// half's domains that falls right of the cut, or the other way round.
std::vector<std::uint64_t> Movements(const std::vector<Node>& nodes,
  const std::vector<CutWindow>& windows, const std::vector<int>& nodeOf, const double* xyz,
  const RankReduction& ranks)
{
  std::vector<std::uint64_t> moved(windows.size(), 0);
  const int rank = ranks.GetRank();
  for (std::size_t i = 0; i < nodeOf.size(); ++i)
  {
    const std::size_t k = std::size_t(nodeOf[i]);
    const Node& n = nodes[k];
    const bool mineLeft = rank >= n.First && rank < n.First + n.Count / 2;
    for (int a = 0; n.Count > 1 && a < 3; ++a)
    {
      const bool left = xyz[3 * i + std::size_t(a)] < CutOf(windows[3 * k + std::size_t(a)], n, a);
      moved[3 * k + std::size_t(a)] += left != mineLeft;
    }
  }
  ranks.Sum(moved);
  return moved;
}

/// The axis to cut node k on: among the cuts that share the points out as
/// well as the best one (within 1% of the node's points), the one that
/// moves the fewest points between ranks (a split already in the data is
/// kept), and the longest axis among those within 5% of the fewest.
int ChooseAxis(const Node& n, const CutWindow* windows, const std::uint64_t* moved)
{
  const double total = double(windows[0].Total);
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
  {
    best = std::min(best, windows[a].Imbalance(n));
  }
  auto balanced = [&](int a) { return windows[a].Imbalance(n) <= best + 0.01 * total; };
  std::uint64_t fewest = std::numeric_limits<std::uint64_t>::max();
  for (int a = 0; a < 3; ++a)
  {
    fewest = balanced(a) ? std::min(fewest, moved[a]) : fewest;
  }
  int axis = -1;
  for (int a = 0; a < 3; ++a)
  {
    const bool near = balanced(a) && double(moved[a] - fewest) <= 0.05 * total;
    if (near &&
      (axis < 0 || n.Box[2 * a + 1] - n.Box[2 * a] > n.Box[2 * axis + 1] - n.Box[2 * axis]))
    {
      axis = a;
    }
  }
  return axis;
}
} // namespace

SpatialPartition SpatialPartition::Build(const double* xyz, std::size_t count, const Box& bounds,
  int domains, const RankReduction& ranks, int bins)
{
  domains = std::max(domains, 1);
  bins = std::max(bins, 2);
  std::vector<Node> nodes{ Node{ bounds, 0, domains } };
  std::vector<int> nodeOf(count, 0); // this rank's points: the node they are in
  // One level of the tree per pass: every node with more than one domain
  // is split in two.
  while (std::any_of(nodes.begin(), nodes.end(), [](const Node& n) { return n.Count > 1; }))
  {
    const std::vector<CutWindow> windows = MedianCuts(nodes, nodeOf, xyz, ranks, bins);
    const std::vector<std::uint64_t> moved = Movements(nodes, windows, nodeOf, xyz, ranks);
    std::vector<Node> next;
    std::vector<int> leftChild(nodes.size(), -1), axes(nodes.size(), 0);
    std::vector<double> cuts(nodes.size(), 0.0);
    for (std::size_t k = 0; k < nodes.size(); ++k)
    {
      const Node& n = nodes[k];
      leftChild[k] = int(next.size());
      if (n.Count == 1)
      {
        next.push_back(n);
        continue;
      }
      const int axis = axes[k] = ChooseAxis(n, &windows[3 * k], &moved[3 * k]);
      cuts[k] = CutOf(windows[3 * k + std::size_t(axis)], n, axis);
      Node left = n, right = n;
      left.Count = n.Count / 2;
      right.First = n.First + left.Count;
      right.Count = n.Count - left.Count;
      left.Box[2 * axis + 1] = cuts[k];
      right.Box[2 * axis] = cuts[k];
      next.push_back(left);
      next.push_back(right);
    }
    for (std::size_t i = 0; i < count; ++i)
    {
      const std::size_t k = std::size_t(nodeOf[i]);
      const bool right = nodes[k].Count > 1 && xyz[3 * i + std::size_t(axes[k])] >= cuts[k];
      nodeOf[i] = leftChild[k] + (right ? 1 : 0);
    }
    nodes.swap(next);
  }
  SpatialPartition p;
  p.Boxes.resize(std::size_t(domains));
  for (const Node& n : nodes)
  {
    p.Boxes[std::size_t(n.First)] = n.Box;
  }
  return p;
}

bool SpatialPartition::Clip(
  const Box& box, const double o[3], const double d[3], double& t0, double& t1)
{
  for (int a = 0; a < 3; ++a)
  {
    const double lo = box[2 * a], hi = box[2 * a + 1];
    if (d[a] == 0.0)
    {
      if (o[a] < lo || o[a] > hi)
      {
        return false;
      }
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

} // namespace raysuite::fluid
