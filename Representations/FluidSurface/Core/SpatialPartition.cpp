// SPDX-License-Identifier: BSD-3-Clause
#include "SpatialPartition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace raysuite
{

namespace
{
/// A box still to be split among domains [First, First + Count).
struct Node
{
  SpatialPartition::Box Box;
  int First = 0, Count = 1;
  int Axis = 0;
};

int LongestAxis(const SpatialPartition::Box& b)
{
  int axis = 0;
  for (int a = 1; a < 3; ++a)
  {
    if (b[2 * a + 1] - b[2 * a] > b[2 * axis + 1] - b[2 * axis])
    {
      axis = a;
    }
  }
  return axis;
}

int BinOf(double v, double lo, double hi, int bins)
{
  const double u = hi > lo ? (v - lo) / (hi - lo) : 0.0;
  return std::clamp(int(std::floor(u * bins)), 0, bins - 1);
}

/// Where a node's cut may still lie along its axis: [Low, High), with
/// Below of the node's points (all ranks) under Low.
struct CutWindow
{
  double Low = 0.0, High = 0.0;
  std::uint64_t Below = 0, Total = 0;
};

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
      return;
    }
    before += histogram[b];
  }
}
} // namespace

SpatialPartition SpatialPartition::Build(const double* xyz, std::size_t count, const Box& bounds,
  int domains, const RankReduction& ranks, int bins)
{
  domains = std::max(domains, 1);
  bins = std::max(bins, 2);
  std::vector<Node> nodes{ Node{ bounds, 0, domains, LongestAxis(bounds) } };
  std::vector<int> nodeOf(count, 0); // this rank's points: the node they are in
  // One level of the tree per pass: every node with more than one domain
  // is split, all of the level's histograms summed in one reduction; a
  // second histogram inside the chosen bin places the cut finer.
  constexpr int Refinements = 2;
  for (bool splitting = domains > 1; splitting;)
  {
    const std::size_t width = std::size_t(bins);
    std::vector<CutWindow> windows(nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k)
    {
      windows[k].Low = nodes[k].Box[2 * nodes[k].Axis];
      windows[k].High = nodes[k].Box[2 * nodes[k].Axis + 1];
    }
    for (int pass = 0; pass < Refinements; ++pass)
    {
      std::vector<std::uint64_t> histograms(nodes.size() * width, 0);
      for (std::size_t i = 0; i < count; ++i)
      {
        const std::size_t k = std::size_t(nodeOf[i]);
        const Node& n = nodes[k];
        const double v = xyz[3 * i + n.Axis];
        // Points outside a narrowed window are counted in its Below already.
        if (n.Count > 1 && (pass == 0 || (v >= windows[k].Low && v < windows[k].High)))
        {
          histograms[k * width + std::size_t(BinOf(v, windows[k].Low, windows[k].High, bins))] += 1;
        }
      }
      ranks.Sum(histograms);
      for (std::size_t k = 0; k < nodes.size(); ++k)
      {
        if (nodes[k].Count > 1)
        {
          if (pass == 0)
          {
            for (std::size_t b = 0; b < width; ++b)
            {
              windows[k].Total += histograms[k * width + b];
            }
          }
          Narrow(windows[k], nodes[k], &histograms[k * width], bins);
        }
      }
    }
    std::vector<Node> next;
    std::vector<int> leftChild(nodes.size(), -1);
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
      const double lo = n.Box[2 * n.Axis], hi = n.Box[2 * n.Axis + 1];
      // No points at all: an even geometric split.
      cuts[k] = windows[k].Total ? windows[k].High : lo + (hi - lo) * double(n.Count / 2) / double(n.Count);
      Node left = n, right = n;
      left.Count = n.Count / 2;
      right.First = n.First + left.Count;
      right.Count = n.Count - left.Count;
      left.Box[2 * n.Axis + 1] = cuts[k];
      right.Box[2 * n.Axis] = cuts[k];
      left.Axis = LongestAxis(left.Box);
      right.Axis = LongestAxis(right.Box);
      next.push_back(left);
      next.push_back(right);
    }
    for (std::size_t i = 0; i < count; ++i)
    {
      const std::size_t k = std::size_t(nodeOf[i]);
      const Node& n = nodes[k];
      nodeOf[i] = leftChild[k] + (n.Count > 1 && xyz[3 * i + n.Axis] >= cuts[k] ? 1 : 0);
    }
    nodes.swap(next);
    splitting = std::any_of(nodes.begin(), nodes.end(), [](const Node& n) { return n.Count > 1; });
  }
  SpatialPartition p;
  p.Boxes.resize(std::size_t(domains));
  for (const Node& n : nodes)
  {
    p.Boxes[std::size_t(n.First)] = n.Box;
  }
  return p;
}

bool SpatialPartition::Clip(const Box& box, const double o[3], const double d[3], double& t0, double& t1)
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

} // namespace raysuite
