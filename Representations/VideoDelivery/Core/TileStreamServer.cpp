#include "TileStreamServer.h"

#include "PixelConverter.h"
#include "StreamToken.h"
#include "WebGateway.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

extern "C"
{
#include <libavutil/pixfmt.h>
}

namespace raysuite::video
{

bool IsLoopbackAddress(const std::string& address)
{
  return address == "localhost" || address == "::1" || address.rfind("127.", 0) == 0;
}

TileStreamServer::TileStreamServer(StreamServerOptions options)
  : Options(std::move(options))
  , Refusals(Options.Log)
{
  if (!IsLoopbackAddress(Options.Address) && Options.Token.empty())
  {
    throw std::invalid_argument("video stream server: listening on " + Options.Address +
      " (not loopback) needs a token (clients must present it)");
  }
  if (!Options.Token.empty() && !IsUsableToken(Options.Token))
  {
    throw std::invalid_argument(
      "video stream server: the token must be 1-256 printable characters without "
      "spaces, quotes, '&', '#' or '%' (it travels in a URL)");
  }
  if (Options.MaximumPendingHandshakes < 1 || Options.MaximumClients < 1)
  {
    throw std::invalid_argument(
      "video stream server: at least one pending handshake and one client");
  }
  if (Options.TileCount < 1 || Options.TileIndex < 0 || Options.TileIndex >= Options.TileCount)
  {
    throw std::invalid_argument("video stream server: tile index out of range");
  }
  Listener = TcpSocket::Listen(Options.Address, Options.Port);
  Port = Listener.LocalPort();
  Policy = std::make_unique<OriginPolicy>(Options.Address, Port, Options.AllowedHosts);
  Acceptor = std::thread(&TileStreamServer::AcceptLoop, this);
}

TileStreamServer::~TileStreamServer()
{
  Stopping = true;
  Listener.Shutdown();
  if (Acceptor.joinable())
  {
    Acceptor.join();
  }
  std::vector<PendingHandshake> handshakes;
  {
    std::lock_guard<std::mutex> lock(Mutex);
    handshakes.swap(Handshakes);
  }
  for (auto& h : handshakes)
  {
    h.Thread.join();
  }
  std::lock_guard<std::mutex> lock(Mutex);
  for (auto& c : Connections)
  {
    c->Stop("server stopping");
  }
  Connections.clear();
}

void TileStreamServer::Log(const std::string& text) const
{
  if (Options.Log)
  {
    Options.Log(text);
  }
}

void TileStreamServer::SetTile(const TileRect& tile)
{
  std::lock_guard<std::mutex> lock(GrabMutex);
  Options.Tile = tile;
}

void TileStreamServer::AcceptLoop()
{
  while (!Stopping)
  {
    TcpSocket client = Listener.Accept(std::chrono::milliseconds(200));
    if (!client.Valid())
    {
      continue;
    }
    std::lock_guard<std::mutex> lock(Mutex);
    // Threads of finished handshakes are joined here, so that a server up
    // for days does not collect them.
    for (auto it = Handshakes.begin(); it != Handshakes.end();)
    {
      if (*it->Done)
      {
        it->Thread.join();
        it = Handshakes.erase(it);
      }
      else
      {
        ++it;
      }
    }
    if (Handshakes.size() >= static_cast<std::size_t>(Options.MaximumPendingHandshakes))
    {
      ++Totals.ConnectionsRefused;
      Refusals.Refuse(client.PeerAddress(),
        "too many pending handshakes (" + std::to_string(Options.MaximumPendingHandshakes) + ")");
      continue; // closed here: no thread, no buffer
    }
    // A thread per handshake: a client that never says hello blocks no one
    // (and the handshake's deadline ends it).
    auto done = std::make_shared<std::atomic<bool>>(false);
    Handshakes.push_back(PendingHandshake{ std::thread(
                                             [this, done, socket = std::move(client)]() mutable
                                             {
                                               Handshake(std::move(socket));
                                               *done = true;
                                             }),
      done });
  }
}

void TileStreamServer::Handshake(TcpSocket socket)
{
  const std::string peer = socket.PeerAddress();
  auto refuse = [&](const std::string& reason)
  {
    Refusals.Refuse(peer, reason);
    std::lock_guard<std::mutex> lock(Mutex);
    ++Totals.ConnectionsRefused;
  };
  try
  {
    const Deadline deadline = std::chrono::steady_clock::now() + Options.HandshakeTimeout;
    std::unique_ptr<StreamTransport> transport = OpenTransport(std::move(socket), deadline, refuse);
    if (!transport)
    {
      return; // a page was served, or the request was refused (logged)
    }
    // Nothing but a Hello within its bound before the client is known.
    transport->Allow({ MessageType::Hello });
    Message message;
    std::string error;
    auto status = transport->Receive(message, error, TimeLeft(deadline));
    if (status == MessageReader::Status::Error)
    {
      return refuse(error);
    }
    if (status == MessageReader::Status::NeedMore)
    {
      return refuse("no Hello within the handshake deadline");
    }
    HelloMessage hello = HelloMessage::Decode(message.Payload);
    if (!Options.Token.empty() && hello.Token != Options.Token)
    {
      transport->Send(Frame(MessageType::Bye, ByeMessage{ "wrong token" }.Encode()),
        std::chrono::milliseconds(500));
      return refuse("wrong token");
    }
    if (!ReserveClient())
    {
      transport->Send(Frame(MessageType::Bye, ByeMessage{ "too many clients" }.Encode()),
        std::chrono::milliseconds(500));
      return refuse("too many clients (" + std::to_string(Options.MaximumClients) + ")");
    }
    Admit(std::move(transport), hello);
  }
  catch (const std::exception& e)
  {
    refuse(e.what());
  }
}

std::unique_ptr<StreamTransport> TileStreamServer::OpenTransport(
  TcpSocket socket, Deadline deadline, const std::function<void(const std::string&)>& refuse)
{
  // A few frames in flight at most; more would only be latency.
  const auto frameBytes = Options.Encoder.BitRate / 8 / std::max(1, Options.Encoder.FrameRate);
  socket.SetSendBuffer(static_cast<int>(std::max<std::int64_t>(256 << 10, 4 * frameBytes)));
  std::vector<std::uint8_t> start(4);
  socket.ReceiveAll(start.data(), start.size(), TimeLeft(deadline));
  if (std::memcmp(start.data(), "GET ", 4) != 0)
  {
    return std::make_unique<TcpTransport>(std::move(socket), Options.FrameLimit, start);
  }
  // A browser: the page itself, or a WebSocket upgrade.
  WebGatewaySettings web;
  web.WebRoot = Options.WebRoot;
  web.FrameLimit = Options.FrameLimit;
  web.Policy = Policy.get();
  web.Deadline = deadline;
  web.Log = Options.Log;
  web.Refuse = refuse;
  return AcceptWebClient(std::move(socket), start, web);
}

bool TileStreamServer::ReserveClient()
{
  std::lock_guard<std::mutex> lock(Mutex);
  const auto active = std::count_if(
    Connections.begin(), Connections.end(), [](const auto& c) { return !c->GetFinished(); });
  if (active + Admitting >= Options.MaximumClients)
  {
    return false;
  }
  ++Admitting;
  return true;
}

void TileStreamServer::Admit(std::unique_ptr<StreamTransport> transport, const HelloMessage& hello)
{
  struct Release
  {
    TileStreamServer* Server;
    ~Release()
    {
      std::lock_guard<std::mutex> lock(Server->Mutex);
      --Server->Admitting;
    }
  } release{ this };
  // From now on only what a client sends: no TileFrame or Config.
  transport->Allow({ MessageType::InputEvent, MessageType::KeyFrameRequest, MessageType::Stats,
    MessageType::Bye });
  // Accepted: the client may now wait for its first tile.
  transport->Send(Frame(MessageType::Stats, StatsMessage{ { { "accepted", 1 } } }.Encode()),
    Options.HandshakeTimeout);
  ConnectionSetup setup;
  setup.Config.TileIndex = static_cast<std::uint16_t>(Options.TileIndex);
  setup.Config.TileCount = static_cast<std::uint16_t>(Options.TileCount);
  setup.Encoder = Options.Encoder;
  setup.Hello = hello;
  setup.Delay = Options.Delay;
  setup.QueueFrames = Options.QueueFrames;
  setup.SendTimeout = Options.SendTimeout;
  auto connection = std::make_unique<ServerConnection>(
    std::move(transport), setup,
    [this](const InputEventMessage& event)
    {
      std::lock_guard<std::mutex> lock(Mutex);
      if (Events.size() < 4096)
      {
        Events.push_back(event);
      }
    },
    Options.Log, Options.Warn ? Options.Warn : Options.Log, &Statistics);
  Log("video stream: " + connection->GetPeer() + " (" + hello.ClientName + ") connected");
  std::lock_guard<std::mutex> lock(Mutex);
  ++Totals.ConnectionsAccepted;
  Connections.push_back(std::move(connection));
  ClientsChanged.notify_all();
}

void TileStreamServer::PushFrame(
  const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride, std::uint64_t frameNumber)
{
  Push(rgba, viewWidth, viewHeight, rowStride, frameNumber, nullptr);
}

void TileStreamServer::PushTile(const std::uint8_t* tileRgba, int rowStride, const TileRect& tile,
  int viewWidth, int viewHeight, std::uint64_t frameNumber)
{
  Push(tileRgba, viewWidth, viewHeight, rowStride, frameNumber, &tile);
}

void TileStreamServer::Push(const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride,
  std::uint64_t frameNumber, const TileRect* given)
{
  {
    // Nobody watching: no copy, no comparison (a new client's pipeline
    // encodes whatever it gets first anyway).
    std::lock_guard<std::mutex> lock(Mutex);
    ++Totals.FramesGrabbed;
    if (Connections.empty())
    {
      return;
    }
  }
  std::shared_ptr<GrabbedTile> tile;
  {
    std::lock_guard<std::mutex> lock(GrabMutex);
    TileRect r = given ? *given : Options.Tile;
    if (r.Width <= 0 || r.Height <= 0)
    {
      r = TileRect{ 0, 0, viewWidth, viewHeight };
    }
    r.X = std::clamp(r.X, 0, viewWidth - 1);
    r.Y = std::clamp(r.Y, 0, viewHeight - 1);
    r.Width = std::min(r.Width, viewWidth - r.X);
    r.Height = std::min(r.Height, viewHeight - r.Y);
    const int width = (r.Width + 1) & ~1, height = (r.Height + 1) & ~1;
    // A pooled tile no pipeline (and no encoder) holds any more: no fresh
    // pages per frame.
    for (auto& pooled : Pool)
    {
      if (pooled.use_count() == 1 && (!pooled->Yuv || av_frame_is_writable(pooled->Yuv.get())))
      {
        tile = pooled;
        break;
      }
    }
    if (!tile)
    {
      tile = std::make_shared<GrabbedTile>();
      if (Pool.size() < 16)
      {
        Pool.push_back(tile);
      }
    }
    tile->GrabbedNs = NowNs();
    tile->FrameNumber = frameNumber;
    tile->VisibleWidth = r.Width;
    tile->VisibleHeight = r.Height;
    tile->X = r.X;
    tile->Y = r.Y;
    tile->ViewWidth = viewWidth;
    tile->ViewHeight = viewHeight;
    tile->Width = width;
    tile->Height = height;
    if (!tile->Yuv || tile->Yuv->width != width || tile->Yuv->height != height)
    {
      tile->Yuv = AllocateVideoFrame(width, height, AV_PIX_FMT_YUV420P);
    }
    if (!Converter || Converter->GetWidth() != r.Width || Converter->GetHeight() != r.Height)
    {
      Converter = std::make_unique<PixelConverter>(
        r.Width, r.Height, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P, Options.Encoder.ConversionThreads);
    }
    // The visible rectangle straight from the caller's picture into the
    // tile's planes; odd sizes then repeat the last luma column and row
    // (libyuv already wrote the chroma samples that cover them).
    // A given tile's pixels start at its own corner; a whole view's at the tile's.
    const std::size_t offset =
      given ? 0 : static_cast<std::size_t>(r.Y) * rowStride + static_cast<std::size_t>(r.X) * 4;
    VideoFrame source =
      WrapRgba(const_cast<std::uint8_t*>(rgba) + offset, r.Width, r.Height, rowStride);
    VideoFrame visible(av_frame_alloc());
    if (!visible)
    {
      throw std::bad_alloc();
    }
    visible->width = r.Width;
    visible->height = r.Height;
    visible->format = AV_PIX_FMT_YUV420P;
    for (int plane = 0; plane < 3; ++plane)
    {
      visible->data[plane] = tile->Yuv->data[plane];
      visible->linesize[plane] = tile->Yuv->linesize[plane];
    }
    Converter->Convert(*source, *visible);
    std::uint8_t* luma = tile->Yuv->data[0];
    const int stride = tile->Yuv->linesize[0];
    if (width != r.Width)
    {
      for (int j = 0; j < r.Height; ++j)
      {
        luma[j * stride + r.Width] = luma[j * stride + r.Width - 1];
      }
    }
    if (height != r.Height)
    {
      std::memcpy(luma + static_cast<std::ptrdiff_t>(r.Height) * stride,
        luma + static_cast<std::ptrdiff_t>(r.Height - 1) * stride, static_cast<std::size_t>(width));
    }
    tile->ConvertedNs = NowNs();
    const bool same = Previous && SamePicture(*Previous->Yuv, *tile->Yuv);
    tile->ContentVersion = same ? ContentVersion : ++ContentVersion;
    Previous = tile;
  }
  std::lock_guard<std::mutex> lock(Mutex);
  Statistics.Add("server.grab", static_cast<double>(NowNs() - tile->GrabbedNs) * 1e-6);
  for (auto it = Connections.begin(); it != Connections.end();)
  {
    if ((*it)->GetFinished())
    {
      Closed += (*it)->Counters();
      it = Connections.erase(it);
      ClientsChanged.notify_all();
    }
    else
    {
      (*it)->Offer(tile);
      ++it;
    }
  }
}

std::vector<InputEventMessage> TileStreamServer::TakeInputEvents()
{
  std::lock_guard<std::mutex> lock(Mutex);
  std::vector<InputEventMessage> events;
  events.swap(Events);
  return events;
}

bool TileStreamServer::WaitForClients(int count, std::chrono::milliseconds timeout)
{
  std::unique_lock<std::mutex> lock(Mutex);
  return ClientsChanged.wait_for(lock, timeout,
    [&]
    {
      return std::count_if(Connections.begin(), Connections.end(),
               [](const auto& c) { return !c->GetFinished(); }) >= count;
    });
}

ServerCounters TileStreamServer::Counters() const
{
  std::lock_guard<std::mutex> lock(Mutex);
  ServerCounters s =
    Totals; // its connection counters stay 0: they are Closed's and the connections'
  s += Closed;
  for (const auto& c : Connections)
  {
    s += c->Counters();
    s.Clients += c->GetFinished() ? 0 : 1;
  }
  return s;
}

std::string TileStreamServer::EncoderName() const
{
  std::lock_guard<std::mutex> lock(Mutex);
  for (auto it = Connections.rbegin(); it != Connections.rend(); ++it)
  {
    std::string name = (*it)->GetEncoderName();
    if (!name.empty())
    {
      return name;
    }
  }
  return {};
}

} // namespace raysuite::video
