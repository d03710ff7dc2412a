// SPDX-License-Identifier: BSD-3-Clause
// The default_values of a ParaView proxy's properties, as its XML gives
// them: what the adapter tests hold against the code's defaults.
#pragma once

#include "vtkSmartPointer.h"
#include "vtkXMLDataElement.h"
#include "vtkXMLUtilities.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <sstream>
#include <string>

namespace raysuite::testing
{

/// default_values of every property element under the proxy named
/// proxyName (in any proxy group of file), by property name; empty when
/// the file or the proxy is not there.
inline std::map<std::string, std::string> XmlDefaults(
  const char* file, const std::string& proxyName)
{
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(file));
  std::map<std::string, std::string> defaults;
  if (!root)
  {
    return defaults;
  }
  std::function<void(vtkXMLDataElement*)> walk = [&](vtkXMLDataElement* e)
  {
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
      if (name && name == proxyName)
      {
        walk(proxy);
      }
    }
  }
  return defaults;
}

/// A default_values text as a number (a test failure when it is none).
inline double AsNumber(const std::string& text)
{
  std::istringstream in(text);
  double value = 0.0;
  in >> value;
  EXPECT_TRUE(!in.fail()) << "not a number: " << text;
  return value;
}

/// Every knob of code has a default_values in xml, equal to the code's.
inline void ExpectSameDefaults(const std::map<std::string, std::string>& xml,
  const std::map<std::string, double>& code, const char* file)
{
  ASSERT_FALSE(xml.empty()) << "no proxy, or no default_values, in " << file;
  for (const auto& [name, value] : code)
  {
    const auto it = xml.find(name);
    ASSERT_NE(it, xml.end()) << name << " has no default_values in " << file;
    EXPECT_DOUBLE_EQ(AsNumber(it->second), value)
      << name << ": XML " << it->second << ", code " << value;
  }
}

} // namespace raysuite::testing
