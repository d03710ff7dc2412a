#include "TilingAutoTuner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace raysuite::video
{
namespace
{

std::vector<int> Split(int total, int parts)
{
  std::vector<int> sizes(static_cast<std::size_t>(parts), total / parts);
  for (int i = 0; i < total % parts; ++i)
  {
    ++sizes[static_cast<std::size_t>(i)];
  }
  return sizes;
}

} // namespace

TilingAutoTuner::TilingAutoTuner(int width, int height, int rows, int columns, int minimumSize)
  : MinimumSize(std::max(1, minimumSize))
{
  if (rows < 1 || columns < 1 || width < columns * MinimumSize || height < rows * MinimumSize)
  {
    throw std::invalid_argument("tiling: " + std::to_string(rows) + "x" + std::to_string(columns) +
      " tiles do not fit " + std::to_string(width) + "x" + std::to_string(height));
  }
  Current.RowHeights = Split(height, rows);
  Current.ColumnWidths.assign(static_cast<std::size_t>(rows), Split(width, columns));
}

std::vector<TileRect> TilingAutoTuner::TilesOf(const Tiling& tiling)
{
  std::vector<TileRect> tiles;
  int y = 0;
  for (std::size_t r = 0; r < tiling.RowHeights.size(); ++r)
  {
    int x = 0;
    for (int w : tiling.ColumnWidths[r])
    {
      tiles.push_back(TileRect{ x, y, w, tiling.RowHeights[r] });
      x += w;
    }
    y += tiling.RowHeights[r];
  }
  return tiles;
}

std::vector<TileRect> TilingAutoTuner::Tiles() const
{
  return TilesOf(Current);
}

bool TilingAutoTuner::Shift(std::vector<int>& sizes, const std::vector<double>& seconds) const
{
  const auto slow =
    static_cast<std::size_t>(std::max_element(seconds.begin(), seconds.end()) - seconds.begin());
  const auto fast =
    static_cast<std::size_t>(std::min_element(seconds.begin(), seconds.end()) - seconds.begin());
  if (slow == fast || seconds[slow] <= 0)
  {
    return false;
  }
  // Move about the pixels that carry half the time difference, assuming the
  // slow part's cost is spread evenly over it.
  const double share = 0.5 * (seconds[slow] - seconds[fast]) / seconds[slow];
  int move = static_cast<int>(std::lround(share * sizes[slow]));
  move = std::min(move, sizes[slow] - MinimumSize);
  if (move < 1)
  {
    return false;
  }
  sizes[slow] -= move;
  sizes[fast] += move;
  return true;
}

void TilingAutoTuner::FinishPhase()
{
  Current = Best;
  Seen.clear();
  BestSeconds = -1;
  ++Phase;
}

bool TilingAutoTuner::Update(const std::vector<double>& tileSeconds)
{
  if (Phase == 2)
  {
    return false;
  }
  const std::vector<TileRect> tiles = Tiles();
  if (tileSeconds.size() != tiles.size())
  {
    throw std::invalid_argument("tiling: one time per tile expected");
  }
  ++Iterations;
  const double slowest = *std::max_element(tileSeconds.begin(), tileSeconds.end());
  if (BestSeconds < 0 || slowest < BestSeconds)
  {
    BestSeconds = slowest;
    Best = Current;
  }
  Seen.insert(Current);
  Tiling next = Current;
  bool moved = false;
  if (Phase == 0)
  {
    // A row's time: the work of its tiles together (phase 2 spreads it).
    std::vector<double> rows(Current.RowHeights.size(), 0.0);
    std::size_t t = 0;
    for (std::size_t r = 0; r < rows.size(); ++r)
    {
      for (std::size_t c = 0; c < Current.ColumnWidths[r].size(); ++c)
      {
        rows[r] += tileSeconds[t++];
      }
    }
    moved = Shift(next.RowHeights, rows);
  }
  else
  {
    std::size_t t = 0;
    for (std::size_t r = 0; r < next.RowHeights.size(); ++r)
    {
      const std::size_t n = next.ColumnWidths[r].size();
      std::vector<double> row(tileSeconds.begin() + static_cast<std::ptrdiff_t>(t),
        tileSeconds.begin() + static_cast<std::ptrdiff_t>(t + n));
      moved = Shift(next.ColumnWidths[r], row) || moved;
      t += n;
    }
  }
  if (!moved || Seen.count(next))
  {
    FinishPhase(); // converged, or a cycle: keep the best of what was seen
    return Phase < 2;
  }
  Current = next;
  return true;
}

} // namespace raysuite::video
