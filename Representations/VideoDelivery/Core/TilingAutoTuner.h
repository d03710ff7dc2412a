#pragma once
// Auto-tuned irregular sort-first tiling for unbalanced renderers (thesis
// 6.5.3). Starting from a regular rows x columns tiling, phase 1 shifts row
// heights until the rows' render times agree, phase 2 then does the same for
// the column widths within each row. Each step shrinks the slowest and grows
// the fastest by a share of their difference; a tiling seen before means a
// cycle, and the best tiling of the cycle (smallest slowest tile) is kept.
#include "TileStreamServer.h"

#include <set>
#include <tuple>
#include <vector>

namespace raysuite::video
{

struct Tiling
{
  std::vector<int> RowHeights;                // top to bottom, sum = height
  std::vector<std::vector<int>> ColumnWidths; // per row, left to right, sum = width
  bool operator<(const Tiling& other) const
  {
    return std::tie(RowHeights, ColumnWidths) < std::tie(other.RowHeights, other.ColumnWidths);
  }
  bool operator==(const Tiling& other) const
  {
    return RowHeights == other.RowHeights && ColumnWidths == other.ColumnWidths;
  }
};

class TilingAutoTuner
{
public:
  /// `minimumSize`: no tile gets narrower or lower than this.
  TilingAutoTuner(int width, int height, int rows, int columns, int minimumSize = 16);

  /// The tiles to render next, row by row.
  std::vector<TileRect> Tiles() const;
  /// Feeds the measured render time of each tile of Tiles(); moves to the
  /// next tiling. Returns false once both phases have converged (Tiles()
  /// is then the best tiling found).
  bool Update(const std::vector<double>& tileSeconds);
  bool Converged() const { return Phase == 2; }
  const Tiling& GetCurrent() const { return Current; }
  int GetIterations() const { return Iterations; }

private:
  static std::vector<TileRect> TilesOf(const Tiling& tiling);
  // Shrinks sizes[slow], grows sizes[fast]; false when nothing can move.
  bool Shift(std::vector<int>& sizes, const std::vector<double>& seconds) const;
  void FinishPhase();

  int MinimumSize;
  Tiling Current;
  int Phase = 0; // 0 rows, 1 columns, 2 done
  int Iterations = 0;
  std::set<Tiling> Seen;
  Tiling Best;
  double BestSeconds = -1;
};

} // namespace raysuite::video
