// SPDX-License-Identifier: BSD-3-Clause
#include "BrickFile.h"

#include "Hdf5Io.h"
#include "Hdf5Scope.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace raysuite::tv
{
namespace
{
namespace h5 = raysuite::hdf5;
using raysuite::hdf5::Hdf5Handle;
using raysuite::hdf5::Hdf5Scope;

constexpr const char* Format = "raysuite-task-volume-bricks";
constexpr std::int64_t Version = 1;

BrickFileInfo Describe(const ScalarVolume& v, std::int64_t brick)
{
  BrickFileInfo info;
  for (int a = 0; a < 3; ++a)
  {
    info.Dims[a] = v.Dims[a];
    info.Origin[a] = v.Origin[a] + v.Spacing[a] * double(v.Offset[a]);
    info.Spacing[a] = v.Spacing[a];
    const std::int64_t cells = std::max<std::int64_t>(1, v.Dims[a] - 1);
    info.Count[a] = (cells + brick - 1) / brick;
    info.BrickDims[a] = v.Dims[a] == 1 ? 1 : brick + 1;
  }
  info.Brick = brick;
  return info;
}

/// The finite range of the whole volume and its count of NaN and infinite
/// vertices, into info ([0, 0] when no value is finite).
void MeasureFiniteRange(const ScalarVolume& v, BrickFileInfo& info)
{
  const std::size_t n = std::size_t(v.Dims[0] * v.Dims[1] * v.Dims[2]);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  std::int64_t nonFinite = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const float value = v.Values[i];
    if (!std::isfinite(value))
      ++nonFinite;
    else
      lo = std::min(lo, value), hi = std::max(hi, value);
  }
  if (lo > hi)
    lo = hi = 0;
  info.ValueMin = lo, info.ValueMax = hi, info.NonFinite = nonFinite;
}

/// Files written before the finite range was stored may hold an infinite
/// one: the finite extrema of the bricks instead.
void EstimateRangeFromBricks(BrickFileInfo& info)
{
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::size_t b = 0; b < info.Min.size(); ++b)
    for (const float value : { info.Min[b], info.Max[b] })
      if (std::isfinite(value))
        lo = std::min(lo, value), hi = std::max(hi, value);
  if (lo > hi)
    lo = hi = 0;
  info.ValueMin = lo, info.ValueMax = hi, info.RangeFromBricks = true;
}

} // namespace

void WriteBrickFile(const std::string& path, const ScalarVolume& v, std::int64_t brick,
  const std::string& arrayName, bool compress, const std::function<void(double)>& progress)
{
  if (brick < 1)
    throw std::invalid_argument("brick size must be at least one cell");
  if (!v.Values || v.Dims[0] < 1 || v.Dims[1] < 1 || v.Dims[2] < 1)
    throw std::invalid_argument("the volume to brick is empty");
  BrickFileInfo info = Describe(v, brick);
  const std::size_t bricks = info.Bricks(), perBrick = info.BrickValues();
  info.Min.assign(bricks, std::numeric_limits<float>::infinity());
  info.Max.assign(bricks, -std::numeric_limits<float>::infinity());
  info.Nans.assign(bricks, 0);
  MeasureFiniteRange(v, info);
  const Hdf5Scope scope;
  try
  {
    Hdf5Handle access = h5::CreateFileAccess(true);
    Hdf5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.Get()));
    if (!file)
      h5::Fail("cannot create " + path);
    const hsize_t dims[4] = { hsize_t(bricks), hsize_t(info.BrickDims[2]),
      hsize_t(info.BrickDims[1]), hsize_t(info.BrickDims[0]) };
    const hsize_t chunk[4] = { 1, dims[1], dims[2], dims[3] };
    Hdf5Handle space(H5Screate_simple(4, dims, nullptr));
    Hdf5Handle create(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(create.Get(), 4, chunk);
    if (compress)
    {
      H5Pset_shuffle(create.Get());
      H5Pset_deflate(create.Get(), 1);
    }
    Hdf5Handle dataset(H5Dcreate2(
      file.Get(), "bricks", H5T_IEEE_F32LE, space.Get(), H5P_DEFAULT, create.Get(), H5P_DEFAULT));
    if (!dataset)
      h5::Fail(path + ": cannot create the bricks dataset");
    const hsize_t one[4] = { 1, dims[1], dims[2], dims[3] };
    Hdf5Handle memory(H5Screate_simple(4, one, nullptr));
    std::vector<float> values(perBrick);
    for (std::size_t b = 0; b < bricks; ++b)
    {
      const std::int64_t index[3] = { std::int64_t(b) % info.Count[0],
        (std::int64_t(b) / info.Count[0]) % info.Count[1],
        std::int64_t(b) / (info.Count[0] * info.Count[1]) };
      std::fill(values.begin(), values.end(), 0.f); // beyond the volume: never sampled
      for (std::int64_t k = 0; k < info.BrickDims[2]; ++k)
        for (std::int64_t j = 0; j < info.BrickDims[1]; ++j)
          for (std::int64_t i = 0; i < info.BrickDims[0]; ++i)
          {
            const std::int64_t x = index[0] * brick + i, y = index[1] * brick + j,
                               z = index[2] * brick + k;
            if (x >= v.Dims[0] || y >= v.Dims[1] || z >= v.Dims[2])
              continue;
            const float value = v.Values[x + v.Dims[0] * (y + v.Dims[1] * z)];
            values[std::size_t(i + info.BrickDims[0] * (j + info.BrickDims[1] * k))] = value;
            if (std::isnan(value))
              ++info.Nans[b];
            else
              info.Min[b] = std::min(info.Min[b], value),
              info.Max[b] = std::max(info.Max[b], value);
          }
      const hsize_t start[4] = { hsize_t(b), 0, 0, 0 };
      H5Sselect_hyperslab(space.Get(), H5S_SELECT_SET, start, nullptr, one, nullptr);
      if (H5Dwrite(dataset.Get(), H5T_NATIVE_FLOAT, memory.Get(), space.Get(), H5P_DEFAULT,
            values.data()) < 0)
        h5::Fail(path + ": cannot write brick " + std::to_string(b));
      if (progress && b % 64 == 0)
        progress(double(b) / double(bricks));
    }
    const std::string root = path + ":/";
    h5::WriteStringAttribute(file.Get(), "format", root, Format);
    h5::WriteAttribute(file.Get(), "version", root, H5T_STD_I64LE, H5T_NATIVE_INT64, &Version);
    const double vertices[3] = { double(info.Dims[0]), double(info.Dims[1]), double(info.Dims[2]) };
    h5::WriteAttribute(file.Get(), "dims", root, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vertices, 3);
    h5::WriteAttribute(
      file.Get(), "origin", root, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, info.Origin.data(), 3);
    h5::WriteAttribute(
      file.Get(), "spacing", root, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, info.Spacing.data(), 3);
    h5::WriteAttribute(file.Get(), "brick", root, H5T_STD_I64LE, H5T_NATIVE_INT64, &info.Brick);
    h5::WriteStringAttribute(file.Get(), "array", root, arrayName);
    const float range[2] = { info.ValueMin, info.ValueMax };
    h5::WriteAttribute(file.Get(), "value_range", root, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, range, 2);
    h5::WriteAttribute(
      file.Get(), "non_finite", root, H5T_STD_I64LE, H5T_NATIVE_INT64, &info.NonFinite);
    h5::WriteDataset(file.Get(), "brick_min", root + "brick_min", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
      info.Min.data(), { hsize_t(bricks) }, 0);
    h5::WriteDataset(file.Get(), "brick_max", root + "brick_max", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
      info.Max.data(), { hsize_t(bricks) }, 0);
    h5::WriteDataset(file.Get(), "brick_nan", root + "brick_nan", H5T_STD_U64LE, H5T_NATIVE_UINT64,
      info.Nans.data(), { hsize_t(bricks) }, 0);
    const auto pd = info.PreviewDims();
    std::vector<float> preview;
    preview.reserve(std::size_t(pd[0] * pd[1] * pd[2]));
    for (std::int64_t k = 0; k < pd[2]; ++k)
      for (std::int64_t j = 0; j < pd[1]; ++j)
        for (std::int64_t i = 0; i < pd[0]; ++i)
        {
          const std::int64_t x = std::min(i * brick, v.Dims[0] - 1),
                             y = std::min(j * brick, v.Dims[1] - 1),
                             z = std::min(k * brick, v.Dims[2] - 1);
          preview.push_back(v.Values[x + v.Dims[0] * (y + v.Dims[1] * z)]);
        }
    h5::WriteDataset(file.Get(), "preview", root + "preview", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
      preview.data(), { hsize_t(preview.size()) }, 0);
  }
  catch (...)
  {
    std::remove(path.c_str()); // no partial output
    throw;
  }
  if (progress)
    progress(1.0);
}

struct BrickFileReader::Handles
{
  Hdf5Handle File, Bricks, Space, Memory;
};

BrickFileReader::BrickFileReader(const std::string& path)
  : FilePath(path)
  , Hdf5(new Handles)
{
  const Hdf5Scope scope;
  BrickFileInfo& info = Description;
  Hdf5Handle access = h5::CreateFileAccess(false);
  Hdf5->File.Reset(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.Get()));
  if (!Hdf5->File)
    h5::Fail("cannot open the brick file " + path);
  const hid_t file = Hdf5->File.Get();
  const std::string root = path + ":/";
  if (!h5::HasAttribute(file, "format", root) ||
    h5::ReadStringAttribute(file, "format", root) != Format)
    throw std::runtime_error(path + ": not a Task Volume brick file");
  if (h5::ReadIntegerAttribute(file, "version", root) != Version)
    throw std::runtime_error(path + ": brick file version " +
      std::to_string(h5::ReadIntegerAttribute(file, "version", root)) +
      " is not supported (this build reads version 1)");
  double dims[3];
  h5::ReadDoubleArrayAttribute(file, "dims", root, dims, 3);
  h5::ReadDoubleArrayAttribute(file, "origin", root, info.Origin.data(), 3);
  h5::ReadDoubleArrayAttribute(file, "spacing", root, info.Spacing.data(), 3);
  info.Brick = h5::ReadIntegerAttribute(file, "brick", root);
  info.ArrayName = h5::ReadStringAttribute(file, "array", root);
  double range[2];
  h5::ReadDoubleArrayAttribute(file, "value_range", root, range, 2);
  info.ValueMin = float(range[0]), info.ValueMax = float(range[1]);
  if (h5::HasAttribute(file, "non_finite", root))
  {
    info.NonFinite = h5::ReadIntegerAttribute(file, "non_finite", root);
    if (info.NonFinite < 0)
      throw std::runtime_error(path + ": attribute non_finite is negative");
  }
  if (info.Brick < 1)
    throw std::runtime_error(path + ": brick size " + std::to_string(info.Brick));
  for (int a = 0; a < 3; ++a)
  {
    info.Dims[a] = std::int64_t(dims[a]);
    if (info.Dims[a] < 1 || !(info.Spacing[a] > 0) || !std::isfinite(info.Spacing[a]))
      throw std::runtime_error(path + ": bad dimensions or spacing");
    const std::int64_t cells = std::max<std::int64_t>(1, info.Dims[a] - 1);
    info.Count[a] = (cells + info.Brick - 1) / info.Brick;
    info.BrickDims[a] = info.Dims[a] == 1 ? 1 : info.Brick + 1;
  }
  const std::size_t bricks = info.Bricks();
  auto readRanges = [&](const char* name, hid_t type, void* out)
  {
    Hdf5Handle d = h5::OpenDataset(file, name, root + name);
    const h5::DatasetShape shape = h5::DescribeDataset(d.Get(), root + name);
    if (shape.Dims.size() != 1 || shape.Dims[0] != bricks)
      throw std::runtime_error(root + name + ": one value per brick expected");
    h5::ReadDataset(d.Get(), shape, type, out, root + name);
  };
  info.Min.resize(bricks), info.Max.resize(bricks), info.Nans.resize(bricks);
  readRanges("brick_min", H5T_NATIVE_FLOAT, info.Min.data());
  readRanges("brick_max", H5T_NATIVE_FLOAT, info.Max.data());
  readRanges("brick_nan", H5T_NATIVE_UINT64, info.Nans.data());
  if (!std::isfinite(info.ValueMin) || !std::isfinite(info.ValueMax) ||
    info.ValueMin > info.ValueMax)
    EstimateRangeFromBricks(info);
  {
    const auto pd = info.PreviewDims();
    const std::size_t n = std::size_t(pd[0] * pd[1] * pd[2]);
    Hdf5Handle d = h5::OpenDataset(file, "preview", root + "preview");
    const h5::DatasetShape shape = h5::DescribeDataset(d.Get(), root + "preview");
    if (shape.Dims.size() != 1 || shape.Dims[0] != n)
      throw std::runtime_error(root + "preview: one value per brick corner expected");
    info.Preview.resize(n);
    h5::ReadDataset(d.Get(), shape, H5T_NATIVE_FLOAT, info.Preview.data(), root + "preview");
  }
  Hdf5->Bricks = h5::OpenDataset(file, "bricks", root + "bricks");
  const h5::DatasetShape shape = h5::DescribeDataset(Hdf5->Bricks.Get(), root + "bricks");
  const std::vector<hsize_t> expected{ hsize_t(bricks), hsize_t(info.BrickDims[2]),
    hsize_t(info.BrickDims[1]), hsize_t(info.BrickDims[0]) };
  if (shape.Dims != expected || shape.Class != H5T_FLOAT)
    throw std::runtime_error(root + "bricks: not the bricks the file's attributes describe");
  Hdf5->Space.Reset(H5Dget_space(Hdf5->Bricks.Get()));
  const hsize_t one[4] = { 1, expected[1], expected[2], expected[3] };
  Hdf5->Memory.Reset(H5Screate_simple(4, one, nullptr));
}

BrickFileReader::~BrickFileReader() = default; // the handles take the HDF5 lock to close

void BrickFileReader::ReadBrick(std::size_t b, float* values) const
{
  if (b >= Description.Bricks())
    throw std::out_of_range(FilePath + ": no brick " + std::to_string(b));
  const Hdf5Scope scope; // the process's HDF5 lock: bricks are read from TBB tasks
  const hsize_t start[4] = { hsize_t(b), 0, 0, 0 };
  const hsize_t one[4] = { 1, hsize_t(Description.BrickDims[2]), hsize_t(Description.BrickDims[1]),
    hsize_t(Description.BrickDims[0]) };
  H5Sselect_hyperslab(Hdf5->Space.Get(), H5S_SELECT_SET, start, nullptr, one, nullptr);
  if (H5Dread(Hdf5->Bricks.Get(), H5T_NATIVE_FLOAT, Hdf5->Memory.Get(), Hdf5->Space.Get(),
        H5P_DEFAULT, values) < 0)
    h5::Fail(FilePath + ": cannot read brick " + std::to_string(b));
}

BrickCache::BrickCache(
  std::shared_ptr<const BrickFileReader> file, const std::vector<std::size_t>& bricks)
  : Reader(std::move(file))
{
  const BrickFileInfo& info = Reader->Info();
  Metadata.BlockSize = info.Brick;
  Metadata.Count = info.Count;
  for (int a = 0; a < 3; ++a)
  {
    WholeGrid.Dims[a] = info.Dims[a];
    WholeGrid.Origin[a] = info.Origin[a];
    WholeGrid.Spacing[a] = info.Spacing[a];
  }
  Metadata.Blocks.resize(bricks.size());
  Volumes.resize(bricks.size());
  Data.resize(bricks.size());
  Brick = bricks;
  for (std::size_t n = 0; n < bricks.size(); ++n)
  {
    const std::size_t b = bricks[n];
    if (b >= info.Bricks())
      throw std::out_of_range(Reader->Path() + ": no brick " + std::to_string(b));
    VolumeBlocks::Block& block = Metadata.Blocks[n];
    ScalarVolume& v = Volumes[n];
    block.Index = { std::int64_t(b) % info.Count[0],
      (std::int64_t(b) / info.Count[0]) % info.Count[1],
      std::int64_t(b) / (info.Count[0] * info.Count[1]) };
    v.Origin = info.Origin, v.Spacing = info.Spacing;
    for (int a = 0; a < 3; ++a)
    {
      const std::int64_t cells = std::max<std::int64_t>(1, info.Dims[a] - 1);
      v.Offset[a] = block.Index[a] * info.Brick;
      v.Dims[a] = info.BrickDims[a]; // the stored (padded) brick: strides of the data
      block.Cell0[a] = 0;
      block.Cell1[a] = std::min(info.Brick, cells - v.Offset[a]);
      block.Low[a] = info.Origin[a] + info.Spacing[a] * double(v.Offset[a]);
      block.High[a] = info.Origin[a] +
        info.Spacing[a] * double(std::min(v.Offset[a] + block.Cell1[a], info.Dims[a] - 1));
    }
    block.Min = info.Min[b], block.Max = info.Max[b], block.NanVertices = info.Nans[b];
  }
}

std::uint64_t BrickCache::Load(std::size_t block)
{
  if (Loaded(block))
    return 0;
  std::vector<float> values(Reader->Info().BrickValues());
  Reader->ReadBrick(Brick[block], values.data());
  Data[block] = std::move(values);
  Volumes[block].Values = Data[block].data();
  return Data[block].size() * sizeof(float);
}

} // namespace raysuite::tv
