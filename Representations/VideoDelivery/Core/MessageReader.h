#pragma once
// Incremental parser of the stream protocol: bytes in, whole messages out.
// Wrong magic or version, unknown or unexpected types and oversized lengths
// are errors found from the header alone, before any payload is buffered.
#include "StreamProtocol.h"

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace raysuite::video
{

class MessageReader
{
public:
  explicit MessageReader(std::size_t frameLimit = 64u << 20)
    : FrameLimit(frameLimit)
  {
  }

  enum class Status
  {
    NeedMore,
    Ready,
    Error
  };

  /// Appends received bytes.
  void Feed(const std::uint8_t* data, std::size_t size);
  /// The next whole message, if there is one. After Error the reader stays
  /// in error: the connection is to be closed, with ErrorText() logged.
  Status Next(Message& message);
  const std::string& ErrorText() const { return Error; }
  /// Bytes still needed for the message being read (at least 1 when NeedMore).
  std::size_t Missing() const;
  /// Only these types pass (e.g. only Hello before a client is
  /// authenticated); any other is an error from its header alone.
  void Allow(std::initializer_list<MessageType> types);
  /// Header + the largest payload of the allowed types: what a transport
  /// may read ahead at most.
  std::size_t LargestMessage() const;
  /// Bytes held, consumed or not (what a peer made this side keep).
  std::size_t Buffered() const { return Buffer.size(); }

private:
  bool CheckHeader();
  std::string AllowedNames() const;
  bool IsAllowed(std::uint16_t type) const { return type < 32 && (Allowed >> type & 1u); }

  std::size_t FrameLimit;
  std::uint32_t Allowed = ~0u;
  std::vector<std::uint8_t> Buffer;
  std::size_t Start = 0;
  std::string Error;
};

} // namespace raysuite::video
