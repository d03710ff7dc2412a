// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeFrameCounters.h"

#include "vtkCompositeRepresentation.h"
#include "vtkObjectFactory.h"
#include "vtkTaskVolumeMapper.h"
#include "vtkTaskVolumeRepresentation.h"

#include <algorithm>

vtkStandardNewMacro(vtkTaskVolumeFrameCounters);

void vtkTaskVolumeFrameCounters::SetDisplay(vtkObject* display)
{
  this->Display = display;
  this->Modified();
}

vtkIdType* vtkTaskVolumeFrameCounters::GetFrameCounters()
{
  std::fill(this->Counters, this->Counters + vtkTaskVolumeMapper::NumberOfFrameCounters, 0);
  vtkObject* display = this->Display;
  if (auto* composite = vtkCompositeRepresentation::SafeDownCast(display))
    display = composite->GetActiveRepresentation();
  if (auto* task = vtkTaskVolumeRepresentation::SafeDownCast(display))
  {
    const vtkIdType* c = task->GetFrameCounters();
    std::copy(c, c + vtkTaskVolumeMapper::NumberOfFrameCounters, this->Counters);
  }
  return this->Counters;
}
