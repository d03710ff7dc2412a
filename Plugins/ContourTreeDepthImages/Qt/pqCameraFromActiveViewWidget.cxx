// SPDX-License-Identifier: BSD-3-Clause
#include "pqCameraFromActiveViewWidget.h"

#include "pqActiveObjects.h"
#include "pqView.h"

#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMRenderViewProxy.h"

#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace
{
/// The view's properties and the writer's of the same name.
const char* const CameraProperties[] = { "CameraPosition", "CameraFocalPoint", "CameraViewUp",
  "CameraViewAngle", "CameraParallelProjection", "CameraParallelScale" };
const int GivenCamera = 1; // the writer's CameraMode "Given Camera"
} // namespace

pqCameraFromActiveViewWidget::pqCameraFromActiveViewWidget(
  vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent)
  : Superclass(proxy, parent)
{
  Q_UNUSED(property);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* button = new QPushButton("Camera from Active View", this);
  button->setObjectName("CameraFromActiveView");
  button->setToolTip(
    "Copy the active render view's camera and size into the Camera properties and "
    "set Camera Mode to Given Camera: the bundle is rendered as the view shows the data");
  layout->addWidget(button);
  this->Status = new QLabel(this);
  this->Status->setObjectName("CameraFromActiveViewStatus");
  this->Status->setWordWrap(true);
  layout->addWidget(this->Status);
  QObject::connect(
    button, &QPushButton::clicked, this, &pqCameraFromActiveViewWidget::copyFromActiveView);
  this->setShowLabel(false);
}

pqCameraFromActiveViewWidget::~pqCameraFromActiveViewWidget() = default;

void pqCameraFromActiveViewWidget::copyFromActiveView()
{
  this->copyFrom(pqActiveObjects::instance().activeView());
}

bool pqCameraFromActiveViewWidget::copyFrom(pqView* view)
{
  vtkSMProxy* source = view ? view->getProxy() : nullptr;
  auto* renderView = vtkSMRenderViewProxy::SafeDownCast(source);
  if (!renderView)
  {
    this->Status->setText("Make a render view active first.");
    return false;
  }
  renderView->SynchronizeCameraProperties(); // the camera as the user left it, not as last set
  vtkSMProxy* writer = this->proxy();
  for (const char* name : CameraProperties)
    vtkSMPropertyHelper(writer, name).Copy(vtkSMPropertyHelper(source, name));
  int size[2] = { 0, 0 };
  vtkSMPropertyHelper(source, "ViewSize").Get(size, 2);
  if (size[0] > 0 && size[1] > 0)
    vtkSMPropertyHelper(writer, "Resolution").Set(size, 2);
  vtkSMPropertyHelper(writer, "CameraMode").Set(GivenCamera);
  writer->UpdateVTKObjects();
  this->Status->setText(
    QString("Camera and size (%1 x %2) of %3.").arg(size[0]).arg(size[1]).arg(view->getSMName()));
  Q_EMIT this->changeAvailable();
  Q_EMIT this->changeFinished();
  return true;
}
