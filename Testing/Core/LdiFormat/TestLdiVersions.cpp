// SPDX-License-Identifier: BSD-3-Clause
// Format versions 1 and 2 side by side: version 2 (predicted depth and
// normals) returns exactly what version 1 returns for the same views (the
// same quantized codes, normals and ids) in both depth storages, for
// random and rendered-like views with empty pixels, many layers, 1x1 and
// one-row images and scalars; files of the version 1 writer still read;
// version 2 is smaller; the writer refuses versions it cannot write.
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiTestData.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#ifndef RAYSUITE_LDI_TEST_DATA
#error "RAYSUITE_LDI_TEST_DATA: the folder of the version 1 files"
#endif

namespace
{
using namespace raysuite::ldi;
using namespace raysuite::ldi::testing; // MakeView and the like
using ::testing::HasSubstr;

/// Views that exercise the fragment coding: random ones with up to 4, 40
/// and 300 layers (many branch repeats, pixels deeper than 16), rendered-
/// like ones with holes, tiny and one-row images, with and without scalars.
TimeStep ManyViews()
{
  TimeStep step;
  step.Time = 0.25;
  step.Branches = MakeBranches(9, 3);
  auto camera = [](int width, int height, bool parallel = false)
  { return MakeCamera(width, height, parallel); };
  step.Views.push_back(MakeView(camera(16, 9), 9, 4, 1, true));
  step.Views.push_back(MakeView(camera(7, 5, true), 3, 40, 2, false));
  step.Views.push_back(MakeView(camera(3, 2), 2, 300, 3, true));
  step.Views.push_back(MakeSpheresView(camera(96, 80), 5, true, 13));
  step.Views.push_back(MakeSpheresView(camera(70, 150, true), 9, false));
  step.Views.push_back(MakeView(camera(1, 1), 9, 0, 4, false));
  step.Views.push_back(MakePixelView({ 3.25f, 4.0f, 4.0f, 6.0f, 8.5f }, { 8, 0, 8, 8, 0 },
    { 1, 2, 3, 4, 65535 }, { -1.0f, 0.0f, 1.0f, 2.0f, 3.0f }));
  step.Views.push_back(MakeView(camera(150, 1), 9, 3, 5, false));
  step.Views.push_back(MakeView(camera(1, 150), 9, 3, 6, true));
  return step;
}

std::string Write(const std::string& file, const TimeStep& step, DepthStorage depth, int version)
{
  LdiBundleWriter writer(file, WriteOptions{ depth, 6, version });
  writer.AppendTimeStep(step);
  return file;
}

void ExpectSameViews(const View& a, const View& b, const std::string& what)
{
  EXPECT_EQ(a.Counts, b.Counts) << what;
  EXPECT_EQ(a.Depth, b.Depth) << what;
  EXPECT_EQ(a.BranchIds, b.BranchIds) << what;
  EXPECT_EQ(a.Normals, b.Normals) << what;
  EXPECT_EQ(a.Scalars, b.Scalars) << what;
}

TEST(LdiVersions, Version2ReturnsWhatVersion1Returns)
{
  const ScratchDirectory scratch("versions");
  const TimeStep step = ManyViews();
  for (const DepthStorage depth : { DepthStorage::Quantized16, DepthStorage::Float32 })
  {
    const bool exact = depth == DepthStorage::Float32;
    const std::string name = exact ? "float32" : "quantized16";
    const LdiBundleReader one(Write(scratch.File(name + "-1.h5"), step, depth, 1));
    const LdiBundleReader two(Write(scratch.File(name + "-2.h5"), step, depth, 2));
    EXPECT_EQ(one.GetFormatVersion(), 1);
    EXPECT_EQ(two.GetFormatVersion(), 2);
    ASSERT_EQ(two.GetTimeStepInfo(0).Views.size(), step.Views.size());
    for (std::size_t v = 0; v < step.Views.size(); ++v)
    {
      const std::string what = name + " view " + std::to_string(v);
      const View read = two.ReadView(0, v);
      ExpectSameViews(read, one.ReadView(0, v), what);
      const View& original = step.Views[v];
      EXPECT_EQ(read.Normals, original.Normals) << what;
      EXPECT_EQ(read.BranchIds, original.BranchIds) << what;
      EXPECT_EQ(read.Scalars, original.Scalars) << what;
      ASSERT_EQ(read.Depth.size(), original.Depth.size()) << what;
      for (std::size_t f = 0; f < read.Depth.size(); ++f)
      {
        const float expected = exact
          ? original.Depth[f]
          : DequantizeDepth(QuantizeDepth(original.Depth[f], original.Cam.Near, original.Cam.Far),
              original.Cam.Near, original.Cam.Far);
        ASSERT_EQ(read.Depth[f], expected) << what << ", fragment " << f;
      }
    }
  }
}

TEST(LdiVersions, Version2IsSmaller)
{
  // Rendered-like views compress far better predicted (the 1920 x 1080
  // benchmark: 5.74% -> 3.96% of its volume, Documentation/LdiBundleFormat.md).
  const ScratchDirectory scratch("smaller");
  TimeStep step;
  step.Time = 0.0;
  step.Branches = MakeBranches(6);
  step.Views.push_back(MakeSpheresView(MakeCamera(320, 240), 6, false));
  for (const DepthStorage depth : { DepthStorage::Quantized16, DepthStorage::Float32 })
  {
    const auto one = std::filesystem::file_size(Write(scratch.File("1.h5"), step, depth, 1));
    const auto two = std::filesystem::file_size(Write(scratch.File("2.h5"), step, depth, 2));
    EXPECT_LT(double(two), 0.8 * double(one))
      << (depth == DepthStorage::Float32 ? "float32" : "quantized16");
  }
}

TEST(LdiVersions, FilesOfTheVersion1Writer)
{
  // Written by the version 1 writer (before version 2 existed) from the
  // first time step below; Data/ holds both depth storages.
  const TimeStep step = MakeTimeStep(0.0, 40, { { 6, 5 }, { 1, 1 } }, 11);
  for (const DepthStorage depth : { DepthStorage::Quantized16, DepthStorage::Float32 })
  {
    const bool exact = depth == DepthStorage::Float32;
    const std::string file = std::string(RAYSUITE_LDI_TEST_DATA) +
      (exact ? "/version1-float32.h5" : "/version1-quantized16.h5");
    const LdiBundleReader reader(file);
    EXPECT_EQ(reader.GetFormatVersion(), 1) << file;
    EXPECT_THAT(reader.GetCreator(), HasSubstr("RaySuite"));
    ASSERT_EQ(reader.GetNumberOfTimeSteps(), 1u) << file;
    const TimeStep read = reader.ReadTimeStep(0);
    ASSERT_EQ(read.Branches.size(), step.Branches.size());
    for (std::size_t b = 0; b < read.Branches.size(); ++b)
    {
      EXPECT_EQ(read.Branches[b].Id, step.Branches[b].Id);
      EXPECT_EQ(read.Branches[b].Parent, step.Branches[b].Parent);
      EXPECT_EQ(read.Branches[b].Persistence, step.Branches[b].Persistence);
    }
    ASSERT_EQ(read.Views.size(), 2u);
    for (std::size_t v = 0; v < 2; ++v)
    {
      const View& original = step.Views[v];
      EXPECT_EQ(reader.GetTimeStepInfo(0).Views[v].Depth, depth);
      EXPECT_EQ(read.Views[v].Cam.Parallel, original.Cam.Parallel);
      EXPECT_EQ(read.Views[v].Counts, original.Counts);
      EXPECT_EQ(read.Views[v].BranchIds, original.BranchIds);
      EXPECT_EQ(read.Views[v].Normals, original.Normals);
      EXPECT_EQ(read.Views[v].Scalars, original.Scalars);
      ASSERT_EQ(read.Views[v].Depth.size(), original.Depth.size());
      const double step16 = (original.Cam.Far - original.Cam.Near) / 65535.0;
      for (std::size_t f = 0; f < original.Depth.size(); ++f)
      {
        EXPECT_NEAR(read.Views[v].Depth[f], original.Depth[f], exact ? 0.0 : step16) << f;
      }
    }
    // Rewritten as version 2, it reads back the same.
    const ScratchDirectory scratch("rewrite");
    const LdiBundleReader again(Write(scratch.File("2.h5"), read, depth, 2));
    for (std::size_t v = 0; v < 2; ++v)
    {
      ExpectSameViews(again.ReadView(0, v), read.Views[v], file + " as version 2");
    }
  }
}

TEST(LdiVersions, WriterRefusesUnknownVersions)
{
  const ScratchDirectory scratch("unknown");
  for (const int version : { 0, 3 })
  {
    try
    {
      LdiBundleWriter writer(
        scratch.File("v.h5"), WriteOptions{ DepthStorage::Quantized16, 6, version });
      ADD_FAILURE() << "version " << version << " accepted";
    }
    catch (const std::invalid_argument& error)
    {
      EXPECT_THAT(error.what(),
        HasSubstr(
          "format version " + std::to_string(version) + " cannot be written (only 1 to 2)"));
    }
  }
}

} // namespace
