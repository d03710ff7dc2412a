// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceMapper
 * @brief Ray casts the free surface of a particle fluid from anisotropic kernels.
 *
 * Input: particles as polydata (or a composite of them). When they lack the
 * kernel arrays of vtkAnisotropicKernels, they are preprocessed here, once
 * per input change. Each render casts one ray per pixel through the Embree
 * scenes (raysuite::fluid::FluidSurfaceRayCaster) and draws the colour with its
 * depth, so the surface occludes and is occluded by other geometry.
 */
#ifndef vtkFluidSurfaceMapper_h
#define vtkFluidSurfaceMapper_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkFluidSurfaceKernelCache.h"
#include "vtkMapper.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

class vtkMultiProcessController;
class vtkPolyData;
// Two namespace blocks, not "namespace raysuite::fluid": ParaView 5.11's wrapper
// parser (vtkParse) does not take C++17 nested namespace definitions.
namespace raysuite
{
class ImageQuad;
namespace fluid
{
class FluidSurfaceRayCaster;
class OccluderGrid;
class ScreenTileBins;
struct SurfaceImage;
struct SurfaceKernels;
struct SurfaceSettings;
struct SurfaceShading;
}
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
  /// offset culling and its offset (in h_avg), the full traversal's segment
  /// length in h_avg (0: the whole ray at once, as the thesis) and the tile
  /// size in pixels of the camera rays' front-to-back kernel lists (0:
  /// Embree's BVH for every ray): raysuite::fluid::SurfaceSettings, whose defaults
  /// (thesis 3.4.3) are the only ones. Read per frame: no rebuild.
  void SetSurfaceThreshold(double value);
  double GetSurfaceThreshold() const;
  void SetSamplingStep(double value);
  double GetSamplingStep() const;
  void SetBisectionSteps(int value);
  int GetBisectionSteps() const;
  void SetOffsetCulling(bool value);
  bool GetOffsetCulling() const;
  void SetCullingOffset(double value);
  double GetCullingOffset() const;
  void SetTraversalSegment(double value);
  double GetTraversalSegment() const;
  void SetScreenTileSize(int value);
  int GetScreenTileSize() const;
  ///@}

  ///@{
  /// Ambient occlusion rays per hit (0: none are cast; at most 1024) and
  /// their reach in average h. Per frame, except over ranks in sort-last,
  /// where the reach sets the ghosts' margin.
  void SetAmbientOcclusionSamples(int value);
  int GetAmbientOcclusionSamples() const;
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
  /// Transparency (the actor's opacity below 1) stops blending layers when
  /// their accumulated opacity reaches OpacityCutoff (0.5-1) or after
  /// MaxLayers (1-256) crossings of the surface (raysuite::fluid::SurfaceShading's
  /// defaults). Per frame: no rebuild.
  void SetOpacityCutoff(double value);
  double GetOpacityCutoff() const;
  void SetMaxLayers(int value);
  int GetMaxLayers() const;
  ///@}

  ///@{
  /// Over ranks, where ambient occlusion or shadow rays are cast: ALL_KERNELS
  /// (every rank holds every kernel and casts its rows: exact, memory not
  /// divided), OWN_BOX (sort-last, each rank's secondary rays see its own
  /// and its ghost kernels only: divided, occluders further than the ghosts
  /// are missed) or OWN_BOX_AND_OCCLUDER_GRID (sort-last, and shadow rays
  /// that leave a rank's kernels test a coarse grid of the whole fluid that
  /// every rank holds, OccluderGridCells along the longest axis, one byte a
  /// cell); see Documentation/FluidSurface.md for the error of each.
  enum SecondaryRays
  {
    ALL_KERNELS = 0,
    OWN_BOX = 1,
    OWN_BOX_AND_OCCLUDER_GRID = 2
  };
  vtkSetClampMacro(SecondaryRaysOverRanks, int, ALL_KERNELS, OWN_BOX_AND_OCCLUDER_GRID);
  vtkGetMacro(SecondaryRaysOverRanks, int);
  vtkSetClampMacro(OccluderGridCells, int, 8, 1024);
  vtkGetMacro(OccluderGridCells, int);
  ///@}

  /// The particles of every point set in data (a data set or a tree of
  /// them) as one polydata without cells, point data kept.
  static vtkSmartPointer<vtkPolyData> MergeParticles(vtkDataObject* data);

  /// Anisotropic kernels of particles (velocity taken from an array named
  /// velocity/Velocity/v/V when present), together with the other ranks of
  /// controller (collective) or alone (null); null on failure.
  static vtkSmartPointer<vtkPolyData> Preprocess(
    vtkPolyData* particles, vtkMultiProcessController* controller);

  /// Preprocessed inputs are kept here (shared by the full and LOD mapper).
  void SetKernelCache(vtkFluidSurfaceKernelCache* cache);
  vtkFluidSurfaceKernelCache* GetKernelCache() const { return this->KernelCache; }

  /// Particles split over the ranks of controller, all of which render this
  /// view (null: this process alone). Then, in Render (every rank enters it,
  /// see vtkFluidSurfaceRepresentation), the kernels are computed together,
  /// each rank those of its own particles. An opaque surface without
  /// ambient occlusion or shadows is rendered sort-last: space is split into
  /// one box per rank (vtkFluidSurfaceDomainExchange), each rank receives
  /// the kernels that reach into its box and casts only through it, and
  /// ParaView's depth compositing (IceT) joins the boxes into the
  /// single-rank picture. Otherwise (transparency, AO, shadows: rays that
  /// cross boxes) every rank receives all kernels and casts the rows j with
  /// j % ranks == rank.
  void SetController(vtkMultiProcessController* controller);

  /// With a controller: the bounds of the particles of all ranks (reduced
  /// by the representation). Every rank reports them, so none is culled
  /// away from the collective Render and IceT takes every rank's rows.
  void SetGlobalBounds(const double bounds[6]);

  ///@{
  /// Work of the last frame (raysuite::fluid::RayCounters).
  vtkGetMacro(PrimaryRays, vtkIdType);
  vtkGetMacro(FirstPassHits, vtkIdType);
  vtkGetMacro(FullTraversals, vtkIdType);
  vtkGetMacro(KernelEvaluations, vtkIdType);
  vtkGetMacro(Samples, vtkIdType);
  vtkGetMacro(BisectionStepsTaken, vtkIdType);
  vtkGetMacro(AttributeInterpolations, vtkIdType);
  vtkGetMacro(AmbientOcclusionRays, vtkIdType);
  vtkGetMacro(ShadowRays, vtkIdType);
  vtkGetMacro(ContinuationRays, vtkIdType);
  ///@}

  ///@{
  /// This rank's share of the scene: kernels whose centre lies in its box,
  /// ghost kernels (centre outside, support reaching in) and bytes it moved
  /// in the sort-last exchange; all kernels, 0, 0 when not sort-last.
  vtkIdType GetOwnKernels() const { return this->DomainCounters[0]; }
  vtkIdType GetGhostKernels() const { return this->DomainCounters[1]; }
  vtkIdType GetBytesExchanged() const { return this->DomainCounters[2]; }
  /// Whether the last frame was rendered sort-last.
  bool GetSortLast() const { return this->SortLast; }
  /// On the first rank: every rank's share and work of the last frame, as a
  /// JSON list of objects (rank, sort_last, own_kernels, ghost_kernels,
  /// bytes_exchanged, primary_rays, samples, kernel_evaluations,
  /// composite_bytes: bytes of transparent fragments sent and received,
  /// occluder_grid_bytes: the shadow rays' occluder grid it holds,
  /// eye_in_fluid: 1 where the view starts inside the fluid,
  /// kernel_cache_insertions: preprocessed inputs it cached so far,
  /// scene_builds: GetSceneBuilds(), and in sort-last its box, xmin xmax
  /// ymin ymax zmin zmax).
  const char* GetRankCounters() const { return this->RankCounters.c_str(); }
  ///@}

  /// How many times this mapper built its scenes (kernel copy, Embree BVHs,
  /// the sort-last exchange): when the kernels, the colouring array or,
  /// over ranks in sort-last, the ghosts' margin or the occluder grid
  /// change. The query and shading knobs (sampling step, AO samples,
  /// shadows in one process, transparency...) never rebuild.
  vtkIdType GetSceneBuilds() const { return this->SceneBuilds; }

protected:
  vtkFluidSurfaceMapper();
  ~vtkFluidSurfaceMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// (Re)builds kernels and scenes when the input or a setting changed.
  bool Prepare(bool sortLast);
  /// Kernels of the input (collective over Controller), into Kernels.
  bool UpdateKernels(bool sortLast);
  /// Kernels of this rank's particles, or of all ranks' when gather
  /// (collective over Controller).
  vtkSmartPointer<vtkPolyData> DistributedKernels(vtkDataObject* localInput, bool gather);
  static vtkSmartPointer<vtkPolyData> AllGathered(
    vtkMultiProcessController* ranks, vtkPolyData* kernels);
  /// What the caster reads of preprocessed particles, and the sum and count
  /// of their finite h; false (and error) on missing or misshapen arrays.
  bool CasterKernels(vtkPolyData* particles, raysuite::fluid::SurfaceKernels& kernels, double& hSum,
    std::size_t& hCount, std::string& error);
  /// Agrees over the ranks on failure, attribute components and the h
  /// statistics before the sort-last exchange; false on any rank's failure.
  bool SortLastKernels(bool ok, raysuite::fluid::SurfaceKernels& kernels, double& hSum,
    std::size_t& hCount, std::string& error);
  /// flag on any rank (collective in sort-last, where all rebuild together).
  bool OnAnyRank(bool flag) const;
  /// Gathers the ranks' counters of the frame into RankCounters (collective).
  void GatherRankCounters();
  /// Blends the ranks' transparent fragments band by band (collective).
  void CompositeTransparentBands();
  static constexpr int RankCounterCount = 11;
  /// Whether the view's near plane starts inside the fluid (its middle;
  /// collective in sort-last, where the box holding it answers).
  bool ViewStartsInsideFluid(const double worldToNdc[16]) const;
  bool EyeInFluid = false; ///< of the last frame
  std::string RankCounters = "[]";
  /// Colour table and range of the display's lookup table for the caster's
  /// attribute; false when colouring is off.
  bool ColorMapping(raysuite::fluid::SurfaceShading& shading);

  /// What the scenes were built from (Prepare rebuilds when it changes).
  struct SceneKey
  {
    bool SortLast = false;
    bool ScalarVisibility = false;
    int ScalarMode = 0;
    std::string ArrayName;
    double AmbientOcclusionReach = 0.0; ///< sort-last only, as the rest below
    bool OccluderGrid = false;
    int OccluderGridCells = 0;
    std::array<double, 6> GlobalBounds{};
    bool operator==(const SceneKey& o) const
    {
      return SortLast == o.SortLast && ScalarVisibility == o.ScalarVisibility &&
        ScalarMode == o.ScalarMode && ArrayName == o.ArrayName &&
        AmbientOcclusionReach == o.AmbientOcclusionReach && OccluderGrid == o.OccluderGrid &&
        OccluderGridCells == o.OccluderGridCells && GlobalBounds == o.GlobalBounds;
    }
  };
  SceneKey CurrentSceneKey();
  SceneKey BuiltScene;
  vtkIdType SceneBuilds = 0;

  /// A knob of Surface or Shading: set, and Modified() (a render) when it changed.
  template <typename T>
  void SetKnob(T& knob, T value)
  {
    if (knob != value)
    {
      knob = value;
      this->Modified();
    }
  }
  /// The intersection's knobs (given to the caster per frame) and the
  /// shading's (each frame's shading starts from them), with the core's
  /// defaults. Behind pointers: the wrapped header sees no core header.
  std::unique_ptr<raysuite::fluid::SurfaceSettings> Surface;
  std::unique_ptr<raysuite::fluid::SurfaceShading> Shading;
  double AmbientOcclusionDistance = 2.0; ///< in h_avg (Shading's is in world units)
  bool Shadows = false;
  int SecondaryRaysOverRanks = ALL_KERNELS;
  int OccluderGridCells = 128;
  double AverageH = 1.0;

  vtkIdType PrimaryRays = 0, FirstPassHits = 0, FullTraversals = 0, KernelEvaluations = 0,
            Samples = 0, BisectionStepsTaken = 0, AttributeInterpolations = 0,
            AmbientOcclusionRays = 0, ShadowRays = 0, ContinuationRays = 0;

  /// The colour-mapped point array, or null when colouring is off.
  vtkDataArray* ColorArray(vtkPolyData* particles);

  std::unique_ptr<raysuite::fluid::FluidSurfaceRayCaster> Caster;
  vtkSmartPointer<vtkPolyData> Kernels;            ///< preprocessed particles in use
  vtkMultiProcessController* Controller = nullptr; ///< ranks sharing the view, or null
  double GlobalBounds[6] = { 1.0, -1.0, 1.0, -1.0, 1.0, -1.0 };
  bool SortLast = false; ///< the kernels are this rank's domain's
  std::array<double, 6> Domain{ 0.0, -1.0, 0.0, -1.0, 0.0, -1.0 }; ///< this rank's box
  std::array<vtkIdType, 3> DomainCounters{ 0, 0, 0 };
  vtkIdType CompositeBytes = 0; ///< moved by CompositeTransparentBands this frame
  std::unique_ptr<raysuite::fluid::OccluderGrid>
    Occluders; ///< other ranks' fluid for shadow rays (sort-last)
  /// Builds Occluders over GlobalBounds from the kernels of this rank's box
  /// (collective); exact: where this rank's kernels answer exactly.
  void BuildOccluderGrid(
    const raysuite::fluid::SurfaceKernels& kernels, const std::array<double, 6>& exact);
  /// The occluder grid's bounds (GlobalBounds) and the edge of its cubes.
  std::array<double, 6> OccluderBounds() const;
  double OccluderCellSize() const;
  /// Whether shadow rays use Occluders (sort-last, shadows, the grid option).
  bool UsesOccluderGrid() const
  {
    return this->SortLast && this->Shadows &&
      this->SecondaryRaysOverRanks == OWN_BOX_AND_OCCLUDER_GRID;
  }
  vtkTimeStamp LocalKeyTime;  ///< when LocalKey was computed
  std::uint64_t LocalKey = 0; ///< content hash of the local piece
  vtkIdType LocalCount = 0;   ///< its number of particles
  vtkSmartPointer<vtkFluidSurfaceKernelCache> KernelCache;
  std::vector<float> StopDepth; ///< depth of what was drawn before
  // Kept from frame to frame so that a frame reuses their pages.
  std::unique_ptr<raysuite::fluid::SurfaceImage> Image;
  std::unique_ptr<raysuite::fluid::ScreenTileBins> Bins;
  vtkTimeStamp KernelTime;
  vtkTimeStamp BuildTime;
  std::unique_ptr<raysuite::ImageQuad> Quad; ///< draws the picture with its depth

private:
  vtkFluidSurfaceMapper(const vtkFluidSurfaceMapper&) = delete;
  void operator=(const vtkFluidSurfaceMapper&) = delete;
};

#endif
