// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqVideoStreamToolbar
 * @brief The "Video Streaming" toolbar (issue 24): streams the active view
 * to RaySuite's native client and to a browser from the GUI.
 *
 * *Stream View* starts a stream of the active render view (a Render View or
 * a Render View (Video Delivery)) and shows the browser URL, token included,
 * in the toolbar (select and copy it); unchecking it stops the stream. While
 * it runs, a timer at the stream's frame rate applies the clients' mouse
 * input to the view's camera and pushes the view's picture (the server skips
 * unchanged tiles). The stream itself is raysuite_video's (gui_start,
 * gui_tick, gui_stop): the same code as stream_view in pvpython.
 *
 * A state proxy (misc/VideoStreamToolbar, registered as
 * raysuite_panels/VideoStream) mirrors the URL and token and takes requests
 * (start, stop, tick, grab the main window), so that Python in the GUI can
 * drive and check it.
 */
#ifndef pqVideoStreamToolbar_h
#define pqVideoStreamToolbar_h

#include <QToolBar>

#include "vtkSmartPointer.h"

class QAction;
class QLineEdit;
class QTimer;
class vtkObject;
class vtkSMProxy;

class pqVideoStreamToolbar : public QToolBar
{
  Q_OBJECT
  typedef QToolBar Superclass;

public:
  pqVideoStreamToolbar(QWidget* parent = nullptr);
  ~pqVideoStreamToolbar() override;

  static const char* StateGroup() { return "raysuite_panels"; }
  static const char* StateName() { return "VideoStream"; }

private Q_SLOTS:
  void onToggled(bool on);
  /// Applies the clients' input and pushes the view's picture.
  void tick();

private:
  bool start();
  void stop();
  /// The stream's own proxy (registered by raysuite_video.gui_start), or null.
  vtkSMProxy* streamProxy() const;
  vtkSMProxy* stateProxy();
  void onStateModified(vtkObject* caller, unsigned long event, void* callData);
  void publish(const QString& status);

  QAction* Stream = nullptr;
  QLineEdit* Url = nullptr;
  QTimer* Timer = nullptr;
  vtkSmartPointer<vtkSMProxy> State;
  unsigned long StateObserver = 0;
  bool Updating = false;
};

#endif
