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

namespace raysuite::video {

struct ConnectionCounters {
  std::uint64_t framesEncoded = 0;
  std::uint64_t framesUnchanged = 0;  // sent as "unchanged", not encoded
  std::uint64_t framesDropped = 0;    // never encoded: the client was behind
  std::uint64_t keyFrames = 0;
  std::uint64_t bytesSent = 0;
  std::uint64_t encodeNs = 0;  // time spent in the encoder (tile balancing weighs it)

  ConnectionCounters& operator+=(const ConnectionCounters& other) {
    framesEncoded += other.framesEncoded;
    framesUnchanged += other.framesUnchanged;
    framesDropped += other.framesDropped;
    keyFrames += other.keyFrames;
    bytesSent += other.bytesSent;
    encodeNs += other.encodeNs;
    return *this;
  }
};

struct ConnectionSetup {
  ConfigMessage config;  // tile geometry; codec and encoder name filled in here
  EncoderSettings encoder;
  HelloMessage hello;
  NetworkDelaySettings delay;
  std::size_t queueFrames = 2;
  std::chrono::milliseconds sendTimeout{30000};
};

class ServerConnection {
public:
  using InputHandler = std::function<void(const InputEventMessage&)>;
  using Log = std::function<void(const std::string&)>;

  ServerConnection(std::unique_ptr<StreamTransport> transport, ConnectionSetup setup, InputHandler input, Log log,
    Log warn, StageStatistics* statistics);
  ~ServerConnection();
  ServerConnection(const ServerConnection&) = delete;
  ServerConnection& operator=(const ServerConnection&) = delete;

  /// Hands a grabbed tile to the pipeline; never blocks.
  void Offer(const std::shared_ptr<const GrabbedTile>& tile);
  /// The connection ended (client left, bad data, send failed).
  bool Finished() const { return Finished_; }
  void Stop(const std::string& reason = "server stopping");
  ConnectionCounters Counters() const;
  const std::string& Peer() const { return Peer_; }
  /// The encoder that opened (empty until the first frame).
  std::string EncoderName() const;

private:
  struct Outgoing;
  void ReadLoop();
  void EncodeLoop();
  void DelayLoop();
  void SendLoop();
  void End(const std::string& reason);

  std::unique_ptr<StreamTransport> Transport_;
  ConnectionSetup Setup_;
  InputHandler Input_;
  Log Log_;
  Log Warn_;
  StageStatistics* Statistics_;
  std::string Peer_;

  DropOldestQueue<std::shared_ptr<const GrabbedTile>> Grabbed_;
  DropOldestQueue<std::shared_ptr<Outgoing>> ToDelay_;
  DropOldestQueue<std::shared_ptr<Outgoing>> ToSend_;
  std::atomic<bool> Finished_{false};
  std::atomic<bool> KeyFrameWanted_{true};
  std::atomic<std::uint64_t> Encoded_{0}, Unchanged_{0}, KeyFrames_{0}, BytesSent_{0}, EncodeNs_{0};
  mutable std::mutex NameMutex_;
  std::string EncoderName_;
  std::once_flag Ended_;
  std::thread Reader_, Encoder_, Delayer_, Sender_;
};

}  // namespace raysuite::video
