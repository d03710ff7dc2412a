// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeRepresentation.h"

#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkTaskVolumeMapper.h"

#include <algorithm>

vtkStandardNewMacro(vtkTaskVolumeRepresentation);

vtkTaskVolumeRepresentation::vtkTaskVolumeRepresentation()
{
  this->VolumeMapper = vtkSmartPointer<vtkTaskVolumeMapper>::New();
  this->Actor->SetMapper(this->VolumeMapper);
}

vtkTaskVolumeRepresentation::~vtkTaskVolumeRepresentation() = default;

vtkTaskVolumeMapper* vtkTaskVolumeRepresentation::TaskMapper() const
{
  return static_cast<vtkTaskVolumeMapper*>(this->VolumeMapper.GetPointer());
}

void vtkTaskVolumeRepresentation::SetBlockSize(int v)
{
  this->TaskMapper()->SetBlockSize(v);
}
void vtkTaskVolumeRepresentation::SetTileSize(int v)
{
  this->TaskMapper()->SetTileSize(v);
}
void vtkTaskVolumeRepresentation::SetTaskSampleDistance(double v)
{
  this->TaskMapper()->SetSampleDistance(v);
}
void vtkTaskVolumeRepresentation::SetSkipEmptyBlocks(bool v)
{
  this->TaskMapper()->SetSkipEmptyBlocks(v);
}
void vtkTaskVolumeRepresentation::SetOpacityCulling(bool v)
{
  this->TaskMapper()->SetOpacityCulling(v);
}
void vtkTaskVolumeRepresentation::SetPriorityScheduling(bool v)
{
  this->TaskMapper()->SetPriorityScheduling(v);
}
void vtkTaskVolumeRepresentation::SetEarlyTermination(double v)
{
  this->TaskMapper()->SetEarlyTermination(v);
}
void vtkTaskVolumeRepresentation::SetTraceFile(const char* f)
{
  this->TaskMapper()->SetTraceFile(f);
}

vtkIdType* vtkTaskVolumeRepresentation::GetFrameCounters()
{
  const vtkIdType* c = this->TaskMapper()->GetFrameCounters();
  std::copy(c, c + 7, this->Counters);
  return this->Counters;
}
