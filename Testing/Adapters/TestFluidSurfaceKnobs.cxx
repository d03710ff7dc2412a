// SPDX-License-Identifier: BSD-3-Clause
// Each knob of the Fluid Surface representation has one default: the core's
// (raysuite::fluid::SurfaceSettings / SurfaceShading, kept by vtkFluidSurfaceMapper)
// or, for the knobs the core does not know, the mapper's; the XML that
// ParaView shows must give the same.
#include "vtkFluidSurfaceMapper.h"

#include "XmlDefaults.h"

#include "vtkNew.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

using raysuite::testing::AsNumber;

namespace
{
std::map<std::string, std::string> XmlDefaults()
{
  return raysuite::testing::XmlDefaults(RAYSUITE_FLUID_SURFACE_XML, "FluidSurfaceRepresentation");
}
} // namespace

TEST(FluidSurfaceKnobs, XmlDefaultsAreTheCoresDefaults)
{
  const std::map<std::string, std::string> xml = XmlDefaults();
  vtkNew<vtkFluidSurfaceMapper> mapper; // the core's defaults, and the mapper's own
  const std::map<std::string, double> code = {
    { "SurfaceThreshold", mapper->GetSurfaceThreshold() },
    { "SamplingStep", mapper->GetSamplingStep() },
    { "BisectionSteps", mapper->GetBisectionSteps() },
    { "OffsetCulling", mapper->GetOffsetCulling() ? 1.0 : 0.0 },
    { "CullingOffset", mapper->GetCullingOffset() },
    { "TraversalSegment", mapper->GetTraversalSegment() },
    { "ScreenTileSize", mapper->GetScreenTileSize() },
    { "AmbientOcclusionSamples", mapper->GetAmbientOcclusionSamples() },
    { "AmbientOcclusionDistance", mapper->GetAmbientOcclusionDistance() },
    { "Shadows", mapper->GetShadows() ? 1.0 : 0.0 },
    { "OpacityCutoff", mapper->GetOpacityCutoff() },
    { "MaxLayers", mapper->GetMaxLayers() },
    { "SecondaryRaysOverRanks", mapper->GetSecondaryRaysOverRanks() },
    { "OccluderGridCells", mapper->GetOccluderGridCells() },
  };
  raysuite::testing::ExpectSameDefaults(xml, code, RAYSUITE_FLUID_SURFACE_XML);
}

// The check sees a wrong default: a mapper whose knob was changed no longer
// matches the XML (the negative control of the test above).
TEST(FluidSurfaceKnobs, AChangedDefaultIsSeen)
{
  const std::map<std::string, std::string> xml = XmlDefaults();
  ASSERT_TRUE(xml.count("SamplingStep"));
  vtkNew<vtkFluidSurfaceMapper> mapper;
  mapper->SetSamplingStep(2.0 * mapper->GetSamplingStep());
  EXPECT_NE(AsNumber(xml.at("SamplingStep")), mapper->GetSamplingStep());
}

// Setting a knob to its value again is no change (no Modified(), no render).
TEST(FluidSurfaceKnobs, SettingTheSameValueIsNoChange)
{
  vtkNew<vtkFluidSurfaceMapper> mapper;
  const vtkMTimeType before = mapper->GetMTime();
  mapper->SetSamplingStep(mapper->GetSamplingStep());
  mapper->SetMaxLayers(mapper->GetMaxLayers());
  EXPECT_EQ(mapper->GetMTime(), before);
  mapper->SetMaxLayers(1000); // clamped to 256
  EXPECT_EQ(mapper->GetMaxLayers(), 256);
  EXPECT_GT(mapper->GetMTime(), before);
}
