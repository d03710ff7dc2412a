// libFuzzer target of the stream protocol parser: arbitrary bytes, fed in
// arbitrary pieces, must never crash, hang or allocate past the bounds;
// every message that parses is decoded by its type's own decoder.
#include "MessageReader.h"
#include "StreamProtocol.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

using namespace raysuite::video;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 1)
  {
    return 0;
  }
  // The first byte picks the piece size, so split headers are exercised too.
  const std::size_t piece = 1 + data[0] % 64;
  MessageReader reader(1 << 16);
  for (std::size_t offset = 1; offset < size; offset += piece)
  {
    const std::size_t n = offset + piece > size ? size - offset : piece;
    reader.Feed(data + offset, n);
    Message message;
    MessageReader::Status status;
    while ((status = reader.Next(message)) == MessageReader::Status::Ready)
    {
      try
      {
        switch (message.Type)
        {
          case MessageType::Hello:
            HelloMessage::Decode(message.Payload);
            break;
          case MessageType::Config:
            ConfigMessage::Decode(message.Payload);
            break;
          case MessageType::TileFrame:
            TileFrameMessage::Decode(std::move(message.Payload));
            break;
          case MessageType::InputEvent:
            InputEventMessage::Decode(message.Payload);
            break;
          case MessageType::Stats:
            StatsMessage::Decode(message.Payload);
            break;
          case MessageType::Bye:
            ByeMessage::Decode(message.Payload);
            break;
          case MessageType::KeyFrameRequest:
            break;
        }
      }
      catch (const ProtocolError&)
      {
        // refused: the server closes that connection
      }
    }
    if (status == MessageReader::Status::Error)
    {
      return 0; // the connection would be closed here
    }
  }
  return 0;
}
