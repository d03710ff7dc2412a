// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeDepthImageWriter.h"

#include "Core/BlockOwnership.h"
#include "Core/DepthImageScene.h"
#include "Core/FragmentMerge.h"
#include "Core/FragmentPacking.h"
#include "LdiBundleWriter.h"
#include "LdiCinemaIndex.h"
#include "vtkContourTreeFieldData.h"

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
#include <string>
#include <vector>

vtkStandardNewMacro(vtkContourTreeDepthImageWriter);

namespace ldi = raysuite::ldi;
using raysuite::ctdi::ContourTreeSegmentation;

struct vtkContourTreeDepthImageWriter::Internals
{
  std::unique_ptr<ldi::LdiBundleWriter> Bundle;
  std::vector<double> Times;
  std::size_t Current = 0;
  std::vector<ldi::CinemaRow> Rows;
};

namespace
{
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
} // namespace

vtkContourTreeDepthImageWriter::vtkContourTreeDepthImageWriter()
  : Internal(new Internals)
{

  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkContourTreeDepthImageWriter::~vtkContourTreeDepthImageWriter()
{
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
  if (this->WriteAllTimeSteps && in->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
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
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkMultiProcessController* controller =
    (this->Controller && this->Controller->GetNumberOfProcesses() > 1) ? this->Controller : nullptr;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  auto fail = [&](const std::string& message) {
    vtkErrorMacro(<< message);
    internal.Bundle.reset();
    internal.Current = 0;
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    this->SetErrorCode(1);
    return 0;
  };
  if (!this->FileName || !*this->FileName)
    return fail("Contour Tree Depth Image writer: no file name.");

  // Every rank checks its piece; all agree before rendering.
  std::string error;
  vtkDataArray* branchIds = input ? input->GetPointData()->GetArray("BranchId") : nullptr;
  vtkDataArray* arcIds = input ? input->GetPointData()->GetArray("ArcId") : nullptr;
  auto* scalarName = input ? vtkStringArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("ContourTreeScalars")) : nullptr;
  vtkDataArray* scalars = (input && scalarName && scalarName->GetNumberOfValues() == 1)
    ? input->GetPointData()->GetArray(scalarName->GetValue(0).c_str())
    : nullptr;
  if (!input)
    error = "the input is not image data";
  else if (!branchIds || !arcIds || !scalarName)
    error = "the input is not the image output of Contour Tree Segmentation (BranchId, ArcId or "
            "the tree in field data are missing)";
  else if (!scalars)
    error = "the segmented scalar array '" + scalarName->GetValue(0) + "' is missing from the input";
  int bad = error.empty() ? 0 : 1, anyBad = bad;
  if (controller)
    controller->AllReduce(&bad, &anyBad, 1, vtkCommunicator::LOGICAL_OR_OP);
  if (anyBad)
    return fail("Contour Tree Depth Image writer: " + (error.empty() ? std::string("another rank rejected its piece") : error) + ".");

  // Which cells this rank renders: every rank's extent (relative to the
  // whole extent), each cell to the lowest rank holding its corners.
  int whole[6];
  if (controller && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  else
    input->GetExtent(whole);
  int piece[6];
  input->GetExtent(piece);
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  int mine[6] = { 0, -1, 0, -1, 0, -1 };
  if (input->GetNumberOfPoints() > 0)
    for (int i = 0; i < 6; ++i)
      mine[i] = piece[i] - whole[2 * (i / 2)];
  std::vector<int> all(std::size_t(6 * ranks));
  if (controller)
    controller->AllGather(mine, all.data(), 6);
  else
    std::copy(mine, mine + 6, all.begin());
  std::vector<std::array<std::int64_t, 6>> extents(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
    for (int i = 0; i < 6; ++i)
      extents[std::size_t(r)][std::size_t(i)] = all[std::size_t(6 * r + i)];
  std::array<std::int64_t, 3> wholeDims;
  std::int64_t wholeCells = 1;
  for (int a = 0; a < 3; ++a)
  {
    wholeDims[a] = std::int64_t(whole[2 * a + 1]) - whole[2 * a] + 1;
    wholeCells *= std::max<std::int64_t>(0, wholeDims[a] - 1);
  }
  // The same on every rank (all hold all extents): every rank fails alike.
  for (int r = 0; r < ranks; ++r)
    for (int a = 0; a < 3; ++a)
    {
      const auto& e = extents[std::size_t(r)];
      if (e[std::size_t(2 * a + 1)] >= e[std::size_t(2 * a)] &&
        (e[std::size_t(2 * a)] < 0 || e[std::size_t(2 * a + 1)] >= wholeDims[a]))
        return fail("Contour Tree Depth Image writer: the piece of rank " + std::to_string(r) +
          " reaches beyond the whole extent.");
    }
  const auto owned = raysuite::ctdi::BlockOwnership::Assign(extents, error);
  if (!error.empty())
    return fail("Contour Tree Depth Image writer: the pieces cannot be split into blocks: " + error + ".");
  std::int64_t ownedCells = 0;
  for (const auto& c : owned)
    ownedCells += c.Count();
  if (ownedCells != wholeCells)
    return fail("Contour Tree Depth Image writer: the pieces hold " + std::to_string(ownedCells) + " of the " +
      std::to_string(wholeCells) + " cells of the whole extent.");
  const raysuite::ctdi::CellBox& cells = owned[std::size_t(rank)];
  raysuite::ctdi::BlockPlacement block;
  block.WholeDims = wholeDims;
  int blockExtent[6] = { 0, -1, 0, -1, 0, -1 };
  if (!cells.Empty())
    for (int a = 0; a < 3; ++a)
    {
      block.Offset[a] = cells.Lo[a];
      block.Dims[a] = cells.Hi[a] - cells.Lo[a] + 1;
      blockExtent[2 * a] = int(cells.Lo[a]) + whole[2 * a];
      blockExtent[2 * a + 1] = int(cells.Hi[a]) + whole[2 * a];
    }

  const auto start = std::chrono::steady_clock::now();
  double origin[3], spacing[3];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  std::array<double, 3> o, sp;
  for (int a = 0; a < 3; ++a)
  {
    o[a] = origin[a] + spacing[a] * whole[2 * a];
    sp[a] = spacing[a];
  }
  // What every rank renders must agree: the grid's placement and the camera
  // and render settings are those of the lowest rank that holds points (in
  // pvbatch --symmetric each rank sets its own writer's properties; an
  // empty piece may not know the origin).
  struct Settings
  {
    double Origin[3], Spacing[3], Position[3], FocalPoint[3], ViewUp[3], ViewAngle, ParallelScale, SubCellStep;
    int CameraMode, Parallel, OrbitCameras, Resolution[2], MaximumLayers, StoreScalars;
  } settings;
  for (int a = 0; a < 3; ++a)
  {
    settings.Origin[a] = o[a];
    settings.Spacing[a] = sp[a];
    settings.Position[a] = this->CameraPosition[a];
    settings.FocalPoint[a] = this->CameraFocalPoint[a];
    settings.ViewUp[a] = this->CameraViewUp[a];
  }
  settings.ViewAngle = this->CameraViewAngle;
  settings.ParallelScale = this->CameraParallelScale;
  settings.SubCellStep = this->SubCellStep;
  settings.CameraMode = this->CameraMode;
  settings.Parallel = this->CameraParallelProjection ? 1 : 0;
  settings.OrbitCameras = this->OrbitCameras;
  settings.Resolution[0] = this->Resolution[0];
  settings.Resolution[1] = this->Resolution[1];
  settings.MaximumLayers = this->MaximumLayers;
  settings.StoreScalars = this->StoreScalars ? 1 : 0;
  if (controller)
  {
    int candidate = input->GetNumberOfPoints() > 0 ? rank : ranks, root = candidate;
    controller->AllReduce(&candidate, &root, 1, vtkCommunicator::MIN_OP);
    if (root >= ranks)
      root = 0;
    std::vector<double> d{ settings.ViewAngle, settings.ParallelScale, settings.SubCellStep };
    for (const double* v : { settings.Origin, settings.Spacing, settings.Position, settings.FocalPoint, settings.ViewUp })
      d.insert(d.end(), v, v + 3);
    std::vector<int> i{ settings.CameraMode, settings.Parallel, settings.OrbitCameras, settings.Resolution[0],
      settings.Resolution[1], settings.MaximumLayers, settings.StoreScalars };
    controller->Broadcast(d.data(), vtkIdType(d.size()), root);
    controller->Broadcast(i.data(), vtkIdType(i.size()), root);
    settings.ViewAngle = d[0];
    settings.ParallelScale = d[1];
    settings.SubCellStep = d[2];
    std::size_t at = 3;
    for (double* v : { settings.Origin, settings.Spacing, settings.Position, settings.FocalPoint, settings.ViewUp })
      for (int a = 0; a < 3; ++a)
        v[a] = d[at++];
    settings.CameraMode = i[0];
    settings.Parallel = i[1];
    settings.OrbitCameras = i[2];
    settings.Resolution[0] = i[3];
    settings.Resolution[1] = i[4];
    settings.MaximumLayers = i[5];
    settings.StoreScalars = i[6];
    for (int a = 0; a < 3; ++a)
    {
      o[a] = settings.Origin[a];
      sp[a] = settings.Spacing[a];
    }
  }

  // This rank's block: the tree (global) and its points' arcs and values.
  ContourTreeSegmentation s;
  std::unique_ptr<raysuite::ctdi::DepthImageScene> scene;
  error = vtkContourTreeFieldData::LoadBlock(input->GetFieldData(), arcIds, piece, blockExtent, whole, s);
  if (!error.empty())
    error = "the contour tree in the input is unusable: " + error;
  else
    try
    {
      std::vector<float> values(std::size_t(cells.Empty() ? 0 : block.VertexCount()));
      std::int64_t pd[3];
      for (int a = 0; a < 3; ++a)
        pd[a] = std::int64_t(piece[2 * a + 1]) - piece[2 * a] + 1;
      if (!values.empty() && (scalars->GetNumberOfComponents() != 1 || scalars->GetNumberOfTuples() != pd[0] * pd[1] * pd[2]))
        throw std::invalid_argument("the segmented scalars do not match the piece's extent");
      auto copy = [&](const auto* v) {
        std::size_t at = 0;
        for (int k = blockExtent[4]; k <= blockExtent[5]; ++k)
          for (int j = blockExtent[2]; j <= blockExtent[3]; ++j)
          {
            const auto* row = v + (blockExtent[0] - piece[0]) + pd[0] * ((j - piece[2]) + pd[1] * (k - piece[4]));
            for (std::int64_t i = 0; i < block.Dims[0]; ++i)
              values[at++] = float(row[i]);
          }
      };
      if (!values.empty())
        switch (scalars->GetDataType())
        {
          vtkTemplateMacro(copy(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0))));
          default:
            throw std::invalid_argument(std::string("unsupported scalar type ") + scalars->GetDataTypeAsString());
        }
      scene = std::make_unique<raysuite::ctdi::DepthImageScene>(s, block, std::move(values), o, sp);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  bad = error.empty() ? 0 : 1;
  anyBad = bad;
  if (controller)
    controller->AllReduce(&bad, &anyBad, 1, vtkCommunicator::LOGICAL_OR_OP);
  if (anyBad)
    return fail("Contour Tree Depth Image writer: " + (error.empty() ? std::string("another rank rejected its piece") : error) + ".");

  // Cameras (the whole volume's, the same on every rank).
  double center[3], radius2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = sp[a] * double(wholeDims[a] - 1);
    center[a] = o[a] + 0.5 * extent;
    radius2 += 0.25 * extent * extent;
  }
  const double radius = std::sqrt(radius2);
  std::vector<ldi::Camera> cameras;
  ldi::Camera base{};
  base.ViewAngle = settings.ViewAngle;
  base.Parallel = (settings.Parallel != 0);
  base.ParallelScale = settings.ParallelScale;
  base.Width = settings.Resolution[0];
  base.Height = settings.Resolution[1];
  if (settings.CameraMode == FIT)
  {
    // ParaView's Reset Camera: looking down -z, up +y, the bounding sphere in view.
    const double distance = radius / std::sin(base.ViewAngle * M_PI / 360.0);
    for (int a = 0; a < 3; ++a)
    {
      base.FocalPoint[a] = center[a];
      base.Position[a] = center[a] + (a == 2 ? distance : 0.0);
      base.ViewUp[a] = a == 1 ? 1.0 : 0.0;
    }
    if (base.Parallel)
      base.ParallelScale = radius;
    cameras.push_back(base);
  }
  else
  {
    for (int a = 0; a < 3; ++a)
    {
      base.Position[a] = settings.Position[a];
      base.FocalPoint[a] = settings.FocalPoint[a];
      base.ViewUp[a] = settings.ViewUp[a];
    }
    const int n = settings.CameraMode == ORBIT ? settings.OrbitCameras : 1;
    double up[3] = { base.ViewUp[0], base.ViewUp[1], base.ViewUp[2] };
    const double len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    for (double& u : up)
      u /= (len > 0 ? len : 1);
    for (int i = 0; i < n; ++i)
    {
      ldi::Camera c = base;
      const double offset[3] = { base.Position[0] - base.FocalPoint[0], base.Position[1] - base.FocalPoint[1],
        base.Position[2] - base.FocalPoint[2] };
      double rotated[3];
      Rotate(offset, up, 2 * M_PI * i / n, rotated);
      for (int a = 0; a < 3; ++a)
        c.Position[a] = base.FocalPoint[a] + rotated[a];
      cameras.push_back(c);
    }
  }
  for (std::size_t c = 0; c < cameras.size(); ++c)
  {
    const std::string problem = ldi::FindCameraProblem([&] {
      ldi::Camera probe = cameras[c];
      probe.Near = 0;
      probe.Far = 1;
      return probe;
    }());
    if (!problem.empty())
      return fail("Contour Tree Depth Image writer: camera " + std::to_string(c) + ": " + problem);
  }
  if (internal.Current == 0)
  {
    this->FragmentCount = 0;
    this->StoredBytes = 0;
    this->RenderSeconds = 0;
    this->RenderedFragments = 0;
    this->SentBytes = 0;
    this->ReceivedBytes = 0;
  }

  // Every rank renders its block; rank 0 gathers the fragments (only them),
  // merges them in depth order and writes. Rank 0's failures are kept until
  // every rank has done its collectives, then shared.
  raysuite::ctdi::RenderOptions options;
  options.MaximumLayers = std::uint32_t(settings.MaximumLayers);
  options.SubCellStep = settings.SubCellStep;
  options.StoreScalars = settings.StoreScalars != 0;
  const std::size_t steps = std::max<std::size_t>(1, internal.Times.size());
  std::vector<ldi::View> views;
  std::string rootError;
  for (std::size_t c = 0; c < cameras.size(); ++c)
  {
    const auto progress = [&](double f) {
      this->UpdateProgress((double(internal.Current) + (double(c) + f) / double(cameras.size())) / double(steps));
    };
    raysuite::ctdi::RenderCounters counters;
    try
    {
      if (!controller)
      {
        views.push_back(scene->Render(cameras[c], options, &counters, progress));
        this->RenderedFragments += vtkIdType(counters.Fragments);
        continue;
      }
      raysuite::ctdi::BlockFragments fragments;
      fragments.View = scene->RenderBlock(cameras[c], options, fragments.Entry, &counters, progress);
      this->RenderedFragments += vtkIdType(counters.Fragments);
      std::vector<char> bytes;
      if (rank != 0)
        bytes = raysuite::ctdi::FragmentPacking::Pack(fragments);
      vtkIdType length = vtkIdType(bytes.size());
      std::vector<vtkIdType> lengths(std::size_t(ranks), 0), offsets(std::size_t(ranks), 0);
      controller->Gather(&length, lengths.data(), 1, 0);
      vtkIdType total = 0;
      for (int r = 0; r < ranks; ++r)
      {
        offsets[std::size_t(r)] = total;
        total += lengths[std::size_t(r)];
      }
      std::vector<char> received(rank == 0 ? std::size_t(std::max<vtkIdType>(total, 1)) : 1);
      controller->GatherV(bytes.data(), received.data(), length, lengths.data(), offsets.data(), 0);
      this->SentBytes += length;
      if (rank != 0)
        continue;
      this->ReceivedBytes += total;
      try
      {
        std::vector<raysuite::ctdi::BlockFragments> others;
        others.reserve(std::size_t(ranks));
        for (int r = 1; r < ranks; ++r)
          others.push_back(raysuite::ctdi::FragmentPacking::Unpack(received.data() + offsets[std::size_t(r)],
            std::size_t(lengths[std::size_t(r)]), fragments.View.Cam));
        std::vector<const raysuite::ctdi::BlockFragments*> blocks{ &fragments };
        for (const auto& b : others)
          blocks.push_back(&b);
        views.push_back(raysuite::ctdi::FragmentMerge::Merge(
          fragments.View.Cam, blocks, options.MaximumLayers, options.RootEntryFragments, this->KeepBlockEntryFragments));
      }
      catch (const std::exception& e)
      {
        rootError = e.what();
      }
    }
    catch (const std::exception& e)
    {
      // The render fails alike on every rank (same cameras, same options).
      return fail(std::string("Contour Tree Depth Image writer: ") + e.what());
    }
  }

  if (rank == 0 && rootError.empty())
    try
    {
      if (internal.Current == 0)
      {
        ldi::WriteOptions wo;
        wo.Depth = this->FloatDepth ? ldi::DepthStorage::Float32 : ldi::DepthStorage::Quantized16;
        wo.DeflateLevel = this->DeflateLevel;
        internal.Bundle = std::make_unique<ldi::LdiBundleWriter>(this->FileName, wo);
        internal.Rows.clear();
      }
      const double time = internal.Times.empty()
        ? (input->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()) ? input->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()) : 0.0)
        : internal.Times[internal.Current];
      this->RenderSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const ldi::TimeStep step{ time, scene->Branches(), views };
      for (const auto& stored : internal.Bundle->AppendTimeStep(step))
      {
        this->StoredBytes += vtkIdType(stored.StoredBytes);
        this->FragmentCount += vtkIdType(stored.Fragments);
      }
      const std::string file = this->FileName;
      const std::string base_name = file.substr(file.find_last_of('/') + 1);
      for (std::size_t v = 0; v < views.size(); ++v)
      {
        ldi::CinemaRow row;
        row.Time = time;
        row.TimeStep = internal.Current;
        row.View = v;
        ldi::CameraAngles(views[v].Cam, row.Phi, row.Theta);
        row.File = base_name;
        internal.Rows.push_back(row);
      }
    }
    catch (const std::exception& e)
    {
      rootError = e.what();
    }
  if (rank != 0)
    this->RenderSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!this->ShareRootError(rootError))
    return fail("Contour Tree Depth Image writer: " + (rootError.empty() ? std::string("rank 0 failed to write") : rootError) + ".");

  ++internal.Current;
  if (internal.Current < internal.Times.size())
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  internal.Current = 0;
  std::string rootError2;
  if (rank == 0)
    try
    {
      internal.Bundle->Close();
      internal.Bundle.reset();
      if (this->WriteCinemaIndex)
      {
        const std::string file = this->FileName;
        const auto slash = file.find_last_of('/');
        ldi::WriteCinemaIndex(slash == std::string::npos ? "." : file.substr(0, slash), internal.Rows);
      }
    }
    catch (const std::exception& e)
    {
      rootError2 = e.what();
    }
  if (!this->ShareRootError(rootError2))
    return fail("Contour Tree Depth Image writer: " + (rootError2.empty() ? std::string("rank 0 failed to write") : rootError2) + ".");

  // Every rank's counters on every rank (three numbers per rank).
  const vtkIdType counters[3] = { this->RenderedFragments, this->SentBytes, this->ReceivedBytes };
  std::vector<vtkIdType> table(std::size_t(3 * ranks));
  if (controller)
    controller->AllGather(counters, table.data(), 3);
  else
    std::copy(counters, counters + 3, table.begin());
  std::string json = "[";
  for (int r = 0; r < ranks; ++r)
    json += std::string(r ? ", " : "") + "{\"rank\": " + std::to_string(r) + ", \"fragments_rendered\": " +
      std::to_string(table[std::size_t(3 * r)]) + ", \"bytes_sent\": " + std::to_string(table[std::size_t(3 * r + 1)]) +
      ", \"bytes_received\": " + std::to_string(table[std::size_t(3 * r + 2)]) + "}";
  this->RankCounters = json + "]";
  return 1;
}

bool vtkContourTreeDepthImageWriter::ShareRootError(std::string& error)
{
  vtkMultiProcessController* controller =
    (this->Controller && this->Controller->GetNumberOfProcesses() > 1) ? this->Controller : nullptr;
  int ok = error.empty() ? 1 : 0;
  if (controller)
    controller->Broadcast(&ok, 1, 0);
  return ok == 1;
}

void vtkContourTreeDepthImageWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n"
     << indent << "CameraMode: " << this->CameraMode << "\n"
     << indent << "Resolution: " << this->Resolution[0] << " x " << this->Resolution[1] << "\n"
     << indent << "MaximumLayers: " << this->MaximumLayers << "\n"
     << indent << "SubCellStep: " << this->SubCellStep << "\n";
}
