// SPDX-License-Identifier: BSD-3-Clause
#include "Hdf5Io.h"

#include "Hdf5Scope.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace raysuite::hdf5
{
namespace
{
/// Elements per chunk: 64 Ki (64-256 KiB of packed data), large enough for
/// deflate's 32 KiB window, small enough for HDF5's 1 MiB chunk cache.
constexpr hsize_t ChunkElements = hsize_t(1) << 16;

/// zlib's best ratio is about 1032:1; any valid dataset stores at least
/// this share of its logical bytes (plus a little per chunk).
constexpr std::uint64_t MaxCompressionRatio = 1100;
constexpr std::uint64_t SizeSlackBytes = 65536;

std::string TypeName(const DatasetShape& shape)
{
  const std::string bytes = std::to_string(shape.Size) + "-byte ";
  switch (shape.Class)
  {
    case H5T_INTEGER:
      return (shape.Signed ? "signed " : "unsigned ") + bytes + "integer";
    case H5T_FLOAT:
      return bytes + "float";
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "non-numeric";
  }
}

std::string ShapeName(const DatasetShape& shape)
{
  return "rank-" + std::to_string(shape.Dims.size()) + " " + TypeName(shape) + " dataset";
}

Hdf5Handle OpenObject(hid_t parent, const std::string& name, const std::string& path,
  H5I_type_t expected, const char* kind)
{
  if (!HasLink(parent, name, path))
  {
    Fail(path + ": missing " + kind);
  }
  Hdf5Handle object(H5Oopen(parent, name.c_str(), H5P_DEFAULT));
  if (!object)
  {
    Fail(path + ": cannot open " + kind);
  }
  if (H5Iget_type(object.Get()) != expected)
  {
    Fail(path + ": is not a " + kind);
  }
  return object;
}

/// Opens an attribute and checks its type class and value count.
Hdf5Handle OpenAttribute(hid_t object, const std::string& name, const std::string& path,
  H5T_class_t expected, const char* kind, hsize_t count)
{
  const std::string where = path + ": attribute '" + name + "'";
  if (!HasAttribute(object, name, path))
  {
    Fail(where + " missing");
  }
  Hdf5Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  Hdf5Handle type(attribute ? H5Aget_type(attribute.Get()) : H5I_INVALID_HID);
  Hdf5Handle space(attribute ? H5Aget_space(attribute.Get()) : H5I_INVALID_HID);
  if (!attribute || !type || !space)
  {
    Fail(where + " cannot be read");
  }
  if (H5Tget_class(type.Get()) != expected)
  {
    Fail(where + " is not " + kind);
  }
  const hssize_t points = H5Sget_simple_extent_npoints(space.Get());
  const int rank = H5Sget_simple_extent_ndims(space.Get());
  if (points != hssize_t(count) || rank > 1)
  {
    Fail(where + " holds " + std::to_string(std::max<hssize_t>(points, 0)) + " values in rank " +
      std::to_string(rank) + ", expected " + std::to_string(count));
  }
  return attribute;
}
} // namespace

void Fail(const std::string& what)
{
  const std::string detail = Hdf5Scope::Describe();
  H5Eclear2(H5E_DEFAULT);
  throw std::runtime_error(detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

Hdf5Handle CreateFileAccess(bool forWriting)
{
  Hdf5Handle access(H5Pcreate(H5P_FILE_ACCESS));
  bool ok = access.Valid();
#if H5_VERSION_GE(1, 10, 7)
  ok = ok && H5Pset_file_locking(access.Get(), true, true) >= 0;
#endif
  // HDF5 1.10 objects: checksums on all metadata (superblock, object
  // headers, chunk indexes) and compact fixed-array chunk indexes (a
  // quarter of the file size of 1.8's B-trees for small views).
  ok = ok &&
    (!forWriting || H5Pset_libver_bounds(access.Get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) >= 0);
  if (!ok)
  {
    Fail("cannot set up file access");
  }
  return access;
}

hid_t SmallestUnsignedType(std::uint64_t maxValue)
{
  if (maxValue <= std::numeric_limits<std::uint8_t>::max())
  {
    return H5T_STD_U8LE;
  }
  if (maxValue <= std::numeric_limits<std::uint16_t>::max())
  {
    return H5T_STD_U16LE;
  }
  if (maxValue <= std::numeric_limits<std::uint32_t>::max())
  {
    return H5T_STD_U32LE;
  }
  return H5T_STD_U64LE;
}

Hdf5Handle CreateGroup(hid_t parent, const std::string& name, const std::string& path)
{
  // Up to 16 links stay in the group's object header (HDF5's default of 8
  // would move the 9 branch columns to a fractal heap and B-tree: ~4 KiB).
  Hdf5Handle properties(H5Pcreate(H5P_GROUP_CREATE));
  if (!properties || H5Pset_link_phase_change(properties.Get(), 16, 12) < 0)
  {
    Fail(path + ": cannot set up the group");
  }
  Hdf5Handle group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, properties.Get(), H5P_DEFAULT));
  if (!group)
  {
    Fail(path + ": cannot create group");
  }
  return group;
}

std::uint64_t WriteDataset(hid_t parent, const std::string& name, const std::string& path,
  hid_t fileType, hid_t memType, const void* data, const std::vector<hsize_t>& dims,
  int deflateLevel)
{
  // A chunk must be at least 1 along every dimension and may not exceed a
  // fixed one: empty dimensions are made extendible.
  std::vector<hsize_t> maxDims(dims), chunk(dims.size());
  hsize_t remaining = ChunkElements;
  for (std::size_t d = dims.size(); d-- > 0;)
  {
    chunk[d] = std::clamp<hsize_t>(std::min(dims[d], remaining), 1, ChunkElements);
    remaining = std::max<hsize_t>(1, remaining / chunk[d]);
    if (dims[d] == 0)
    {
      maxDims[d] = H5S_UNLIMITED;
    }
  }
  Hdf5Handle space(H5Screate_simple(int(dims.size()), dims.data(), maxDims.data()));
  Hdf5Handle properties(H5Pcreate(H5P_DATASET_CREATE));
  bool ok =
    space && properties && H5Pset_chunk(properties.Get(), int(chunk.size()), chunk.data()) >= 0;
  if (ok && deflateLevel > 0)
  {
    ok = H5Pset_shuffle(properties.Get()) >= 0 &&
      H5Pset_deflate(properties.Get(), unsigned(deflateLevel)) >= 0;
  }
  ok = ok && H5Pset_fletcher32(properties.Get()) >= 0;
  if (!ok)
  {
    Fail(path + ": cannot set up the dataset layout");
  }
  Hdf5Handle dataset(H5Dcreate2(
    parent, name.c_str(), fileType, space.Get(), H5P_DEFAULT, properties.Get(), H5P_DEFAULT));
  if (!dataset)
  {
    Fail(path + ": cannot create dataset");
  }
  const bool empty = std::find(dims.begin(), dims.end(), hsize_t(0)) != dims.end();
  if (!empty && H5Dwrite(dataset.Get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
  {
    Fail(path + ": cannot write dataset");
  }
  if (H5Dflush(dataset.Get()) < 0)
  {
    Fail(path + ": cannot flush dataset");
  }
  return H5Dget_storage_size(dataset.Get());
}

void WriteAttribute(hid_t object, const std::string& name, const std::string& path, hid_t fileType,
  hid_t memType, const void* data, hsize_t count)
{
  Hdf5Handle space(count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr));
  Hdf5Handle attribute(space
      ? H5Acreate2(object, name.c_str(), fileType, space.Get(), H5P_DEFAULT, H5P_DEFAULT)
      : H5I_INVALID_HID);
  if (!attribute || H5Awrite(attribute.Get(), memType, data) < 0)
  {
    Fail(path + ": cannot write attribute '" + name + "'");
  }
}

void WriteStringAttribute(
  hid_t object, const std::string& name, const std::string& path, const std::string& value)
{
  Hdf5Handle type(H5Tcopy(H5T_C_S1));
  if (!type || H5Tset_size(type.Get(), value.size() + 1) < 0 ||
    H5Tset_strpad(type.Get(), H5T_STR_NULLTERM) < 0)
  {
    Fail(path + ": cannot make the string type of attribute '" + name + "'");
  }
  WriteAttribute(object, name, path, type.Get(), type.Get(), value.c_str());
}

bool HasLink(hid_t parent, const std::string& name, const std::string& path)
{
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  if (exists < 0)
  {
    Fail(path + ": cannot look the link up (corrupt metadata)");
  }
  return exists > 0;
}

bool HasAttribute(hid_t object, const std::string& name, const std::string& path)
{
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0)
  {
    Fail(path + ": cannot look attribute '" + name + "' up (corrupt metadata)");
  }
  return exists > 0;
}

std::uint64_t LinkCount(hid_t group, const std::string& path)
{
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0)
  {
    Fail(path + ": cannot list group");
  }
  return info.nlinks;
}

Hdf5Handle OpenGroup(hid_t parent, const std::string& name, const std::string& path)
{
  return OpenObject(parent, name, path, H5I_GROUP, "group");
}

Hdf5Handle OpenDataset(hid_t parent, const std::string& name, const std::string& path)
{
  return OpenObject(parent, name, path, H5I_DATASET, "dataset");
}

DatasetShape DescribeDataset(hid_t dataset, const std::string& path)
{
  Hdf5Handle type(H5Dget_type(dataset));
  Hdf5Handle space(H5Dget_space(dataset));
  if (!type || !space)
  {
    Fail(path + ": cannot read the dataset's type or shape");
  }
  DatasetShape shape;
  shape.Class = H5Tget_class(type.Get());
  shape.Size = H5Tget_size(type.Get());
  shape.Signed = shape.Class == H5T_INTEGER && H5Tget_sign(type.Get()) != H5T_SGN_NONE;
  const int rank = H5Sget_simple_extent_ndims(space.Get());
  if (rank < 0 || H5Sget_simple_extent_type(space.Get()) == H5S_NULL)
  {
    Fail(path + ": dataset has no valid shape");
  }
  shape.Dims.resize(std::size_t(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.Get(), shape.Dims.data(), nullptr) < 0)
  {
    Fail(path + ": cannot read the dataset's dimensions");
  }
  shape.Elements = 1;
  for (const hsize_t d : shape.Dims)
  {
    if (d != 0 && shape.Elements > std::numeric_limits<std::uint64_t>::max() / d)
    {
      Fail(path + ": dataset dimensions overflow");
    }
    shape.Elements *= d;
  }
  shape.StoredBytes = H5Dget_storage_size(dataset);
  return shape;
}

void RequireUnsigned(const DatasetShape& shape, int rank, std::size_t maxSize,
  const std::string& path, std::size_t exactSize)
{
  const bool sizeOk = exactSize ? shape.Size == exactSize : shape.Size <= maxSize;
  if (shape.Class != H5T_INTEGER || shape.Signed || !sizeOk || shape.Size == 0 ||
    shape.Dims.size() != std::size_t(rank))
  {
    const std::string bytes = exactSize ? std::to_string(exactSize) + "-byte"
                                        : "at most " + std::to_string(maxSize) + "-byte";
    Fail(path + ": expected a rank-" + std::to_string(rank) + " " + bytes +
      " unsigned integer dataset, found a " + ShapeName(shape));
  }
}

void RequireFloat(
  const DatasetShape& shape, int rank, const std::string& path, std::size_t exactSize)
{
  if (shape.Class != H5T_FLOAT || shape.Dims.size() != std::size_t(rank) ||
    (exactSize && shape.Size != exactSize))
  {
    const std::string bytes = exactSize ? std::to_string(exactSize) + "-byte " : "";
    Fail(path + ": expected a rank-" + std::to_string(rank) + " " + bytes +
      "float dataset, found a " + ShapeName(shape));
  }
}

void RequirePlausibleSize(const DatasetShape& shape, const std::string& path)
{
  const std::uint64_t limit = MaxCompressionRatio * shape.StoredBytes + SizeSlackBytes;
  if (shape.Elements > limit / std::max<std::size_t>(shape.Size, 1))
  {
    Fail(path + ": dataset claims " + std::to_string(shape.Elements) + " elements but stores " +
      std::to_string(shape.StoredBytes) + " bytes (corrupt or truncated)");
  }
}

void ReadDataset(
  hid_t dataset, const DatasetShape& shape, hid_t memType, void* buffer, const std::string& path)
{
  RequirePlausibleSize(shape, path);
  if (shape.Elements > 0 && H5Dread(dataset, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) < 0)
  {
    Fail(path + ": cannot read the dataset's values (corrupt or truncated)");
  }
}

double ReadDoubleAttribute(hid_t object, const std::string& name, const std::string& path)
{
  double value = 0.0;
  ReadDoubleArrayAttribute(object, name, path, &value, 1);
  return value;
}

void ReadDoubleArrayAttribute(
  hid_t object, const std::string& name, const std::string& path, double* values, hsize_t count)
{
  const Hdf5Handle attribute =
    OpenAttribute(object, name, path, H5T_FLOAT, "floating point", count);
  if (H5Aread(attribute.Get(), H5T_NATIVE_DOUBLE, values) < 0)
  {
    Fail(path + ": cannot read attribute '" + name + "'");
  }
}

std::int64_t ReadIntegerAttribute(hid_t object, const std::string& name, const std::string& path)
{
  const Hdf5Handle attribute = OpenAttribute(object, name, path, H5T_INTEGER, "an integer", 1);
  std::int64_t value = 0;
  if (H5Aread(attribute.Get(), H5T_NATIVE_INT64, &value) < 0)
  {
    Fail(path + ": cannot read attribute '" + name + "'");
  }
  return value;
}

std::string ReadStringAttribute(hid_t object, const std::string& name, const std::string& path)
{
  const Hdf5Handle attribute = OpenAttribute(object, name, path, H5T_STRING, "a string", 1);
  Hdf5Handle fileType(H5Aget_type(attribute.Get()));
  Hdf5Handle memType(H5Tcopy(H5T_C_S1));
  if (!fileType || !memType)
  {
    Fail(path + ": cannot read attribute '" + name + "'");
  }
  if (H5Tis_variable_str(fileType.Get()) > 0)
  {
    char* text = nullptr;
    if (H5Tset_size(memType.Get(), H5T_VARIABLE) < 0 ||
      H5Aread(attribute.Get(), memType.Get(), &text) < 0)
    {
      Fail(path + ": cannot read attribute '" + name + "'");
    }
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(fileType.Get());
  if (size == 0 || size > (std::size_t(1) << 20))
  {
    Fail(path + ": attribute '" + name + "' has an implausible string size");
  }
  std::string value(size + 1, '\0');
  if (H5Tset_size(memType.Get(), size) < 0 || H5Tset_strpad(memType.Get(), H5T_STR_NULLPAD) < 0 ||
    H5Aread(attribute.Get(), memType.Get(), value.data()) < 0)
  {
    Fail(path + ": cannot read attribute '" + name + "'");
  }
  value.resize(value.find('\0'));
  return value;
}

} // namespace raysuite::hdf5
