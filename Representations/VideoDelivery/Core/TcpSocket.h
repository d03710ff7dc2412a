#pragma once
// A TCP socket (POSIX), owned; blocking calls with poll timeouts. Nagle off:
// a tile is one write and must not wait for the next.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace raysuite::video
{

class TcpSocket
{
public:
  TcpSocket() = default;
  explicit TcpSocket(int fd)
    : Fd(fd)
  {
  }
  ~TcpSocket() { Close(); }
  TcpSocket(TcpSocket&& other) noexcept
    : Fd(other.Fd)
  {
    other.Fd = -1;
  }
  TcpSocket& operator=(TcpSocket&& other) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;

  /// A listening socket; port 0 picks a free one (see LocalPort).
  static TcpSocket Listen(const std::string& address, int port, int backlog = 16);
  /// Connects within `timeout`; throws std::runtime_error with the reason.
  static TcpSocket Connect(const std::string& host, int port, std::chrono::milliseconds timeout);
  /// A connection, or an invalid socket when none came within `timeout`.
  TcpSocket Accept(std::chrono::milliseconds timeout) const;

  bool Valid() const { return Fd >= 0; }
  int Descriptor() const { return Fd; }
  int LocalPort() const;
  std::string PeerAddress() const;

  /// Writes everything or throws (peer gone). `timeout` bounds each wait for
  /// the peer to read; a client that stops reading longer fails the send.
  void SendAll(const void* data, std::size_t size, std::chrono::milliseconds timeout);
  /// Reads what is there (at most `size`), waiting up to `timeout`: returns 0
  /// on timeout, throws on error or when the peer closed.
  std::size_t Receive(void* data, std::size_t size, std::chrono::milliseconds timeout);
  /// Reads exactly `size` bytes within `timeout` in all (throws on close or
  /// timeout): a peer trickling bytes cannot stretch it.
  void ReceiveAll(void* data, std::size_t size, std::chrono::milliseconds timeout);
  /// Caps the kernel's send buffer: a backlog there is latency the
  /// pipeline cannot drop.
  void SetSendBuffer(int bytes);
  /// Wakes a thread blocked on this socket (other side sees end of stream).
  void Shutdown();
  void Close();

private:
  int Fd = -1;
};

using Deadline = std::chrono::steady_clock::time_point;
/// What is left until `deadline`; 0 once it passed.
std::chrono::milliseconds TimeLeft(Deadline deadline);

/// Thrown when the peer closed the connection.
struct ConnectionClosed : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

} // namespace raysuite::video
