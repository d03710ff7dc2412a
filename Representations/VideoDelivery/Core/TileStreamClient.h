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

namespace raysuite::video
{

struct StreamClientOptions
{
  std::string Host = "127.0.0.1";
  int Port = 0;
  std::string Token;
  std::string ClientName = "raysuite-video-client";
  std::string Decoder; // empty: NVDEC if it opens, else FFmpeg's
  int DecoderThreads = 0;
  std::size_t QueueFrames = 2;
  std::size_t FrameLimit = 64u << 20;
  /// The largest view (pixels) a server may announce: larger ones end the
  /// stream before anything of that size is allocated.
  std::uint64_t MaximumViewPixels = 8192ull * 8192;
  std::chrono::milliseconds ConnectTimeout{ 5000 };
  std::function<void(const std::string&)> Log;
};

struct DecodedTile
{
  std::uint64_t FrameNumber = 0;
  ConfigMessage Config; // where the tile sits in the view
  bool Unchanged = false;
  bool KeyFrame = false;
  /// TileWidth x TileHeight x 4, top row first; shared with the previous
  /// tile when unchanged.
  std::shared_ptr<const std::vector<std::uint8_t>> Rgba;
  ServerStageTimes Server;
  std::int64_t ReceivedNs = 0, DecodedNs = 0, DisplayableNs = 0;
  std::size_t Bytes = 0;
};

struct ClientCounters
{
  std::uint64_t TilesReceived = 0;
  std::uint64_t TilesDecoded = 0;
  std::uint64_t TilesUnchanged = 0;
  std::uint64_t TilesDropped = 0; // decoded, never taken by the application
  std::uint64_t BytesReceived = 0;
  std::uint64_t DecodeErrors = 0;

  ClientCounters& operator+=(const ClientCounters& other)
  {
    TilesReceived += other.TilesReceived;
    TilesDecoded += other.TilesDecoded;
    TilesUnchanged += other.TilesUnchanged;
    TilesDropped += other.TilesDropped;
    BytesReceived += other.BytesReceived;
    DecodeErrors += other.DecodeErrors;
    return *this;
  }
};

class TileStreamClient
{
public:
  /// Connects, says hello and waits to be accepted; throws with the server's
  /// reason (e.g. wrong token) or on timeout.
  explicit TileStreamClient(StreamClientOptions options);
  ~TileStreamClient();
  TileStreamClient(const TileStreamClient&) = delete;
  TileStreamClient& operator=(const TileStreamClient&) = delete;

  /// The stream's configuration (tile geometry, encoder); valid once the
  /// first tile arrived.
  ConfigMessage GetConfig() const;
  /// The next decoded tile within `timeout`; empty on timeout or after the
  /// connection ended (see Connected / GetCloseReason).
  std::optional<DecodedTile> Next(std::chrono::milliseconds timeout);
  void SendInput(const InputEventMessage& event);
  void RequestKeyFrame();
  void SendStats(const StatsMessage& stats);
  bool Connected() const { return !Ended; }
  std::string GetCloseReason() const;
  ClientCounters Counters() const;
  StageStatistics& GetStatistics() { return Statistics; }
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

  StreamClientOptions Options;
  std::unique_ptr<TcpTransport> Transport;
  mutable std::mutex Mutex;
  ConfigMessage Config;
  std::string CloseReason;
  std::function<void(const TileFrameMessage&)> Sink;
  std::mutex SendMutex;
  DropOldestQueue<std::shared_ptr<Received>> ToDecode;
  DropOldestQueue<DecodedTile> ToDisplay;
  std::atomic<bool> Ended{ false };
  std::atomic<std::uint64_t> TilesReceived{ 0 }, TilesDecoded{ 0 }, TilesUnchanged{ 0 },
    BytesReceived{ 0 }, DecodeErrors{ 0 };
  StageStatistics Statistics;
  std::thread Receiver, Decoder;
};

} // namespace raysuite::video
