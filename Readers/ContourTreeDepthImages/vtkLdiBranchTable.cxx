// SPDX-License-Identifier: BSD-3-Clause
#include "vtkLdiBranchTable.h"

#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkLayeredDepthImageData.h"
#include "vtkObjectFactory.h"

#include "LayeredDepthCompositor.h"

#include <algorithm>
#include <array>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkLdiBranchTable);

struct vtkLdiBranchTable::Internals
{
  std::vector<raysuite::ldi::Branch> Branches;
  std::vector<std::array<double, 3>> Colors;
  std::unordered_map<vtkIdType, vtkIdType> RowOfId;
  std::vector<char> Selected;
  std::vector<raysuite::ctdi::BranchColor> Chosen;
  std::string Error;

  bool Valid(vtkIdType row) const { return row >= 0 && std::size_t(row) < this->Branches.size(); }
  const raysuite::ldi::Branch& At(vtkIdType row) const { return this->Branches[std::size_t(row)]; }
};

vtkLdiBranchTable::vtkLdiBranchTable()
  : Internal(new Internals)
{
}

vtkLdiBranchTable::~vtkLdiBranchTable() = default;

void vtkLdiBranchTable::SetBranchColors(const double* idRgb, int count)
{
  auto& chosen = this->Internal->Chosen;
  chosen.assign(std::size_t(std::max(0, count)), raysuite::ctdi::BranchColor{});
  for (std::size_t i = 0; i < chosen.size(); ++i)
  {
    chosen[i].Id = std::int64_t(idRgb[4 * i]);
    for (int k = 0; k < 3; ++k)
      chosen[i].Color[k] = float(idRgb[4 * i + 1 + std::size_t(k)]);
  }
  this->Modified();
}

void vtkLdiBranchTable::SetColorMap(int map)
{
  map = map == 1 ? 1 : 0;
  if (map != this->ColorMap)
  {
    this->ColorMap = map;
    this->Modified();
  }
}

bool vtkLdiBranchTable::Load(vtkDataObject* data)
{
  auto& in = *this->Internal;
  this->Clear();
  auto* image = vtkImageData::SafeDownCast(data);
  if (!image)
  {
    in.Error =
      data ? std::string("not a layered depth image: a ") + data->GetClassName() : "no data";
    this->Modified();
    return false;
  }
  raysuite::ldi::View view;
  std::vector<raysuite::ldi::Branch> branches;
  in.Error = vtkLayeredDepthImageData::Load(image, view, branches);
  if (!in.Error.empty())
  {
    this->Modified();
    return false;
  }
  auto looks = raysuite::ctdi::LayeredDepthCompositor::ColorByValue(branches,
    this->ColorMap == 1 ? raysuite::ctdi::BranchColorMap::CoolToWarm
                        : raysuite::ctdi::BranchColorMap::HSV,
    1.f);
  raysuite::ctdi::LayeredDepthCompositor::OverrideColors(branches, in.Chosen, looks);
  in.Branches = std::move(branches);
  in.Colors.resize(in.Branches.size());
  in.Selected.assign(in.Branches.size(), 0);
  for (std::size_t r = 0; r < in.Branches.size(); ++r)
  {
    for (int k = 0; k < 3; ++k)
      in.Colors[r][std::size_t(k)] = double(looks[r].Color[k]);
    in.RowOfId[vtkIdType(in.Branches[r].Id)] = vtkIdType(r);
  }
  this->Modified();
  return true;
}

const char* vtkLdiBranchTable::GetError() const
{
  return this->Internal->Error.c_str();
}

void vtkLdiBranchTable::Clear()
{
  auto& in = *this->Internal;
  in.Branches.clear();
  in.Colors.clear();
  in.RowOfId.clear();
  in.Selected.clear();
  in.Error.clear();
  this->Modified();
}

vtkIdType vtkLdiBranchTable::GetNumberOfRows() const
{
  return vtkIdType(this->Internal->Branches.size());
}

vtkIdType vtkLdiBranchTable::GetId(vtkIdType row) const
{
  return this->Internal->Valid(row) ? vtkIdType(this->Internal->At(row).Id) : -1;
}

vtkIdType vtkLdiBranchTable::GetParentRow(vtkIdType row) const
{
  return this->Internal->Valid(row) ? vtkIdType(this->Internal->At(row).Parent) : -1;
}

int vtkLdiBranchTable::GetDepth(vtkIdType row) const
{
  return this->Internal->Valid(row) ? int(this->Internal->At(row).Depth) : -1;
}

void vtkLdiBranchTable::GetColor(vtkIdType row, double rgb[3]) const
{
  for (int k = 0; k < 3; ++k)
    rgb[k] =
      this->Internal->Valid(row) ? this->Internal->Colors[std::size_t(row)][std::size_t(k)] : 0.0;
}

double vtkLdiBranchTable::GetPersistence(vtkIdType row) const
{
  return this->Internal->Valid(row) ? this->Internal->At(row).Persistence : 0.0;
}

double vtkLdiBranchTable::GetMinimumValue(vtkIdType row) const
{
  if (!this->Internal->Valid(row))
    return 0.0;
  const auto& b = this->Internal->At(row);
  return std::min(b.SaddleValue, b.ExtremumValue);
}

double vtkLdiBranchTable::GetMaximumValue(vtkIdType row) const
{
  if (!this->Internal->Valid(row))
    return 0.0;
  const auto& b = this->Internal->At(row);
  return std::max(b.SaddleValue, b.ExtremumValue);
}

vtkIdType vtkLdiBranchTable::GetVolume(vtkIdType row) const
{
  return this->Internal->Valid(row) ? vtkIdType(this->Internal->At(row).Volume) : 0;
}

vtkIdType vtkLdiBranchTable::FindRow(vtkIdType id) const
{
  const auto it = this->Internal->RowOfId.find(id);
  return it == this->Internal->RowOfId.end() ? -1 : it->second;
}

void vtkLdiBranchTable::ClearSelection()
{
  std::fill(this->Internal->Selected.begin(), this->Internal->Selected.end(), 0);
  this->Modified();
}

void vtkLdiBranchTable::SetRowSelected(vtkIdType row, bool selected)
{
  if (this->Internal->Valid(row) && bool(this->Internal->Selected[std::size_t(row)]) != selected)
  {
    this->Internal->Selected[std::size_t(row)] = selected ? 1 : 0;
    this->Modified();
  }
}

bool vtkLdiBranchTable::IsRowSelected(vtkIdType row) const
{
  return this->Internal->Valid(row) && this->Internal->Selected[std::size_t(row)];
}

vtkIdType vtkLdiBranchTable::SelectIds(vtkIdList* ids)
{
  vtkIdType count = 0;
  for (vtkIdType i = 0; ids && i < ids->GetNumberOfIds(); ++i)
  {
    const vtkIdType row = this->FindRow(ids->GetId(i));
    if (row >= 0 && !this->IsRowSelected(row))
    {
      this->SetRowSelected(row, true);
      ++count;
    }
  }
  return count;
}

vtkIdType vtkLdiBranchTable::GetNumberOfSelectedRows() const
{
  return vtkIdType(std::count(this->Internal->Selected.begin(), this->Internal->Selected.end(), 1));
}

void vtkLdiBranchTable::GetSelectedIds(vtkIdList* ids) const
{
  ids->Reset();
  for (vtkIdType row = 0; row < this->GetNumberOfRows(); ++row)
    if (this->IsRowSelected(row))
      ids->InsertNextId(this->GetId(row));
}

void vtkLdiBranchTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ColorMap: " << this->ColorMap << "\n";
  os << indent << "Rows: " << this->GetNumberOfRows() << " (" << this->GetNumberOfSelectedRows()
     << " selected)\n";
  if (!this->Internal->Error.empty())
    os << indent << "Error: " << this->Internal->Error << "\n";
}
