// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BlockContourTree.h"
#include "BlockExchange.h"
#include "BranchDecomposition.h"
#include "BranchSimplification.h"
#include "ContourTree.h"
#include "GridTopology.h"
#include "VertexOrder.h"

#include <chrono>
#include <ctime>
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
  /// Seconds per step, in the order they ran: wall clock, and CPU time of
  /// the whole process (all its threads) over the same step.
  std::vector<std::pair<std::string, double>> StepSeconds;
  std::vector<double> StepCpuSeconds;

  /// progress(fraction, step name) is called between steps.
  using Progress = std::function<void(double, const char*)>;

  template <typename T>
  static ContourTreeSegmentation Compute(const T* values, const GridTopology& grid,
    const SimplificationOptions& options, const Progress& progress = {});

  /// The same segmentation for one rank's block of a distributed field:
  /// every rank calls it with its block; each ends with the global tree,
  /// branches and simplification (equal to one rank's) and the superarcs
  /// of its own vertices (VertexArc is indexed by the block's vertices).
  /// Throws std::invalid_argument on every rank when one rank's values are
  /// not finite.
  template <typename T>
  static ContourTreeSegmentation ComputeBlock(const T* values, const GridBlock& block,
    BlockExchange& exchange, const SimplificationOptions& options, const Progress& progress = {});
  BlockCounters Counters;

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
  void GlueBlock(const GridBlock& block, VertexOrder&& order, const BoundaryTrees::KeyOf& key,
    const BoundaryTrees::ValueOf& value, BlockExchange& exchange, const Progress& progress,
    std::chrono::steady_clock::time_point& since);
  void BuildTree(const GridTopology& grid, VertexOrder&& order, const Progress& progress);
  void Decompose(const SimplificationOptions& options, const Progress& progress);
  void Time(const char* step, std::chrono::steady_clock::time_point& since);
  std::clock_t CpuSince = std::clock();
};

template <typename T>
ContourTreeSegmentation ContourTreeSegmentation::Compute(const T* values, const GridTopology& grid,
  const SimplificationOptions& options, const Progress& progress)
{
  auto since = std::chrono::steady_clock::now();
  ContourTreeSegmentation s;
  if (progress)
    progress(0.0, "vertex order");
  VertexOrder order = VertexOrder::Compute(values, std::size_t(grid.VertexCount()));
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

template <typename T>
ContourTreeSegmentation ContourTreeSegmentation::ComputeBlock(const T* values,
  const GridBlock& block, BlockExchange& exchange, const SimplificationOptions& options,
  const Progress& progress)
{
  auto since = std::chrono::steady_clock::now();
  ContourTreeSegmentation s;
  if (progress)
    progress(0.0, "vertex order");
  VertexOrder order;
  std::string error;
  try
  {
    order = VertexOrder::Compute(values, std::size_t(block.VertexCount()));
  }
  catch (const std::invalid_argument& e)
  {
    error = e.what();
  }
  if (!exchange.AllSucceeded(error.empty()))
    throw std::invalid_argument(
      error.empty() ? "another rank's values are NaN or infinite" : error);
  s.Time("vertex order", since);
  const BoundaryTrees::KeyOf key = [values](std::uint32_t v)
  { return std::uint64_t(detail::OrderedBits(values[v])); };
  const BoundaryTrees::ValueOf value = [values](std::uint32_t v) { return double(values[v]); };
  s.GlueBlock(block, std::move(order), key, value, exchange, progress, since);
  s.Decompose(options, progress);
  return s;
}

} // namespace raysuite::ctdi
