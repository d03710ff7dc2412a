#include "TileStreamClient.h"

#include "GrabbedTile.h"
#include "VideoDecoder.h"

#include <cstring>
#include <stdexcept>

namespace raysuite::video
{

struct TileStreamClient::Received
{
  std::optional<ConfigMessage> Config; // a new stream configuration, or
  TileFrameMessage Tile;               // a tile
  std::int64_t ReceivedNs = 0;
  std::size_t Bytes = 0;
};

namespace
{
double Ms(std::int64_t fromNs, std::int64_t toNs)
{
  return static_cast<double>(toNs - fromNs) * 1e-6;
}

// Decoded pictures cover their tile, padded by the encoder by a few pixels
// at most; a small picture for a huge tile is a server lying about sizes.
bool PictureFitsTile(int width, int height, const ConfigMessage& config)
{
  const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
  return w >= config.TileWidth && h >= config.TileHeight && w <= config.TileWidth + 16 &&
    h <= config.TileHeight + 16;
}
} // namespace

TileStreamClient::TileStreamClient(StreamClientOptions options)
  : Options(std::move(options))
  , ToDecode(Options.QueueFrames)
  , ToDisplay(Options.QueueFrames)
{
  Transport = std::make_unique<TcpTransport>(
    TcpSocket::Connect(Options.Host, Options.Port, Options.ConnectTimeout), Options.FrameLimit);
  // What a server sends, nothing else, each type within its bound.
  Transport->Allow(
    { MessageType::Config, MessageType::TileFrame, MessageType::Stats, MessageType::Bye });
  HelloMessage hello;
  hello.Token = Options.Token;
  hello.ClientName = Options.ClientName;
  SendMessage(MessageType::Hello, hello.Encode());
  // The server answers with a Stats "accepted", or with Bye and its reason.
  Message message;
  std::string error;
  auto status = Transport->Receive(message, error, Options.ConnectTimeout);
  const std::string where = "video stream " + Options.Host + ":" + std::to_string(Options.Port);
  if (status == MessageReader::Status::Error)
  {
    throw std::runtime_error(where + ": " + error);
  }
  if (status == MessageReader::Status::NeedMore)
  {
    throw std::runtime_error(where + ": no answer to hello");
  }
  if (message.Type == MessageType::Bye)
  {
    throw std::runtime_error(where + " refused: " + ByeMessage::Decode(message.Payload).Reason);
  }
  if (message.Type != MessageType::Stats)
  {
    throw std::runtime_error(
      where + ": unexpected " + MessageTypeName(message.Type) + " after hello");
  }
  Receiver = std::thread(&TileStreamClient::ReceiveLoop, this);
  Decoder = std::thread(&TileStreamClient::DecodeLoop, this);
}

TileStreamClient::~TileStreamClient()
{
  if (!Ended)
  {
    try
    {
      SendMessage(MessageType::Bye, ByeMessage{ "client closing" }.Encode());
    }
    catch (const std::exception&)
    {
    }
  }
  End("client closed");
  Receiver.join();
  Decoder.join();
}

void TileStreamClient::End(const std::string& reason)
{
  if (Ended.exchange(true))
  {
    return;
  }
  {
    std::lock_guard<std::mutex> lock(Mutex);
    CloseReason = reason;
  }
  Transport->Shutdown();
  ToDecode.Close();
  ToDisplay.Close();
  if (Options.Log)
  {
    Options.Log(
      "video stream " + Options.Host + ":" + std::to_string(Options.Port) + " ended: " + reason);
  }
}

ConfigMessage TileStreamClient::GetConfig() const
{
  std::lock_guard<std::mutex> lock(Mutex);
  return Config;
}

std::string TileStreamClient::GetCloseReason() const
{
  std::lock_guard<std::mutex> lock(Mutex);
  return CloseReason;
}

void TileStreamClient::SetBitstreamSink(std::function<void(const TileFrameMessage&)> sink)
{
  std::lock_guard<std::mutex> lock(Mutex);
  Sink = std::move(sink);
}

void TileStreamClient::SendMessage(MessageType type, const std::vector<std::uint8_t>& payload)
{
  std::lock_guard<std::mutex> lock(SendMutex);
  Transport->Send(Frame(type, payload), std::chrono::milliseconds(2000));
}

void TileStreamClient::SendInput(const InputEventMessage& event)
{
  SendMessage(MessageType::InputEvent, event.Encode());
}
void TileStreamClient::RequestKeyFrame()
{
  SendMessage(MessageType::KeyFrameRequest, {});
}
void TileStreamClient::SendStats(const StatsMessage& stats)
{
  SendMessage(MessageType::Stats, stats.Encode());
}

ClientCounters TileStreamClient::Counters() const
{
  ClientCounters c;
  c.TilesReceived = TilesReceived;
  c.TilesDecoded = TilesDecoded;
  c.TilesUnchanged = TilesUnchanged;
  c.TilesDropped = ToDisplay.GetDropped();
  c.BytesReceived = BytesReceived;
  c.DecodeErrors = DecodeErrors;
  return c;
}

std::optional<DecodedTile> TileStreamClient::Next(std::chrono::milliseconds timeout)
{
  return ToDisplay.PopFor(timeout);
}

std::string TileStreamClient::CheckConfig(const ConfigMessage& config) const
{
  const std::uint64_t pixels = static_cast<std::uint64_t>(config.ViewWidth) * config.ViewHeight;
  if (pixels > Options.MaximumViewPixels)
  {
    return "a view of " + std::to_string(config.ViewWidth) + "x" +
      std::to_string(config.ViewHeight) + " exceeds this client's bound of " +
      std::to_string(Options.MaximumViewPixels) + " pixels";
  }
  return {};
}

void TileStreamClient::ReceiveLoop()
{
  try
  {
    while (!Ended)
    {
      Message message;
      std::string error;
      auto status = Transport->Receive(message, error, std::chrono::milliseconds(250));
      if (status == MessageReader::Status::Error)
      {
        return End("protocol error from server: " + error);
      }
      if (status == MessageReader::Status::NeedMore)
      {
        continue;
      }
      auto item = std::make_shared<Received>();
      item->ReceivedNs = NowNs();
      item->Bytes = message.Payload.size() + HeaderBytes;
      BytesReceived += item->Bytes;
      if (message.Type == MessageType::Config)
      {
        item->Config = ConfigMessage::Decode(message.Payload);
        const std::string bad = CheckConfig(*item->Config);
        if (!bad.empty())
        {
          return End("refused the server's configuration: " + bad);
        }
      }
      else if (message.Type == MessageType::TileFrame)
      {
        item->Tile = TileFrameMessage::Decode(std::move(message.Payload));
        ++TilesReceived;
        std::function<void(const TileFrameMessage&)> sink;
        {
          std::lock_guard<std::mutex> lock(Mutex);
          sink = Sink;
        }
        if (sink)
        {
          sink(item->Tile);
        }
      }
      else if (message.Type == MessageType::Bye)
      {
        return End("server said bye: " + ByeMessage::Decode(message.Payload).Reason);
      }
      else if (message.Type == MessageType::Stats)
      {
        StatsMessage::Decode(message.Payload);
        continue;
      }
      else
      {
        return End(std::string("unexpected ") + MessageTypeName(message.Type) + " from server");
      }
      if (!ToDecode.Push(std::move(item)))
      {
        return;
      }
    }
  }
  catch (const ConnectionClosed& e)
  {
    End(std::string("server left (") + e.what() + ")");
  }
  catch (const std::exception& e)
  {
    End(std::string("protocol error from server: ") + e.what());
  }
}

void TileStreamClient::DecodeLoop()
{
  std::unique_ptr<VideoDecoder> decoder;
  ConfigMessage config;
  std::shared_ptr<const std::vector<std::uint8_t>> last;
  std::vector<std::uint8_t> padded;
  std::vector<std::shared_ptr<std::vector<std::uint8_t>>> pool;
  bool waitingForKey = true;
  try
  {
    while (auto popped = ToDecode.Pop())
    {
      Received& item = **popped;
      if (item.Config)
      {
        if (!decoder || item.Config->Codec != config.Codec)
        {
          decoder = std::make_unique<VideoDecoder>(
            item.Config->Codec, Options.Decoder, Options.Log, Options.DecoderThreads);
        }
        // The tile with the decoder's own padding (aligned to 16-64 pixels),
        // no more: a bitstream announcing a larger picture fails unallocated.
        decoder->LimitPixels(static_cast<std::int64_t>(item.Config->TileWidth + 128) *
          (item.Config->TileHeight + 128));
        config = *item.Config;
        {
          std::lock_guard<std::mutex> lock(Mutex);
          Config = config;
        }
        last.reset();
        waitingForKey = true;
        continue;
      }
      DecodedTile out;
      out.FrameNumber = item.Tile.FrameNumber;
      out.Config = config;
      out.Server = item.Tile.Times;
      out.ReceivedNs = item.ReceivedNs;
      out.Bytes = item.Bytes;
      out.KeyFrame = item.Tile.Flags & KeyFrame;
      if (item.Tile.Flags & Unchanged)
      {
        if (!last)
        {
          continue; // nothing to repeat yet
        }
        ++TilesUnchanged;
        out.Unchanged = true;
        out.Rgba = last;
        out.DecodedNs = out.DisplayableNs = NowNs();
      }
      else
      {
        if (waitingForKey && !out.KeyFrame)
        {
          continue; // joined mid-stream or after an error: wait for the IDR
        }
        VideoFrame picture;
        try
        {
          picture = decoder->Decode(item.Tile.Data.data(), item.Tile.Data.size());
        }
        catch (const std::runtime_error& e)
        {
          ++DecodeErrors;
          waitingForKey = true;
          RequestKeyFrame();
          continue;
        }
        waitingForKey = false;
        if (!picture)
        {
          continue;
        }
        out.DecodedNs = NowNs();
        const int w = picture->width, h = picture->height;
        if (!PictureFitsTile(w, h, config))
        {
          return End("the server's " + std::to_string(w) + "x" + std::to_string(h) +
            " picture does not match its " + std::to_string(config.TileWidth) + "x" +
            std::to_string(config.TileHeight) + " tile");
        }
        // A buffer no one holds any more (the display queue and the
        // application release theirs): no new pages for each 1080p frame.
        std::shared_ptr<std::vector<std::uint8_t>> rgba;
        for (auto& buffer : pool)
        {
          if (buffer.use_count() == 1)
          {
            rgba = buffer;
            break;
          }
        }
        if (!rgba)
        {
          rgba = std::make_shared<std::vector<std::uint8_t>>();
          if (pool.size() < 8)
          {
            pool.push_back(rgba);
          }
        }
        rgba->resize(static_cast<std::size_t>(config.TileWidth) * config.TileHeight * 4);
        if (static_cast<std::uint32_t>(w) == config.TileWidth &&
          static_cast<std::uint32_t>(h) == config.TileHeight)
        {
          decoder->ToRgba(*picture, rgba->data(), w * 4);
        }
        else
        {
          // Odd tile sizes travel padded to even: crop.
          padded.resize(static_cast<std::size_t>(w) * h * 4);
          decoder->ToRgba(*picture, padded.data(), w * 4);
          const std::size_t row =
            static_cast<std::size_t>(std::min<std::uint32_t>(config.TileWidth, w)) * 4;
          for (std::uint32_t j = 0; j < config.TileHeight && static_cast<int>(j) < h; ++j)
          {
            std::memcpy(rgba->data() + j * config.TileWidth * 4,
              padded.data() + static_cast<std::size_t>(j) * w * 4, row);
          }
        }
        out.Rgba = last = std::move(rgba);
        out.DisplayableNs = NowNs();
        ++TilesDecoded;
        Statistics.Add("client.decode", Ms(item.ReceivedNs, out.DecodedNs));
        Statistics.Add("client.to_rgba", Ms(out.DecodedNs, out.DisplayableNs));
        Statistics.Add("server.convert", Ms(out.Server.Grabbed, out.Server.Converted));
        Statistics.Add("server.encode", Ms(out.Server.Converted, out.Server.Encoded));
        Statistics.Add("server.queue_send", Ms(out.Server.Encoded, out.Server.Sent));
        Statistics.Add("network", Ms(out.Server.Sent, item.ReceivedNs));
        Statistics.Add("grab_to_displayable", Ms(out.Server.Grabbed, out.DisplayableNs));
      }
      ToDisplay.Offer(std::move(out));
    }
  }
  catch (const std::exception& e)
  {
    End(std::string("decoding failed: ") + e.what());
  }
}

} // namespace raysuite::video
