#include "MessageReader.h"

#include <algorithm>
#include <cstring>

namespace raysuite::video
{
namespace
{

struct Header
{
  std::uint32_t Magic;
  std::uint16_t Version;
  std::uint16_t Type;
  std::uint32_t Length;
};

Header ReadHeader(const std::uint8_t* bytes)
{
  Header h{};
  std::memcpy(&h.Magic, bytes, 4);
  std::memcpy(&h.Version, bytes + 4, 2);
  std::memcpy(&h.Type, bytes + 6, 2);
  std::memcpy(&h.Length, bytes + 8, 4);
  return h;
}

} // namespace

void MessageReader::Feed(const std::uint8_t* data, std::size_t size)
{
  if (!Error.empty())
  {
    return;
  }
  // Drop consumed bytes before growing, so the buffer stays one message big.
  if (Start > 0 && Start == Buffer.size())
  {
    Buffer.clear();
    Start = 0;
  }
  else if (Start > (1u << 16) && Start * 2 > Buffer.size())
  {
    Buffer.erase(Buffer.begin(), Buffer.begin() + static_cast<std::ptrdiff_t>(Start));
    Start = 0;
  }
  Buffer.insert(Buffer.end(), data, data + size);
}

bool MessageReader::CheckHeader()
{
  const Header h = ReadHeader(Buffer.data() + Start);
  if (h.Magic != ProtocolMagic)
  {
    Error = "wrong magic (not a RaySuite video stream)";
  }
  else if (h.Version != ProtocolVersion)
  {
    Error = "protocol version " + std::to_string(h.Version) + ", this side speaks " +
      std::to_string(ProtocolVersion);
  }
  else
  {
    const auto type = static_cast<MessageType>(h.Type);
    const std::size_t limit = MaximumPayload(type, FrameLimit);
    if (limit == 0)
    {
      Error = "unknown message type " + std::to_string(h.Type);
    }
    else if (!IsAllowed(h.Type))
    {
      Error = std::string(MessageTypeName(type)) + " where only " + AllowedNames() + " may come";
    }
    else if (h.Length > limit)
    {
      Error = std::string(MessageTypeName(type)) + " of " + std::to_string(h.Length) +
        " bytes exceeds the bound of " + std::to_string(limit);
    }
  }
  return Error.empty();
}

MessageReader::Status MessageReader::Next(Message& message)
{
  if (!Error.empty())
  {
    return Status::Error;
  }
  const std::size_t available = Buffer.size() - Start;
  if (available < HeaderBytes)
  {
    return Status::NeedMore;
  }
  if (!CheckHeader())
  {
    return Status::Error;
  }
  const Header h = ReadHeader(Buffer.data() + Start);
  if (available - HeaderBytes < h.Length)
  {
    return Status::NeedMore;
  }
  message.Type = static_cast<MessageType>(h.Type);
  const auto begin = Buffer.begin() + static_cast<std::ptrdiff_t>(Start + HeaderBytes);
  message.Payload.assign(begin, begin + h.Length);
  Start += HeaderBytes + h.Length;
  return Status::Ready;
}

void MessageReader::Allow(std::initializer_list<MessageType> types)
{
  Allowed = 0;
  for (MessageType type : types)
  {
    Allowed |= 1u << static_cast<std::uint16_t>(type);
  }
}

std::string MessageReader::AllowedNames() const
{
  std::string names;
  for (std::uint16_t type = 0; type < 32; ++type)
  {
    if (IsAllowed(type) && MaximumPayload(static_cast<MessageType>(type), FrameLimit) > 0)
    {
      names +=
        (names.empty() ? "" : ", ") + std::string(MessageTypeName(static_cast<MessageType>(type)));
    }
  }
  return names;
}

std::size_t MessageReader::LargestMessage() const
{
  std::size_t largest = 0;
  for (std::uint16_t type = 0; type < 32; ++type)
  {
    if (IsAllowed(type))
    {
      largest = std::max(largest, MaximumPayload(static_cast<MessageType>(type), FrameLimit));
    }
  }
  return HeaderBytes + largest;
}

std::size_t MessageReader::Missing() const
{
  const std::size_t available = Buffer.size() - Start;
  if (available < HeaderBytes)
  {
    return HeaderBytes - available;
  }
  const Header h = ReadHeader(Buffer.data() + Start);
  return HeaderBytes + h.Length > available ? HeaderBytes + h.Length - available : 0;
}

} // namespace raysuite::video
