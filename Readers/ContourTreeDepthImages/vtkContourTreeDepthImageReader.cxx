// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeDepthImageReader.h"

#include "LayeredDepthCompositor.h"
#include "LdiBundleReader.h"
#include "vtkLayeredDepthImageData.h"

#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkContourTreeDepthImageReader);

namespace ldi = raysuite::ldi;

struct vtkContourTreeDepthImageReader::Internals
{
  std::unique_ptr<ldi::LdiBundleReader> Bundle;
  std::string OpenPath;
  raysuite::ctdi::LayeredDepthCompositor Compositor;
};

vtkContourTreeDepthImageReader::vtkContourTreeDepthImageReader()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
}

vtkContourTreeDepthImageReader::~vtkContourTreeDepthImageReader()
{
  this->SetFileName(nullptr);
}

int vtkContourTreeDepthImageReader::CanReadFile(const char* fileName)
{
  try
  {
    ldi::LdiBundleReader probe(fileName ? fileName : "");
    return 1;
  }
  catch (const std::exception&)
  {
    return 0;
  }
}

int vtkContourTreeDepthImageReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Internals& internal = *this->Internal;
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("LDI Reader: no file name.");
    return 0;
  }
  try
  {
    if (!internal.Bundle || internal.OpenPath != this->FileName)
    {
      internal.Bundle.reset();
      internal.Bundle = std::make_unique<ldi::LdiBundleReader>(this->FileName);
      internal.OpenPath = this->FileName;
    }
  }
  catch (const std::exception& e)
  {
    internal.OpenPath.clear();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const auto& steps = internal.Bundle->GetTimeStepInfos();
  if (steps.empty())
  {
    vtkErrorMacro("LDI Reader: '" << this->FileName << "' holds no time step.");
    return 0;
  }
  this->NumberOfViews = int(steps.front().Views.size());
  const auto& cam = steps.front().Views.empty() ? ldi::Camera{} : steps.front().Views.front().Cam;
  vtkInformation* out = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, std::max(0, cam.Width - 1), 0, std::max(0, cam.Height - 1), 0, 0 };
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  const std::vector<double> times = internal.Bundle->GetTimes();
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), int(times.size()));
  const double range[2] = { times.front(), times.back() };
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkContourTreeDepthImageReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Internals& internal = *this->Internal;
  if (!internal.Bundle)
    return 0;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  const std::vector<double> times = internal.Bundle->GetTimes();
  std::size_t step = 0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    // The last time step not after the requested time.
    const double t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    while (step + 1 < times.size() && times[step + 1] <= t)
      ++step;
  }
  const auto& info = internal.Bundle->GetTimeStepInfo(step);
  if (std::size_t(this->ViewIndex) >= info.Views.size())
  {
    vtkErrorMacro("LDI Reader: view " << this->ViewIndex << " requested, time step " << step
                                      << " of '" << this->FileName << "' has " << info.Views.size()
                                      << ".");
    return 0;
  }
  try
  {
    this->UpdateProgress(0.1);
    const std::vector<ldi::Branch> branches = internal.Bundle->ReadBranches(step);
    const ldi::View view = internal.Bundle->ReadView(step, std::size_t(this->ViewIndex));
    this->UpdateProgress(0.7);
    std::vector<std::uint8_t> rgba;
    raysuite::ctdi::ShadingOptions shading;
    shading.Background = { 0.32f, 0.34f, 0.43f, 1.f }; // ParaView's default background
    internal.Compositor.Composite(view,
      raysuite::ctdi::LayeredDepthCompositor::ColorByValue(
        branches, raysuite::ctdi::BranchColorMap::HSV, 0.5f),
      shading, rgba);
    vtkLayeredDepthImageData::Store(view, branches, rgba, output);
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), times[step]);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkContourTreeDepthImageReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n"
     << indent << "ViewIndex: " << this->ViewIndex << "\n";
}
