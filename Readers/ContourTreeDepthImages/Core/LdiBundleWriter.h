// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "LdiBundle.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::ldi
{

/// What one view costs, for the size benchmarks (thesis fig. 4.6: raw vs
/// compressed size).
struct ViewStorage
{
  std::size_t TimeStep = 0, View = 0;
  std::uint64_t Fragments = 0;
  std::uint64_t MemoryBytes =
    0; ///< the View's arrays in memory (32-bit counts and ids, float depth)
  std::uint64_t PackedBytes = 0; ///< the same in the file's element types, uncompressed
  std::uint64_t StoredBytes = 0; ///< what its datasets occupy in the file (compressed, checksummed)
};

/// Writes a layered depth image bundle: one HDF5 file holding any number of
/// time steps, each with its branch decomposition and any number of views
/// (layout: Documentation/LdiBundleFormat.md), in format version
/// WriteOptions::FormatVersion: 2 (default) predicts depth and normals from
/// the neighbouring pixels (LdiFragmentCoding.h), 1 stores them as they
/// are. Integers are stored in the smallest unsigned type that holds them,
/// every dataset chunked with shuffle + deflate and a checksum. The file is
/// flushed after each time step, so what was appended survives a later
/// crash of the simulation.
///
/// Data that break the model's rules (FindViewProblem, FindBranchProblem)
/// are refused with std::invalid_argument before anything of that step is
/// written, and so are a deflate level outside 0-9 and a format version
/// other than 1 or 2 (by the constructor); HDF5 failures throw
/// std::runtime_error naming the file. One writer is used by one thread at
/// a time; distinct writers and readers may run on different threads at
/// once: their HDF5 calls take turns under the process's
/// raysuite::hdf5::Hdf5Lock (encoding a large view uses threads of its own,
/// which call no HDF5).
class LdiBundleWriter
{
public:
  /// Creates path, replacing an existing file.
  explicit LdiBundleWriter(const std::string& path, const WriteOptions& options = {});
  /// Closes the file (errors are swallowed; call Close() to see them).
  ~LdiBundleWriter();
  LdiBundleWriter(const LdiBundleWriter&) = delete;
  LdiBundleWriter& operator=(const LdiBundleWriter&) = delete;

  /// Appends a time step (index GetNumberOfTimeSteps()) and returns what
  /// each of its views costs. On failure nothing of the step stays in the
  /// file.
  std::vector<ViewStorage> AppendTimeStep(const TimeStep& step);

  std::size_t GetNumberOfTimeSteps() const;
  /// Every view written so far, in order.
  const std::vector<ViewStorage>& GetViewStorage() const;
  const std::string& GetPath() const;
  const WriteOptions& GetOptions() const;

  /// Flushes and closes the file; later appends throw std::logic_error.
  void Close();
  bool IsOpen() const;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

} // namespace raysuite::ldi
