// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "LdiBundle.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::ldi
{

/// A view as listed without reading its fragments.
struct ViewInfo
{
  Camera Cam;
  std::uint64_t Fragments = 0;
  DepthStorage Depth = DepthStorage::Quantized16;
  bool HasScalars = false;
};

/// A time step as listed without reading its branches or views.
struct TimeStepInfo
{
  double Time = 0.0;
  std::size_t BranchCount = 0;
  std::vector<ViewInfo> Views;
};

/// Reads a layered depth image bundle written by LdiBundleWriter, format
/// version 1 or 2 (predicted depth and normals, decoded back to exactly the
/// values version 1 stores).
///
/// Opening checks the whole structure from metadata alone (format version,
/// every group, dataset, type, rank and length, every camera), so that
/// listing is cheap; reading a view or the branches checks the values
/// (counts against the fragment arrays, branch ids, parents, depth order).
/// A file that is not an HDF5 file, truncated, corrupt (every chunk and
/// all metadata carry checksums) or breaks the format throws
/// std::runtime_error: "LDI bundle '<file>': <object>: <what is wrong>",
/// and nothing is ever read out of bounds. HDF5 prints nothing meanwhile.
/// Indices out of range throw std::out_of_range. One reader is used by one
/// thread at a time; distinct readers and writers (and Task Volume's brick
/// files) may run on different threads at once: their HDF5 calls take turns
/// under the process's raysuite::hdf5::Hdf5Lock (decoding a large view uses
/// threads of its own, which call no HDF5).
class LdiBundleReader
{
public:
  explicit LdiBundleReader(const std::string& path);
  ~LdiBundleReader();
  LdiBundleReader(const LdiBundleReader&) = delete;
  LdiBundleReader& operator=(const LdiBundleReader&) = delete;
  LdiBundleReader(LdiBundleReader&&) noexcept;
  LdiBundleReader& operator=(LdiBundleReader&&) noexcept;

  const std::string& GetPath() const;
  int GetFormatVersion() const;
  /// Who wrote the file (root attribute "creator"; empty if absent).
  const std::string& GetCreator() const;

  std::size_t GetNumberOfTimeSteps() const;
  std::vector<double> GetTimes() const;
  const TimeStepInfo& GetTimeStepInfo(std::size_t step) const;
  const std::vector<TimeStepInfo>& GetTimeStepInfos() const;

  /// The branch decomposition of a time step, depth-first order.
  std::vector<Branch> ReadBranches(std::size_t step) const;
  /// One view of a time step, depth converted back to ray distance.
  View ReadView(std::size_t step, std::size_t view) const;
  /// Branches and every view of a time step.
  TimeStep ReadTimeStep(std::size_t step) const;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

} // namespace raysuite::ldi
