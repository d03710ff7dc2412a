// SPDX-License-Identifier: BSD-3-Clause
// Every knob of every RaySuite filter, reader, writer and server proxy has
// the same default in the XML that ParaView shows as in the VTK class it
// sets: a fresh object's Get<Name>() equals the XML's default_values. The
// objects are made and asked through ParaView's own client-server wrapping
// (the plugins' CS libraries), as ParaView reads an information property,
// so no class needs a test of its own. Representations are held against
// their mappers by TestFluidSurfaceKnobs and TestTaskVolumeKnobs; views
// need ParaView's process module and are left to the pvbatch tests.
#include "vtkClientServerInterpreter.h"
#include "vtkClientServerStream.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"
#include "vtkXMLDataElement.h"
#include "vtkXMLUtilities.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern "C"
{
  void RaySuiteFluidSurfaceCS_Initialize(vtkClientServerInterpreter*);
  void RaySuiteFluidSurfaceRenderingCS_Initialize(vtkClientServerInterpreter*);
  void RaySuiteContourTreeDepthImagesCS_Initialize(vtkClientServerInterpreter*);
  void RaySuiteContourTreeDepthImagesReadersCS_Initialize(vtkClientServerInterpreter*);
  void RaySuiteTaskVolumeRenderingCS_Initialize(vtkClientServerInterpreter*);
  void RaySuiteVideoDeliveryCS_Initialize(vtkClientServerInterpreter*);
}

namespace
{

/// One property of a proxy with a default and a Set<Name> command.
struct Knob
{
  std::string File, Proxy, Class, Property, Getter, Type, Defaults;
};

/// The knobs of the proxies with a VTK class in file (representations
/// excepted): numeric and string properties with default_values and a
/// single Set... command, not information-only.
std::vector<Knob> KnobsOf(const std::string& file)
{
  std::vector<Knob> knobs;
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(file.c_str()));
  EXPECT_TRUE(root) << "cannot read " << file;
  if (!root)
  {
    return knobs;
  }
  for (int g = 0; g < root->GetNumberOfNestedElements(); ++g)
  {
    vtkXMLDataElement* group = root->GetNestedElement(g);
    const char* groupName = group->GetAttribute("name");
    if (groupName && std::string(groupName) == "views")
    {
      continue; // a view needs ParaView's process module (pvbatch tests hold its knobs)
    }
    for (int p = 0; p < group->GetNumberOfNestedElements(); ++p)
    {
      vtkXMLDataElement* proxy = group->GetNestedElement(p);
      const char* cls = proxy->GetAttribute("class");
      if (!cls || std::string(proxy->GetName()) == "RepresentationProxy")
      {
        continue;
      }
      for (int k = 0; k < proxy->GetNumberOfNestedElements(); ++k)
      {
        vtkXMLDataElement* e = proxy->GetNestedElement(k);
        const std::string type = e->GetName();
        const char* command = e->GetAttribute("command");
        const char* defaults = e->GetAttribute("default_values");
        const char* info = e->GetAttribute("information_only");
        const char* repeat = e->GetAttribute("repeat_command");
        if (type.find("VectorProperty") == std::string::npos || !command || !defaults ||
          (info && std::string(info) == "1") || (repeat && std::string(repeat) == "1") ||
          std::string(command).rfind("Set", 0) != 0 ||
          std::string(command) == "SetInputArrayToProcess")
        {
          continue;
        }
        knobs.push_back({ file, proxy->GetAttribute("name"), cls, e->GetAttribute("name"),
          "Get" + std::string(command).substr(3), type, defaults });
      }
    }
  }
  return knobs;
}

std::vector<std::string> Words(const std::string& text)
{
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
  {
    words.push_back(w);
  }
  return words;
}

class PluginXml : public ::testing::Test
{
protected:
  void SetUp() override
  {
    RaySuiteFluidSurfaceCS_Initialize(this->Interpreter);
    RaySuiteFluidSurfaceRenderingCS_Initialize(this->Interpreter);
    RaySuiteContourTreeDepthImagesCS_Initialize(this->Interpreter);
    RaySuiteContourTreeDepthImagesReadersCS_Initialize(this->Interpreter);
    RaySuiteTaskVolumeRenderingCS_Initialize(this->Interpreter);
    RaySuiteVideoDeliveryCS_Initialize(this->Interpreter);
  }

  /// A fresh object of cls; false when the wrapping does not know it.
  bool Make(const std::string& cls, vtkClientServerID id)
  {
    vtkClientServerStream s;
    s << vtkClientServerStream::New << cls.c_str() << id << vtkClientServerStream::End;
    return this->Interpreter->ProcessStream(s) != 0;
  }

  /// What getter returns, as text (numbers with all their digits); false
  /// when there is no such getter.
  bool Ask(vtkClientServerID id, const std::string& getter, std::vector<std::string>& values)
  {
    vtkClientServerStream s;
    s << vtkClientServerStream::Invoke << id << getter.c_str() << vtkClientServerStream::End;
    const int previous = vtkObject::GetGlobalWarningDisplay();
    vtkObject::GlobalWarningDisplayOff(); // a missing getter is answered below
    const bool ok = this->Interpreter->ProcessStream(s) != 0;
    vtkObject::SetGlobalWarningDisplay(previous);
    if (!ok)
    {
      return false;
    }
    const vtkClientServerStream& r = this->Interpreter->GetLastResult();
    values.clear();
    if (r.GetNumberOfMessages() < 1 || r.GetNumberOfArguments(0) < 1)
    {
      return false;
    }
    const char* text = nullptr;
    if (r.GetArgument(0, 0, &text))
    {
      values.emplace_back(text ? text : "");
      return true;
    }
    vtkTypeUInt32 length = 0;
    if (r.GetArgumentLength(0, 0, &length) && length > 0)
    {
      std::vector<double> array(length);
      if (!r.GetArgument(0, 0, array.data(), length))
      {
        return false;
      }
      for (double v : array)
      {
        values.push_back(Number(v));
      }
      return true;
    }
    double value = 0;
    bool flag = false;
    if (r.GetArgument(0, 0, &value))
    {
      values.push_back(Number(value));
    }
    else if (r.GetArgument(0, 0, &flag))
    {
      values.push_back(flag ? "1" : "0");
    }
    else
    {
      return false;
    }
    return true;
  }

  static std::string Number(double v)
  {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
  }

  vtkNew<vtkClientServerInterpreter> Interpreter;
};

/// The plugins' XML files: Plugins/<Part>/*.xml.
std::vector<std::string> XmlFiles()
{
  std::vector<std::string> files;
  for (const auto& part : std::filesystem::directory_iterator(RAYSUITE_PLUGINS_DIR))
  {
    for (const auto& f : std::filesystem::directory_iterator(part.path()))
    {
      if (f.path().extension() == ".xml")
      {
        files.push_back(f.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

} // namespace

TEST_F(PluginXml, EveryDefaultIsTheVtkClassDefault)
{
  std::set<std::string> checkedClasses;
  int checked = 0, id = 1;
  std::vector<std::string> noGetter;
  for (const std::string& file : XmlFiles())
  {
    for (const Knob& knob : KnobsOf(file))
    {
      const vtkClientServerID object(vtkTypeUInt32(id++));
      ASSERT_TRUE(this->Make(knob.Class, object))
        << knob.Class << " is not wrapped (" << knob.File << ")";
      std::vector<std::string> code;
      if (!this->Ask(object, knob.Getter, code))
      {
        noGetter.push_back(knob.Class + "::" + knob.Getter);
        continue;
      }
      const std::vector<std::string> xml = Words(knob.Defaults);
      if (knob.Type == "StringVectorProperty")
      {
        ASSERT_EQ(code.size(), 1u);
        EXPECT_EQ(knob.Defaults, code[0]) << knob.Proxy << "." << knob.Property;
      }
      else
      {
        ASSERT_EQ(code.size(), xml.size())
          << knob.Proxy << "." << knob.Property << ": " << knob.Defaults;
        for (std::size_t i = 0; i < xml.size(); ++i)
        {
          EXPECT_DOUBLE_EQ(
            std::strtod(xml[i].c_str(), nullptr), std::strtod(code[i].c_str(), nullptr))
            << knob.Proxy << "." << knob.Property << "[" << i << "]: XML " << knob.Defaults << ", "
            << knob.Class << "::" << knob.Getter << "() " << code[i];
        }
      }
      checkedClasses.insert(knob.Class);
      ++checked;
    }
  }
  // Knobs whose class has a setter only (ParaView needs no getter): listed,
  // so that a new one is a decision, not an accident.
  const std::set<std::string> allowedWithoutGetter = {};
  for (const std::string& g : noGetter)
  {
    EXPECT_TRUE(allowedWithoutGetter.count(g))
      << "no getter to check the XML default against: " << g;
  }
  EXPECT_GE(checked, 60) << "the XML walk found too few knobs";
  EXPECT_GE(checkedClasses.size(), 6u);
  std::cout << checked << " defaults of " << checkedClasses.size() << " classes checked\n";
}

// The check sees a changed default: a knob set away from the XML's
// default no longer matches (the negative control of the test above).
TEST_F(PluginXml, AChangedDefaultIsSeen)
{
  const vtkClientServerID object(1);
  ASSERT_TRUE(this->Make("vtkAnisotropicKernels", object));
  vtkClientServerStream s;
  s << vtkClientServerStream::Invoke << object << "SetLambda" << 0.5 << vtkClientServerStream::End;
  ASSERT_TRUE(this->Interpreter->ProcessStream(s));
  std::vector<std::string> code;
  ASSERT_TRUE(this->Ask(object, "GetLambda", code));
  std::string xml;
  for (const std::string& file : XmlFiles())
  {
    for (const Knob& knob : KnobsOf(file))
    {
      if (knob.Class == "vtkAnisotropicKernels" && knob.Getter == "GetLambda")
      {
        xml = knob.Defaults;
      }
    }
  }
  ASSERT_FALSE(xml.empty());
  EXPECT_NE(std::strtod(xml.c_str(), nullptr), std::strtod(code.at(0).c_str(), nullptr));
  EXPECT_FALSE(this->Ask(object, "GetNoSuchKnob", code))
    << "a missing getter is reported, not read as 0";
}
