// The stream protocol's wire format, message by message: the bytes of one
// message per type as version 1's hand-written encoder wrote them (fixed
// here, so any encoder must keep them), a round trip of every type with
// every field away from its default and at its limits, and truncated or
// corrupt payloads refused with an error that names the message and what
// is wrong.
#include "MessageReader.h"
#include "StreamProtocol.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

using namespace raysuite::video;

namespace {
using Bytes = std::vector<std::uint8_t>;

// ---- one message per type and its bytes (header + payload) ----------------

HelloMessage SomeHello() { return {"tok", "cli", kWantsFragmentedMp4}; }
const Bytes kHelloBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x01, 0x00, 0x0b, 0x00, 0x00, 0x00, 0x03, 0x00,
                           0x74, 0x6f, 0x6b, 0x03, 0x00, 0x63, 0x6c, 0x69, 0x01};

ConfigMessage SomeConfig() {
  ConfigMessage m;
  m.codec = Codec::HEVC;
  m.viewWidth = 1920, m.viewHeight = 1080;
  m.tileX = 960, m.tileY = 0, m.tileWidth = 960, m.tileHeight = 540;
  m.tileIndex = 1, m.tileCount = 4;
  m.encoderName = "x265";
  return m;
}
const Bytes kConfigBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x02, 0x00, 0x23, 0x00, 0x00, 0x00, 0x01, 0x80, 0x07, 0x00,
                            0x00, 0x38, 0x04, 0x00, 0x00, 0xc0, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xc0, 0x03, 0x00,
                            0x00, 0x1c, 0x02, 0x00, 0x00, 0x01, 0x00, 0x04, 0x00, 0x04, 0x00, 0x78, 0x32, 0x36, 0x35};

TileFrameMessage SomeTile() {
  TileFrameMessage m;
  m.frameNumber = 0x0102030405060708ull;
  m.tileIndex = 3;
  m.flags = kKeyFrame | kResized;
  m.times = {-1, 2, 0x100000000ll, 4};
  m.data = {0, 0, 1, 0x65};
  return m;
}
const Bytes kTileBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x03, 0x00, 0x2f, 0x00, 0x00, 0x00, 0x08, 0x07, 0x06,
                          0x05, 0x04, 0x03, 0x02, 0x01, 0x03, 0x00, 0x05, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
                          0xff, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
                          0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x65};

InputEventMessage SomeInput() {
  InputEventMessage m;
  m.kind = InputKind::Wheel;
  m.buttons = 5, m.modifiers = 2;
  m.x = 0.25f, m.y = -0.5f, m.delta = 3.0f;
  m.key = 0x41;
  return m;
}
const Bytes kInputBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x04, 0x00, 0x13, 0x00, 0x00, 0x00, 0x04, 0x05, 0x02, 0x00,
                           0x00, 0x80, 0x3e, 0x00, 0x00, 0x00, 0xbf, 0x00, 0x00, 0x40, 0x40, 0x41, 0x00, 0x00, 0x00};

const Bytes kKeyFrameRequestBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00};

StatsMessage SomeStats() { return {{{"fps", 30.5}, {"", -1.0}}}; }
const Bytes kStatsBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x06, 0x00, 0x19, 0x00, 0x00, 0x00, 0x02,
                           0x00, 0x03, 0x00, 0x66, 0x70, 0x73, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3e,
                           0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0xbf};

const Bytes kByeBytes = {0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x07, 0x00,
                         0x06, 0x00, 0x00, 0x00, 0x04, 0x00, 0x64, 0x6f, 0x6e, 0x65};

Bytes PayloadOf(const Bytes& message) { return Bytes(message.begin() + kHeaderBytes, message.end()); }

// ---- field-by-field equality (the messages have no operator==) -------------

void ExpectSame(const HelloMessage& a, const HelloMessage& b) {
  EXPECT_EQ(a.token, b.token);
  EXPECT_EQ(a.clientName, b.clientName);
  EXPECT_EQ(a.flags, b.flags);
}
void ExpectSame(const ConfigMessage& a, const ConfigMessage& b) {
  EXPECT_EQ(a.codec, b.codec);
  EXPECT_EQ(a.viewWidth, b.viewWidth);
  EXPECT_EQ(a.viewHeight, b.viewHeight);
  EXPECT_EQ(a.tileX, b.tileX);
  EXPECT_EQ(a.tileY, b.tileY);
  EXPECT_EQ(a.tileWidth, b.tileWidth);
  EXPECT_EQ(a.tileHeight, b.tileHeight);
  EXPECT_EQ(a.tileIndex, b.tileIndex);
  EXPECT_EQ(a.tileCount, b.tileCount);
  EXPECT_EQ(a.encoderName, b.encoderName);
}
void ExpectSame(const TileFrameMessage& a, const TileFrameMessage& b) {
  EXPECT_EQ(a.frameNumber, b.frameNumber);
  EXPECT_EQ(a.tileIndex, b.tileIndex);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.times.grabbed, b.times.grabbed);
  EXPECT_EQ(a.times.converted, b.times.converted);
  EXPECT_EQ(a.times.encoded, b.times.encoded);
  EXPECT_EQ(a.times.sent, b.times.sent);
  EXPECT_EQ(a.data, b.data);
}
void ExpectSame(const InputEventMessage& a, const InputEventMessage& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.buttons, b.buttons);
  EXPECT_EQ(a.modifiers, b.modifiers);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.delta, b.delta);
  EXPECT_EQ(a.key, b.key);
}
void ExpectSame(const StatsMessage& a, const StatsMessage& b) { EXPECT_EQ(a.values, b.values); }
void ExpectSame(const ByeMessage& a, const ByeMessage& b) { EXPECT_EQ(a.reason, b.reason); }

/// Encodes, frames, parses with MessageReader and decodes m.
template <class M>
M RoundTrip(MessageType type, const M& m) {
  const Bytes bytes = Frame(type, m.Encode());
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size());
  Message parsed;
  EXPECT_EQ(reader.Next(parsed), MessageReader::Status::Ready) << reader.ErrorText();
  EXPECT_EQ(parsed.type, type);
  if constexpr (std::is_same_v<M, TileFrameMessage>) {
    return M::Decode(std::move(parsed.payload));
  } else {
    return M::Decode(parsed.payload);
  }
}

/// The ProtocolError text of decode(payload), or "" when it did not throw.
std::string ErrorOf(const std::function<void(const Bytes&)>& decode, const Bytes& payload) {
  try {
    decode(payload);
  } catch (const ProtocolError& error) {
    return error.what();
  }
  return "";
}

struct Case {
  const char* name;
  MessageType type;
  Bytes bytes;
  std::function<void(const Bytes&)> decode;
};

std::vector<Case> EveryMessageWithAPayload() {
  return {
      {"Hello", MessageType::Hello, kHelloBytes, [](const Bytes& p) { HelloMessage::Decode(p); }},
      {"Config", MessageType::Config, kConfigBytes, [](const Bytes& p) { ConfigMessage::Decode(p); }},
      {"TileFrame", MessageType::TileFrame, kTileBytes, [](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); }},
      {"InputEvent", MessageType::InputEvent, kInputBytes, [](const Bytes& p) { InputEventMessage::Decode(p); }},
      {"Stats", MessageType::Stats, kStatsBytes, [](const Bytes& p) { StatsMessage::Decode(p); }},
      {"Bye", MessageType::Bye, kByeBytes, [](const Bytes& p) { ByeMessage::Decode(p); }},
  };
}
}  // namespace

TEST(VideoProtocolWire, EachMessageTypeKeepsVersion1sBytes) {
  EXPECT_EQ(Frame(MessageType::Hello, SomeHello().Encode()), kHelloBytes);
  EXPECT_EQ(Frame(MessageType::Config, SomeConfig().Encode()), kConfigBytes);
  EXPECT_EQ(Frame(MessageType::TileFrame, SomeTile().Encode()), kTileBytes);
  EXPECT_EQ(Frame(MessageType::InputEvent, SomeInput().Encode()), kInputBytes);
  EXPECT_EQ(Frame(MessageType::KeyFrameRequest, {}), kKeyFrameRequestBytes);
  EXPECT_EQ(Frame(MessageType::Stats, SomeStats().Encode()), kStatsBytes);
  EXPECT_EQ(Frame(MessageType::Bye, ByeMessage{"done"}.Encode()), kByeBytes);
  // And those bytes decode to the messages they were written from.
  ExpectSame(HelloMessage::Decode(PayloadOf(kHelloBytes)), SomeHello());
  ExpectSame(ConfigMessage::Decode(PayloadOf(kConfigBytes)), SomeConfig());
  ExpectSame(TileFrameMessage::Decode(PayloadOf(kTileBytes)), SomeTile());
  ExpectSame(InputEventMessage::Decode(PayloadOf(kInputBytes)), SomeInput());
  ExpectSame(StatsMessage::Decode(PayloadOf(kStatsBytes)), SomeStats());
  EXPECT_EQ(ByeMessage::Decode(PayloadOf(kByeBytes)).reason, "done");
}

TEST(VideoProtocolWire, EveryMessageTypeRoundTripsAtItsLimits) {
  const std::string longest(256, 'z');  // the longest string a message may carry
  for (const HelloMessage& m : {SomeHello(), HelloMessage{longest, "", 0xff}, HelloMessage{}}) {
    ExpectSame(RoundTrip(MessageType::Hello, m), m);
  }
  ConfigMessage whole = SomeConfig();
  whole.codec = Codec::H264;
  whole.viewWidth = whole.viewHeight = whole.tileWidth = whole.tileHeight = 16384;
  whole.tileX = whole.tileY = 0;
  whole.tileIndex = 65534, whole.tileCount = 65535;
  whole.encoderName = longest;
  for (const ConfigMessage& m : {SomeConfig(), whole}) {
    ExpectSame(RoundTrip(MessageType::Config, m), m);
  }
  TileFrameMessage unchanged;
  unchanged.frameNumber = std::numeric_limits<std::uint64_t>::max();
  unchanged.tileIndex = 65535;
  unchanged.flags = kUnchanged;
  unchanged.times = {std::numeric_limits<std::int64_t>::min(), 0, -7, std::numeric_limits<std::int64_t>::max()};
  TileFrameMessage large = SomeTile();
  large.data.assign(100000, 0xab);
  for (const TileFrameMessage& m : {SomeTile(), unchanged, large}) {
    ExpectSame(RoundTrip(MessageType::TileFrame, m), m);
  }
  for (const InputKind kind : {InputKind::MousePress, InputKind::MouseRelease, InputKind::MouseMove, InputKind::Wheel,
                               InputKind::Key}) {
    InputEventMessage m = SomeInput();
    m.kind = kind;
    m.x = -1.f, m.y = 2.f, m.delta = -1e3f, m.key = 0xffffffffu;
    ExpectSame(RoundTrip(MessageType::InputEvent, m), m);
  }
  StatsMessage many;
  for (int i = 0; i < 600; ++i) {
    many.values.emplace_back("figure " + std::to_string(i), i * 0.125 - 3.0);
  }
  for (const StatsMessage& m : {SomeStats(), StatsMessage{}, many}) {
    ExpectSame(RoundTrip(MessageType::Stats, m), m);
  }
  for (const ByeMessage& m : {ByeMessage{"done"}, ByeMessage{}, ByeMessage{longest}}) {
    ExpectSame(RoundTrip(MessageType::Bye, m), m);
  }
  // KeyFrameRequest has no payload: its frame parses with an empty one.
  MessageReader reader;
  reader.Feed(kKeyFrameRequestBytes.data(), kKeyFrameRequestBytes.size());
  Message parsed;
  ASSERT_EQ(reader.Next(parsed), MessageReader::Status::Ready);
  EXPECT_EQ(parsed.type, MessageType::KeyFrameRequest);
  EXPECT_TRUE(parsed.payload.empty());
}

TEST(VideoProtocolWire, TruncatedPayloadsNameTheMessageAndSayTruncated) {
  for (const Case& c : EveryMessageWithAPayload()) {
    const Bytes payload = PayloadOf(c.bytes);
    // A tile's data is the rest of its payload: only its fixed part can be cut.
    const std::size_t fixed = c.type == MessageType::TileFrame ? 43 : payload.size();
    for (std::size_t size = 0; size < fixed; ++size) {
      const std::string error = ErrorOf(c.decode, Bytes(payload.begin(), payload.begin() + size));
      EXPECT_EQ(error, std::string(c.name) + ": truncated payload") << size << " of " << payload.size() << " bytes";
    }
    EXPECT_EQ(ErrorOf(c.decode, payload), "") << c.name;
  }
  EXPECT_EQ(ErrorOf([](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); },
                    Bytes(kTileBytes.begin() + kHeaderBytes, kTileBytes.begin() + kHeaderBytes + 43)),
            "TileFrame: no data");
}

TEST(VideoProtocolWire, CorruptPayloadsAreRefusedWithWhatIsWrong) {
  for (const Case& c : EveryMessageWithAPayload()) {
    if (c.type == MessageType::TileFrame) {
      continue;  // trailing bytes are its data
    }
    Bytes longer = PayloadOf(c.bytes);
    longer.push_back(0);
    EXPECT_EQ(ErrorOf(c.decode, longer), std::string(c.name) + ": 1 bytes too many");
  }
  Bytes config = PayloadOf(kConfigBytes);
  config[0] = 7;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { ConfigMessage::Decode(p); }, config), "Config: unknown codec 7");
  config = PayloadOf(kConfigBytes);
  config[25] = 9;  // tileIndex 9 of 4 tiles
  EXPECT_EQ(ErrorOf([](const Bytes& p) { ConfigMessage::Decode(p); }, config), "Config: the tile does not fit the view");
  Bytes input = PayloadOf(kInputBytes);
  input[0] = 0;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input), "InputEvent: unknown kind 0");
  input[0] = 6;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input), "InputEvent: unknown kind 6");
  input = PayloadOf(kInputBytes);
  input[6] = 0x7f;  // x's high byte: x becomes a huge number
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input),
            "InputEvent: position or delta out of range");
  Bytes bye = {0x01, 0x01};  // a string of 257 bytes
  bye.resize(2 + 257, 'a');
  EXPECT_EQ(ErrorOf([](const Bytes& p) { ByeMessage::Decode(p); }, bye), "Bye: string of 257 bytes");
  Bytes stats = PayloadOf(kStatsBytes);
  stats[0] = 3;  // three figures announced, two sent
  EXPECT_EQ(ErrorOf([](const Bytes& p) { StatsMessage::Decode(p); }, stats), "Stats: truncated payload");
  Bytes tile = PayloadOf(kTileBytes);
  tile[10] |= kUnchanged;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); }, tile),
            "TileFrame: an unchanged tile with data");
  // Encoding refuses what decoding would: a string over 256 bytes.
  EXPECT_THROW(ByeMessage{std::string(257, 'a')}.Encode(), ProtocolError);
}
