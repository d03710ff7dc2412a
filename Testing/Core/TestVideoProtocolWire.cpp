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

namespace
{
using Bytes = std::vector<std::uint8_t>;

// ---- one message per type and its bytes (header + payload) ----------------

HelloMessage SomeHello()
{
  return { "tok", "cli", WantsFragmentedMp4 };
}
const Bytes HelloBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x01, 0x00, 0x0b, 0x00, 0x00, 0x00,
  0x03, 0x00, 0x74, 0x6f, 0x6b, 0x03, 0x00, 0x63, 0x6c, 0x69, 0x01 };

ConfigMessage SomeConfig()
{
  ConfigMessage m;
  m.Codec = Codec::HEVC;
  m.ViewWidth = 1920, m.ViewHeight = 1080;
  m.TileX = 960, m.TileY = 0, m.TileWidth = 960, m.TileHeight = 540;
  m.TileIndex = 1, m.TileCount = 4;
  m.EncoderName = "x265";
  return m;
}
const Bytes ConfigBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x02, 0x00, 0x23, 0x00, 0x00, 0x00,
  0x01, 0x80, 0x07, 0x00, 0x00, 0x38, 0x04, 0x00, 0x00, 0xc0, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0xc0, 0x03, 0x00, 0x00, 0x1c, 0x02, 0x00, 0x00, 0x01, 0x00, 0x04, 0x00, 0x04, 0x00, 0x78,
  0x32, 0x36, 0x35 };

TileFrameMessage SomeTile()
{
  TileFrameMessage m;
  m.FrameNumber = 0x0102030405060708ull;
  m.TileIndex = 3;
  m.Flags = KeyFrame | Resized;
  m.Times = { -1, 2, 0x100000000ll, 4 };
  m.Data = { 0, 0, 1, 0x65 };
  return m;
}
const Bytes TileBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x03, 0x00, 0x2f, 0x00, 0x00, 0x00,
  0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01, 0x03, 0x00, 0x05, 0xff, 0xff, 0xff, 0xff, 0xff,
  0xff, 0xff, 0xff, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01,
  0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x65 };

InputEventMessage SomeInput()
{
  InputEventMessage m;
  m.Kind = InputKind::Wheel;
  m.Buttons = 5, m.Modifiers = 2;
  m.X = 0.25f, m.Y = -0.5f, m.Delta = 3.0f;
  m.Key = 0x41;
  return m;
}
const Bytes InputBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x04, 0x00, 0x13, 0x00, 0x00, 0x00,
  0x04, 0x05, 0x02, 0x00, 0x00, 0x80, 0x3e, 0x00, 0x00, 0x00, 0xbf, 0x00, 0x00, 0x40, 0x40, 0x41,
  0x00, 0x00, 0x00 };

const Bytes KeyFrameRequestBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x05, 0x00, 0x00, 0x00,
  0x00, 0x00 };

StatsMessage SomeStats()
{
  return { { { "fps", 30.5 }, { "", -1.0 } } };
}
const Bytes StatsBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x06, 0x00, 0x19, 0x00, 0x00, 0x00,
  0x02, 0x00, 0x03, 0x00, 0x66, 0x70, 0x73, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3e, 0x40, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0xbf };

const Bytes ByeBytes = { 0x52, 0x53, 0x56, 0x53, 0x01, 0x00, 0x07, 0x00, 0x06, 0x00, 0x00, 0x00,
  0x04, 0x00, 0x64, 0x6f, 0x6e, 0x65 };

Bytes PayloadOf(const Bytes& message)
{
  return Bytes(message.begin() + HeaderBytes, message.end());
}

// ---- field-by-field equality (the messages have no operator==) -------------

void ExpectSame(const HelloMessage& a, const HelloMessage& b)
{
  EXPECT_EQ(a.Token, b.Token);
  EXPECT_EQ(a.ClientName, b.ClientName);
  EXPECT_EQ(a.Flags, b.Flags);
}
void ExpectSame(const ConfigMessage& a, const ConfigMessage& b)
{
  EXPECT_EQ(a.Codec, b.Codec);
  EXPECT_EQ(a.ViewWidth, b.ViewWidth);
  EXPECT_EQ(a.ViewHeight, b.ViewHeight);
  EXPECT_EQ(a.TileX, b.TileX);
  EXPECT_EQ(a.TileY, b.TileY);
  EXPECT_EQ(a.TileWidth, b.TileWidth);
  EXPECT_EQ(a.TileHeight, b.TileHeight);
  EXPECT_EQ(a.TileIndex, b.TileIndex);
  EXPECT_EQ(a.TileCount, b.TileCount);
  EXPECT_EQ(a.EncoderName, b.EncoderName);
}
void ExpectSame(const TileFrameMessage& a, const TileFrameMessage& b)
{
  EXPECT_EQ(a.FrameNumber, b.FrameNumber);
  EXPECT_EQ(a.TileIndex, b.TileIndex);
  EXPECT_EQ(a.Flags, b.Flags);
  EXPECT_EQ(a.Times.Grabbed, b.Times.Grabbed);
  EXPECT_EQ(a.Times.Converted, b.Times.Converted);
  EXPECT_EQ(a.Times.Encoded, b.Times.Encoded);
  EXPECT_EQ(a.Times.Sent, b.Times.Sent);
  EXPECT_EQ(a.Data, b.Data);
}
void ExpectSame(const InputEventMessage& a, const InputEventMessage& b)
{
  EXPECT_EQ(a.Kind, b.Kind);
  EXPECT_EQ(a.Buttons, b.Buttons);
  EXPECT_EQ(a.Modifiers, b.Modifiers);
  EXPECT_EQ(a.X, b.X);
  EXPECT_EQ(a.Y, b.Y);
  EXPECT_EQ(a.Delta, b.Delta);
  EXPECT_EQ(a.Key, b.Key);
}
void ExpectSame(const StatsMessage& a, const StatsMessage& b)
{
  EXPECT_EQ(a.Values, b.Values);
}
void ExpectSame(const ByeMessage& a, const ByeMessage& b)
{
  EXPECT_EQ(a.Reason, b.Reason);
}

/// Encodes, frames, parses with MessageReader and decodes m.
template <class M>
M RoundTrip(MessageType type, const M& m)
{
  const Bytes bytes = Frame(type, m.Encode());
  MessageReader reader;
  reader.Feed(bytes.data(), bytes.size());
  Message parsed;
  EXPECT_EQ(reader.Next(parsed), MessageReader::Status::Ready) << reader.ErrorText();
  EXPECT_EQ(parsed.Type, type);
  if constexpr (std::is_same_v<M, TileFrameMessage>)
  {
    return M::Decode(std::move(parsed.Payload));
  }
  else
  {
    return M::Decode(parsed.Payload);
  }
}

/// The ProtocolError text of decode(payload), or "" when it did not throw.
std::string ErrorOf(const std::function<void(const Bytes&)>& decode, const Bytes& payload)
{
  try
  {
    decode(payload);
  }
  catch (const ProtocolError& error)
  {
    return error.what();
  }
  return "";
}

struct Case
{
  const char* Name;
  MessageType Type;
  Bytes Framed;
  std::function<void(const Bytes&)> Decode;
};

std::vector<Case> EveryMessageWithAPayload()
{
  return {
    { "Hello", MessageType::Hello, HelloBytes, [](const Bytes& p) { HelloMessage::Decode(p); } },
    { "Config", MessageType::Config, ConfigBytes,
      [](const Bytes& p) { ConfigMessage::Decode(p); } },
    { "TileFrame", MessageType::TileFrame, TileBytes,
      [](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); } },
    { "InputEvent", MessageType::InputEvent, InputBytes,
      [](const Bytes& p) { InputEventMessage::Decode(p); } },
    { "Stats", MessageType::Stats, StatsBytes, [](const Bytes& p) { StatsMessage::Decode(p); } },
    { "Bye", MessageType::Bye, ByeBytes, [](const Bytes& p) { ByeMessage::Decode(p); } },
  };
}
} // namespace

TEST(VideoProtocolWire, EachMessageTypeKeepsVersion1sBytes)
{
  EXPECT_EQ(Frame(MessageType::Hello, SomeHello().Encode()), HelloBytes);
  EXPECT_EQ(Frame(MessageType::Config, SomeConfig().Encode()), ConfigBytes);
  EXPECT_EQ(Frame(MessageType::TileFrame, SomeTile().Encode()), TileBytes);
  EXPECT_EQ(Frame(MessageType::InputEvent, SomeInput().Encode()), InputBytes);
  EXPECT_EQ(Frame(MessageType::KeyFrameRequest, {}), KeyFrameRequestBytes);
  EXPECT_EQ(Frame(MessageType::Stats, SomeStats().Encode()), StatsBytes);
  EXPECT_EQ(Frame(MessageType::Bye, ByeMessage{ "done" }.Encode()), ByeBytes);
  // And those bytes decode to the messages they were written from.
  ExpectSame(HelloMessage::Decode(PayloadOf(HelloBytes)), SomeHello());
  ExpectSame(ConfigMessage::Decode(PayloadOf(ConfigBytes)), SomeConfig());
  ExpectSame(TileFrameMessage::Decode(PayloadOf(TileBytes)), SomeTile());
  ExpectSame(InputEventMessage::Decode(PayloadOf(InputBytes)), SomeInput());
  ExpectSame(StatsMessage::Decode(PayloadOf(StatsBytes)), SomeStats());
  EXPECT_EQ(ByeMessage::Decode(PayloadOf(ByeBytes)).Reason, "done");
}

TEST(VideoProtocolWire, EveryMessageTypeRoundTripsAtItsLimits)
{
  const std::string longest(256, 'z'); // the longest string a message may carry
  for (const HelloMessage& m : { SomeHello(), HelloMessage{ longest, "", 0xff }, HelloMessage{} })
  {
    ExpectSame(RoundTrip(MessageType::Hello, m), m);
  }
  ConfigMessage whole = SomeConfig();
  whole.Codec = Codec::H264;
  whole.ViewWidth = whole.ViewHeight = whole.TileWidth = whole.TileHeight = 16384;
  whole.TileX = whole.TileY = 0;
  whole.TileIndex = 65534, whole.TileCount = 65535;
  whole.EncoderName = longest;
  for (const ConfigMessage& m : { SomeConfig(), whole })
  {
    ExpectSame(RoundTrip(MessageType::Config, m), m);
  }
  TileFrameMessage unchanged;
  unchanged.FrameNumber = std::numeric_limits<std::uint64_t>::max();
  unchanged.TileIndex = 65535;
  unchanged.Flags = Unchanged;
  unchanged.Times = { std::numeric_limits<std::int64_t>::min(), 0, -7,
    std::numeric_limits<std::int64_t>::max() };
  TileFrameMessage large = SomeTile();
  large.Data.assign(100000, 0xab);
  for (const TileFrameMessage& m : { SomeTile(), unchanged, large })
  {
    ExpectSame(RoundTrip(MessageType::TileFrame, m), m);
  }
  for (const InputKind kind : { InputKind::MousePress, InputKind::MouseRelease,
         InputKind::MouseMove, InputKind::Wheel, InputKind::Key })
  {
    InputEventMessage m = SomeInput();
    m.Kind = kind;
    m.X = -1.f, m.Y = 2.f, m.Delta = -1e3f, m.Key = 0xffffffffu;
    ExpectSame(RoundTrip(MessageType::InputEvent, m), m);
  }
  StatsMessage many;
  for (int i = 0; i < 600; ++i)
  {
    many.Values.emplace_back("figure " + std::to_string(i), i * 0.125 - 3.0);
  }
  for (const StatsMessage& m : { SomeStats(), StatsMessage{}, many })
  {
    ExpectSame(RoundTrip(MessageType::Stats, m), m);
  }
  for (const ByeMessage& m : { ByeMessage{ "done" }, ByeMessage{}, ByeMessage{ longest } })
  {
    ExpectSame(RoundTrip(MessageType::Bye, m), m);
  }
  // KeyFrameRequest has no payload: its frame parses with an empty one.
  MessageReader reader;
  reader.Feed(KeyFrameRequestBytes.data(), KeyFrameRequestBytes.size());
  Message parsed;
  ASSERT_EQ(reader.Next(parsed), MessageReader::Status::Ready);
  EXPECT_EQ(parsed.Type, MessageType::KeyFrameRequest);
  EXPECT_TRUE(parsed.Payload.empty());
}

TEST(VideoProtocolWire, TruncatedPayloadsNameTheMessageAndSayTruncated)
{
  for (const Case& c : EveryMessageWithAPayload())
  {
    const Bytes payload = PayloadOf(c.Framed);
    // A tile's data is the rest of its payload: only its fixed part can be cut.
    const std::size_t fixed = c.Type == MessageType::TileFrame ? 43 : payload.size();
    for (std::size_t size = 0; size < fixed; ++size)
    {
      const std::string error = ErrorOf(c.Decode, Bytes(payload.begin(), payload.begin() + size));
      EXPECT_EQ(error, std::string(c.Name) + ": truncated payload")
        << size << " of " << payload.size() << " bytes";
    }
    EXPECT_EQ(ErrorOf(c.Decode, payload), "") << c.Name;
  }
  EXPECT_EQ(ErrorOf([](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); },
              Bytes(TileBytes.begin() + HeaderBytes, TileBytes.begin() + HeaderBytes + 43)),
    "TileFrame: no data");
}

TEST(VideoProtocolWire, CorruptPayloadsAreRefusedWithWhatIsWrong)
{
  for (const Case& c : EveryMessageWithAPayload())
  {
    if (c.Type == MessageType::TileFrame)
    {
      continue; // trailing bytes are its data
    }
    Bytes longer = PayloadOf(c.Framed);
    longer.push_back(0);
    EXPECT_EQ(ErrorOf(c.Decode, longer), std::string(c.Name) + ": 1 bytes too many");
  }
  Bytes config = PayloadOf(ConfigBytes);
  config[0] = 7;
  EXPECT_EQ(
    ErrorOf([](const Bytes& p) { ConfigMessage::Decode(p); }, config), "Config: unknown codec 7");
  config = PayloadOf(ConfigBytes);
  config[25] = 9; // TileIndex 9 of 4 tiles
  EXPECT_EQ(ErrorOf([](const Bytes& p) { ConfigMessage::Decode(p); }, config),
    "Config: the tile does not fit the view");
  Bytes input = PayloadOf(InputBytes);
  input[0] = 0;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input),
    "InputEvent: unknown kind 0");
  input[0] = 6;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input),
    "InputEvent: unknown kind 6");
  input = PayloadOf(InputBytes);
  input[6] = 0x7f; // x's high byte: x becomes a huge number
  EXPECT_EQ(ErrorOf([](const Bytes& p) { InputEventMessage::Decode(p); }, input),
    "InputEvent: position or delta out of range");
  Bytes bye = { 0x01, 0x01 }; // a string of 257 bytes
  bye.resize(2 + 257, 'a');
  EXPECT_EQ(
    ErrorOf([](const Bytes& p) { ByeMessage::Decode(p); }, bye), "Bye: string of 257 bytes");
  Bytes stats = PayloadOf(StatsBytes);
  stats[0] = 3; // three figures announced, two sent
  EXPECT_EQ(
    ErrorOf([](const Bytes& p) { StatsMessage::Decode(p); }, stats), "Stats: truncated payload");
  Bytes tile = PayloadOf(TileBytes);
  tile[10] |= Unchanged;
  EXPECT_EQ(ErrorOf([](const Bytes& p) { TileFrameMessage::Decode(Bytes(p)); }, tile),
    "TileFrame: an unchanged tile with data");
  // Encoding refuses what decoding would: a string over 256 bytes.
  EXPECT_THROW(ByeMessage{ std::string(257, 'a') }.Encode(), ProtocolError);
}
