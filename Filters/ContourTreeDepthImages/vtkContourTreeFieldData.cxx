// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeFieldData.h"

#include "Core/ContourTreeSegmentation.h"
#include "vtkArrayColumn.h"

#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkStringArray.h"
#include "vtkTypeUInt32Array.h"

#include <unordered_map>

vtkStandardNewMacro(vtkContourTreeFieldData);

using raysuite::ctdi::ContourTree;
using raysuite::ctdi::ContourTreeSegmentation;

namespace
{

/// A field array's values, checked to exist with the expected length.
bool Read(
  vtkFieldData* fd, const char* name, std::size_t n, std::vector<double>& out, std::string& error)
{
  vtkDataArray* a = fd->GetArray(name);
  if (!a || a->GetNumberOfComponents() != 1 ||
    (n != std::size_t(-1) && std::size_t(a->GetNumberOfTuples()) != n))
  {
    if (error.empty())
      error = std::string("field array ") + name + (a ? " has the wrong size" : " is missing");
    return false;
  }
  const auto range = vtk::DataArrayValueRange<1>(a);
  out.assign(range.begin(), range.end());
  return true;
}
} // namespace

std::vector<vtkSmartPointer<vtkAbstractArray>> vtkContourTreeFieldData::BranchColumns(
  const ContourTreeSegmentation& s)
{
  const auto& branches = s.Decomposition.Branches;
  const std::size_t nb = branches.size();
  const auto& nodes = s.Tree.Supernodes;
  return {
    vtkArrayColumn<vtkIdTypeArray>("BranchId", nb, [](std::size_t b) { return vtkIdType(b); }),
    vtkArrayColumn<vtkIdTypeArray>(
      "Parent", nb, [&](std::size_t b) { return vtkIdType(branches[b].Parent); }),
    vtkArrayColumn<vtkIdTypeArray>(
      "SaddleVertex", nb, [&](std::size_t b) { return vtkIdType(nodes[branches[b].Saddle]); }),
    vtkArrayColumn<vtkDoubleArray>(
      "SaddleValue", nb, [&](std::size_t b) { return branches[b].SaddleValue; }),
    vtkArrayColumn<vtkIdTypeArray>(
      "ExtremumVertex", nb, [&](std::size_t b) { return vtkIdType(nodes[branches[b].Extremum]); }),
    vtkArrayColumn<vtkDoubleArray>(
      "ExtremumValue", nb, [&](std::size_t b) { return branches[b].ExtremumValue; }),
    vtkArrayColumn<vtkIntArray>(
      "ExtremumIsMaximum", nb, [&](std::size_t b) { return int(branches[b].ExtremumIsMaximum); }),
    vtkArrayColumn<vtkDoubleArray>(
      "Persistence", nb, [&](std::size_t b) { return branches[b].Persistence; }),
    vtkArrayColumn<vtkIdTypeArray>(
      "Volume", nb, [&](std::size_t b) { return vtkIdType(branches[b].Volume); }),
    vtkArrayColumn<vtkIdTypeArray>(
      "SubtreeVolume", nb, [&](std::size_t b) { return vtkIdType(branches[b].SubtreeVolume); }),
    vtkArrayColumn<vtkIntArray>("Depth", nb, [&](std::size_t b) { return branches[b].Depth; }),
    vtkArrayColumn<vtkIntArray>(
      "Kept", nb, [&](std::size_t b) { return int(s.Simplification.Kept[b]); }),
    vtkArrayColumn<vtkIdTypeArray>("SimplifiedBranchId", nb,
      [&](std::size_t b) { return vtkIdType(s.Simplification.Representative[b]); }),
  };
}

void vtkContourTreeFieldData::Store(
  const ContourTreeSegmentation& s, const std::string& scalars, vtkFieldData* fd)
{
  const std::size_t ns = s.Tree.Supernodes.size(), na = s.Tree.Superarcs.size();
  fd->AddArray(vtkArrayColumn<vtkTypeUInt32Array>(
    "ContourTreeSupernodes", ns, [&](std::size_t i) { return s.Tree.Supernodes[i]; }));
  fd->AddArray(vtkArrayColumn<vtkDoubleArray>(
    "ContourTreeSupernodeValues", ns, [&](std::size_t i) { return s.SupernodeValues[i]; }));
  fd->AddArray(vtkArrayColumn<vtkTypeUInt32Array>("ContourTreeSupernodeBranch", ns,
    [&](std::size_t i) { return s.Decomposition.SupernodeBranch[i]; }));
  fd->AddArray(vtkArrayColumn<vtkTypeUInt32Array>(
    "ContourTreeSuperarcLow", na, [&](std::size_t a) { return s.Tree.Superarcs[a].Low; }));
  fd->AddArray(vtkArrayColumn<vtkTypeUInt32Array>(
    "ContourTreeSuperarcHigh", na, [&](std::size_t a) { return s.Tree.Superarcs[a].High; }));
  fd->AddArray(vtkArrayColumn<vtkTypeUInt32Array>("ContourTreeSuperarcBranch", na,
    [&](std::size_t a) { return s.Decomposition.SuperarcBranch[a]; }));
  for (const auto& column : BranchColumns(s))
  {
    column->SetName((std::string("Branch") + column->GetName()).c_str());
    fd->AddArray(column);
  }
  auto steps = vtkSmartPointer<vtkStringArray>::New();
  steps->SetName("ContourTreeSteps");
  auto seconds = vtkSmartPointer<vtkDoubleArray>::New();
  seconds->SetName("ContourTreeSeconds");
  for (const auto& [name, t] : s.StepSeconds)
  {
    steps->InsertNextValue(name);
    seconds->InsertNextValue(t);
  }
  fd->AddArray(steps);
  fd->AddArray(seconds);
  auto name = vtkSmartPointer<vtkStringArray>::New();
  name->SetName("ContourTreeScalars");
  name->InsertNextValue(scalars);
  fd->AddArray(name);
  auto range = vtkSmartPointer<vtkDoubleArray>::New();
  range->SetName("ContourTreeValueRange");
  range->InsertNextValue(s.ValueMin);
  range->InsertNextValue(s.ValueMax);
  fd->AddArray(range);
}

std::string vtkContourTreeFieldData::Load(
  vtkFieldData* fd, vtkDataArray* arcIds, ContourTreeSegmentation& s)
{
  return LoadTree(fd, arcIds, nullptr, s);
}

std::string vtkContourTreeFieldData::LoadBlock(vtkFieldData* fd, vtkDataArray* arcIds,
  const int pieceExtent[6], const int blockExtent[6], const int wholeExtent[6],
  ContourTreeSegmentation& s)
{
  BlockExtents extents;
  for (int i = 0; i < 6; ++i)
  {
    extents.Piece[i] = pieceExtent[i];
    extents.Block[i] = blockExtent[i];
    extents.Whole[i] = wholeExtent[i];
  }
  return LoadTree(fd, arcIds, &extents, s);
}

std::string vtkContourTreeFieldData::LoadTree(
  vtkFieldData* fd, vtkDataArray* arcIds, const BlockExtents* block, ContourTreeSegmentation& s)
{
  std::string error;
  std::vector<double> nodes, values, nodeBranch, low, high, arcBranch;
  if (!fd || !Read(fd, "ContourTreeSupernodes", std::size_t(-1), nodes, error))
    return error.empty() ? "no contour tree in the field data" : error;
  const std::size_t ns = nodes.size();
  std::vector<double> range;
  Read(fd, "ContourTreeSupernodeValues", ns, values, error);
  Read(fd, "ContourTreeSupernodeBranch", ns, nodeBranch, error);
  Read(fd, "ContourTreeSuperarcLow", ns ? ns - 1 : 0, low, error);
  Read(fd, "ContourTreeSuperarcHigh", ns ? ns - 1 : 0, high, error);
  Read(fd, "ContourTreeSuperarcBranch", ns ? ns - 1 : 0, arcBranch, error);
  Read(fd, "ContourTreeValueRange", 2, range, error);
  std::vector<double> parent, saddle, saddleValue, extremum, extremumValue, isMax, persistence,
    volume, subtree, depth, kept, simplified;
  vtkDataArray* ids = fd->GetArray("BranchBranchId");
  const std::size_t nb = ids ? std::size_t(ids->GetNumberOfTuples()) : 0;
  for (auto [name, out] : std::initializer_list<std::pair<const char*, std::vector<double>*>>{
         { "BranchParent", &parent }, { "BranchSaddleVertex", &saddle },
         { "BranchSaddleValue", &saddleValue }, { "BranchExtremumVertex", &extremum },
         { "BranchExtremumValue", &extremumValue }, { "BranchExtremumIsMaximum", &isMax },
         { "BranchPersistence", &persistence }, { "BranchVolume", &volume },
         { "BranchSubtreeVolume", &subtree }, { "BranchDepth", &depth }, { "BranchKept", &kept },
         { "BranchSimplifiedBranchId", &simplified } })
    Read(fd, name, nb, *out, error);
  if (!error.empty())
    return error;
  bool emptyBlock = false;
  if (block)
    for (int a = 0; a < 3; ++a)
      emptyBlock = emptyBlock || block->Block[2 * a + 1] < block->Block[2 * a];
  if (!emptyBlock && (!arcIds || std::size_t(arcIds->GetNumberOfTuples()) == 0))
    return "the ArcId point array is missing";

  // Supernode index of a vertex, for the branches' saddles and extrema.
  std::unordered_map<std::uint32_t, std::uint32_t> nodeOf;
  s.Tree.Supernodes.resize(ns);
  for (std::size_t i = 0; i < ns; ++i)
  {
    s.Tree.Supernodes[i] = std::uint32_t(nodes[i]);
    nodeOf[s.Tree.Supernodes[i]] = std::uint32_t(i);
  }
  s.SupernodeValues = values;
  s.Tree.Superarcs.resize(low.size());
  s.Decomposition.SuperarcBranch.resize(low.size());
  for (std::size_t a = 0; a < low.size(); ++a)
  {
    if (low[a] >= high[a] || high[a] >= double(ns) || arcBranch[a] >= double(nb))
      return "superarc " + std::to_string(a) + " is inconsistent";
    s.Tree.Superarcs[a] = { std::uint32_t(low[a]), std::uint32_t(high[a]), 0 };
    s.Decomposition.SuperarcBranch[a] = std::uint32_t(arcBranch[a]);
  }
  s.Decomposition.SupernodeBranch.resize(ns);
  for (std::size_t i = 0; i < ns; ++i)
  {
    if (nodeBranch[i] >= double(nb))
      return "supernode " + std::to_string(i) + " has an invalid branch";
    s.Decomposition.SupernodeBranch[i] = std::uint32_t(nodeBranch[i]);
  }
  s.Decomposition.Branches.resize(nb);
  s.Simplification.Kept.resize(nb);
  s.Simplification.Representative.resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
  {
    auto& br = s.Decomposition.Branches[b];
    const auto sn = nodeOf.find(std::uint32_t(saddle[b])),
               en = nodeOf.find(std::uint32_t(extremum[b]));
    if (sn == nodeOf.end() || en == nodeOf.end() || parent[b] >= double(nb) ||
      simplified[b] >= double(nb))
      return "branch " + std::to_string(b) + " is inconsistent";
    br.Saddle = sn->second;
    br.Extremum = en->second;
    br.Parent = std::int64_t(parent[b]);
    br.SaddleValue = saddleValue[b];
    br.ExtremumValue = extremumValue[b];
    br.ExtremumIsMaximum = isMax[b] != 0;
    br.Persistence = persistence[b];
    br.Volume = std::uint64_t(volume[b]);
    br.SubtreeVolume = std::uint64_t(subtree[b]);
    br.Depth = std::int32_t(depth[b]);
    s.Simplification.Kept[b] = kept[b] != 0;
    s.Simplification.Representative[b] = std::uint32_t(simplified[b]);
  }
  s.ValueMin = range[0];
  s.ValueMax = range[1];
  const double arcCount = double(low.size() ? low.size() : 1);
  if (!block)
  {
    const std::size_t n = std::size_t(arcIds->GetNumberOfTuples());
    s.Tree.VertexArc.resize(n);
    const auto arcs = vtk::DataArrayValueRange<1>(arcIds);
    for (std::size_t v = 0; v < n; ++v)
    {
      const double a = arcs[vtkIdType(v)];
      if (!(a >= 0) || a >= arcCount)
        return "ArcId of vertex " + std::to_string(v) + " is out of range";
      s.Tree.VertexArc[v] = std::uint32_t(a);
    }
    for (std::size_t i = 0; i < ns; ++i)
    {
      if (s.Tree.Supernodes[i] >= n)
        return "supernode " + std::to_string(i) + " is not a vertex of the image";
      s.Tree.VertexArc[s.Tree.Supernodes[i]] = ContourTree::SupernodeFlag | std::uint32_t(i);
    }
    return "";
  }

  // A block: the piece's ArcId values at the block's points, supernodes
  // flagged where they lie in the block (ids are whole-grid vertices).
  const int* p = block->Piece;
  const int* b = block->Block;
  const int* w = block->Whole;
  std::int64_t wd[3], pd[3], bd[3];
  for (int a = 0; a < 3; ++a)
  {
    wd[a] = std::int64_t(w[2 * a + 1]) - w[2 * a] + 1;
    pd[a] = std::int64_t(p[2 * a + 1]) - p[2 * a] + 1;
    bd[a] = emptyBlock ? 0 : std::int64_t(b[2 * a + 1]) - b[2 * a] + 1;
    if (!emptyBlock &&
      (b[2 * a] < p[2 * a] || b[2 * a + 1] > p[2 * a + 1] || b[2 * a] < w[2 * a] ||
        b[2 * a + 1] > w[2 * a + 1]))
      return "the block lies outside the piece or the whole extent";
  }
  const std::int64_t blockPoints = bd[0] * bd[1] * bd[2];
  s.Tree.VertexArc.assign(std::size_t(blockPoints), 0);
  if (blockPoints == 0)
    return "";
  if (arcIds->GetNumberOfTuples() != pd[0] * pd[1] * pd[2] || arcIds->GetNumberOfComponents() != 1)
    return "the ArcId point array does not match the piece's extent";
  auto copy = [&](const auto* arcs) -> std::string
  {
    std::size_t at = 0;
    for (std::int64_t k = b[4]; k <= b[5]; ++k)
      for (std::int64_t j = b[2]; j <= b[3]; ++j)
      {
        const auto* row = arcs + (b[0] - p[0]) + pd[0] * ((j - p[2]) + pd[1] * (k - p[4]));
        for (std::int64_t i = 0; i < bd[0]; ++i, ++at)
        {
          const double a = double(row[i]);
          if (!(a >= 0) || a >= arcCount)
            return "ArcId of vertex " + std::to_string(at) + " of the block is out of range";
          s.Tree.VertexArc[at] = std::uint32_t(a);
        }
      }
    return "";
  };
  switch (arcIds->GetDataType())
  {
    vtkTemplateMacro(error = copy(static_cast<const VTK_TT*>(arcIds->GetVoidPointer(0))));
    default:
      return std::string("unsupported ArcId type ") + arcIds->GetDataTypeAsString();
  }
  if (!error.empty())
    return error;
  for (std::size_t i = 0; i < ns; ++i)
  {
    const std::int64_t v = s.Tree.Supernodes[i];
    if (v >= wd[0] * wd[1] * wd[2])
      return "supernode " + std::to_string(i) + " is not a vertex of the image";
    const std::int64_t x = v % wd[0] + w[0], y = (v / wd[0]) % wd[1] + w[2],
                       z = v / (wd[0] * wd[1]) + w[4];
    if (x < b[0] || x > b[1] || y < b[2] || y > b[3] || z < b[4] || z > b[5])
      continue;
    s.Tree.VertexArc[std::size_t((x - b[0]) + bd[0] * ((y - b[2]) + bd[1] * (z - b[4])))] =
      ContourTree::SupernodeFlag | std::uint32_t(i);
  }
  return "";
}
