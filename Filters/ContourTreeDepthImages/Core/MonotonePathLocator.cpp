// SPDX-License-Identifier: BSD-3-Clause
#include "MonotonePathLocator.h"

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
  DownOffsets.assign(s + 1, 0);
  std::vector<std::uint32_t> offsets(s + 1, 0);
  for (std::size_t a = 0; a < na; ++a)
  {
    if (Low[a] >= High[a] || High[a] >= s)
      throw std::invalid_argument("superarc " + std::to_string(a) + " has invalid ends");
    ++DownOffsets[High[a] + 1];
    ++offsets[Low[a] + 1];
    ++offsets[High[a] + 1];
  }
  std::partial_sum(DownOffsets.begin(), DownOffsets.end(), DownOffsets.begin());
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  DownArcs.resize(na);
  std::vector<std::uint32_t> adjacency(2 * na), fillDown(DownOffsets.begin(), DownOffsets.end() - 1),
    fill(offsets.begin(), offsets.end() - 1);
  for (std::uint32_t a = 0; a < na; ++a)
  {
    DownArcs[fillDown[High[a]]++] = a;
    adjacency[fill[Low[a]]++] = a;
    adjacency[fill[High[a]]++] = a;
  }
  // Euler tour (iterative) for subtree tests.
  Parent.assign(s, UINT32_MAX);
  Enter.assign(s, 0);
  Leave.assign(s, 0);
  if (s == 0)
    return;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{ { 0u, offsets[0] } };
  std::vector<std::uint8_t> seen(s, 0);
  seen[0] = 1;
  std::uint32_t clock = 0;
  Enter[0] = clock++;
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
    Enter[u] = clock++;
    stack.emplace_back(u, offsets[u]);
  }
  if (clock != s)
    throw std::invalid_argument("contour tree is not connected");
}

bool MonotonePathLocator::Towards(std::uint32_t s, std::uint32_t a, std::uint32_t target) const
{
  // target: Supernode | node, or an arc (represented by its end further
  // from the root, which lies in the same subtrees as the arc's interior).
  std::uint32_t node;
  if (target & Supernode)
    node = target & ~Supernode;
  else
  {
    if (target == a)
      return true;
    node = Parent[Low[target]] == High[target] ? Low[target] : High[target];
  }
  const std::uint32_t u = Low[a] == s ? High[a] : Low[a];
  if (Parent[u] == s)
    return InSubtree(node, u);
  return !InSubtree(node, s);
}

std::uint32_t MonotonePathLocator::Locate(std::uint32_t upper, std::uint32_t lower, double value) const
{
  std::uint32_t at = upper;
  for (std::size_t guard = 0; guard <= Value.size(); ++guard)
  {
    if (at == lower)
      return at;
    std::uint32_t node;
    if (!(at & Supernode))
    {
      if (value >= Value[Low[at]])
        return at; // the value lies on this arc
      node = Low[at];
    }
    else
      node = at & ~Supernode;
    if (value >= Value[node] || (lower & Supernode && (lower & ~Supernode) == node))
      return Supernode | node;
    // Down the arc towards the lower corner.
    std::uint32_t next = UINT32_MAX;
    for (std::uint32_t k = DownOffsets[node]; k < DownOffsets[node + 1]; ++k)
      if (Towards(node, DownArcs[k], lower))
      {
        next = DownArcs[k];
        break;
      }
    if (next == UINT32_MAX)
      return Supernode | node; // lower is not below: the corners were not monotone
    at = next;
  }
  throw std::logic_error("monotone path walk did not end");
}

} // namespace raysuite::ctdi
