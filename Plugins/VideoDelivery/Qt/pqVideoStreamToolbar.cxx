// SPDX-License-Identifier: BSD-3-Clause
#include "pqVideoStreamToolbar.h"

#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqCoreUtilities.h"
#include "pqPluginManager.h"
#include "pqServer.h"
#include "pqView.h"

#include "vtkCommand.h"
#include "vtkPythonInterpreter.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMProxyDefinitionManager.h"
#include "vtkSMSessionProxyManager.h"

#include <QAction>
#include <QApplication>
#include <QLineEdit>
#include <QMainWindow>
#include <QPixmap>
#include <QTimer>

namespace
{
enum Request
{
  NONE = 0,
  START = 1,
  STOP = 2,
  TICK = 3,
  GRAB = 4
};

/// A Python string literal of text (for the few values handed to raysuite_video).
std::string PythonString(const QString& text)
{
  QString quoted = text;
  quoted.replace("\\", "\\\\").replace("'", "\\'");
  return "'" + quoted.toStdString() + "'";
}

vtkSMSessionProxyManager* ProxyManager()
{
  pqServer* server = pqActiveObjects::instance().activeServer();
  return server ? server->proxyManager() : nullptr;
}
} // namespace

pqVideoStreamToolbar::pqVideoStreamToolbar(QWidget* parent)
  : Superclass("Video Streaming", parent)
{
  this->setObjectName("RaySuiteVideoStreaming");
  this->Stream = this->addAction("Stream View");
  this->Stream->setObjectName("StreamView");
  this->Stream->setCheckable(true);
  this->Stream->setToolTip("Stream the active render view as H.264 to RaySuite's native client "
                           "(raysuite-video-client) and to a browser; uncheck to stop.");
  this->Url = new QLineEdit(this);
  this->Url->setObjectName("StreamUrl");
  this->Url->setReadOnly(true);
  this->Url->setMinimumWidth(360);
  this->Url->setPlaceholderText("not streaming");
  this->Url->setToolTip(
    "Open this URL (its token included) in a browser, or give it to raysuite-video-client --url.");
  this->addWidget(this->Url);
  this->Timer = new QTimer(this);
  QObject::connect(this->Stream, &QAction::toggled, this, &pqVideoStreamToolbar::onToggled);
  QObject::connect(this->Timer, &QTimer::timeout, this, &pqVideoStreamToolbar::tick);
  // The state proxy needs the plugin's proxy definitions, loaded after the toolbar.
  QObject::connect(pqApplicationCore::instance()->getPluginManager(),
    &pqPluginManager::pluginsUpdated, this, [this]() { this->stateProxy(); });
  this->stateProxy();
}

pqVideoStreamToolbar::~pqVideoStreamToolbar()
{
  if (this->State && this->StateObserver)
    this->State->RemoveObserver(this->StateObserver);
}

void pqVideoStreamToolbar::onToggled(bool on)
{
  if (on && !this->start())
  {
    const QSignalBlocker block(this->Stream);
    this->Stream->setChecked(false);
    this->publish("could not start streaming (see Output Messages)");
  }
  else if (!on)
    this->stop();
}

bool pqVideoStreamToolbar::start()
{
  QString connectionFile;
  if (vtkSMProxy* state = this->stateProxy())
    connectionFile = vtkSMPropertyHelper(state, "ConnectionFile").GetAsString();
  vtkPythonInterpreter::RunSimpleString(
    ("import raysuite_video\nraysuite_video.gui_start(connection_file=" +
      PythonString(connectionFile) + ")\n")
      .c_str());
  vtkSMProxy* stream = this->streamProxy();
  if (!stream)
    return false;
  stream->UpdatePropertyInformation();
  this->Url->setText(vtkSMPropertyHelper(stream, "Url").GetAsString());
  const int rate = vtkSMPropertyHelper(stream, "FrameRate").GetAsInt();
  this->Timer->start(1000 / (rate > 0 ? rate : 60));
  this->publish("streaming");
  return true;
}

void pqVideoStreamToolbar::stop()
{
  this->Timer->stop();
  vtkPythonInterpreter::RunSimpleString("import raysuite_video\nraysuite_video.gui_stop()\n");
  this->Url->clear();
  this->publish("stopped");
}

void pqVideoStreamToolbar::tick()
{
  vtkPythonInterpreter::RunSimpleString("import raysuite_video\nraysuite_video.gui_tick()\n");
}

vtkSMProxy* pqVideoStreamToolbar::streamProxy() const
{
  vtkSMSessionProxyManager* pxm = ProxyManager();
  return pxm ? pxm->GetProxy("raysuite_streams", "GUIStream") : nullptr;
}

vtkSMProxy* pqVideoStreamToolbar::stateProxy()
{
  vtkSMSessionProxyManager* pxm = ProxyManager();
  if (!pxm)
    return nullptr;
  if (this->State && pxm->GetProxy(StateGroup(), StateName()) == this->State)
    return this->State;
  if (!pxm->GetProxyDefinitionManager()->HasDefinition("misc", "VideoStreamToolbar"))
    return nullptr;
  if (this->State && this->StateObserver)
    this->State->RemoveObserver(this->StateObserver);
  this->State.TakeReference(pxm->NewProxy("misc", "VideoStreamToolbar"));
  if (!this->State)
    return nullptr;
  pxm->RegisterProxy(StateGroup(), StateName(), this->State);
  this->StateObserver = this->State->AddObserver(
    vtkCommand::PropertyModifiedEvent, this, &pqVideoStreamToolbar::onStateModified);
  return this->State;
}

void pqVideoStreamToolbar::onStateModified(vtkObject*, unsigned long, void* callData)
{
  if (this->Updating || !callData || std::string(static_cast<const char*>(callData)) != "Request")
    return;
  const int request = vtkSMPropertyHelper(this->State, "Request").GetAsInt();
  if (request == START)
    this->Stream->setChecked(true);
  else if (request == STOP)
    this->Stream->setChecked(false);
  else if (request == TICK)
    this->tick();
  else if (request == GRAB)
  {
    const QString path = vtkSMPropertyHelper(this->State, "GrabFile").GetAsString();
    QMainWindow* window = qobject_cast<QMainWindow*>(pqCoreUtilities::mainWidget());
    if (window && window->width() < 1600)
      window->resize(1600, window->height()); // room for the URL beside the other toolbars
    QApplication::processEvents(); // a script holds the event loop: lay out and paint first
    this->publish(
      window && window->grab().save(path) ? "grabbed" : "could not grab the main window");
  }
  if (request != NONE)
  {
    this->Updating = true;
    vtkSMPropertyHelper(this->State, "Request").Set(NONE);
    this->Updating = false;
  }
}

void pqVideoStreamToolbar::publish(const QString& status)
{
  vtkSMProxy* state = this->stateProxy();
  if (!state)
    return;
  this->Updating = true;
  vtkSMPropertyHelper(state, "Url").Set(this->Url->text().toUtf8().constData());
  vtkSMPropertyHelper(state, "Streaming").Set(this->Stream->isChecked() ? 1 : 0);
  vtkSMPropertyHelper(state, "Status").Set(status.toUtf8().constData());
  this->Updating = false;
}
