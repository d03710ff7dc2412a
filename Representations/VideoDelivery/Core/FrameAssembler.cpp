#include "FrameAssembler.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace raysuite::video
{

FrameAssembler::FrameAssembler(int tileCount, std::vector<int> localTiles, std::size_t framesKept)
  : TileCount(tileCount)
  , Slot(static_cast<std::size_t>(std::max(tileCount, 0)), -1)
  , FramesKept(std::max<std::size_t>(framesKept, 1))
{
  if (tileCount < 1)
  {
    throw std::invalid_argument("frame assembler: at least one tile");
  }
  if (localTiles.empty())
  {
    for (int t = 0; t < tileCount; ++t)
    {
      localTiles.push_back(t);
    }
  }
  for (int t : localTiles)
  {
    if (t < 0 || t >= tileCount || Slot[static_cast<std::size_t>(t)] >= 0)
    {
      throw std::invalid_argument("frame assembler: bad local tile " + std::to_string(t));
    }
    Slot[static_cast<std::size_t>(t)] = static_cast<int>(Pending.size());
    Pending.emplace_back();
  }
}

void FrameAssembler::Add(DecodedTile tile)
{
  const int index = tile.Config.TileIndex;
  if (index < 0 || index >= TileCount || tile.Config.TileCount != TileCount)
  {
    throw std::invalid_argument("frame assembler: tile " + std::to_string(index) + " of " +
      std::to_string(tile.Config.TileCount) + " does not belong to a " + std::to_string(TileCount) +
      "-tile view");
  }
  const int slot = Slot[static_cast<std::size_t>(index)];
  if (slot < 0)
  {
    throw std::invalid_argument(
      "frame assembler: tile " + std::to_string(index) + " is not shown by this process");
  }
  auto& pending = Pending[static_cast<std::size_t>(slot)];
  pending[tile.FrameNumber] = std::move(tile);
  while (pending.size() > FramesKept)
  {
    pending.erase(pending.begin());
    ++Dropped;
  }
}

std::optional<std::uint64_t> FrameAssembler::NewestComplete() const
{
  // Frames every tile index holds; newest first.
  const auto& first = Pending.front();
  for (auto it = first.rbegin(); it != first.rend(); ++it)
  {
    const bool everywhere = std::all_of(Pending.begin() + 1, Pending.end(),
      [&](const auto& tiles) { return tiles.count(it->first) > 0; });
    if (everywhere)
    {
      return it->first;
    }
  }
  return std::nullopt;
}

bool FrameAssembler::IsComplete(std::uint64_t frame) const
{
  return std::all_of(
    Pending.begin(), Pending.end(), [&](const auto& tiles) { return tiles.count(frame) > 0; });
}

bool FrameAssembler::Take(
  std::uint64_t frame, std::vector<std::uint8_t>& rgba, int& viewWidth, int& viewHeight)
{
  if (!IsComplete(frame))
  {
    return false;
  }
  Last.clear();
  const ConfigMessage& view = Pending.front().at(frame).Config;
  viewWidth = static_cast<int>(view.ViewWidth);
  viewHeight = static_cast<int>(view.ViewHeight);
  rgba.resize(static_cast<std::size_t>(viewWidth) * viewHeight * 4);
  for (auto& tiles : Pending)
  {
    for (auto it = tiles.begin(); it != tiles.end() && it->first < frame;)
    {
      it = tiles.erase(it);
      ++Dropped;
    }
    DecodedTile tile = std::move(tiles.at(frame));
    tiles.erase(frame);
    const ConfigMessage& c = tile.Config;
    const std::uint32_t width =
      std::min(c.TileWidth, view.ViewWidth - std::min(c.TileX, view.ViewWidth));
    for (std::uint32_t j = 0; j < c.TileHeight && c.TileY + j < view.ViewHeight; ++j)
    {
      std::memcpy(rgba.data() + (static_cast<std::size_t>(c.TileY + j) * viewWidth + c.TileX) * 4,
        tile.Rgba->data() + static_cast<std::size_t>(j) * c.TileWidth * 4,
        static_cast<std::size_t>(width) * 4);
    }
    Last.push_back(std::move(tile));
  }
  ++Assembled;
  return true;
}

} // namespace raysuite::video
