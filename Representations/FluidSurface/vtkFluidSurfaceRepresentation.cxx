// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceRepresentation.h"

#include "vtkAppendPolyData.h"
#include "vtkFluidSurfaceKernelCache.h"
#include "vtkFluidSurfaceMapper.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"
#include "vtkPVRenderView.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkRenderer.h"

#include <vector>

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
}

vtkFluidSurfaceRepresentation::~vtkFluidSurfaceRepresentation() = default;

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
RAYSUITE_FORWARD(OpacityCutoff, double)
RAYSUITE_FORWARD(MaxLayers, int)
#undef RAYSUITE_FORWARD

void vtkFluidSurfaceRepresentation::SetKernelCacheSize(int steps)
{
  this->KernelCache->SetCapacity(steps);
}

void vtkFluidSurfaceRepresentation::SetOpacity(double value)
{
  this->Superclass::SetOpacity(value);
  this->Actor->SetForceOpaque(true);
}

int vtkFluidSurfaceRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestData(request, inputVector, outputVector))
  {
    return 0;
  }
  vtkMultiProcessController* ranks = Ranks();
  vtkSmartPointer<vtkPolyData> all;
  if (ranks)
  {
    all = this->DistributedKernels(inputVector[0]->GetNumberOfInformationObjects() == 1
        ? vtkDataObject::GetData(inputVector[0], 0) : nullptr);
  }
  for (vtkMapper* m : { this->Mapper, this->LODMapper })
  {
    auto* surface = static_cast<vtkFluidSurfaceMapper*>(m);
    surface->SetSharedKernels(all);
    surface->SetRowShare(all ? ranks->GetLocalProcessId() : 0, all ? ranks->GetNumberOfProcesses() : 1);
  }
  return 1;
}

vtkSmartPointer<vtkPolyData> vtkFluidSurfaceRepresentation::DistributedKernels(vtkDataObject* localInput)
{
  vtkMultiProcessController* ranks = Ranks();
  vtkSmartPointer<vtkPolyData> local = vtkFluidSurfaceMapper::MergeParticles(localInput);
  // Every rank must take the same branch: a miss anywhere preprocesses
  // everywhere; an empty set everywhere renders nothing.
  const std::uint64_t key = vtkFluidSurfaceKernelCache::Key(local);
  vtkPolyData* cached = this->KernelCache->Find(key);
  const long mine[2] = { cached ? 0L : 1L, long(local->GetNumberOfPoints()) };
  long total[2] = { 0, 0 };
  ranks->AllReduce(mine, total, 2, vtkCommunicator::SUM_OP);
  if (total[1] == 0)
  {
    return nullptr;
  }
  if (total[0] == 0)
  {
    return cached;
  }
  vtkSmartPointer<vtkPolyData> kernels = vtkFluidSurfaceMapper::Preprocess(local, ranks);
  const int ok = kernels ? 1 : 0;
  int allOk = 0;
  ranks->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
  if (!allOk)
  {
    vtkErrorMacro("Fluid Surface: the particles could not be preprocessed (see the message above).");
    return nullptr;
  }
  // Each rank built the kernels of its own particles knowing its
  // neighbours'; now each gets all of them to cast its rows of the image.
  std::vector<vtkSmartPointer<vtkDataObject>> pieces;
  ranks->AllGather(kernels, pieces);
  vtkNew<vtkAppendPolyData> append;
  for (const auto& piece : pieces)
  {
    if (auto* poly = vtkPolyData::SafeDownCast(piece))
    {
      if (poly->GetNumberOfPoints() > 0)
      {
        append->AddInputData(poly);
      }
    }
  }
  append->Update();
  vtkSmartPointer<vtkPolyData> all = append->GetOutput();
  this->KernelCache->Insert(key, all);
  return all;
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
    // Each rank casts its own rows: all of them must render every frame.
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
  }
  else if (request == vtkPVView::REQUEST_RENDER())
  {
    this->Actor->SetEnableLOD(0);
    auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
    vtkRenderer* renderer = view ? view->GetRenderer() : nullptr;
    if (renderer && this->Actor->GetProperty()->GetOpacity() < 1.0 && this->GetVisibility())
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
  return this->FrameCounters;
}

void vtkFluidSurfaceRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->KernelCache->PrintSelf(os, indent.GetNextIndent());
}
