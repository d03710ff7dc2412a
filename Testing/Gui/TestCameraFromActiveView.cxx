// SPDX-License-Identifier: BSD-3-Clause
// The Contour Tree Depth Image writer's "Camera from Active View" button
// (issue 24) in ParaView's own Qt machinery: the application core, a
// builtin session, the plugin loaded as Tools > Manage Plugins does, a
// render view with a camera of its own, and the writer's properties as the
// Save Data dialog builds them (pqProxyWidget). A click on the button must
// copy the view's camera and size into the writer and set Given Camera.
//
//   TestCameraFromActiveView PLUGIN.so [PICTURE.png]
// (PICTURE: the writer's properties after the click, for the docs)
#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqObjectBuilder.h"
#include "pqPVApplicationCore.h"
#include "pqPluginManager.h"
#include "pqProxyWidget.h"
#include "pqServer.h"
#include "pqServerResource.h"
#include "pqView.h"

#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSmartPointer.h"

#include <QApplication>
#include <QLabel>
#include <QPushButton>

#include <cmath>
#include <cstdio>
#include <vector>

namespace
{
int failures = 0;

void Check(bool ok, const char* what)
{
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what);
  failures += ok ? 0 : 1;
}

std::vector<double> Values(vtkSMProxy* proxy, const char* name)
{
  vtkSMPropertyHelper helper(proxy, name);
  std::vector<double> v(helper.GetNumberOfElements());
  for (unsigned int i = 0; i < v.size(); ++i)
    v[i] = helper.GetAsDouble(i);
  return v;
}

bool Same(vtkSMProxy* writer, vtkSMProxy* view, const char* name)
{
  const auto a = Values(writer, name), b = Values(view, name);
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-12)
      return false;
  return true;
}

const char* const Camera[] = { "CameraPosition", "CameraFocalPoint", "CameraViewUp",
  "CameraViewAngle", "CameraParallelProjection", "CameraParallelScale" };

bool CameraCopied(vtkSMProxy* writer, vtkSMProxy* view)
{
  for (const char* name : Camera)
    if (!Same(writer, view, name))
      return false;
  return true;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s PLUGIN.so\n", argv[0]);
    return 2;
  }
  QApplication app(argc, argv);
  pqPVApplicationCore core(argc, argv);
  pqServer* server = core.getObjectBuilder()->createServer(pqServerResource("builtin:"));
  pqActiveObjects::instance().setActiveServer(server);
  QString error;
  Check(core.getPluginManager()->loadExtension(server, argv[1], &error, false) ==
      pqPluginManager::LOADED,
    "the plugin loads");

  pqView* view = core.getObjectBuilder()->createView("RenderView", server);
  vtkSMProxy* viewProxy = view->getProxy();
  const double position[3] = { 3, -7, 5 }, focal[3] = { 0.5, 0.25, 0 }, up[3] = { 0, 0, 1 },
               size[2] = { 321, 123 };
  vtkSMPropertyHelper(viewProxy, "CameraPosition").Set(position, 3);
  vtkSMPropertyHelper(viewProxy, "CameraFocalPoint").Set(focal, 3);
  vtkSMPropertyHelper(viewProxy, "CameraViewUp").Set(up, 3);
  vtkSMPropertyHelper(viewProxy, "CameraViewAngle").Set(22.5);
  vtkSMPropertyHelper(viewProxy, "ViewSize").Set(0, int(size[0]));
  vtkSMPropertyHelper(viewProxy, "ViewSize").Set(1, int(size[1]));
  viewProxy->UpdateVTKObjects();
  pqActiveObjects::instance().setActiveView(view);

  vtkSmartPointer<vtkSMProxy> writer;
  writer.TakeReference(server->proxyManager()->NewProxy("writers", "ContourTreeDepthImageWriter"));
  Check(writer != nullptr, "the writer proxy exists");
  if (!writer)
    return 1;
  Check(!CameraCopied(writer, viewProxy),
    "negative control: the writer's default camera is not the view's");
  pqProxyWidget widget(writer);
  auto* button = widget.findChild<QPushButton*>("CameraFromActiveView");
  Check(button != nullptr, "the writer's properties show Camera from Active View");
  if (!button)
    return 1;
  button->click();
  Check(CameraCopied(writer, viewProxy), "a click copies the view's camera into the writer");
  Check(vtkSMPropertyHelper(writer, "CameraMode").GetAsInt() == 1, "Camera Mode is Given Camera");
  const int resolution[2] = { vtkSMPropertyHelper(writer, "Resolution").GetAsInt(0),
    vtkSMPropertyHelper(writer, "Resolution").GetAsInt(1) };
  Check(resolution[0] == int(size[0]) && resolution[1] == int(size[1]),
    "Resolution is the view's size");
  auto* status = widget.findChild<QLabel*>("CameraFromActiveViewStatus");
  std::printf("the button said: %s\n", status ? status->text().toUtf8().constData() : "(no label)");
  if (argc > 2)
  {
    widget.resize(420, widget.sizeHint().height());
    Check(widget.grab().save(argv[2]), "the writer's properties saved as a picture");
  }

  // No render view active: nothing copied, and it says so.
  vtkSMPropertyHelper(writer, "CameraMode").Set(0);
  pqActiveObjects::instance().setActiveView(nullptr);
  button->click();
  Check(vtkSMPropertyHelper(writer, "CameraMode").GetAsInt() == 0 && status &&
      status->text().contains("render view"),
    "with no render view active nothing is copied");
  std::printf("%s\n", failures ? "FAILED" : "PASSED");
  return failures ? 1 : 0;
}
