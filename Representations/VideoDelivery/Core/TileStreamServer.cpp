#include "TileStreamServer.h"

#include "PixelConverter.h"
#include "StreamToken.h"
#include "WebGateway.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

extern "C" {
#include <libavutil/pixfmt.h>
}

namespace raysuite::video {

bool IsLoopbackAddress(const std::string& address) {
  return address == "localhost" || address == "::1" || address.rfind("127.", 0) == 0;
}

TileStreamServer::TileStreamServer(StreamServerOptions options)
  : Options_(std::move(options)), Refusals_(Options_.log) {
  if (!IsLoopbackAddress(Options_.address) && Options_.token.empty()) {
    throw std::invalid_argument("video stream server: listening on " + Options_.address +
      " (not loopback) needs a token (clients must present it)");
  }
  if (!Options_.token.empty() && !IsUsableToken(Options_.token)) {
    throw std::invalid_argument("video stream server: the token must be 1-256 printable characters without "
      "spaces, quotes, '&', '#' or '%' (it travels in a URL)");
  }
  if (Options_.maximumPendingHandshakes < 1 || Options_.maximumClients < 1) {
    throw std::invalid_argument("video stream server: at least one pending handshake and one client");
  }
  if (Options_.tileCount < 1 || Options_.tileIndex < 0 || Options_.tileIndex >= Options_.tileCount) {
    throw std::invalid_argument("video stream server: tile index out of range");
  }
  Listener_ = TcpSocket::Listen(Options_.address, Options_.port);
  Port_ = Listener_.LocalPort();
  Policy_ = std::make_unique<OriginPolicy>(Options_.address, Port_, Options_.allowedHosts);
  Acceptor_ = std::thread(&TileStreamServer::AcceptLoop, this);
}

TileStreamServer::~TileStreamServer() {
  Stopping_ = true;
  Listener_.Shutdown();
  if (Acceptor_.joinable()) {
    Acceptor_.join();
  }
  std::vector<PendingHandshake> handshakes;
  {
    std::lock_guard<std::mutex> lock(Mutex_);
    handshakes.swap(Handshakes_);
  }
  for (auto& h : handshakes) {
    h.thread.join();
  }
  std::lock_guard<std::mutex> lock(Mutex_);
  for (auto& c : Connections_) {
    c->Stop("server stopping");
  }
  Connections_.clear();
}

void TileStreamServer::Log(const std::string& text) const {
  if (Options_.log) {
    Options_.log(text);
  }
}

void TileStreamServer::SetTile(const TileRect& tile) {
  std::lock_guard<std::mutex> lock(GrabMutex_);
  Options_.tile = tile;
}

void TileStreamServer::AcceptLoop() {
  while (!Stopping_) {
    TcpSocket client = Listener_.Accept(std::chrono::milliseconds(200));
    if (!client.Valid()) {
      continue;
    }
    std::lock_guard<std::mutex> lock(Mutex_);
    // Threads of finished handshakes are joined here, so that a server up
    // for days does not collect them.
    for (auto it = Handshakes_.begin(); it != Handshakes_.end();) {
      if (*it->done) {
        it->thread.join();
        it = Handshakes_.erase(it);
      } else {
        ++it;
      }
    }
    if (Handshakes_.size() >= static_cast<std::size_t>(Options_.maximumPendingHandshakes)) {
      ++Totals_.connectionsRefused;
      Refusals_.Refuse(client.PeerAddress(),
        "too many pending handshakes (" + std::to_string(Options_.maximumPendingHandshakes) + ")");
      continue;  // closed here: no thread, no buffer
    }
    // A thread per handshake: a client that never says hello blocks no one
    // (and the handshake's deadline ends it).
    auto done = std::make_shared<std::atomic<bool>>(false);
    Handshakes_.push_back(PendingHandshake{std::thread([this, done, socket = std::move(client)]() mutable {
      Handshake(std::move(socket));
      *done = true;
    }), done});
  }
}

void TileStreamServer::Handshake(TcpSocket socket) {
  const std::string peer = socket.PeerAddress();
  auto refuse = [&](const std::string& reason) {
    Refusals_.Refuse(peer, reason);
    std::lock_guard<std::mutex> lock(Mutex_);
    ++Totals_.connectionsRefused;
  };
  try {
    const Deadline deadline = std::chrono::steady_clock::now() + Options_.handshakeTimeout;
    std::unique_ptr<StreamTransport> transport = OpenTransport(std::move(socket), deadline, refuse);
    if (!transport) {
      return;  // a page was served, or the request was refused (logged)
    }
    // Nothing but a Hello within its bound before the client is known.
    transport->Allow({MessageType::Hello});
    Message message;
    std::string error;
    auto status = transport->Receive(message, error, TimeLeft(deadline));
    if (status == MessageReader::Status::Error) {
      return refuse(error);
    }
    if (status == MessageReader::Status::NeedMore) {
      return refuse("no Hello within the handshake deadline");
    }
    HelloMessage hello = HelloMessage::Decode(message.payload);
    if (!Options_.token.empty() && hello.token != Options_.token) {
      transport->Send(Frame(MessageType::Bye, ByeMessage{"wrong token"}.Encode()), std::chrono::milliseconds(500));
      return refuse("wrong token");
    }
    if (!ReserveClient()) {
      transport->Send(Frame(MessageType::Bye, ByeMessage{"too many clients"}.Encode()), std::chrono::milliseconds(500));
      return refuse("too many clients (" + std::to_string(Options_.maximumClients) + ")");
    }
    Admit(std::move(transport), hello);
  } catch (const std::exception& e) {
    refuse(e.what());
  }
}

std::unique_ptr<StreamTransport> TileStreamServer::OpenTransport(TcpSocket socket, Deadline deadline,
  const std::function<void(const std::string&)>& refuse) {
  // A few frames in flight at most; more would only be latency.
  const auto frameBytes = Options_.encoder.bitRate / 8 / std::max(1, Options_.encoder.frameRate);
  socket.SetSendBuffer(static_cast<int>(std::max<std::int64_t>(256 << 10, 4 * frameBytes)));
  std::vector<std::uint8_t> start(4);
  socket.ReceiveAll(start.data(), start.size(), TimeLeft(deadline));
  if (std::memcmp(start.data(), "GET ", 4) != 0) {
    return std::make_unique<TcpTransport>(std::move(socket), Options_.frameLimit, start);
  }
  // A browser: the page itself, or a WebSocket upgrade.
  WebGatewaySettings web;
  web.webRoot = Options_.webRoot;
  web.frameLimit = Options_.frameLimit;
  web.policy = Policy_.get();
  web.deadline = deadline;
  web.log = Options_.log;
  web.refuse = refuse;
  return AcceptWebClient(std::move(socket), start, web);
}

bool TileStreamServer::ReserveClient() {
  std::lock_guard<std::mutex> lock(Mutex_);
  const auto active = std::count_if(Connections_.begin(), Connections_.end(), [](const auto& c) { return !c->Finished(); });
  if (active + Admitting_ >= Options_.maximumClients) {
    return false;
  }
  ++Admitting_;
  return true;
}

void TileStreamServer::Admit(std::unique_ptr<StreamTransport> transport, const HelloMessage& hello) {
  struct Release {
    TileStreamServer* server;
    ~Release() {
      std::lock_guard<std::mutex> lock(server->Mutex_);
      --server->Admitting_;
    }
  } release{this};
  // From now on only what a client sends: no TileFrame or Config.
  transport->Allow({MessageType::InputEvent, MessageType::KeyFrameRequest, MessageType::Stats, MessageType::Bye});
  // Accepted: the client may now wait for its first tile.
  transport->Send(Frame(MessageType::Stats, StatsMessage{{{"accepted", 1}}}.Encode()), Options_.handshakeTimeout);
  ConnectionSetup setup;
  setup.config.tileIndex = static_cast<std::uint16_t>(Options_.tileIndex);
  setup.config.tileCount = static_cast<std::uint16_t>(Options_.tileCount);
  setup.encoder = Options_.encoder;
  setup.hello = hello;
  setup.delay = Options_.delay;
  setup.queueFrames = Options_.queueFrames;
  setup.sendTimeout = Options_.sendTimeout;
  auto connection = std::make_unique<ServerConnection>(std::move(transport), setup,
    [this](const InputEventMessage& event) {
      std::lock_guard<std::mutex> lock(Mutex_);
      if (Events_.size() < 4096) {
        Events_.push_back(event);
      }
    },
    Options_.log, Options_.warn ? Options_.warn : Options_.log, &Statistics_);
  Log("video stream: " + connection->Peer() + " (" + hello.clientName + ") connected");
  std::lock_guard<std::mutex> lock(Mutex_);
  ++Totals_.connectionsAccepted;
  Connections_.push_back(std::move(connection));
  ClientsChanged_.notify_all();
}

void TileStreamServer::PushFrame(const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride,
  std::uint64_t frameNumber) {
  Push(rgba, viewWidth, viewHeight, rowStride, frameNumber, nullptr);
}

void TileStreamServer::PushTile(const std::uint8_t* tileRgba, int rowStride, const TileRect& tile, int viewWidth,
  int viewHeight, std::uint64_t frameNumber) {
  Push(tileRgba, viewWidth, viewHeight, rowStride, frameNumber, &tile);
}

void TileStreamServer::Push(const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride,
  std::uint64_t frameNumber, const TileRect* given) {
  {
    // Nobody watching: no copy, no comparison (a new client's pipeline
    // encodes whatever it gets first anyway).
    std::lock_guard<std::mutex> lock(Mutex_);
    ++Totals_.framesGrabbed;
    if (Connections_.empty()) {
      return;
    }
  }
  std::shared_ptr<GrabbedTile> tile;
  {
    std::lock_guard<std::mutex> lock(GrabMutex_);
    TileRect r = given ? *given : Options_.tile;
    if (r.width <= 0 || r.height <= 0) {
      r = TileRect{0, 0, viewWidth, viewHeight};
    }
    r.x = std::clamp(r.x, 0, viewWidth - 1);
    r.y = std::clamp(r.y, 0, viewHeight - 1);
    r.width = std::min(r.width, viewWidth - r.x);
    r.height = std::min(r.height, viewHeight - r.y);
    const int width = (r.width + 1) & ~1, height = (r.height + 1) & ~1;
    // A pooled tile no pipeline (and no encoder) holds any more: no fresh
    // pages per frame.
    for (auto& pooled : Pool_) {
      if (pooled.use_count() == 1 && (!pooled->yuv || av_frame_is_writable(pooled->yuv.get()))) {
        tile = pooled;
        break;
      }
    }
    if (!tile) {
      tile = std::make_shared<GrabbedTile>();
      if (Pool_.size() < 16) {
        Pool_.push_back(tile);
      }
    }
    tile->grabbedNs = NowNs();
    tile->frameNumber = frameNumber;
    tile->visibleWidth = r.width;
    tile->visibleHeight = r.height;
    tile->x = r.x;
    tile->y = r.y;
    tile->viewWidth = viewWidth;
    tile->viewHeight = viewHeight;
    tile->width = width;
    tile->height = height;
    if (!tile->yuv || tile->yuv->width != width || tile->yuv->height != height) {
      tile->yuv = AllocateVideoFrame(width, height, AV_PIX_FMT_YUV420P);
    }
    if (!Converter_ || Converter_->Width() != r.width || Converter_->Height() != r.height) {
      Converter_ = std::make_unique<PixelConverter>(r.width, r.height, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P,
        Options_.encoder.conversionThreads);
    }
    // The visible rectangle straight from the caller's picture into the
    // tile's planes; odd sizes then repeat the last luma column and row
    // (libyuv already wrote the chroma samples that cover them).
    // A given tile's pixels start at its own corner; a whole view's at the tile's.
    const std::size_t offset = given ? 0 : static_cast<std::size_t>(r.y) * rowStride + static_cast<std::size_t>(r.x) * 4;
    VideoFrame source = WrapRgba(const_cast<std::uint8_t*>(rgba) + offset, r.width, r.height, rowStride);
    VideoFrame visible(av_frame_alloc());
    if (!visible) {
      throw std::bad_alloc();
    }
    visible->width = r.width;
    visible->height = r.height;
    visible->format = AV_PIX_FMT_YUV420P;
    for (int plane = 0; plane < 3; ++plane) {
      visible->data[plane] = tile->yuv->data[plane];
      visible->linesize[plane] = tile->yuv->linesize[plane];
    }
    Converter_->Convert(*source, *visible);
    std::uint8_t* luma = tile->yuv->data[0];
    const int stride = tile->yuv->linesize[0];
    if (width != r.width) {
      for (int j = 0; j < r.height; ++j) {
        luma[j * stride + r.width] = luma[j * stride + r.width - 1];
      }
    }
    if (height != r.height) {
      std::memcpy(luma + static_cast<std::ptrdiff_t>(r.height) * stride,
        luma + static_cast<std::ptrdiff_t>(r.height - 1) * stride, static_cast<std::size_t>(width));
    }
    tile->convertedNs = NowNs();
    const bool same = Previous_ && SamePicture(*Previous_->yuv, *tile->yuv);
    tile->contentVersion = same ? ContentVersion_ : ++ContentVersion_;
    Previous_ = tile;
  }
  std::lock_guard<std::mutex> lock(Mutex_);
  Statistics_.Add("server.grab", static_cast<double>(NowNs() - tile->grabbedNs) * 1e-6);
  for (auto it = Connections_.begin(); it != Connections_.end();) {
    if ((*it)->Finished()) {
      Closed_ += (*it)->Counters();
      it = Connections_.erase(it);
      ClientsChanged_.notify_all();
    } else {
      (*it)->Offer(tile);
      ++it;
    }
  }
}

std::vector<InputEventMessage> TileStreamServer::TakeInputEvents() {
  std::lock_guard<std::mutex> lock(Mutex_);
  std::vector<InputEventMessage> events;
  events.swap(Events_);
  return events;
}

bool TileStreamServer::WaitForClients(int count, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(Mutex_);
  return ClientsChanged_.wait_for(lock, timeout, [&] {
    return std::count_if(Connections_.begin(), Connections_.end(), [](const auto& c) { return !c->Finished(); }) >=
      count;
  });
}

ServerCounters TileStreamServer::Counters() const {
  std::lock_guard<std::mutex> lock(Mutex_);
  ServerCounters s = Totals_;  // its connection counters stay 0: they are Closed_'s and the connections'
  s += Closed_;
  for (const auto& c : Connections_) {
    s += c->Counters();
    s.clients += c->Finished() ? 0 : 1;
  }
  return s;
}

std::string TileStreamServer::EncoderName() const {
  std::lock_guard<std::mutex> lock(Mutex_);
  for (auto it = Connections_.rbegin(); it != Connections_.rend(); ++it) {
    std::string name = (*it)->EncoderName();
    if (!name.empty()) {
      return name;
    }
  }
  return {};
}

}  // namespace raysuite::video
