// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeRepresentation.h"

#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPVView.h"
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
void vtkTaskVolumeRepresentation::SetSampleDistance(double v)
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
  std::copy(c, c + vtkTaskVolumeMapper::NumberOfFrameCounters, this->Counters);
  return this->Counters;
}

int vtkTaskVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
    return 0;
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    // The picture is already composited in visibility order: ParaView only
    // has to depth-composite it with the other geometry, and every rank
    // must render (the mapper's frame is collective).
    outInfo->Remove(vtkPVRenderView::NEED_ORDERED_COMPOSITING());
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    // Across ranks only where all of them render this frame together.
    auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
    vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
    const bool distributed = view && view->GetUseDistributedRenderingForRender() && controller &&
      controller->GetNumberOfProcesses() > 1;
    this->TaskMapper()->SetDistributed(distributed);
    if (distributed)
    {
      // Collective like the render that follows: the whole volume's bounds,
      // so that no rank culls its piece away.
      double local[6], global[6];
      const bool valid = vtkMath::AreBoundsInitialized(this->DataBounds);
      for (int a = 0; a < 3; ++a)
      {
        local[a] = valid ? this->DataBounds[2 * a] : VTK_DOUBLE_MAX;          // minima
        local[3 + a] = valid ? -this->DataBounds[2 * a + 1] : VTK_DOUBLE_MAX; // negated maxima
      }
      controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
      double whole[6];
      for (int a = 0; a < 3; ++a)
        whole[2 * a] = global[a], whole[2 * a + 1] = -global[3 + a];
      this->TaskMapper()->SetWholeBounds(whole);
    }
  }
  return 1;
}
