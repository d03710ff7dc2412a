// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceKernelCache
 * @brief Preprocessed particle sets (kernels) of the last few inputs, by content.
 *
 * A time series shows the same few steps again and again (animation loops,
 * scrubbing): each step is preprocessed once and found again by a hash of
 * what the kernels depend on (positions, velocity, smoothing length,
 * boundary kind), not by pointer or time value, so a reader that hands out
 * new objects per step still hits. Least recently used entries go first.
 */
#ifndef vtkFluidSurfaceKernelCache_h
#define vtkFluidSurfaceKernelCache_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <cstdint>
#include <initializer_list>
#include <list>
#include <utility>

class vtkDataArray;
class vtkPolyData;

class RAYSUITEFLUIDSURFACERENDERING_EXPORT vtkFluidSurfaceKernelCache : public vtkObject
{
public:
  static vtkFluidSurfaceKernelCache* New();
  vtkTypeMacro(vtkFluidSurfaceKernelCache, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How many preprocessed sets are kept (0: none).
  void SetCapacity(int capacity);
  vtkGetMacro(Capacity, int);

  /// Hash of what the kernels depend on: positions and the arrays the
  /// preprocessing uses (velocity, h, kinds; null ones count as absent).
  static std::uint64_t Key(vtkPolyData* particles, std::initializer_list<vtkDataArray*> arrays);

  /// The kernels stored under key (now the most recent), or null.
  vtkPolyData* Find(std::uint64_t key);
  void Insert(std::uint64_t key, vtkPolyData* kernels);

  /// Entries held, and preprocessings that were stored (misses).
  int GetNumberOfEntries() const { return static_cast<int>(this->Entries.size()); }
  vtkGetMacro(Insertions, vtkIdType);

protected:
  vtkFluidSurfaceKernelCache() = default;
  ~vtkFluidSurfaceKernelCache() override = default;

  int Capacity = 4;
  vtkIdType Insertions = 0;
  std::list<std::pair<std::uint64_t, vtkSmartPointer<vtkPolyData>>> Entries; ///< most recent first

private:
  vtkFluidSurfaceKernelCache(const vtkFluidSurfaceKernelCache&) = delete;
  void operator=(const vtkFluidSurfaceKernelCache&) = delete;
};

#endif
