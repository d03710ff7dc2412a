#include "ServerConnection.h"

#include "Mp4Fragmenter.h"
#include "PixelConverter.h"
#include "VideoEncoder.h"

extern "C" {
#include <libavutil/pixfmt.h>
}

namespace raysuite::video {

struct ServerConnection::Outgoing {
  std::vector<std::uint8_t> config;  // a framed Config to send first, if any
  TileFrameMessage tile;
};

namespace {
double Ms(std::int64_t fromNs, std::int64_t toNs) { return static_cast<double>(toNs - fromNs) * 1e-6; }
}  // namespace

ServerConnection::ServerConnection(std::unique_ptr<StreamTransport> transport, ConnectionSetup setup,
  InputHandler input, Log log, Log warn, StageStatistics* statistics)
  : Transport_(std::move(transport)), Setup_(std::move(setup)), Input_(std::move(input)), Log_(std::move(log)),
    Warn_(std::move(warn)),
    Statistics_(statistics), Peer_(Transport_->PeerName()), Grabbed_(Setup_.queueFrames),
    ToDelay_(Setup_.queueFrames), ToSend_(Setup_.delay.Enabled() ? 1024 : Setup_.queueFrames) {
  Reader_ = std::thread(&ServerConnection::ReadLoop, this);
  Encoder_ = std::thread(&ServerConnection::EncodeLoop, this);
  if (Setup_.delay.Enabled()) {
    Delayer_ = std::thread(&ServerConnection::DelayLoop, this);
  }
  Sender_ = std::thread(&ServerConnection::SendLoop, this);
}

ServerConnection::~ServerConnection() {
  Stop();
  for (std::thread* t : {&Reader_, &Encoder_, &Delayer_, &Sender_}) {
    if (t->joinable()) {
      t->join();
    }
  }
}

void ServerConnection::Offer(const std::shared_ptr<const GrabbedTile>& tile) {
  if (!Finished_) {
    Grabbed_.Offer(tile);
  }
}

void ServerConnection::Stop(const std::string& reason) {
  if (!Finished_) {
    // Best effort: the client learns why (it may be gone already).
    try {
      Transport_->Send(Frame(MessageType::Bye, ByeMessage{reason}.Encode()), std::chrono::milliseconds(200));
    } catch (const std::exception&) {
    }
  }
  End(reason);
}

void ServerConnection::End(const std::string& reason) {
  std::call_once(Ended_, [&] {
    Finished_ = true;
    Grabbed_.Close();
    ToDelay_.Close();
    ToSend_.Close();
    Transport_->Shutdown();
    if (Log_) {
      Log_("video stream to " + Peer_ + " closed: " + reason);
    }
  });
}

ConnectionCounters ServerConnection::Counters() const {
  ConnectionCounters c;
  c.framesEncoded = Encoded_;
  c.encodeNs = EncodeNs_;
  c.framesUnchanged = Unchanged_;
  c.framesDropped = Grabbed_.Dropped();
  c.keyFrames = KeyFrames_;
  c.bytesSent = BytesSent_;
  return c;
}

std::string ServerConnection::EncoderName() const {
  std::lock_guard<std::mutex> lock(NameMutex_);
  return EncoderName_;
}

void ServerConnection::ReadLoop() {
  try {
    while (!Finished_) {
      Message message;
      std::string error;
      auto status = Transport_->Receive(message, error, std::chrono::milliseconds(250));
      if (status == MessageReader::Status::Error) {
        return End("protocol error from client: " + error);
      }
      if (status == MessageReader::Status::NeedMore) {
        continue;
      }
      switch (message.type) {
        case MessageType::InputEvent:
          if (Input_) {
            Input_(InputEventMessage::Decode(message.payload));
          }
          break;
        case MessageType::KeyFrameRequest:
          KeyFrameWanted_ = true;
          break;
        case MessageType::Stats:
          StatsMessage::Decode(message.payload);  // validated; figures stay with the client
          break;
        case MessageType::Bye:
          return End("client said bye: " + ByeMessage::Decode(message.payload).reason);
        default:
          return End(std::string("unexpected ") + MessageTypeName(message.type) + " from client");
      }
    }
  } catch (const ConnectionClosed& e) {
    End(std::string("client left (") + e.what() + ")");
  } catch (const std::exception& e) {
    End(std::string("protocol error from client: ") + e.what());
  }
}

void ServerConnection::EncodeLoop() {
  std::unique_ptr<VideoEncoder> encoder;
  std::unique_ptr<PixelConverter> toNv12;
  std::unique_ptr<Mp4Fragmenter> fragmenter;
  const bool mp4 = Setup_.hello.flags & kWantsFragmentedMp4;
  int viewWidth = 0, viewHeight = 0, tileX = 0, tileY = 0;
  std::uint64_t lastVersion = 0;
  bool first = true;
  try {
    while (auto popped = Grabbed_.Pop()) {
      const GrabbedTile& t = **popped;
      auto out = std::make_shared<Outgoing>();
      out->tile.frameNumber = t.frameNumber;
      out->tile.tileIndex = Setup_.config.tileIndex;
      out->tile.times.grabbed = t.grabbedNs;
      out->tile.times.converted = t.convertedNs;
      // Same pixels as the tile encoded last (frames dropped in between
      // included): say so instead of encoding them again.
      const bool unchanged = !first && t.contentVersion == lastVersion && !KeyFrameWanted_;
      lastVersion = t.contentVersion;
      first = false;
      if (unchanged) {
        out->tile.flags = kUnchanged;
        ++Unchanged_;
      } else {
        if (!encoder || encoder->Settings().width != t.width || encoder->Settings().height != t.height ||
            t.viewWidth != viewWidth || t.viewHeight != viewHeight || t.x != tileX || t.y != tileY) {
          viewWidth = t.viewWidth;
          viewHeight = t.viewHeight;
          tileX = t.x;
          tileY = t.y;
          EncoderSettings settings = Setup_.encoder;
          settings.width = t.width;
          settings.height = t.height;
          const bool resized = static_cast<bool>(encoder);
          encoder = std::make_unique<VideoEncoder>(settings, Warn_);
          {
            std::lock_guard<std::mutex> lock(NameMutex_);
            EncoderName_ = encoder->EncoderName();
          }
          toNv12.reset();
          fragmenter.reset();
          ConfigMessage config = Setup_.config;
          config.codec = settings.codec;
          config.encoderName = encoder->EncoderName();
          config.viewWidth = static_cast<std::uint32_t>(t.viewWidth);
          config.viewHeight = static_cast<std::uint32_t>(t.viewHeight);
          config.tileX = static_cast<std::uint32_t>(t.x);
          config.tileY = static_cast<std::uint32_t>(t.y);
          config.tileWidth = static_cast<std::uint32_t>(t.visibleWidth);
          config.tileHeight = static_cast<std::uint32_t>(t.visibleHeight);
          out->config = Frame(MessageType::Config, config.Encode());
          out->tile.flags |= resized ? kResized : 0;
          KeyFrameWanted_ = true;
        }
        const AVFrame* input = t.yuv.get();
        VideoFrame nv12;
        if (encoder->InputPixelFormat() != AV_PIX_FMT_YUV420P) {
          if (!toNv12) {
            toNv12 = std::make_unique<PixelConverter>(t.width, t.height, AV_PIX_FMT_YUV420P,
              encoder->InputPixelFormat(), Setup_.encoder.conversionThreads);
          }
          nv12 = toNv12->Convert(*t.yuv);
          input = nv12.get();
        }
        const std::int64_t encodeStart = NowNs();
        EncodedFrame encoded = encoder->Encode(*input, KeyFrameWanted_.exchange(false));
        EncodeNs_ += static_cast<std::uint64_t>(NowNs() - encodeStart);
        ++Encoded_;
        if (encoded.keyFrame) {
          ++KeyFrames_;
          out->tile.flags |= kKeyFrame;
        }
        if (mp4) {
          if (!fragmenter) {
            fragmenter = std::make_unique<Mp4Fragmenter>(encoder->Settings());
          }
          out->tile.data = fragmenter->Wrap(encoded);
        } else {
          out->tile.data = std::move(encoded.data);
        }
      }
      out->tile.times.encoded = NowNs();
      if (Statistics_) {
        Statistics_->Add("server.grab_to_converted", Ms(t.grabbedNs, t.convertedNs));
        if (!unchanged) {
          Statistics_->Add("server.encode", Ms(t.convertedNs, out->tile.times.encoded));
        }
      }
      if (!(Setup_.delay.Enabled() ? ToDelay_ : ToSend_).Push(std::move(out))) {
        return;
      }
    }
  } catch (const std::exception& e) {
    End(std::string("encoding failed: ") + e.what());
  }
}

void ServerConnection::DelayLoop() {
  NetworkDelay delay(Setup_.delay);
  while (auto item = ToDelay_.Pop()) {
    const std::int64_t due = delay.DueNs((*item)->tile.times.encoded);
    const std::int64_t wait = due - NowNs();
    if (wait > 0) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    if (!ToSend_.Push(std::move(*item))) {
      return;
    }
  }
}

void ServerConnection::SendLoop() {
  try {
    while (auto item = ToSend_.Pop()) {
      Outgoing& out = **item;
      if (!out.config.empty()) {
        Transport_->Send(out.config, Setup_.sendTimeout);
        BytesSent_ += out.config.size();
      }
      out.tile.times.sent = NowNs();
      const auto framed = Frame(MessageType::TileFrame, out.tile.Encode());
      Transport_->Send(framed, Setup_.sendTimeout);
      BytesSent_ += framed.size();
      if (Statistics_) {
        Statistics_->Add("server.queued_to_sent", Ms(out.tile.times.encoded, NowNs()));
      }
    }
  } catch (const std::exception& e) {
    End(std::string("sending failed: ") + e.what());
  }
}

}  // namespace raysuite::video
