// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceRankCounters.h"

#include "vtkCompositeRepresentation.h"
#include "vtkFluidSurfaceRepresentation.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkFluidSurfaceRankCounters);

void vtkFluidSurfaceRankCounters::SetDisplay(vtkObject* display)
{
  this->Display = display;
  this->Modified();
}

const char* vtkFluidSurfaceRankCounters::GetRankCounters()
{
  vtkObject* display = this->Display;
  if (auto* composite = vtkCompositeRepresentation::SafeDownCast(display))
  {
    display = composite->GetActiveRepresentation();
  }
  auto* surface = vtkFluidSurfaceRepresentation::SafeDownCast(display);
  return surface ? surface->GetRankCounters() : "[]";
}
