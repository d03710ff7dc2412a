// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The one conversion of a renderer's active vtkCamera for the ray casters'
// cores (the Task Volume and Fluid Surface mappers): the cores' PixelCamera
// over the renderer's tile, and VTK's own world -> NDC matrix of the same
// view for window depths. Testing/Core/TestPixelCamera.cxx checks that the
// two describe the same rays (pixel centres, rows, perspective, parallel,
// window centre).

#include "PixelCamera.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkRenderer.h"

namespace raysuite
{

struct VtkView
{
  /// vtkCamera's parameters, Width x Height the renderer's tile (a part of
  /// the window where ParaView renders tiles).
  PixelCamera Camera;
  int Origin[2] = { 0, 0 }; ///< the tile's lower left pixel in the window
  /// VTK's composite projection of the tile (row-major, z in [-1, 1]).
  double WorldToNdc[16] = {};
};

/// The camera of vtkCamera's parameters over an image of width x height.
inline PixelCamera CameraOf(vtkCamera* camera, int width, int height)
{
  PixelCamera c;
  camera->GetPosition(c.Position);
  camera->GetFocalPoint(c.FocalPoint);
  camera->GetViewUp(c.ViewUp);
  c.ViewAngle = camera->GetViewAngle();
  c.Parallel = camera->GetParallelProjection() != 0;
  c.ParallelScale = camera->GetParallelScale();
  camera->GetWindowCenter(c.WindowCenter); // tiles of a screenshot larger than the view
  c.Width = width;
  c.Height = height;
  return c;
}

/// false (view untouched) where the renderer's tile is empty.
inline bool ViewOf(vtkRenderer* renderer, VtkView& view)
{
  int width = 0, height = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &view.Origin[0], &view.Origin[1]);
  if (width <= 0 || height <= 0)
    return false;
  vtkCamera* camera = renderer->GetActiveCamera();
  view.Camera = CameraOf(camera, width, height);
  vtkMatrix4x4* m =
    camera->GetCompositeProjectionTransformMatrix(renderer->GetTiledAspectRatio(), -1, 1);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      view.WorldToNdc[4 * r + c] = m->GetElement(r, c);
  return true;
}

} // namespace raysuite
