// SPDX-License-Identifier: BSD-3-Clause
// LDI bundles written and read back: several time steps and views in both
// format versions, float32 depth exact, quantized16 within one step of
// (Far - Near) / 65535 and exactly the codes of version 1, empty views and
// pixels, many layers, 1x1 images, scalars, version 1 files written by the
// version 1 code, extreme branch values, what the writer refuses.
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiTestData.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace
{
using namespace raysuite::ldi;
using raysuite::ldi::testing::MakeBranches;
using raysuite::ldi::testing::MakeCamera;
using raysuite::ldi::testing::MakeTimeStep;
using raysuite::ldi::testing::MakeView;
using raysuite::ldi::testing::ScratchDirectory;
using ::testing::HasSubstr;

void ExpectSameCamera(const Camera& a, const Camera& b)
{
  EXPECT_EQ(0, std::memcmp(a.Position, b.Position, sizeof(a.Position)));
  EXPECT_EQ(0, std::memcmp(a.FocalPoint, b.FocalPoint, sizeof(a.FocalPoint)));
  EXPECT_EQ(0, std::memcmp(a.ViewUp, b.ViewUp, sizeof(a.ViewUp)));
  EXPECT_EQ(a.ViewAngle, b.ViewAngle);
  EXPECT_EQ(a.Parallel, b.Parallel);
  EXPECT_EQ(a.ParallelScale, b.ParallelScale);
  EXPECT_EQ(a.Near, b.Near);
  EXPECT_EQ(a.Far, b.Far);
  EXPECT_EQ(a.Width, b.Width);
  EXPECT_EQ(a.Height, b.Height);
}

void ExpectSameBranches(const std::vector<Branch>& a, const std::vector<Branch>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].Id, b[i].Id) << i;
    EXPECT_EQ(a[i].Parent, b[i].Parent) << i;
    EXPECT_EQ(a[i].SaddleVertex, b[i].SaddleVertex) << i;
    EXPECT_EQ(a[i].ExtremumVertex, b[i].ExtremumVertex) << i;
    EXPECT_EQ(a[i].SaddleValue, b[i].SaddleValue) << i;
    EXPECT_EQ(a[i].ExtremumValue, b[i].ExtremumValue) << i;
    EXPECT_EQ(a[i].Persistence, b[i].Persistence) << i;
    EXPECT_EQ(a[i].Volume, b[i].Volume) << i;
    EXPECT_EQ(a[i].Depth, b[i].Depth) << i;
  }
}

/// Everything but depth compared exactly; depth within tolerance.
void ExpectSameView(const View& a, const View& b, double depthTolerance)
{
  ExpectSameCamera(a.Cam, b.Cam);
  EXPECT_EQ(a.Counts, b.Counts);
  EXPECT_EQ(a.BranchIds, b.BranchIds);
  EXPECT_EQ(a.Normals, b.Normals);
  EXPECT_EQ(a.Scalars, b.Scalars);
  ASSERT_EQ(a.Depth.size(), b.Depth.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.Depth.size(); ++i)
  {
    worst = std::max(worst, std::abs(double(a.Depth[i]) - double(b.Depth[i])));
  }
  EXPECT_LE(worst, depthTolerance);
}

std::vector<TimeStep> MakeSteps()
{
  return {
    MakeTimeStep(0.0, 40, { { 16, 9 }, { 1, 1 } }, 11),
    MakeTimeStep(0.5, 7, {}, 12),
    MakeTimeStep(1.25, 300, { { 5, 7 }, { 31, 2 }, { 8, 8 } }, 13),
  };
}

void RoundTrip(DepthStorage storage, double tolerance, const std::string& name, int version = 2)
{
  const ScratchDirectory scratch(name);
  const std::string file = scratch.File("bundle.h5");
  const std::vector<TimeStep> steps = MakeSteps();
  {
    WriteOptions options;
    options.Depth = storage;
    options.FormatVersion = version;
    LdiBundleWriter writer(file, options);
    for (const TimeStep& step : steps)
    {
      writer.AppendTimeStep(step);
    }
    EXPECT_EQ(writer.GetNumberOfTimeSteps(), steps.size());
    EXPECT_EQ(writer.GetViewStorage().size(), 5u);
  }
  const LdiBundleReader reader(file);
  EXPECT_EQ(reader.GetFormatVersion(), version);
  EXPECT_THAT(reader.GetCreator(), HasSubstr("RaySuite"));
  ASSERT_EQ(reader.GetNumberOfTimeSteps(), steps.size());
  EXPECT_EQ(reader.GetTimes(), (std::vector<double>{ 0.0, 0.5, 1.25 }));
  for (std::size_t s = 0; s < steps.size(); ++s)
  {
    // Listing, from metadata only.
    const TimeStepInfo& info = reader.GetTimeStepInfo(s);
    EXPECT_EQ(info.BranchCount, steps[s].Branches.size());
    ASSERT_EQ(info.Views.size(), steps[s].Views.size());
    for (std::size_t v = 0; v < info.Views.size(); ++v)
    {
      ExpectSameCamera(info.Views[v].Cam, steps[s].Views[v].Cam);
      EXPECT_EQ(info.Views[v].Fragments, FragmentCount(steps[s].Views[v]));
      EXPECT_EQ(info.Views[v].HasScalars, !steps[s].Views[v].Scalars.empty());
      EXPECT_EQ(info.Views[v].Depth, storage);
    }
    // Contents.
    const TimeStep read = reader.ReadTimeStep(s);
    EXPECT_EQ(read.Time, steps[s].Time);
    ExpectSameBranches(read.Branches, steps[s].Branches);
    ASSERT_EQ(read.Views.size(), steps[s].Views.size());
    for (std::size_t v = 0; v < read.Views.size(); ++v)
    {
      const Camera& cam = steps[s].Views[v].Cam;
      ExpectSameView(read.Views[v], steps[s].Views[v], tolerance * (cam.Far - cam.Near));
    }
  }
}

TEST(LdiRoundTrip, SeveralStepsAndViewsFloat32IsExact)
{
  RoundTrip(DepthStorage::Float32, 0.0, "float32");
}

TEST(LdiRoundTrip, SeveralStepsAndViewsQuantized16WithinOneStep)
{
  RoundTrip(DepthStorage::Quantized16, 1.0 / 65535.0, "quantized16");
}

TEST(LdiRoundTrip, SeveralStepsAndViewsVersion1)
{
  RoundTrip(DepthStorage::Float32, 0.0, "float32-v1", 1);
  RoundTrip(DepthStorage::Quantized16, 1.0 / 65535.0, "quantized16-v1", 1);
}

TEST(LdiRoundTrip, QuantizationErrorIsHalfAStep)
{
  const double nearDist = 2.0, farDist = 9.0;
  double worst = 0.0;
  for (int i = 0; i <= 100000; ++i)
  {
    const float d = float(nearDist + (farDist - nearDist) * i / 100000.0);
    worst = std::max(worst,
      std::abs(
        double(DequantizeDepth(QuantizeDepth(d, nearDist, farDist), nearDist, farDist)) - d));
  }
  // Half a step plus float rounding of the result.
  EXPECT_LE(worst, 0.5 * (farDist - nearDist) / 65535.0 + 1e-6);
  EXPECT_EQ(QuantizeDepth(-1.0f, nearDist, farDist), 0);
  EXPECT_EQ(QuantizeDepth(20.0f, nearDist, farDist), 65535);
  EXPECT_EQ(QuantizeDepth(std::nanf(""), nearDist, farDist), 0);
}

TEST(LdiRoundTrip, EmptyViewsTinyImagesAndEmptyFiles)
{
  const ScratchDirectory scratch("empty");
  const std::string file = scratch.File("empty.h5");
  TimeStep none; // no branches, one 1x1 and one 4x3 view without fragments
  none.Time = -3.0;
  none.Views.push_back(MakeView(MakeCamera(1, 1), 0, 0, 1, false));
  none.Views.push_back(MakeView(MakeCamera(4, 3, true), 0, 0, 2, true));
  TimeStep single; // one branch, a 1x1 image with five layers
  single.Time = 7.0;
  single.Branches = MakeBranches(1);
  const View pixel = raysuite::ldi::testing::MakePixelView(
    { 3.25f, 4.0f, 4.0f, 6.0f, 8.5f }, { 0, 0, 0, 0, 0 }, { 1, 2, 3, 4, 5 });
  single.Views.push_back(pixel);
  {
    LdiBundleWriter writer(file, WriteOptions{ DepthStorage::Float32, 6 });
    const std::vector<ViewStorage> sizes = writer.AppendTimeStep(none);
    ASSERT_EQ(sizes.size(), 2u);
    EXPECT_EQ(sizes[0].Fragments, 0u);
    writer.AppendTimeStep(single);
    writer.Close();
    EXPECT_FALSE(writer.IsOpen());
    EXPECT_THROW(writer.AppendTimeStep(single), std::logic_error);
  }
  const LdiBundleReader reader(file);
  ASSERT_EQ(reader.GetNumberOfTimeSteps(), 2u);
  EXPECT_EQ(reader.GetTimeStepInfo(0).BranchCount, 0u);
  EXPECT_TRUE(reader.ReadBranches(0).empty());
  for (std::size_t v = 0; v < 2; ++v)
  {
    const View read = reader.ReadView(0, v);
    EXPECT_EQ(read.Counts, none.Views[v].Counts);
    EXPECT_TRUE(read.Depth.empty() && read.BranchIds.empty() && read.Normals.empty());
    EXPECT_TRUE(read.Scalars.empty());
  }
  ExpectSameView(reader.ReadView(1, 0), pixel, 0.0);
  EXPECT_EQ(MaxLayers(pixel), 5u);
  EXPECT_THROW(reader.ReadView(1, 1), std::out_of_range);
  EXPECT_THROW(reader.ReadBranches(2), std::out_of_range);

  // A bundle without time steps.
  const std::string emptyFile = scratch.File("nothing.h5");
  LdiBundleWriter(emptyFile).Close();
  EXPECT_EQ(LdiBundleReader(emptyFile).GetNumberOfTimeSteps(), 0u);
}

TEST(LdiRoundTrip, ExtremeBranchValuesSurvive)
{
  const ScratchDirectory scratch("extreme");
  const std::string file = scratch.File("extreme.h5");
  TimeStep step;
  step.Time = 1e300;
  step.Branches = MakeBranches(3);
  step.Branches[0].Id = std::numeric_limits<std::int64_t>::max();
  step.Branches[1].Id = std::numeric_limits<std::int64_t>::min();
  step.Branches[1].ExtremumVertex = std::int64_t(1) << 40;
  step.Branches[2].Volume = 0;
  step.Branches[2].SaddleValue = -std::numeric_limits<double>::infinity();
  step.Branches[2].ExtremumValue = std::nan("");
  {
    LdiBundleWriter writer(file);
    writer.AppendTimeStep(step);
  }
  const std::vector<Branch> read = LdiBundleReader(file).ReadBranches(0);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].Id, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(read[1].Id, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(read[1].ExtremumVertex, std::int64_t(1) << 40);
  EXPECT_EQ(read[0].SaddleVertex, -1);
  EXPECT_EQ(read[0].Parent, -1);
  EXPECT_EQ(read[2].SaddleValue, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(read[2].ExtremumValue));
  for (std::size_t i = 1; i < 3; ++i)
  {
    EXPECT_EQ(read[i].Parent, step.Branches[i].Parent);
    EXPECT_EQ(read[i].Depth, step.Branches[i].Depth);
  }
}

TEST(LdiRoundTrip, StorageReportAddsUp)
{
  const ScratchDirectory scratch("storage");
  const std::string file = scratch.File("storage.h5");
  TimeStep step = MakeTimeStep(0.0, 200, { { 64, 48 }, { 32, 32 } }, 5);
  std::uint64_t stored = 0;
  {
    LdiBundleWriter writer(file);
    for (const ViewStorage& s : writer.AppendTimeStep(step))
    {
      const View& view = step.Views[s.View];
      EXPECT_EQ(s.TimeStep, 0u);
      EXPECT_EQ(s.Fragments, view.Depth.size());
      EXPECT_EQ(
        s.MemoryBytes, 4 * view.Counts.size() + 10 * view.Depth.size() + 4 * view.Scalars.size());
      // counts and ids in one byte, depth and normals in two.
      EXPECT_EQ(
        s.PackedBytes, view.Counts.size() + 5 * view.Depth.size() + 4 * view.Scalars.size());
      EXPECT_GT(s.StoredBytes, 0u);
      EXPECT_LT(s.StoredBytes, s.PackedBytes + 1024);
      stored += s.StoredBytes;
    }
  }
  EXPECT_LT(stored, std::filesystem::file_size(file));
}

TEST(LdiRoundTrip, UncompressedLevelZero)
{
  const ScratchDirectory scratch("level0");
  const std::string file = scratch.File("raw.h5");
  const TimeStep step = MakeTimeStep(2.0, 10, { { 9, 4 } }, 3);
  {
    LdiBundleWriter writer(file, WriteOptions{ DepthStorage::Float32, 0 });
    writer.AppendTimeStep(step);
  }
  ExpectSameView(LdiBundleReader(file).ReadView(0, 0), step.Views[0], 0.0);
}

TEST(LdiRoundTrip, OffsetsAndCameraFrame)
{
  EXPECT_EQ(ComputeOffsets({ 2, 0, 3 }), (std::vector<std::uint64_t>{ 0, 2, 2, 5 }));
  const Camera camera = MakeCamera(4, 4);
  const CameraFrame frame = ComputeCameraFrame(camera);
  // Back points from the focal point to the camera; up is +z-ish.
  const double distance = std::sqrt(9.0 + 16.0 + 6.25);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(frame.Back[i], camera.Position[i] / distance, 1e-12);
  }
  EXPECT_GT(frame.Up[2], 0.0);
  const float world[3] = { 0.3f, -0.8f, 0.52f };
  float eye[3], back[3];
  WorldToCameraNormal(frame, world, eye);
  CameraToWorldNormal(frame, eye, back);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(back[i], world[i], 1e-6);
  }
  // A normal facing the camera is +z in camera coordinates.
  const float facing[3] = { float(frame.Back[0]), float(frame.Back[1]), float(frame.Back[2]) };
  WorldToCameraNormal(frame, facing, eye);
  EXPECT_NEAR(eye[2], 1.0, 1e-6);
}

TEST(LdiWriter, RefusesInvalidData)
{
  const ScratchDirectory scratch("refuse");
  const std::string file = scratch.File("refused.h5");
  LdiBundleWriter writer(file);
  const TimeStep good = MakeTimeStep(0.0, 5, { { 3, 2 } }, 9);
  ASSERT_GT(good.Views[0].Depth.size(), 1u);
  auto expectRefused = [&](TimeStep step, const char* what)
  {
    try
    {
      writer.AppendTimeStep(step);
      ADD_FAILURE() << "accepted: " << what;
    }
    catch (const std::invalid_argument& error)
    {
      EXPECT_THAT(error.what(), HasSubstr(file));
      EXPECT_THAT(error.what(), HasSubstr(what));
    }
  };
  TimeStep bad = good;
  bad.Views[0].Counts.pop_back();
  expectRefused(bad, "not width x height");
  bad = good;
  bad.Views[0].BranchIds.back() = 5;
  expectRefused(bad, "has branch id 5");
  bad = good;
  bad.Views[0].Normals.push_back(0);
  expectRefused(bad, "normals holds");
  bad = good;
  bad.Views[0].Depth[0] = std::nanf("");
  expectRefused(bad, "NaN or infinite depth");
  bad = good;
  bad.Views[0].Cam.Far = bad.Views[0].Cam.Near;
  expectRefused(bad, "is not below far");
  bad = good;
  bad.Branches[3].Parent = 3;
  expectRefused(bad, "branch 3 has parent 3");
  bad = good;
  bad.Time = std::nan("");
  expectRefused(bad, "time is NaN");
  bad = good;
  View& view = bad.Views[0];
  view.Counts.assign(view.Counts.size(), 0);
  view.Counts[0] = 2;
  view.Depth = { 5.0f, 4.0f };
  view.BranchIds = { 0, 1 };
  view.Normals = { 0, 0 };
  view.Scalars.clear();
  expectRefused(bad, "front-to-back");
  // Nothing of the refused steps was written; a valid one still is.
  EXPECT_EQ(writer.GetNumberOfTimeSteps(), 0u);
  writer.AppendTimeStep(good);
  writer.Close();
  EXPECT_EQ(LdiBundleReader(file).GetNumberOfTimeSteps(), 1u);
  EXPECT_THROW(
    LdiBundleWriter(file, WriteOptions{ DepthStorage::Float32, 10 }), std::invalid_argument);
}

TEST(LdiWriter, UnwritablePathNamesTheFile)
{
  try
  {
    LdiBundleWriter writer("/nonexistent-directory/for/ldi.h5");
    ADD_FAILURE() << "created a file in a missing directory";
  }
  catch (const std::runtime_error& error)
  {
    EXPECT_THAT(error.what(), HasSubstr("/nonexistent-directory/for/ldi.h5"));
    EXPECT_THAT(error.what(), HasSubstr("cannot create the file"));
  }
}

} // namespace
