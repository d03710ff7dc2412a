// SPDX-License-Identifier: BSD-3-Clause
// Each knob of the Fluid Surface representation has one default: the core's
// (raysuite::fluid::SurfaceSettings / SurfaceShading, kept by vtkFluidSurfaceMapper)
// or, for the knobs the core does not know, the mapper's; the XML that
// ParaView shows must give the same.
#include "vtkFluidSurfaceMapper.h"

#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkXMLDataElement.h"
#include "vtkXMLUtilities.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <sstream>
#include <string>

namespace
{

/// default_values of every property element under the representation
/// proxy named "FluidSurfaceRepresentation", by property name.
std::map<std::string, std::string> XmlDefaults()
{
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(RAYSUITE_FLUID_SURFACE_XML));
  std::map<std::string, std::string> defaults;
  if (!root)
  {
    return defaults;
  }
  std::function<void(vtkXMLDataElement*)> walk = [&](vtkXMLDataElement* e) {
    const char* name = e->GetAttribute("name");
    const char* value = e->GetAttribute("default_values");
    if (name && value)
    {
      defaults.emplace(name, value);
    }
    for (int i = 0; i < e->GetNumberOfNestedElements(); ++i)
    {
      walk(e->GetNestedElement(i));
    }
  };
  for (int i = 0; i < root->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* group = root->GetNestedElement(i);
    for (int j = 0; j < group->GetNumberOfNestedElements(); ++j)
    {
      vtkXMLDataElement* proxy = group->GetNestedElement(j);
      const char* name = proxy->GetAttribute("name");
      if (name && std::string(name) == "FluidSurfaceRepresentation")
      {
        walk(proxy);
      }
    }
  }
  return defaults;
}

double AsNumber(const std::string& text)
{
  std::istringstream in(text);
  double value = 0.0;
  in >> value;
  EXPECT_TRUE(!in.fail()) << "not a number: " << text;
  return value;
}

} // namespace

TEST(FluidSurfaceKnobs, XmlDefaultsAreTheCoresDefaults)
{
  const std::map<std::string, std::string> xml = XmlDefaults();
  ASSERT_FALSE(xml.empty()) << "no FluidSurfaceRepresentation proxy in " << RAYSUITE_FLUID_SURFACE_XML;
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
  for (const auto& [name, value] : code)
  {
    const auto it = xml.find(name);
    ASSERT_NE(it, xml.end()) << name << " has no default_values in the XML";
    EXPECT_DOUBLE_EQ(AsNumber(it->second), value) << name << ": XML " << it->second << ", code " << value;
  }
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
