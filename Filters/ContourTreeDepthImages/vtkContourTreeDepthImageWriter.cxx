// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeDepthImageWriter.h"

#include "Core/BlockOwnership.h"
#include "Core/DepthImageScene.h"
#include "Core/FragmentMerge.h"
#include "Core/FragmentPacking.h"
#include "LdiBundleWriter.h"
#include "LdiCinemaIndex.h"
#include "vtkContourTreeFieldData.h"

#include "vtkAlgorithm.h"
#include "vtkDataArrayRange.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkContourTreeDepthImageWriter);

namespace ldi = raysuite::ldi;
using raysuite::ctdi::ContourTreeSegmentation;

namespace
{
using raysuite::ctdi::BlockFragments;
using raysuite::ctdi::BlockPlacement;
using raysuite::ctdi::CellBox;
using raysuite::ctdi::DepthImageScene;
using raysuite::ctdi::RenderOptions;
using Extent = std::array<std::int64_t, 6>;

void Rotate(const double v[3], const double axis[3], double angle, double out[3])
{
  // Rodrigues' rotation about a unit axis.
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
  const double x[3] = { axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2],
    axis[0] * v[1] - axis[1] * v[0] };
  for (int a = 0; a < 3; ++a)
    out[a] = v[a] * c + x[a] * s + axis[a] * d * (1 - c);
}

double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The controller when the data is over several ranks, else null: one rank
/// does no collectives.
vtkMultiProcessController* SeveralRanks(vtkMultiProcessController* controller)
{
  return (controller && controller->GetNumberOfProcesses() > 1) ? controller : nullptr;
}

/// What every rank renders with. In pvbatch --symmetric each rank sets its
/// own writer's properties and an empty piece may not know the origin, so
/// all take those of the lowest rank that holds points (AgreeOnSettings).
struct Settings
{
  double Origin[3], Spacing[3], Position[3], FocalPoint[3], ViewUp[3], ViewAngle, ParallelScale,
    SubCellStep;
  int CameraMode, Parallel, OrbitCameras, Resolution[2], MaximumLayers, StoreScalars;
};

/// What one RequestData call works out, phase by phase.
struct Pass
{
  explicit Pass(vtkMultiProcessController* controller)
    : Controller(SeveralRanks(controller))
    , Rank(Controller ? Controller->GetLocalProcessId() : 0)
    , Ranks(Controller ? Controller->GetNumberOfProcesses() : 1)
  {
  }
  vtkMultiProcessController* Controller; ///< null on one rank
  int Rank, Ranks;
  // SplitIntoBlocks: extents as the input's point indices.
  int Whole[6], Piece[6];
  std::array<std::int64_t, 3> WholeDims;
  CellBox Cells; ///< this rank's cells, relative to the whole extent
  BlockPlacement Block;
  int BlockExtent[6] = { 0, -1, 0, -1, 0, -1 }; ///< the block's points
  Settings Agreed;
  // LoadBlock: the scene reads the segmentation in place (declared first, freed last).
  ContourTreeSegmentation Segmentation;
  std::unique_ptr<DepthImageScene> Scene;
  std::vector<ldi::Camera> Cameras;
  std::vector<ldi::View> Views; ///< rank 0 only when distributed
  /// Rank 0's failure, kept until every rank has done its collectives.
  std::string RootError;
};

/// Every rank passes its own error (empty: none); all return the same:
/// empty when no rank failed, else the message to fail with.
std::string AgreeOnFailure(vtkMultiProcessController* controller, const std::string& error)
{
  int bad = error.empty() ? 0 : 1, anyBad = bad;
  if (controller)
    controller->AllReduce(&bad, &anyBad, 1, vtkCommunicator::LOGICAL_OR_OP);
  if (!anyBad)
    return {};
  return (error.empty() ? std::string("another rank rejected its piece") : error) + ".";
}

std::string RootFailure(const std::string& rootError)
{
  return (rootError.empty() ? std::string("rank 0 failed to write") : rootError) + ".";
}

/// The segmentation's arrays that the writer reads.
struct InputArrays
{
  vtkDataArray* ArcIds = nullptr;
  vtkDataArray* Scalars = nullptr;
};

/// This rank's own check of its piece: empty when usable.
std::string CheckInput(vtkImageData* input, InputArrays& arrays)
{
  if (!input)
    return "the input is not image data";
  vtkDataArray* branchIds = input->GetPointData()->GetArray("BranchId");
  arrays.ArcIds = input->GetPointData()->GetArray("ArcId");
  auto* scalarName =
    vtkStringArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("ContourTreeScalars"));
  arrays.Scalars = (scalarName && scalarName->GetNumberOfValues() == 1)
    ? input->GetPointData()->GetArray(scalarName->GetValue(0).c_str())
    : nullptr;
  if (!branchIds || !arrays.ArcIds || !scalarName)
    return "the input is not the image output of Contour Tree Segmentation (BranchId, ArcId or "
           "the tree in field data are missing)";
  if (!arrays.Scalars)
    return "the segmented scalar array '" + scalarName->GetValue(0) + "' is missing from the input";
  return {};
}

/// Every rank's piece relative to the whole extent, on every rank ({ 0, -1,
/// ... } for a rank without points).
std::vector<Extent> GatherPieceExtents(vtkImageData* input, const Pass& pass)
{
  int mine[6] = { 0, -1, 0, -1, 0, -1 };
  if (input->GetNumberOfPoints() > 0)
    for (int i = 0; i < 6; ++i)
      mine[i] = pass.Piece[i] - pass.Whole[2 * (i / 2)];
  std::vector<int> all(std::size_t(6 * pass.Ranks));
  if (pass.Controller)
    pass.Controller->AllGather(mine, all.data(), 6);
  else
    std::copy(mine, mine + 6, all.begin());
  std::vector<Extent> extents(static_cast<std::size_t>(pass.Ranks));
  for (int r = 0; r < pass.Ranks; ++r)
    for (int i = 0; i < 6; ++i)
      extents[std::size_t(r)][std::size_t(i)] = all[std::size_t(6 * r + i)];
  return extents;
}

/// The same on every rank (all hold all extents): every rank fails alike.
std::string FindPieceOutside(
  const std::vector<Extent>& extents, const std::array<std::int64_t, 3>& wholeDims)
{
  for (std::size_t r = 0; r < extents.size(); ++r)
    for (int a = 0; a < 3; ++a)
    {
      const auto& e = extents[r];
      if (e[std::size_t(2 * a + 1)] >= e[std::size_t(2 * a)] &&
        (e[std::size_t(2 * a)] < 0 || e[std::size_t(2 * a + 1)] >= wholeDims[a]))
        return "the piece of rank " + std::to_string(r) + " reaches beyond the whole extent.";
    }
  return {};
}

/// Which cells this rank renders: each cell of the whole extent goes to the
/// lowest rank holding its corners. Fails alike on every rank.
std::string SplitIntoBlocks(vtkImageData* input, vtkInformation* inInfo, Pass& pass)
{
  if (pass.Controller && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), pass.Whole);
  else
    input->GetExtent(pass.Whole);
  input->GetExtent(pass.Piece);
  const std::vector<Extent> extents = GatherPieceExtents(input, pass);
  std::int64_t wholeCells = 1;
  for (int a = 0; a < 3; ++a)
  {
    pass.WholeDims[a] = std::int64_t(pass.Whole[2 * a + 1]) - pass.Whole[2 * a] + 1;
    wholeCells *= std::max<std::int64_t>(0, pass.WholeDims[a] - 1);
  }
  std::string error = FindPieceOutside(extents, pass.WholeDims);
  if (!error.empty())
    return error;
  const auto owned = raysuite::ctdi::BlockOwnership::Assign(extents, error);
  if (!error.empty())
    return "the pieces cannot be split into blocks: " + error + ".";
  std::int64_t ownedCells = 0;
  for (const auto& c : owned)
    ownedCells += c.Count();
  if (ownedCells != wholeCells)
    return "the pieces hold " + std::to_string(ownedCells) + " of the " +
      std::to_string(wholeCells) + " cells of the whole extent.";
  pass.Cells = owned[std::size_t(pass.Rank)];
  pass.Block.WholeDims = pass.WholeDims;
  if (!pass.Cells.Empty())
    for (int a = 0; a < 3; ++a)
    {
      pass.Block.Offset[a] = pass.Cells.Lo[a];
      pass.Block.Dims[a] = pass.Cells.Hi[a] - pass.Cells.Lo[a] + 1;
      pass.BlockExtent[2 * a] = int(pass.Cells.Lo[a]) + pass.Whole[2 * a];
      pass.BlockExtent[2 * a + 1] = int(pass.Cells.Hi[a]) + pass.Whole[2 * a];
    }
  return {};
}

/// Every rank takes the settings of the lowest rank that holds points (rank
/// 0 when none does).
void AgreeOnSettings(vtkImageData* input, Pass& pass)
{
  if (!pass.Controller)
    return;
  Settings& s = pass.Agreed;
  int candidate = input->GetNumberOfPoints() > 0 ? pass.Rank : pass.Ranks, root = candidate;
  pass.Controller->AllReduce(&candidate, &root, 1, vtkCommunicator::MIN_OP);
  if (root >= pass.Ranks)
    root = 0;
  std::vector<double> d{ s.ViewAngle, s.ParallelScale, s.SubCellStep };
  for (const double* v : { s.Origin, s.Spacing, s.Position, s.FocalPoint, s.ViewUp })
    d.insert(d.end(), v, v + 3);
  std::vector<int> i{ s.CameraMode, s.Parallel, s.OrbitCameras, s.Resolution[0], s.Resolution[1],
    s.MaximumLayers, s.StoreScalars };
  pass.Controller->Broadcast(d.data(), vtkIdType(d.size()), root);
  pass.Controller->Broadcast(i.data(), vtkIdType(i.size()), root);
  s.ViewAngle = d[0];
  s.ParallelScale = d[1];
  s.SubCellStep = d[2];
  std::size_t at = 3;
  for (double* v : { s.Origin, s.Spacing, s.Position, s.FocalPoint, s.ViewUp })
    for (int a = 0; a < 3; ++a)
      v[a] = d[at++];
  s.CameraMode = i[0];
  s.Parallel = i[1];
  s.OrbitCameras = i[2];
  s.Resolution[0] = i[3];
  s.Resolution[1] = i[4];
  s.MaximumLayers = i[5];
  s.StoreScalars = i[6];
}

/// The block's points' scalars out of the piece's, as floats (x fastest).
std::vector<float> BlockValues(vtkDataArray* scalars, const Pass& pass)
{
  const int* piece = pass.Piece;
  const int* block = pass.BlockExtent;
  std::vector<float> values(std::size_t(pass.Cells.Empty() ? 0 : pass.Block.VertexCount()));
  std::int64_t pd[3];
  for (int a = 0; a < 3; ++a)
    pd[a] = std::int64_t(piece[2 * a + 1]) - piece[2 * a] + 1;
  if (!values.empty() &&
    (scalars->GetNumberOfComponents() != 1 ||
      scalars->GetNumberOfTuples() != pd[0] * pd[1] * pd[2]))
    throw std::invalid_argument("the segmented scalars do not match the piece's extent");
  auto copy = [&](const auto* v)
  {
    std::size_t at = 0;
    for (int k = block[4]; k <= block[5]; ++k)
      for (int j = block[2]; j <= block[3]; ++j)
      {
        const auto* row =
          v + (block[0] - piece[0]) + pd[0] * ((j - piece[2]) + pd[1] * (k - piece[4]));
        for (std::int64_t i = 0; i < pass.Block.Dims[0]; ++i)
          values[at++] = float(row[i]);
      }
  };
  if (!values.empty())
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro(copy(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0))));
      default:
        throw std::invalid_argument(
          std::string("unsupported scalar type ") + scalars->GetDataTypeAsString());
    }
  return values;
}

/// This rank's block: the tree (global) and its points' arcs and values.
std::string LoadBlock(vtkImageData* input, const InputArrays& arrays, Pass& pass)
{
  const std::string error = vtkContourTreeFieldData::LoadBlock(input->GetFieldData(), arrays.ArcIds,
    pass.Piece, pass.BlockExtent, pass.Whole, pass.Segmentation);
  if (!error.empty())
    return "the contour tree in the input is unusable: " + error;
  try
  {
    const Settings& s = pass.Agreed;
    const std::array<double, 3> origin{ s.Origin[0], s.Origin[1], s.Origin[2] };
    const std::array<double, 3> spacing{ s.Spacing[0], s.Spacing[1], s.Spacing[2] };
    pass.Scene = std::make_unique<DepthImageScene>(
      pass.Segmentation, pass.Block, BlockValues(arrays.Scalars, pass), origin, spacing);
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return {};
}

/// ParaView's Reset Camera: looking down -z, up +y, the whole volume's
/// bounding sphere in view.
ldi::Camera FitCamera(
  ldi::Camera camera, const Settings& s, const std::array<std::int64_t, 3>& wholeDims)
{
  double center[3], radius2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = s.Spacing[a] * double(wholeDims[a] - 1);
    center[a] = s.Origin[a] + 0.5 * extent;
    radius2 += 0.25 * extent * extent;
  }
  const double radius = std::sqrt(radius2);
  const double distance = radius / std::sin(camera.ViewAngle * M_PI / 360.0);
  for (int a = 0; a < 3; ++a)
  {
    camera.FocalPoint[a] = center[a];
    camera.Position[a] = center[a] + (a == 2 ? distance : 0.0);
    camera.ViewUp[a] = a == 1 ? 1.0 : 0.0;
  }
  if (camera.Parallel)
    camera.ParallelScale = radius;
  return camera;
}

/// The given camera (GIVEN), or OrbitCameras of it turned about its view up
/// through its focal point (ORBIT).
std::vector<ldi::Camera> GivenOrOrbitCameras(ldi::Camera base, const Settings& s)
{
  for (int a = 0; a < 3; ++a)
  {
    base.Position[a] = s.Position[a];
    base.FocalPoint[a] = s.FocalPoint[a];
    base.ViewUp[a] = s.ViewUp[a];
  }
  const int n = s.CameraMode == vtkContourTreeDepthImageWriter::ORBIT ? s.OrbitCameras : 1;
  double up[3] = { base.ViewUp[0], base.ViewUp[1], base.ViewUp[2] };
  const double len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  for (double& u : up)
    u /= (len > 0 ? len : 1);
  std::vector<ldi::Camera> cameras;
  for (int i = 0; i < n; ++i)
  {
    ldi::Camera c = base;
    const double offset[3] = { base.Position[0] - base.FocalPoint[0],
      base.Position[1] - base.FocalPoint[1], base.Position[2] - base.FocalPoint[2] };
    double rotated[3];
    Rotate(offset, up, 2 * M_PI * i / n, rotated);
    for (int a = 0; a < 3; ++a)
      c.Position[a] = base.FocalPoint[a] + rotated[a];
    cameras.push_back(c);
  }
  return cameras;
}

/// The views' cameras (the whole volume's, the same on every rank).
std::vector<ldi::Camera> BuildCameras(
  const Settings& s, const std::array<std::int64_t, 3>& wholeDims)
{
  ldi::Camera base{};
  base.ViewAngle = s.ViewAngle;
  base.Parallel = (s.Parallel != 0);
  base.ParallelScale = s.ParallelScale;
  base.Width = s.Resolution[0];
  base.Height = s.Resolution[1];
  if (s.CameraMode == vtkContourTreeDepthImageWriter::FIT)
    return { FitCamera(base, s, wholeDims) };
  return GivenOrOrbitCameras(base, s);
}

/// The first camera that cannot render (depth range aside): empty if none.
std::string CheckCameras(const std::vector<ldi::Camera>& cameras)
{
  for (std::size_t c = 0; c < cameras.size(); ++c)
  {
    ldi::Camera probe = cameras[c];
    probe.Near = 0.5; // any valid range: the renderer sets the real one
    probe.Far = 1;
    const std::string problem = ldi::FindCameraProblem(probe);
    if (!problem.empty())
      return "camera " + std::to_string(c) + ": " + problem;
  }
  return {};
}

RenderOptions RenderOptionsOf(const Settings& s)
{
  RenderOptions options;
  options.MaximumLayers = std::uint32_t(s.MaximumLayers);
  options.SubCellStep = s.SubCellStep;
  options.StoreScalars = s.StoreScalars != 0;
  return options;
}

/// Every rank's packed fragments of a view, on rank 0: rank r's at Offsets[r].
struct Gathered
{
  std::vector<char> Bytes;
  std::vector<vtkIdType> Lengths, Offsets;
  vtkIdType Total = 0;
};

Gathered GatherOnRoot(const Pass& pass, const std::vector<char>& bytes)
{
  Gathered g;
  g.Lengths.assign(std::size_t(pass.Ranks), 0);
  g.Offsets.assign(std::size_t(pass.Ranks), 0);
  vtkIdType length = vtkIdType(bytes.size());
  pass.Controller->Gather(&length, g.Lengths.data(), 1, 0);
  for (int r = 0; r < pass.Ranks; ++r)
  {
    g.Offsets[std::size_t(r)] = g.Total;
    g.Total += g.Lengths[std::size_t(r)];
  }
  g.Bytes.resize(pass.Rank == 0 ? std::size_t(std::max<vtkIdType>(g.Total, 1)) : 1);
  pass.Controller->GatherV(
    bytes.data(), g.Bytes.data(), length, g.Lengths.data(), g.Offsets.data(), 0);
  return g;
}

/// Rank 0: its own and the other ranks' fragments of a view merged per pixel
/// in depth order.
ldi::View MergeOnRoot(const BlockFragments& own, const Gathered& g, const Pass& pass,
  const RenderOptions& options, bool keepBlockEntryFragments)
{
  std::vector<BlockFragments> others;
  others.reserve(std::size_t(pass.Ranks));
  for (int r = 1; r < pass.Ranks; ++r)
    others.push_back(
      raysuite::ctdi::FragmentPacking::Unpack(g.Bytes.data() + g.Offsets[std::size_t(r)],
        std::size_t(g.Lengths[std::size_t(r)]), own.View.Cam));
  std::vector<const BlockFragments*> blocks{ &own };
  for (const auto& b : others)
    blocks.push_back(&b);
  return raysuite::ctdi::FragmentMerge::Merge(own.View.Cam, blocks, options.MaximumLayers,
    options.RootEntryFragments, keepBlockEntryFragments);
}

/// Every rank's counters on every rank (three numbers per rank), as JSON.
std::string GatherRankCounters(const Pass& pass, const vtkIdType counters[3])
{
  std::vector<vtkIdType> table(std::size_t(3 * pass.Ranks));
  if (pass.Controller)
    pass.Controller->AllGather(counters, table.data(), 3);
  else
    std::copy(counters, counters + 3, table.begin());
  std::string json = "[";
  for (int r = 0; r < pass.Ranks; ++r)
    json += std::string(r ? ", " : "") + "{\"rank\": " + std::to_string(r) +
      ", \"fragments_rendered\": " + std::to_string(table[std::size_t(3 * r)]) +
      ", \"bytes_sent\": " + std::to_string(table[std::size_t(3 * r + 1)]) +
      ", \"bytes_received\": " + std::to_string(table[std::size_t(3 * r + 2)]) + "}";
  return json + "]";
}
} // namespace

/// The writer's state across time steps, and RequestData's phases that read
/// the writer's properties or update its counters (a nested class may).
struct vtkContourTreeDepthImageWriter::Internals
{
  explicit Internals(vtkContourTreeDepthImageWriter& self)
    : Self(self)
  {
  }
  vtkContourTreeDepthImageWriter& Self;
  std::unique_ptr<ldi::LdiBundleWriter> Bundle;
  std::vector<double> Times;
  std::size_t Current = 0;
  std::vector<ldi::CinemaRow> Rows;

  Settings LocalSettings(vtkImageData* input, const Pass& pass) const;
  void ResetCountersAtFirstStep();
  void RenderViews(Pass& pass);
  void RenderView(Pass& pass, std::size_t c, const RenderOptions& options,
    const std::function<void(double)>& progress);
  void WriteTimeStep(Pass& pass, vtkImageData* input, std::chrono::steady_clock::time_point start);
  void AppendTimeStep(const Pass& pass, double time, std::chrono::steady_clock::time_point start);
  double TimeOf(vtkImageData* input) const;
  bool NextTimeStep(vtkInformation* request);
  bool Appending() const { return this->Self.TimeStepsPerBundle > 0; }
  std::string CloseBundle(const Pass& pass);
  void FinishBundle();
};

/// This rank's settings: the grid's placement (its first point the whole
/// extent's) and the writer's camera and render properties.
Settings vtkContourTreeDepthImageWriter::Internals::LocalSettings(
  vtkImageData* input, const Pass& pass) const
{
  const vtkContourTreeDepthImageWriter& w = this->Self;
  Settings s;
  double origin[3], spacing[3];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    s.Origin[a] = origin[a] + spacing[a] * pass.Whole[2 * a];
    s.Spacing[a] = spacing[a];
    s.Position[a] = w.CameraPosition[a];
    s.FocalPoint[a] = w.CameraFocalPoint[a];
    s.ViewUp[a] = w.CameraViewUp[a];
  }
  s.ViewAngle = w.CameraViewAngle;
  s.ParallelScale = w.CameraParallelScale;
  s.SubCellStep = w.SubCellStep;
  s.CameraMode = w.CameraMode;
  s.Parallel = w.CameraParallelProjection ? 1 : 0;
  s.OrbitCameras = w.OrbitCameras;
  s.Resolution[0] = w.Resolution[0];
  s.Resolution[1] = w.Resolution[1];
  s.MaximumLayers = w.MaximumLayers;
  s.StoreScalars = w.StoreScalars ? 1 : 0;
  return s;
}

/// The counters sum over the time steps of one write.
void vtkContourTreeDepthImageWriter::Internals::ResetCountersAtFirstStep()
{
  if (this->Current != 0)
    return;
  this->Self.FragmentCount = 0;
  this->Self.StoredBytes = 0;
  this->Self.RenderSeconds = 0;
  this->Self.RenderedFragments = 0;
  this->Self.SentBytes = 0;
  this->Self.ReceivedBytes = 0;
}

/// Every rank renders its block; rank 0 gathers the fragments (only them)
/// and merges them in depth order. A render failure throws (alike on every
/// rank); a merge failure is rank 0's (Pass::RootError).
void vtkContourTreeDepthImageWriter::Internals::RenderViews(Pass& pass)
{
  const RenderOptions options = RenderOptionsOf(pass.Agreed);
  const std::size_t steps = std::max<std::size_t>(1, this->Times.size());
  for (std::size_t c = 0; c < pass.Cameras.size(); ++c)
  {
    const auto progress = [&](double f)
    {
      this->Self.UpdateProgress(
        (double(this->Current) + (double(c) + f) / double(pass.Cameras.size())) / double(steps));
    };
    this->RenderView(pass, c, options, progress);
  }
}

void vtkContourTreeDepthImageWriter::Internals::RenderView(Pass& pass, std::size_t c,
  const RenderOptions& options, const std::function<void(double)>& progress)
{
  raysuite::ctdi::RenderCounters counters;
  if (!pass.Controller)
  {
    pass.Views.push_back(pass.Scene->Render(pass.Cameras[c], options, &counters, progress));
    this->Self.RenderedFragments += vtkIdType(counters.Fragments);
    return;
  }
  BlockFragments fragments;
  fragments.View =
    pass.Scene->RenderBlock(pass.Cameras[c], options, fragments.Entry, &counters, progress);
  this->Self.RenderedFragments += vtkIdType(counters.Fragments);
  std::vector<char> bytes;
  if (pass.Rank != 0)
    bytes = raysuite::ctdi::FragmentPacking::Pack(fragments);
  const Gathered gathered = GatherOnRoot(pass, bytes);
  this->Self.SentBytes += vtkIdType(bytes.size());
  if (pass.Rank != 0)
    return;
  this->Self.ReceivedBytes += gathered.Total;
  try
  {
    pass.Views.push_back(
      MergeOnRoot(fragments, gathered, pass, options, this->Self.KeepBlockEntryFragments));
  }
  catch (const std::exception& e)
  {
    pass.RootError = e.what();
  }
}

/// Rank 0 appends the time step unless it failed already; every rank adds
/// its time to RenderSeconds.
void vtkContourTreeDepthImageWriter::Internals::WriteTimeStep(
  Pass& pass, vtkImageData* input, std::chrono::steady_clock::time_point start)
{
  if (pass.Rank == 0 && pass.RootError.empty())
    try
    {
      this->AppendTimeStep(pass, this->TimeOf(input), start);
    }
    catch (const std::exception& e)
    {
      pass.RootError = e.what();
    }
  if (pass.Rank != 0)
    this->Self.RenderSeconds += SecondsSince(start);
}

/// The views into the bundle (opened at the first time step) and into the
/// Cinema index's rows.
void vtkContourTreeDepthImageWriter::Internals::AppendTimeStep(
  const Pass& pass, double time, std::chrono::steady_clock::time_point start)
{
  vtkContourTreeDepthImageWriter& w = this->Self;
  // A new bundle at the first step of a write, unless appending to the open
  // one (in situ); a changed file name closes the open one first.
  const bool keep = this->Bundle && (this->Appending() || this->Current != 0) &&
    this->Bundle->GetPath() == w.FileName;
  if (!keep)
  {
    if (this->Bundle)
      this->FinishBundle();
    ldi::WriteOptions wo;
    wo.Depth = w.FloatDepth ? ldi::DepthStorage::Float32 : ldi::DepthStorage::Quantized16;
    wo.DeflateLevel = w.DeflateLevel;
    this->Bundle = std::make_unique<ldi::LdiBundleWriter>(w.FileName, wo);
    this->Rows.clear();
  }
  // Rank 0's time includes opening the bundle, not writing it.
  w.RenderSeconds += SecondsSince(start);
  const ldi::TimeStep step{ time, pass.Scene->Branches(), pass.Views };
  const std::size_t index = this->Bundle->GetNumberOfTimeSteps();
  for (const auto& stored : this->Bundle->AppendTimeStep(step))
  {
    w.StoredBytes += vtkIdType(stored.StoredBytes);
    w.FragmentCount += vtkIdType(stored.Fragments);
  }
  const std::string file = w.FileName;
  const std::string base_name = file.substr(file.find_last_of('/') + 1);
  for (std::size_t v = 0; v < pass.Views.size(); ++v)
  {
    ldi::CinemaRow row;
    row.Time = time;
    row.TimeStep = index;
    row.View = v;
    ldi::CameraAngles(pass.Views[v].Cam, row.Phi, row.Theta);
    row.File = base_name;
    this->Rows.push_back(row);
  }
}

/// The time step being written: the input's own when not writing all.
double vtkContourTreeDepthImageWriter::Internals::TimeOf(vtkImageData* input) const
{
  if (!this->Times.empty())
    return this->Times[this->Current];
  vtkInformation* info = input->GetInformation();
  return info->Has(vtkDataObject::DATA_TIME_STEP()) ? info->Get(vtkDataObject::DATA_TIME_STEP())
                                                    : 0.0;
}

/// Asks the pipeline for the next time step; false after the last.
bool vtkContourTreeDepthImageWriter::Internals::NextTimeStep(vtkInformation* request)
{
  ++this->Current;
  if (this->Current < this->Times.size())
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return true;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  this->Current = 0;
  return false;
}

/// Rank 0 closes the bundle and writes data.csv at the end of a write (when
/// appending: once the bundle holds TimeStepsPerBundle steps): its error,
/// empty elsewhere.
std::string vtkContourTreeDepthImageWriter::Internals::CloseBundle(const Pass& pass)
{
  if (pass.Rank != 0 || !this->Bundle)
    return {};
  if (this->Appending() &&
    this->Bundle->GetNumberOfTimeSteps() < std::size_t(this->Self.TimeStepsPerBundle))
    return {};
  try
  {
    this->FinishBundle();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return {};
}

/// Closes the open bundle and writes data.csv next to it (throws on failure).
void vtkContourTreeDepthImageWriter::Internals::FinishBundle()
{
  const std::unique_ptr<ldi::LdiBundleWriter> bundle = std::move(this->Bundle);
  bundle->Close();
  if (this->Self.WriteCinemaIndex)
  {
    const std::string& file = bundle->GetPath();
    const auto slash = file.find_last_of('/');
    ldi::WriteCinemaIndex(slash == std::string::npos ? "." : file.substr(0, slash), this->Rows);
  }
}

/// True when some source upstream of the algorithm is a trivial producer
/// (Catalyst's adaptor, a TrivialProducer in a script): it holds one data
/// object and cannot produce the other time steps it may announce.
static bool FedByTrivialProducer(vtkAlgorithm* algorithm, int depth = 0)
{
  if (!algorithm || depth > 256)
    return false;
  if (algorithm->IsA("vtkTrivialProducer"))
    return true;
  for (int port = 0; port < algorithm->GetNumberOfInputPorts(); ++port)
    for (int c = 0; c < algorithm->GetNumberOfInputConnections(port); ++c)
      if (FedByTrivialProducer(algorithm->GetInputAlgorithm(port, c), depth + 1))
        return true;
  return false;
}

vtkContourTreeDepthImageWriter::vtkContourTreeDepthImageWriter()
  : Internal(new Internals(*this))
{
  const raysuite::ctdi::RenderOptions render;
  this->MaximumLayers = int(render.MaximumLayers);
  this->SubCellStep = render.SubCellStep;
  this->StoreScalars = render.StoreScalars;
  this->DeflateLevel = raysuite::ldi::WriteOptions().DeflateLevel;

  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkContourTreeDepthImageWriter::~vtkContourTreeDepthImageWriter()
{
  // A partial in-situ bundle (fewer than TimeStepsPerBundle steps) is closed
  // here unless CloseBundle() did it, rank 0's only.
  this->CloseBundle();
  this->SetFileName(nullptr);
  this->SetController(nullptr);
}

void vtkContourTreeDepthImageWriter::SetController(vtkMultiProcessController* c)
{
  vtkSetObjectBodyMacro(Controller, vtkMultiProcessController, c);
}

int vtkContourTreeDepthImageWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

vtkTypeBool vtkContourTreeDepthImageWriter::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
    return this->RequestInformation(request, inputVector, outputVector);
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
    return this->RequestUpdateExtent(request, inputVector, outputVector);
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

int vtkContourTreeDepthImageWriter::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  this->Internal->Times.clear();
  // In situ (appending, or data from a trivial producer) only the current
  // step exists: asking for the others would get the current data again.
  if (this->WriteAllTimeSteps && this->TimeStepsPerBundle == 0 &&
    in->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()) &&
    !FedByTrivialProducer(this->GetInputAlgorithm(0, 0)))
  {
    const double* t = in->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    this->Internal->Times.assign(t, t + in->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  return 1;
}

int vtkContourTreeDepthImageWriter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  const int ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  const int rank = this->Controller ? this->Controller->GetLocalProcessId() : 0;
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), rank);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), ranks);
  if (!this->Internal->Times.empty())
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(),
      this->Internal->Times[std::min(this->Internal->Current, this->Internal->Times.size() - 1)]);
  return 1;
}

int vtkContourTreeDepthImageWriter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector*)
{
  Internals& internal = *this->Internal;
  auto fail = [&](const std::string& message)
  {
    vtkErrorMacro(<< "Contour Tree Depth Image writer: " << message);
    internal.Bundle.reset();
    internal.Current = 0;
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    this->SetErrorCode(1);
    return 0;
  };
  if (!this->FileName || !*this->FileName)
    return fail("no file name.");
  Pass pass(this->Controller);

  // Every rank checks its piece; all agree before rendering.
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  InputArrays arrays;
  std::string error = AgreeOnFailure(pass.Controller, CheckInput(input, arrays));
  if (error.empty())
    error = SplitIntoBlocks(input, inputVector[0]->GetInformationObject(0), pass);
  if (!error.empty())
    return fail(error);
  const auto start = std::chrono::steady_clock::now();
  pass.Agreed = internal.LocalSettings(input, pass);
  AgreeOnSettings(input, pass);
  error = AgreeOnFailure(pass.Controller, LoadBlock(input, arrays, pass));
  if (!error.empty())
    return fail(error);
  pass.Cameras = BuildCameras(pass.Agreed, pass.WholeDims);
  error = CheckCameras(pass.Cameras);
  if (!error.empty())
    return fail(error);
  internal.ResetCountersAtFirstStep();

  try
  {
    internal.RenderViews(pass);
  }
  catch (const std::exception& e)
  {
    // The render fails alike on every rank (same cameras, same options).
    return fail(e.what());
  }
  internal.WriteTimeStep(pass, input, start);
  if (!this->ShareRootError(pass.RootError))
    return fail(RootFailure(pass.RootError));
  if (internal.NextTimeStep(request))
    return 1;

  std::string closeError = internal.CloseBundle(pass);
  if (!this->ShareRootError(closeError))
    return fail(RootFailure(closeError));
  const vtkIdType counters[3] = { this->RenderedFragments, this->SentBytes, this->ReceivedBytes };
  this->RankCounters = GatherRankCounters(pass, counters);
  return 1;
}

bool vtkContourTreeDepthImageWriter::ShareRootError(std::string& error)
{
  vtkMultiProcessController* controller = SeveralRanks(this->Controller);
  int ok = error.empty() ? 1 : 0;
  if (controller)
    controller->Broadcast(&ok, 1, 0);
  return ok == 1;
}

void vtkContourTreeDepthImageWriter::CloseBundle()
{
  if (!this->Internal->Bundle)
    return;
  try
  {
    this->Internal->FinishBundle();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Contour Tree Depth Image writer: closing the bundle failed: " << e.what());
  }
}

int vtkContourTreeDepthImageWriter::GetOpenBundleTimeSteps() const
{
  return this->Internal->Bundle ? int(this->Internal->Bundle->GetNumberOfTimeSteps()) : 0;
}

void vtkContourTreeDepthImageWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n"
     << indent << "CameraMode: " << this->CameraMode << "\n"
     << indent << "Resolution: " << this->Resolution[0] << " x " << this->Resolution[1] << "\n"
     << indent << "MaximumLayers: " << this->MaximumLayers << "\n"
     << indent << "SubCellStep: " << this->SubCellStep << "\n"
     << indent << "TimeStepsPerBundle: " << this->TimeStepsPerBundle << "\n";
}
