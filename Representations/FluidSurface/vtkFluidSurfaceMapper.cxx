// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceMapper.h"

#include "RaySuiteImageQuad.h"
#include "RaySuiteVtkCamera.h"

#include "FluidSurfaceRayCaster.h"
#include "OccluderGrid.h"
#include "SurfaceImageRenderer.h"
#include "TransparentBands.h"
#include "vtkAnisotropicKernels.h"
#include "vtkControllerAllToAll.h"
#include "vtkFluidSurfaceDomainExchange.h"
#include "vtkFluidSurfaceKernelCache.h"

#include "vtkActor.h"
#include "vtkAppendPolyData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDataObjectTreeRange.h"
#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkFluidSurfaceMapper);

namespace
{
// The first array of one of these names with that many components: what the
// representation takes from its input, and what the cache key hashes.
vtkDataArray* NamedArray(vtkPointData* pd, std::initializer_list<const char*> names, int components)
{
  for (const char* name : names)
  {
    vtkDataArray* a = pd->GetArray(name);
    if (a && a->GetNumberOfComponents() == components)
    {
      return a;
    }
  }
  return nullptr;
}

vtkDataArray* VelocityArray(vtkPointData* pd)
{
  return NamedArray(pd, { "velocity", "Velocity", "v", "V" }, 3);
}

// A simulation's own h and kinds (or Particle Neighborhoods' output) are used
// as they are; without them they are estimated.
vtkDataArray* SmoothingLengthArray(vtkPointData* pd)
{
  return NamedArray(pd, { "SmoothingLength", "smoothing_length", "h" }, 1);
}

vtkDataArray* BoundaryKindArray(vtkPointData* pd)
{
  return NamedArray(pd, { "BoundaryKind" }, 1);
}

std::uint64_t CacheKey(vtkPolyData* particles)
{
  vtkPointData* pd = particles->GetPointData();
  return vtkFluidSurfaceKernelCache::Key(
    particles, { VelocityArray(pd), SmoothingLengthArray(pd), BoundaryKindArray(pd) });
}
} // namespace

vtkFluidSurfaceMapper::vtkFluidSurfaceMapper()
  : Surface(std::make_unique<raysuite::fluid::SurfaceSettings>())
  , Shading(std::make_unique<raysuite::fluid::SurfaceShading>())
  , KernelCache(vtkSmartPointer<vtkFluidSurfaceKernelCache>::New())
{
}

// The knobs live in the core's structs (their defaults are the only ones).
#define RAYSUITE_KNOB(Name, Type, Owner)                                                           \
  void vtkFluidSurfaceMapper::Set##Name(Type value)                                                \
  {                                                                                                \
    this->SetKnob(this->Owner->Name, value);                                                       \
  }                                                                                                \
  Type vtkFluidSurfaceMapper::Get##Name() const                                                    \
  {                                                                                                \
    return this->Owner->Name;                                                                      \
  }
#define RAYSUITE_CLAMPED_KNOB(Name, Type, Owner, Lo, Hi)                                           \
  void vtkFluidSurfaceMapper::Set##Name(Type value)                                                \
  {                                                                                                \
    this->SetKnob(this->Owner->Name, std::clamp<Type>(value, Lo, Hi));                             \
  }                                                                                                \
  Type vtkFluidSurfaceMapper::Get##Name() const                                                    \
  {                                                                                                \
    return this->Owner->Name;                                                                      \
  }
RAYSUITE_KNOB(SurfaceThreshold, double, Surface)
RAYSUITE_KNOB(SamplingStep, double, Surface)
RAYSUITE_KNOB(BisectionSteps, int, Surface)
RAYSUITE_KNOB(OffsetCulling, bool, Surface)
RAYSUITE_KNOB(CullingOffset, double, Surface)
RAYSUITE_KNOB(TraversalSegment, double, Surface)
RAYSUITE_KNOB(ScreenTileSize, int, Surface)
RAYSUITE_CLAMPED_KNOB(AmbientOcclusionSamples, int, Shading, 0, 1024)
RAYSUITE_CLAMPED_KNOB(OpacityCutoff, double, Shading, 0.5, 1.0)
RAYSUITE_CLAMPED_KNOB(MaxLayers, int, Shading, 1, 256)
#undef RAYSUITE_KNOB
#undef RAYSUITE_CLAMPED_KNOB

void vtkFluidSurfaceMapper::SetKernelCache(vtkFluidSurfaceKernelCache* cache)
{
  if (cache && cache != this->KernelCache)
  {
    this->KernelCache = cache;
    this->Modified();
  }
}

void vtkFluidSurfaceMapper::SetController(vtkMultiProcessController* controller)
{
  if (controller && controller->GetNumberOfProcesses() < 2)
  {
    controller = nullptr;
  }
  if (controller != this->Controller)
  {
    this->Controller = controller;
    this->Kernels = nullptr; // the other path's kernels do not apply
    this->Modified();
  }
}

void vtkFluidSurfaceMapper::SetGlobalBounds(const double bounds[6])
{
  std::copy_n(bounds, 6, this->GlobalBounds);
}

vtkSmartPointer<vtkPolyData> vtkFluidSurfaceMapper::DistributedKernels(
  vtkDataObject* localInput, bool gather)
{
  vtkMultiProcessController* ranks = this->Controller;
  // Merged and hashed only when the local piece changed: this runs every frame.
  vtkSmartPointer<vtkPolyData> local;
  if (!localInput || localInput->GetMTime() > this->LocalKeyTime)
  {
    local = MergeParticles(localInput);
    this->LocalKey = CacheKey(local);
    this->LocalCount = local->GetNumberOfPoints();
    this->LocalKeyTime.Modified();
  }
  // The gathered kernels and this rank's own are cached apart.
  const std::uint64_t key = gather ? this->LocalKey : this->LocalKey ^ 0x9E3779B97F4A7C15ULL;
  // Every rank must take the same branch: a miss anywhere preprocesses
  // everywhere; an empty set everywhere renders nothing.
  vtkPolyData* cached = this->KernelCache->Find(key);
  const long mine[2] = { cached ? 0L : 1L, long(this->LocalCount) };
  long total[2] = { 0, 0 };
  ranks->AllReduce(mine, total, 2, vtkCommunicator::SUM_OP);
  if (total[1] == 0)
  {
    return nullptr;
  }
  if (total[0] == 0)
  {
    return cached;
  }
  if (!local)
  {
    local = MergeParticles(localInput);
  }
  vtkSmartPointer<vtkPolyData> kernels = Preprocess(local, ranks);
  const int ok = kernels ? 1 : 0;
  int allOk = 0;
  ranks->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
  if (!allOk)
  {
    vtkErrorMacro(
      "Fluid Surface: the particles could not be preprocessed (see the message above).");
    return nullptr;
  }
  if (gather)
  {
    kernels = AllGathered(ranks, kernels);
  }
  this->KernelCache->Insert(key, kernels);
  return kernels;
}

vtkSmartPointer<vtkPolyData> vtkFluidSurfaceMapper::AllGathered(
  vtkMultiProcessController* ranks, vtkPolyData* kernels)
{
  // Each rank built the kernels of its own particles knowing its
  // neighbours'; now each gets all of them to cast its rows of the image.
  std::vector<vtkSmartPointer<vtkDataObject>> pieces;
  ranks->AllGather(kernels, pieces);
  vtkNew<vtkAppendPolyData> append;
  for (const auto& piece : pieces)
  {
    auto* poly = vtkPolyData::SafeDownCast(piece);
    if (poly && poly->GetNumberOfPoints() > 0)
    {
      append->AddInputData(poly);
    }
  }
  append->Update();
  return append->GetOutput();
}

vtkFluidSurfaceMapper::~vtkFluidSurfaceMapper() = default;

int vtkFluidSurfaceMapper::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  return 1;
}

vtkSmartPointer<vtkPolyData> vtkFluidSurfaceMapper::MergeParticles(vtkDataObject* data)
{
  auto asParticles = [](vtkPointSet* set)
  {
    vtkNew<vtkPolyData> poly;
    if (set->GetPoints())
    {
      poly->SetPoints(set->GetPoints());
      poly->GetPointData()->ShallowCopy(set->GetPointData());
    }
    return vtkSmartPointer<vtkPolyData>(poly);
  };
  if (auto* set = vtkPointSet::SafeDownCast(data))
  {
    return asParticles(set);
  }
  vtkNew<vtkAppendPolyData> append;
  if (auto* tree = vtkDataObjectTree::SafeDownCast(data))
  {
    for (vtkDataObject* leaf :
      vtk::Range(tree,
        vtk::DataObjectTreeOptions::TraverseSubTree | vtk::DataObjectTreeOptions::SkipEmptyNodes |
          vtk::DataObjectTreeOptions::VisitOnlyLeaves))
    {
      if (auto* set = vtkPointSet::SafeDownCast(leaf))
      {
        append->AddInputData(asParticles(set));
      }
    }
  }
  if (append->GetNumberOfInputConnections(0) == 0)
  {
    return vtkSmartPointer<vtkPolyData>::New();
  }
  append->Update();
  return append->GetOutput();
}

vtkSmartPointer<vtkPolyData> vtkFluidSurfaceMapper::Preprocess(
  vtkPolyData* particles, vtkMultiProcessController* controller)
{
  vtkNew<vtkAnisotropicKernels> kernels;
  kernels->SetController(controller);
  vtkPointData* pd = particles->GetPointData();
  if (vtkDataArray* h = SmoothingLengthArray(pd))
  {
    kernels->SetSmoothingLengthSource(vtkParticleNeighborhoods::FROM_ARRAY);
    kernels->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, h->GetName());
  }
  if (vtkDataArray* kinds = BoundaryKindArray(pd))
  {
    kernels->SetBoundaryKindSource(vtkParticleNeighborhoods::FROM_KIND_ARRAY);
    kernels->SetInputArrayToProcess(
      1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, kinds->GetName());
  }
  if (vtkDataArray* v = VelocityArray(pd))
  {
    kernels->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, v->GetName());
  }
  kernels->SetInputData(particles);
  kernels->Update();
  vtkSmartPointer<vtkPolyData> out = vtkPolyData::SafeDownCast(kernels->GetOutputDataObject(0));
  if (!out || !out->GetPointData()->GetArray("KernelMatrix"))
  {
    return nullptr;
  }
  // What the renderer does not read is not kept (in the cache, per time
  // step): about 40 bytes per particle in float, 75 in double. The input's
  // own arrays stay.
  for (const char* name : { "PrincipalStretch", "PrincipalRotation", "Density", "ComponentId",
         "PreprocessedByRank", "NeighborCount" })
  {
    if (!pd->GetArray(name))
    {
      out->GetPointData()->RemoveArray(name);
    }
  }
  return out;
}

vtkDataArray* vtkFluidSurfaceMapper::ColorArray(vtkPolyData* particles)
{
  if (!this->GetScalarVisibility() ||
    this->GetScalarMode() != VTK_SCALAR_MODE_USE_POINT_FIELD_DATA || !this->GetArrayName() ||
    !this->GetLookupTable())
  {
    return nullptr;
  }
  return particles->GetPointData()->GetArray(this->GetArrayName());
}

bool vtkFluidSurfaceMapper::UpdateKernels(bool sortLast)
{
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  if (this->Controller)
  {
    // Collective: every rank renders every frame (RENDER_EMPTY_IMAGES).
    // Sort-last keeps this rank's own kernels, else all ranks' are gathered.
    vtkSmartPointer<vtkPolyData> kernels = this->DistributedKernels(input, !sortLast);
    if (kernels != this->Kernels || sortLast != this->SortLast)
    {
      this->Kernels = kernels;
      this->SortLast = sortLast;
      this->Caster.reset();
      this->KernelTime.Modified();
    }
    return this->Kernels != nullptr;
  }
  this->SortLast = false;
  if (!input)
  {
    return false;
  }
  if (this->Kernels && input->GetMTime() <= this->KernelTime)
  {
    return true;
  }
  vtkSmartPointer<vtkPolyData> particles = MergeParticles(input);
  this->Kernels = nullptr;
  this->Caster.reset();
  if (particles->GetNumberOfPoints() == 0)
  {
    return false;
  }
  vtkPointData* pd = particles->GetPointData();
  if (!pd->GetArray("KernelMatrix") || !pd->GetArray("KernelRole"))
  {
    // Each time step once: found again by content when it comes back.
    const std::uint64_t key = CacheKey(particles);
    if (vtkPolyData* cached = this->KernelCache->Find(key))
    {
      particles = cached;
    }
    else
    {
      // Preprocess here, on this process only: a render must not wait
      // for other ranks.
      particles = Preprocess(particles, nullptr);
      if (!particles)
      {
        vtkErrorMacro(
          "Fluid Surface: the particles could not be preprocessed (see the message above).");
        return false;
      }
      this->KernelCache->Insert(key, particles);
    }
  }
  this->Kernels = particles;
  this->KernelTime.Modified();
  return true;
}

bool vtkFluidSurfaceMapper::CasterKernels(vtkPolyData* particles,
  raysuite::fluid::SurfaceKernels& k, double& hSum, std::size_t& hCount, std::string& error)
{
  hSum = 0.0;
  hCount = 0;
  if (this->SortLast && particles->GetNumberOfPoints() == 0)
  {
    return true; // an empty piece: no kernels of its own, ghosts may come
  }
  vtkPointData* pd = particles->GetPointData();
  // Read in place (no per-particle copies of the arrays: they would be the
  // peak of a first image); missing or misshapen arrays are an error.
  vtkDataArray* arrays[7] = { pd->GetArray("KernelRole"), pd->GetArray("SmoothedPosition"),
    pd->GetArray("KernelMatrix"), pd->GetArray("KernelCoefficient"), pd->GetArray("KernelExtent"),
    pd->GetArray("InnerSphereRadius"),
    particles->GetPoints() ? particles->GetPoints()->GetData() : nullptr };
  const int components[7] = { 1, 3, 9, 1, 3, 1, 3 };
  const char* names[7] = { "KernelRole", "SmoothedPosition", "KernelMatrix", "KernelCoefficient",
    "KernelExtent", "InnerSphereRadius", "points" };
  for (int a = 0; a < 7; ++a)
  {
    if (!arrays[a] || arrays[a]->GetNumberOfComponents() != components[a] ||
      arrays[a]->GetNumberOfTuples() != particles->GetNumberOfPoints())
    {
      error = std::string("Fluid Surface: the kernel array '") + names[a] +
        "' is missing or has the wrong size (run Anisotropic Kernels, or give the particles "
        "without kernel arrays).";
      return false;
    }
  }
  const auto role = vtk::DataArrayValueRange<1>(arrays[0]);
  const auto center = vtk::DataArrayValueRange<3>(arrays[1]);
  const auto g = vtk::DataArrayValueRange<9>(arrays[2]);
  const auto coefficient = vtk::DataArrayValueRange<1>(arrays[3]);
  const auto extent = vtk::DataArrayValueRange<3>(arrays[4]);
  const auto radius = vtk::DataArrayValueRange<1>(arrays[5]);
  const auto points = vtk::DataArrayValueRange<3>(arrays[6]);
  vtkDataArray* hArray = pd->GetArray("SmoothingLength");
  if (hArray &&
    (hArray->GetNumberOfComponents() != 1 || hArray->GetNumberOfTuples() != role.size()))
  {
    hArray = nullptr;
  }
  vtkDataArray* color = this->ColorArray(particles);
  const int nc = color ? std::min(color->GetNumberOfComponents(), 3) : 0;
  k.AttributeComponents = nc;
  const std::size_t n = std::size_t(role.size());
  std::size_t kernels = 0, spheres = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    kernels += role[i] == 1.0;
    spheres += role[i] == 0.0;
  }
  k.Center.reserve(3 * kernels);
  k.Extent.reserve(3 * kernels);
  k.G.reserve(9 * kernels);
  k.Coefficient.reserve(kernels);
  k.Attribute.reserve(std::size_t(nc) * kernels);
  k.SphereCenter.reserve(3 * spheres);
  k.SphereRadius.reserve(spheres);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (role[i] == 1.0)
    {
      for (int c = 0; c < 3; ++c)
      {
        k.Center.push_back(center[3 * i + c]);
        k.Extent.push_back(extent[3 * i + c]);
      }
      for (int c = 0; c < 9; ++c)
      {
        k.G.push_back(g[9 * i + c]);
      }
      k.Coefficient.push_back(coefficient[i]);
      for (int c = 0; c < nc; ++c)
      {
        k.Attribute.push_back(color->GetComponent(vtkIdType(i), c));
      }
    }
    else if (role[i] == 0.0)
    {
      for (int c = 0; c < 3; ++c)
      {
        k.SphereCenter.push_back(points[3 * i + c]);
      }
      k.SphereRadius.push_back(radius[i]);
    }
    const double hi = hArray ? hArray->GetComponent(vtkIdType(i), 0) : 0.0;
    if (hArray && std::isfinite(hi))
    {
      hSum += hi;
      ++hCount;
    }
  }
  return true;
}

bool vtkFluidSurfaceMapper::Prepare(bool sortLast)
{
  if (!this->UpdateKernels(sortLast))
  {
    return false;
  }
  // In sort-last every rank rebuilds together: the exchange is collective.
  // Only what the scenes are built from counts; the knobs of the queries
  // and the shading reach the caster below, each frame.
  const SceneKey key = this->CurrentSceneKey();
  const bool stale =
    !this->Caster || this->BuildTime <= this->KernelTime || !(key == this->BuiltScene);
  if (!this->OnAnyRank(stale))
  {
    this->Caster->SetSettings(*this->Surface);
    return true;
  }
  raysuite::fluid::SurfaceKernels k;
  double hSum = 0.0;
  std::size_t hCount = 0;
  std::string error;
  bool ok = this->CasterKernels(this->Kernels, k, hSum, hCount, error);
  if (this->SortLast)
  {
    ok = this->SortLastKernels(ok, k, hSum, hCount, error);
  }
  if (!ok)
  {
    vtkErrorMacro(<< (error.empty() ? "Fluid Surface: another rank could not prepare its kernels."
                                    : error));
    this->Caster.reset();
    return false;
  }
  k.AverageH = hCount ? hSum / double(hCount) : 0.0;
  this->AverageH = k.AverageH > 0.0 ? k.AverageH : 1.0;
  if (this->SortLast)
  {
    // Ambient occlusion rays reach AO distance from a hit: ghosts that far
    // out make them exact; shadow rays reach across the scene (not exact,
    // unless the occluder grid stands in for the rest: its cells start a
    // cell out, where the ghosts end).
    double margin = this->Shading->AmbientOcclusionSamples > 0
      ? this->AmbientOcclusionDistance * this->AverageH
      : 0.0;
    if (this->UsesOccluderGrid())
    {
      margin = std::max(margin, 1.001 * this->OccluderCellSize());
    }
    vtkFluidSurfaceDomainExchange::Result mine =
      vtkFluidSurfaceDomainExchange::Exchange(this->Controller, std::move(k), margin);
    k = std::move(mine.Kernels);
    this->Domain = mine.Domain;
    if (this->UsesOccluderGrid())
    {
      std::array<double, 6> exact = this->Domain;
      for (int a = 0; a < 3; ++a)
      {
        exact[2 * a] -= margin;
        exact[2 * a + 1] += margin;
      }
      this->BuildOccluderGrid(k, exact);
    }
    else
    {
      this->Occluders.reset();
    }
    this->DomainCounters = { vtkIdType(mine.OwnKernels), vtkIdType(mine.GhostKernels),
      vtkIdType(mine.BytesMoved) };
  }
  else
  {
    this->DomainCounters = { vtkIdType(k.GetNumberOfKernels()), 0, 0 };
  }
  this->Caster = std::make_unique<raysuite::fluid::FluidSurfaceRayCaster>();
  this->Caster->Build(std::move(k), *this->Surface);
  this->BuiltScene = key;
  ++this->SceneBuilds;
  this->BuildTime.Modified();
  return true;
}

vtkFluidSurfaceMapper::SceneKey vtkFluidSurfaceMapper::CurrentSceneKey()
{
  SceneKey key;
  key.SortLast = this->SortLast;
  key.ScalarVisibility = this->GetScalarVisibility() != 0;
  key.ScalarMode = this->GetScalarMode();
  key.ArrayName = this->GetArrayName() ? this->GetArrayName() : "";
  if (this->SortLast)
  {
    // The ghosts' margin and the occluder grid are built with the scene.
    key.AmbientOcclusionReach =
      this->Shading->AmbientOcclusionSamples > 0 ? this->AmbientOcclusionDistance : 0.0;
    key.OccluderGrid = this->UsesOccluderGrid();
    key.OccluderGridCells = key.OccluderGrid ? this->OccluderGridCells : 0;
    std::copy_n(this->GlobalBounds, 6, key.GlobalBounds.begin());
  }
  return key;
}

std::array<double, 6> vtkFluidSurfaceMapper::OccluderBounds() const
{
  const double* b = this->GlobalBounds;
  return { b[0], b[1], b[2], b[3], b[4], b[5] };
}

double vtkFluidSurfaceMapper::OccluderCellSize() const
{
  return raysuite::fluid::OccluderGrid::CellSize(this->OccluderBounds(), this->OccluderGridCells,
    raysuite::fluid::OccluderGrid::MinCellOverH * this->AverageH);
}

void vtkFluidSurfaceMapper::BuildOccluderGrid(
  const raysuite::fluid::SurfaceKernels& kernels, const std::array<double, 6>& exact)
{
  if (!this->Occluders)
  {
    this->Occluders = std::make_unique<raysuite::fluid::OccluderGrid>();
  }
  raysuite::fluid::OccluderGrid& grid = *this->Occluders;
  grid.Reset(this->OccluderBounds(), this->OccluderGridCells,
    raysuite::fluid::OccluderGrid::MinCellOverH * this->AverageH);
  grid.MarkCentres(kernels, this->Domain);
  std::vector<std::uint8_t>& marks = grid.GetMarks();
  std::vector<std::uint8_t> all(marks.size());
  this->Controller->AllReduce(
    marks.data(), all.data(), vtkIdType(marks.size()), vtkCommunicator::MAX_OP);
  marks.swap(all);
  grid.DropInside(exact);
}

bool vtkFluidSurfaceMapper::OnAnyRank(bool flag) const
{
  if (!this->SortLast)
  {
    return flag; // one rank, or ranks that each build from all kernels
  }
  const int mine = flag ? 1 : 0;
  int any = 0;
  this->Controller->AllReduce(&mine, &any, 1, vtkCommunicator::MAX_OP);
  return any != 0;
}

bool vtkFluidSurfaceMapper::SortLastKernels(bool ok, raysuite::fluid::SurfaceKernels& k,
  double& hSum, std::size_t& hCount, std::string& error)
{
  // One reduction: failures, the attribute components (an empty piece has
  // none) and the h statistics that set the sampling step everywhere.
  const double mine[4] = { ok ? 0.0 : 1.0, double(k.AttributeComponents), hSum, double(hCount) };
  double sums[4] = { 0, 0, 0, 0 }, maxima[4] = { 0, 0, 0, 0 };
  this->Controller->AllReduce(mine, sums, 4, vtkCommunicator::SUM_OP);
  this->Controller->AllReduce(mine, maxima, 4, vtkCommunicator::MAX_OP);
  if (sums[0] > 0.0)
  {
    return false;
  }
  const int components = int(maxima[1]);
  if (k.AttributeComponents != components && k.GetNumberOfKernels() > 0)
  {
    error = "Fluid Surface: the colour array has a different number of components on another rank.";
    ok = false;
  }
  k.AttributeComponents = components;
  hSum = sums[2];
  hCount = std::size_t(sums[3]);
  const double failed = ok ? 0.0 : 1.0;
  double anyFailed = 0.0;
  this->Controller->AllReduce(&failed, &anyFailed, 1, vtkCommunicator::MAX_OP);
  return anyFailed == 0.0;
}

double* vtkFluidSurfaceMapper::GetBounds()
{
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  if (this->Controller)
  {
    std::copy_n(this->GlobalBounds, 6, this->Bounds);
    return this->Bounds;
  }
  if (vtkDataSet* ds = vtkDataSet::SafeDownCast(input))
  {
    ds->GetBounds(this->Bounds);
  }
  else if (auto* cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    cd->GetBounds(this->Bounds);
  }
  else
  {
    vtkMath::UninitializeBounds(this->Bounds);
  }
  return this->Bounds;
}

bool vtkFluidSurfaceMapper::ColorMapping(raysuite::fluid::SurfaceShading& shading)
{
  vtkScalarsToColors* lut = this->GetLookupTable();
  if (!this->Caster || this->Caster->GetAttributeComponents() == 0 || !lut)
  {
    return false;
  }
  // Sampled once per frame through the LUT itself, so Color By, presets,
  // log scale and the range all apply; the rays then only index the table.
  constexpr int entries = 1024;
  const double* range = lut->GetRange();
  shading.ColorRange = { range[0], range[1] };
  shading.ColorLogScale = lut->UsingLogScale() && range[0] > 0.0 && range[1] > 0.0;
  shading.ColorComponent =
    lut->GetVectorMode() == vtkScalarsToColors::COMPONENT ? lut->GetVectorComponent() : -1;
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfValues(entries + 1);
  for (int k = 0; k < entries; ++k)
  {
    const double u = double(k) / double(entries - 1);
    values->SetValue(k,
      shading.ColorLogScale
        ? std::pow(10.0, std::log10(range[0]) + u * (std::log10(range[1]) - std::log10(range[0])))
        : range[0] + u * (range[1] - range[0]));
  }
  values->SetValue(entries, std::nan(""));
  // One component: mapped as scalars whatever the LUT's vector mode.
  vtkSmartPointer<vtkUnsignedCharArray> rgba =
    vtk::TakeSmartPointer(lut->MapScalars(values, VTK_COLOR_MODE_MAP_SCALARS, 0, VTK_RGBA));
  shading.ColorTable.resize(3 * entries);
  for (int k = 0; k < 3 * entries; ++k)
  {
    shading.ColorTable[k] = float(rgba->GetValue(vtkIdType(4 * (k / 3) + k % 3)) / 255.0);
  }
  for (int c = 0; c < 3; ++c)
  {
    shading.NanColor[c] = float(rgba->GetValue(vtkIdType(4 * entries + c)) / 255.0);
  }
  return true;
}

void vtkFluidSurfaceMapper::Render(vtkRenderer* renderer, vtkActor* actor)
{
  // Sort-last where each rank's picture of its own part of space is exact
  // (no secondary rays that would need other ranks' kernels), or where the
  // user accepts secondary rays that see its box only. Opaque boxes
  // composite by depth (IceT), transparent ones by CompositeTransparentBands.
  const bool secondary = this->Shading->AmbientOcclusionSamples > 0 || this->Shadows;
  const bool sortLast =
    this->Controller && (!secondary || this->SecondaryRaysOverRanks != ALL_KERNELS);
  if (!this->Prepare(sortLast))
  {
    return;
  }
  raysuite::VtkView view;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!window || !raysuite::ViewOf(renderer, view))
  {
    return;
  }
  const int width = view.Camera.Width, height = view.Camera.Height, x0 = view.Origin[0],
            y0 = view.Origin[1];
  const double* worldToNdc = view.WorldToNdc;
  raysuite::fluid::SurfaceShading shading = *this->Shading; // the user's knobs
  vtkProperty* property = actor->GetProperty();
  property->GetDiffuseColor(shading.Color.data());
  shading.Ambient = std::max(0.15, property->GetAmbient());
  shading.Opacity = property->GetOpacity();
  shading.AmbientOcclusionDistance = this->AmbientOcclusionDistance * this->AverageH;
  this->ColorMapping(shading);
  shading.ShadowOccluders = this->UsesOccluderGrid() ? this->Occluders.get() : nullptr;
  if (this->Shadows)
  {
    vtkLightCollection* lights = renderer->GetLights();
    vtkCollectionSimpleIterator it;
    lights->InitTraversal(it);
    while (vtkLight* light = lights->GetNextLight(it))
    {
      if (light->GetSwitch() && light->GetIntensity() > 0.0 && !light->LightTypeIsHeadlight() &&
        !light->GetPositional())
      {
        double p[3], f[3];
        light->GetTransformedPosition(p);
        light->GetTransformedFocalPoint(f);
        const double d[3] = { p[0] - f[0], p[1] - f[1], p[2] - f[2] };
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (len > 0.0)
        {
          shading.ShadowLights.push_back({ d[0] / len, d[1] / len, d[2] / len });
          shading.ShadowLightIntensities.push_back(light->GetIntensity());
        }
      }
      else if (light->GetSwitch() && light->GetIntensity() > 0.0 &&
        !light->LightTypeIsHeadlight() && light->GetPositional())
      {
        double p[3], f[3];
        light->GetTransformedPosition(p);
        light->GetTransformedFocalPoint(f);
        const double d[3] = { f[0] - p[0], f[1] - p[1], f[2] - p[2] };
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        shading.PointLights.push_back({ p[0], p[1], p[2] });
        shading.PointLightIntensities.push_back(light->GetIntensity());
        // A cone of 90 degrees or more is a point light (VTK's convention).
        const bool spot = light->GetConeAngle() < 90.0 && len > 0.0;
        shading.PointLightAxes.push_back(spot
            ? std::array<double, 3>{ d[0] / len, d[1] / len, d[2] / len }
            : std::array<double, 3>{ 0.0, 0.0, 1.0 });
        shading.PointLightConeCosines.push_back(
          spot ? std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle())) : -1.0);
      }
      else if (light->GetSwitch() && light->LightTypeIsHeadlight())
      {
        shading.HeadlightIntensity = light->GetIntensity();
      }
    }
    // Across all of the data, also where this rank holds only its box.
    const double* b = this->GetBounds();
    shading.ShadowStart = 0.3 * this->AverageH;
    shading.ShadowReach = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                            (b[5] - b[4]) * (b[5] - b[4])) +
      this->AverageH;
  }
  // Rays end at what is drawn already (opaque geometry before this prop):
  // no work behind it, and transparent layers stop there.
  this->StopDepth.resize(std::size_t(width) * std::size_t(height));
  const bool haveDepth = window->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1,
                           this->StopDepth.data()) == VTK_OK;
  if (!this->Image)
  {
    this->Image = std::make_unique<raysuite::fluid::SurfaceImage>();
    this->Bins = std::make_unique<raysuite::fluid::ScreenTileBins>();
  }
  const raysuite::fluid::SurfaceImage& image = *this->Image;
  this->EyeInFluid = this->ViewStartsInsideFluid(worldToNdc);
  raysuite::fluid::SurfaceImageRenderer::Render(*this->Caster, worldToNdc, width, height, shading,
    *this->Image, *this->Bins, this->EyeInFluid, haveDepth ? this->StopDepth.data() : nullptr,
    this->Controller && !this->SortLast ? this->Controller->GetLocalProcessId() : 0,
    this->Controller && !this->SortLast ? this->Controller->GetNumberOfProcesses() : 1,
    this->SortLast ? &this->Domain : nullptr);
  this->CompositeBytes = 0;
  if (this->SortLast && shading.Opacity < 1.0)
  {
    this->CompositeTransparentBands();
  }
  this->PrimaryRays = vtkIdType(image.Counters.PrimaryRays);
  this->FirstPassHits = vtkIdType(image.Counters.FirstPassHits);
  this->FullTraversals = vtkIdType(image.Counters.FullTraversals);
  this->KernelEvaluations = vtkIdType(image.Counters.KernelEvaluations);
  this->Samples = vtkIdType(image.Counters.Samples);
  this->BisectionStepsTaken = vtkIdType(image.Counters.BisectionSteps);
  this->AttributeInterpolations = vtkIdType(image.Counters.AttributeInterpolations);
  this->AmbientOcclusionRays = vtkIdType(image.Counters.AmbientOcclusionRays);
  this->ShadowRays = vtkIdType(image.Counters.ShadowRays);
  this->ContinuationRays = vtkIdType(image.Counters.ContinuationRays);
  this->GatherRankCounters();
  if (!this->Quad)
    this->Quad = std::make_unique<raysuite::ImageQuad>();
  if (!this->Quad->Draw(renderer, width, height, image.RGBA.data(), image.Depth.data()))
    vtkErrorMacro("Fluid Surface: the compositing shader did not compile.");
}

bool vtkFluidSurfaceMapper::ViewStartsInsideFluid(const double worldToNdc[16]) const
{
  // The middle of the near plane: the eye of a perspective view.
  double ndcToWorld[16];
  vtkMatrix4x4::Invert(worldToNdc, ndcToWorld);
  double p[4] = { 0.0, 0.0, -1.0, 1.0 };
  vtkMatrix4x4::MultiplyPoint(ndcToWorld, p, p);
  const double x[3] = { p[0] / p[3], p[1] / p[3], p[2] / p[3] };
  if (!this->SortLast)
  {
    return this->Caster->Contains(x);
  }
  // Only the box holding it sees all the fluid around it; every box must
  // know (its rays from faces inside the fluid then see exits).
  const std::array<double, 6>& b = this->Domain;
  const bool mine = x[0] >= b[0] && x[0] <= b[1] && x[1] >= b[2] && x[1] <= b[3] && x[2] >= b[4] &&
    x[2] <= b[5] && this->Caster->Contains(x);
  const int local = mine ? 1 : 0;
  int any = 0;
  this->Controller->AllReduce(&local, &any, 1, vtkCommunicator::MAX_OP);
  return any != 0;
}

void vtkFluidSurfaceMapper::CompositeTransparentBands()
{
  // Collective (direct send): each rank gets the fragments of its band of
  // rows and draws the band blended; IceT then joins the bands by depth,
  // each drawn by one rank only.
  const int ranks = this->Controller->GetNumberOfProcesses(),
            me = this->Controller->GetLocalProcessId();
  std::vector<std::vector<double>> buffers =
    raysuite::fluid::TransparentBands::Split(*this->Image, ranks, me);
  std::vector<int> offsets;
  std::uint64_t moved = 0;
  const std::vector<double> received =
    vtkControllerAllToAll::Exchange(this->Controller, buffers, offsets, moved);
  raysuite::fluid::TransparentBands::Blend(*this->Image, ranks, me, received.data(),
    received.size() / raysuite::fluid::TransparentBands::FragmentSize);
  this->CompositeBytes = vtkIdType(moved);
}

void vtkFluidSurfaceMapper::GatherRankCounters()
{
  const vtkIdType mine[RankCounterCount] = { this->DomainCounters[0], this->DomainCounters[1],
    this->DomainCounters[2], this->PrimaryRays, this->Samples, this->KernelEvaluations,
    this->CompositeBytes,
    vtkIdType(
      this->UsesOccluderGrid() && this->Occluders ? this->Occluders->GetNumberOfCells() : 0),
    this->EyeInFluid ? 1 : 0, vtkIdType(this->KernelCache ? this->KernelCache->GetInsertions() : 0),
    this->SceneBuilds };
  const int ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  std::vector<vtkIdType> all(std::size_t(ranks) * RankCounterCount);
  std::vector<double> boxes(std::size_t(ranks) * 6);
  if (this->Controller)
  {
    // Every rank renders every frame: a small gather to the rank that
    // answers the client's information requests.
    this->Controller->Gather(mine, all.data(), RankCounterCount, 0);
    this->Controller->Gather(this->Domain.data(), boxes.data(), 6, 0);
  }
  else
  {
    std::copy_n(mine, RankCounterCount, all.data());
    std::copy_n(this->Domain.data(), 6, boxes.data());
  }
  static const char* const names[RankCounterCount] = { "own_kernels", "ghost_kernels",
    "bytes_exchanged", "primary_rays", "samples", "kernel_evaluations", "composite_bytes",
    "occluder_grid_bytes", "eye_in_fluid", "kernel_cache_insertions", "scene_builds" };
  std::ostringstream json;
  json << "[";
  for (int r = 0; r < ranks; ++r)
  {
    json << (r ? ", " : "") << "{\"rank\": " << r
         << ", \"sort_last\": " << (this->SortLast ? 1 : 0);
    for (int c = 0; c < RankCounterCount; ++c)
    {
      json << ", \"" << names[c]
           << "\": " << all[std::size_t(r) * RankCounterCount + std::size_t(c)];
    }
    if (this->SortLast)
    {
      json << ", \"box\": [" << std::setprecision(17);
      for (int k = 0; k < 6; ++k)
      {
        json << (k ? ", " : "") << boxes[std::size_t(r) * 6 + std::size_t(k)];
      }
      json << "]";
    }
    json << "}";
  }
  json << "]";
  this->RankCounters = json.str();
}

void vtkFluidSurfaceMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Quad)
    this->Quad->Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkFluidSurfaceMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const raysuite::fluid::SurfaceSettings& s = *this->Surface;
  os << indent << "SurfaceThreshold: " << s.SurfaceThreshold << "\n";
  os << indent << "SamplingStep: " << s.SamplingStep << "\n";
  os << indent << "BisectionSteps: " << s.BisectionSteps << "\n";
  os << indent << "OffsetCulling: " << s.OffsetCulling << " (" << s.CullingOffset << ")\n";
  os << indent << "TraversalSegment: " << s.TraversalSegment << "\n";
  os << indent << "ScreenTileSize: " << s.ScreenTileSize << "\n";
  os << indent << "SceneBuilds: " << this->SceneBuilds << "\n";
  os << indent << "AmbientOcclusion: " << this->Shading->AmbientOcclusionSamples << " samples, "
     << this->AmbientOcclusionDistance << " h\n";
}
