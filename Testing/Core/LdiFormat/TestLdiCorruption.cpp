// SPDX-License-Identifier: BSD-3-Clause
// Broken bundles are refused with a std::runtime_error that names the file
// and what is wrong, never read out of bounds: files that are not HDF5,
// random bytes, truncations, flipped bytes, and valid files edited with the
// HDF5 C API to break one rule of the format each.
#include "Hdf5Handle.h"
#include "LdiBundleLayout.h"
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiFragmentCoding.h"
#include "LdiTestData.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <tuple>

namespace
{
using namespace raysuite::ldi;
using raysuite::hdf5::Hdf5Handle;
using raysuite::ldi::testing::MakeTimeStep;
using raysuite::ldi::testing::ScratchDirectory;
using ::testing::HasSubstr;

/// Lists and reads everything in a bundle; returns the error message, or
/// an empty string (and a test failure) if the file was accepted.
std::string Rejection(const std::string& file, bool expectRejected = true)
{
  std::string message;
  try
  {
    const LdiBundleReader reader(file);
    for (std::size_t s = 0; s < reader.GetNumberOfTimeSteps(); ++s)
    {
      reader.ReadTimeStep(s);
    }
  }
  catch (const std::runtime_error& error)
  {
    message = error.what();
  }
  // Every handle closed on every path: HDF5 holds no file open.
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << file << ": " << message;
  if (!message.empty())
  {
    return message;
  }
  if (expectRejected)
  {
    ADD_FAILURE() << file << " was accepted";
  }
  return {};
}

std::vector<char> ReadBytes(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& file, const char* data, std::size_t size)
{
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(data, std::streamsize(size));
}

class LdiCorruption : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    this->Scratch = std::make_unique<ScratchDirectory>(std::string("corrupt-") + test->name());
    this->File = this->WriteValid("bundle.h5", DepthStorage::Quantized16);
  }

  std::string WriteValid(const std::string& name, DepthStorage storage, int version = 2) const
  {
    const std::string file = this->Scratch->File(name);
    LdiBundleWriter writer(file, WriteOptions{ storage, 6, version });
    writer.AppendTimeStep(FirstStep());
    writer.AppendTimeStep(MakeTimeStep(1.0, 12, { { 3, 3 } }, 22));
    return file;
  }

  /// The first time step WriteValid writes.
  static TimeStep FirstStep() { return MakeTimeStep(0.0, 40, { { 6, 5 }, { 4, 4 } }, 21); }

  /// Opens the file read-write and lets edit change it.
  template <typename F>
  void Edit(F&& edit, const std::string& file = {}) const
  {
    const std::string& target = file.empty() ? this->File : file;
    const Hdf5Handle f(H5Fopen(target.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_TRUE(f) << target;
    edit(f.Get());
  }

  void ExpectRejected(const std::string& what, const std::string& file = {}) const
  {
    const std::string& target = file.empty() ? this->File : file;
    const std::string message = Rejection(target);
    EXPECT_THAT(message, HasSubstr("LDI bundle '" + target + "'"));
    EXPECT_THAT(message, HasSubstr(what));
  }

  std::unique_ptr<ScratchDirectory> Scratch;
  std::string File;
};

// ---- HDF5 edits --------------------------------------------------------------

const std::string View0 = layout::ViewPath(0, 0);
const std::string Branches0 = layout::TimeStepPath(0) + "/" + layout::BranchesGroup;

void Delete(hid_t file, const std::string& path)
{
  ASSERT_GE(H5Ldelete(file, path.c_str(), H5P_DEFAULT), 0) << path;
}

void DeleteAttribute(hid_t file, const std::string& object, const char* name)
{
  ASSERT_GE(H5Adelete_by_name(file, object.c_str(), name, H5P_DEFAULT), 0) << object << name;
}

template <typename T>
void SetAttribute(hid_t file, const std::string& object, const char* name, hid_t type,
  const T* values, hsize_t count = 0)
{
  if (H5Aexists_by_name(file, object.c_str(), name, H5P_DEFAULT) > 0)
  {
    DeleteAttribute(file, object, name);
  }
  const Hdf5Handle o(H5Oopen(file, object.c_str(), H5P_DEFAULT));
  const Hdf5Handle space(count ? H5Screate_simple(1, &count, nullptr) : H5Screate(H5S_SCALAR));
  const Hdf5Handle a(H5Acreate2(o.Get(), name, type, space.Get(), H5P_DEFAULT, H5P_DEFAULT));
  ASSERT_TRUE(a) << object << " " << name;
  ASSERT_GE(H5Awrite(a.Get(), type, values), 0);
}

void SetStringAttribute(
  hid_t file, const std::string& object, const char* name, const std::string& text)
{
  const Hdf5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.Get(), text.size() + 1);
  SetAttribute(file, object, name, type.Get(), text.c_str());
}

/// Number of elements of a dataset.
hsize_t ElementCount(hid_t file, const std::string& path)
{
  const Hdf5Handle d(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  const Hdf5Handle space(d ? H5Dget_space(d.Get()) : H5I_INVALID_HID);
  return space ? hsize_t(H5Sget_simple_extent_npoints(space.Get())) : 0;
}

/// Replaces a dataset by a contiguous one of another type or shape.
void Replace(hid_t file, const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
  const void* data)
{
  Delete(file, path);
  const Hdf5Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  const Hdf5Handle d(
    H5Dcreate2(file, path.c_str(), type, space.Get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  ASSERT_TRUE(d) << path;
  if (data)
  {
    ASSERT_GE(H5Dwrite(d.Get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  }
}

/// Replaces View0's depth by a contiguous dataset of another type, with
/// the given encoding.
void ReplaceDepth(hid_t file, hid_t type, const void* data, const char* encoding)
{
  const std::string depth = View0 + "/" + layout::DepthDataset;
  const hsize_t n = ElementCount(file, depth);
  Replace(file, depth, type, { n }, data);
  SetStringAttribute(file, depth, layout::EncodingAttribute, encoding);
}

/// Reads a dataset as T (memType), lets change edit the values, writes them back.
template <typename T, typename F>
void Rewrite(hid_t file, const std::string& path, hid_t memType, F&& change)
{
  const Hdf5Handle d(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  ASSERT_TRUE(d) << path;
  const Hdf5Handle space(H5Dget_space(d.Get()));
  std::vector<T> values(std::size_t(H5Sget_simple_extent_npoints(space.Get())));
  ASSERT_GE(H5Dread(d.Get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  change(values);
  ASSERT_GE(H5Dwrite(d.Get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
}

// ---- not a bundle ------------------------------------------------------------

TEST_F(LdiCorruption, MissingFileAndDirectory)
{
  ExpectRejected("no such file", this->Scratch->File("absent.h5"));
  ExpectRejected("is not a regular file", this->Scratch->Path.string());
}

TEST_F(LdiCorruption, TextFileIsNotHdf5)
{
  const std::string file = this->Scratch->File("text.h5");
  const std::string text = "time,view\n0,0\n";
  WriteBytes(file, text.data(), text.size());
  ExpectRejected("is not an HDF5 file", file);
  WriteBytes(file, "", 0);
  ExpectRejected("is not an HDF5 file", file);
}

TEST_F(LdiCorruption, RandomBytes)
{
  std::mt19937 rng(7);
  std::vector<char> bytes(8192);
  for (char& b : bytes)
  {
    b = char(rng());
  }
  const std::string file = this->Scratch->File("random.h5");
  WriteBytes(file, bytes.data(), bytes.size());
  ExpectRejected("is not an HDF5 file", file);
  // Random bytes behind a valid HDF5 signature and superblock start.
  const std::vector<char> valid = ReadBytes(this->File);
  std::copy(valid.begin(), valid.begin() + 16, bytes.begin());
  WriteBytes(file, bytes.data(), bytes.size());
  ExpectRejected("cannot open the HDF5 file", file);
}

TEST_F(LdiCorruption, PlainHdf5FileIsNotABundle)
{
  const std::string file = this->Scratch->File("plain.h5");
  {
    const Hdf5Handle f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    ASSERT_TRUE(f);
  }
  ExpectRejected(
    "not a RaySuite LDI bundle: root attribute 'raysuite_ldi_format_version' is missing", file);
}

TEST_F(LdiCorruption, WrongOrMissingVersion)
{
  for (const int version : { 0, 3, -1 })
  {
    this->Edit(
      [&](hid_t f) { SetAttribute(f, "/", layout::VersionAttribute, H5T_NATIVE_INT, &version); });
    ExpectRejected(
      "format version " + std::to_string(version) + " is not supported (this reader reads 1 to 2)");
  }
  const double one = 1.0;
  this->Edit(
    [&](hid_t f) { SetAttribute(f, "/", layout::VersionAttribute, H5T_NATIVE_DOUBLE, &one); });
  ExpectRejected("attribute 'raysuite_ldi_format_version' is not an integer");
  this->Edit([&](hid_t f) { DeleteAttribute(f, "/", layout::VersionAttribute); });
  ExpectRejected("root attribute 'raysuite_ldi_format_version' is missing");
}

// ---- truncated and flipped bytes ---------------------------------------------

TEST_F(LdiCorruption, TruncatedFiles)
{
  const std::vector<char> bytes = ReadBytes(this->File);
  const std::string file = this->Scratch->File("truncated.h5");
  for (const double fraction : { 0.001, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99 })
  {
    const std::size_t size = std::size_t(fraction * double(bytes.size()));
    WriteBytes(file, bytes.data(), size);
    const std::string message = Rejection(file);
    EXPECT_THAT(message, HasSubstr("LDI bundle '" + file + "'")) << size;
  }
  WriteBytes(file, bytes.data(), bytes.size() - 1);
  ExpectRejected("truncated", file);
}

TEST_F(LdiCorruption, FlippedByteInCompressedDataFailsItsChecksum)
{
  const std::string depth = View0 + "/" + layout::DepthDataset;
  haddr_t address = 0;
  hsize_t size = 0;
  this->Edit(
    [&](hid_t f)
    {
      const Hdf5Handle d(H5Dopen2(f, depth.c_str(), H5P_DEFAULT));
      const Hdf5Handle space(H5Dget_space(d.Get()));
      hsize_t offset[1] = { 0 };
      unsigned mask = 0;
      ASSERT_GE(H5Dget_chunk_info(d.Get(), space.Get(), 0, offset, &mask, &address, &size), 0);
    });
  ASSERT_GT(size, 4u);
  std::vector<char> bytes = ReadBytes(this->File);
  bytes[address + size / 2] ^= 0x10;
  WriteBytes(this->File, bytes.data(), bytes.size());
  ExpectRejected(depth + ": cannot read the dataset's values");
}

TEST_F(LdiCorruption, FlippedBytesAnywhereAreRefusedOrHarmless)
{
  // One byte flipped at a time (the superblock and root object header
  // densely, then random places): the reader must refuse the file with a
  // runtime_error, or return data that passes all its checks (a flip in
  // unused heap space); it may not crash, hang or throw anything else.
  // (HDF5 1.10.8 itself leaks a little for a file whose metadata fails its
  // checksum and says "infinite loop closing library" at exit; harmless.)
  const std::vector<char> bytes = ReadBytes(this->File);
  const std::string file = this->Scratch->File("flipped.h5");
  std::vector<std::size_t> places;
  for (std::size_t at = 0; at < 512; at += 5)
  {
    places.push_back(at);
  }
  std::mt19937 rng(11);
  for (int i = 0; i < 150; ++i)
  {
    places.push_back(rng() % bytes.size());
  }
  int refused = 0, accepted = 0;
  for (const std::size_t at : places)
  {
    std::vector<char> flipped = bytes;
    flipped[at] = char(~flipped[at]);
    WriteBytes(file, flipped.data(), flipped.size());
    const std::string message = Rejection(file, false);
    if (message.empty())
    {
      ++accepted;
    }
    else
    {
      ++refused;
      EXPECT_THAT(message, HasSubstr("LDI bundle '" + file + "'"));
    }
  }
  EXPECT_GT(refused, 0);
  RecordProperty("refused", refused);
  RecordProperty("accepted", accepted);
}

// ---- structure ------------------------------------------------------------------

TEST_F(LdiCorruption, MissingDatasetsGroupsAndAttributes)
{
  const std::string normals = layout::ViewPath(0, 1) + "/" + layout::NormalsDataset;
  this->Edit([&](hid_t f) { Delete(f, normals); });
  ExpectRejected(normals + ": missing dataset");

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { Delete(f, Branches0 + "/persistence"); });
  ExpectRejected(Branches0 + "/persistence: missing dataset");

  this->File = this->WriteValid("c.h5", DepthStorage::Quantized16);
  const std::string views1 = layout::TimeStepPath(1) + "/" + layout::ViewsGroup;
  this->Edit([&](hid_t f) { Delete(f, views1); });
  ExpectRejected(views1 + ": missing group");

  this->File = this->WriteValid("d.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { DeleteAttribute(f, View0, "far"); });
  ExpectRejected(View0 + ": attribute 'far' missing");

  this->File = this->WriteValid("e.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { DeleteAttribute(f, View0 + "/depth", layout::EncodingAttribute); });
  ExpectRejected(View0 + "/depth: attribute 'encoding' missing");
}

TEST_F(LdiCorruption, TimeStepsOutOfSequence)
{
  this->Edit(
    [&](hid_t f)
    {
      ASSERT_GE(H5Lmove(f, layout::TimeStepPath(1).c_str(), f, "/timesteps/000007", H5P_DEFAULT,
                  H5P_DEFAULT),
        0);
    });
  ExpectRejected(layout::TimeStepPath(1) + ": missing group");
}

TEST_F(LdiCorruption, WrongDatasetTypes)
{
  const std::string ids = View0 + "/" + layout::BranchIdsDataset;
  std::vector<std::int32_t> signedIds(10000, 0);
  this->Edit(
    [&](hid_t f)
    {
      const hsize_t n = ElementCount(f, ids);
      Replace(f, ids, H5T_NATIVE_INT32, { n }, signedIds.data());
    });
  ExpectRejected(ids +
    ": expected a rank-1 at most 4-byte unsigned integer dataset, found a rank-1 signed 4-byte "
    "integer dataset");

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  const std::string depth = View0 + "/" + layout::DepthDataset;
  const std::vector<double> doubles(10000, 4.0);
  this->Edit([&](hid_t f)
    { ReplaceDepth(f, H5T_NATIVE_DOUBLE, doubles.data(), layout::Quantized16Encoding); });
  ExpectRejected(depth +
    ": expected a rank-1 2-byte unsigned integer dataset, found a rank-1 "
    "8-byte float dataset");

  this->File = this->WriteValid("c.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { SetStringAttribute(f, depth, layout::EncodingAttribute, "float16"); });
  ExpectRejected(depth + ": unknown depth encoding 'float16'");

  this->File = this->WriteValid("d.h5", DepthStorage::Quantized16);
  const std::string scalars = View0 + "/" + layout::ScalarsDataset;
  this->Edit(
    [&](hid_t f)
    {
      const Hdf5Handle type(H5Tcopy(H5T_C_S1));
      H5Tset_size(type.Get(), 4);
      Replace(f, scalars, type.Get(), { 3 }, "abcdefghijkl");
    });
  ExpectRejected(
    scalars + ": expected a rank-1 4-byte float dataset, found a rank-1 string dataset");
}

TEST_F(LdiCorruption, WrongRank)
{
  const std::string counts = View0 + "/" + layout::CountsDataset;
  const std::vector<std::uint8_t> flat(30, 0);
  this->Edit([&](hid_t f) { Replace(f, counts, H5T_NATIVE_UINT8, { 30 }, flat.data()); });
  ExpectRejected(counts +
    ": expected a rank-2 at most 4-byte unsigned integer dataset, found a "
    "rank-1 unsigned 1-byte integer dataset");
}

TEST_F(LdiCorruption, FragmentArraysOfDifferentLengths)
{
  const std::string normals = View0 + "/" + layout::NormalsDataset;
  std::uint64_t n = 0;
  this->Edit(
    [&](hid_t f)
    {
      n = ElementCount(f, normals);
      const std::vector<std::uint16_t> fewer(n - 1, 0);
      Replace(f, normals, H5T_NATIVE_UINT16, { n - 1 }, fewer.data());
    });
  ExpectRejected(
    normals + ": holds " + std::to_string(n - 1) + " values but depth holds " + std::to_string(n));

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  const std::vector<std::uint16_t> volumes(3, 1);
  this->Edit(
    [&](hid_t f) { Replace(f, Branches0 + "/volume", H5T_NATIVE_UINT16, { 3 }, volumes.data()); });
  ExpectRejected(Branches0 + "/volume: holds 3 values but id holds 40");
}

// ---- values -----------------------------------------------------------------------

TEST_F(LdiCorruption, CountsSumDisagreesWithFragments)
{
  this->Edit(
    [&](hid_t f)
    {
      Rewrite<std::uint32_t>(f, View0 + "/" + layout::CountsDataset, H5T_NATIVE_UINT32,
        [](std::vector<std::uint32_t>& counts) { counts[3] += 1; });
    });
  ExpectRejected(View0 + "/counts: counts sum to");
}

TEST_F(LdiCorruption, CountsNotWidthTimesHeight)
{
  const std::int32_t width = 7;
  this->Edit(
    [&](hid_t f) { SetAttribute(f, View0, layout::WidthAttribute, H5T_NATIVE_INT32, &width); });
  ExpectRejected(View0 + "/counts: is 5 x 6 pixels, not height x width = 5 x 7");
}

TEST_F(LdiCorruption, BranchIdNotBelowBranchCount)
{
  this->Edit(
    [&](hid_t f)
    {
      Rewrite<std::uint32_t>(f, View0 + "/" + layout::BranchIdsDataset, H5T_NATIVE_UINT32,
        [](std::vector<std::uint32_t>& ids) { ids.back() = 40; });
    });
  ExpectRejected(View0 + ": fragment ");
  ExpectRejected("has branch id 40, not below the 40 branches");
}

TEST_F(LdiCorruption, ParentOutOfRange)
{
  // Stored parents are shifted by one (value_offset -1): 7 is parent 6.
  this->Edit(
    [&](hid_t f)
    {
      Rewrite<std::uint64_t>(f, Branches0 + "/parent", H5T_NATIVE_UINT64,
        [](std::vector<std::uint64_t>& parents) { parents[5] = 7; });
    });
  ExpectRejected(Branches0 + ": branch 5 has parent 6, out of range [-1, 5)");

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  const std::int64_t huge = std::numeric_limits<std::int64_t>::max();
  this->Edit(
    [&](hid_t f) {
      SetAttribute(f, Branches0 + "/parent", layout::ValueOffsetAttribute, H5T_NATIVE_INT64, &huge);
    });
  ExpectRejected(Branches0 + "/parent: value 1 is out of range");
}

TEST_F(LdiCorruption, BadCameras)
{
  const double nearEqualsFar = 8.5;
  this->Edit([&](hid_t f) { SetAttribute(f, View0, "near", H5T_NATIVE_DOUBLE, &nearEqualsFar); });
  ExpectRejected(View0 + ": camera near (8.5) is not below far (8.5)");

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  const double position[3] = { 1.0, std::nan(""), 2.0 };
  this->Edit([&](hid_t f) { SetAttribute(f, View0, "position", H5T_NATIVE_DOUBLE, position, 3); });
  ExpectRejected(View0 + ": camera has a NaN or infinite parameter");

  this->File = this->WriteValid("c.h5", DepthStorage::Quantized16);
  const double shortUp[2] = { 0.0, 1.0 };
  this->Edit([&](hid_t f) { SetAttribute(f, View0, "view_up", H5T_NATIVE_DOUBLE, shortUp, 2); });
  ExpectRejected(View0 + ": attribute 'view_up' holds 2 values in rank 1, expected 3");

  this->File = this->WriteValid("d.h5", DepthStorage::Quantized16);
  const std::int32_t two = 2, zero = 0;
  this->Edit(
    [&](hid_t f) { SetAttribute(f, View0, layout::ParallelAttribute, H5T_NATIVE_INT32, &two); });
  ExpectRejected(View0 + ": attribute 'parallel' is 2, not 0 or 1");

  this->File = this->WriteValid("e.h5", DepthStorage::Quantized16);
  this->Edit(
    [&](hid_t f) { SetAttribute(f, View0, layout::HeightAttribute, H5T_NATIVE_INT32, &zero); });
  ExpectRejected(View0 + ": attribute 'height' is 0, not a positive 32-bit size");

  this->File = this->WriteValid("f.h5", DepthStorage::Quantized16);
  const double time = std::numeric_limits<double>::infinity();
  this->Edit([&](hid_t f)
    { SetAttribute(f, layout::TimeStepPath(1), layout::TimeAttribute, H5T_NATIVE_DOUBLE, &time); });
  ExpectRejected(layout::TimeStepPath(1) + ": time is NaN or infinite");
}

/// The first pixel of a view with two fragments or more, and the index of
/// its first fragment.
std::pair<std::size_t, std::size_t> FirstPixelWithTwo(const View& view)
{
  std::size_t first = 0, pixel = 0;
  while (view.Counts[pixel] < 2)
  {
    first += view.Counts[pixel++];
  }
  return { pixel, first };
}

TEST_F(LdiCorruption, Float32DepthNaNOrOutOfOrderVersion1)
{
  // Version 1 stores the floats themselves: swap two, or make one NaN.
  const std::string file = this->WriteValid("float.h5", DepthStorage::Float32, 1);
  const auto [pixel, first] = FirstPixelWithTwo(LdiBundleReader(file).ReadView(0, 0));
  const std::string depth = View0 + "/" + layout::DepthDataset;
  this->Edit(
    [&, first = first](hid_t f)
    {
      Rewrite<float>(f, depth, H5T_NATIVE_FLOAT,
        [&](std::vector<float>& d) { std::swap(d[first], d[first + 1]); });
    },
    file);
  ExpectRejected(View0 + ": pixel " + std::to_string(pixel), file);
  ExpectRejected("out of front-to-back depth order", file);
  this->Edit(
    [&, first = first](hid_t f)
    {
      Rewrite<float>(
        f, depth, H5T_NATIVE_FLOAT, [&](std::vector<float>& d) { d[first] = std::nanf(""); });
    },
    file);
  ExpectRejected(": fragment " + std::to_string(first) + " has a NaN or infinite depth", file);
}

/// Replaces the depth and normal residuals of view 0 by those of codes
/// (quantized16 codes or float32 bit patterns, as the file has them).
template <typename Code>
void WriteResiduals(hid_t f, const View& view, const std::vector<Code>& codes, hid_t memType,
  coding::ResidualOrder order)
{
  const coding::FragmentGrid grid{ view.Counts, view.BranchIds, std::uint64_t(view.Cam.Width),
    std::uint64_t(view.Cam.Height) };
  std::vector<Code> depth;
  std::vector<std::uint16_t> normals;
  coding::ToResiduals(grid, codes, view.Normals, order, depth, normals);
  Rewrite<Code>(f, View0 + "/" + layout::DepthDataset, memType,
    [&](std::vector<Code>& stored) { stored = depth; });
}

TEST_F(LdiCorruption, PredictedDepthNaNOrOutOfOrder)
{
  // Version 2: residuals that decode to depths out of order, or to NaN.
  const View view = FirstStep().Views[0];
  const auto [pixel, first] = FirstPixelWithTwo(view);
  std::vector<std::uint32_t> bits(view.Depth.size());
  std::memcpy(bits.data(), view.Depth.data(), 4 * bits.size());
  std::swap(bits[first], bits[first + 1]);
  const coding::ResidualOrder floatOrder{ coding::FragmentOrder::Pixel,
    coding::FragmentOrder::Layer };
  const std::string floats = this->WriteValid("float.h5", DepthStorage::Float32);
  this->Edit(
    [&](hid_t f) { WriteResiduals(f, view, bits, H5T_NATIVE_UINT32, floatOrder); }, floats);
  ExpectRejected(View0 + ": pixel " + std::to_string(pixel), floats);
  ExpectRejected("out of front-to-back depth order", floats);

  std::swap(bits[first], bits[first + 1]);
  const float nan = std::nanf("");
  std::memcpy(&bits[first], &nan, 4);
  this->Edit(
    [&](hid_t f) { WriteResiduals(f, view, bits, H5T_NATIVE_UINT32, floatOrder); }, floats);
  ExpectRejected(": fragment " + std::to_string(first) + " has a NaN or infinite depth", floats);

  std::vector<std::uint16_t> codes(view.Depth.size());
  for (std::size_t i = 0; i < codes.size(); ++i)
  {
    codes[i] = QuantizeDepth(view.Depth[i], view.Cam.Near, view.Cam.Far);
  }
  codes[first] = std::uint16_t(codes[first + 1] + 1);
  this->Edit([&](hid_t f) { WriteResiduals(f, view, codes, H5T_NATIVE_UINT16, {}); });
  ExpectRejected(View0 + ": pixel " + std::to_string(pixel));
  ExpectRejected("out of front-to-back depth order");
}

TEST_F(LdiCorruption, PredictionAttributes)
{
  const std::string depth = View0 + "/" + layout::DepthDataset;
  const std::string normals = View0 + "/" + layout::NormalsDataset;
  this->Edit([&](hid_t f) { DeleteAttribute(f, normals, layout::OrderAttribute); });
  ExpectRejected(normals + ": attribute 'order' missing");

  this->File = this->WriteValid("b.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { DeleteAttribute(f, depth, layout::PredictionAttribute); });
  ExpectRejected(depth + ": attribute 'prediction' missing");

  this->File = this->WriteValid("c.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { SetStringAttribute(f, depth, layout::OrderAttribute, "column"); });
  ExpectRejected(depth + ": attribute 'order' is 'column', not 'layer' or 'pixel'");

  this->File = this->WriteValid("d.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { SetStringAttribute(f, normals, layout::PredictionAttribute, "none"); });
  ExpectRejected(normals + ": unknown prediction 'none' (expected 'neighbours')");

  // Float32 residuals are 4-byte unsigned integers, not floats.
  this->File = this->WriteValid("e.h5", DepthStorage::Float32);
  const std::vector<float> floats(10000, 4.0f);
  this->Edit(
    [&](hid_t f) { ReplaceDepth(f, H5T_NATIVE_FLOAT, floats.data(), layout::Float32Encoding); });
  ExpectRejected(depth +
    ": expected a rank-1 4-byte unsigned integer dataset, found a rank-1 4-byte float dataset");

  // A version 2 file that claims version 1: its float32 residuals are not
  // floats.
  this->File = this->WriteValid("f.h5", DepthStorage::Float32);
  const int one = 1;
  this->Edit(
    [&](hid_t f) { SetAttribute(f, "/", layout::VersionAttribute, H5T_NATIVE_INT, &one); });
  ExpectRejected(
    depth + ": expected a rank-1 4-byte float dataset, found a rank-1 unsigned 4-byte");
}

// Edited through HDF5, so every checksum is recomputed: only the format's
// own rules can refuse these (issue 27).
TEST_F(LdiCorruption, CraftedAttributesWithValidChecksums)
{
  // Perspective depths are distances from the eye, in front of it: a near
  // of 0 or below is no depth range of such a view (the writer stores a
  // small positive near for a camera inside the volume).
  for (const double near : { -2.0, -1e-9, 0.0, -0.0 })
  {
    this->File = this->WriteValid("near" + std::to_string(near) + ".h5", DepthStorage::Quantized16);
    this->Edit([&](hid_t f) { SetAttribute(f, View0, "near", H5T_NATIVE_DOUBLE, &near); });
    const std::string text = near == -2.0 ? "-2"
      : near == -1e-9                     ? "-1e-09"
      : std::signbit(near)                ? "-0"
                                          : "0";
    ExpectRejected(
      View0 + ": camera attribute 'near' (" + text + ") is not positive on a perspective view");
  }
  // A tiny positive near (a camera inside the volume) is read.
  this->File = this->WriteValid("inside.h5", DepthStorage::Quantized16);
  const double tiny = 1e-6;
  this->Edit([&](hid_t f) { SetAttribute(f, View0, "near", H5T_NATIVE_DOUBLE, &tiny); });
  EXPECT_EQ(Rejection(this->File, false), "") << "near 1e-6: the camera inside the volume";
  // ... while a parallel view may start behind its camera position.
  this->File = this->WriteValid("parallel.h5", DepthStorage::Quantized16);
  const double behind = -2.0;
  const std::int32_t one = 1;
  this->Edit(
    [&](hid_t f)
    {
      SetAttribute(f, View0, "near", H5T_NATIVE_DOUBLE, &behind);
      SetAttribute(f, View0, layout::ParallelAttribute, H5T_NATIVE_INT32, &one);
    });
  EXPECT_EQ(Rejection(this->File, false), "") << "a parallel view may start behind its position";

  const std::string normals = View0 + "/" + layout::NormalsDataset;
  this->File = this->WriteValid("order.h5", DepthStorage::Quantized16);
  this->Edit([&](hid_t f) { SetStringAttribute(f, normals, layout::OrderAttribute, "diagonal"); });
  ExpectRejected(normals + ": attribute 'order' is 'diagonal', not 'layer' or 'pixel'");

  // The format's reals are float64, the fragments' scalars float32: a
  // float of another size is not read as one.
  const std::string persistence = Branches0 + "/persistence";
  const std::string scalars = View0 + "/" + layout::ScalarsDataset;
  for (const auto& [path, type, found] :
    { std::make_tuple(persistence, H5T_IEEE_F32LE, "8-byte float dataset, found a rank-1 4"),
      std::make_tuple(scalars, H5T_IEEE_F64LE, "4-byte float dataset, found a rank-1 8") })
  {
    this->File = this->WriteValid("size.h5", DepthStorage::Quantized16);
    this->Edit(
      [&, path = path, type = type](hid_t f)
      {
        const std::vector<double> values(std::size_t(ElementCount(f, path)), 0.5);
        const Hdf5Handle space(
          H5Screate_simple(1, std::vector<hsize_t>{ values.size() }.data(), nullptr));
        Delete(f, path);
        const Hdf5Handle d(
          H5Dcreate2(f, path.c_str(), type, space.Get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        ASSERT_GE(
          H5Dwrite(d.Get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
      });
    ExpectRejected(path + ": expected a rank-1 " + found + "-byte float dataset");
  }
}

TEST_F(LdiCorruption, SizeThatCannotBeStoredIsNotAllocated)
{
  // The camera claims 50000 x 40000 pixels and counts are a chunked
  // dataset of that size with no chunk written: 2e9 elements in 0 bytes.
  const std::string counts = View0 + "/" + layout::CountsDataset;
  const std::int32_t width = 50000, height = 40000;
  this->Edit(
    [&](hid_t f)
    {
      SetAttribute(f, View0, layout::WidthAttribute, H5T_NATIVE_INT32, &width);
      SetAttribute(f, View0, layout::HeightAttribute, H5T_NATIVE_INT32, &height);
      Delete(f, counts);
      const hsize_t dims[2] = { hsize_t(height), hsize_t(width) }, chunk[2] = { 1000, 1000 };
      const Hdf5Handle space(H5Screate_simple(2, dims, nullptr));
      const Hdf5Handle plist(H5Pcreate(H5P_DATASET_CREATE));
      H5Pset_chunk(plist.Get(), 2, chunk);
      const Hdf5Handle d(H5Dcreate2(
        f, counts.c_str(), H5T_STD_U8LE, space.Get(), H5P_DEFAULT, plist.Get(), H5P_DEFAULT));
      ASSERT_TRUE(d);
    });
  ExpectRejected(counts + ": dataset claims 2000000000 elements but stores 0 bytes");
}

} // namespace
