#include "CompositorTiles.h"

#include <cstdint>

namespace raysuite::video
{

std::string CompositorTilesRefusal(const std::vector<TileRect>& tiles, int width, int height)
{
  if (width < 1 || height < 1)
  {
    return "a view of " + std::to_string(width) + "x" + std::to_string(height) + " pixels";
  }
  if (tiles.empty())
  {
    return "no tiles";
  }
  std::int64_t covered = 0;
  for (std::size_t t = 0; t < tiles.size(); ++t)
  {
    const TileRect& r = tiles[t];
    const std::string name = "tile " + std::to_string(t) + " (" + std::to_string(r.X) + " " +
      std::to_string(r.Y) + " " + std::to_string(r.Width) + "x" + std::to_string(r.Height) + ")";
    if (r.Width < 1 || r.Height < 1)
    {
      return name + " has no pixels (a " + std::to_string(width) + "x" + std::to_string(height) +
        " view is too small for " + std::to_string(tiles.size()) + " tiles)";
    }
    if (r.X < 0 || r.Y < 0 || r.X + r.Width > width || r.Y + r.Height > height)
    {
      return name + " is outside the " + std::to_string(width) + "x" + std::to_string(height) +
        " view";
    }
    for (std::size_t u = 0; u < t; ++u)
    {
      const TileRect& o = tiles[u];
      if (r.X < o.X + o.Width && o.X < r.X + r.Width && r.Y < o.Y + o.Height &&
        o.Y < r.Y + r.Height)
      {
        return name + " overlaps tile " + std::to_string(u);
      }
    }
    covered += static_cast<std::int64_t>(r.Width) * r.Height;
  }
  // Disjoint tiles inside the view cover it exactly when their areas add up.
  if (covered != static_cast<std::int64_t>(width) * height)
  {
    return "the tiles leave " +
      std::to_string(static_cast<std::int64_t>(width) * height - covered) +
      " pixels of the view uncovered";
  }
  return "";
}

std::vector<CompositorTile> ToCompositorTiles(const std::vector<TileRect>& tiles, int height)
{
  std::vector<CompositorTile> out;
  out.reserve(tiles.size());
  for (std::size_t t = 0; t < tiles.size(); ++t)
  {
    const TileRect& r = tiles[t];
    out.push_back(
      CompositorTile{ r.X, height - r.Y - r.Height, r.Width, r.Height, static_cast<int>(t) });
  }
  return out;
}

} // namespace raysuite::video
