#pragma once
// Sort-first assembly on the client (thesis 6.4): a frame is shown only when
// every tile of it has arrived from its server. Tiles of frames older than
// the newest complete one are dropped (initial synchronisation, and servers
// that dropped different frames for a slow link).
#include "TileStreamClient.h"

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace raysuite::video
{

class FrameAssembler
{
public:
  /// `localTiles`: the tile indices this process shows (empty: all of them;
  /// several client processes driving one display each show theirs).
  explicit FrameAssembler(
    int tileCount, std::vector<int> localTiles = {}, std::size_t framesKept = 8);

  void Add(DecodedTile tile);
  /// The newest frame all tiles have arrived for.
  std::optional<std::uint64_t> NewestComplete() const;
  bool IsComplete(std::uint64_t frame) const;
  /// Composes frame `frame` (complete) into `rgba` (view size from the tiles'
  /// configuration, resized as needed) and forgets it and everything older.
  bool Take(std::uint64_t frame, std::vector<std::uint8_t>& rgba, int& viewWidth, int& viewHeight);
  /// The tiles of the frame Take composed last (for per-stage latencies).
  const std::vector<DecodedTile>& LastTiles() const { return Last; }
  std::uint64_t TilesDropped() const { return Dropped; }
  std::uint64_t FramesAssembled() const { return Assembled; }

private:
  int TileCount;
  std::vector<int> Slot; // tile index -> place in Pending, -1: not shown here
  std::size_t FramesKept;
  std::vector<std::map<std::uint64_t, DecodedTile>> Pending; // per tile index
  std::vector<DecodedTile> Last;
  std::uint64_t Dropped = 0, Assembled = 0;
};

} // namespace raysuite::video
