#include "MessageReader.h"

#include <algorithm>
#include <cstring>

namespace raysuite::video {
namespace {

struct Header {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t type;
  std::uint32_t length;
};

Header ReadHeader(const std::uint8_t* bytes) {
  Header h{};
  std::memcpy(&h.magic, bytes, 4);
  std::memcpy(&h.version, bytes + 4, 2);
  std::memcpy(&h.type, bytes + 6, 2);
  std::memcpy(&h.length, bytes + 8, 4);
  return h;
}

}  // namespace

void MessageReader::Feed(const std::uint8_t* data, std::size_t size) {
  if (!Error_.empty()) {
    return;
  }
  // Drop consumed bytes before growing, so the buffer stays one message big.
  if (Start_ > 0 && Start_ == Buffer_.size()) {
    Buffer_.clear();
    Start_ = 0;
  } else if (Start_ > (1u << 16) && Start_ * 2 > Buffer_.size()) {
    Buffer_.erase(Buffer_.begin(), Buffer_.begin() + static_cast<std::ptrdiff_t>(Start_));
    Start_ = 0;
  }
  Buffer_.insert(Buffer_.end(), data, data + size);
}

bool MessageReader::CheckHeader() {
  const Header h = ReadHeader(Buffer_.data() + Start_);
  if (h.magic != kProtocolMagic) {
    Error_ = "wrong magic (not a RaySuite video stream)";
  } else if (h.version != kProtocolVersion) {
    Error_ = "protocol version " + std::to_string(h.version) + ", this side speaks " + std::to_string(kProtocolVersion);
  } else {
    const auto type = static_cast<MessageType>(h.type);
    const std::size_t limit = MaximumPayload(type, FrameLimit_);
    if (limit == 0) {
      Error_ = "unknown message type " + std::to_string(h.type);
    } else if (!Allowed(h.type)) {
      Error_ = std::string(MessageTypeName(type)) + " where only " + AllowedNames() + " may come";
    } else if (h.length > limit) {
      Error_ = std::string(MessageTypeName(type)) + " of " + std::to_string(h.length) + " bytes exceeds the bound of " +
        std::to_string(limit);
    }
  }
  return Error_.empty();
}

MessageReader::Status MessageReader::Next(Message& message) {
  if (!Error_.empty()) {
    return Status::Error;
  }
  const std::size_t available = Buffer_.size() - Start_;
  if (available < kHeaderBytes) {
    return Status::NeedMore;
  }
  if (!CheckHeader()) {
    return Status::Error;
  }
  const Header h = ReadHeader(Buffer_.data() + Start_);
  if (available - kHeaderBytes < h.length) {
    return Status::NeedMore;
  }
  message.type = static_cast<MessageType>(h.type);
  const auto begin = Buffer_.begin() + static_cast<std::ptrdiff_t>(Start_ + kHeaderBytes);
  message.payload.assign(begin, begin + h.length);
  Start_ += kHeaderBytes + h.length;
  return Status::Ready;
}

void MessageReader::Allow(std::initializer_list<MessageType> types) {
  Allowed_ = 0;
  for (MessageType type : types) {
    Allowed_ |= 1u << static_cast<std::uint16_t>(type);
  }
}

std::string MessageReader::AllowedNames() const {
  std::string names;
  for (std::uint16_t type = 0; type < 32; ++type) {
    if (Allowed(type) && MaximumPayload(static_cast<MessageType>(type), FrameLimit_) > 0) {
      names += (names.empty() ? "" : ", ") + std::string(MessageTypeName(static_cast<MessageType>(type)));
    }
  }
  return names;
}

std::size_t MessageReader::LargestMessage() const {
  std::size_t largest = 0;
  for (std::uint16_t type = 0; type < 32; ++type) {
    if (Allowed(type)) {
      largest = std::max(largest, MaximumPayload(static_cast<MessageType>(type), FrameLimit_));
    }
  }
  return kHeaderBytes + largest;
}

std::size_t MessageReader::Missing() const {
  const std::size_t available = Buffer_.size() - Start_;
  if (available < kHeaderBytes) {
    return kHeaderBytes - available;
  }
  const Header h = ReadHeader(Buffer_.data() + Start_);
  return kHeaderBytes + h.length > available ? kHeaderBytes + h.length - available : 0;
}

}  // namespace raysuite::video
