// SPDX-License-Identifier: BSD-3-Clause
#include "vtkGhostComponentMerge.h"

#include "Core/UnionFind.h"
#include "vtkControllerAllToAll.h"

#include "vtkMultiProcessController.h"

#include <algorithm>
#include <cstring>
#include <map>

namespace
{
// A component of one rank: rank and label in one exact double (< 2^53).
double NodeOf(int rank, std::int32_t label)
{
  return double(rank) * 2147483648.0 + double(label);
}

// Per node: the node, then its smallest key (cell in two 32-bit halves, data).
constexpr std::size_t KeyFields = 11;
} // namespace

vtkGhostComponentMerge::vtkGhostComponentMerge(vtkMultiProcessController* controller,
  std::vector<std::vector<std::size_t>> lent, std::vector<std::size_t> ghostOffsets)
  : Controller(controller)
  , Lent(std::move(lent))
  , GhostOffsets(std::move(ghostOffsets))
{
}

std::vector<std::int32_t> vtkGhostComponentMerge::OwnersLabels(
  const std::vector<std::int32_t>& label) const
{
  std::vector<std::vector<double>> out(this->Lent.size());
  for (std::size_t r = 0; r < this->Lent.size(); ++r)
  {
    for (const std::size_t i : this->Lent[r])
    {
      out[r].push_back(double(label[i]));
    }
  }
  std::vector<int> offsets;
  std::uint64_t moved = 0;
  const std::vector<double> back =
    vtkControllerAllToAll::Exchange(this->Controller, out, offsets, moved);
  return std::vector<std::int32_t>(back.begin(), back.end());
}

std::vector<double> vtkGhostComponentMerge::AllGathered(const std::vector<double>& mine) const
{
  const std::size_t ranks = std::size_t(this->Controller->GetNumberOfProcesses());
  const vtkIdType length = vtkIdType(mine.size());
  std::vector<vtkIdType> lengths(ranks), offsets(ranks, 0);
  this->Controller->AllGather(&length, lengths.data(), 1);
  for (std::size_t r = 1; r < ranks; ++r)
  {
    offsets[r] = offsets[r - 1] + lengths[r - 1];
  }
  std::vector<double> all(std::size_t(offsets.back() + lengths.back()));
  this->Controller->AllGatherV(mine.data(), all.data(), length, lengths.data(), offsets.data());
  return all;
}

std::vector<std::int32_t> vtkGhostComponentMerge::Merge(const std::vector<std::int32_t>& label,
  const std::vector<raysuite::fluid::ParticleOrderKey>& first, std::size_t& count) const
{
  const int me = this->Controller->GetLocalProcessId();
  // Edges: a ghost's component here and its owner's component.
  const std::vector<std::int32_t> owners = this->OwnersLabels(label);
  std::vector<double> edges;
  for (std::size_t s = 0; s + 1 < this->GhostOffsets.size(); ++s)
  {
    for (std::size_t g = this->GhostOffsets[s]; g < this->GhostOffsets[s + 1]; ++g)
    {
      const std::int32_t theirs = owners[g - this->GhostOffsets[0]];
      if (label[g] >= 0 && theirs >= 0)
      {
        edges.push_back(NodeOf(me, label[g]));
        edges.push_back(NodeOf(int(s), theirs));
      }
    }
  }
  // Nodes: every rank's components with their smallest own keys.
  std::vector<double> nodes;
  for (std::size_t c = 0; c < first.size(); ++c)
  {
    nodes.push_back(NodeOf(me, std::int32_t(c)));
    nodes.push_back(double(first[c].Cell >> 32));
    nodes.push_back(double(first[c].Cell & 0xFFFFFFFFULL));
    nodes.insert(nodes.end(), first[c].Data.begin(), first[c].Data.end());
  }
  const std::vector<double> allEdges = this->AllGathered(edges),
                            allNodes = this->AllGathered(nodes);

  // One union-find over every rank's components.
  std::map<double, std::uint32_t> index;
  std::vector<raysuite::fluid::ParticleOrderKey> keys;
  for (std::size_t k = 0; k < allNodes.size(); k += KeyFields)
  {
    index.emplace(allNodes[k], std::uint32_t(keys.size()));
    raysuite::fluid::ParticleOrderKey key;
    key.Cell = (std::uint64_t(allNodes[k + 1]) << 32) | std::uint64_t(allNodes[k + 2]);
    std::copy_n(&allNodes[k + 3], 8, key.Data.begin());
    keys.push_back(key);
  }
  raysuite::fluid::UnionFind sets(keys.size());
  for (std::size_t e = 0; e < allEdges.size(); e += 2)
  {
    sets.Union(index.at(allEdges[e]), index.at(allEdges[e + 1]));
  }
  // Numbered by each set's smallest key, as one rank numbers them.
  std::vector<raysuite::fluid::ParticleOrderKey> smallest(keys.size());
  for (std::uint32_t k = 0; k < keys.size(); ++k)
  {
    auto& s = smallest[sets.Find(k)];
    s = std::min(s, keys[k]);
  }
  std::vector<std::pair<raysuite::fluid::ParticleOrderKey, std::uint32_t>> roots;
  for (std::uint32_t k = 0; k < keys.size(); ++k)
  {
    if (sets.Find(k) == k)
    {
      roots.emplace_back(smallest[k], k);
    }
  }
  std::sort(roots.begin(), roots.end(),
    [](const auto& a, const auto& b)
    { return a.first < b.first || (!(b.first < a.first) && a.second < b.second); });
  std::vector<std::int32_t> number(keys.size(), -1);
  for (std::size_t r = 0; r < roots.size(); ++r)
  {
    number[roots[r].second] = std::int32_t(r);
  }
  count = roots.size();
  std::vector<std::int32_t> out(label.size(), -1);
  for (std::size_t i = 0; i < label.size(); ++i)
  {
    if (label[i] >= 0)
    {
      out[i] = number[sets.Find(index.at(NodeOf(me, label[i])))];
    }
  }
  return out;
}
