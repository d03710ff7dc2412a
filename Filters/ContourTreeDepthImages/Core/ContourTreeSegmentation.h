// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BranchDecomposition.h"
#include "BranchSimplification.h"
#include "ContourTree.h"
#include "GridTopology.h"
#include "VertexOrder.h"

#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace raysuite::ctdi
{

/// The whole segmentation of thesis 4.4 for one scalar field on a grid:
/// vertex order, contour tree, branch decomposition and simplification.
/// Callable from simulation code (no VTK).
struct ContourTreeSegmentation
{
  ContourTree Tree;
  std::vector<double> SupernodeValues;
  BranchDecomposition Decomposition;
  BranchSimplification Simplification;
  double ValueMin = 0, ValueMax = 0;
  /// Seconds per step, in the order they ran.
  std::vector<std::pair<std::string, double>> StepSeconds;

  /// progress(fraction, step name) is called between steps.
  using Progress = std::function<void(double, const char*)>;

  template <typename T>
  static ContourTreeSegmentation Compute(const T* values, const GridTopology& grid,
    const SimplificationOptions& options, const Progress& progress = {});

  /// Branch id of a vertex before and after simplification.
  std::uint32_t UnsimplifiedBranch(std::uint32_t vertex) const
  {
    return Decomposition.BranchOf(Tree.VertexArc[vertex]);
  }
  std::uint32_t SimplifiedBranch(std::uint32_t vertex) const
  {
    return Simplification.Representative[UnsimplifiedBranch(vertex)];
  }
  /// Superarc a vertex lies on; a supernode reports the superarc through
  /// which its own branch continues (or any incident one).
  std::uint32_t ArcOf(std::uint32_t vertex) const
  {
    const std::uint32_t a = Tree.VertexArc[vertex];
    return (a & ContourTree::SupernodeFlag) ? SupernodeArc[a & ~ContourTree::SupernodeFlag] : a;
  }

  /// Re-runs only the simplification (e.g. with other options).
  void Simplify(const SimplificationOptions& options);
  std::vector<BranchSummary> Summaries() const;

private:
  std::vector<std::uint32_t> SupernodeArc;
  void BuildTree(const GridTopology& grid, VertexOrder&& order, const Progress& progress);
  void Decompose(const SimplificationOptions& options, const Progress& progress);
  void Time(const char* step, std::chrono::steady_clock::time_point& since);
};

template <typename T>
ContourTreeSegmentation ContourTreeSegmentation::Compute(const T* values, const GridTopology& grid,
  const SimplificationOptions& options, const Progress& progress)
{
  auto since = std::chrono::steady_clock::now();
  if (progress)
    progress(0.0, "vertex order");
  VertexOrder order = VertexOrder::Compute(values, std::size_t(grid.VertexCount()));
  ContourTreeSegmentation s;
  s.ValueMin = double(values[order.Sorted.front()]);
  s.ValueMax = double(values[order.Sorted.back()]);
  s.Time("vertex order", since);
  s.BuildTree(grid, std::move(order), progress);
  s.SupernodeValues.resize(s.Tree.Supernodes.size());
  for (std::size_t i = 0; i < s.Tree.Supernodes.size(); ++i)
    s.SupernodeValues[i] = double(values[s.Tree.Supernodes[i]]);
  s.Decompose(options, progress);
  return s;
}

} // namespace raysuite::ctdi
