#pragma once
// The client side of one server's pipeline (thesis 6.3): a receive thread
// and a decode thread joined by a bounded queue; decoded RGBA tiles wait in
// a small display queue that drops its oldest tile when the application
// falls behind.
#include "DropOldestQueue.h"
#include "StageStatistics.h"
#include "StreamProtocol.h"
#include "StreamTransport.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace raysuite::video {

struct StreamClientOptions {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string token;
  std::string clientName = "raysuite-video-client";
  std::string decoder;  // empty: NVDEC if it opens, else FFmpeg's
  int decoderThreads = 0;
  std::size_t queueFrames = 2;
  std::size_t frameLimit = 64u << 20;
  /// The largest view (pixels) a server may announce: larger ones end the
  /// stream before anything of that size is allocated.
  std::uint64_t maximumViewPixels = 8192ull * 8192;
  std::chrono::milliseconds connectTimeout{5000};
  std::function<void(const std::string&)> log;
};

struct DecodedTile {
  std::uint64_t frameNumber = 0;
  ConfigMessage config;  // where the tile sits in the view
  bool unchanged = false;
  bool keyFrame = false;
  /// tileWidth x tileHeight x 4, top row first; shared with the previous
  /// tile when unchanged.
  std::shared_ptr<const std::vector<std::uint8_t>> rgba;
  ServerStageTimes server;
  std::int64_t receivedNs = 0, decodedNs = 0, displayableNs = 0;
  std::size_t bytes = 0;
};

struct ClientCounters {
  std::uint64_t tilesReceived = 0;
  std::uint64_t tilesDecoded = 0;
  std::uint64_t tilesUnchanged = 0;
  std::uint64_t tilesDropped = 0;  // decoded, never taken by the application
  std::uint64_t bytesReceived = 0;
  std::uint64_t decodeErrors = 0;

  ClientCounters& operator+=(const ClientCounters& other) {
    tilesReceived += other.tilesReceived;
    tilesDecoded += other.tilesDecoded;
    tilesUnchanged += other.tilesUnchanged;
    tilesDropped += other.tilesDropped;
    bytesReceived += other.bytesReceived;
    decodeErrors += other.decodeErrors;
    return *this;
  }
};

class TileStreamClient {
public:
  /// Connects, says hello and waits to be accepted; throws with the server's
  /// reason (e.g. wrong token) or on timeout.
  explicit TileStreamClient(StreamClientOptions options);
  ~TileStreamClient();
  TileStreamClient(const TileStreamClient&) = delete;
  TileStreamClient& operator=(const TileStreamClient&) = delete;

  /// The stream's configuration (tile geometry, encoder); valid once the
  /// first tile arrived.
  ConfigMessage Config() const;
  /// The next decoded tile within `timeout`; empty on timeout or after the
  /// connection ended (see Connected / CloseReason).
  std::optional<DecodedTile> Next(std::chrono::milliseconds timeout);
  void SendInput(const InputEventMessage& event);
  void RequestKeyFrame();
  void SendStats(const StatsMessage& stats);
  bool Connected() const { return !Ended_; }
  std::string CloseReason() const;
  ClientCounters Counters() const;
  StageStatistics& Statistics() { return Statistics_; }
  /// Called on the receive thread with every tile as it arrived (e.g. to
  /// write the raw bitstream to a file).
  void SetBitstreamSink(std::function<void(const TileFrameMessage&)> sink);

private:
  struct Received;
  void ReceiveLoop();
  void DecodeLoop();
  void SendMessage(MessageType type, const std::vector<std::uint8_t>& payload);
  // Announced sizes against the client's bounds; the reason when they fail.
  std::string CheckConfig(const ConfigMessage& config) const;
  void End(const std::string& reason);

  StreamClientOptions Options_;
  std::unique_ptr<TcpTransport> Transport_;
  mutable std::mutex Mutex_;
  ConfigMessage Config_;
  std::string CloseReason_;
  std::function<void(const TileFrameMessage&)> Sink_;
  std::mutex SendMutex_;
  DropOldestQueue<std::shared_ptr<Received>> ToDecode_;
  DropOldestQueue<DecodedTile> ToDisplay_;
  std::atomic<bool> Ended_{false};
  std::atomic<std::uint64_t> Received_{0}, Decoded_{0}, Unchanged_{0}, Bytes_{0}, Errors_{0};
  StageStatistics Statistics_;
  std::thread Receiver_, Decoder_;
};

}  // namespace raysuite::video
