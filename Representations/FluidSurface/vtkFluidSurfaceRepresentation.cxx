// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceRepresentation.h"

#include "vtkFluidSurfaceMapper.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkFluidSurfaceRepresentation);

vtkFluidSurfaceRepresentation::vtkFluidSurfaceRepresentation()
{
  // Both the full and the LOD mapper ray cast: the surface has no cheaper
  // stand-in than itself (sampling is already image-space).
  this->Mapper->Delete();
  this->LODMapper->Delete();
  this->Mapper = vtkFluidSurfaceMapper::New();
  this->LODMapper = vtkFluidSurfaceMapper::New();
  this->SetupDefaults();
}

vtkFluidSurfaceMapper* vtkFluidSurfaceRepresentation::SurfaceMapper() const
{
  return static_cast<vtkFluidSurfaceMapper*>(this->Mapper);
}

#define RAYSUITE_FORWARD(Name, Type)                                                              \
  void vtkFluidSurfaceRepresentation::Set##Name(Type value)                                       \
  {                                                                                                \
    static_cast<vtkFluidSurfaceMapper*>(this->Mapper)->Set##Name(value);                          \
    static_cast<vtkFluidSurfaceMapper*>(this->LODMapper)->Set##Name(value);                       \
  }
RAYSUITE_FORWARD(SurfaceThreshold, double)
RAYSUITE_FORWARD(SamplingStep, double)
RAYSUITE_FORWARD(BisectionSteps, int)
RAYSUITE_FORWARD(OffsetCulling, bool)
RAYSUITE_FORWARD(CullingOffset, double)
RAYSUITE_FORWARD(AmbientOcclusionSamples, int)
RAYSUITE_FORWARD(AmbientOcclusionDistance, double)
RAYSUITE_FORWARD(Shadows, bool)
#undef RAYSUITE_FORWARD

vtkIdType* vtkFluidSurfaceRepresentation::GetFrameCounters()
{
  vtkFluidSurfaceMapper* m = this->SurfaceMapper();
  this->FrameCounters[0] = m->GetPrimaryRays();
  this->FrameCounters[1] = m->GetFirstPassHits();
  this->FrameCounters[2] = m->GetFullTraversals();
  this->FrameCounters[3] = m->GetKernelEvaluations();
  this->FrameCounters[4] = m->GetSamples();
  this->FrameCounters[5] = m->GetBisectionStepsTaken();
  this->FrameCounters[6] = m->GetAttributeInterpolations();
  this->FrameCounters[7] = m->GetAmbientOcclusionRays();
  this->FrameCounters[8] = m->GetShadowRays();
  return this->FrameCounters;
}

void vtkFluidSurfaceRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
