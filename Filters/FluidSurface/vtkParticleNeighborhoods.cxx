// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParticleNeighborhoods.h"

#include "Core/HashGrid.h"
#include "Core/OrderStatistics.h"
#include "Core/ParticleNeighborhoods.h"
#include "RaySuiteStructKnob.h"
#include "vtkControllerRankReduction.h"
#include "vtkParticleGhostExchange.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkParticleNeighborhoods);
vtkCxxSetObjectMacro(vtkParticleNeighborhoods, Controller, vtkMultiProcessController);

namespace
{
// Copies any numeric array into doubles without a virtual call per value.
struct CopyToDouble
{
  std::vector<double>* Out;
  template <typename ArrayT>
  void operator()(ArrayT* array)
  {
    const auto values = vtk::DataArrayValueRange(array);
    this->Out->assign(values.begin(), values.end());
  }
};

void ToDoubles(vtkDataArray* array, std::vector<double>& out)
{
  CopyToDouble worker{ &out };
  if (!vtkArrayDispatch::Dispatch::Execute(array, worker))
  {
    worker(array); // unusual array types go through the generic API
  }
}

std::string PointText(const double* p)
{
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}
} // namespace

vtkParticleNeighborhoods::vtkParticleNeighborhoods()
  : Neighborhood(std::make_unique<raysuite::fluid::NeighborhoodSettings>())
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

// Each knob reads and writes its field of Neighborhood (Modified() when it
// changes, clamped as the XML's range).
RAYSUITE_STRUCT_KNOB(vtkParticleNeighborhoods, Neighborhood, SpacingFactor, double, 1e-3, 10.0)
RAYSUITE_STRUCT_KNOB(
  vtkParticleNeighborhoods, Neighborhood, IsolatedNeighborThreshold, int, 0, 100000)
RAYSUITE_STRUCT_KNOB(
  vtkParticleNeighborhoods, Neighborhood, BoundaryNeighborRatio, double, 0.0, 1.0)

vtkParticleNeighborhoods::~vtkParticleNeighborhoods()
{
  this->SetController(nullptr);
}

int vtkParticleNeighborhoods::FillInputPortInformation(int, vtkInformation* info)
{
  // Any data set is accepted here so that a non-point-set gets a message
  // that says what to do, not the pipeline's generic type error.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkParticleNeighborhoods::RequestDataObject(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0]);
  if (input && !vtkPointSet::SafeDownCast(input))
  {
    vtkErrorMacro(<< "Particle Neighborhoods needs particles as a point set (polydata, "
                     "unstructured grid, ...), but the input is a "
                  << input->GetClassName()
                  << ". Convert it first, e.g. with Cell Centers or Extract Surface.");
    return 0;
  }
  return this->Superclass::RequestDataObject(request, inputVector, outputVector);
}

int vtkParticleNeighborhoods::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using raysuite::fluid::HashGrid;
  using raysuite::fluid::ParticleNeighborhoods;

  vtkPointSet* input = vtkPointSet::GetData(inputVector[0]);
  vtkPointSet* output = vtkPointSet::GetData(outputVector);
  const vtkControllerRankReduction ranks(this->Controller);
  const std::size_t owned = input ? std::size_t(input->GetNumberOfPoints()) : 0;

  // Every check is collective: when one rank rejects its data all ranks
  // fail the request, so no rank hands on a partial result.
  std::string error;
  std::vector<double> xyz;
  std::vector<double> h;
  std::vector<double> kindValues;
  vtkDataArray* hArray = nullptr;
  vtkDataArray* kindArray = nullptr;
  if (!input)
  {
    error = "Particle Neighborhoods needs a point set (polydata, unstructured grid, ...) as input.";
  }
  else if (raysuite::fluid::OrderStatistics::GlobalCount(owned, ranks) == 0)
  {
    error = "The input has no points: Particle Neighborhoods needs a particle point set.";
  }
  else
  {
    if (owned > 0)
    {
      ToDoubles(input->GetPoints()->GetData(), xyz);
    }
    const std::size_t bad = ParticleNeighborhoods::FindNonFiniteCoordinate(xyz.data(), owned);
    if (this->SmoothingLengthSource == FROM_ARRAY)
    {
      hArray = this->GetInputArrayToProcess(0, inputVector);
    }
    if (this->BoundaryKindSource == FROM_KIND_ARRAY)
    {
      kindArray = this->GetInputArrayToProcess(1, inputVector);
    }
    if (this->SmoothingLengthSource == FROM_ARRAY && !hArray)
    {
      error = "Smoothing Length Source is 'Array', but no point array is selected as "
              "Smoothing Length Array (or the input lacks it).";
    }
    else if (this->BoundaryKindSource == FROM_KIND_ARRAY && !kindArray)
    {
      error = "Boundary Kind Source is 'Array', but no point array is selected as "
              "Boundary Kind Array (or the input lacks it).";
    }
    else if (this->SmoothingLengthSource == CONSTANT && !(this->SmoothingLength > 0.0))
    {
      error = "Smoothing Length Source is 'Constant': set Smoothing Length to a positive value.";
    }
    else if (bad != ParticleNeighborhoods::NoInvalid)
    {
      error = "Point " + std::to_string(bad) + " has a NaN or infinite coordinate " +
        PointText(&xyz[3 * bad]) + ": remove such particles before Particle Neighborhoods.";
    }
    else if (hArray && hArray->GetNumberOfComponents() != 1)
    {
      error = std::string("The smoothing length array '") + hArray->GetName() +
        "' must have one component.";
    }
    else if (kindArray && kindArray->GetNumberOfComponents() != 1)
    {
      error = std::string("The boundary kind array '") + kindArray->GetName() +
        "' must have one component.";
    }
    if (error.empty() && hArray)
    {
      ToDoubles(hArray, h);
      const std::size_t i = ParticleNeighborhoods::FindInvalidSmoothingLength(h.data(), owned);
      if (i != ParticleNeighborhoods::NoInvalid)
      {
        error = std::string("The smoothing length array '") + hArray->GetName() + "' holds " +
          std::to_string(h[i]) + " at point " + std::to_string(i) +
          ": every h must be finite and positive.";
      }
    }
    if (error.empty() && kindArray)
    {
      ToDoubles(kindArray, kindValues);
      for (std::size_t i = 0; i < owned && error.empty(); ++i)
      {
        const double k = kindValues[i];
        if (!(k >= 0 && k < raysuite::fluid::BoundaryKindCount && k == std::floor(k)))
        {
          error = std::string("The boundary kind array '") + kindArray->GetName() + "' holds " +
            std::to_string(k) + " at point " + std::to_string(i) +
            ": kinds are 0 inner, 1 boundary, 2 isolated, 3 wall.";
        }
      }
    }
  }
  if (!ranks.AllTrue(error.empty()))
  {
    vtkErrorMacro(<< (error.empty() ? std::string("Another rank rejected its part of the input.")
                                    : error));
    return 0;
  }

  const raysuite::fluid::NeighborhoodSettings settings = *this->Neighborhood;
  const bool distributed = ranks.GetNumberOfRanks() > 1;
  const vtkParticleGhostExchange ghosts(this->Controller);
  std::vector<double> withGhosts;
  HashGrid<double> grid;
  this->UpdateProgress(0.05);

  double estimated = std::numeric_limits<double>::quiet_NaN();
  const bool estimate = this->SmoothingLengthSource == ESTIMATE;
  if (this->SmoothingLengthSource == CONSTANT)
  {
    h.assign(owned, this->SmoothingLength);
  }
  if (estimate)
  {
    // A coarse grid and a sample give the spacing, which sizes the real grid
    // and, across ranks, the ghost layer the exact nearest distances need.
    const double coarse = ranks.Max(ParticleNeighborhoods::CoarseCellSize(xyz.data(), owned));
    grid.Build(xyz.data(), owned, coarse);
    double spacing = ranks.Max(
      ParticleNeighborhoods::SampledSpacing(grid, owned, std::max<std::size_t>(owned / 2000, 1)));
    if (!(spacing > 0.0))
    {
      spacing = coarse;
    }
    this->UpdateProgress(0.15);
    double trusted = distributed ? 4.0 * spacing : std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < 32; ++attempt)
    {
      withGhosts = xyz;
      ghosts.Exchange(withGhosts, owned, trusted);
      grid.Build(withGhosts.data(), withGhosts.size() / 3, spacing / settings.SpacingFactor);
      estimated =
        ParticleNeighborhoods::EstimateSmoothingLength(grid, owned, trusted, settings, ranks);
      if (!std::isinf(estimated) || !distributed)
      {
        break;
      }
      trusted *= 4.0; // more than half the particles are far apart: widen
    }
    if (!(estimated > 0.0) || !std::isfinite(estimated))
    {
      vtkErrorMacro(<< "Cannot estimate the smoothing length: the median distance between "
                       "neighbouring particles is "
                    << estimated * settings.SpacingFactor
                    << " (a single particle, or particles that coincide). Select a smoothing "
                       "length array instead.");
      return 0;
    }
    h.assign(owned, estimated);
  }
  this->UpdateProgress(0.5);

  // Neighbours within h_i: ghosts out to the largest h of any rank.
  auto countNeighbors = [&]()
  {
    double localMax = 0.0;
    for (const double v : h)
    {
      localMax = std::max(localMax, v);
    }
    const double hMax = ranks.Max(localMax);
    const double hMean =
      owned > 0 ? std::accumulate(h.begin(), h.end(), 0.0) / double(owned) : hMax;
    withGhosts = xyz;
    ghosts.Exchange(withGhosts, owned, hMax);
    grid.Build(withGhosts.data(), withGhosts.size() / 3, hMean);
    return ParticleNeighborhoods::CountNeighbors(grid, owned, h.data());
  };
  std::vector<std::uint32_t> counts = countNeighbors();
  if (estimate)
  {
    estimated = ParticleNeighborhoods::SmoothingLengthFromDensity(
      estimated, ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, ranks), settings);
    h.assign(owned, estimated);
    this->UpdateProgress(0.7);
    counts = countNeighbors();
  }
  this->UpdateProgress(0.9);

  double reference = std::numeric_limits<double>::quiet_NaN();
  std::vector<raysuite::fluid::BoundaryKind> kinds;
  if (kindArray)
  {
    kinds.resize(owned);
    std::transform(kindValues.begin(), kindValues.end(), kinds.begin(),
      [](double k) { return raysuite::fluid::BoundaryKind(int(k)); });
  }
  else
  {
    reference = ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, ranks);
    kinds = ParticleNeighborhoods::Classify(counts, reference, settings);
  }

  output->ShallowCopy(input);
  vtkNew<vtkDoubleArray> hOut;
  hOut->SetName("SmoothingLength");
  hOut->SetNumberOfValues(vtkIdType(owned));
  std::copy(h.begin(), h.end(), hOut->GetPointer(0));
  vtkNew<vtkIntArray> countOut;
  countOut->SetName("NeighborCount");
  countOut->SetNumberOfValues(vtkIdType(owned));
  std::copy(counts.begin(), counts.end(), countOut->GetPointer(0));
  vtkNew<vtkUnsignedCharArray> kindOut;
  kindOut->SetName("BoundaryKind");
  kindOut->SetNumberOfValues(vtkIdType(owned));
  std::transform(kinds.begin(), kinds.end(), kindOut->GetPointer(0),
    [](raysuite::fluid::BoundaryKind k) { return static_cast<unsigned char>(k); });
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(hOut);
  pd->AddArray(countOut);
  pd->AddArray(kindOut);

  auto addFieldValue = [output](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    output->GetFieldData()->AddArray(a);
  };
  addFieldValue("EstimatedSmoothingLength", estimated);
  addFieldValue("ReferenceNeighborCount", reference);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkParticleNeighborhoods::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SpacingFactor: " << this->GetSpacingFactor() << "\n";
  os << indent << "SmoothingLengthSource: " << this->SmoothingLengthSource << "\n";
  os << indent << "BoundaryKindSource: " << this->BoundaryKindSource << "\n";
  os << indent << "SmoothingLength: " << this->SmoothingLength << "\n";
  os << indent << "IsolatedNeighborThreshold: " << this->GetIsolatedNeighborThreshold() << "\n";
  os << indent << "BoundaryNeighborRatio: " << this->GetBoundaryNeighborRatio() << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
