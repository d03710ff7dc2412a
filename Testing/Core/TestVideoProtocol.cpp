// The stream protocol's messages and its incremental parser: round trips,
// and every malformed input named in the issue refused from the header alone.
#include "MessageReader.h"
#include "StreamProtocol.h"
#include "WebGateway.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace raysuite::video;

namespace {
std::vector<std::uint8_t> Header(std::uint32_t magic, std::uint16_t version, std::uint16_t type, std::uint32_t length) {
  std::vector<std::uint8_t> h(kHeaderBytes);
  std::memcpy(h.data(), &magic, 4);
  std::memcpy(h.data() + 4, &version, 2);
  std::memcpy(h.data() + 6, &type, 2);
  std::memcpy(h.data() + 8, &length, 4);
  return h;
}

Message ReadOne(const std::vector<std::uint8_t>& bytes) {
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size());
  Message m;
  EXPECT_EQ(reader.Next(m), MessageReader::Status::Ready) << reader.ErrorText();
  return m;
}
}  // namespace

TEST(VideoProtocol, MessagesRoundTrip) {
  ConfigMessage config;
  config.codec = Codec::HEVC;
  config.viewWidth = 1920;
  config.viewHeight = 1080;
  config.tileX = 960;
  config.tileWidth = 960;
  config.tileHeight = 540;
  config.tileIndex = 1;
  config.tileCount = 4;
  config.encoderName = "libx265";
  Message m = ReadOne(Frame(MessageType::Config, config.Encode()));
  ASSERT_EQ(m.type, MessageType::Config);
  ConfigMessage back = ConfigMessage::Decode(m.payload);
  EXPECT_EQ(back.codec, Codec::HEVC);
  EXPECT_EQ(back.tileX, 960u);
  EXPECT_EQ(back.tileCount, 4);
  EXPECT_EQ(back.encoderName, "libx265");

  TileFrameMessage tile;
  tile.frameNumber = 1ull << 40;
  tile.tileIndex = 3;
  tile.flags = kKeyFrame;
  tile.times = {1, 2, 3, 4};
  tile.data = {0, 0, 0, 1, 0x65, 0x88};
  m = ReadOne(Frame(MessageType::TileFrame, tile.Encode()));
  TileFrameMessage tileBack = TileFrameMessage::Decode(std::move(m.payload));
  EXPECT_EQ(tileBack.frameNumber, tile.frameNumber);
  EXPECT_EQ(tileBack.times.sent, 4);
  EXPECT_EQ(tileBack.data, tile.data);

  InputEventMessage input;
  input.kind = InputKind::MouseMove;
  input.buttons = 1;
  input.x = 0.25f;
  input.y = 0.75f;
  m = ReadOne(Frame(MessageType::InputEvent, input.Encode()));
  EXPECT_EQ(InputEventMessage::Decode(m.payload).y, 0.75f);

  StatsMessage stats;
  stats.values = {{"decode_ms", 1.5}, {"frames", 10}};
  m = ReadOne(Frame(MessageType::Stats, stats.Encode()));
  EXPECT_EQ(StatsMessage::Decode(m.payload).values, stats.values);

  HelloMessage hello{"secret", "test", kWantsFragmentedMp4};
  m = ReadOne(Frame(MessageType::Hello, hello.Encode()));
  EXPECT_EQ(HelloMessage::Decode(m.payload).token, "secret");
  EXPECT_EQ(ByeMessage::Decode(ReadOne(Frame(MessageType::Bye, ByeMessage{"done"}.Encode())).payload).reason, "done");
}

TEST(VideoProtocol, ByteByByteFeedingGivesTheSameMessages) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 3; ++i) {
    auto bytes = Frame(MessageType::Bye, ByeMessage{"reason " + std::to_string(i)}.Encode());
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  MessageReader reader;
  std::vector<std::string> reasons;
  for (std::uint8_t byte : stream) {
    reader.Feed(&byte, 1);
    Message m;
    while (reader.Next(m) == MessageReader::Status::Ready) {
      reasons.push_back(ByeMessage::Decode(m.payload).reason);
    }
  }
  EXPECT_EQ(reasons, (std::vector<std::string>{"reason 0", "reason 1", "reason 2"}));
}

TEST(VideoProtocol, MalformedHeadersAreRefusedBeforeThePayload) {
  struct Case {
    std::vector<std::uint8_t> bytes;
    const char* expected;
  };
  const std::vector<Case> cases{
    {Header(0x12345678, kProtocolVersion, 7, 0), "wrong magic"},
    {Header(kProtocolMagic, 2, 7, 0), "protocol version 2"},
    {Header(kProtocolMagic, kProtocolVersion, 99, 0), "unknown message type"},
    {Header(kProtocolMagic, kProtocolVersion, 1, 5000), "exceeds the bound"},
    {Header(kProtocolMagic, kProtocolVersion, 3, 0xffffffffu), "exceeds the bound"},
  };
  for (const Case& c : cases) {
    MessageReader reader(1 << 20);
    reader.Feed(c.bytes.data(), c.bytes.size());
    Message m;
    EXPECT_EQ(reader.Next(m), MessageReader::Status::Error);
    EXPECT_NE(reader.ErrorText().find(c.expected), std::string::npos) << reader.ErrorText();
    // It stays in error: the connection is closed, nothing more is parsed.
    auto more = Frame(MessageType::Bye, ByeMessage{"x"}.Encode());
    reader.Feed(more.data(), more.size());
    EXPECT_EQ(reader.Next(m), MessageReader::Status::Error);
  }
}

TEST(VideoProtocol, TruncatedMessagesWaitAndBadPayloadsThrow) {
  auto bytes = Frame(MessageType::Bye, ByeMessage{"partial"}.Encode());
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size() - 1);
  Message m;
  EXPECT_EQ(reader.Next(m), MessageReader::Status::NeedMore);
  EXPECT_EQ(reader.Missing(), 1u);
  // Payloads that lie about their contents.
  EXPECT_THROW(ByeMessage::Decode({200, 0, 'a'}), ProtocolError);             // string longer than payload
  EXPECT_THROW(ByeMessage::Decode({1, 0, 'a', 'b'}), ProtocolError);          // trailing bytes
  EXPECT_THROW(InputEventMessage::Decode(std::vector<std::uint8_t>(19, 0)), ProtocolError);  // kind 0
  ConfigMessage outside;
  outside.viewWidth = 100;
  outside.viewHeight = 100;
  outside.tileX = 90;
  outside.tileWidth = 20;
  outside.tileHeight = 10;
  EXPECT_THROW(ConfigMessage::Decode(outside.Encode()), ProtocolError);
  InputEventMessage nan;
  nan.x = std::nanf("");
  EXPECT_THROW(InputEventMessage::Decode(nan.Encode()), ProtocolError);
  TileFrameMessage empty;  // a changed tile must carry data
  EXPECT_THROW(TileFrameMessage::Decode(empty.Encode()), ProtocolError);
}

TEST(VideoProtocol, WebSocketAcceptMatchesRfc6455) {
  EXPECT_EQ(WebSocketAccept("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}
