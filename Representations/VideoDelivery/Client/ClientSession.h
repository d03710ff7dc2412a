#pragma once
// A native client's view of one stream: connections to one or many tile
// servers, whole frames assembled from their tiles, input sent back to all
// of them, and reconnection when a server goes away or restarts.
#include "FrameAssembler.h"
#include "TileStreamClient.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace raysuite::video
{

struct Endpoint
{
  std::string Host = "127.0.0.1";
  int Port = 0;
};

/// "host:port" or "port".
Endpoint ParseEndpoint(const std::string& text);

class ClientSession
{
public:
  ClientSession(std::vector<Endpoint> endpoints, StreamClientOptions options, bool reconnect);
  ~ClientSession();

  /// The next whole frame, if one completes within `timeout`.
  bool NextFrame(std::vector<std::uint8_t>& rgba, int& width, int& height,
    std::uint64_t& frameNumber, std::chrono::milliseconds timeout);
  /// Receives what has arrived (waits at most `timeout`), without showing.
  void Poll(std::chrono::milliseconds timeout);
  std::optional<std::uint64_t> NewestComplete() const;
  bool IsComplete(std::uint64_t frame) const;
  /// Composes frame `frameNumber` (complete) and forgets older ones.
  bool Take(std::uint64_t frameNumber, std::vector<std::uint8_t>& rgba, int& width, int& height);
  /// This process shows only these tiles (endpoint i serves tile i); for
  /// several client processes driving one display.
  void SetLocalTiles(std::vector<int> tiles) { LocalTiles = std::move(tiles); }

  /// To every server (the one that owns the camera acts on it).
  void SendInput(const InputEventMessage& event);
  /// Writes each server's raw bitstream to `path` (".tileN" inserted for N > 0).
  void WriteBitstreams(const std::string& path);

  int Connected() const;
  std::uint64_t GetReconnections() const { return Reconnections; }
  const FrameAssembler* GetAssembler() const { return Assembler.get(); }
  /// Median of a stage over all connections, milliseconds (NaN if none).
  double StageMedian(const std::string& stage) const;
  std::vector<std::string> Stages() const;
  ClientCounters Totals() const;
  /// The view's frames that completed, end to end: grab to displayable (ms).
  const StageStatistics& GetFrameLatency() const { return FrameLatency; }

private:
  bool TryReconnect(std::size_t index);

  std::vector<Endpoint> Endpoints;
  StreamClientOptions Options;
  bool Reconnect;
  std::vector<std::unique_ptr<TileStreamClient>> Clients;
  std::vector<std::chrono::steady_clock::time_point> RetryAt;
  std::vector<bool> EverConnected;
  std::vector<std::FILE*> Bitstreams;
  std::string BitstreamPath;
  std::unique_ptr<FrameAssembler> Assembler;
  std::vector<int> LocalTiles;
  StageStatistics FrameLatency;
  ClientCounters Gone; // counters of closed connections
  std::uint64_t Reconnections = 0;
};

} // namespace raysuite::video
