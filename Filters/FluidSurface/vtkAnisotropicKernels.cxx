// SPDX-License-Identifier: BSD-3-Clause
#include "vtkAnisotropicKernels.h"

#include "Core/AnisotropicKernels.h"
#include "Core/HugePages.h"
#include "Core/OrderStatistics.h"
#include "RaySuiteStructKnob.h"
#include "vtkControllerRankReduction.h"
#include "vtkGhostedParticleKernels.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArrayRange.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkAnisotropicKernels);

vtkAnisotropicKernels::vtkAnisotropicKernels()
  : Kernel(std::make_unique<raysuite::fluid::KernelSettings>())
{
}

vtkAnisotropicKernels::~vtkAnisotropicKernels() = default;

// Each knob reads and writes its field of Kernel (Modified() when it
// changes, clamped as the XML's range).
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, ThickBoundaryRadius, double, 0.0, 10.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, ComponentRadius, double, 0.0, 10.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, SmoothingRadius, double, 0.0, 10.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, Lambda, double, 0.0, 1.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, LambdaFewNeighbors, double, 0.0, 1.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, ScalingSamples, int, 1, 1000000)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, ScalingBuckets, int, 1, 1000)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, ScalingDegree, int, 0, 8)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, AnisotropyRatio, double, 1.0, 100.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, MaxNormalizedVelocity, double, 1e-6, 1e6)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, MaxDeformation, double, 0.0, 10.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, IsolatedSize, double, 1e-3, 10.0)
RAYSUITE_STRUCT_KNOB(vtkAnisotropicKernels, Kernel, InnerSphereScale, double, 0.0, 10.0)

namespace
{
// Per-particle scratch (huge pages: see Core/HugePages.h).
using Doubles = raysuite::fluid::LargeVector<double>;

Doubles CopyOf(vtkDataArray* array)
{
  Doubles out;
  if (array)
  {
    const auto values = vtk::DataArrayValueRange(array);
    out.assign(values.begin(), values.end());
  }
  return out;
}

// The array as the core reads it: in place when it is a plain float or
// double array (no per-particle copy), else copied into `copy` as doubles.
raysuite::fluid::RealInput InPlace(vtkDataArray* array, Doubles& copy)
{
  if (auto* f = vtkAOSDataArrayTemplate<float>::FastDownCast(array))
  {
    return f->GetPointer(0);
  }
  if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(array))
  {
    return d->GetPointer(0);
  }
  if (!array)
  {
    return raysuite::fluid::RealInput();
  }
  copy = CopyOf(array);
  return copy.data();
}

// On one rank the core runs on the particles as they are. Over ranks no
// rank gathers the others' particles (the thesis, 3.5, starts from all of
// them on every node): vtkGhostedParticleKernels moves each particle to the
// rank of its box of space, lends each rank the ghosts its own results
// need and sends the results back, so each rank keeps the rows of its own
// particles, equal to one rank's.
raysuite::fluid::KernelSummary KernelsOfRanks(vtkMultiProcessController* controller,
  const std::vector<vtkIdType>& valid, raysuite::fluid::RealInput xyz, const Doubles& h,
  const raysuite::fluid::LargeVector<raysuite::fluid::BoundaryKind>& kinds,
  raysuite::fluid::RealInput velocity, const raysuite::fluid::KernelSettings& settings,
  const std::function<raysuite::fluid::KernelArrays(std::size_t)>& allocate,
  vtkGhostedParticleKernels::Traffic& traffic)
{
  const vtkControllerRankReduction reduction(controller);
  raysuite::fluid::KernelInput in;
  if (reduction.GetNumberOfRanks() == 1)
  {
    // Rows of skipped particles have h = NaN: the core skips them too.
    in.Count = h.size();
    in.XYZ = xyz;
    in.H = h.data();
    in.Velocity = velocity;
    in.Kinds = kinds.data();
    return raysuite::fluid::AnisotropicKernels::Compute(
      in, settings, allocate(h.size()), reduction);
  }
  // This rank's skipped particles stay out: their rows are cleared once
  // the arrays are made (on one rank the core clears them, their h is NaN).
  auto allocateAndClear = [&](std::size_t extra)
  {
    const raysuite::fluid::KernelArrays results = allocate(h.size() + extra);
    for (std::size_t i = 0, k = 0; i < h.size(); ++i)
    {
      if (k < valid.size() && std::size_t(valid[k]) == i)
      {
        ++k;
      }
      else
      {
        results.Clear(i);
      }
    }
    return results;
  };
  vtkGhostedParticleKernels::Particles mine;
  mine.Count = valid.size();
  static_assert(sizeof(vtkIdType) == sizeof(long long), "valid rows are 64-bit ids");
  mine.Valid = reinterpret_cast<const long long*>(valid.data());
  mine.XYZ = xyz;
  mine.H = h.data();
  mine.Kinds = kinds.data();
  mine.Velocity = velocity;
  mine.OutputRows = h.size();
  // Velocity where any rank has it: a rank without particles (and so
  // without a velocity array) has nothing to shape without it anyway.
  const bool anyVelocity = !reduction.AllTrue(!velocity);
  return vtkGhostedParticleKernels::Compute(
    controller, mine, anyVelocity, settings, allocateAndClear, traffic);
}

template <typename T, typename ArrayT, typename Vector>
vtkSmartPointer<ArrayT> MakeArray(const char* name, int components, const Vector& values)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(vtkIdType(values.size() / std::size_t(components)));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}
} // namespace

int vtkAnisotropicKernels::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0]);
  vtkPointSet* output = vtkPointSet::GetData(outputVector);
  const vtkControllerRankReduction ranks(this->Controller);
  const std::size_t n = std::size_t(input->GetNumberOfPoints());
  Doubles xyzCopy, velocityCopy;
  const raysuite::fluid::RealInput xyz =
    n ? InPlace(input->GetPoints()->GetData(), xyzCopy) : raysuite::fluid::RealInput();

  vtkDataArray* hArray = this->SmoothingLengthSource == FROM_ARRAY
    ? this->GetInputArrayToProcess(0, inputVector)
    : nullptr;
  vtkDataArray* kindArray = this->BoundaryKindSource == FROM_KIND_ARRAY
    ? this->GetInputArrayToProcess(1, inputVector)
    : nullptr;
  // Asked for only where one was chosen: an unchosen index is a VTK error.
  vtkInformationVector* chosen =
    this->GetInformation()->Get(vtkAlgorithm::INPUT_ARRAYS_TO_PROCESS());
  const bool velocityChosen = chosen && chosen->GetNumberOfInformationObjects() > 2 &&
    chosen->GetInformationObject(2)->Has(vtkDataObject::FIELD_NAME());
  vtkDataArray* velocityArray =
    this->UseVelocity && velocityChosen ? this->GetInputArrayToProcess(2, inputVector) : nullptr;
  std::string error;
  if (velocityArray && velocityArray->GetNumberOfComponents() != 3)
  {
    error =
      std::string("The velocity array '") + velocityArray->GetName() + "' must have 3 components.";
  }
  if (!ranks.AllTrue(error.empty()))
  {
    vtkErrorMacro(<< (error.empty() ? "Another rank rejected its part of the input." : error));
    return 0;
  }
  if (this->UseVelocity && !velocityArray)
  {
    vtkWarningMacro("Use Velocity is on, but no 3-component Velocity Array is selected: "
                    "isolated particles stay spheres.");
  }
  Doubles hIn = CopyOf(hArray);
  const raysuite::fluid::RealInput velocity = InPlace(velocityArray, velocityCopy);

  // Non-finite particles are skipped (and reported once), not fatal: a
  // simulation frame with a few broken particles still renders.
  std::vector<vtkIdType> valid;
  for (std::size_t i = 0; i < n; ++i)
  {
    bool ok = true;
    for (int a = 0; a < 3; ++a)
    {
      ok = ok && std::isfinite(xyz[3 * i + a]) && (!velocity || std::isfinite(velocity[3 * i + a]));
    }
    ok = ok && (hIn.empty() || (std::isfinite(hIn[i]) && hIn[i] > 0.0));
    if (ok)
    {
      valid.push_back(vtkIdType(i));
    }
  }
  const std::uint64_t skipped =
    raysuite::fluid::OrderStatistics::GlobalCount(n - valid.size(), ranks);
  if (raysuite::fluid::OrderStatistics::GlobalCount(valid.size(), ranks) == 0)
  {
    vtkErrorMacro(
      << (n ? "Every particle has a NaN or infinite position or velocity, or a smoothing "
              "length that is zero, negative or not finite: nothing to build kernels from."
            : "The input has no points: Anisotropic Kernels needs a particle point set."));
    return 0;
  }
  if (skipped > 0)
  {
    vtkWarningMacro(
      << "Skipped " << skipped << " particles with a NaN or infinite position or "
      << "velocity, or a smoothing length that is zero, negative or not finite; they are "
      << "kept with KernelRole 2.");
  }
  this->UpdateProgress(0.05);

  // h and kinds of the valid particles: from the arrays when both are given
  // (checked as Particle Neighborhoods checks them), else Particle
  // Neighborhoods on the valid particles estimates or classifies.
  Doubles h(n, std::numeric_limits<double>::quiet_NaN());
  raysuite::fluid::LargeVector<raysuite::fluid::BoundaryKind> kinds(
    n, raysuite::fluid::BoundaryKind::Isolated);
  raysuite::fluid::LargeVector<unsigned char> kindOut(
    n, static_cast<unsigned char>(raysuite::fluid::BoundaryKind::Isolated));
  raysuite::fluid::LargeVector<int> counts;
  vtkSmartPointer<vtkPointSet> hoods;
  if (hArray && kindArray)
  {
    const Doubles given = CopyOf(kindArray);
    for (const vtkIdType i : valid)
    {
      const double k = given[std::size_t(i)];
      if (!(k >= 0 && k < raysuite::fluid::BoundaryKindCount && k == std::floor(k)))
      {
        error = std::string("The boundary kind array '") + kindArray->GetName() + "' holds " +
          std::to_string(k) + " at point " + std::to_string(i) +
          ": kinds are 0 inner, 1 boundary, 2 isolated, 3 wall.";
        break;
      }
      h[std::size_t(i)] = hIn[std::size_t(i)];
      kinds[std::size_t(i)] = raysuite::fluid::BoundaryKind(int(k));
      kindOut[std::size_t(i)] = static_cast<unsigned char>(k);
    }
    if (!ranks.AllTrue(error.empty()))
    {
      vtkErrorMacro(<< (error.empty() ? "Another rank rejected its part of the input." : error));
      return 0;
    }
  }
  else
  {
    hoods = this->RunNeighborhoods(xyz, valid, hArray, kindArray);
    if (!ranks.AllTrue(hoods != nullptr))
    {
      vtkErrorMacro("Particle Neighborhoods failed on the valid particles (see its message).");
      return 0;
    }
    const Doubles hValid = CopyOf(hoods->GetPointData()->GetArray("SmoothingLength"));
    const Doubles kindValid = CopyOf(hoods->GetPointData()->GetArray("BoundaryKind"));
    const Doubles countValid = CopyOf(hoods->GetPointData()->GetArray("NeighborCount"));
    // Only its field data is read past here: its copy of the particles goes.
    hoods->GetPointData()->Initialize();
    hoods->SetPoints(nullptr);
    counts.assign(n, 0);
    for (std::size_t k = 0; k < valid.size(); ++k)
    {
      const std::size_t i = std::size_t(valid[k]);
      h[i] = hValid[k];
      kinds[i] = raysuite::fluid::BoundaryKind(int(kindValid[k]));
      kindOut[i] = static_cast<unsigned char>(kindValid[k]);
      counts[i] = int(countValid[k]);
    }
  }
  Doubles().swap(hIn); // in h now
  this->UpdateProgress(0.3);

  raysuite::fluid::KernelSettings s = *this->Kernel;
  s.FewNeighbors =
    std::uint32_t(this->GetIsolatedNeighborThreshold()); // Particle Neighborhoods' knob
  // The core writes straight into the output's arrays.
  output->ShallowCopy(input);
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(MakeArray<double, vtkDoubleArray>("SmoothingLength", 1, h));
  if (!counts.empty())
  {
    pd->AddArray(MakeArray<int, vtkIntArray>("NeighborCount", 1, counts));
  }
  pd->AddArray(MakeArray<unsigned char, vtkUnsignedCharArray>("BoundaryKind", 1, kindOut));
  // The result arrays, made with `rows` rows: n, or n plus the rows of
  // particles other ranks lend this one to shape (trimmed again below).
  std::vector<vtkDataArray*> made;
  const bool single = n > 0 && input->GetPoints()->GetDataType() == VTK_FLOAT;
  auto allocate = [pd, &made, single](std::size_t rows)
  {
    auto add = [pd, &made, rows](auto array, const char* name, int components)
    {
      array->SetName(name);
      array->SetNumberOfComponents(components);
      array->SetNumberOfTuples(vtkIdType(rows));
      pd->AddArray(array);
      made.push_back(array);
      raysuite::fluid::AdviseHugePages(array->GetVoidPointer(0),
        std::size_t(array->GetDataSize()) * std::size_t(array->GetDataTypeSize()));
      return array->GetPointer(0);
    };
    raysuite::fluid::KernelArrays results;
    static_assert(sizeof(raysuite::fluid::KernelRole) == sizeof(unsigned char), "roles are bytes");
    results.Role = reinterpret_cast<raysuite::fluid::KernelRole*>(
      add(vtkSmartPointer<vtkUnsignedCharArray>::New(), "KernelRole", 1));
    results.Component = add(vtkSmartPointer<vtkIntArray>::New(), "ComponentId", 1);
    // The kernel arrays in the points' precision: particles in float get
    // float kernels (half the memory of the largest part of the output), in
    // double (say, far from the origin) double ones.
    auto real = [&add, single](const char* name, int components) -> raysuite::fluid::RealOutput
    {
      if (single)
      {
        return add(vtkSmartPointer<vtkFloatArray>::New(), name, components);
      }
      return add(vtkSmartPointer<vtkDoubleArray>::New(), name, components);
    };
    results.Smoothed = real("SmoothedPosition", 3);
    results.G = real("KernelMatrix", 9);
    results.Coefficient = real("KernelCoefficient", 1);
    results.Density = real("Density", 1);
    results.Extent = real("KernelExtent", 3);
    results.InnerRadius = real("InnerSphereRadius", 1);
    results.Stretch = real("PrincipalStretch", 3);
    results.Rotation = real("PrincipalRotation", 4);
    results.PreprocessedBy = add(vtkSmartPointer<vtkIntArray>::New(), "PreprocessedByRank", 1);
    return results;
  };
  vtkGhostedParticleKernels::Traffic traffic;
  raysuite::fluid::KernelSummary k =
    KernelsOfRanks(this->Controller, valid, xyz, h, kinds, velocity, s, allocate, traffic);
  for (vtkDataArray* a : made)
  {
    if (a->GetNumberOfTuples() > vtkIdType(n))
    {
      a->SetNumberOfTuples(vtkIdType(n));
      a->Squeeze();
    }
  }
  k.Skipped = std::size_t(skipped);
  this->UpdateProgress(0.95);

  vtkFieldData* fd = output->GetFieldData();
  auto field = [fd](const char* name, const std::vector<double>& values)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    for (const double v : values)
    {
      a->InsertNextValue(v);
    }
    fd->AddArray(a);
  };
  field("KernelScalingCoefficients", k.Scaling.GetCoefficients());
  field("KernelScalingFallback", { k.Scaling.UsedFallback() ? 1.0 : 0.0 });
  field("KernelCounts",
    { double(k.Inner), double(k.Kernels), double(k.IsolatedKernels), double(k.Skipped),
      double(k.Components) });
  field("MaxSemiAxis", { k.MaxSemiAxis });
  // This rank's share over ranks: particles it worked on as its own, ghosts
  // it was lent, bytes it sent and received, the ghost width and the number
  // of ghost exchanges (all 0 on one rank).
  field("RankTraffic",
    { double(traffic.Own), double(traffic.Ghosts), double(traffic.BytesMoved), traffic.GhostWidth,
      double(traffic.Rounds) });
  // Where this rank's preprocessing time went, one named component per step.
  vtkNew<vtkDoubleArray> seconds;
  seconds->SetName("PreprocessingSeconds");
  seconds->SetNumberOfComponents(int(k.StepSeconds.size()));
  seconds->SetNumberOfTuples(1);
  for (std::size_t c = 0; c < k.StepSeconds.size(); ++c)
  {
    seconds->SetComponentName(vtkIdType(c), k.StepSeconds[c].first.c_str());
    seconds->SetComponent(0, int(c), k.StepSeconds[c].second);
  }
  fd->AddArray(seconds);
  for (const char* name : { "EstimatedSmoothingLength", "ReferenceNeighborCount" })
  {
    if (vtkDataArray* a = hoods ? hoods->GetFieldData()->GetArray(name) : nullptr)
    {
      fd->AddArray(a);
    }
  }
  this->UpdateProgress(1.0);
  return 1;
}

vtkSmartPointer<vtkPointSet> vtkAnisotropicKernels::RunNeighborhoods(
  const raysuite::fluid::RealInput& xyz, const std::vector<vtkIdType>& valid, vtkDataArray* hArray,
  vtkDataArray* kindArray)
{
  vtkNew<vtkPolyData> subset;
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(vtkIdType(valid.size()));
  double* c = coordinates->GetPointer(0);
  for (std::size_t k = 0; k < valid.size(); ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      c[3 * k + a] = xyz[3 * std::size_t(valid[k]) + a];
    }
  }
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  subset->SetPoints(points);
  for (vtkDataArray* given : { hArray, kindArray })
  {
    if (given)
    {
      const Doubles all = CopyOf(given);
      vtkNew<vtkDoubleArray> part;
      part->SetName(given->GetName());
      part->SetNumberOfTuples(vtkIdType(valid.size()));
      for (std::size_t k = 0; k < valid.size(); ++k)
      {
        part->SetValue(vtkIdType(k), all[std::size_t(valid[k])]);
      }
      subset->GetPointData()->AddArray(part);
    }
  }
  vtkNew<vtkParticleNeighborhoods> neighborhoods;
  neighborhoods->SetController(this->Controller);
  neighborhoods->SetSmoothingLengthSource(this->SmoothingLengthSource);
  neighborhoods->SetBoundaryKindSource(this->BoundaryKindSource);
  neighborhoods->SetSmoothingLength(this->SmoothingLength);
  neighborhoods->SetSpacingFactor(this->GetSpacingFactor());
  neighborhoods->SetIsolatedNeighborThreshold(this->GetIsolatedNeighborThreshold());
  neighborhoods->SetBoundaryNeighborRatio(this->GetBoundaryNeighborRatio());
  if (hArray)
  {
    neighborhoods->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, hArray->GetName());
  }
  if (kindArray)
  {
    neighborhoods->SetInputArrayToProcess(
      1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, kindArray->GetName());
  }
  neighborhoods->SetInputData(subset);
  neighborhoods->Update();
  vtkPointSet* result = neighborhoods->GetOutput();
  if (result->GetNumberOfPoints() != vtkIdType(valid.size()) ||
    !result->GetPointData()->GetArray("SmoothingLength"))
  {
    return nullptr;
  }
  return result;
}

void vtkAnisotropicKernels::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const raysuite::fluid::KernelSettings& k = *this->Kernel;
  os << indent << "UseVelocity: " << this->UseVelocity << "\n";
  os << indent << "ThickBoundaryRadius: " << k.ThickBoundaryRadius << "\n";
  os << indent << "ComponentRadius: " << k.ComponentRadius << "\n";
  os << indent << "SmoothingRadius: " << k.SmoothingRadius << "\n";
  os << indent << "Lambda: " << k.Lambda << " (few neighbours " << k.LambdaFewNeighbors << ")\n";
  os << indent << "Scaling: " << k.ScalingSamples << " samples, " << k.ScalingBuckets
     << " buckets, degree " << k.ScalingDegree << "\n";
  os << indent << "AnisotropyRatio: " << k.AnisotropyRatio << "\n";
  os << indent << "Isolated: v_max " << k.MaxNormalizedVelocity << ", d " << k.MaxDeformation
     << ", k_n " << k.IsolatedSize << "\n";
  os << indent << "InnerSphereScale: " << k.InnerSphereScale << "\n";
}
