// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeDepthImageWriter.h"

#include "Core/DepthImageScene.h"
#include "LdiBundleWriter.h"
#include "LdiCinemaIndex.h"
#include "vtkContourTreeFieldData.h"
#include "vtkImagePieceGather.h"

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

  // Every rank checks its piece; all agree before gathering.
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

  int whole[6];
  if (controller && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  else
    input->GetExtent(whole);
  const auto allScalars = vtkImagePieceGather::Gather(controller, input, scalars, whole, true);
  const auto allBranches = vtkImagePieceGather::Gather(controller, input, branchIds, whole, true);
  const auto allArcs = vtkImagePieceGather::Gather(controller, input, arcIds, whole, true);
  if (rank != 0)
    return 1; // rank 0 renders and writes

  const auto start = std::chrono::steady_clock::now();
  const raysuite::ctdi::GridTopology grid(whole[1] - whole[0] + 1, whole[3] - whole[2] + 1, whole[5] - whole[4] + 1);
  ContourTreeSegmentation s;
  error = vtkContourTreeFieldData::Load(input->GetFieldData(), allArcs, s);
  if (error.empty() && std::size_t(grid.VertexCount()) != s.Tree.VertexArc.size())
    error = "the field data describe another grid";
  if (!error.empty())
    return fail("Contour Tree Depth Image writer: the contour tree in the input is unusable: " + error + ".");

  double origin[3], spacing[3];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  std::array<double, 3> o, sp;
  for (int a = 0; a < 3; ++a)
  {
    o[a] = origin[a] + spacing[a] * whole[2 * a];
    sp[a] = spacing[a];
  }
  std::vector<float> values(std::size_t(grid.VertexCount()));
  {
    const auto range = vtk::DataArrayValueRange<1>(allScalars);
    std::copy(range.begin(), range.end(), values.begin());
  }
  std::vector<ldi::View> views;
  try
  {
    const raysuite::ctdi::DepthImageScene scene(s, grid, std::move(values), o, sp);

    // Cameras.
    double center[3], radius2 = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double extent = sp[a] * double(grid.Dimensions()[a] - 1);
      center[a] = o[a] + 0.5 * extent;
      radius2 += 0.25 * extent * extent;
    }
    const double radius = std::sqrt(radius2);
    std::vector<ldi::Camera> cameras;
    ldi::Camera base{};
    base.ViewAngle = this->CameraViewAngle;
    base.Parallel = this->CameraParallelProjection;
    base.ParallelScale = this->CameraParallelScale;
    base.Width = this->Resolution[0];
    base.Height = this->Resolution[1];
    if (this->CameraMode == FIT)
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
        base.Position[a] = this->CameraPosition[a];
        base.FocalPoint[a] = this->CameraFocalPoint[a];
        base.ViewUp[a] = this->CameraViewUp[a];
      }
      const int n = this->CameraMode == ORBIT ? this->OrbitCameras : 1;
      double up[3] = { base.ViewUp[0], base.ViewUp[1], base.ViewUp[2] };
      const double len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
      for (double& u : up)
        u /= (len > 0 ? len : 1);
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
    }
    raysuite::ctdi::RenderOptions options;
    options.MaximumLayers = std::uint32_t(this->MaximumLayers);
    options.SubCellStep = this->SubCellStep;
    options.StoreScalars = this->StoreScalars;
    const std::size_t steps = std::max<std::size_t>(1, internal.Times.size());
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
      views.push_back(scene.Render(cameras[c], options, nullptr, [&](double f) {
        this->UpdateProgress((double(internal.Current) + (double(c) + f) / double(cameras.size())) / double(steps));
      }));
    }

    if (internal.Current == 0)
    {
      ldi::WriteOptions wo;
      wo.Depth = this->FloatDepth ? ldi::DepthStorage::Float32 : ldi::DepthStorage::Quantized16;
      wo.DeflateLevel = this->DeflateLevel;
      internal.Bundle = std::make_unique<ldi::LdiBundleWriter>(this->FileName, wo);
      internal.Rows.clear();
      this->FragmentCount = 0;
      this->StoredBytes = 0;
      this->RenderSeconds = 0;
    }
    const double time = internal.Times.empty()
      ? (input->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()) ? input->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()) : 0.0)
      : internal.Times[internal.Current];
    this->RenderSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ldi::TimeStep step{ time, scene.Branches(), views };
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
    return fail(std::string("Contour Tree Depth Image writer: ") + e.what());
  }

  ++internal.Current;
  if (internal.Current < internal.Times.size())
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  internal.Current = 0;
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
    return fail(std::string("Contour Tree Depth Image writer: ") + e.what());
  }
  return 1;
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
