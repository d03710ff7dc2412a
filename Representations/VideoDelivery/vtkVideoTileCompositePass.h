// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkVideoTileCompositePass
 * @brief ParaView's IceT compositing pass, compositing straight into the
 * video stream's tiles: rank t receives tile t's pixels and nothing else.
 *
 * ParaView's own pass lays out IceT's tiles from TileDimensions and the
 * window size (vtkTilesHelper: equal tiles, one window each, the tile-display
 * mode of `pvserver --tdx/--tdy`). This subclass, once the stream has given
 * it tiles of the view (any sizes: the balanced tiling's too), replaces that
 * layout by one IceT tile per rank over the one view, so that IceT's reduce
 * strategy composites each tile on the rank that displays it. Without tiles,
 * or where IceT cannot take them (LastRefusal says why), it renders exactly
 * as ParaView's pass does; so does a screenshot's render
 * (vtkPVView::GetInCaptureScreenshot), which must be the whole view.
 */
#ifndef vtkVideoTileCompositePass_h
#define vtkVideoTileCompositePass_h

#include "RaySuiteVideoDeliveryModule.h"
#include "vtkIceTCompositePass.h"
#include "vtkWeakPointer.h" // for View

#include "TileStreamServer.h" // for TileRect

#include <cstdint>
#include <string>
#include <vector>

class vtkPVRenderView;
class vtkPVView;

class RAYSUITEVIDEODELIVERY_EXPORT vtkVideoTileCompositePass : public vtkIceTCompositePass
{
public:
  static vtkVideoTileCompositePass* New();
  vtkTypeMacro(vtkVideoTileCompositePass, vtkIceTCompositePass);

  /// The pass of `view`'s IceT synchronizer, made one of this class (same
  /// settings) if it is not yet. nullptr, with `why`, where the view does not
  /// composite with IceT.
  static vtkVideoTileCompositePass* Install(vtkPVRenderView* view, std::string& why);

  /// Tiles of a width x height picture, top row first; rank t receives tile t.
  void SetStreamTiles(const std::vector<raysuite::video::TileRect>& tiles, int width, int height);
  /// Back to ParaView's own tiles.
  void ClearStreamTiles();

  /// Whether the last render composited into the stream's tiles, and then
  /// this rank's tile and the picture's size.
  bool GetLastRenderTiled() const { return this->LastTiled; }
  const raysuite::video::TileRect& GetLastTile() const { return this->LastTile; }
  const int* GetLastPictureSize() const { return this->LastPictureSize; }
  /// Why the last render with tiles set could not use them ("" if it did, or
  /// if the window just had another size than the tiles').
  const std::string& GetLastRefusal() const { return this->LastRefusal; }
  /// Bytes IceT sent from this rank while compositing the last render.
  std::uint64_t GetLastBytesSent() const { return this->LastBytesSent; }

  void Render(const vtkRenderState* state) override;

protected:
  vtkVideoTileCompositePass() = default;
  ~vtkVideoTileCompositePass() override = default;
  void SetupContext(const vtkRenderState* state) override;

private:
  vtkVideoTileCompositePass(const vtkVideoTileCompositePass&) = delete;
  void operator=(const vtkVideoTileCompositePass&) = delete;
  // Why IceT cannot take the tiles for this render; "" with `sized` false
  // when the window is not the tiles' size (no fault: a resize, a screenshot).
  std::string Refusal(const vtkRenderState* state, bool& sized) const;
  void CopySettingsOf(vtkIceTCompositePass* other);

  vtkWeakPointer<vtkPVView> View;
  std::vector<raysuite::video::TileRect> Tiles;
  int TilesSize[2] = { 0, 0 };
  bool LastTiled = false;
  raysuite::video::TileRect LastTile;
  int LastPictureSize[2] = { 0, 0 };
  std::string LastRefusal;
  std::uint64_t LastBytesSent = 0;
};

#endif
