// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceRepresentation
 * @brief The "Fluid Surface" representation: a geometry representation whose
 * mapper ray casts the particles' free surface (vtkFluidSurfaceMapper).
 *
 * With particles split over ranks that render together (pvserver, pvbatch
 * under MPI), the mappers preprocess and cast collectively (see
 * vtkFluidSurfaceMapper::SetController); this representation makes every
 * rank render every frame (RENDER_EMPTY_IMAGES) so that they can.
 */
#ifndef vtkFluidSurfaceRepresentation_h
#define vtkFluidSurfaceRepresentation_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkGeometryRepresentationWithFaces.h"
#include "vtkNew.h"

class vtkFluidSurfaceKernelCache;
class vtkFluidSurfaceMapper;

class RAYSUITEFLUIDSURFACERENDERING_EXPORT vtkFluidSurfaceRepresentation
  : public vtkGeometryRepresentationWithFaces
{
public:
  static vtkFluidSurfaceRepresentation* New();
  vtkTypeMacro(vtkFluidSurfaceRepresentation, vtkGeometryRepresentationWithFaces);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Forwarded to the mapper (see vtkFluidSurfaceMapper).
  void SetSurfaceThreshold(double value);
  void SetSamplingStep(double value);
  void SetBisectionSteps(int value);
  void SetOffsetCulling(bool value);
  void SetCullingOffset(double value);
  void SetTraversalSegment(double value);
  void SetScreenTileSize(int value);
  void SetAmbientOcclusionSamples(int value);
  void SetAmbientOcclusionDistance(double value);
  void SetShadows(bool value);
  void SetOpacityCutoff(double value);
  void SetMaxLayers(int value);
  void SetSecondaryRaysOverRanks(int value);
  void SetOccluderGridCells(int value);
  ///@}

  /// Preprocessed time steps kept (least recently used go first).
  void SetKernelCacheSize(int steps);

  /// The surface is its own level of detail: no decimated stand-in.
  void SetSuppressLOD(bool) override { this->SuppressLOD = true; }

  int ProcessViewRequest(
    vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo) override;

  /// Work of the last frame: primary rays, first-pass hits, full traversals,
  /// kernel evaluations, samples, bisection steps, attribute interpolations,
  /// ambient occlusion rays, shadow rays, continuation rays, and the number
  /// of preprocessings so far (cache misses).
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(15);
  /// See vtkFluidSurfaceMapper::GetRankCounters.
  const char* GetRankCounters();

protected:
  vtkFluidSurfaceRepresentation();
  ~vtkFluidSurfaceRepresentation() override;

  vtkFluidSurfaceMapper* SurfaceMapper() const;

  /// Never: transparent or not, the surface blends its own layers and
  /// writes the depth of the first, and every rank has all the kernels, so
  /// the particles need not be redistributed for ordered compositing.
  bool NeedsOrderedCompositing() override { return false; }

  vtkNew<vtkFluidSurfaceKernelCache> KernelCache;
  vtkIdType FrameCounters[15] = {};

private:
  vtkFluidSurfaceRepresentation(const vtkFluidSurfaceRepresentation&) = delete;
  void operator=(const vtkFluidSurfaceRepresentation&) = delete;
};

#endif
