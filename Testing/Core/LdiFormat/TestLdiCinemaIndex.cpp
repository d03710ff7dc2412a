// SPDX-License-Identifier: BSD-3-Clause
// The Cinema Spec D index next to LDI bundles: columns, camera angles,
// CSV quoting, one row per view of a bundle, refused rows.
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"
#include "LdiCinemaIndex.h"
#include "LdiTestData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace
{
using namespace raysuite::ldi;
using raysuite::ldi::testing::MakeCamera;
using raysuite::ldi::testing::MakeTimeStep;
using raysuite::ldi::testing::ScratchDirectory;

std::string Slurp(const std::string& file)
{
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(LdiCinemaIndex, CameraAngles)
{
  Camera camera = MakeCamera(2, 2);
  const struct
  {
    double X, Y, Z, Phi, Theta;
  } cases[] = {
    { 2, 0, 0, 0, 0 },
    { 0, 3, 0, 90, 0 },
    { -1, 0, 0, 180, 0 },
    { 0, -1, 0, -90, 0 },
    { 1, 1, std::sqrt(2.0), 45, 45 },
    { 0, 0, 5, 0, 90 },
    { 0, 0, -5, 0, -90 },
  };
  for (const auto& c : cases)
  {
    camera.FocalPoint[0] = 1.0;
    camera.FocalPoint[1] = 2.0;
    camera.FocalPoint[2] = 3.0;
    camera.Position[0] = 1.0 + c.X;
    camera.Position[1] = 2.0 + c.Y;
    camera.Position[2] = 3.0 + c.Z;
    double phi = -1.0, theta = -1.0;
    CameraAngles(camera, phi, theta);
    EXPECT_NEAR(phi, c.Phi, 1e-12) << c.X << " " << c.Y << " " << c.Z;
    EXPECT_NEAR(theta, c.Theta, 1e-12) << c.X << " " << c.Y << " " << c.Z;
  }
}

TEST(LdiCinemaIndex, RowsOfABundle)
{
  const ScratchDirectory scratch("cinema");
  const std::string bundle = scratch.File("run.h5");
  {
    LdiBundleWriter writer(bundle);
    writer.AppendTimeStep(MakeTimeStep(0.25, 4, { { 2, 2 }, { 3, 1 } }, 1));
    writer.AppendTimeStep(MakeTimeStep(0.5, 4, { { 2, 2 } }, 2));
  }
  const std::vector<CinemaRow> rows = MakeCinemaRows(LdiBundleReader(bundle), "run.h5");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].TimeStep, 0u);
  EXPECT_EQ(rows[1].View, 1u);
  EXPECT_EQ(rows[2].Time, 0.5);
  const std::string csv = WriteCinemaIndex(scratch.Path.string(), rows);
  EXPECT_EQ(csv, scratch.File("data.csv"));
  const std::string text = Slurp(csv);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "time,timestep,view,phi,theta,FILE");
  std::getline(lines, line);
  // Camera (3, -4, 2.5) around the origin, written in shortest exact form.
  double phi = 0.0, theta = 0.0;
  CameraAngles(MakeCamera(2, 2), phi, theta);
  EXPECT_EQ(line.substr(0, 9), "0.25,0,0,");
  EXPECT_EQ(line.substr(line.size() - 7), ",run.h5");
  EXPECT_DOUBLE_EQ(std::stod(line.substr(9)), phi);
  int count = 1;
  while (std::getline(lines, line))
  {
    ++count;
  }
  EXPECT_EQ(count, 3);
  EXPECT_FALSE(std::filesystem::exists(scratch.File("data.csv.tmp")));
}

TEST(LdiCinemaIndex, QuotingAndRefusedRows)
{
  const ScratchDirectory scratch("cinema-quote");
  const std::string directory = (scratch.Path / "nested" / "db.cdb").string();
  CinemaRow row;
  row.Time = 1e-3;
  row.File = "odd, \"name\".h5";
  WriteCinemaIndex(directory, { row });
  EXPECT_EQ(Slurp(directory + "/data.csv"),
    "time,timestep,view,phi,theta,FILE\n0.001,0,0,0,0,\"odd, \"\"name\"\".h5\"\n");
  row.File = "/absolute/path.h5";
  EXPECT_THROW(WriteCinemaIndex(directory, { row }), std::invalid_argument);
  row.File.clear();
  EXPECT_THROW(WriteCinemaIndex(directory, { row }), std::invalid_argument);
  row.File = "ok.h5";
  row.Phi = std::nan("");
  EXPECT_THROW(WriteCinemaIndex(directory, { row }), std::invalid_argument);
}

} // namespace
