#include "StreamTransport.h"

#include <algorithm>

namespace raysuite::video
{

TcpTransport::TcpTransport(
  TcpSocket socket, std::size_t frameLimit, std::vector<std::uint8_t> alreadyRead)
  : StreamTransport(frameLimit)
  , Socket(std::move(socket))
  , Peer(Socket.PeerAddress())
{
  Reader.Feed(alreadyRead.data(), alreadyRead.size());
}

void TcpTransport::Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout)
{
  Socket.SendAll(framed.data(), framed.size(), timeout);
}

MessageReader::Status StreamTransport::NextMessage(Message& message, std::string& error,
  std::chrono::milliseconds timeout,
  const std::function<bool(std::string&, std::chrono::milliseconds)>& more)
{
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  for (;;)
  {
    auto status = Reader.Next(message);
    if (status == MessageReader::Status::Error)
    {
      error = Reader.ErrorText();
    }
    if (status != MessageReader::Status::NeedMore)
    {
      return status;
    }
    if (!more(error, TimeLeft(deadline)))
    {
      return error.empty() ? MessageReader::Status::NeedMore : MessageReader::Status::Error;
    }
  }
}

MessageReader::Status TcpTransport::Receive(
  Message& message, std::string& error, std::chrono::milliseconds timeout)
{
  return NextMessage(message, error, timeout,
    [&](std::string&, std::chrono::milliseconds left)
    {
      // No more than the largest message allowed now: before a Hello, ~1 KB.
      std::uint8_t buffer[65536];
      const std::size_t got =
        Socket.Receive(buffer, std::min(sizeof(buffer), Reader.LargestMessage()), left);
      Reader.Feed(buffer, got);
      return got > 0;
    });
}

} // namespace raysuite::video
