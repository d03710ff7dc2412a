// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// Disjoint sets with path halving and union by size (connected components
/// of the thick boundary, thesis 3.4.2).
class UnionFind
{
public:
  explicit UnionFind(std::size_t count);

  std::uint32_t Find(std::uint32_t i);
  void Union(std::uint32_t a, std::uint32_t b);

  /// Component id of every element, numbered 0, 1, ... in the order of each
  /// component's smallest element (deterministic, independent of the order
  /// of unions).
  std::vector<std::int32_t> Labels();

private:
  std::vector<std::uint32_t> Parent;
  std::vector<std::uint32_t> Size;
};

} // namespace raysuite::fluid
