// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceMapper
 * @brief Ray casts the free surface of a particle fluid from anisotropic kernels.
 *
 * Input: particles as polydata (or a composite of them). When they lack the
 * kernel arrays of vtkAnisotropicKernels, they are preprocessed here, once
 * per input change. Each render casts one ray per pixel through the Embree
 * scenes (raysuite::FluidSurfaceRayCaster) and draws the colour with its
 * depth, so the surface occludes and is occluded by other geometry.
 */
#ifndef vtkFluidSurfaceMapper_h
#define vtkFluidSurfaceMapper_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkMapper.h"
#include "vtkSmartPointer.h"

#include <memory>

class vtkOpenGLQuadHelper;
class vtkPolyData;
class vtkTextureObject;
namespace raysuite
{
class FluidSurfaceRayCaster;
}

class RAYSUITEFLUIDSURFACERENDERING_EXPORT vtkFluidSurfaceMapper : public vtkMapper
{
public:
  static vtkFluidSurfaceMapper* New();
  vtkTypeMacro(vtkFluidSurfaceMapper, vtkMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* renderer, vtkActor* actor) override;
  double* GetBounds() override;
  using Superclass::GetBounds;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /// Iso value of phi, sampling step (in h_avg), bisection iterations,
  /// offset culling and its offset (in h_avg): thesis 3.4.3 defaults.
  vtkSetMacro(SurfaceThreshold, double);
  vtkGetMacro(SurfaceThreshold, double);
  vtkSetMacro(SamplingStep, double);
  vtkGetMacro(SamplingStep, double);
  vtkSetMacro(BisectionSteps, int);
  vtkGetMacro(BisectionSteps, int);
  vtkSetMacro(OffsetCulling, bool);
  vtkGetMacro(OffsetCulling, bool);
  vtkSetMacro(CullingOffset, double);
  vtkGetMacro(CullingOffset, double);
  ///@}

  ///@{
  /// Ambient occlusion rays per hit (0: none are cast) and their reach in
  /// average h.
  vtkSetClampMacro(AmbientOcclusionSamples, int, 0, 1024);
  vtkGetMacro(AmbientOcclusionSamples, int);
  vtkSetClampMacro(AmbientOcclusionDistance, double, 0.0, 1000.0);
  vtkGetMacro(AmbientOcclusionDistance, double);
  ///@}

  ///@{
  /// Hard shadows from the view's directional lights other than the
  /// headlight (a headlight's shadows hide behind what casts them).
  vtkSetMacro(Shadows, bool);
  vtkGetMacro(Shadows, bool);
  ///@}

  ///@{
  /// Work of the last frame (raysuite::RayCounters).
  vtkGetMacro(PrimaryRays, vtkIdType);
  vtkGetMacro(FirstPassHits, vtkIdType);
  vtkGetMacro(FullTraversals, vtkIdType);
  vtkGetMacro(KernelEvaluations, vtkIdType);
  vtkGetMacro(Samples, vtkIdType);
  vtkGetMacro(BisectionStepsTaken, vtkIdType);
  vtkGetMacro(AttributeInterpolations, vtkIdType);
  vtkGetMacro(AmbientOcclusionRays, vtkIdType);
  vtkGetMacro(ShadowRays, vtkIdType);
  ///@}

protected:
  vtkFluidSurfaceMapper();
  ~vtkFluidSurfaceMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// Particles of all input blocks in one polydata.
  vtkSmartPointer<vtkPolyData> MergedInput();
  /// (Re)builds kernels and scenes when the input or a setting changed.
  bool Prepare();
  void Draw(vtkRenderer* renderer, int width, int height, const unsigned char* rgba, const float* depth);

  double SurfaceThreshold = 0.2;
  double SamplingStep = 0.1;
  int BisectionSteps = 6;
  bool OffsetCulling = true;
  double CullingOffset = 0.5;
  int AmbientOcclusionSamples = 0;
  double AmbientOcclusionDistance = 2.0;
  bool Shadows = false;
  double AverageH = 1.0;

  vtkIdType PrimaryRays = 0, FirstPassHits = 0, FullTraversals = 0, KernelEvaluations = 0,
            Samples = 0, BisectionStepsTaken = 0, AttributeInterpolations = 0,
            AmbientOcclusionRays = 0, ShadowRays = 0;

  /// The colour-mapped point array, or null when colouring is off.
  vtkDataArray* ColorArray(vtkPolyData* particles);

  std::unique_ptr<raysuite::FluidSurfaceRayCaster> Caster;
  vtkSmartPointer<vtkPolyData> Kernels; ///< preprocessed particles
  vtkTimeStamp KernelTime;
  vtkTimeStamp BuildTime;
  vtkTextureObject* ColorTexture = nullptr;
  vtkTextureObject* DepthTexture = nullptr;
  vtkOpenGLQuadHelper* Quad = nullptr;

private:
  vtkFluidSurfaceMapper(const vtkFluidSurfaceMapper&) = delete;
  void operator=(const vtkFluidSurfaceMapper&) = delete;
};

#endif
