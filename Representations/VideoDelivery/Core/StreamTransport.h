#pragma once
// How protocol messages travel on one connection: plain TCP (native client)
// or WebSocket binary frames (browser). The pipeline sees only whole
// protocol messages.
#include "MessageReader.h"
#include "TcpSocket.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::video
{

class StreamTransport
{
public:
  virtual ~StreamTransport() = default;
  /// Sends one framed protocol message (header + payload).
  virtual void Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) = 0;
  /// The next message within `timeout` in all (however the bytes trickle):
  /// Ready, NeedMore (timeout, nothing whole yet) or Error (bad data or an
  /// unexpected type: `error` says why; the connection is to be closed).
  /// Throws ConnectionClosed when the peer left.
  virtual MessageReader::Status Receive(
    Message& message, std::string& error, std::chrono::milliseconds timeout) = 0;
  /// Only these message types are accepted from the peer from now on.
  void Allow(std::initializer_list<MessageType> types) { Reader.Allow(types); }
  /// Bytes of the peer's messages held now (bounded by the allowed types).
  virtual std::size_t Buffered() const { return Reader.Buffered(); }
  virtual void Shutdown() = 0;
  virtual std::string PeerName() const = 0;
  /// "tcp" or "websocket".
  virtual const char* Kind() const = 0;

protected:
  explicit StreamTransport(std::size_t frameLimit)
    : Reader(frameLimit)
  {
  }
  /// The receive loop both transports share: the next whole message from
  /// Reader, calling `more(error, timeLeft)` for bytes whenever it needs
  /// some; `more` returns false on timeout and sets `error` on bad data.
  MessageReader::Status NextMessage(Message& message, std::string& error,
    std::chrono::milliseconds timeout,
    const std::function<bool(std::string&, std::chrono::milliseconds)>& more);

  MessageReader Reader;
};

/// The protocol straight on a TCP socket.
class TcpTransport final : public StreamTransport
{
public:
  TcpTransport(
    TcpSocket socket, std::size_t frameLimit, std::vector<std::uint8_t> alreadyRead = {});
  void Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) override;
  MessageReader::Status Receive(
    Message& message, std::string& error, std::chrono::milliseconds timeout) override;
  void Shutdown() override { Socket.Shutdown(); }
  std::string PeerName() const override { return Peer; }
  const char* Kind() const override { return "tcp"; }
  TcpSocket& GetSocket() { return Socket; }

private:
  TcpSocket Socket;
  std::string Peer;
};

} // namespace raysuite::video
