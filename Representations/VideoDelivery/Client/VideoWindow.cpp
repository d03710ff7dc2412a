#include "VideoWindow.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

namespace raysuite::video
{

VideoWindow::VideoWindow(ClientSession& session)
  : Session(session)
{
  setWindowTitle("RaySuite video stream");
  setMouseTracking(false);
  resize(960, 540);
  connect(&Timer, &QTimer::timeout, this, [this] { Poll(); });
  Timer.start(1);
}

void VideoWindow::Poll()
{
  int width = 0, height = 0;
  std::uint64_t number = 0;
  if (Session.NextFrame(Rgba, width, height, number, std::chrono::milliseconds(5)))
  {
    Image = QImage(Rgba.data(), width, height, width * 4, QImage::Format_RGBA8888);
    if (++Frames == 1)
    {
      resize(width, height);
    }
    update();
  }
}

void VideoWindow::paintEvent(QPaintEvent*)
{
  QPainter painter(this);
  if (!Image.isNull())
  {
    painter.drawImage(rect(), Image);
  }
}

void VideoWindow::Send(
  InputKind kind, const QPointF& position, Qt::MouseButtons buttons, float delta)
{
  InputEventMessage e;
  e.Kind = kind;
  e.X = static_cast<float>(position.x() / std::max(1, width()));
  e.Y = static_cast<float>(position.y() / std::max(1, height()));
  e.Buttons = static_cast<std::uint8_t>((buttons & Qt::LeftButton ? 1 : 0) |
    (buttons & Qt::MiddleButton ? 2 : 0) | (buttons & Qt::RightButton ? 4 : 0));
  e.Delta = delta;
  Session.SendInput(e);
}

void VideoWindow::mousePressEvent(QMouseEvent* event)
{
  Send(InputKind::MousePress, event->localPos(), event->buttons());
}
void VideoWindow::mouseReleaseEvent(QMouseEvent* event)
{
  Send(InputKind::MouseRelease, event->localPos(), event->buttons());
}
void VideoWindow::mouseMoveEvent(QMouseEvent* event)
{
  Send(InputKind::MouseMove, event->localPos(), event->buttons());
}
void VideoWindow::wheelEvent(QWheelEvent* event)
{
  Send(InputKind::Wheel, event->position(), event->buttons(),
    static_cast<float>(event->angleDelta().y() / 120.0));
}

} // namespace raysuite::video
