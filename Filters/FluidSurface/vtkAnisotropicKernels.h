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

#include <memory>
#include <vector>

// Two namespace blocks, not "namespace raysuite::fluid": ParaView 5.11's wrapper
// parser (vtkParse) does not take C++17 nested namespace definitions.
namespace raysuite
{
namespace fluid
{
struct RealInput;
struct KernelSettings;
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
  /// Thesis constants (radii as factors of h): raysuite::fluid::KernelSettings,
  /// whose defaults are theirs (clamped to the ranges of the XML).
  void SetThickBoundaryRadius(double value);
  double GetThickBoundaryRadius() const;
  void SetComponentRadius(double value);
  double GetComponentRadius() const;
  void SetSmoothingRadius(double value);
  double GetSmoothingRadius() const;
  void SetLambda(double value);
  double GetLambda() const;
  void SetLambdaFewNeighbors(double value);
  double GetLambdaFewNeighbors() const;
  void SetScalingSamples(int value);
  int GetScalingSamples() const;
  void SetScalingBuckets(int value);
  int GetScalingBuckets() const;
  void SetScalingDegree(int value);
  int GetScalingDegree() const;
  void SetAnisotropyRatio(double value);
  double GetAnisotropyRatio() const;
  void SetMaxNormalizedVelocity(double value);
  double GetMaxNormalizedVelocity() const;
  void SetMaxDeformation(double value);
  double GetMaxDeformation() const;
  void SetIsolatedSize(double value);
  double GetIsolatedSize() const;
  void SetInnerSphereScale(double value);
  double GetInnerSphereScale() const;
  ///@}

protected:
  vtkAnisotropicKernels();
  ~vtkAnisotropicKernels() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Particle Neighborhoods on the valid particles; null when it failed.
  vtkSmartPointer<vtkPointSet> RunNeighborhoods(const raysuite::fluid::RealInput& xyz,
    const std::vector<vtkIdType>& valid, vtkDataArray* hArray, vtkDataArray* kindArray);

  bool UseVelocity = true;
  /// The thesis constants with the core's defaults; behind a pointer: the
  /// wrapped header sees no core header.
  std::unique_ptr<raysuite::fluid::KernelSettings> Kernel;

private:
  vtkAnisotropicKernels(const vtkAnisotropicKernels&) = delete;
  void operator=(const vtkAnisotropicKernels&) = delete;
};

#endif
