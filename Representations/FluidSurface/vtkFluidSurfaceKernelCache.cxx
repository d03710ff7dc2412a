// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceKernelCache.h"

#include "vtkDataArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <cstring>

vtkStandardNewMacro(vtkFluidSurfaceKernelCache);

namespace
{
// FNV-1a over 8-byte words: fast enough to hash 1M particles in a few ms,
// and any changed coordinate changes the key.
std::uint64_t Mix(std::uint64_t h, const void* data, std::size_t bytes)
{
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= bytes; i += 8)
  {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0x100000001B3ULL;
  }
  for (; i < bytes; ++i)
  {
    h = (h ^ p[i]) * 0x100000001B3ULL;
  }
  return h;
}

std::uint64_t MixArray(std::uint64_t h, vtkDataArray* a)
{
  if (!a)
  {
    return Mix(h, "none", 4);
  }
  const std::uint64_t shape[2] = { std::uint64_t(a->GetNumberOfTuples()),
    std::uint64_t(a->GetNumberOfComponents()) };
  h = Mix(h, shape, sizeof(shape));
  return Mix(
    h, a->GetVoidPointer(0), std::size_t(a->GetDataSize()) * std::size_t(a->GetDataTypeSize()));
}
} // namespace

void vtkFluidSurfaceKernelCache::SetCapacity(int capacity)
{
  capacity = capacity < 0 ? 0 : capacity;
  if (capacity != this->Capacity)
  {
    this->Capacity = capacity;
    while (static_cast<int>(this->Entries.size()) > this->Capacity)
    {
      this->Entries.pop_back();
    }
    this->Modified();
  }
}

std::uint64_t vtkFluidSurfaceKernelCache::Key(
  vtkPolyData* particles, std::initializer_list<vtkDataArray*> arrays)
{
  std::uint64_t h = 0xCBF29CE484222325ULL;
  h = MixArray(h, particles->GetPoints() ? particles->GetPoints()->GetData() : nullptr);
  for (vtkDataArray* a : arrays)
  {
    h = MixArray(h, a);
  }
  return h;
}

vtkPolyData* vtkFluidSurfaceKernelCache::Find(std::uint64_t key)
{
  for (auto it = this->Entries.begin(); it != this->Entries.end(); ++it)
  {
    if (it->first == key)
    {
      this->Entries.splice(this->Entries.begin(), this->Entries, it);
      return this->Entries.front().second;
    }
  }
  return nullptr;
}

void vtkFluidSurfaceKernelCache::Insert(std::uint64_t key, vtkPolyData* kernels)
{
  ++this->Insertions;
  if (this->Capacity == 0)
  {
    return;
  }
  this->Entries.emplace_front(key, kernels);
  while (static_cast<int>(this->Entries.size()) > this->Capacity)
  {
    this->Entries.pop_back();
  }
}

void vtkFluidSurfaceKernelCache::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Capacity: " << this->Capacity << ", entries: " << this->Entries.size()
     << ", insertions: " << this->Insertions << "\n";
}
