// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqCameraFromActiveViewWidget
 * @brief One button in the Contour Tree Depth Image writer's properties
 * (issue 24): *Camera from Active View* copies the active render view's
 * camera (position, focal point, view up, view angle, parallel projection
 * and scale) and size into the writer's Camera properties and sets its
 * Camera Mode to Given Camera, so that the bundle is rendered as the user
 * sees the data.
 *
 * The XML names it on a command-less property:
 * `<Property name="CameraFromActiveView" panel_widget="raysuite_camera_from_active_view"/>`.
 */
#ifndef pqCameraFromActiveViewWidget_h
#define pqCameraFromActiveViewWidget_h

#include "pqPropertyWidget.h"

class QLabel;
class pqView;

class pqCameraFromActiveViewWidget : public pqPropertyWidget
{
  Q_OBJECT
  typedef pqPropertyWidget Superclass;

public:
  pqCameraFromActiveViewWidget(
    vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent = nullptr);
  ~pqCameraFromActiveViewWidget() override;

  /// Copies view's camera and size into the writer; false (and says why) for no render view.
  bool copyFrom(pqView* view);

private Q_SLOTS:
  void copyFromActiveView();

private:
  QLabel* Status = nullptr;
};

#endif
