// The stream protocol's messages and its incremental parser: round trips,
// and every malformed input named in the issue refused from the header alone.
#include "MessageReader.h"
#include "StreamProtocol.h"
#include "WebGateway.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace raysuite::video;

namespace
{
std::vector<std::uint8_t> Header(
  std::uint32_t magic, std::uint16_t version, std::uint16_t type, std::uint32_t length)
{
  std::vector<std::uint8_t> h(HeaderBytes);
  std::memcpy(h.data(), &magic, 4);
  std::memcpy(h.data() + 4, &version, 2);
  std::memcpy(h.data() + 6, &type, 2);
  std::memcpy(h.data() + 8, &length, 4);
  return h;
}

Message ReadOne(const std::vector<std::uint8_t>& bytes)
{
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size());
  Message m;
  EXPECT_EQ(reader.Next(m), MessageReader::Status::Ready) << reader.ErrorText();
  return m;
}
} // namespace

TEST(VideoProtocol, MessagesRoundTrip)
{
  ConfigMessage config;
  config.Codec = Codec::HEVC;
  config.ViewWidth = 1920;
  config.ViewHeight = 1080;
  config.TileX = 960;
  config.TileWidth = 960;
  config.TileHeight = 540;
  config.TileIndex = 1;
  config.TileCount = 4;
  config.EncoderName = "libx265";
  Message m = ReadOne(Frame(MessageType::Config, config.Encode()));
  ASSERT_EQ(m.Type, MessageType::Config);
  ConfigMessage back = ConfigMessage::Decode(m.Payload);
  EXPECT_EQ(back.Codec, Codec::HEVC);
  EXPECT_EQ(back.TileX, 960u);
  EXPECT_EQ(back.TileCount, 4);
  EXPECT_EQ(back.EncoderName, "libx265");

  TileFrameMessage tile;
  tile.FrameNumber = 1ull << 40;
  tile.TileIndex = 3;
  tile.Flags = KeyFrame;
  tile.Times = { 1, 2, 3, 4 };
  tile.Data = { 0, 0, 0, 1, 0x65, 0x88 };
  m = ReadOne(Frame(MessageType::TileFrame, tile.Encode()));
  TileFrameMessage tileBack = TileFrameMessage::Decode(std::move(m.Payload));
  EXPECT_EQ(tileBack.FrameNumber, tile.FrameNumber);
  EXPECT_EQ(tileBack.Times.Sent, 4);
  EXPECT_EQ(tileBack.Data, tile.Data);

  InputEventMessage input;
  input.Kind = InputKind::MouseMove;
  input.Buttons = 1;
  input.X = 0.25f;
  input.Y = 0.75f;
  m = ReadOne(Frame(MessageType::InputEvent, input.Encode()));
  EXPECT_EQ(InputEventMessage::Decode(m.Payload).Y, 0.75f);

  StatsMessage stats;
  stats.Values = { { "decode_ms", 1.5 }, { "frames", 10 } };
  m = ReadOne(Frame(MessageType::Stats, stats.Encode()));
  EXPECT_EQ(StatsMessage::Decode(m.Payload).Values, stats.Values);

  HelloMessage hello{ "secret", "test", WantsFragmentedMp4 };
  m = ReadOne(Frame(MessageType::Hello, hello.Encode()));
  EXPECT_EQ(HelloMessage::Decode(m.Payload).Token, "secret");
  EXPECT_EQ(
    ByeMessage::Decode(ReadOne(Frame(MessageType::Bye, ByeMessage{ "done" }.Encode())).Payload)
      .Reason,
    "done");
}

TEST(VideoProtocol, ByteByByteFeedingGivesTheSameMessages)
{
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 3; ++i)
  {
    auto bytes = Frame(MessageType::Bye, ByeMessage{ "reason " + std::to_string(i) }.Encode());
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  MessageReader reader;
  std::vector<std::string> reasons;
  for (std::uint8_t byte : stream)
  {
    reader.Feed(&byte, 1);
    Message m;
    while (reader.Next(m) == MessageReader::Status::Ready)
    {
      reasons.push_back(ByeMessage::Decode(m.Payload).Reason);
    }
  }
  EXPECT_EQ(reasons, (std::vector<std::string>{ "reason 0", "reason 1", "reason 2" }));
}

TEST(VideoProtocol, MalformedHeadersAreRefusedBeforeThePayload)
{
  struct Case
  {
    std::vector<std::uint8_t> Bytes;
    const char* Expected;
  };
  const std::vector<Case> cases{
    { Header(0x12345678, ProtocolVersion, 7, 0), "wrong magic" },
    { Header(ProtocolMagic, 2, 7, 0), "protocol version 2" },
    { Header(ProtocolMagic, ProtocolVersion, 99, 0), "unknown message type" },
    { Header(ProtocolMagic, ProtocolVersion, 1, 5000), "exceeds the bound" },
    { Header(ProtocolMagic, ProtocolVersion, 3, 0xffffffffu), "exceeds the bound" },
  };
  for (const Case& c : cases)
  {
    MessageReader reader(1 << 20);
    reader.Feed(c.Bytes.data(), c.Bytes.size());
    Message m;
    EXPECT_EQ(reader.Next(m), MessageReader::Status::Error);
    EXPECT_NE(reader.ErrorText().find(c.Expected), std::string::npos) << reader.ErrorText();
    // It stays in error: the connection is closed, nothing more is parsed.
    auto more = Frame(MessageType::Bye, ByeMessage{ "x" }.Encode());
    reader.Feed(more.data(), more.size());
    EXPECT_EQ(reader.Next(m), MessageReader::Status::Error);
  }
}

TEST(VideoProtocol, TruncatedMessagesWaitAndBadPayloadsThrow)
{
  auto bytes = Frame(MessageType::Bye, ByeMessage{ "partial" }.Encode());
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size() - 1);
  Message m;
  EXPECT_EQ(reader.Next(m), MessageReader::Status::NeedMore);
  EXPECT_EQ(reader.Missing(), 1u);
  // Payloads that lie about their contents.
  EXPECT_THROW(ByeMessage::Decode({ 200, 0, 'a' }), ProtocolError);    // string longer than payload
  EXPECT_THROW(ByeMessage::Decode({ 1, 0, 'a', 'b' }), ProtocolError); // trailing bytes
  EXPECT_THROW(
    InputEventMessage::Decode(std::vector<std::uint8_t>(19, 0)), ProtocolError); // kind 0
  ConfigMessage outside;
  outside.ViewWidth = 100;
  outside.ViewHeight = 100;
  outside.TileX = 90;
  outside.TileWidth = 20;
  outside.TileHeight = 10;
  EXPECT_THROW(ConfigMessage::Decode(outside.Encode()), ProtocolError);
  InputEventMessage nan;
  nan.X = std::nanf("");
  EXPECT_THROW(InputEventMessage::Decode(nan.Encode()), ProtocolError);
  TileFrameMessage empty; // a changed tile must carry data
  EXPECT_THROW(TileFrameMessage::Decode(empty.Encode()), ProtocolError);
}

TEST(VideoProtocol, WebSocketAcceptMatchesRfc6455)
{
  EXPECT_EQ(WebSocketAccept("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}
