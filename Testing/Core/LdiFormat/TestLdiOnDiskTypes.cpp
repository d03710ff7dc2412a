// SPDX-License-Identifier: BSD-3-Clause
// What lands on disk, seen through the HDF5 C API: integers in the smallest
// unsigned type that holds their maximum (thesis 4.6: up to 256 branches,
// branch ids in one byte), every dataset chunked with shuffle + deflate and
// a checksum, the root attributes, version 2's prediction attributes (and
// version 1's files without them).
#include "Hdf5Handle.h"
#include "LdiBundleLayout.h"
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiTestData.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using namespace raysuite::ldi;
using raysuite::hdf5::Hdf5Handle;
using raysuite::ldi::testing::MakeBranches;
using raysuite::ldi::testing::MakeCamera;
using raysuite::ldi::testing::ScratchDirectory;

struct StoredType
{
  H5T_class_t Class = H5T_NO_CLASS;
  std::size_t Size = 0;
  bool Signed = false;
  int Rank = -1;
};

StoredType TypeOf(const std::string& file, const std::string& dataset)
{
  const Hdf5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const Hdf5Handle d(f ? H5Dopen2(f.Get(), dataset.c_str(), H5P_DEFAULT) : H5I_INVALID_HID);
  if (!d)
  {
    ADD_FAILURE() << "no dataset " << dataset;
    return {};
  }
  const Hdf5Handle type(H5Dget_type(d.Get()));
  const Hdf5Handle space(H5Dget_space(d.Get()));
  StoredType t;
  t.Class = H5Tget_class(type.Get());
  t.Size = H5Tget_size(type.Get());
  t.Signed = t.Class == H5T_INTEGER && H5Tget_sign(type.Get()) != H5T_SGN_NONE;
  t.Rank = H5Sget_simple_extent_ndims(space.Get());
  return t;
}

/// Bytes of the unsigned integer type of a dataset (0 if it is not one).
std::size_t UnsignedBytes(const std::string& file, const std::string& dataset)
{
  const StoredType t = TypeOf(file, dataset);
  return t.Class == H5T_INTEGER && !t.Signed ? t.Size : 0;
}

std::size_t BytesFor(std::uint64_t maxValue)
{
  return maxValue < 256 ? 1 : maxValue < 65536 ? 2 : maxValue < (std::uint64_t(1) << 32) ? 4 : 8;
}

std::string ViewDataset(const char* name)
{
  return layout::ViewPath(0, 0) + "/" + name;
}

/// A 1x1 view whose single pixel holds `layers` fragments, the last of
/// which names the last branch.
TimeStep OnePixelStep(std::size_t branches, std::uint32_t layers)
{
  TimeStep step;
  step.Time = 0.0;
  step.Branches = MakeBranches(branches);
  View view;
  view.Cam = MakeCamera(1, 1);
  view.Counts = { layers };
  view.Depth.assign(layers, 5.0f);
  view.BranchIds.assign(layers, 0);
  view.BranchIds.back() = std::uint32_t(branches - 1);
  view.Normals.assign(layers, 0);
  step.Views.push_back(view);
  return step;
}

std::string WriteOne(const ScratchDirectory& scratch, const TimeStep& step, const std::string& name,
  WriteOptions options = {})
{
  const std::string file = scratch.File(name);
  LdiBundleWriter writer(file, options);
  writer.AppendTimeStep(step);
  return file;
}

TEST(LdiOnDiskTypes, BranchIdsTakeTheSmallestType)
{
  const ScratchDirectory scratch("branch-types");
  const struct
  {
    std::size_t Branches;
    std::size_t Bytes;
  } cases[] = { { 255, 1 }, { 256, 1 }, { 257, 2 }, { 65536, 2 }, { 65537, 4 } };
  for (const auto& c : cases)
  {
    const TimeStep step = OnePixelStep(c.Branches, 2);
    const std::string file = WriteOne(scratch, step, std::to_string(c.Branches) + ".h5");
    EXPECT_EQ(UnsignedBytes(file, ViewDataset(layout::BranchIdsDataset)), c.Bytes)
      << c.Branches << " branches";
    // The branch columns shrink alike: parent shifted by one for the
    // root's -1, vertex ids below 100000, volumes below 5001.
    const std::string branches = layout::TimeStepPath(0) + "/" + layout::BranchesGroup + "/";
    std::int64_t maxParent = -1;
    for (const Branch& b : step.Branches)
    {
      maxParent = std::max(maxParent, b.Parent);
    }
    EXPECT_EQ(UnsignedBytes(file, branches + "parent"), BytesFor(std::uint64_t(maxParent + 1)));
    EXPECT_EQ(UnsignedBytes(file, branches + "extremum_vertex"), 4u);
    EXPECT_EQ(UnsignedBytes(file, branches + "volume"), 2u);
    EXPECT_EQ(TypeOf(file, branches + "persistence").Class, H5T_FLOAT);
    const View read = LdiBundleReader(file).ReadView(0, 0);
    EXPECT_EQ(read.BranchIds.back(), c.Branches - 1);
  }
}

TEST(LdiOnDiskTypes, LayerCountsTakeTheSmallestType)
{
  const ScratchDirectory scratch("count-types");
  const struct
  {
    std::uint32_t Layers;
    std::size_t Bytes;
  } cases[] = { { 0, 1 }, { 255, 1 }, { 256, 2 }, { 65535, 2 }, { 65536, 4 } };
  for (const auto& c : cases)
  {
    TimeStep step = OnePixelStep(3, 1);
    View& view = step.Views[0];
    view.Counts = { c.Layers };
    view.Depth.assign(c.Layers, 4.0f);
    view.BranchIds.assign(c.Layers, 2);
    view.Normals.assign(c.Layers, 7);
    const std::string file = WriteOne(scratch, step, std::to_string(c.Layers) + ".h5");
    const StoredType counts = TypeOf(file, ViewDataset(layout::CountsDataset));
    EXPECT_EQ(counts.Rank, 2);
    EXPECT_EQ(UnsignedBytes(file, ViewDataset(layout::CountsDataset)), c.Bytes) << c.Layers;
    EXPECT_EQ(LdiBundleReader(file).ReadView(0, 0).Counts[0], c.Layers);
  }
}

TEST(LdiOnDiskTypes, WideIntegersAndFragmentTypes)
{
  const ScratchDirectory scratch("wide");
  TimeStep step = OnePixelStep(4, 3);
  step.Branches[2].Volume = std::int64_t(5) << 30; // above 2^32
  step.Views[0].Scalars = { 1.0f, 2.0f, 3.0f };
  const std::string branches = layout::TimeStepPath(0) + "/" + layout::BranchesGroup + "/";

  const std::string quantized = WriteOne(scratch, step, "q.h5");
  EXPECT_EQ(UnsignedBytes(quantized, branches + "volume"), 8u);
  EXPECT_EQ(UnsignedBytes(quantized, ViewDataset(layout::DepthDataset)), 2u);
  EXPECT_EQ(UnsignedBytes(quantized, ViewDataset(layout::NormalsDataset)), 2u);
  const StoredType scalars = TypeOf(quantized, ViewDataset(layout::ScalarsDataset));
  EXPECT_EQ(scalars.Class, H5T_FLOAT);
  EXPECT_EQ(scalars.Size, 4u);

  // Version 2 stores float32 depth as residuals of the floats' bit
  // patterns (4-byte unsigned), version 1 the floats.
  const std::string floats =
    WriteOne(scratch, step, "f.h5", WriteOptions{ DepthStorage::Float32, 6 });
  EXPECT_EQ(UnsignedBytes(floats, ViewDataset(layout::DepthDataset)), 4u);
  EXPECT_EQ(TypeOf(floats, ViewDataset(layout::DepthDataset)).Rank, 1);
  const std::string version1 =
    WriteOne(scratch, step, "f1.h5", WriteOptions{ DepthStorage::Float32, 6, 1 });
  const StoredType depth = TypeOf(version1, ViewDataset(layout::DepthDataset));
  EXPECT_EQ(depth.Class, H5T_FLOAT);
  EXPECT_EQ(depth.Size, 4u);
  EXPECT_EQ(depth.Rank, 1);
  EXPECT_EQ(UnsignedBytes(version1, ViewDataset(layout::NormalsDataset)), 2u);
}

TEST(LdiOnDiskTypes, EveryDatasetIsChunkedShuffledDeflatedAndChecksummed)
{
  const ScratchDirectory scratch("filters");
  TimeStep step = OnePixelStep(20, 4);
  step.Views[0].Scalars.assign(4, 0.5f);
  const std::string file = WriteOne(scratch, step, "filters.h5");
  const Hdf5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  std::vector<std::string> datasets;
  for (const char* name : { layout::CountsDataset, layout::DepthDataset, layout::BranchIdsDataset,
         layout::NormalsDataset, layout::ScalarsDataset })
  {
    datasets.push_back(ViewDataset(name));
  }
  for (const auto& column : layout::BranchReals)
  {
    datasets.push_back(layout::TimeStepPath(0) + "/branches/" + column.Name);
  }
  datasets.push_back(layout::TimeStepPath(0) + "/branches/parent");
  for (const std::string& name : datasets)
  {
    const Hdf5Handle d(H5Dopen2(f.Get(), name.c_str(), H5P_DEFAULT));
    ASSERT_TRUE(d) << name;
    const Hdf5Handle plist(H5Dget_create_plist(d.Get()));
    EXPECT_EQ(H5Pget_layout(plist.Get()), H5D_CHUNKED) << name;
    std::vector<H5Z_filter_t> filters;
    unsigned deflateLevel = 0;
    for (int i = 0; i < H5Pget_nfilters(plist.Get()); ++i)
    {
      unsigned flags = 0, config = 0;
      std::size_t count = 1;
      unsigned values[1] = { 0 };
      char text[64];
      filters.push_back(H5Pget_filter2(
        plist.Get(), unsigned(i), &flags, &count, values, sizeof(text), text, &config));
      if (filters.back() == H5Z_FILTER_DEFLATE)
      {
        deflateLevel = values[0];
      }
    }
    EXPECT_EQ(filters,
      (std::vector<H5Z_filter_t>{ H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE, H5Z_FILTER_FLETCHER32 }))
      << name;
    EXPECT_EQ(deflateLevel, 6u) << name;
  }
}

/// A string attribute of a dataset ("" if absent).
std::string TextAttribute(const std::string& file, const std::string& dataset, const char* name)
{
  const Hdf5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const Hdf5Handle d(f ? H5Dopen2(f.Get(), dataset.c_str(), H5P_DEFAULT) : H5I_INVALID_HID);
  if (!d || H5Aexists(d.Get(), name) <= 0)
  {
    return {};
  }
  const Hdf5Handle a(H5Aopen(d.Get(), name, H5P_DEFAULT));
  const Hdf5Handle type(H5Aget_type(a.Get()));
  std::string text(H5Tget_size(type.Get()), '\0');
  EXPECT_GE(H5Aread(a.Get(), type.Get(), text.data()), 0) << dataset << " " << name;
  return text.c_str();
}

TEST(LdiOnDiskTypes, Version2PredictsDepthAndNormalsOnly)
{
  const ScratchDirectory scratch("coding");
  TimeStep step = OnePixelStep(5, 4);
  step.Views[0].Scalars.assign(4, 0.25f);
  const std::string quantized = WriteOne(scratch, step, "q.h5");
  const std::string floats =
    WriteOne(scratch, step, "f.h5", WriteOptions{ DepthStorage::Float32, 6 });
  const std::string depth = ViewDataset(layout::DepthDataset);
  const std::string normals = ViewDataset(layout::NormalsDataset);
  for (const std::string& file : { quantized, floats })
  {
    EXPECT_EQ(TextAttribute(file, depth, layout::PredictionAttribute), "neighbours");
    EXPECT_EQ(TextAttribute(file, normals, layout::PredictionAttribute), "neighbours");
    EXPECT_EQ(TextAttribute(file, normals, layout::OrderAttribute), "layer");
    // Counts, branch ids and scalars are stored as they are.
    for (const char* plain :
      { layout::CountsDataset, layout::BranchIdsDataset, layout::ScalarsDataset })
    {
      EXPECT_EQ(TextAttribute(file, ViewDataset(plain), layout::PredictionAttribute), "") << plain;
      EXPECT_EQ(TextAttribute(file, ViewDataset(plain), layout::OrderAttribute), "") << plain;
    }
  }
  // Quantized residuals compress best in layer-major order, float ones in
  // pixel order (Documentation/LdiBundleFormat.md, "Sizes").
  EXPECT_EQ(TextAttribute(quantized, depth, layout::OrderAttribute), "layer");
  EXPECT_EQ(TextAttribute(quantized, depth, layout::EncodingAttribute), "quantized16");
  EXPECT_EQ(TextAttribute(floats, depth, layout::OrderAttribute), "pixel");
  EXPECT_EQ(TextAttribute(floats, depth, layout::EncodingAttribute), "float32");
  // Version 1 has neither attribute.
  const std::string version1 =
    WriteOne(scratch, step, "v1.h5", WriteOptions{ DepthStorage::Quantized16, 6, 1 });
  EXPECT_EQ(TextAttribute(version1, depth, layout::PredictionAttribute), "");
  EXPECT_EQ(TextAttribute(version1, normals, layout::OrderAttribute), "");
  EXPECT_EQ(TextAttribute(version1, depth, layout::EncodingAttribute), "quantized16");
}

/// The root attribute raysuite_ldi_format_version of a file (-1 if absent).
int StoredVersion(const std::string& file)
{
  const Hdf5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const Hdf5Handle version(
    f ? H5Aopen(f.Get(), layout::VersionAttribute, H5P_DEFAULT) : H5I_INVALID_HID);
  const Hdf5Handle type(version ? H5Aget_type(version.Get()) : H5I_INVALID_HID);
  int value = -1;
  if (!type || H5Tget_class(type.Get()) != H5T_INTEGER ||
    H5Aread(version.Get(), H5T_NATIVE_INT, &value) < 0)
  {
    ADD_FAILURE() << file << ": no integer version attribute";
  }
  return value;
}

TEST(LdiOnDiskTypes, RootAttributes)
{
  const ScratchDirectory scratch("root");
  const std::string file = scratch.File("root.h5");
  LdiBundleWriter(file).Close();
  EXPECT_EQ(StoredVersion(file), 2);
  const std::string version1 = scratch.File("root1.h5");
  LdiBundleWriter(version1, WriteOptions{ DepthStorage::Quantized16, 6, 1 }).Close();
  EXPECT_EQ(StoredVersion(version1), 1);
  const Hdf5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const Hdf5Handle creator(H5Aopen(f.Get(), layout::CreatorAttribute, H5P_DEFAULT));
  ASSERT_TRUE(creator);
  const Hdf5Handle creatorType(H5Aget_type(creator.Get()));
  EXPECT_EQ(H5Tget_class(creatorType.Get()), H5T_STRING);
  EXPECT_GT(H5Lexists(f.Get(), layout::TimeStepsGroup, H5P_DEFAULT), 0);
}

} // namespace
