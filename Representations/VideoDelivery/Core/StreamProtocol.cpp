#include "StreamProtocol.h"

#include <cstring>
#include <type_traits>

namespace raysuite::video
{
namespace
{

constexpr std::size_t MaximumString = 256;

/// Writes fields in order, little endian (x86/ARM memory order).
class Writer
{
public:
  template <class T>
  void Value(const T& value)
  {
    static_assert(std::is_arithmetic_v<T>);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    Bytes.insert(Bytes.end(), bytes, bytes + sizeof(T));
  }
  /// An enumeration as one byte; lowest and highest bound it on reading.
  template <class E>
  void Enum(const E& value, E, E, const char*)
  {
    Value(static_cast<std::uint8_t>(value));
  }
  void String(const std::string& text)
  {
    if (text.size() > MaximumString)
    {
      throw ProtocolError("string longer than " + std::to_string(MaximumString) + " bytes");
    }
    Value(static_cast<std::uint16_t>(text.size()));
    Bytes.insert(Bytes.end(), text.begin(), text.end());
  }
  /// A u16 count, then each item's fields.
  template <class T, class Fields>
  void List(const std::vector<T>& items, Fields fields)
  {
    Value(static_cast<std::uint16_t>(items.size()));
    for (const T& item : items)
    {
      fields(*this, item);
    }
  }
  /// The rest of the payload: raw bytes, no length.
  void Rest(const std::vector<std::uint8_t>& data)
  {
    Bytes.reserve(Bytes.size() + data.size());
    Bytes.insert(Bytes.end(), data.begin(), data.end());
  }
  std::vector<std::uint8_t> Bytes;
};

/// Reads the same fields back, refusing a payload that is short, too long or
/// holds a value its field cannot take: ProtocolError("<Message>: ...").
class Reader
{
public:
  Reader(const std::vector<std::uint8_t>& bytes, const char* what)
    : Bytes(bytes)
    , What(what)
  {
  }
  /// Rest() may then take the payload's buffer instead of copying it.
  Reader(std::vector<std::uint8_t>&& bytes, const char* what)
    : Bytes(bytes)
    , Movable(&bytes)
    , What(what)
  {
  }

  template <class T>
  void Value(T& value)
  {
    static_assert(std::is_arithmetic_v<T>);
    Need(sizeof(T));
    std::memcpy(&value, Bytes.data() + Offset, sizeof(T));
    Offset += sizeof(T);
  }
  template <class E>
  void Enum(E& value, E lowest, E highest, const char* name)
  {
    std::uint8_t code = 0;
    Value(code);
    if (code < static_cast<std::uint8_t>(lowest) || code > static_cast<std::uint8_t>(highest))
    {
      throw ProtocolError(std::string(What) + ": unknown " + name + " " + std::to_string(code));
    }
    value = static_cast<E>(code);
  }
  void String(std::string& text)
  {
    std::uint16_t size = 0;
    Value(size);
    if (size > MaximumString)
    {
      throw ProtocolError(std::string(What) + ": string of " + std::to_string(size) + " bytes");
    }
    Need(size);
    text.assign(reinterpret_cast<const char*>(Bytes.data() + Offset), size);
    Offset += size;
  }
  template <class T, class Fields>
  void List(std::vector<T>& items, Fields fields)
  {
    std::uint16_t count = 0;
    Value(count);
    items.clear();
    for (std::uint16_t i = 0; i < count; ++i)
    {
      fields(*this, items.emplace_back());
    }
  }
  void Rest(std::vector<std::uint8_t>& data)
  {
    const auto start = static_cast<std::ptrdiff_t>(Offset);
    if (Movable)
    {
      Movable->erase(Movable->begin(), Movable->begin() + start);
      data = std::move(*Movable);
      Movable = nullptr;
      Finished = true; // Bytes is the moved-from payload now
    }
    else
    {
      data.assign(Bytes.begin() + start, Bytes.end());
      Offset = Bytes.size();
    }
  }
  void End() const
  {
    if (!Finished && Offset != Bytes.size())
    {
      throw ProtocolError(
        std::string(What) + ": " + std::to_string(Bytes.size() - Offset) + " bytes too many");
    }
  }

private:
  void Need(std::size_t size) const
  {
    if (Bytes.size() - Offset < size)
    {
      throw ProtocolError(std::string(What) + ": truncated payload");
    }
  }

  const std::vector<std::uint8_t>& Bytes;
  std::vector<std::uint8_t>* Movable = nullptr;
  const char* What;
  std::size_t Offset = 0;
  bool Finished = false;
};

/// Each message's payload, described once: Fields lists its fields in wire
/// order for Writer and Reader alike (M is the message, const when
/// writing), and Check refuses decoded values no field type can (sizes
/// that do not fit, a tile without data). Name prefixes the errors.
template <class Message>
struct Layout;

template <>
struct Layout<HelloMessage>
{
  static constexpr const char* Name = "Hello";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.String(m.Token);
    f.String(m.ClientName);
    f.Value(m.Flags);
  }
  static void Check(const HelloMessage&) {}
};

template <>
struct Layout<ConfigMessage>
{
  static constexpr const char* Name = "Config";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.Enum(m.Codec, Codec::H264, Codec::HEVC, "codec");
    f.Value(m.ViewWidth);
    f.Value(m.ViewHeight);
    f.Value(m.TileX);
    f.Value(m.TileY);
    f.Value(m.TileWidth);
    f.Value(m.TileHeight);
    f.Value(m.TileIndex);
    f.Value(m.TileCount);
    f.String(m.EncoderName);
  }
  static void Check(const ConfigMessage& m)
  {
    constexpr std::uint32_t Largest = 16384;
    if (m.ViewWidth == 0 || m.ViewHeight == 0 || m.ViewWidth > Largest || m.ViewHeight > Largest ||
      m.TileWidth == 0 || m.TileHeight == 0 || m.TileX + m.TileWidth > m.ViewWidth ||
      m.TileY + m.TileHeight > m.ViewHeight || m.TileCount == 0 || m.TileIndex >= m.TileCount)
    {
      throw ProtocolError("Config: the tile does not fit the view");
    }
  }
};

template <>
struct Layout<TileFrameMessage>
{
  static constexpr const char* Name = "TileFrame";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.Value(m.FrameNumber);
    f.Value(m.TileIndex);
    f.Value(m.Flags);
    f.Value(m.Times.Grabbed);
    f.Value(m.Times.Converted);
    f.Value(m.Times.Encoded);
    f.Value(m.Times.Sent);
    f.Rest(m.Data);
  }
  static void Check(const TileFrameMessage& m)
  {
    const bool unchanged = m.Flags & Unchanged;
    if (unchanged != m.Data.empty())
    {
      throw ProtocolError(
        unchanged ? "TileFrame: an unchanged tile with data" : "TileFrame: no data");
    }
  }
};

template <>
struct Layout<InputEventMessage>
{
  static constexpr const char* Name = "InputEvent";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.Enum(m.Kind, InputKind::MousePress, InputKind::Key, "kind");
    f.Value(m.Buttons);
    f.Value(m.Modifiers);
    f.Value(m.X);
    f.Value(m.Y);
    f.Value(m.Delta);
    f.Value(m.Key);
  }
  static void Check(const InputEventMessage& m)
  {
    // NaN fails both comparisons.
    if (!(m.X >= -1.f && m.X <= 2.f) || !(m.Y >= -1.f && m.Y <= 2.f) ||
      !(m.Delta >= -1e3f && m.Delta <= 1e3f))
    {
      throw ProtocolError("InputEvent: position or delta out of range");
    }
  }
};

template <>
struct Layout<StatsMessage>
{
  static constexpr const char* Name = "Stats";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.List(m.Values,
      [](F& item, auto& value)
      {
        item.String(value.first);
        item.Value(value.second);
      });
  }
  static void Check(const StatsMessage&) {}
};

template <>
struct Layout<ByeMessage>
{
  static constexpr const char* Name = "Bye";
  template <class F, class M>
  static void Fields(F& f, M& m)
  {
    f.String(m.Reason);
  }
  static void Check(const ByeMessage&) {}
};

template <class M>
std::vector<std::uint8_t> Encode(const M& message)
{
  Writer w;
  Layout<M>::Fields(w, message);
  return std::move(w.Bytes);
}

template <class M, class Payload>
M Decode(Payload&& payload)
{
  Reader r(std::forward<Payload>(payload), Layout<M>::Name);
  M message;
  Layout<M>::Fields(r, message);
  r.End();
  Layout<M>::Check(message);
  return message;
}

/// Per type: its name and its largest payload (0: bounded by frameLimit).
struct TypeEntry
{
  MessageType Type;
  const char* Name;
  std::size_t MaximumPayload;
};
constexpr TypeEntry Types[] = {
  { MessageType::Hello, "Hello", 1024 },
  { MessageType::Config, "Config", 1024 },
  { MessageType::TileFrame, "TileFrame", 0 },
  { MessageType::InputEvent, "InputEvent", 64 },
  { MessageType::KeyFrameRequest, "KeyFrameRequest", 64 },
  { MessageType::Stats, "Stats", 16384 },
  { MessageType::Bye, "Bye", 1024 },
};

const TypeEntry* Find(MessageType type)
{
  for (const TypeEntry& entry : Types)
  {
    if (entry.Type == type)
    {
      return &entry;
    }
  }
  return nullptr;
}

} // namespace

std::size_t MaximumPayload(MessageType type, std::size_t frameLimit)
{
  const TypeEntry* entry = Find(type);
  if (!entry)
  {
    return 0; // unknown type
  }
  return entry->MaximumPayload ? entry->MaximumPayload : frameLimit;
}

const char* MessageTypeName(MessageType type)
{
  const TypeEntry* entry = Find(type);
  return entry ? entry->Name : "unknown";
}

std::vector<std::uint8_t> Frame(MessageType type, const std::vector<std::uint8_t>& payload)
{
  Writer w;
  w.Value(ProtocolMagic);
  w.Value(ProtocolVersion);
  w.Value(static_cast<std::uint16_t>(type));
  w.Value(static_cast<std::uint32_t>(payload.size()));
  w.Rest(payload);
  return std::move(w.Bytes);
}

std::vector<std::uint8_t> HelloMessage::Encode() const
{
  return video::Encode(*this);
}
HelloMessage HelloMessage::Decode(const std::vector<std::uint8_t>& payload)
{
  return video::Decode<HelloMessage>(payload);
}

std::vector<std::uint8_t> ConfigMessage::Encode() const
{
  return video::Encode(*this);
}
ConfigMessage ConfigMessage::Decode(const std::vector<std::uint8_t>& payload)
{
  return video::Decode<ConfigMessage>(payload);
}

std::vector<std::uint8_t> TileFrameMessage::Encode() const
{
  return video::Encode(*this);
}
TileFrameMessage TileFrameMessage::Decode(std::vector<std::uint8_t>&& payload)
{
  return video::Decode<TileFrameMessage>(std::move(payload));
}

std::vector<std::uint8_t> InputEventMessage::Encode() const
{
  return video::Encode(*this);
}
InputEventMessage InputEventMessage::Decode(const std::vector<std::uint8_t>& payload)
{
  return video::Decode<InputEventMessage>(payload);
}

std::vector<std::uint8_t> StatsMessage::Encode() const
{
  return video::Encode(*this);
}
StatsMessage StatsMessage::Decode(const std::vector<std::uint8_t>& payload)
{
  return video::Decode<StatsMessage>(payload);
}

std::vector<std::uint8_t> ByeMessage::Encode() const
{
  return video::Encode(*this);
}
ByeMessage ByeMessage::Decode(const std::vector<std::uint8_t>& payload)
{
  return video::Decode<ByeMessage>(payload);
}

} // namespace raysuite::video
