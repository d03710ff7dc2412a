// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeBrickWriter.h"

#include "BrickFile.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <vector>

vtkStandardNewMacro(vtkTaskVolumeBrickWriter);

vtkTaskVolumeBrickWriter::vtkTaskVolumeBrickWriter()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkTaskVolumeBrickWriter::~vtkTaskVolumeBrickWriter()
{
  this->SetFileName(nullptr);
}

int vtkTaskVolumeBrickWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

void vtkTaskVolumeBrickWriter::WriteData()
{
  vtkImageData* image = vtkImageData::SafeDownCast(this->GetInput());
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No file name to write the bricks to.");
    return;
  }
  if (!image || image->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro("Task Volume bricks: the input image is empty.");
    return;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, image);
  if (!scalars || scalars->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    vtkErrorMacro("Task Volume bricks need point scalars (select a point array).");
    return;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    // Bricks hold one value per voxel; writing component 0 would be silent.
    vtkErrorMacro("Task Volume bricks hold one value per voxel, but "
      << (scalars->GetName() ? scalars->GetName() : "the array") << " has "
      << scalars->GetNumberOfComponents()
      << " components: write one component or the magnitude (e.g. a Calculator with mag(...)).");
    return;
  }
  int extent[6], whole[6];
  image->GetExtent(extent);
  vtkStreamingDemandDrivenPipeline::GetWholeExtent(this->GetInputInformation(), whole);
  if (!std::equal(extent, extent + 6, whole))
  {
    vtkErrorMacro("Task Volume bricks: this process holds only part of the image (extent "
      << extent[0] << ".." << extent[1] << ", " << extent[2] << ".." << extent[3] << ", "
      << extent[4] << ".." << extent[5] << "); write from one process.");
    return;
  }
  std::vector<float> values(std::size_t(scalars->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
    values[std::size_t(i)] = float(scalars->GetComponent(i, 0));
  raysuite::tv::ScalarVolume volume;
  int dims[3];
  image->GetDimensions(dims);
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    volume.Dims[a] = dims[a];
    volume.Offset[a] = extent[2 * a];
    volume.Origin[a] = origin[a];
    volume.Spacing[a] = spacing[a];
  }
  volume.Values = values.data();
  try
  {
    raysuite::tv::WriteBrickFile(this->FileName, volume, this->BrickSize,
      scalars->GetName() ? scalars->GetName() : "scalars", this->Compress,
      [this](double fraction) { this->UpdateProgress(fraction); });
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Task Volume bricks: " << e.what());
  }
}

void vtkTaskVolumeBrickWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n"
     << indent << "BrickSize: " << this->BrickSize << "\n"
     << indent << "Compress: " << this->Compress << "\n";
}
