// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeBrickReader.h"

#include "BrickFile.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <string>

vtkStandardNewMacro(vtkTaskVolumeBrickReader);

struct vtkTaskVolumeBrickReader::Internals
{
  std::unique_ptr<raysuite::tv::BrickFileReader> File;
  std::string Opened;
};

vtkTaskVolumeBrickReader::vtkTaskVolumeBrickReader()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
}

vtkTaskVolumeBrickReader::~vtkTaskVolumeBrickReader()
{
  this->SetFileName(nullptr);
}

int vtkTaskVolumeBrickReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  Internals& in = *this->Internal;
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No brick file to read.");
    return 0;
  }
  try
  {
    if (!in.File || in.Opened != this->FileName)
    {
      in.File = std::make_unique<raysuite::tv::BrickFileReader>(this->FileName);
      in.Opened = this->FileName;
    }
  }
  catch (const std::exception& e)
  {
    in.File.reset();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const raysuite::tv::BrickFileInfo& info = in.File->Info();
  const auto pd = info.PreviewDims();
  int whole[6];
  double spacing[3];
  for (int a = 0; a < 3; ++a)
  {
    whole[2 * a] = 0;
    whole[2 * a + 1] = int(pd[a] - 1);
    // The preview spans the volume's bounds exactly.
    const double extentLength =
      info.Spacing[a] * double(std::max<std::int64_t>(0, info.Dims[a] - 1));
    spacing[a] = pd[a] > 1 ? extentLength / double(pd[a] - 1) : info.Spacing[a];
  }
  this->ValueRange[0] = info.ValueMin, this->ValueRange[1] = info.ValueMax;
  this->NonFiniteValues = vtkIdType(info.NonFinite);
  if (info.RangeFromBricks)
    vtkWarningMacro(
      << this->FileName << ": the stored value range is not finite (written by an older RaySuite); "
      << "using the finite extrema of its bricks, which may be narrower. Write the bricks again "
      << "for the exact finite range.");
  vtkInformation* outInfo = out->GetInformationObject(0);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), info.Origin.data(), 3);
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 1);
  return 1;
}

int vtkTaskVolumeBrickReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  Internals& in = *this->Internal;
  if (!in.File)
    return 0;
  vtkInformation* outInfo = out->GetInformationObject(0);
  vtkImageData* image = vtkImageData::GetData(outInfo);
  int extent[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent);
  double spacing[3];
  outInfo->Get(vtkDataObject::SPACING(), spacing);
  const raysuite::tv::BrickFileInfo& info = in.File->Info();
  image->SetExtent(extent);
  image->SetSpacing(spacing);
  image->SetOrigin(info.Origin.data());
  const auto pd = info.PreviewDims();
  vtkNew<vtkFloatArray> values;
  values->SetName(info.ArrayName.c_str());
  values->SetNumberOfTuples(image->GetNumberOfPoints());
  vtkIdType n = 0;
  for (int k = extent[4]; k <= extent[5]; ++k)
    for (int j = extent[2]; j <= extent[3]; ++j)
      for (int i = extent[0]; i <= extent[1]; ++i)
        values->SetValue(n++, info.Preview[std::size_t(i + pd[0] * (j + pd[1] * k))]);
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkStringArray> file;
  file->SetName(FileArrayName());
  file->InsertNextValue(this->FileName);
  image->GetFieldData()->AddArray(file);
  return 1;
}

void vtkTaskVolumeBrickReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
