// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVideoTileCompositePass.h"

#include "CompositorTiles.h"

#include "vtkCameraPass.h"
#include "vtkIceTContext.h"
#include "vtkIceTSynchronizedRenderers.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPVSynchronizedRenderer.h"
#include "vtkRenderState.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"

#include <IceT.h>

#include <algorithm>

using namespace raysuite::video;

vtkStandardNewMacro(vtkVideoTileCompositePass);

namespace
{
// The view's synchronizer and the IceT synchronizer's passes are protected;
// pointers to them formed in derived classes are the way in.
struct ViewAccess : vtkPVRenderView
{
  static vtkPVSynchronizedRenderer* Synchronizer(vtkPVRenderView* view)
  {
    return view->*(&ViewAccess::SynchronizedRenderers);
  }
};
struct IceTAccess : vtkIceTSynchronizedRenderers
{
  static vtkIceTCompositePass*& Pass(vtkIceTSynchronizedRenderers* s)
  {
    return s->*(&IceTAccess::IceTCompositePass);
  }
  static vtkCameraPass* Camera(vtkIceTSynchronizedRenderers* s)
  {
    return s->*(&IceTAccess::CameraRenderPass);
  }
};
struct ScreenshotAccess : vtkPVView
{
  // Between PrepareForScreenshot and CleanupAfterScreenshot (protected getter).
  static bool InCapture(vtkPVView* view)
  {
    return (view->*(&ScreenshotAccess::GetInCaptureScreenshot))();
  }
};
}

vtkVideoTileCompositePass* vtkVideoTileCompositePass::Install(
  vtkPVRenderView* view, std::string& why)
{
  vtkPVSynchronizedRenderer* synchronizer = view ? ViewAccess::Synchronizer(view) : nullptr;
  auto* icet = vtkIceTSynchronizedRenderers::SafeDownCast(
    synchronizer ? synchronizer->GetParallelSynchronizer() : nullptr);
  if (!icet || !IceTAccess::Camera(icet))
  {
    why = "the view does not composite with IceT";
    return nullptr;
  }
  vtkIceTCompositePass*& slot = IceTAccess::Pass(icet);
  if (auto* mine = vtkVideoTileCompositePass::SafeDownCast(slot))
  {
    mine->View = view;
    return mine;
  }
  // The synchronizer owns its pass and forwards every setting to whichever
  // pass it holds; its camera pass is the one other place that points at it.
  vtkVideoTileCompositePass* pass = vtkVideoTileCompositePass::New();
  pass->CopySettingsOf(slot);
  pass->View = view;
  IceTAccess::Camera(icet)->SetDelegatePass(pass);
  slot->ReleaseGraphicsResources(view->GetRenderWindow());
  slot->Delete();
  slot = pass;
  return pass;
}

void vtkVideoTileCompositePass::CopySettingsOf(vtkIceTCompositePass* other)
{
  this->SetController(other->GetController());
  this->SetRenderPass(other->GetRenderPass());
  this->SetTileDimensions(other->GetTileDimensions());
  this->SetTileMullions(other->GetTileMullions());
  this->SetDataReplicatedOnAllProcesses(other->GetDataReplicatedOnAllProcesses());
  this->SetImageReductionFactor(other->GetImageReductionFactor());
  this->SetOrderedCompositingHelper(other->GetOrderedCompositingHelper());
  this->SetRenderEmptyImages(other->GetRenderEmptyImages());
  this->SetUseOrderedCompositing(other->GetUseOrderedCompositing());
  this->SetDisplayRGBAResults(other->GetDisplayRGBAResults());
  this->SetDisplayDepthResults(other->GetDisplayDepthResults());
  this->SetEnableFloatValuePass(other->*(&vtkVideoTileCompositePass::EnableFloatValuePass));
}

void vtkVideoTileCompositePass::SetStreamTiles(
  const std::vector<TileRect>& tiles, int width, int height)
{
  this->Tiles = tiles;
  this->TilesSize[0] = width;
  this->TilesSize[1] = height;
}

void vtkVideoTileCompositePass::ClearStreamTiles()
{
  this->Tiles.clear();
  this->LastTiled = false;
}

std::string vtkVideoTileCompositePass::Refusal(const vtkRenderState* state, bool& sized) const
{
  sized = false;
  vtkRenderer* renderer = state->GetRenderer();
  auto* window = vtkRenderWindow::SafeDownCast(renderer->GetVTKWindow());
  const int reduction = std::max(1, this->ImageReductionFactor);
  // IceT's viewport is the window over the image reduction factor, as
  // ParaView's UpdateTileInformation lays it out.
  const int* actual = window->GetActualSize();
  if (actual[0] / reduction != this->TilesSize[0] || actual[1] / reduction != this->TilesSize[1])
  {
    return "";
  }
  sized = true;
  const int processes = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  if (static_cast<int>(this->Tiles.size()) != processes)
  {
    return std::to_string(this->Tiles.size()) + " tiles for " + std::to_string(processes) +
      " ranks";
  }
  if (this->TileDimensions[0] != 1 || this->TileDimensions[1] != 1)
  {
    return "the view is in ParaView's tile-display mode (its tiles are the display wall's)";
  }
  // RaySuite's Task Volume and Fluid Surface composite across ranks
  // themselves (they ask for RENDER_EMPTY_IMAGES) and cast their rays for
  // the whole view, not for the tile projection IceT hands each draw: in
  // IceT's tiles they would draw the whole view into every tile.
  if (this->RenderEmptyImages)
  {
    return "a representation composites across ranks itself (RENDER_EMPTY_IMAGES: Task Volume, "
           "Fluid Surface) "
           "and draws the whole view, not IceT's tiles";
  }
  const double* viewport = renderer->GetViewport();
  if (viewport[0] != 0 || viewport[1] != 0 || viewport[2] != 1 || viewport[3] != 1)
  {
    return "the view's renderer covers only part of its window";
  }
  if (this->DisplayRGBAResults)
  {
    return "an image processing pass reads the composited picture back from the whole window";
  }
  return CompositorTilesRefusal(this->Tiles, this->TilesSize[0], this->TilesSize[1]);
}

void vtkVideoTileCompositePass::SetupContext(const vtkRenderState* state)
{
  this->Superclass::SetupContext(state);
  this->LastTiled = false;
  this->LastRefusal.clear();
  // A screenshot (every rank's view is in it) gets ParaView's whole picture.
  if (this->Tiles.empty() || (this->View && ScreenshotAccess::InCapture(this->View)))
  {
    return;
  }
  bool sized = false;
  this->LastRefusal = this->Refusal(state, sized);
  if (!sized || !this->LastRefusal.empty())
  {
    return; // ParaView's own tiles, as laid out by the superclass
  }
  // Every rank adds the same tiles (the stream's layout is the same on all),
  // tile t displayed by rank t; reduce composites each on its own rank.
  icetResetTiles();
  for (const CompositorTile& t : ToCompositorTiles(this->Tiles, this->TilesSize[1]))
  {
    if (icetAddTile(t.X, t.Y, t.Width, t.Height, t.Rank) < 0)
    {
      this->LastRefusal = "IceT refused tile " + std::to_string(t.Rank);
      this->UpdateTileInformation(state);
      return;
    }
  }
  icetStrategy(ICET_STRATEGY_REDUCE);
  const int rank = this->Controller ? this->Controller->GetLocalProcessId() : 0;
  this->LastTiled = true;
  this->LastTile = this->Tiles[static_cast<std::size_t>(rank)];
  this->LastPictureSize[0] = this->TilesSize[0];
  this->LastPictureSize[1] = this->TilesSize[1];
}

void vtkVideoTileCompositePass::Render(const vtkRenderState* state)
{
  this->Superclass::Render(state);
  IceTInt sent = 0;
  if (this->IceTContext->IsValid())
  {
    this->IceTContext->MakeCurrent();
    icetGetIntegerv(ICET_BYTES_SENT, &sent);
  }
  this->LastBytesSent = static_cast<std::uint64_t>(std::max<IceTInt>(0, sent));
}
