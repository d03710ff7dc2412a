#pragma once
// Tiles handed to the compositor (IceT) so that each rank receives only its
// own tile's composited pixels (sort-first delivery, thesis 6.4). VTK-free:
// what IceT accepts and how the stream's tiles (top row first) map to IceT's
// viewports (bottom row first) are decided here and unit tested.
#include "TileStreamServer.h"

#include <string>
#include <vector>

namespace raysuite::video
{

/// One tile as IceT's icetAddTile takes it: pixels from the view's bottom
/// left corner, and the rank that displays (receives) it.
struct CompositorTile
{
  int X = 0, Y = 0, Width = 0, Height = 0;
  int Rank = 0;
};

/// Why IceT cannot composite `tiles` (tile t displayed by rank t) of a
/// width x height view straight into the ranks' tiles, or "" when it can.
/// IceT refuses a tile with no pixels; a tile outside the view, tiles that
/// overlap or leave a gap would change its global viewport (the projection's
/// aspect) or composite pixels twice.
std::string CompositorTilesRefusal(const std::vector<TileRect>& tiles, int width, int height);

/// The IceT tiles of the stream's `tiles` (top row first) in a view `height`
/// pixels high: tile t displayed by rank t.
std::vector<CompositorTile> ToCompositorTiles(const std::vector<TileRect>& tiles, int height);

} // namespace raysuite::video
