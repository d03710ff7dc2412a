// SPDX-License-Identifier: BSD-3-Clause
#include "BranchDecomposition.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace raysuite::ctdi
{
namespace
{
constexpr std::uint32_t None = UINT32_MAX;

/// The tree as adjacency lists (compressed rows) rooted at supernode 0.
struct RootedTree
{
  std::vector<std::uint32_t> Offsets, Neighbors, Parent, Preorder;

  explicit RootedTree(const ContourTree& tree)
  {
    const std::size_t s = tree.Supernodes.size();
    Offsets.assign(s + 1, 0);
    for (const auto& a : tree.Superarcs)
    {
      ++Offsets[a.Low + 1];
      ++Offsets[a.High + 1];
    }
    std::partial_sum(Offsets.begin(), Offsets.end(), Offsets.begin());
    Neighbors.resize(Offsets[s]);
    std::vector<std::uint32_t> fill(Offsets.begin(), Offsets.end() - 1);
    for (const auto& a : tree.Superarcs)
    {
      Neighbors[fill[a.Low]++] = a.High;
      Neighbors[fill[a.High]++] = a.Low;
    }
    Parent.assign(s, None);
    Preorder.reserve(s);
    std::vector<std::uint32_t> stack{ 0 };
    std::vector<std::uint8_t> seen(s, 0);
    seen[0] = 1;
    while (!stack.empty())
    {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      Preorder.push_back(v);
      for (std::uint32_t k = Offsets[v]; k < Offsets[v + 1]; ++k)
        if (!seen[Neighbors[k]])
        {
          seen[Neighbors[k]] = 1;
          Parent[Neighbors[k]] = v;
          stack.push_back(Neighbors[k]);
        }
    }
    if (Preorder.size() != s)
      throw std::logic_error("contour tree is not connected");
  }
};

/// What makes a side of the tree a better continuation of a branch.
struct Side
{
  double Height;
  std::uint32_t Min, Max; // supernode indices (= vertex order)
  bool BetterThan(const Side& o) const
  {
    if (Height != o.Height)
      return Height > o.Height;
    if (Min != o.Min)
      return Min < o.Min;
    return Max > o.Max;
  }
};

/// Supernode ranges (indices = vertex order) of each rooted subtree and of
/// its complement, the rest of the tree.
struct Ranges
{
  std::vector<std::uint32_t> SubMin, SubMax, RestMin, RestMax;
};

Ranges SideRanges(const RootedTree& rooted, std::size_t s)
{
  Ranges r{ std::vector<std::uint32_t>(s), std::vector<std::uint32_t>(s),
    std::vector<std::uint32_t>(s, None), std::vector<std::uint32_t>(s, 0) };
  auto& subMin = r.SubMin;
  auto& subMax = r.SubMax;
  auto& restMin = r.RestMin;
  auto& restMax = r.RestMax;
  std::vector<std::uint8_t> hasRest(s, 0);
  for (std::size_t i = 0; i < s; ++i)
    subMin[i] = subMax[i] = std::uint32_t(i);
  for (std::size_t i = s; i-- > 1;)
  {
    const std::uint32_t v = rooted.Preorder[i], p = rooted.Parent[v];
    subMin[p] = std::min(subMin[p], subMin[v]);
    subMax[p] = std::max(subMax[p], subMax[v]);
  }
  std::vector<std::uint32_t> children;
  std::vector<std::uint32_t> prefixMin, prefixMax;
  for (std::uint32_t p : rooted.Preorder)
  {
    children.clear();
    for (std::uint32_t k = rooted.Offsets[p]; k < rooted.Offsets[p + 1]; ++k)
      if (rooted.Neighbors[k] != rooted.Parent[p])
        children.push_back(rooted.Neighbors[k]);
    // Rest of a child = rest of p, p itself and p's other children.
    std::uint32_t mn = p, mx = p;
    if (hasRest[p])
    {
      mn = std::min(mn, restMin[p]);
      mx = std::max(mx, restMax[p]);
    }
    const std::size_t k = children.size();
    prefixMin.assign(k + 1, mn);
    prefixMax.assign(k + 1, mx);
    for (std::size_t i = 0; i < k; ++i)
    {
      prefixMin[i + 1] = std::min(prefixMin[i], subMin[children[i]]);
      prefixMax[i + 1] = std::max(prefixMax[i], subMax[children[i]]);
    }
    std::uint32_t sufMin = None, sufMax = 0;
    for (std::size_t i = k; i-- > 0;)
    {
      const std::uint32_t c = children[i];
      restMin[c] = std::min(prefixMin[i], sufMin);
      restMax[c] = std::max(prefixMax[i], sufMax);
      hasRest[c] = 1;
      sufMin = std::min(sufMin, subMin[c]);
      sufMax = std::max(sufMax, subMax[c]);
    }
  }
  return r;
}

/// Best neighbour above and below every supernode (None: none there).
void BestNeighbours(const RootedTree& rooted, const Ranges& r, const std::vector<double>& value,
  std::vector<std::uint32_t>& bestUp, std::vector<std::uint32_t>& bestDown)
{
  const std::size_t s = value.size();
  const auto& subMin = r.SubMin;
  const auto& subMax = r.SubMax;
  const auto& restMin = r.RestMin;
  const auto& restMax = r.RestMax;
  bestUp.assign(s, None);
  bestDown.assign(s, None);
  for (std::uint32_t v = 0; v < s; ++v)
  {
    Side up{}, down{};
    for (std::uint32_t k = rooted.Offsets[v]; k < rooted.Offsets[v + 1]; ++k)
    {
      const std::uint32_t j = rooted.Neighbors[k];
      const bool child = rooted.Parent[j] == v;
      std::uint32_t mn = child ? subMin[j] : restMin[v];
      std::uint32_t mx = child ? subMax[j] : restMax[v];
      mn = std::min(mn, v);
      mx = std::max(mx, v);
      const Side side{ value[mx] - value[mn], mn, mx };
      std::uint32_t& best = j > v ? bestUp[v] : bestDown[v];
      Side& bestSide = j > v ? up : down;
      if (best == None || side.BetterThan(bestSide))
      {
        best = j;
        bestSide = side;
      }
    }
  }
}

/// Chains of mutual best neighbours are the branches: each supernode's
/// branch, and the branches (parents as positions, Volume its supernodes).
std::vector<Branch> Chains(const std::vector<std::uint32_t>& bestUp,
  const std::vector<std::uint32_t>& bestDown, std::vector<std::uint32_t>& supernodeBranch)
{
  const std::size_t s = bestUp.size();
  auto chainsUp = [&](std::uint32_t v) { return bestUp[v] != None && bestDown[bestUp[v]] == v; };
  supernodeBranch.assign(s, None);
  std::vector<Branch> branches;
  for (std::uint32_t v = 0; v < s; ++v)
  {
    if (bestDown[v] != None && bestUp[bestDown[v]] == v)
      continue; // not the bottom of its chain
    Branch b;
    const auto id = std::uint32_t(branches.size());
    std::uint32_t top = v;
    std::uint64_t nodes = 1;
    supernodeBranch[v] = id;
    while (chainsUp(top))
    {
      top = bestUp[top];
      supernodeBranch[top] = id;
      ++nodes;
    }
    const bool saddleAbove = bestUp[top] != None, saddleBelow = bestDown[v] != None;
    if (saddleAbove && saddleBelow)
      throw std::logic_error("branch decomposition found a branch between two saddles");
    b.ExtremumIsMaximum = !saddleAbove;
    b.Extremum = saddleAbove ? v : top;
    b.Saddle = saddleAbove ? bestUp[top] : (saddleBelow ? bestDown[v] : v);
    b.Parent = (saddleAbove || saddleBelow) ? 0 : -1; // fixed below
    b.Volume = nodes;
    branches.push_back(b);
  }
  for (auto& b : branches)
    if (b.Parent != -1)
      b.Parent = supernodeBranch[b.Saddle];

  return branches;
}

/// Each superarc's branch; the arcs' interior vertices added to its Volume.
void AssignArcs(const ContourTree& tree, const std::vector<std::uint32_t>& bestUp,
  const std::vector<std::uint32_t>& bestDown, BranchDecomposition& bd,
  std::vector<Branch>& branches)
{
  bd.SuperarcBranch.resize(tree.Superarcs.size());
  for (std::size_t a = 0; a < tree.Superarcs.size(); ++a)
  {
    const auto& arc = tree.Superarcs[a];
    std::uint32_t owner;
    if (bestUp[arc.Low] == arc.High)
      owner = bd.SupernodeBranch[arc.Low];
    else if (bestDown[arc.High] == arc.Low)
      owner = bd.SupernodeBranch[arc.High];
    else
      throw std::logic_error("superarc belongs to no branch");
    bd.SuperarcBranch[a] = owner;
    branches[owner].Volume += arc.Interior;
  }
}

/// Depths (parents first), saddle and extremum values, persistence.
void DepthsAndValues(std::vector<Branch>& branches, const std::vector<double>& value)
{
  const std::size_t nb = branches.size();
  std::vector<std::int32_t> depth(nb, -1);
  std::vector<std::uint32_t> path;
  for (std::uint32_t b = 0; b < nb; ++b)
  {
    std::uint32_t x = b;
    path.clear();
    while (depth[x] < 0 && branches[x].Parent != -1)
    {
      path.push_back(x);
      x = std::uint32_t(branches[x].Parent);
      if (path.size() > nb)
        throw std::logic_error("branch parents form a cycle");
    }
    if (depth[x] < 0)
      depth[x] = 0;
    for (std::size_t i = path.size(); i-- > 0;)
      depth[path[i]] = depth[i + 1 < path.size() ? path[i + 1] : x] + 1;
  }
  for (std::uint32_t b = 0; b < nb; ++b)
  {
    auto& br = branches[b];
    br.Depth = depth[b];
    br.SaddleValue = value[br.Saddle];
    br.ExtremumValue = value[br.Extremum];
    br.Persistence = std::abs(br.ExtremumValue - br.SaddleValue);
  }
}

/// Stable ids: the root first, then by persistence, depth, extremum;
/// branches, parents and the supernode and superarc maps renumbered.
void Renumber(const std::vector<Branch>& branches, BranchDecomposition& bd)
{
  const std::size_t nb = branches.size();
  std::vector<std::uint32_t> byId(nb);
  std::iota(byId.begin(), byId.end(), 0u);
  std::sort(byId.begin(), byId.end(),
    [&](std::uint32_t a, std::uint32_t b)
    {
      const Branch &x = branches[a], &y = branches[b];
      if ((x.Parent == -1) != (y.Parent == -1))
        return x.Parent == -1;
      if (x.Persistence != y.Persistence)
        return x.Persistence > y.Persistence;
      if (x.Depth != y.Depth)
        return x.Depth < y.Depth;
      return x.Extremum < y.Extremum;
    });
  std::vector<std::uint32_t> newId(nb);
  for (std::uint32_t i = 0; i < nb; ++i)
    newId[byId[i]] = i;
  bd.Branches.resize(nb);
  for (std::uint32_t b = 0; b < nb; ++b)
  {
    Branch br = branches[b];
    if (br.Parent != -1)
      br.Parent = newId[br.Parent];
    bd.Branches[newId[b]] = br;
  }
  for (auto& x : bd.SupernodeBranch)
    x = newId[x];
  for (auto& x : bd.SuperarcBranch)
    x = newId[x];
}

/// Subtree volumes, deepest first.
void SubtreeVolumes(BranchDecomposition& bd)
{
  const std::size_t nb = bd.Branches.size();
  std::vector<std::uint32_t> byDepth(nb);
  std::iota(byDepth.begin(), byDepth.end(), 0u);
  std::sort(byDepth.begin(), byDepth.end(),
    [&](std::uint32_t a, std::uint32_t b) { return bd.Branches[a].Depth > bd.Branches[b].Depth; });
  for (auto& b : bd.Branches)
    b.SubtreeVolume = b.Volume;
  for (std::uint32_t b : byDepth)
    if (bd.Branches[b].Parent != -1)
      bd.Branches[bd.Branches[b].Parent].SubtreeVolume += bd.Branches[b].SubtreeVolume;
}
} // namespace

BranchDecomposition BranchDecomposition::Compute(
  const ContourTree& tree, const std::vector<double>& value)
{
  const std::size_t s = tree.Supernodes.size();
  if (value.size() != s)
    throw std::invalid_argument("one value per supernode expected");
  if (s == 0)
    return {};
  if (tree.Superarcs.size() + 1 != s)
    throw std::logic_error("a contour tree has one superarc less than supernodes");
  const RootedTree rooted(tree);
  std::vector<std::uint32_t> bestUp, bestDown;
  BestNeighbours(rooted, SideRanges(rooted, s), value, bestUp, bestDown);
  BranchDecomposition bd;
  std::vector<Branch> branches = Chains(bestUp, bestDown, bd.SupernodeBranch);
  AssignArcs(tree, bestUp, bestDown, bd, branches);
  DepthsAndValues(branches, value);
  Renumber(branches, bd);
  SubtreeVolumes(bd);
  return bd;
}

} // namespace raysuite::ctdi
