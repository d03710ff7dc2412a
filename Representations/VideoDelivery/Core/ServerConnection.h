#pragma once
// The server side of one client's pipeline (thesis 6.3): grabbed tiles
// (converted to I420 when grabbed) -> encode thread -> [delay thread] -> send
// thread, joined by bounded queues, plus a thread reading the client's
// messages. Tiles are
// dropped at the first queue when the client falls behind; behind it the
// queues push back, so memory stays bounded whatever the client does.
#include "DropOldestQueue.h"
#include "GrabbedTile.h"
#include "NetworkDelay.h"
#include "StageStatistics.h"
#include "StreamProtocol.h"
#include "StreamTransport.h"
#include "VideoCodec.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace raysuite::video
{

struct ConnectionCounters
{
  std::uint64_t FramesEncoded = 0;
  std::uint64_t FramesUnchanged = 0; // sent as "unchanged", not encoded
  std::uint64_t FramesDropped = 0;   // never encoded: the client was behind
  std::uint64_t KeyFrames = 0;
  std::uint64_t BytesSent = 0;
  std::uint64_t EncodeNs = 0; // time spent in the encoder (tile balancing weighs it)

  ConnectionCounters& operator+=(const ConnectionCounters& other)
  {
    FramesEncoded += other.FramesEncoded;
    FramesUnchanged += other.FramesUnchanged;
    FramesDropped += other.FramesDropped;
    KeyFrames += other.KeyFrames;
    BytesSent += other.BytesSent;
    EncodeNs += other.EncodeNs;
    return *this;
  }
};

struct ConnectionSetup
{
  ConfigMessage Config; // tile geometry; codec and encoder name filled in here
  EncoderSettings Encoder;
  HelloMessage Hello;
  NetworkDelaySettings Delay;
  std::size_t QueueFrames = 2;
  std::chrono::milliseconds SendTimeout{ 30000 };
};

class ServerConnection
{
public:
  using InputHandler = std::function<void(const InputEventMessage&)>;
  using LogFunction = std::function<void(const std::string&)>;

  ServerConnection(std::unique_ptr<StreamTransport> transport, ConnectionSetup setup,
    InputHandler input, LogFunction log, LogFunction warn, StageStatistics* statistics);
  ~ServerConnection();
  ServerConnection(const ServerConnection&) = delete;
  ServerConnection& operator=(const ServerConnection&) = delete;

  /// Hands a grabbed tile to the pipeline; never blocks.
  void Offer(const std::shared_ptr<const GrabbedTile>& tile);
  /// The connection ended (client left, bad data, send failed).
  bool GetFinished() const { return Finished; }
  void Stop(const std::string& reason = "server stopping");
  ConnectionCounters Counters() const;
  const std::string& GetPeer() const { return Peer; }
  /// The encoder that opened (empty until the first frame).
  std::string GetEncoderName() const;

private:
  struct Outgoing;
  void ReadLoop();
  void EncodeLoop();
  void DelayLoop();
  void SendLoop();
  void End(const std::string& reason);

  std::unique_ptr<StreamTransport> Transport;
  ConnectionSetup Setup;
  InputHandler Input;
  LogFunction Log;
  LogFunction Warn;
  StageStatistics* Statistics;
  std::string Peer;

  DropOldestQueue<std::shared_ptr<const GrabbedTile>> Grabbed;
  DropOldestQueue<std::shared_ptr<Outgoing>> ToDelay;
  DropOldestQueue<std::shared_ptr<Outgoing>> ToSend;
  std::atomic<bool> Finished{ false };
  std::atomic<bool> KeyFrameWanted{ true };
  std::atomic<std::uint64_t> FramesEncoded{ 0 }, FramesUnchanged{ 0 }, KeyFrames{ 0 },
    BytesSent{ 0 }, EncodeNs{ 0 };
  mutable std::mutex NameMutex;
  std::string EncoderName;
  std::once_flag Ended;
  std::thread Reader, Encoder, Delayer, Sender;
};

} // namespace raysuite::video
