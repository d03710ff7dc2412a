// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkParticleNeighborhoods
 * @brief Smoothing length, neighbour counts and boundary kind of particles.
 *
 * The first step of the FluidSurface preprocessing (thesis 3.4.2) for any
 * point set of particles. The output is the input with three point arrays:
 * - `SmoothingLength` (double): estimated from the particle spacing (the
 *   thesis' ideal spacing is about 0.4 h), the SmoothingLength property, or
 *   input array 0, as SmoothingLengthSource says;
 * - `NeighborCount` (int): other particles within h of each particle;
 * - `BoundaryKind` (unsigned char, 0 inner, 1 boundary, 2 isolated, 3 wall):
 *   classified by neighbour count, or input array 1 (BoundaryKindSource).
 * Field data `EstimatedSmoothingLength` and `ReferenceNeighborCount` report
 * the global figures the classification used.
 *
 * Data split over MPI ranks gives the same result as one rank: particles near
 * a partition border see ghost copies of their neighbours on other ranks.
 *
 * The sources are explicit properties rather than "none" entries of the
 * array selections: ParaView's array domains default to the input's active
 * scalars, which would silently turn any scalar into h.
 */
#ifndef vtkParticleNeighborhoods_h
#define vtkParticleNeighborhoods_h

#include "RaySuiteFluidSurfaceModule.h"
#include "vtkPointSetAlgorithm.h"

#include <memory>

// Two namespace blocks: ParaView 5.11's wrapper parser takes no nested
// namespace definition.
namespace raysuite
{
namespace fluid
{
struct NeighborhoodSettings;
}
}

class vtkMultiProcessController;

class RAYSUITEFLUIDSURFACE_EXPORT vtkParticleNeighborhoods : public vtkPointSetAlgorithm
{
public:
  static vtkParticleNeighborhoods* New();
  vtkTypeMacro(vtkParticleNeighborhoods, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Ideal particle spacing as a fraction of h, used when h is estimated.
  void SetSpacingFactor(double value); // 1e-3 to 10
  double GetSpacingFactor() const;
  ///@}

  /// Where h comes from.
  enum SmoothingLengthSources
  {
    ESTIMATE = 0,  ///< from the particle spacing (default)
    CONSTANT = 1,  ///< the SmoothingLength property for every particle
    FROM_ARRAY = 2 ///< input array 0
  };
  /// Where the boundary kind comes from.
  enum BoundaryKindSources
  {
    CLASSIFY = 0,       ///< from neighbour counts (default)
    FROM_KIND_ARRAY = 1 ///< input array 1
  };

  ///@{
  vtkSetClampMacro(SmoothingLengthSource, int, ESTIMATE, FROM_ARRAY);
  vtkGetMacro(SmoothingLengthSource, int);
  vtkSetClampMacro(BoundaryKindSource, int, CLASSIFY, FROM_KIND_ARRAY);
  vtkGetMacro(BoundaryKindSource, int);
  ///@}

  ///@{
  /// h of every particle with SmoothingLengthSource CONSTANT: for sets that
  /// hold no dense fluid to measure the spacing in, e.g. only droplets.
  vtkSetClampMacro(SmoothingLength, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SmoothingLength, double);
  ///@}

  ///@{
  /// Particles with fewer neighbours within h are isolated (thesis: 20).
  void SetIsolatedNeighborThreshold(int value); // 0 to 100000
  int GetIsolatedNeighborThreshold() const;
  ///@}

  ///@{
  /// Particles with fewer neighbours than this fraction of the full-neighbourhood
  /// count (upper quartile of non-isolated particles' counts) are boundary particles.
  void SetBoundaryNeighborRatio(double value); // 0 to 1
  double GetBoundaryNeighborRatio() const;
  ///@}

  ///@{
  /// Controller for data split over ranks; the global one by default.
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkParticleNeighborhoods();
  ~vtkParticleNeighborhoods() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// SpacingFactor, IsolatedNeighborThreshold and BoundaryNeighborRatio with
  /// the core's defaults; behind a pointer: the wrapped header sees no core
  /// header. The other knobs are the filter's own.
  std::unique_ptr<raysuite::fluid::NeighborhoodSettings> Neighborhood;
  int SmoothingLengthSource = ESTIMATE;
  int BoundaryKindSource = CLASSIFY;
  double SmoothingLength = 0.1;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkParticleNeighborhoods(const vtkParticleNeighborhoods&) = delete;
  void operator=(const vtkParticleNeighborhoods&) = delete;
};

#endif
