#include "TileStreamClient.h"

#include "GrabbedTile.h"
#include "VideoDecoder.h"

#include <cstring>
#include <stdexcept>

namespace raysuite::video {

struct TileStreamClient::Received {
  std::optional<ConfigMessage> config;  // a new stream configuration, or
  TileFrameMessage tile;                // a tile
  std::int64_t receivedNs = 0;
  std::size_t bytes = 0;
};

namespace {
double Ms(std::int64_t fromNs, std::int64_t toNs) { return static_cast<double>(toNs - fromNs) * 1e-6; }

// Decoded pictures cover their tile, padded by the encoder by a few pixels
// at most; a small picture for a huge tile is a server lying about sizes.
bool PictureFitsTile(int width, int height, const ConfigMessage& config) {
  const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
  return w >= config.tileWidth && h >= config.tileHeight && w <= config.tileWidth + 16 && h <= config.tileHeight + 16;
}
}  // namespace

TileStreamClient::TileStreamClient(StreamClientOptions options)
  : Options_(std::move(options)), ToDecode_(Options_.queueFrames), ToDisplay_(Options_.queueFrames) {
  Transport_ = std::make_unique<TcpTransport>(
    TcpSocket::Connect(Options_.host, Options_.port, Options_.connectTimeout), Options_.frameLimit);
  // What a server sends, nothing else, each type within its bound.
  Transport_->Allow({MessageType::Config, MessageType::TileFrame, MessageType::Stats, MessageType::Bye});
  HelloMessage hello;
  hello.token = Options_.token;
  hello.clientName = Options_.clientName;
  SendMessage(MessageType::Hello, hello.Encode());
  // The server answers with a Stats "accepted", or with Bye and its reason.
  Message message;
  std::string error;
  auto status = Transport_->Receive(message, error, Options_.connectTimeout);
  const std::string where = "video stream " + Options_.host + ":" + std::to_string(Options_.port);
  if (status == MessageReader::Status::Error) {
    throw std::runtime_error(where + ": " + error);
  }
  if (status == MessageReader::Status::NeedMore) {
    throw std::runtime_error(where + ": no answer to hello");
  }
  if (message.type == MessageType::Bye) {
    throw std::runtime_error(where + " refused: " + ByeMessage::Decode(message.payload).reason);
  }
  if (message.type != MessageType::Stats) {
    throw std::runtime_error(where + ": unexpected " + MessageTypeName(message.type) + " after hello");
  }
  Receiver_ = std::thread(&TileStreamClient::ReceiveLoop, this);
  Decoder_ = std::thread(&TileStreamClient::DecodeLoop, this);
}

TileStreamClient::~TileStreamClient() {
  if (!Ended_) {
    try {
      SendMessage(MessageType::Bye, ByeMessage{"client closing"}.Encode());
    } catch (const std::exception&) {
    }
  }
  End("client closed");
  Receiver_.join();
  Decoder_.join();
}

void TileStreamClient::End(const std::string& reason) {
  if (Ended_.exchange(true)) {
    return;
  }
  {
    std::lock_guard<std::mutex> lock(Mutex_);
    CloseReason_ = reason;
  }
  Transport_->Shutdown();
  ToDecode_.Close();
  ToDisplay_.Close();
  if (Options_.log) {
    Options_.log("video stream " + Options_.host + ":" + std::to_string(Options_.port) + " ended: " + reason);
  }
}

ConfigMessage TileStreamClient::Config() const {
  std::lock_guard<std::mutex> lock(Mutex_);
  return Config_;
}

std::string TileStreamClient::CloseReason() const {
  std::lock_guard<std::mutex> lock(Mutex_);
  return CloseReason_;
}

void TileStreamClient::SetBitstreamSink(std::function<void(const TileFrameMessage&)> sink) {
  std::lock_guard<std::mutex> lock(Mutex_);
  Sink_ = std::move(sink);
}

void TileStreamClient::SendMessage(MessageType type, const std::vector<std::uint8_t>& payload) {
  std::lock_guard<std::mutex> lock(SendMutex_);
  Transport_->Send(Frame(type, payload), std::chrono::milliseconds(2000));
}

void TileStreamClient::SendInput(const InputEventMessage& event) { SendMessage(MessageType::InputEvent, event.Encode()); }
void TileStreamClient::RequestKeyFrame() { SendMessage(MessageType::KeyFrameRequest, {}); }
void TileStreamClient::SendStats(const StatsMessage& stats) { SendMessage(MessageType::Stats, stats.Encode()); }

ClientCounters TileStreamClient::Counters() const {
  ClientCounters c;
  c.tilesReceived = Received_;
  c.tilesDecoded = Decoded_;
  c.tilesUnchanged = Unchanged_;
  c.tilesDropped = ToDisplay_.Dropped();
  c.bytesReceived = Bytes_;
  c.decodeErrors = Errors_;
  return c;
}

std::optional<DecodedTile> TileStreamClient::Next(std::chrono::milliseconds timeout) {
  return ToDisplay_.PopFor(timeout);
}

std::string TileStreamClient::CheckConfig(const ConfigMessage& config) const {
  const std::uint64_t pixels = static_cast<std::uint64_t>(config.viewWidth) * config.viewHeight;
  if (pixels > Options_.maximumViewPixels) {
    return "a view of " + std::to_string(config.viewWidth) + "x" + std::to_string(config.viewHeight) +
      " exceeds this client's bound of " + std::to_string(Options_.maximumViewPixels) + " pixels";
  }
  return {};
}

void TileStreamClient::ReceiveLoop() {
  try {
    while (!Ended_) {
      Message message;
      std::string error;
      auto status = Transport_->Receive(message, error, std::chrono::milliseconds(250));
      if (status == MessageReader::Status::Error) {
        return End("protocol error from server: " + error);
      }
      if (status == MessageReader::Status::NeedMore) {
        continue;
      }
      auto item = std::make_shared<Received>();
      item->receivedNs = NowNs();
      item->bytes = message.payload.size() + kHeaderBytes;
      Bytes_ += item->bytes;
      if (message.type == MessageType::Config) {
        item->config = ConfigMessage::Decode(message.payload);
        const std::string bad = CheckConfig(*item->config);
        if (!bad.empty()) {
          return End("refused the server's configuration: " + bad);
        }
      } else if (message.type == MessageType::TileFrame) {
        item->tile = TileFrameMessage::Decode(std::move(message.payload));
        ++Received_;
        std::function<void(const TileFrameMessage&)> sink;
        {
          std::lock_guard<std::mutex> lock(Mutex_);
          sink = Sink_;
        }
        if (sink) {
          sink(item->tile);
        }
      } else if (message.type == MessageType::Bye) {
        return End("server said bye: " + ByeMessage::Decode(message.payload).reason);
      } else if (message.type == MessageType::Stats) {
        StatsMessage::Decode(message.payload);
        continue;
      } else {
        return End(std::string("unexpected ") + MessageTypeName(message.type) + " from server");
      }
      if (!ToDecode_.Push(std::move(item))) {
        return;
      }
    }
  } catch (const ConnectionClosed& e) {
    End(std::string("server left (") + e.what() + ")");
  } catch (const std::exception& e) {
    End(std::string("protocol error from server: ") + e.what());
  }
}

void TileStreamClient::DecodeLoop() {
  std::unique_ptr<VideoDecoder> decoder;
  ConfigMessage config;
  std::shared_ptr<const std::vector<std::uint8_t>> last;
  std::vector<std::uint8_t> padded;
  std::vector<std::shared_ptr<std::vector<std::uint8_t>>> pool;
  bool waitingForKey = true;
  try {
    while (auto popped = ToDecode_.Pop()) {
      Received& item = **popped;
      if (item.config) {
        if (!decoder || item.config->codec != config.codec) {
          decoder = std::make_unique<VideoDecoder>(item.config->codec, Options_.decoder, Options_.log,
            Options_.decoderThreads);
        }
        // The tile with the decoder's own padding (aligned to 16-64 pixels),
        // no more: a bitstream announcing a larger picture fails unallocated.
        decoder->LimitPixels(static_cast<std::int64_t>(item.config->tileWidth + 128) * (item.config->tileHeight + 128));
        config = *item.config;
        {
          std::lock_guard<std::mutex> lock(Mutex_);
          Config_ = config;
        }
        last.reset();
        waitingForKey = true;
        continue;
      }
      DecodedTile out;
      out.frameNumber = item.tile.frameNumber;
      out.config = config;
      out.server = item.tile.times;
      out.receivedNs = item.receivedNs;
      out.bytes = item.bytes;
      out.keyFrame = item.tile.flags & kKeyFrame;
      if (item.tile.flags & kUnchanged) {
        if (!last) {
          continue;  // nothing to repeat yet
        }
        ++Unchanged_;
        out.unchanged = true;
        out.rgba = last;
        out.decodedNs = out.displayableNs = NowNs();
      } else {
        if (waitingForKey && !out.keyFrame) {
          continue;  // joined mid-stream or after an error: wait for the IDR
        }
        VideoFrame picture;
        try {
          picture = decoder->Decode(item.tile.data.data(), item.tile.data.size());
        } catch (const std::runtime_error& e) {
          ++Errors_;
          waitingForKey = true;
          RequestKeyFrame();
          continue;
        }
        waitingForKey = false;
        if (!picture) {
          continue;
        }
        out.decodedNs = NowNs();
        const int w = picture->width, h = picture->height;
        if (!PictureFitsTile(w, h, config)) {
          return End("the server's " + std::to_string(w) + "x" + std::to_string(h) + " picture does not match its " +
            std::to_string(config.tileWidth) + "x" + std::to_string(config.tileHeight) + " tile");
        }
        // A buffer no one holds any more (the display queue and the
        // application release theirs): no new pages for each 1080p frame.
        std::shared_ptr<std::vector<std::uint8_t>> rgba;
        for (auto& buffer : pool) {
          if (buffer.use_count() == 1) {
            rgba = buffer;
            break;
          }
        }
        if (!rgba) {
          rgba = std::make_shared<std::vector<std::uint8_t>>();
          if (pool.size() < 8) {
            pool.push_back(rgba);
          }
        }
        rgba->resize(static_cast<std::size_t>(config.tileWidth) * config.tileHeight * 4);
        if (static_cast<std::uint32_t>(w) == config.tileWidth && static_cast<std::uint32_t>(h) == config.tileHeight) {
          decoder->ToRgba(*picture, rgba->data(), w * 4);
        } else {
          // Odd tile sizes travel padded to even: crop.
          padded.resize(static_cast<std::size_t>(w) * h * 4);
          decoder->ToRgba(*picture, padded.data(), w * 4);
          const std::size_t row = static_cast<std::size_t>(std::min<std::uint32_t>(config.tileWidth, w)) * 4;
          for (std::uint32_t j = 0; j < config.tileHeight && static_cast<int>(j) < h; ++j) {
            std::memcpy(rgba->data() + j * config.tileWidth * 4, padded.data() + static_cast<std::size_t>(j) * w * 4, row);
          }
        }
        out.rgba = last = std::move(rgba);
        out.displayableNs = NowNs();
        ++Decoded_;
        Statistics_.Add("client.decode", Ms(item.receivedNs, out.decodedNs));
        Statistics_.Add("client.to_rgba", Ms(out.decodedNs, out.displayableNs));
        Statistics_.Add("server.convert", Ms(out.server.grabbed, out.server.converted));
        Statistics_.Add("server.encode", Ms(out.server.converted, out.server.encoded));
        Statistics_.Add("server.queue_send", Ms(out.server.encoded, out.server.sent));
        Statistics_.Add("network", Ms(out.server.sent, item.receivedNs));
        Statistics_.Add("grab_to_displayable", Ms(out.server.grabbed, out.displayableNs));
      }
      ToDisplay_.Offer(std::move(out));
    }
  } catch (const std::exception& e) {
    End(std::string("decoding failed: ") + e.what());
  }
}

}  // namespace raysuite::video
