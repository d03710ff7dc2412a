// SPDX-License-Identifier: BSD-3-Clause
// The HDF5 operations RaySuite's file formats share (the LDI bundle writer
// and reader, Task Volume's brick files), each of which checks what it gets
// and throws std::runtime_error naming the object (e.g.
// "/timesteps/000000/views/000001/depth: ...") and HDF5's own words. The
// callers prefix the file name. Call them inside an Hdf5Scope (the lock and
// the quiet error stack, see Hdf5Lock.h).
#pragma once

#include "Hdf5Handle.h"

#include <cstdint>
#include <string>
#include <vector>

namespace raysuite::hdf5
{

/// Throws std::runtime_error(what), with the innermost messages of HDF5's
/// error stack appended when it holds any.
[[noreturn]] void Fail(const std::string& what);

/// File access properties for writing (forWriting: HDF5 1.10 objects,
/// metadata checksums) and for reading. Both lock the file where the
/// file system can, and go on without a lock where it cannot (parallel
/// file systems often cannot).
Hdf5Handle CreateFileAccess(bool forWriting);

// ---- writing ---------------------------------------------------------------

/// The smallest little-endian unsigned type (U8/U16/U32/U64) that holds
/// maxValue. A predefined type: not to be closed.
hid_t SmallestUnsignedType(std::uint64_t maxValue);

/// Creates group name in parent (path is for messages).
Hdf5Handle CreateGroup(hid_t parent, const std::string& name, const std::string& path);

/// Writes a 1-D or 2-D dataset of fileType from data (memType), chunked,
/// with shuffle + deflate at deflateLevel (none at 0) and a Fletcher-32
/// checksum per chunk. Dimensions may be 0. Returns the bytes it occupies
/// in the file.
std::uint64_t WriteDataset(hid_t parent, const std::string& name, const std::string& path,
  hid_t fileType, hid_t memType, const void* data, const std::vector<hsize_t>& dims,
  int deflateLevel);

/// Scalar (count 0) or 1-D (count values) attribute.
void WriteAttribute(hid_t object, const std::string& name, const std::string& path, hid_t fileType,
  hid_t memType, const void* data, hsize_t count = 0);
void WriteStringAttribute(
  hid_t object, const std::string& name, const std::string& path, const std::string& value);

// ---- reading ---------------------------------------------------------------

/// Whether parent has a link / object an attribute called name; throws
/// when HDF5 cannot tell (corrupt metadata). path names the link or the
/// object for messages.
bool HasLink(hid_t parent, const std::string& name, const std::string& path);
bool HasAttribute(hid_t object, const std::string& name, const std::string& path);
/// Number of links in a group.
std::uint64_t LinkCount(hid_t group, const std::string& path);

/// Open or throw "<path>: missing group" / "missing dataset" (and "is not a
/// group" / "is not a dataset" when the link names something else).
Hdf5Handle OpenGroup(hid_t parent, const std::string& name, const std::string& path);
Hdf5Handle OpenDataset(hid_t parent, const std::string& name, const std::string& path);

/// What a dataset holds, read from its metadata only.
struct DatasetShape
{
  H5T_class_t Class = H5T_NO_CLASS;
  std::size_t Size = 0; ///< bytes per element
  bool Signed = false;  ///< integer classes only
  std::vector<hsize_t> Dims;
  std::uint64_t Elements = 0;
  std::uint64_t StoredBytes = 0; ///< bytes allocated in the file
};
DatasetShape DescribeDataset(hid_t dataset, const std::string& path);

/// Throw "<path>: ..." unless the dataset is an unsigned integer of at most
/// maxSize bytes (exactly exactSize when given) / a floating point type, of
/// the given rank.
void RequireUnsigned(const DatasetShape& shape, int rank, std::size_t maxSize,
  const std::string& path, std::size_t exactSize = 0);
/// A float dataset of the given rank; of exactSize bytes per value unless 0
/// (HDF5 would convert any float silently: the format fixes the size).
void RequireFloat(
  const DatasetShape& shape, int rank, const std::string& path, std::size_t exactSize = 0);

/// Reads the whole dataset, converted to memType, into buffer (room for
/// shape.Elements values). Refuses a dataset that claims more elements than
/// its stored bytes can hold even at deflate's best ratio, so that a
/// corrupt size cannot make us allocate without bound.
void ReadDataset(
  hid_t dataset, const DatasetShape& shape, hid_t memType, void* buffer, const std::string& path);
/// The element count a dataset of this shape may be read with (see above).
void RequirePlausibleSize(const DatasetShape& shape, const std::string& path);

template <typename T>
std::vector<T> ReadVector(
  hid_t dataset, const DatasetShape& shape, hid_t memType, const std::string& path)
{
  RequirePlausibleSize(shape, path);
  std::vector<T> values(shape.Elements);
  ReadDataset(dataset, shape, memType, values.data(), path);
  return values;
}

/// Attributes: scalar (or one-element) of a floating point / integer /
/// string type, or a 1-D floating point array of exactly count values.
double ReadDoubleAttribute(hid_t object, const std::string& name, const std::string& path);
void ReadDoubleArrayAttribute(
  hid_t object, const std::string& name, const std::string& path, double* values, hsize_t count);
std::int64_t ReadIntegerAttribute(hid_t object, const std::string& name, const std::string& path);
std::string ReadStringAttribute(hid_t object, const std::string& name, const std::string& path);

} // namespace raysuite::hdf5
