// SPDX-License-Identifier: BSD-3-Clause
// Each knob of the Task Volume display has one default: the core's
// (raysuite::tv::TaskVolumeOptions and its RayCastOptions, kept by
// vtkTaskVolumeMapper) or, for the block size the core does not know, the
// mapper's; the XML that ParaView shows must give the same.
#include "vtkTaskVolumeMapper.h"

#include "XmlDefaults.h"

#include "vtkNew.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace
{
std::map<std::string, std::string> XmlDefaults()
{
  return raysuite::testing::XmlDefaults(RAYSUITE_TASK_VOLUME_XML, "TaskVolumeRepresentation");
}

std::map<std::string, double> CodeDefaults(vtkTaskVolumeMapper* mapper)
{
  return {
    { "BlockSize", mapper->GetBlockSize() },
    { "TileSize", mapper->GetTileSize() },
    { "SampleDistance", mapper->GetSampleDistance() },
    { "SkipEmptyBlocks", mapper->GetSkipEmptyBlocks() ? 1.0 : 0.0 },
    { "OpacityCulling", mapper->GetOpacityCulling() ? 1.0 : 0.0 },
    { "PriorityScheduling", mapper->GetPriorityScheduling() ? 1.0 : 0.0 },
    { "EarlyTermination", mapper->GetEarlyTermination() },
  };
}
} // namespace

TEST(TaskVolumeKnobs, XmlDefaultsAreTheCoresDefaults)
{
  vtkNew<vtkTaskVolumeMapper> mapper; // the core's defaults, and the mapper's block size
  std::map<std::string, double> code = CodeDefaults(mapper);
  std::map<std::string, std::string> xml = XmlDefaults();
  // The core keeps the early termination in single precision, as the rays
  // use it: the XML's 0.996 as a float.
  ASSERT_TRUE(xml.count("EarlyTermination"));
  EXPECT_EQ(
    float(raysuite::testing::AsNumber(xml["EarlyTermination"])), float(code["EarlyTermination"]));
  xml.erase("EarlyTermination");
  code.erase("EarlyTermination");
  raysuite::testing::ExpectSameDefaults(xml, code, RAYSUITE_TASK_VOLUME_XML);
}

// The check sees a wrong default (the negative control of the test above).
TEST(TaskVolumeKnobs, AChangedDefaultIsSeen)
{
  const std::map<std::string, std::string> xml = XmlDefaults();
  ASSERT_TRUE(xml.count("TileSize") && xml.count("EarlyTermination"));
  vtkNew<vtkTaskVolumeMapper> mapper;
  mapper->SetTileSize(2 * mapper->GetTileSize());
  mapper->SetEarlyTermination(0.99);
  EXPECT_NE(raysuite::testing::AsNumber(xml.at("TileSize")), mapper->GetTileSize());
  EXPECT_NE(float(raysuite::testing::AsNumber(xml.at("EarlyTermination"))),
    float(mapper->GetEarlyTermination()));
}

// A knob set to its value again is no change; out of range is clamped.
TEST(TaskVolumeKnobs, SettingTheSameValueIsNoChange)
{
  vtkNew<vtkTaskVolumeMapper> mapper;
  const vtkMTimeType before = mapper->GetMTime();
  mapper->SetTileSize(mapper->GetTileSize());
  mapper->SetSampleDistance(mapper->GetSampleDistance());
  EXPECT_EQ(mapper->GetMTime(), before);
  mapper->SetEarlyTermination(0.1); // clamped to 0.5
  EXPECT_EQ(mapper->GetEarlyTermination(), 0.5);
  EXPECT_GT(mapper->GetMTime(), before);
}
