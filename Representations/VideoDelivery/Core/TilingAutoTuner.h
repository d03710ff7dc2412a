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

namespace raysuite::video {

struct Tiling {
  std::vector<int> rowHeights;                 // top to bottom, sum = height
  std::vector<std::vector<int>> columnWidths;  // per row, left to right, sum = width
  bool operator<(const Tiling& other) const {
    return std::tie(rowHeights, columnWidths) < std::tie(other.rowHeights, other.columnWidths);
  }
  bool operator==(const Tiling& other) const {
    return rowHeights == other.rowHeights && columnWidths == other.columnWidths;
  }
};

class TilingAutoTuner {
public:
  /// `minimumSize`: no tile gets narrower or lower than this.
  TilingAutoTuner(int width, int height, int rows, int columns, int minimumSize = 16);

  /// The tiles to render next, row by row.
  std::vector<TileRect> Tiles() const;
  /// Feeds the measured render time of each tile of Tiles(); moves to the
  /// next tiling. Returns false once both phases have converged (Tiles()
  /// is then the best tiling found).
  bool Update(const std::vector<double>& tileSeconds);
  bool Converged() const { return Phase_ == 2; }
  const Tiling& Current() const { return Current_; }
  int Iterations() const { return Iterations_; }

private:
  static std::vector<TileRect> TilesOf(const Tiling& tiling);
  // Shrinks sizes[slow], grows sizes[fast]; false when nothing can move.
  bool Shift(std::vector<int>& sizes, const std::vector<double>& seconds) const;
  void FinishPhase();

  int MinimumSize_;
  Tiling Current_;
  int Phase_ = 0;  // 0 rows, 1 columns, 2 done
  int Iterations_ = 0;
  std::set<Tiling> Seen_;
  Tiling Best_;
  double BestSeconds_ = -1;
};

}  // namespace raysuite::video
