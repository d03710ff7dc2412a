#include "WebSocketTransport.h"

#include <algorithm>
#include <cstring>

namespace raysuite::video
{

WebSocketTransport::WebSocketTransport(TcpSocket socket, std::size_t frameLimit)
  : StreamTransport(frameLimit)
  , Socket(std::move(socket))
  , Peer(Socket.PeerAddress() + " (browser)")
{
}

void WebSocketTransport::SendFrame(std::uint8_t opcode, const std::uint8_t* data, std::size_t size,
  std::chrono::milliseconds timeout)
{
  std::uint8_t header[10];
  std::size_t length = 2;
  header[0] = static_cast<std::uint8_t>(0x80 | opcode); // FIN
  if (size < 126)
  {
    header[1] = static_cast<std::uint8_t>(size);
  }
  else if (size < 65536)
  {
    header[1] = 126;
    header[2] = static_cast<std::uint8_t>(size >> 8);
    header[3] = static_cast<std::uint8_t>(size);
    length = 4;
  }
  else
  {
    header[1] = 127;
    for (int i = 0; i < 8; ++i)
    {
      header[2 + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(size) >> (56 - 8 * i));
    }
    length = 10;
  }
  std::lock_guard<std::mutex> lock(SendMutex);
  Socket.SendAll(header, length, timeout);
  Socket.SendAll(data, size, timeout);
}

void WebSocketTransport::Send(
  const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout)
{
  SendFrame(0x2, framed.data(), framed.size(), timeout);
}

bool WebSocketTransport::Unwrap(std::string& error, std::chrono::milliseconds timeout)
{
  bool progressed = false;
  for (;;)
  {
    if (Raw.size() < 2)
    {
      return progressed;
    }
    const std::uint8_t opcode = Raw[0] & 0x0f;
    const bool masked = Raw[1] & 0x80;
    std::uint64_t size = Raw[1] & 0x7f;
    std::size_t offset = 2;
    if (size == 126)
    {
      if (Raw.size() < 4)
      {
        return progressed;
      }
      size = (static_cast<std::uint64_t>(Raw[2]) << 8) | Raw[3];
      offset = 4;
    }
    else if (size == 127)
    {
      if (Raw.size() < 10)
      {
        return progressed;
      }
      size = 0;
      for (int i = 0; i < 8; ++i)
      {
        size = (size << 8) | Raw[2 + i];
      }
      offset = 10;
    }
    if (!masked)
    {
      error = "unmasked WebSocket frame from a client";
      return false;
    }
    // One protocol message per frame: before a Hello, a Hello's size at most.
    if (size > Reader.LargestMessage())
    {
      error = "WebSocket frame of " + std::to_string(size) + " bytes exceeds the bound";
      return false;
    }
    if (Raw.size() < offset + 4 + size)
    {
      return progressed;
    }
    std::uint8_t mask[4];
    std::memcpy(mask, Raw.data() + offset, 4);
    std::uint8_t* payload = Raw.data() + offset + 4;
    for (std::uint64_t i = 0; i < size; ++i)
    {
      payload[i] ^= mask[i & 3];
    }
    if (opcode == 0x2 || opcode == 0x0)
    {
      Reader.Feed(payload, static_cast<std::size_t>(size));
    }
    else if (opcode == 0x8)
    {
      throw ConnectionClosed("browser closed the WebSocket");
    }
    else if (opcode == 0x9)
    {
      SendFrame(0xA, payload, static_cast<std::size_t>(size), timeout); // pong
    }
    else if (opcode != 0xA)
    {
      error = "WebSocket text or unknown frames are not part of the protocol";
      return false;
    }
    Raw.erase(Raw.begin(), Raw.begin() + static_cast<std::ptrdiff_t>(offset + 4 + size));
    progressed = true;
  }
}

MessageReader::Status WebSocketTransport::Receive(
  Message& message, std::string& error, std::chrono::milliseconds timeout)
{
  return NextMessage(message, error, timeout,
    [&](std::string& bad, std::chrono::milliseconds left)
    {
      std::uint8_t buffer[65536];
      constexpr std::size_t FrameHeader = 14;
      const std::size_t most = std::min(sizeof(buffer), Reader.LargestMessage() + FrameHeader);
      const std::size_t got = Socket.Receive(buffer, most, left);
      Raw.insert(Raw.end(), buffer, buffer + got);
      Unwrap(bad, timeout);
      return got > 0 && bad.empty();
    });
}

} // namespace raysuite::video
