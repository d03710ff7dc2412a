// SPDX-License-Identifier: BSD-3-Clause
#include "LdiBundleReader.h"

#include "Hdf5Io.h"
#include "Hdf5Scope.h"
#include "LdiBundleLayout.h"
#include "LdiFragmentCoding.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace raysuite::ldi
{
using hdf5::Hdf5Handle;
using hdf5::Hdf5Scope;

namespace
{
using hdf5::Fail;

/// Opens a dataset of a group, checks that it holds `elements` values and
/// reads them as memType.
template <typename T>
std::vector<T> ReadColumn(hid_t group, const std::string& name, const std::string& groupPath,
  hid_t memType, std::uint64_t elements)
{
  const std::string path = groupPath + "/" + name;
  const Hdf5Handle dataset = hdf5::OpenDataset(group, name, path);
  const hdf5::DatasetShape shape = hdf5::DescribeDataset(dataset.Get(), path);
  if (shape.Elements != elements)
  {
    Fail(path + ": holds " + std::to_string(shape.Elements) + " values, expected " +
      std::to_string(elements));
  }
  return hdf5::ReadVector<T>(dataset.Get(), shape, memType, path);
}

/// A column of signed integers: stored value + value_offset, which must fit
/// in [lowest, highest].
std::vector<std::int64_t> ReadSignedColumn(hid_t group, const std::string& name,
  const std::string& groupPath, std::uint64_t elements, std::int64_t lowest, std::int64_t highest)
{
  const std::string path = groupPath + "/" + name;
  const std::vector<std::uint64_t> stored =
    ReadColumn<std::uint64_t>(group, name, groupPath, H5T_NATIVE_UINT64, elements);
  std::int64_t offset = 0;
  {
    const Hdf5Handle dataset = hdf5::OpenDataset(group, name, path);
    if (hdf5::HasAttribute(dataset.Get(), layout::ValueOffsetAttribute, path))
    {
      offset = hdf5::ReadIntegerAttribute(dataset.Get(), layout::ValueOffsetAttribute, path);
    }
  }
  std::vector<std::int64_t> values(stored.size());
  const std::uint64_t magnitude = offset < 0 ? std::uint64_t(0) - std::uint64_t(offset) : 0;
  for (std::size_t i = 0; i < stored.size(); ++i)
  {
    const std::uint64_t u = stored[i];
    const bool fits = offset >= 0
      ? u <= std::uint64_t(std::numeric_limits<std::int64_t>::max() - offset)
      : u < magnitude || u - magnitude <= std::uint64_t(std::numeric_limits<std::int64_t>::max());
    // Modulo 2^64 this is exactly u + offset where that fits.
    values[i] = fits ? std::int64_t(u + std::uint64_t(offset)) : 0;
    if (!fits || values[i] < lowest || values[i] > highest)
    {
      Fail(path + ": value " + std::to_string(i) + " is out of range");
    }
  }
  return values;
}

void RequireSameLength(const hdf5::DatasetShape& shape, std::uint64_t expected,
  const std::string& path, const std::string& what)
{
  if (shape.Elements != expected)
  {
    Fail(path + ": holds " + std::to_string(shape.Elements) + " values but " + what + " " +
      std::to_string(expected));
  }
}

/// How a view's depth and normals are stored: as they are (version 1) or
/// as residuals of the neighbour prediction (version 2), each in
/// layer-major or pixel order.
struct ViewCoding
{
  bool Predicted = false;
  bool DepthInLayers = false, NormalsInLayers = false;
};

/// Version 2's attributes of a predicted dataset; returns whether it is in
/// layer-major order.
bool ReadPredictedOrder(hid_t group, const char* name, const std::string& viewPath)
{
  const std::string path = viewPath + "/" + name;
  const Hdf5Handle dataset = hdf5::OpenDataset(group, name, path);
  const std::string prediction =
    hdf5::ReadStringAttribute(dataset.Get(), layout::PredictionAttribute, path);
  if (prediction != layout::NeighboursPrediction)
  {
    Fail(path + ": unknown prediction '" + prediction + "' (expected '" +
      layout::NeighboursPrediction + "')");
  }
  const std::string order = hdf5::ReadStringAttribute(dataset.Get(), layout::OrderAttribute, path);
  if (order != layout::LayerOrder && order != layout::PixelOrder)
  {
    Fail(path + ": attribute '" + layout::OrderAttribute + "' is '" + order + "', not '" +
      layout::LayerOrder + "' or '" + layout::PixelOrder + "'");
  }
  return order == layout::LayerOrder;
}

Camera ReadCamera(hid_t group, const std::string& path)
{
  Camera camera{};
  for (const auto& attribute : layout::CameraVectors)
  {
    hdf5::ReadDoubleArrayAttribute(group, attribute.Name, path, camera.*attribute.Member, 3);
  }
  for (const auto& attribute : layout::CameraReals)
  {
    camera.*attribute.Member = hdf5::ReadDoubleAttribute(group, attribute.Name, path);
  }
  const std::int64_t parallel = hdf5::ReadIntegerAttribute(group, layout::ParallelAttribute, path);
  if (parallel != 0 && parallel != 1)
  {
    Fail(path + ": attribute 'parallel' is " + std::to_string(parallel) + ", not 0 or 1");
  }
  camera.Parallel = parallel == 1;
  std::int32_t* sizes[2] = { &camera.Width, &camera.Height };
  const char* names[2] = { layout::WidthAttribute, layout::HeightAttribute };
  for (int i = 0; i < 2; ++i)
  {
    const std::int64_t value = hdf5::ReadIntegerAttribute(group, names[i], path);
    if (value <= 0 || value > std::numeric_limits<std::int32_t>::max())
    {
      Fail(path + ": attribute '" + names[i] + "' is " + std::to_string(value) +
        ", not a positive 32-bit size");
    }
    *sizes[i] = std::int32_t(value);
  }
  const std::string problem = FindCameraProblem(camera);
  if (!problem.empty())
  {
    Fail(path + ": " + problem);
  }
  return camera;
}

/// Checks a view's structure from metadata and lists it.
ViewInfo DescribeView(
  hid_t views, std::size_t step, std::size_t index, int version, ViewCoding& stored)
{
  stored.Predicted = version >= 2;
  const std::string path = layout::ViewPath(step, index);
  const Hdf5Handle group = hdf5::OpenGroup(views, layout::IndexName(index), path);
  ViewInfo info;
  info.Cam = ReadCamera(group.Get(), path);

  auto describe = [&](const char* name, bool required, hdf5::DatasetShape& shape)
  {
    const std::string datasetPath = path + "/" + name;
    if (!required && !hdf5::HasLink(group.Get(), name, datasetPath))
    {
      return false;
    }
    const Hdf5Handle dataset = hdf5::OpenDataset(group.Get(), name, datasetPath);
    shape = hdf5::DescribeDataset(dataset.Get(), datasetPath);
    if (std::string(name) == layout::DepthDataset)
    {
      const std::string encoding =
        hdf5::ReadStringAttribute(dataset.Get(), layout::EncodingAttribute, datasetPath);
      if (encoding == layout::Quantized16Encoding)
      {
        info.Depth = DepthStorage::Quantized16;
        hdf5::RequireUnsigned(shape, 1, 2, datasetPath, 2);
      }
      else if (encoding == layout::Float32Encoding)
      {
        info.Depth = DepthStorage::Float32;
        if (stored.Predicted)
        {
          // Residuals of the floats' bit patterns.
          hdf5::RequireUnsigned(shape, 1, 4, datasetPath, 4);
        }
        else
        {
          hdf5::RequireFloat(shape, 1, datasetPath, 4);
        }
      }
      else
      {
        Fail(datasetPath + ": unknown depth encoding '" + encoding + "' (expected '" +
          layout::Quantized16Encoding + "' or '" + layout::Float32Encoding + "')");
      }
    }
    return true;
  };

  hdf5::DatasetShape counts, depth, ids, normals, scalars;
  describe(layout::CountsDataset, true, counts);
  hdf5::RequireUnsigned(counts, 2, 4, path + "/" + layout::CountsDataset);
  if (counts.Dims[0] != hsize_t(info.Cam.Height) || counts.Dims[1] != hsize_t(info.Cam.Width))
  {
    Fail(path + "/" + layout::CountsDataset + ": is " + std::to_string(counts.Dims[0]) + " x " +
      std::to_string(counts.Dims[1]) + " pixels, not height x width = " +
      std::to_string(info.Cam.Height) + " x " + std::to_string(info.Cam.Width));
  }
  describe(layout::DepthDataset, true, depth);
  info.Fragments = depth.Elements;
  const std::string fragments = "depth holds";
  describe(layout::BranchIdsDataset, true, ids);
  hdf5::RequireUnsigned(ids, 1, 4, path + "/" + layout::BranchIdsDataset);
  RequireSameLength(ids, info.Fragments, path + "/" + layout::BranchIdsDataset, fragments);
  describe(layout::NormalsDataset, true, normals);
  hdf5::RequireUnsigned(normals, 1, 2, path + "/" + layout::NormalsDataset, 2);
  RequireSameLength(normals, info.Fragments, path + "/" + layout::NormalsDataset, fragments);
  info.HasScalars = describe(layout::ScalarsDataset, false, scalars);
  if (info.HasScalars)
  {
    hdf5::RequireFloat(scalars, 1, path + "/" + layout::ScalarsDataset, 4);
    RequireSameLength(scalars, info.Fragments, path + "/" + layout::ScalarsDataset, fragments);
  }
  if (stored.Predicted)
  {
    stored.DepthInLayers = ReadPredictedOrder(group.Get(), layout::DepthDataset, path);
    stored.NormalsInLayers = ReadPredictedOrder(group.Get(), layout::NormalsDataset, path);
  }
  return info;
}

/// Checks a time step's structure from metadata and lists it.
TimeStepInfo DescribeTimeStep(
  hid_t timeSteps, std::size_t step, int version, std::vector<ViewCoding>& codings)
{
  const std::string path = layout::TimeStepPath(step);
  const Hdf5Handle group = hdf5::OpenGroup(timeSteps, layout::IndexName(step), path);
  TimeStepInfo info;
  info.Time = hdf5::ReadDoubleAttribute(group.Get(), layout::TimeAttribute, path);
  if (!std::isfinite(info.Time))
  {
    Fail(path + ": time is NaN or infinite");
  }

  const std::string branchesPath = path + "/" + layout::BranchesGroup;
  const Hdf5Handle branches = hdf5::OpenGroup(group.Get(), layout::BranchesGroup, branchesPath);
  std::vector<std::pair<const char*, bool>> columns; // name, integer
  for (const auto& column : layout::BranchIntegers)
  {
    columns.emplace_back(column.Name, true);
  }
  columns.emplace_back(layout::BranchDepthColumn, true);
  for (const auto& column : layout::BranchReals)
  {
    columns.emplace_back(column.Name, false);
  }
  for (std::size_t c = 0; c < columns.size(); ++c)
  {
    const std::string columnPath = branchesPath + "/" + columns[c].first;
    const Hdf5Handle dataset = hdf5::OpenDataset(branches.Get(), columns[c].first, columnPath);
    const hdf5::DatasetShape shape = hdf5::DescribeDataset(dataset.Get(), columnPath);
    if (columns[c].second)
    {
      hdf5::RequireUnsigned(shape, 1, 8, columnPath);
    }
    else
    {
      hdf5::RequireFloat(shape, 1, columnPath, 8);
    }
    if (c == 0)
    {
      info.BranchCount = shape.Elements;
    }
    RequireSameLength(
      shape, info.BranchCount, columnPath, std::string(columns[0].first) + " holds");
  }

  const std::string viewsPath = path + "/" + layout::ViewsGroup;
  const Hdf5Handle views = hdf5::OpenGroup(group.Get(), layout::ViewsGroup, viewsPath);
  const std::uint64_t viewCount = hdf5::LinkCount(views.Get(), viewsPath);
  for (std::size_t v = 0; v < viewCount; ++v)
  {
    codings.emplace_back();
    info.Views.push_back(DescribeView(views.Get(), step, v, version, codings.back()));
  }
  return info;
}
} // namespace

struct LdiBundleReader::Internals
{
  std::string Path;
  int Version = 0;
  std::string Creator;
  Hdf5Handle File;
  std::vector<TimeStepInfo> Steps;
  std::vector<std::vector<ViewCoding>> Codings; ///< per step and view

  /// Runs f with HDF5 quiet; its runtime errors get the file name.
  template <typename F>
  auto Guard(F&& f) const -> decltype(f())
  {
    const Hdf5Scope scope;
    try
    {
      return f();
    }
    catch (const std::runtime_error& error)
    {
      throw std::runtime_error("LDI bundle '" + this->Path + "': " + error.what());
    }
  }

  void Open()
  {
    std::error_code error;
    if (!std::filesystem::exists(this->Path, error))
    {
      throw std::runtime_error("no such file");
    }
    if (!std::filesystem::is_regular_file(this->Path, error))
    {
      throw std::runtime_error("is not a regular file");
    }
    const htri_t isHdf5 = H5Fis_hdf5(this->Path.c_str());
    if (isHdf5 < 0)
    {
      Fail("cannot be read");
    }
    if (isHdf5 == 0)
    {
      throw std::runtime_error("is not an HDF5 file");
    }
    const Hdf5Handle access = hdf5::CreateFileAccess(false);
    this->File.Reset(H5Fopen(this->Path.c_str(), H5F_ACC_RDONLY, access.Get()));
    if (!this->File)
    {
      Fail("cannot open the HDF5 file (truncated or corrupt)");
    }
    const hid_t root = this->File.Get();
    if (!hdf5::HasAttribute(root, layout::VersionAttribute, "/"))
    {
      Fail(std::string("not a RaySuite LDI bundle: root attribute '") + layout::VersionAttribute +
        "' is missing");
    }
    const std::int64_t version = hdf5::ReadIntegerAttribute(root, layout::VersionAttribute, "/");
    if (version < layout::OldestFormatVersion || version > layout::FormatVersion)
    {
      Fail("format version " + std::to_string(version) + " is not supported (this reader reads " +
        std::to_string(layout::OldestFormatVersion) + " to " +
        std::to_string(layout::FormatVersion) + ")");
    }
    this->Version = int(version);
    if (hdf5::HasAttribute(root, layout::CreatorAttribute, "/"))
    {
      this->Creator = hdf5::ReadStringAttribute(root, layout::CreatorAttribute, "/");
    }
    const std::string path = std::string("/") + layout::TimeStepsGroup;
    const Hdf5Handle timeSteps = hdf5::OpenGroup(root, layout::TimeStepsGroup, path);
    const std::uint64_t count = hdf5::LinkCount(timeSteps.Get(), path);
    for (std::size_t s = 0; s < count; ++s)
    {
      this->Codings.emplace_back();
      this->Steps.push_back(
        DescribeTimeStep(timeSteps.Get(), s, this->Version, this->Codings.back()));
    }
  }

  const TimeStepInfo& Step(std::size_t step) const
  {
    if (step >= this->Steps.size())
    {
      throw std::out_of_range("LDI bundle '" + this->Path + "': time step " + std::to_string(step) +
        " requested, the file has " + std::to_string(this->Steps.size()));
    }
    return this->Steps[step];
  }

  Hdf5Handle OpenStepGroup(std::size_t step, const char* member, std::string& path) const
  {
    const Hdf5Handle group =
      hdf5::OpenGroup(this->File.Get(), layout::TimeStepPath(step), layout::TimeStepPath(step));
    path = layout::TimeStepPath(step) + "/" + member;
    return hdf5::OpenGroup(group.Get(), member, path);
  }
};

LdiBundleReader::LdiBundleReader(const std::string& path)
  : Impl(std::make_unique<Internals>())
{
  this->Impl->Path = path;
  this->Impl->Guard([this] { this->Impl->Open(); });
}

LdiBundleReader::~LdiBundleReader() = default;
LdiBundleReader::LdiBundleReader(LdiBundleReader&&) noexcept = default;
LdiBundleReader& LdiBundleReader::operator=(LdiBundleReader&&) noexcept = default;

const std::string& LdiBundleReader::GetPath() const
{
  return this->Impl->Path;
}

int LdiBundleReader::GetFormatVersion() const
{
  return this->Impl->Version;
}

const std::string& LdiBundleReader::GetCreator() const
{
  return this->Impl->Creator;
}

std::size_t LdiBundleReader::GetNumberOfTimeSteps() const
{
  return this->Impl->Steps.size();
}

std::vector<double> LdiBundleReader::GetTimes() const
{
  std::vector<double> times;
  for (const TimeStepInfo& step : this->Impl->Steps)
  {
    times.push_back(step.Time);
  }
  return times;
}

const TimeStepInfo& LdiBundleReader::GetTimeStepInfo(std::size_t step) const
{
  return this->Impl->Step(step);
}

const std::vector<TimeStepInfo>& LdiBundleReader::GetTimeStepInfos() const
{
  return this->Impl->Steps;
}

std::vector<Branch> LdiBundleReader::ReadBranches(std::size_t step) const
{
  const Internals& d = *this->Impl;
  const std::uint64_t count = d.Step(step).BranchCount;
  return d.Guard(
    [&]
    {
      std::string path;
      const Hdf5Handle group = d.OpenStepGroup(step, layout::BranchesGroup, path);
      std::vector<Branch> branches(count);
      constexpr std::int64_t lowest = std::numeric_limits<std::int64_t>::min();
      constexpr std::int64_t highest = std::numeric_limits<std::int64_t>::max();
      for (const auto& column : layout::BranchIntegers)
      {
        const std::vector<std::int64_t> values =
          ReadSignedColumn(group.Get(), column.Name, path, count, lowest, highest);
        for (std::size_t i = 0; i < count; ++i)
        {
          branches[i].*column.Member = values[i];
        }
      }
      const std::vector<std::int64_t> depths =
        ReadSignedColumn(group.Get(), layout::BranchDepthColumn, path, count,
          std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max());
      for (std::size_t i = 0; i < count; ++i)
      {
        branches[i].Depth = std::int32_t(depths[i]);
      }
      for (const auto& column : layout::BranchReals)
      {
        const std::vector<double> values =
          ReadColumn<double>(group.Get(), column.Name, path, H5T_NATIVE_DOUBLE, count);
        for (std::size_t i = 0; i < count; ++i)
        {
          branches[i].*column.Member = values[i];
        }
      }
      const std::string problem = FindBranchProblem(branches);
      if (!problem.empty())
      {
        Fail(path + ": " + problem);
      }
      return branches;
    });
}

View LdiBundleReader::ReadView(std::size_t step, std::size_t view) const
{
  const Internals& d = *this->Impl;
  const TimeStepInfo& stepInfo = d.Step(step);
  if (view >= stepInfo.Views.size())
  {
    throw std::out_of_range("LDI bundle '" + d.Path + "': view " + std::to_string(view) +
      " of time step " + std::to_string(step) + " requested, it has " +
      std::to_string(stepInfo.Views.size()));
  }
  const ViewInfo& info = stepInfo.Views[view];
  const ViewCoding& stored = d.Codings[step][view];
  return d.Guard(
    [&]
    {
      std::string viewsPath;
      const Hdf5Handle views = d.OpenStepGroup(step, layout::ViewsGroup, viewsPath);
      const std::string path = layout::ViewPath(step, view);
      const Hdf5Handle group = hdf5::OpenGroup(views.Get(), layout::IndexName(view), path);
      View result;
      result.Cam = info.Cam;
      const std::uint64_t pixels = std::uint64_t(info.Cam.Width) * std::uint64_t(info.Cam.Height);
      result.Counts = ReadColumn<std::uint32_t>(
        group.Get(), layout::CountsDataset, path, H5T_NATIVE_UINT32, pixels);
      std::uint64_t sum = 0;
      for (const std::uint32_t c : result.Counts)
      {
        sum += c;
      }
      if (sum != info.Fragments)
      {
        Fail(path + "/" + layout::CountsDataset + ": counts sum to " + std::to_string(sum) +
          " fragments but the fragment arrays hold " + std::to_string(info.Fragments));
      }
      const std::uint64_t n = info.Fragments;
      result.BranchIds = ReadColumn<std::uint32_t>(
        group.Get(), layout::BranchIdsDataset, path, H5T_NATIVE_UINT32, n);
      result.Normals =
        ReadColumn<std::uint16_t>(group.Get(), layout::NormalsDataset, path, H5T_NATIVE_UINT16, n);
      const coding::FragmentGrid grid{ result.Counts, result.BranchIds,
        std::uint64_t(info.Cam.Width), std::uint64_t(info.Cam.Height) };
      coding::ResidualOrder order;
      order.Depth =
        stored.DepthInLayers ? coding::FragmentOrder::Layer : coding::FragmentOrder::Pixel;
      order.Normals =
        stored.NormalsInLayers ? coding::FragmentOrder::Layer : coding::FragmentOrder::Pixel;
      if (info.Depth == DepthStorage::Quantized16)
      {
        std::vector<std::uint16_t> q =
          ReadColumn<std::uint16_t>(group.Get(), layout::DepthDataset, path, H5T_NATIVE_UINT16, n);
        if (stored.Predicted)
        {
          const std::vector<std::uint16_t> residuals = std::move(q);
          const std::vector<std::uint16_t> normalResiduals = std::move(result.Normals);
          coding::FromResiduals(grid, residuals, normalResiduals, order, q, result.Normals);
        }
        result.Depth.resize(q.size());
        for (std::size_t i = 0; i < q.size(); ++i)
        {
          result.Depth[i] = DequantizeDepth(q[i], info.Cam.Near, info.Cam.Far);
        }
      }
      else if (stored.Predicted)
      {
        const std::vector<std::uint32_t> residuals =
          ReadColumn<std::uint32_t>(group.Get(), layout::DepthDataset, path, H5T_NATIVE_UINT32, n);
        const std::vector<std::uint16_t> normalResiduals = std::move(result.Normals);
        std::vector<std::uint32_t> bits;
        coding::FromResiduals(grid, residuals, normalResiduals, order, bits, result.Normals);
        result.Depth.resize(bits.size());
        if (!bits.empty())
        {
          std::memcpy(result.Depth.data(), bits.data(), 4 * bits.size());
        }
      }
      else
      {
        result.Depth =
          ReadColumn<float>(group.Get(), layout::DepthDataset, path, H5T_NATIVE_FLOAT, n);
      }
      if (info.HasScalars)
      {
        result.Scalars =
          ReadColumn<float>(group.Get(), layout::ScalarsDataset, path, H5T_NATIVE_FLOAT, n);
      }
      const std::string problem = FindViewProblem(result, stepInfo.BranchCount);
      if (!problem.empty())
      {
        Fail(path + ": " + problem);
      }
      return result;
    });
}

TimeStep LdiBundleReader::ReadTimeStep(std::size_t step) const
{
  TimeStep result;
  result.Time = this->Impl->Step(step).Time;
  result.Branches = this->ReadBranches(step);
  for (std::size_t v = 0; v < this->Impl->Steps[step].Views.size(); ++v)
  {
    result.Views.push_back(this->ReadView(step, v));
  }
  return result;
}

} // namespace raysuite::ldi
