#pragma once
// How protocol messages travel on one connection: plain TCP (native client)
// or WebSocket binary frames (browser). The pipeline sees only whole
// protocol messages.
#include "MessageReader.h"
#include "TcpSocket.h"

#include <chrono>
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::video {

class StreamTransport {
public:
  virtual ~StreamTransport() = default;
  /// Sends one framed protocol message (header + payload).
  virtual void Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) = 0;
  /// The next message: Ready, NeedMore (timeout, nothing whole yet) or Error
  /// (bad data: `error` says why; the connection is to be closed). Throws
  /// ConnectionClosed when the peer left.
  virtual MessageReader::Status Receive(Message& message, std::string& error, std::chrono::milliseconds timeout) = 0;
  virtual void Shutdown() = 0;
  virtual std::string PeerName() const = 0;
  /// "tcp" or "websocket".
  virtual const char* Kind() const = 0;

protected:
  /// The receive loop both transports share: the next whole message from
  /// `reader`, calling `more(error)` for bytes whenever it needs some;
  /// `more` returns false on timeout and sets `error` on bad data.
  static MessageReader::Status NextMessage(MessageReader& reader, Message& message, std::string& error,
    const std::function<bool(std::string&)>& more);
};

/// The protocol straight on a TCP socket.
class TcpTransport final : public StreamTransport {
public:
  TcpTransport(TcpSocket socket, std::size_t frameLimit, std::vector<std::uint8_t> alreadyRead = {});
  void Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) override;
  MessageReader::Status Receive(Message& message, std::string& error, std::chrono::milliseconds timeout) override;
  void Shutdown() override { Socket_.Shutdown(); }
  std::string PeerName() const override { return Peer_; }
  const char* Kind() const override { return "tcp"; }
  TcpSocket& Socket() { return Socket_; }

private:
  TcpSocket Socket_;
  MessageReader Reader_;
  std::string Peer_;
};

}  // namespace raysuite::video
