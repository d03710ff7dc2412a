// SPDX-License-Identifier: BSD-3-Clause
#include "vtkLayeredDepthImageExplorer.h"

#include "FragmentRemapping.h"
#include "LayeredDepthCompositor.h"
#include "vtkLayeredDepthImageData.h"

#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkTable.h"

#include <algorithm>
#include <chrono>
#include <unordered_set>

vtkStandardNewMacro(vtkLayeredDepthImageExplorer);

namespace ldi = raysuite::ldi;
using namespace raysuite::ctdi;

struct vtkLayeredDepthImageExplorer::Internals
{
  LayeredDepthCompositor Compositor;
  std::vector<BranchColor> BranchColors;
};

vtkLayeredDepthImageExplorer::vtkLayeredDepthImageExplorer()
  : Internal(new Internals)
{
  this->SetNumberOfOutputPorts(2);
}

vtkLayeredDepthImageExplorer::~vtkLayeredDepthImageExplorer() = default;

void vtkLayeredDepthImageExplorer::AddBranchId(vtkIdType id)
{
  this->BranchIds.push_back(id);
  this->Modified();
}

void vtkLayeredDepthImageExplorer::RemoveAllBranchIds()
{
  if (!this->BranchIds.empty())
  {
    this->BranchIds.clear();
    this->Modified();
  }
}

void vtkLayeredDepthImageExplorer::AddBranchColor(double id, double r, double g, double b)
{
  BranchColor c;
  c.Id = std::int64_t(id);
  c.Color[0] = float(r), c.Color[1] = float(g), c.Color[2] = float(b);
  this->Internal->BranchColors.push_back(c);
  this->Modified();
}

void vtkLayeredDepthImageExplorer::RemoveAllBranchColors()
{
  if (!this->Internal->BranchColors.empty())
  {
    this->Internal->BranchColors.clear();
    this->Modified();
  }
}

int vtkLayeredDepthImageExplorer::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkImageData" : "vtkTable");
  return 1;
}

int vtkLayeredDepthImageExplorer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkTable* picked = vtkTable::GetData(outputVector, 1);
  ldi::View view;
  std::vector<ldi::Branch> branches;
  const std::string problem = vtkLayeredDepthImageData::Load(input, view, branches);
  if (!problem.empty())
  {
    vtkErrorMacro("LDI Explorer: the input is not a layered depth image: " << problem << ".");
    return 0;
  }
  const std::size_t nb = branches.size();

  // Selection.
  std::vector<std::uint8_t> selected(nb, 0);
  switch (this->SelectionMode)
  {
    case ALL:
      std::fill(selected.begin(), selected.end(), 1);
      break;
    case IDS:
    {
      const std::unordered_set<vtkIdType> ids(this->BranchIds.begin(), this->BranchIds.end());
      for (std::size_t b = 0; b < nb; ++b)
        selected[b] = ids.count(vtkIdType(branches[b].Id)) ? 1 : 0;
      break;
    }
    case VALUE_RANGE:
      for (std::size_t b = 0; b < nb; ++b)
      {
        const double lo = std::min(branches[b].SaddleValue, branches[b].ExtremumValue);
        const double hi = std::max(branches[b].SaddleValue, branches[b].ExtremumValue);
        selected[b] = hi >= this->ValueRange[0] && lo <= this->ValueRange[1];
      }
      break;
    default:
    {
      SimplificationOptions options;
      options.MaximumBranches = std::size_t(this->SelectionCount);
      options.SortBy = this->SelectionMode == LARGEST ? SimplificationOptions::Measure::Volume
                                                      : SimplificationOptions::Measure::Persistence;
      try
      {
        selected =
          BranchSimplification::Compute(FragmentRemapping::Summaries(branches), options, 0, 1).Kept;
      }
      catch (const std::exception& e)
      {
        vtkErrorMacro("LDI Explorer: " << e.what());
        return 0;
      }
    }
  }

  if (this->Action == SIMPLIFY)
  {
    // Kept: the selected branches and all their ancestors, so a region
    // picked deep in the tree stays reachable; every other branch merges
    // into its nearest kept ancestor (depth-first order: parents first).
    BranchSimplification s;
    s.Kept.assign(nb, 0);
    s.Representative.resize(nb);
    for (std::size_t b = 0; b < nb; ++b)
      for (std::int64_t a = std::int64_t(b); selected[b] && a >= 0 && !s.Kept[std::size_t(a)];
           a = branches[std::size_t(a)].Parent)
        s.Kept[std::size_t(a)] = 1;
    for (std::size_t b = 0; b < nb; ++b)
    {
      const std::int64_t p = branches[b].Parent;
      if (p < 0)
        s.Kept[b] = 1;
      s.Representative[b] = s.Kept[b] ? std::uint32_t(b) : s.Representative[std::size_t(p)];
    }
    std::vector<std::uint32_t> map;
    branches = FragmentRemapping::Simplify(branches, s, map);
    view = FragmentRemapping::Remap(view, map);
    selected.assign(branches.size(), 1);
  }

  auto looks = LayeredDepthCompositor::ColorByValue(branches,
    this->ColorMap == 1 ? BranchColorMap::CoolToWarm : BranchColorMap::HSV, float(this->Opacity));
  LayeredDepthCompositor::OverrideColors(branches, this->Internal->BranchColors, looks);
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    if (this->Action == HIGHLIGHT)
    {
      if (selected[b])
        for (int k = 0; k < 3; ++k)
          looks[b].Color[k] = float(this->HighlightColor[k]);
    }
    else if (!selected[b])
      looks[b].Opacity = 0;
    if (branches[b].Parent < 0 && !this->ShowRootBranch)
      looks[b].Opacity = 0;
  }
  ShadingOptions shading;
  shading.Ambient = float(this->Ambient);
  shading.Diffuse = float(this->Diffuse);
  shading.Specular = float(this->Specular);
  shading.SpecularPower = float(this->SpecularPower);
  shading.ViewDependentTransparency = this->ViewDependentTransparency;
  shading.Background = { float(this->Background[0]), float(this->Background[1]),
    float(this->Background[2]), 1.f };
  std::vector<std::uint8_t> rgba;
  const auto start = std::chrono::steady_clock::now();
  this->Internal->Compositor.Composite(view, looks, shading, rgba);
  this->CompositeSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  vtkLayeredDepthImageData::Store(view, branches, rgba, output);

  // Fragments along the picked pixel's ray.
  auto depth = vtkSmartPointer<vtkFloatArray>::New();
  depth->SetName("Depth");
  auto id = vtkSmartPointer<vtkIdTypeArray>::New();
  id->SetName("BranchId");
  auto persistence = vtkSmartPointer<vtkDoubleArray>::New();
  persistence->SetName("Persistence");
  auto low = vtkSmartPointer<vtkDoubleArray>::New();
  low->SetName("ValueLow");
  auto high = vtkSmartPointer<vtkDoubleArray>::New();
  high->SetName("ValueHigh");
  auto volume = vtkSmartPointer<vtkIdTypeArray>::New();
  volume->SetName("Volume");
  const int x = this->PickPixel[0], y = this->PickPixel[1];
  if (x >= 0 && y >= 0 && x < view.Cam.Width && y < view.Cam.Height)
  {
    const auto offsets = ldi::ComputeOffsets(view.Counts);
    const std::size_t p = std::size_t(y) * std::size_t(view.Cam.Width) + std::size_t(x);
    for (std::uint64_t f = offsets[p]; f < offsets[p + 1]; ++f)
    {
      const ldi::Branch& b = branches[view.BranchIds[f]];
      depth->InsertNextValue(view.Depth[f]);
      id->InsertNextValue(vtkIdType(b.Id));
      persistence->InsertNextValue(b.Persistence);
      low->InsertNextValue(std::min(b.SaddleValue, b.ExtremumValue));
      high->InsertNextValue(std::max(b.SaddleValue, b.ExtremumValue));
      volume->InsertNextValue(vtkIdType(b.Volume));
    }
  }
  for (vtkAbstractArray* a :
    std::initializer_list<vtkAbstractArray*>{ depth, id, persistence, low, high, volume })
    picked->AddColumn(a);
  return 1;
}

void vtkLayeredDepthImageExplorer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SelectionMode: " << this->SelectionMode << "\n"
     << indent << "Action: " << this->Action << "\n"
     << indent << "Opacity: " << this->Opacity << "\n";
}
