// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceRepresentation
 * @brief The "Fluid Surface" representation: a geometry representation whose
 * mapper ray casts the particles' free surface (vtkFluidSurfaceMapper).
 */
#ifndef vtkFluidSurfaceRepresentation_h
#define vtkFluidSurfaceRepresentation_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkGeometryRepresentationWithFaces.h"

class vtkFluidSurfaceMapper;

class RAYSUITEFLUIDSURFACERENDERING_EXPORT vtkFluidSurfaceRepresentation : public vtkGeometryRepresentationWithFaces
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
  void SetAmbientOcclusionSamples(int value);
  void SetAmbientOcclusionDistance(double value);
  void SetShadows(bool value);
  ///@}

  /// Work of the last frame: primary rays, first-pass hits, full traversals,
  /// kernel evaluations, samples, bisection steps, attribute interpolations,
  /// ambient occlusion rays, shadow rays.
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(9);

protected:
  vtkFluidSurfaceRepresentation();
  ~vtkFluidSurfaceRepresentation() override = default;

  vtkFluidSurfaceMapper* SurfaceMapper() const;

  vtkIdType FrameCounters[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };

private:
  vtkFluidSurfaceRepresentation(const vtkFluidSurfaceRepresentation&) = delete;
  void operator=(const vtkFluidSurfaceRepresentation&) = delete;
};

#endif
