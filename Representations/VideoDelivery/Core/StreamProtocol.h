#pragma once
// RaySuite's video stream protocol, version 1: length-prefixed binary
// messages over TCP (or WebSocket binary frames), little endian.
//
//   header  magic "RSVS" (4) | version u16 | type u16 | payload length u32
//   payload one of the messages below; each type has its own size bound
//
// Client -> server: Hello, InputEvent, KeyFrameRequest, Stats, Bye.
// Server -> client: Config, TileFrame, Stats, Bye.
//
// Each message's payload is described once, in StreamProtocol.cpp: its
// Layout lists the fields in wire order (numbers, one-byte enumerations,
// u16-length strings, u16-counted lists, the raw rest), and Encode and
// Decode both walk that list. Testing/Core/TestVideoProtocolWire.cpp holds
// one message per type as bytes.
#include "VideoCodec.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace raysuite::video
{

constexpr std::uint32_t ProtocolMagic = 0x53565352; // "RSVS" in memory order
constexpr std::uint16_t ProtocolVersion = 1;
constexpr std::size_t HeaderBytes = 12;

enum class MessageType : std::uint16_t
{
  Hello = 1,
  Config = 2,
  TileFrame = 3,
  InputEvent = 4,
  KeyFrameRequest = 5,
  Stats = 6,
  Bye = 7,
};

/// Largest payload accepted per type; `frameLimit` bounds TileFrame.
std::size_t MaximumPayload(MessageType type, std::size_t frameLimit);
const char* MessageTypeName(MessageType type);

struct Message
{
  MessageType Type = MessageType::Bye;
  std::vector<std::uint8_t> Payload;
};

/// Header + payload, ready to send.
std::vector<std::uint8_t> Frame(MessageType type, const std::vector<std::uint8_t>& payload);

/// Thrown by the Decode functions on a malformed payload.
struct ProtocolError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

enum HelloFlags : std::uint8_t
{
  /// Browser fallback: the server sends fragmented MP4 instead of Annex B.
  WantsFragmentedMp4 = 1,
};

struct HelloMessage
{
  std::string Token;
  std::string ClientName;
  std::uint8_t Flags = 0;
  std::vector<std::uint8_t> Encode() const;
  static HelloMessage Decode(const std::vector<std::uint8_t>& payload);
};

/// What the server streams: this connection's tile of the whole view.
struct ConfigMessage
{
  video::Codec Codec = video::Codec::H264;
  std::uint32_t ViewWidth = 0, ViewHeight = 0;
  std::uint32_t TileX = 0, TileY = 0, TileWidth = 0, TileHeight = 0;
  std::uint16_t TileIndex = 0, TileCount = 1;
  std::string EncoderName;
  std::vector<std::uint8_t> Encode() const;
  static ConfigMessage Decode(const std::vector<std::uint8_t>& payload);
};

enum TileFlags : std::uint8_t
{
  KeyFrame = 1,
  /// The tile's pixels did not change: no payload, show the previous tile.
  Unchanged = 2,
  /// The tile's size changed: a Config message came first.
  Resized = 4,
};

/// Steady-clock nanoseconds at each server stage (CLOCK_MONOTONIC: the same
/// clock for all processes on one host).
struct ServerStageTimes
{
  std::int64_t Grabbed = 0, Converted = 0, Encoded = 0, Sent = 0;
};

struct TileFrameMessage
{
  std::uint64_t FrameNumber = 0;
  std::uint16_t TileIndex = 0;
  std::uint8_t Flags = 0;
  ServerStageTimes Times;
  std::vector<std::uint8_t> Data; // Annex B access unit, or an fMP4 fragment
  std::vector<std::uint8_t> Encode() const;
  static TileFrameMessage Decode(std::vector<std::uint8_t>&& payload);
};

enum class InputKind : std::uint8_t
{
  MousePress = 1,
  MouseRelease = 2,
  MouseMove = 3,
  Wheel = 4,
  Key = 5
};

/// Pointer positions are normalised to the whole view, [0, 1], origin top left.
struct InputEventMessage
{
  InputKind Kind = InputKind::MouseMove;
  std::uint8_t Buttons = 0;   // bit 0 left, 1 middle, 2 right
  std::uint8_t Modifiers = 0; // bit 0 shift, 1 control, 2 alt
  float X = 0, Y = 0;
  float Delta = 0; // wheel steps
  std::uint32_t Key = 0;
  std::vector<std::uint8_t> Encode() const;
  static InputEventMessage Decode(const std::vector<std::uint8_t>& payload);
};

/// Named figures (latency medians, counters) in either direction.
struct StatsMessage
{
  std::vector<std::pair<std::string, double>> Values;
  std::vector<std::uint8_t> Encode() const;
  static StatsMessage Decode(const std::vector<std::uint8_t>& payload);
};

struct ByeMessage
{
  std::string Reason;
  std::vector<std::uint8_t> Encode() const;
  static ByeMessage Decode(const std::vector<std::uint8_t>& payload);
};

} // namespace raysuite::video
