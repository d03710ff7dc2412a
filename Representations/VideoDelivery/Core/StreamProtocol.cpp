#include "StreamProtocol.h"

#include <cstring>

namespace raysuite::video {
namespace {

constexpr std::size_t kMaximumString = 256;

class Writer {
public:
  template <class T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);  // x86/ARM: little endian
    Bytes.insert(Bytes.end(), bytes, bytes + sizeof(T));
  }
  void PutString(const std::string& text) {
    if (text.size() > kMaximumString) {
      throw ProtocolError("string longer than " + std::to_string(kMaximumString) + " bytes");
    }
    Put(static_cast<std::uint16_t>(text.size()));
    Bytes.insert(Bytes.end(), text.begin(), text.end());
  }
  std::vector<std::uint8_t> Bytes;
};

class Reader {
public:
  explicit Reader(const std::vector<std::uint8_t>& bytes, const char* what) : Bytes(bytes), What(what) {}
  template <class T>
  T Get() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, Bytes.data() + Offset, sizeof(T));
    Offset += sizeof(T);
    return value;
  }
  std::string GetString() {
    const auto size = Get<std::uint16_t>();
    if (size > kMaximumString) {
      throw ProtocolError(std::string(What) + ": string of " + std::to_string(size) + " bytes");
    }
    Need(size);
    std::string text(reinterpret_cast<const char*>(Bytes.data() + Offset), size);
    Offset += size;
    return text;
  }
  void Need(std::size_t size) const {
    if (Bytes.size() - Offset < size) {
      throw ProtocolError(std::string(What) + ": truncated payload");
    }
  }
  void End() const {
    if (Offset != Bytes.size()) {
      throw ProtocolError(std::string(What) + ": " + std::to_string(Bytes.size() - Offset) + " bytes too many");
    }
  }
  std::size_t Offset = 0;

private:
  const std::vector<std::uint8_t>& Bytes;
  const char* What;
};

}  // namespace

std::size_t MaximumPayload(MessageType type, std::size_t frameLimit) {
  switch (type) {
    case MessageType::Hello:
    case MessageType::Config:
    case MessageType::Bye:
      return 1024;
    case MessageType::TileFrame:
      return frameLimit;
    case MessageType::InputEvent:
    case MessageType::KeyFrameRequest:
      return 64;
    case MessageType::Stats:
      return 16384;
  }
  return 0;  // unknown type
}

const char* MessageTypeName(MessageType type) {
  switch (type) {
    case MessageType::Hello: return "Hello";
    case MessageType::Config: return "Config";
    case MessageType::TileFrame: return "TileFrame";
    case MessageType::InputEvent: return "InputEvent";
    case MessageType::KeyFrameRequest: return "KeyFrameRequest";
    case MessageType::Stats: return "Stats";
    case MessageType::Bye: return "Bye";
  }
  return "unknown";
}

std::vector<std::uint8_t> Frame(MessageType type, const std::vector<std::uint8_t>& payload) {
  Writer w;
  w.Put(kProtocolMagic);
  w.Put(kProtocolVersion);
  w.Put(static_cast<std::uint16_t>(type));
  w.Put(static_cast<std::uint32_t>(payload.size()));
  w.Bytes.insert(w.Bytes.end(), payload.begin(), payload.end());
  return std::move(w.Bytes);
}

std::vector<std::uint8_t> HelloMessage::Encode() const {
  Writer w;
  w.PutString(token);
  w.PutString(clientName);
  w.Put(flags);
  return std::move(w.Bytes);
}

HelloMessage HelloMessage::Decode(const std::vector<std::uint8_t>& payload) {
  Reader r(payload, "Hello");
  HelloMessage m;
  m.token = r.GetString();
  m.clientName = r.GetString();
  m.flags = r.Get<std::uint8_t>();
  r.End();
  return m;
}

std::vector<std::uint8_t> ConfigMessage::Encode() const {
  Writer w;
  w.Put(static_cast<std::uint8_t>(codec));
  for (std::uint32_t v : {viewWidth, viewHeight, tileX, tileY, tileWidth, tileHeight}) {
    w.Put(v);
  }
  w.Put(tileIndex);
  w.Put(tileCount);
  w.PutString(encoderName);
  return std::move(w.Bytes);
}

ConfigMessage ConfigMessage::Decode(const std::vector<std::uint8_t>& payload) {
  Reader r(payload, "Config");
  ConfigMessage m;
  const auto codec = r.Get<std::uint8_t>();
  if (codec > static_cast<std::uint8_t>(Codec::HEVC)) {
    throw ProtocolError("Config: unknown codec " + std::to_string(codec));
  }
  m.codec = static_cast<Codec>(codec);
  for (std::uint32_t* v : {&m.viewWidth, &m.viewHeight, &m.tileX, &m.tileY, &m.tileWidth, &m.tileHeight}) {
    *v = r.Get<std::uint32_t>();
  }
  m.tileIndex = r.Get<std::uint16_t>();
  m.tileCount = r.Get<std::uint16_t>();
  m.encoderName = r.GetString();
  r.End();
  constexpr std::uint32_t kLargest = 16384;
  if (m.viewWidth == 0 || m.viewHeight == 0 || m.viewWidth > kLargest || m.viewHeight > kLargest ||
      m.tileWidth == 0 || m.tileHeight == 0 || m.tileX + m.tileWidth > m.viewWidth ||
      m.tileY + m.tileHeight > m.viewHeight || m.tileCount == 0 || m.tileIndex >= m.tileCount) {
    throw ProtocolError("Config: the tile does not fit the view");
  }
  return m;
}

std::vector<std::uint8_t> TileFrameMessage::Encode() const {
  Writer w;
  w.Put(frameNumber);
  w.Put(tileIndex);
  w.Put(flags);
  for (std::int64_t t : {times.grabbed, times.converted, times.encoded, times.sent}) {
    w.Put(t);
  }
  w.Bytes.reserve(w.Bytes.size() + data.size());
  w.Bytes.insert(w.Bytes.end(), data.begin(), data.end());
  return std::move(w.Bytes);
}

TileFrameMessage TileFrameMessage::Decode(std::vector<std::uint8_t>&& payload) {
  Reader r(payload, "TileFrame");
  TileFrameMessage m;
  m.frameNumber = r.Get<std::uint64_t>();
  m.tileIndex = r.Get<std::uint16_t>();
  m.flags = r.Get<std::uint8_t>();
  for (std::int64_t* t : {&m.times.grabbed, &m.times.converted, &m.times.encoded, &m.times.sent}) {
    *t = r.Get<std::int64_t>();
  }
  const bool unchanged = m.flags & kUnchanged;
  if (unchanged != (r.Offset == payload.size())) {
    throw ProtocolError(unchanged ? "TileFrame: an unchanged tile with data" : "TileFrame: no data");
  }
  payload.erase(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(r.Offset));
  m.data = std::move(payload);
  return m;
}

std::vector<std::uint8_t> InputEventMessage::Encode() const {
  Writer w;
  w.Put(static_cast<std::uint8_t>(kind));
  w.Put(buttons);
  w.Put(modifiers);
  w.Put(x);
  w.Put(y);
  w.Put(delta);
  w.Put(key);
  return std::move(w.Bytes);
}

InputEventMessage InputEventMessage::Decode(const std::vector<std::uint8_t>& payload) {
  Reader r(payload, "InputEvent");
  InputEventMessage m;
  const auto kind = r.Get<std::uint8_t>();
  if (kind < 1 || kind > static_cast<std::uint8_t>(InputKind::Key)) {
    throw ProtocolError("InputEvent: unknown kind " + std::to_string(kind));
  }
  m.kind = static_cast<InputKind>(kind);
  m.buttons = r.Get<std::uint8_t>();
  m.modifiers = r.Get<std::uint8_t>();
  m.x = r.Get<float>();
  m.y = r.Get<float>();
  m.delta = r.Get<float>();
  m.key = r.Get<std::uint32_t>();
  r.End();
  // NaN fails both comparisons.
  if (!(m.x >= -1.f && m.x <= 2.f) || !(m.y >= -1.f && m.y <= 2.f) || !(m.delta >= -1e3f && m.delta <= 1e3f)) {
    throw ProtocolError("InputEvent: position or delta out of range");
  }
  return m;
}

std::vector<std::uint8_t> StatsMessage::Encode() const {
  Writer w;
  w.Put(static_cast<std::uint16_t>(values.size()));
  for (const auto& [name, value] : values) {
    w.PutString(name);
    w.Put(value);
  }
  return std::move(w.Bytes);
}

StatsMessage StatsMessage::Decode(const std::vector<std::uint8_t>& payload) {
  Reader r(payload, "Stats");
  StatsMessage m;
  const auto count = r.Get<std::uint16_t>();
  for (std::uint16_t i = 0; i < count; ++i) {
    std::string name = r.GetString();
    m.values.emplace_back(std::move(name), r.Get<double>());
  }
  r.End();
  return m;
}

std::vector<std::uint8_t> ByeMessage::Encode() const {
  Writer w;
  w.PutString(reason);
  return std::move(w.Bytes);
}

ByeMessage ByeMessage::Decode(const std::vector<std::uint8_t>& payload) {
  Reader r(payload, "Bye");
  ByeMessage m;
  m.reason = r.GetString();
  r.End();
  return m;
}

}  // namespace raysuite::video
