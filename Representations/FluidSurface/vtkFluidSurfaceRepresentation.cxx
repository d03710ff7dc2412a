// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceRepresentation.h"

#include "vtkBoundingBox.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkFluidSurfaceKernelCache.h"
#include "vtkFluidSurfaceMapper.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"
#include "vtkPVRenderView.h"
#include "vtkPropCollection.h"
#include "vtkProperty.h"
#include "vtkRenderer.h"

vtkStandardNewMacro(vtkFluidSurfaceRepresentation);

namespace
{
vtkMultiProcessController* Ranks()
{
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  return c && c->GetNumberOfProcesses() > 1 ? c : nullptr;
}
} // namespace

vtkFluidSurfaceRepresentation::vtkFluidSurfaceRepresentation()
{
  // Both mappers ray cast (and LOD is suppressed): the surface has no
  // cheaper stand-in than itself, its sampling is already image-space.
  this->Mapper->Delete();
  this->LODMapper->Delete();
  this->Mapper = vtkFluidSurfaceMapper::New();
  this->LODMapper = vtkFluidSurfaceMapper::New();
  for (vtkMapper* m : { this->Mapper, this->LODMapper })
  {
    static_cast<vtkFluidSurfaceMapper*>(m)->SetKernelCache(this->KernelCache);
  }
  this->SuppressLOD = true;
  this->SetupDefaults();
  // Below opacity 1 the mapper blends its own layers: the actor stays opaque
  // for ParaView (depth peeling cannot peel a full-screen quad).
  this->Actor->SetForceOpaque(true);
}

vtkFluidSurfaceRepresentation::~vtkFluidSurfaceRepresentation() = default;

vtkFluidSurfaceMapper* vtkFluidSurfaceRepresentation::SurfaceMapper() const
{
  return static_cast<vtkFluidSurfaceMapper*>(this->Mapper);
}

#define RAYSUITE_FORWARD(Name, Type)                                                               \
  void vtkFluidSurfaceRepresentation::Set##Name(Type value)                                        \
  {                                                                                                \
    static_cast<vtkFluidSurfaceMapper*>(this->Mapper)->Set##Name(value);                           \
    static_cast<vtkFluidSurfaceMapper*>(this->LODMapper)->Set##Name(value);                        \
  }
RAYSUITE_FORWARD(SurfaceThreshold, double)
RAYSUITE_FORWARD(SamplingStep, double)
RAYSUITE_FORWARD(BisectionSteps, int)
RAYSUITE_FORWARD(OffsetCulling, bool)
RAYSUITE_FORWARD(CullingOffset, double)
RAYSUITE_FORWARD(TraversalSegment, double)
RAYSUITE_FORWARD(ScreenTileSize, int)
RAYSUITE_FORWARD(AmbientOcclusionSamples, int)
RAYSUITE_FORWARD(AmbientOcclusionDistance, double)
RAYSUITE_FORWARD(Shadows, bool)
RAYSUITE_FORWARD(OpacityCutoff, double)
RAYSUITE_FORWARD(MaxLayers, int)
RAYSUITE_FORWARD(SecondaryRaysOverRanks, int)
RAYSUITE_FORWARD(OccluderGridCells, int)
#undef RAYSUITE_FORWARD

void vtkFluidSurfaceRepresentation::SetKernelCacheSize(int steps)
{
  this->KernelCache->SetCapacity(steps);
}

int vtkFluidSurfaceRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
  {
    return 0;
  }
  if (request == vtkPVView::REQUEST_UPDATE() && Ranks())
  {
    // Each rank casts its own part (its box, or its rows): all of them must
    // render every frame.
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
  }
  else if (request == vtkPVView::REQUEST_RENDER())
  {
    this->Actor->SetEnableLOD(0);
    auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
    // Collective casting only where all ranks render this frame together;
    // with the data delivered to one process it renders alone.
    vtkMultiProcessController* ranks =
      view && view->GetUseDistributedRenderingForRender() ? Ranks() : nullptr;
    double bounds[6] = { 1.0, -1.0, 1.0, -1.0, 1.0, -1.0 };
    if (ranks)
    {
      // Collective like the render that follows (all ranks are in it).
      double local[6] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,
        VTK_DOUBLE_MAX, VTK_DOUBLE_MAX }; // minima and negated maxima
      vtkDataObject* piece = this->Mapper->GetInputDataObject(0, 0);
      vtkBoundingBox box;
      if (auto* ds = vtkDataSet::SafeDownCast(piece))
      {
        box.AddBounds(ds->GetBounds());
      }
      else if (auto* cd = vtkCompositeDataSet::SafeDownCast(piece))
      {
        double b[6];
        cd->GetBounds(b);
        box.AddBounds(b);
      }
      if (box.IsValid())
      {
        for (int a = 0; a < 3; ++a)
        {
          local[a] = box.GetMinPoint()[a];
          local[3 + a] = -box.GetMaxPoint()[a];
        }
      }
      double global[6];
      ranks->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
      for (int a = 0; a < 3; ++a)
      {
        bounds[2 * a] = global[a];
        bounds[2 * a + 1] = -global[3 + a];
      }
    }
    for (vtkMapper* m : { this->Mapper, this->LODMapper })
    {
      static_cast<vtkFluidSurfaceMapper*>(m)->SetController(ranks);
      static_cast<vtkFluidSurfaceMapper*>(m)->SetGlobalBounds(bounds);
    }
    vtkRenderer* renderer = view ? view->GetRenderer() : nullptr;
    if (renderer && this->Actor->GetProperty()->GetOpacity() < 1.0 && this->GetVisibility() &&
      renderer->GetViewProps()->GetLastProp() != this->Actor)
    {
      // Transparent layers blend over what is drawn: be drawn last.
      renderer->RemoveActor(this->Actor);
      renderer->AddActor(this->Actor);
    }
  }
  return 1;
}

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
  this->FrameCounters[9] = m->GetContinuationRays();
  this->FrameCounters[10] = this->KernelCache->GetInsertions();
  this->FrameCounters[11] = m->GetOwnKernels();
  this->FrameCounters[12] = m->GetGhostKernels();
  this->FrameCounters[13] = m->GetBytesExchanged();
  this->FrameCounters[14] = m->GetSortLast() ? 1 : 0;
  return this->FrameCounters;
}

const char* vtkFluidSurfaceRepresentation::GetRankCounters()
{
  return this->SurfaceMapper()->GetRankCounters();
}

void vtkFluidSurfaceRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->KernelCache->PrintSelf(os, indent.GetNextIndent());
}
