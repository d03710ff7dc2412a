// Sort-first delivery (issue 25): the tiles handed to IceT and what a rank
// that holds only its own tile streams.
#include "CompositorTiles.h"
#include "DeliveryCounters.h"
#include "ImageQuality.h"
#include "TileStreamClient.h"
#include "TileStreamServer.h"
#include "VideoFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

using namespace raysuite::video;
using namespace std::chrono_literals;
using namespace raysuite::video::testing;

namespace
{

std::vector<TileRect> Grid(int width, int height, int rows, int columns)
{
  std::vector<TileRect> tiles;
  for (int r = 0; r < rows; ++r)
  {
    for (int c = 0; c < columns; ++c)
    {
      const int x = c * width / columns, y = r * height / rows;
      tiles.push_back(TileRect{ x, y, (c + 1) * width / columns - x, (r + 1) * height / rows - y });
    }
  }
  return tiles;
}

// Which tile holds pixel (x, y): brute force over the rectangles.
template <typename Rect>
int Owner(const std::vector<Rect>& tiles, int x, int y)
{
  for (std::size_t t = 0; t < tiles.size(); ++t)
  {
    const Rect& r = tiles[t];
    if (x >= r.X && x < r.X + r.Width && y >= r.Y && y < r.Y + r.Height)
    {
      return static_cast<int>(t);
    }
  }
  return -1;
}

DecodedTile Receive(TileStreamClient& client, std::uint64_t frame)
{
  for (int tries = 0; tries < 50; ++tries)
  {
    auto tile = client.Next(200ms);
    if (tile && tile->FrameNumber == frame)
    {
      return *tile;
    }
  }
  ADD_FAILURE() << "frame " << frame << " never arrived";
  return {};
}

std::vector<std::uint8_t> Crop(const std::vector<std::uint8_t>& rgba, int width, const TileRect& r)
{
  std::vector<std::uint8_t> out(static_cast<std::size_t>(r.Width) * r.Height * 4);
  for (int j = 0; j < r.Height; ++j)
  {
    std::memcpy(out.data() + static_cast<std::size_t>(j) * r.Width * 4,
      rgba.data() + (static_cast<std::size_t>(r.Y + j) * width + r.X) * 4,
      static_cast<std::size_t>(r.Width) * 4);
  }
  return out;
}

} // namespace

TEST(VideoTileDelivery, IceTTilesAreTheStreamTilesBottomUp)
{
  // Uneven (balanced-like) tiles: 3 rows of different heights and columns.
  const int w = 37, h = 23;
  std::vector<TileRect> tiles = { { 0, 0, 10, 7 }, { 10, 0, 27, 7 }, { 0, 7, 20, 9 },
    { 20, 7, 17, 9 }, { 0, 16, 37, 7 } };
  ASSERT_EQ(CompositorTilesRefusal(tiles, w, h), "");
  const std::vector<CompositorTile> icet = ToCompositorTiles(tiles, h);
  ASSERT_EQ(icet.size(), tiles.size());
  // Every pixel (top-down row y) belongs to the same rank in IceT's
  // bottom-up coordinates (row h - 1 - y).
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const int mine = Owner(tiles, x, y);
      ASSERT_GE(mine, 0);
      EXPECT_EQ(icet[static_cast<std::size_t>(Owner(icet, x, h - 1 - y))].Rank, mine)
        << x << " " << y;
    }
  }
  // Negative control: the tiles taken top-down as they are would give
  // another rank some pixels.
  std::vector<CompositorTile> unflipped;
  for (std::size_t t = 0; t < tiles.size(); ++t)
  {
    unflipped.push_back(CompositorTile{
      tiles[t].X, tiles[t].Y, tiles[t].Width, tiles[t].Height, static_cast<int>(t) });
  }
  int wrong = 0;
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      wrong += unflipped[static_cast<std::size_t>(Owner(unflipped, x, h - 1 - y))].Rank !=
        Owner(tiles, x, y);
    }
  }
  EXPECT_GT(wrong, w * h / 4);
}

TEST(VideoTileDelivery, TilesIceTWouldRefuseAreNamed)
{
  EXPECT_EQ(CompositorTilesRefusal(Grid(640, 360, 2, 2), 640, 360), "");
  EXPECT_EQ(CompositorTilesRefusal(Grid(641, 361, 1, 3), 641, 361), "");
  // A view narrower than its columns: a tile with no pixels (IceT:
  // "Attempted to create a tile with no pixels").
  EXPECT_NE(
    CompositorTilesRefusal(Grid(1, 48, 1, 2), 1, 48).find("has no pixels"), std::string::npos);
  auto overlap = Grid(100, 50, 1, 2);
  overlap[1].X -= 1;
  overlap[1].Width += 1;
  EXPECT_NE(CompositorTilesRefusal(overlap, 100, 50).find("overlaps tile 0"), std::string::npos);
  auto gap = Grid(100, 50, 1, 2);
  gap[1].Width -= 1;
  EXPECT_NE(CompositorTilesRefusal(gap, 100, 50).find("uncovered"), std::string::npos);
  auto outside = Grid(100, 50, 1, 2);
  outside[1].Width += 1;
  EXPECT_NE(CompositorTilesRefusal(outside, 100, 50).find("outside"), std::string::npos);
  EXPECT_NE(CompositorTilesRefusal({}, 100, 50), "");
}

TEST(VideoTileDelivery, CountersAddFieldByField)
{
  std::vector<std::uint64_t> a(DeliveryCounters::Fields), b(DeliveryCounters::Fields);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    a[i] = 1000 * (i + 1) + 7;
    b[i] = 3 * i + 1;
  }
  DeliveryCounters sum = DeliveryCounters::FromArray(a.data());
  sum += DeliveryCounters::FromArray(b.data());
  const auto out = sum.ToArray();
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(out[i], a[i] + b[i]) << "field " << i;
  }
  const auto back = DeliveryCounters::FromArray(a.data()).ToArray();
  EXPECT_TRUE(std::equal(back.begin(), back.end(), a.begin()));
  const std::string json =
    RankCountersJson({ DeliveryCounters::FromArray(a.data()) }, { "0 0 8 8" });
  EXPECT_NE(json.find("\"pixels_from_compositor\":3007"), std::string::npos) << json;
  EXPECT_NE(json.find("\"tile\":\"0 0 8 8\""), std::string::npos) << json;
}

// A rank that holds only its tile (PushTile) streams what a rank holding the
// whole view streams of that tile (PushFrame with SetTile): the same
// placement and, the encoder being deterministic, the same decoded pixels.
TEST(VideoTileDelivery, PushingOnlyTheTileStreamsWhatTheWholeViewDid)
{
  const int w = 320, h = 240;
  const TileRect tile{ w / 2, h / 2, w / 2, h / 2 };
  StreamServerOptions whole = SmallServer();
  whole.Tile = tile;
  TileStreamServer fromView(whole);
  TileStreamServer fromTile(SmallServer());
  TileStreamClient viewClient(ClientOf(fromView));
  TileStreamClient tileClient(ClientOf(fromTile));
  ASSERT_TRUE(fromView.WaitForClients(1, 5s));
  ASSERT_TRUE(fromTile.WaitForClients(1, 5s));
  const TileRect neighbour{ 0, h / 2, w / 2, h / 2 };
  for (std::uint64_t f = 0; f < 4; ++f)
  {
    const auto frame = RenderedLikeFrame(w, h, static_cast<int>(f));
    const auto own = Crop(frame, w, tile);
    fromView.PushFrame(frame.data(), w, h, w * 4, f);
    fromTile.PushTile(own.data(), tile.Width * 4, tile, w, h, f);
    const DecodedTile a = Receive(viewClient, f), b = Receive(tileClient, f);
    ASSERT_TRUE(a.Rgba && b.Rgba);
    EXPECT_EQ(b.Config.TileX, a.Config.TileX);
    EXPECT_EQ(b.Config.TileY, a.Config.TileY);
    EXPECT_EQ(b.Config.ViewWidth, a.Config.ViewWidth);
    EXPECT_EQ(b.Config.ViewHeight, a.Config.ViewHeight);
    EXPECT_EQ(b.Config.TileWidth, a.Config.TileWidth);
    EXPECT_TRUE(*a.Rgba == *b.Rgba) << "frame " << f;
    // Negative control: the neighbouring tile's pixels, decoded, differ.
    const double neighbourSsim = Ssim(
      Crop(frame, w, neighbour).data(), b.Rgba->data(), tile.Width, tile.Height, tile.Width * 4);
    const double ownSsim =
      Ssim(own.data(), b.Rgba->data(), tile.Width, tile.Height, tile.Width * 4);
    EXPECT_LT(neighbourSsim, ownSsim - 0.05) << "frame " << f;
  }
}
