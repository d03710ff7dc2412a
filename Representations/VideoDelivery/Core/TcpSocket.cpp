#include "TcpSocket.h"

#include <algorithm>
#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace raysuite::video
{
namespace
{

std::runtime_error SystemError(const std::string& what)
{
  return std::runtime_error(what + ": " + std::strerror(errno));
}

// Waits for `events`; false on timeout.
bool Wait(int fd, short events, std::chrono::milliseconds timeout)
{
  pollfd p{ fd, events, 0 };
  for (;;)
  {
    int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready > 0)
    {
      return true;
    }
    if (ready == 0)
    {
      return false;
    }
    if (errno != EINTR)
    {
      throw SystemError("poll");
    }
  }
}

void TuneConnection(int fd)
{
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}

} // namespace

TcpSocket& TcpSocket::operator=(TcpSocket&& other) noexcept
{
  if (this != &other)
  {
    Close();
    Fd = other.Fd;
    other.Fd = -1;
  }
  return *this;
}

TcpSocket TcpSocket::Listen(const std::string& address, int port, int backlog)
{
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (int status =
        ::getaddrinfo(address.empty() ? nullptr : address.c_str(), service.c_str(), &hints, &found))
  {
    throw std::runtime_error("cannot resolve " + address + ": " + ::gai_strerror(status));
  }
  TcpSocket socket(
    ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol));
  if (!socket.Valid())
  {
    ::freeaddrinfo(found);
    throw SystemError("socket");
  }
  int one = 1;
  ::setsockopt(socket.Fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  int status = ::bind(socket.Fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (status != 0)
  {
    throw SystemError("cannot listen on " + address + ":" + service);
  }
  if (::listen(socket.Fd, backlog) != 0)
  {
    throw SystemError("listen");
  }
  return socket;
}

TcpSocket TcpSocket::Connect(const std::string& host, int port, std::chrono::milliseconds timeout)
{
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (int status = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found))
  {
    throw std::runtime_error("cannot resolve " + host + ": " + ::gai_strerror(status));
  }
  TcpSocket socket(::socket(
    found->ai_family, found->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, found->ai_protocol));
  if (!socket.Valid())
  {
    ::freeaddrinfo(found);
    throw SystemError("socket");
  }
  int status = ::connect(socket.Fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (status != 0 && errno != EINPROGRESS)
  {
    throw SystemError("cannot connect to " + host + ":" + service);
  }
  if (status != 0)
  {
    if (!Wait(socket.Fd, POLLOUT, timeout))
    {
      throw std::runtime_error("cannot connect to " + host + ":" + service + ": timed out");
    }
    int error = 0;
    socklen_t length = sizeof(error);
    ::getsockopt(socket.Fd, SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0)
    {
      errno = error;
      throw SystemError("cannot connect to " + host + ":" + service);
    }
  }
  ::fcntl(socket.Fd, F_SETFL, ::fcntl(socket.Fd, F_GETFL) & ~O_NONBLOCK);
  TuneConnection(socket.Fd);
  return socket;
}

TcpSocket TcpSocket::Accept(std::chrono::milliseconds timeout) const
{
  if (!Wait(Fd, POLLIN, timeout))
  {
    return TcpSocket();
  }
  int fd = ::accept4(Fd, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0)
  {
    return TcpSocket(); // the client gave up in between, or the listener closed
  }
  TuneConnection(fd);
  return TcpSocket(fd);
}

int TcpSocket::LocalPort() const
{
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  if (::getsockname(Fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
  {
    throw SystemError("getsockname");
  }
  return address.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&address)->sin6_port)
                                       : ntohs(reinterpret_cast<sockaddr_in*>(&address)->sin_port);
}

std::string TcpSocket::PeerAddress() const
{
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  if (::getpeername(Fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
  {
    return "?";
  }
  char host[NI_MAXHOST] = {}, port[NI_MAXSERV] = {};
  ::getnameinfo(reinterpret_cast<sockaddr*>(&address), length, host, sizeof(host), port,
    sizeof(port), NI_NUMERICHOST | NI_NUMERICSERV);
  return std::string(host) + ":" + port;
}

void TcpSocket::SendAll(const void* data, std::size_t size, std::chrono::milliseconds timeout)
{
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  while (size > 0)
  {
    ssize_t sent = ::send(Fd, bytes, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent > 0)
    {
      bytes += sent;
      size -= static_cast<std::size_t>(sent);
      continue;
    }
    if (sent < 0 && errno == EINTR)
    {
      continue;
    }
    if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
    {
      if (!Wait(Fd, POLLOUT, timeout))
      {
        throw std::runtime_error("peer stopped reading");
      }
      continue;
    }
    throw ConnectionClosed(std::string("send: ") + std::strerror(errno));
  }
}

std::size_t TcpSocket::Receive(void* data, std::size_t size, std::chrono::milliseconds timeout)
{
  if (!Wait(Fd, POLLIN, timeout))
  {
    return 0;
  }
  for (;;)
  {
    ssize_t got = ::recv(Fd, data, size, 0);
    if (got > 0)
    {
      return static_cast<std::size_t>(got);
    }
    if (got == 0)
    {
      throw ConnectionClosed("connection closed by peer");
    }
    if (errno != EINTR)
    {
      throw ConnectionClosed(std::string("recv: ") + std::strerror(errno));
    }
  }
}

std::chrono::milliseconds TimeLeft(Deadline deadline)
{
  const auto left =
    std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return std::max(left, std::chrono::milliseconds(0));
}

void TcpSocket::ReceiveAll(void* data, std::size_t size, std::chrono::milliseconds timeout)
{
  auto* bytes = static_cast<std::uint8_t*>(data);
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  while (size > 0)
  {
    std::size_t got = Receive(bytes, size, TimeLeft(deadline));
    if (got == 0)
    {
      throw std::runtime_error("timed out waiting for the peer");
    }
    bytes += got;
    size -= got;
  }
}

void TcpSocket::SetSendBuffer(int bytes)
{
  ::setsockopt(Fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof(bytes));
}

void TcpSocket::Shutdown()
{
  if (Fd >= 0)
  {
    ::shutdown(Fd, SHUT_RDWR);
  }
}

void TcpSocket::Close()
{
  if (Fd >= 0)
  {
    ::close(Fd);
    Fd = -1;
  }
}

} // namespace raysuite::video
