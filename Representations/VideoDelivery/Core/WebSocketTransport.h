#pragma once
// Protocol messages in WebSocket binary frames (RFC 6455): server frames
// unmasked, client frames must be masked; ping answered, close honoured,
// every frame size bounded before it is buffered.
#include "StreamTransport.h"

#include <mutex>

namespace raysuite::video
{

class WebSocketTransport final : public StreamTransport
{
public:
  WebSocketTransport(TcpSocket socket, std::size_t frameLimit);
  void Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) override;
  MessageReader::Status Receive(
    Message& message, std::string& error, std::chrono::milliseconds timeout) override;
  void Shutdown() override { Socket.Shutdown(); }
  std::string PeerName() const override { return Peer; }
  const char* Kind() const override { return "websocket"; }
  std::size_t Buffered() const override { return Reader.Buffered() + Raw.size(); }

private:
  // Parses whole WebSocket frames out of Raw into the message reader.
  bool Unwrap(std::string& error, std::chrono::milliseconds timeout);
  void SendFrame(std::uint8_t opcode, const std::uint8_t* data, std::size_t size,
    std::chrono::milliseconds timeout);

  TcpSocket Socket;
  std::vector<std::uint8_t> Raw;
  std::string Peer;
  std::mutex SendMutex;
};

} // namespace raysuite::video
