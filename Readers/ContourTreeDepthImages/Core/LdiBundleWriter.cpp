// SPDX-License-Identifier: BSD-3-Clause
#include "LdiBundleWriter.h"

#include "Hdf5Io.h"
#include "Hdf5Scope.h"
#include "LdiBundleLayout.h"
#include "LdiFragmentCoding.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <stdexcept>

#ifndef RAYSUITE_VERSION
#define RAYSUITE_VERSION "unknown"
#endif

namespace raysuite::ldi
{
using hdf5::Hdf5Handle;
using hdf5::Hdf5Scope;

namespace
{
using hdf5::Fail;

/// Bytes a dataset of n elements of fileType takes before compression.
std::uint64_t PackedSize(hid_t fileType, std::uint64_t n)
{
  return n * H5Tget_size(fileType);
}

/// Writes unsigned values in the smallest type that holds their maximum.
template <typename T>
void WriteUnsigned(hid_t group, const std::string& name, const std::string& path, hid_t memType,
  const std::vector<T>& values, const std::vector<hsize_t>& dims, int deflate,
  ViewStorage* storage = nullptr)
{
  const T maxValue = values.empty() ? T(0) : *std::max_element(values.begin(), values.end());
  const hid_t fileType = hdf5::SmallestUnsignedType(maxValue);
  const std::uint64_t stored =
    hdf5::WriteDataset(group, name, path, fileType, memType, values.data(), dims, deflate);
  if (storage)
  {
    storage->PackedBytes += PackedSize(fileType, values.size());
    storage->StoredBytes += stored;
  }
}

/// Signed integers: shifted by their minimum when that is negative (e.g.
/// parent -1 of the root), which value_offset records.
void WriteSignedColumn(hid_t group, const std::string& name, const std::string& path,
  const std::vector<std::int64_t>& values, int deflate)
{
  const std::int64_t offset =
    values.empty() ? 0 : std::min<std::int64_t>(0, *std::min_element(values.begin(), values.end()));
  std::vector<std::uint64_t> shifted(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    // Modulo 2^64 this is exactly value - offset >= 0.
    shifted[i] = std::uint64_t(values[i]) - std::uint64_t(offset);
  }
  WriteUnsigned(
    group, name, path + "/" + name, H5T_NATIVE_UINT64, shifted, { values.size() }, deflate);
  if (offset != 0)
  {
    Hdf5Handle dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
    if (!dataset)
    {
      Fail(path + "/" + name + ": cannot reopen dataset");
    }
    hdf5::WriteAttribute(dataset.Get(), layout::ValueOffsetAttribute, path + "/" + name,
      H5T_STD_I64LE, H5T_NATIVE_INT64, &offset);
  }
}

void WriteBranches(
  hid_t stepGroup, const std::string& stepPath, const std::vector<Branch>& branches, int deflate)
{
  const std::string path = stepPath + "/" + layout::BranchesGroup;
  const Hdf5Handle group = hdf5::CreateGroup(stepGroup, layout::BranchesGroup, path);
  std::vector<std::int64_t> integers(branches.size());
  for (const auto& column : layout::BranchIntegers)
  {
    std::transform(branches.begin(), branches.end(), integers.begin(),
      [&](const Branch& b) { return b.*column.Member; });
    WriteSignedColumn(group.Get(), column.Name, path, integers, deflate);
  }
  std::transform(branches.begin(), branches.end(), integers.begin(),
    [](const Branch& b) { return std::int64_t(b.Depth); });
  WriteSignedColumn(group.Get(), layout::BranchDepthColumn, path, integers, deflate);
  std::vector<double> reals(branches.size());
  for (const auto& column : layout::BranchReals)
  {
    std::transform(branches.begin(), branches.end(), reals.begin(),
      [&](const Branch& b) { return b.*column.Member; });
    hdf5::WriteDataset(group.Get(), column.Name, path + "/" + column.Name, H5T_IEEE_F64LE,
      H5T_NATIVE_DOUBLE, reals.data(), { reals.size() }, deflate);
  }
}

void WriteCamera(hid_t viewGroup, const std::string& path, const Camera& camera)
{
  for (const auto& attribute : layout::CameraVectors)
  {
    hdf5::WriteAttribute(viewGroup, attribute.Name, path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
      camera.*attribute.Member, 3);
  }
  for (const auto& attribute : layout::CameraReals)
  {
    hdf5::WriteAttribute(viewGroup, attribute.Name, path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
      &(camera.*attribute.Member));
  }
  const std::int32_t parallel = camera.Parallel ? 1 : 0;
  hdf5::WriteAttribute(
    viewGroup, layout::ParallelAttribute, path, H5T_STD_I32LE, H5T_NATIVE_INT32, &parallel);
  hdf5::WriteAttribute(
    viewGroup, layout::WidthAttribute, path, H5T_STD_I32LE, H5T_NATIVE_INT32, &camera.Width);
  hdf5::WriteAttribute(
    viewGroup, layout::HeightAttribute, path, H5T_STD_I32LE, H5T_NATIVE_INT32, &camera.Height);
}

/// A string attribute of one name and value.
struct TextAttribute
{
  const char* Name;
  const char* Value;
};

/// Writes a 1-D per-fragment dataset with its string attributes and counts
/// what it costs.
void WriteFragments(hid_t group, const std::string& viewPath, const char* name, hid_t fileType,
  hid_t memType, const void* data, hsize_t n, int deflate, ViewStorage& storage,
  std::initializer_list<TextAttribute> attributes = {})
{
  const std::string path = viewPath + "/" + name;
  storage.StoredBytes +=
    hdf5::WriteDataset(group, name, path, fileType, memType, data, { n }, deflate);
  storage.PackedBytes += PackedSize(fileType, n);
  if (attributes.size() == 0)
  {
    return;
  }
  Hdf5Handle dataset(H5Dopen2(group, name, H5P_DEFAULT));
  if (!dataset)
  {
    Fail(path + ": cannot reopen dataset");
  }
  for (const TextAttribute& attribute : attributes)
  {
    hdf5::WriteStringAttribute(dataset.Get(), attribute.Name, path, attribute.Value);
  }
}

/// Version 2: depth codes and normals as residuals of the neighbour
/// prediction (LdiFragmentCoding.h), those of quantized depth and of
/// normals in layer-major order, where they compress best; float32 depth's
/// compress better in pixel order (sizes in Documentation/LdiBundleFormat.md).
template <typename DepthCode>
void WritePredicted(hid_t group, const std::string& path, const View& view,
  const std::vector<DepthCode>& depth, const char* encoding, hid_t depthType, hid_t depthMemType,
  bool depthInLayers, int deflate, ViewStorage& storage)
{
  const coding::FragmentGrid grid{ view.Counts, view.BranchIds, std::uint64_t(view.Cam.Width),
    std::uint64_t(view.Cam.Height) };
  coding::ResidualOrder order;
  order.Depth = depthInLayers ? coding::FragmentOrder::Layer : coding::FragmentOrder::Pixel;
  std::vector<DepthCode> depthResiduals;
  std::vector<std::uint16_t> normalResiduals;
  coding::ToResiduals(grid, depth, view.Normals, order, depthResiduals, normalResiduals);
  const hsize_t n = depth.size();
  const TextAttribute prediction{ layout::PredictionAttribute, layout::NeighboursPrediction };
  WriteFragments(group, path, layout::DepthDataset, depthType, depthMemType, depthResiduals.data(),
    n, deflate, storage,
    { { layout::EncodingAttribute, encoding }, prediction,
      { layout::OrderAttribute, depthInLayers ? layout::LayerOrder : layout::PixelOrder } });
  WriteFragments(group, path, layout::NormalsDataset, H5T_STD_U16LE, H5T_NATIVE_UINT16,
    normalResiduals.data(), n, deflate, storage,
    { prediction, { layout::OrderAttribute, layout::LayerOrder } });
}

ViewStorage WriteView(hid_t viewsGroup, std::size_t stepIndex, std::size_t viewIndex,
  const View& view, const WriteOptions& options)
{
  ViewStorage storage;
  storage.TimeStep = stepIndex;
  storage.View = viewIndex;
  storage.Fragments = FragmentCount(view);
  storage.MemoryBytes =
    4 * (view.Counts.size() + view.Depth.size() + view.BranchIds.size() + view.Scalars.size()) +
    2 * view.Normals.size();

  const std::string path = layout::ViewPath(stepIndex, viewIndex);
  const Hdf5Handle group = hdf5::CreateGroup(viewsGroup, layout::IndexName(viewIndex), path);
  const int deflate = options.DeflateLevel;
  const hsize_t n = view.Depth.size();
  WriteCamera(group.Get(), path, view.Cam);

  WriteUnsigned(group.Get(), layout::CountsDataset, path + "/" + layout::CountsDataset,
    H5T_NATIVE_UINT32, view.Counts, { hsize_t(view.Cam.Height), hsize_t(view.Cam.Width) }, deflate,
    &storage);
  WriteUnsigned(group.Get(), layout::BranchIdsDataset, path + "/" + layout::BranchIdsDataset,
    H5T_NATIVE_UINT32, view.BranchIds, { n }, deflate, &storage);

  const bool quantized = options.Depth == DepthStorage::Quantized16;
  const char* encoding = quantized ? layout::Quantized16Encoding : layout::Float32Encoding;
  std::vector<std::uint16_t> codes;
  if (quantized)
  {
    codes.resize(n);
    std::transform(view.Depth.begin(), view.Depth.end(), codes.begin(),
      [&](float d) { return QuantizeDepth(d, view.Cam.Near, view.Cam.Far); });
  }
  if (options.FormatVersion == 1)
  {
    // Version 1: the codes and the floats as they are, in pixel order.
    WriteFragments(group.Get(), path, layout::DepthDataset,
      quantized ? H5T_STD_U16LE : H5T_IEEE_F32LE, quantized ? H5T_NATIVE_UINT16 : H5T_NATIVE_FLOAT,
      quantized ? static_cast<const void*>(codes.data()) : view.Depth.data(), n, deflate, storage,
      { { layout::EncodingAttribute, encoding } });
    WriteFragments(group.Get(), path, layout::NormalsDataset, H5T_STD_U16LE, H5T_NATIVE_UINT16,
      view.Normals.data(), n, deflate, storage);
  }
  else if (quantized)
  {
    WritePredicted(group.Get(), path, view, codes, encoding, H5T_STD_U16LE, H5T_NATIVE_UINT16, true,
      deflate, storage);
  }
  else
  {
    // The floats' bit patterns: integers, so that prediction is exact.
    std::vector<std::uint32_t> bits(n);
    if (n > 0)
    {
      std::memcpy(bits.data(), view.Depth.data(), 4 * n);
    }
    WritePredicted(group.Get(), path, view, bits, encoding, H5T_STD_U32LE, H5T_NATIVE_UINT32, false,
      deflate, storage);
  }

  if (!view.Scalars.empty())
  {
    WriteFragments(group.Get(), path, layout::ScalarsDataset, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
      view.Scalars.data(), n, deflate, storage);
  }
  return storage;
}

/// The model's rules, checked before a byte of the step is written.
void CheckTimeStep(const TimeStep& step, std::size_t stepIndex)
{
  const std::string where = "time step " + std::to_string(stepIndex);
  if (!std::isfinite(step.Time))
  {
    throw std::invalid_argument(where + ": time is NaN or infinite");
  }
  std::string problem = FindBranchProblem(step.Branches);
  if (!problem.empty())
  {
    throw std::invalid_argument(where + ": " + problem);
  }
  for (std::size_t v = 0; v < step.Views.size(); ++v)
  {
    problem = FindViewProblem(step.Views[v], step.Branches.size());
    if (!problem.empty())
    {
      throw std::invalid_argument(where + ", view " + std::to_string(v) + ": " + problem);
    }
  }
}
} // namespace

struct LdiBundleWriter::Internals
{
  std::string Path;
  WriteOptions Options;
  Hdf5Handle File;
  Hdf5Handle TimeSteps;
  std::size_t StepCount = 0;
  std::vector<ViewStorage> Storage;

  [[noreturn]] void Rethrow(const std::runtime_error& error) const
  {
    throw std::runtime_error("LDI bundle '" + this->Path + "': " + error.what());
  }
};

LdiBundleWriter::LdiBundleWriter(const std::string& path, const WriteOptions& options)
  : Impl(std::make_unique<Internals>())
{
  Internals& d = *this->Impl;
  d.Path = path;
  d.Options = options;
  if (options.DeflateLevel < 0 || options.DeflateLevel > 9)
  {
    throw std::invalid_argument("LDI bundle '" + path + "': deflate level " +
      std::to_string(options.DeflateLevel) + " is not in 0-9");
  }
  if (options.FormatVersion < layout::OldestFormatVersion ||
    options.FormatVersion > layout::FormatVersion)
  {
    throw std::invalid_argument("LDI bundle '" + path + "': format version " +
      std::to_string(options.FormatVersion) + " cannot be written (only " +
      std::to_string(layout::OldestFormatVersion) + " to " + std::to_string(layout::FormatVersion) +
      ")");
  }
  const Hdf5Scope scope;
  try
  {
    // Readable by HDF5 1.10 and later.
    const Hdf5Handle access = hdf5::CreateFileAccess(true);
    d.File.Reset(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.Get()));
    if (!d.File)
    {
      Fail("cannot create the file");
    }
    const std::int32_t version = options.FormatVersion;
    hdf5::WriteAttribute(
      d.File.Get(), layout::VersionAttribute, "/", H5T_STD_I32LE, H5T_NATIVE_INT32, &version);
    hdf5::WriteStringAttribute(d.File.Get(), layout::CreatorAttribute, "/",
      std::string("RaySuite ") + RAYSUITE_VERSION + " LdiBundleWriter");
    d.TimeSteps = hdf5::CreateGroup(
      d.File.Get(), layout::TimeStepsGroup, std::string("/") + layout::TimeStepsGroup);
  }
  catch (const std::runtime_error& error)
  {
    d.Rethrow(error);
  }
}

LdiBundleWriter::~LdiBundleWriter()
{
  try
  {
    this->Close();
  }
  catch (...)
  {
    // A destructor must not throw; Close() reports the same error.
  }
}

std::vector<ViewStorage> LdiBundleWriter::AppendTimeStep(const TimeStep& step)
{
  Internals& d = *this->Impl;
  if (!d.File)
  {
    throw std::logic_error("LDI bundle '" + d.Path + "': AppendTimeStep after Close");
  }
  try
  {
    CheckTimeStep(step, d.StepCount);
  }
  catch (const std::invalid_argument& error)
  {
    throw std::invalid_argument("LDI bundle '" + d.Path + "': " + error.what());
  }
  const Hdf5Scope scope;
  const std::string name = layout::IndexName(d.StepCount);
  std::vector<ViewStorage> storage;
  try
  {
    {
      const std::string path = layout::TimeStepPath(d.StepCount);
      const Hdf5Handle group = hdf5::CreateGroup(d.TimeSteps.Get(), name, path);
      hdf5::WriteAttribute(
        group.Get(), layout::TimeAttribute, path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &step.Time);
      WriteBranches(group.Get(), path, step.Branches, d.Options.DeflateLevel);
      const Hdf5Handle views =
        hdf5::CreateGroup(group.Get(), layout::ViewsGroup, path + "/" + layout::ViewsGroup);
      for (std::size_t v = 0; v < step.Views.size(); ++v)
      {
        storage.push_back(WriteView(views.Get(), d.StepCount, v, step.Views[v], d.Options));
      }
    }
    if (H5Fflush(d.File.Get(), H5F_SCOPE_LOCAL) < 0)
    {
      Fail("cannot flush the file");
    }
  }
  catch (const std::runtime_error& error)
  {
    // Unlink the partial step: readers then see the steps before it only.
    H5Ldelete(d.TimeSteps.Get(), name.c_str(), H5P_DEFAULT);
    d.Rethrow(error);
  }
  ++d.StepCount;
  d.Storage.insert(d.Storage.end(), storage.begin(), storage.end());
  return storage;
}

std::size_t LdiBundleWriter::GetNumberOfTimeSteps() const
{
  return this->Impl->StepCount;
}

const std::vector<ViewStorage>& LdiBundleWriter::GetViewStorage() const
{
  return this->Impl->Storage;
}

const std::string& LdiBundleWriter::GetPath() const
{
  return this->Impl->Path;
}

const WriteOptions& LdiBundleWriter::GetOptions() const
{
  return this->Impl->Options;
}

void LdiBundleWriter::Close()
{
  Internals& d = *this->Impl;
  if (!d.File)
  {
    return;
  }
  const Hdf5Scope scope;
  d.TimeSteps.Reset();
  const hid_t file = d.File.Release();
  if (H5Fclose(file) < 0)
  {
    try
    {
      Fail("cannot close the file");
    }
    catch (const std::runtime_error& error)
    {
      d.Rethrow(error);
    }
  }
}

bool LdiBundleWriter::IsOpen() const
{
  return this->Impl->File.Valid();
}

} // namespace raysuite::ldi
