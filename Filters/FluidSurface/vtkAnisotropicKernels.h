// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkAnisotropicKernels
 * @brief Anisotropic kernels of particle fluids for direct ray tracing.
 *
 * The whole preprocessing of thesis 3.4.2 for any particle point set: thick
 * boundary, connected components, one Laplacian smoothing pass, automatic
 * kernel scaling k_s(h), weighted PCA with the anisotropy clamp, velocity
 * stretching of isolated particles, tight ellipsoid bounds and densities.
 * h and boundary kinds come from vtkParticleNeighborhoods (estimated or
 * taken from arrays, same properties). Every constant is a property with the
 * thesis value as default.
 *
 * Output: the input with point arrays KernelRole (0 inner sphere, 1 kernel,
 * 2 skipped), ComponentId, SmoothedPosition, KernelMatrix (G, 9, row-major),
 * KernelCoefficient (det G / rho), Density (rho), KernelExtent (AABB half
 * size), InnerSphereRadius, PrincipalStretch (semi-axes) and
 * PrincipalRotation (quaternion w x y z: the convention of newer ParaView
 * Point Gaussian and OpenVDB), plus SmoothingLength and BoundaryKind, and
 * NeighborCount when Particle Neighborhoods ran (h or kinds not both
 * given), PreprocessedByRank (which rank computed a kernel, -1 for inner
 * particles) and the field array PreprocessingSeconds (time of each step).
 * Particles with a NaN/Inf position, h or velocity are kept with role 2
 * (skipped) and reported in one warning.
 *
 * With particles distributed over MPI ranks, each step's work is split over
 * the ranks and the shares exchanged (thesis 3.5); the result equals one
 * rank's to the bit.
 */
#ifndef vtkAnisotropicKernels_h
#define vtkAnisotropicKernels_h

#include "RaySuiteFluidSurfaceModule.h"
#include "vtkParticleNeighborhoods.h"
#include "vtkSmartPointer.h"

#include <vector>

// Two namespace blocks, not "namespace raysuite::fluid": ParaView 5.11's wrapper
// parser (vtkParse) does not take C++17 nested namespace definitions.
namespace raysuite
{
namespace fluid
{
struct RealInput;
}
}

class RAYSUITEFLUIDSURFACE_EXPORT vtkAnisotropicKernels : public vtkParticleNeighborhoods
{
public:
  static vtkAnisotropicKernels* New();
  vtkTypeMacro(vtkAnisotropicKernels, vtkParticleNeighborhoods);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Use input array 2 as velocity (3 components) for isolated particles.
  vtkSetMacro(UseVelocity, bool);
  vtkGetMacro(UseVelocity, bool);
  vtkBooleanMacro(UseVelocity, bool);
  ///@}

  ///@{
  /// Thesis constants (radii as factors of h).
  vtkSetClampMacro(ThickBoundaryRadius, double, 0.0, 10.0);
  vtkGetMacro(ThickBoundaryRadius, double);
  vtkSetClampMacro(ComponentRadius, double, 0.0, 10.0);
  vtkGetMacro(ComponentRadius, double);
  vtkSetClampMacro(SmoothingRadius, double, 0.0, 10.0);
  vtkGetMacro(SmoothingRadius, double);
  vtkSetClampMacro(Lambda, double, 0.0, 1.0);
  vtkGetMacro(Lambda, double);
  vtkSetClampMacro(LambdaFewNeighbors, double, 0.0, 1.0);
  vtkGetMacro(LambdaFewNeighbors, double);
  vtkSetClampMacro(ScalingSamples, int, 1, 1000000);
  vtkGetMacro(ScalingSamples, int);
  vtkSetClampMacro(ScalingBuckets, int, 1, 1000);
  vtkGetMacro(ScalingBuckets, int);
  vtkSetClampMacro(ScalingDegree, int, 0, 8);
  vtkGetMacro(ScalingDegree, int);
  vtkSetClampMacro(AnisotropyRatio, double, 1.0, 100.0);
  vtkGetMacro(AnisotropyRatio, double);
  vtkSetClampMacro(MaxNormalizedVelocity, double, 1e-6, 1e6);
  vtkGetMacro(MaxNormalizedVelocity, double);
  vtkSetClampMacro(MaxDeformation, double, 0.0, 10.0);
  vtkGetMacro(MaxDeformation, double);
  vtkSetClampMacro(IsolatedSize, double, 1e-3, 10.0);
  vtkGetMacro(IsolatedSize, double);
  vtkSetClampMacro(InnerSphereScale, double, 0.0, 10.0);
  vtkGetMacro(InnerSphereScale, double);
  ///@}

protected:
  vtkAnisotropicKernels() = default;
  ~vtkAnisotropicKernels() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Particle Neighborhoods on the valid particles; null when it failed.
  vtkSmartPointer<vtkPointSet> RunNeighborhoods(const raysuite::fluid::RealInput& xyz,
    const std::vector<vtkIdType>& valid, vtkDataArray* hArray, vtkDataArray* kindArray);

  bool UseVelocity = true;
  double ThickBoundaryRadius = 0.8;
  double ComponentRadius = 0.45;
  double SmoothingRadius = 1.25;
  double Lambda = 0.9;
  double LambdaFewNeighbors = 0.1;
  int ScalingSamples = 2000;
  int ScalingBuckets = 20;
  int ScalingDegree = 4;
  double AnisotropyRatio = 4.0;
  double MaxNormalizedVelocity = 50.0;
  double MaxDeformation = 0.3;
  double IsolatedSize = 0.35;
  double InnerSphereScale = 0.5;

private:
  vtkAnisotropicKernels(const vtkAnisotropicKernels&) = delete;
  void operator=(const vtkAnisotropicKernels&) = delete;
};

#endif
