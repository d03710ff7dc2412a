#pragma once
// The native client's window (Qt): shows assembled frames as they complete
// and sends mouse and wheel events back to the servers.
#include "ClientSession.h"

#include <QImage>
#include <QTimer>
#include <QWidget>

namespace raysuite::video
{

class VideoWindow : public QWidget
{
public:
  explicit VideoWindow(ClientSession& session);

protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

private:
  void Poll();
  void Send(InputKind kind, const QPointF& position, Qt::MouseButtons buttons, float delta = 0);

  ClientSession& Session;
  QTimer Timer;
  std::vector<std::uint8_t> Rgba;
  QImage Image;
  std::uint64_t Frames = 0;
};

} // namespace raysuite::video
