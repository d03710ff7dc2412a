#include "ServerConnection.h"

#include "Mp4Fragmenter.h"
#include "PixelConverter.h"
#include "VideoEncoder.h"

extern "C"
{
#include <libavutil/pixfmt.h>
}

namespace raysuite::video
{

struct ServerConnection::Outgoing
{
  std::vector<std::uint8_t> Config; // a framed Config to send first, if any
  TileFrameMessage Tile;
};

namespace
{
double Ms(std::int64_t fromNs, std::int64_t toNs)
{
  return static_cast<double>(toNs - fromNs) * 1e-6;
}
} // namespace

ServerConnection::ServerConnection(std::unique_ptr<StreamTransport> transport,
  ConnectionSetup setup, InputHandler input, LogFunction log, LogFunction warn,
  StageStatistics* statistics)
  : Transport(std::move(transport))
  , Setup(std::move(setup))
  , Input(std::move(input))
  , Log(std::move(log))
  , Warn(std::move(warn))
  , Statistics(statistics)
  , Peer(Transport->PeerName())
  , Grabbed(Setup.QueueFrames)
  , ToDelay(Setup.QueueFrames)
  , ToSend(Setup.Delay.Enabled() ? 1024 : Setup.QueueFrames)
{
  Reader = std::thread(&ServerConnection::ReadLoop, this);
  Encoder = std::thread(&ServerConnection::EncodeLoop, this);
  if (Setup.Delay.Enabled())
  {
    Delayer = std::thread(&ServerConnection::DelayLoop, this);
  }
  Sender = std::thread(&ServerConnection::SendLoop, this);
}

ServerConnection::~ServerConnection()
{
  Stop();
  for (std::thread* t : { &Reader, &Encoder, &Delayer, &Sender })
  {
    if (t->joinable())
    {
      t->join();
    }
  }
}

void ServerConnection::Offer(const std::shared_ptr<const GrabbedTile>& tile)
{
  if (!Finished)
  {
    Grabbed.Offer(tile);
  }
}

void ServerConnection::Stop(const std::string& reason)
{
  if (!Finished)
  {
    // Best effort: the client learns why (it may be gone already).
    try
    {
      Transport->Send(
        Frame(MessageType::Bye, ByeMessage{ reason }.Encode()), std::chrono::milliseconds(200));
    }
    catch (const std::exception&)
    {
    }
  }
  End(reason);
}

void ServerConnection::End(const std::string& reason)
{
  std::call_once(Ended,
    [&]
    {
      Finished = true;
      Grabbed.Close();
      ToDelay.Close();
      ToSend.Close();
      Transport->Shutdown();
      if (Log)
      {
        Log("video stream to " + Peer + " closed: " + reason);
      }
    });
}

ConnectionCounters ServerConnection::Counters() const
{
  ConnectionCounters c;
  c.FramesEncoded = FramesEncoded;
  c.EncodeNs = EncodeNs;
  c.FramesUnchanged = FramesUnchanged;
  c.FramesDropped = Grabbed.GetDropped();
  c.KeyFrames = KeyFrames;
  c.BytesSent = BytesSent;
  return c;
}

std::string ServerConnection::GetEncoderName() const
{
  std::lock_guard<std::mutex> lock(NameMutex);
  return EncoderName;
}

void ServerConnection::ReadLoop()
{
  try
  {
    while (!Finished)
    {
      Message message;
      std::string error;
      auto status = Transport->Receive(message, error, std::chrono::milliseconds(250));
      if (status == MessageReader::Status::Error)
      {
        return End("protocol error from client: " + error);
      }
      if (status == MessageReader::Status::NeedMore)
      {
        continue;
      }
      switch (message.Type)
      {
        case MessageType::InputEvent:
          if (Input)
          {
            Input(InputEventMessage::Decode(message.Payload));
          }
          break;
        case MessageType::KeyFrameRequest:
          KeyFrameWanted = true;
          break;
        case MessageType::Stats:
          StatsMessage::Decode(message.Payload); // validated; figures stay with the client
          break;
        case MessageType::Bye:
          return End("client said bye: " + ByeMessage::Decode(message.Payload).Reason);
        default:
          return End(std::string("unexpected ") + MessageTypeName(message.Type) + " from client");
      }
    }
  }
  catch (const ConnectionClosed& e)
  {
    End(std::string("client left (") + e.what() + ")");
  }
  catch (const std::exception& e)
  {
    End(std::string("protocol error from client: ") + e.what());
  }
}

void ServerConnection::EncodeLoop()
{
  std::unique_ptr<VideoEncoder> encoder;
  std::unique_ptr<PixelConverter> toNv12;
  std::unique_ptr<Mp4Fragmenter> fragmenter;
  const bool mp4 = Setup.Hello.Flags & WantsFragmentedMp4;
  int viewWidth = 0, viewHeight = 0, tileX = 0, tileY = 0;
  std::uint64_t lastVersion = 0;
  bool first = true;
  try
  {
    while (auto popped = Grabbed.Pop())
    {
      const GrabbedTile& t = **popped;
      auto out = std::make_shared<Outgoing>();
      out->Tile.FrameNumber = t.FrameNumber;
      out->Tile.TileIndex = Setup.Config.TileIndex;
      out->Tile.Times.Grabbed = t.GrabbedNs;
      out->Tile.Times.Converted = t.ConvertedNs;
      // Same pixels as the tile encoded last (frames dropped in between
      // included): say so instead of encoding them again.
      const bool unchanged = !first && t.ContentVersion == lastVersion && !KeyFrameWanted;
      lastVersion = t.ContentVersion;
      first = false;
      if (unchanged)
      {
        out->Tile.Flags = Unchanged;
        ++FramesUnchanged;
      }
      else
      {
        if (!encoder || encoder->GetSettings().Width != t.Width ||
          encoder->GetSettings().Height != t.Height || t.ViewWidth != viewWidth ||
          t.ViewHeight != viewHeight || t.X != tileX || t.Y != tileY)
        {
          viewWidth = t.ViewWidth;
          viewHeight = t.ViewHeight;
          tileX = t.X;
          tileY = t.Y;
          EncoderSettings settings = Setup.Encoder;
          settings.Width = t.Width;
          settings.Height = t.Height;
          const bool resized = static_cast<bool>(encoder);
          encoder = std::make_unique<VideoEncoder>(settings, Warn);
          {
            std::lock_guard<std::mutex> lock(NameMutex);
            EncoderName = encoder->EncoderName();
          }
          toNv12.reset();
          fragmenter.reset();
          ConfigMessage config = Setup.Config;
          config.Codec = settings.Codec;
          config.EncoderName = encoder->EncoderName();
          config.ViewWidth = static_cast<std::uint32_t>(t.ViewWidth);
          config.ViewHeight = static_cast<std::uint32_t>(t.ViewHeight);
          config.TileX = static_cast<std::uint32_t>(t.X);
          config.TileY = static_cast<std::uint32_t>(t.Y);
          config.TileWidth = static_cast<std::uint32_t>(t.VisibleWidth);
          config.TileHeight = static_cast<std::uint32_t>(t.VisibleHeight);
          out->Config = Frame(MessageType::Config, config.Encode());
          out->Tile.Flags |= resized ? Resized : 0;
          KeyFrameWanted = true;
        }
        const AVFrame* input = t.Yuv.get();
        VideoFrame nv12;
        if (encoder->InputPixelFormat() != AV_PIX_FMT_YUV420P)
        {
          if (!toNv12)
          {
            toNv12 = std::make_unique<PixelConverter>(t.Width, t.Height, AV_PIX_FMT_YUV420P,
              encoder->InputPixelFormat(), Setup.Encoder.ConversionThreads);
          }
          nv12 = toNv12->Convert(*t.Yuv);
          input = nv12.get();
        }
        const std::int64_t encodeStart = NowNs();
        EncodedFrame encoded = encoder->Encode(*input, KeyFrameWanted.exchange(false));
        EncodeNs += static_cast<std::uint64_t>(NowNs() - encodeStart);
        ++FramesEncoded;
        if (encoded.KeyFrame)
        {
          ++KeyFrames;
          out->Tile.Flags |= KeyFrame;
        }
        if (mp4)
        {
          if (!fragmenter)
          {
            fragmenter = std::make_unique<Mp4Fragmenter>(encoder->GetSettings());
          }
          out->Tile.Data = fragmenter->Wrap(encoded);
        }
        else
        {
          out->Tile.Data = std::move(encoded.Data);
        }
      }
      out->Tile.Times.Encoded = NowNs();
      if (Statistics)
      {
        Statistics->Add("server.grab_to_converted", Ms(t.GrabbedNs, t.ConvertedNs));
        if (!unchanged)
        {
          Statistics->Add("server.encode", Ms(t.ConvertedNs, out->Tile.Times.Encoded));
        }
      }
      if (!(Setup.Delay.Enabled() ? ToDelay : ToSend).Push(std::move(out)))
      {
        return;
      }
    }
  }
  catch (const std::exception& e)
  {
    End(std::string("encoding failed: ") + e.what());
  }
}

void ServerConnection::DelayLoop()
{
  NetworkDelay delay(Setup.Delay);
  while (auto item = ToDelay.Pop())
  {
    const std::int64_t due = delay.DueNs((*item)->Tile.Times.Encoded);
    const std::int64_t wait = due - NowNs();
    if (wait > 0)
    {
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    if (!ToSend.Push(std::move(*item)))
    {
      return;
    }
  }
}

void ServerConnection::SendLoop()
{
  try
  {
    while (auto item = ToSend.Pop())
    {
      Outgoing& out = **item;
      if (!out.Config.empty())
      {
        Transport->Send(out.Config, Setup.SendTimeout);
        BytesSent += out.Config.size();
      }
      out.Tile.Times.Sent = NowNs();
      const auto framed = Frame(MessageType::TileFrame, out.Tile.Encode());
      Transport->Send(framed, Setup.SendTimeout);
      BytesSent += framed.size();
      if (Statistics)
      {
        Statistics->Add("server.queued_to_sent", Ms(out.Tile.Times.Encoded, NowNs()));
      }
    }
  }
  catch (const std::exception& e)
  {
    End(std::string("sending failed: ") + e.what());
  }
}

} // namespace raysuite::video
