// SPDX-License-Identifier: BSD-3-Clause
#include "MonotonePathLocator.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace raysuite::ctdi
{

MonotonePathLocator::MonotonePathLocator(std::vector<double> supernodeValues,
  const std::vector<std::uint32_t>& low, const std::vector<std::uint32_t>& high)
  : Value(std::move(supernodeValues))
  , Low(low)
  , High(high)
{
  const std::size_t s = Value.size(), na = Low.size();
  if (High.size() != na || (s > 0 && na + 1 != s))
    throw std::invalid_argument("a contour tree needs one superarc less than supernodes");
  std::vector<std::uint32_t> offsets(s + 1, 0);
  for (std::size_t a = 0; a < na; ++a)
  {
    if (Low[a] >= High[a] || High[a] >= s)
      throw std::invalid_argument("superarc " + std::to_string(a) + " has invalid ends");
    ++offsets[Low[a] + 1];
    ++offsets[High[a] + 1];
  }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<std::uint32_t> adjacency(2 * na), fill(offsets.begin(), offsets.end() - 1);
  for (std::uint32_t a = 0; a < na; ++a)
  {
    adjacency[fill[Low[a]]++] = a;
    adjacency[fill[High[a]]++] = a;
  }
  // Euler tour (iterative): children are entered in adjacency order.
  Parent.assign(s, UINT32_MAX);
  ParentArc.assign(s, UINT32_MAX);
  Enter.assign(s, 0);
  Leave.assign(s, 0);
  ChildOffsets.assign(s + 1, 0);
  if (s == 0)
    return;
  std::vector<std::uint32_t> preorder;
  preorder.reserve(s);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{ { 0u, offsets[0] } };
  std::vector<std::uint8_t> seen(s, 0);
  seen[0] = 1;
  std::uint32_t clock = 0;
  Enter[0] = clock++;
  preorder.push_back(0);
  while (!stack.empty())
  {
    auto& [v, k] = stack.back();
    if (k == offsets[v + 1])
    {
      Leave[v] = clock;
      stack.pop_back();
      continue;
    }
    const std::uint32_t a = adjacency[k++];
    const std::uint32_t u = Low[a] == v ? High[a] : Low[a];
    if (seen[u])
      continue;
    seen[u] = 1;
    Parent[u] = v;
    ParentArc[u] = a;
    Enter[u] = clock++;
    preorder.push_back(u);
    stack.emplace_back(u, offsets[u]);
  }
  if (clock != s)
    throw std::invalid_argument("contour tree is not connected");
  for (std::uint32_t u = 1; u < s; ++u)
    ++ChildOffsets[Parent[u] + 1];
  std::partial_sum(ChildOffsets.begin(), ChildOffsets.end(), ChildOffsets.begin());
  Children.resize(s - 1);
  std::vector<std::uint32_t> next(ChildOffsets.begin(), ChildOffsets.end() - 1);
  for (std::uint32_t u : preorder) // tour order: each child list sorted by Enter
    if (u != 0)
      Children[next[Parent[u]]++] = u;
}

std::uint32_t MonotonePathLocator::Towards(std::uint32_t s, std::uint32_t target) const
{
  if (target == s)
    return UINT32_MAX;
  if (!InSubtree(target, s))
    return ParentArc[s];
  // The child whose tour interval holds the target.
  const auto first = Children.begin() + ChildOffsets[s],
             last = Children.begin() + ChildOffsets[s + 1];
  auto it = std::upper_bound(first, last, Enter[target],
    [this](std::uint32_t enter, std::uint32_t child) { return enter < Enter[child]; });
  return ParentArc[*(it - 1)];
}

std::uint32_t MonotonePathLocator::Locate(std::uint32_t from, std::uint32_t to, double value,
  const std::uint32_t* arcRegion, const std::uint32_t* nodeRegion, std::uint32_t lowerRegion) const
{
  // The end position as a node: an arc by its end further from the root,
  // which lies in the same subtrees as the arc's interior.
  const bool toArc = !(to & Supernode);
  const std::uint32_t target =
    toArc ? (Parent[Low[to]] == High[to] ? Low[to] : High[to]) : to & ~Supernode;
  std::uint32_t at = from;
  for (std::size_t guard = 0; guard <= Value.size(); ++guard)
  {
    if (at == to)
      return at;
    std::uint32_t node;
    if (!(at & Supernode))
    {
      if (value >= Value[Low[at]])
        return at; // the value lies on this arc
      if (arcRegion && arcRegion[at] == lowerRegion)
        return to;
      node = Low[at];
    }
    else
      node = at & ~Supernode;
    if (value >= Value[node])
      return Supernode | node;
    if (nodeRegion && nodeRegion[node] == lowerRegion)
      return to;
    std::uint32_t next = Towards(node, target);
    if (next == UINT32_MAX)
    {
      // At the target node: the end is this node, or its arc to the parent.
      if (!toArc)
        return Supernode | node;
      next = to;
    }
    if (High[next] != node)
      return Supernode | node; // the path rises here: the corners were not monotone
    at = next;
  }
  throw std::logic_error("monotone path walk did not end");
}

} // namespace raysuite::ctdi
