// Server and client pipelines over loopback TCP: order and quality, skipped
// unchanged tiles, input events, tokens, bad clients, slow clients, reconnects,
// multi-tile assembly, simulated delay, and the tiling auto-tuner.
#include "CounterSums.h"
#include "DropOldestQueue.h"
#include "FrameAssembler.h"
#include "ImageQuality.h"
#include "MessageReader.h"
#include "NetworkDelay.h"
#include "TileStreamClient.h"
#include "TileStreamServer.h"
#include "TilingAutoTuner.h"
#include "VideoFixtures.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <mutex>
#include <thread>
#include <unistd.h>

using namespace raysuite::video;
using namespace std::chrono_literals;
using namespace raysuite::video::testing;

namespace
{

int ThreadCount()
{
  int count = 0;
  if (DIR* dir = opendir("/proc/self/task"))
  {
    while (dirent* entry = readdir(dir))
    {
      count += entry->d_name[0] != '.';
    }
    closedir(dir);
  }
  return count;
}

// Pushes frame f and waits for the client to show it (lockstep: no drops).
DecodedTile PushAndReceive(TileStreamServer& server, TileStreamClient& client,
  const std::vector<std::uint8_t>& rgba, int w, int h, std::uint64_t f)
{
  server.PushFrame(rgba.data(), w, h, w * 4, f);
  for (int tries = 0; tries < 50; ++tries)
  {
    auto tile = client.Next(200ms);
    if (tile && tile->FrameNumber == f)
    {
      return *tile;
    }
  }
  ADD_FAILURE() << "frame " << f << " never arrived";
  return {};
}

/// Waits until the server has accepted count connections in all: a client
/// that just left may still count among the live ones for a moment, so
/// WaitForClients alone can return before the next client is there.
bool WaitForAccepted(
  const TileStreamServer& server, std::uint64_t count, std::chrono::milliseconds timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (server.Counters().ConnectionsAccepted < count)
  {
    if (std::chrono::steady_clock::now() > deadline)
    {
      return false;
    }
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

} // namespace

TEST(VideoStreaming, DropOldestQueueDropsAndCloses)
{
  DropOldestQueue<int> q(2);
  EXPECT_EQ(q.Offer(1), 0);
  EXPECT_EQ(q.Offer(2), 0);
  EXPECT_EQ(q.Offer(3), 1);
  EXPECT_EQ(*q.Pop(), 2);
  EXPECT_EQ(q.GetDropped(), 1u);
  std::thread waiter(
    [&]
    {
      q.Pop();
      EXPECT_FALSE(q.Pop().has_value()); // closed: no more waiting
    });
  std::this_thread::sleep_for(50ms);
  q.Close();
  waiter.join();
  EXPECT_FALSE(q.Push(4));
}

TEST(VideoStreaming, TilesArriveInOrderAndMatchTheSource)
{
  const int w = 320, h = 240;
  TileStreamServer server(SmallServer());
  TileStreamClient client(ClientOf(server));
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  double worst = 1;
  for (std::uint64_t f = 0; f < 12; ++f)
  {
    auto rgba = RenderedLikeFrame(w, h, static_cast<int>(f));
    DecodedTile tile = PushAndReceive(server, client, rgba, w, h, f);
    ASSERT_TRUE(tile.Rgba);
    EXPECT_EQ(tile.KeyFrame, f == 0);
    EXPECT_LE(tile.Server.Grabbed, tile.Server.Converted);
    EXPECT_LE(tile.Server.Encoded, tile.Server.Sent);
    EXPECT_LE(tile.Server.Sent, tile.ReceivedNs);
    EXPECT_LE(tile.DecodedNs, tile.DisplayableNs);
    worst = std::min(worst, Ssim(rgba.data(), tile.Rgba->data(), w, h, w * 4));
  }
  std::printf("tiles in order: worst SSIM %.5f\n", worst);
  EXPECT_GT(worst, 0.98); // measured 0.989 at 2 Mb/s
  ExpectWrongPicturesFail(w, h, 11, 0.98,
    [&](const std::uint8_t* a, const std::uint8_t* b) { return Ssim(a, b, w, h, w * 4); },
    { "10% darker" });
  EXPECT_EQ(client.GetConfig().EncoderName, "libx264");
  EXPECT_EQ(server.Counters().FramesEncoded, 12u);
  EXPECT_EQ(server.Counters().KeyFrames, 1u);
  EXPECT_GT(client.GetStatistics().Count("grab_to_displayable"), 10u);
}

// Odd view and tile sizes: the tile is cut out of the view, padded to even
// (4:2:0) for the encoder and shown at its own size, matching the source.
TEST(VideoStreaming, OddTilesAreCutPaddedAndShownAtTheirSize)
{
  const int w = 161, h = 121;
  const TileRect cut{ 37, 11, 73, 55 };
  StreamServerOptions o = SmallServer();
  o.Tile = cut;
  TileStreamServer server(o);
  TileStreamClient client(ClientOf(server));
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  const auto crop = [&](const std::uint8_t* frame)
  {
    std::vector<std::uint8_t> tile(static_cast<std::size_t>(cut.Width) * cut.Height * 4);
    for (int j = 0; j < cut.Height; ++j)
    {
      std::memcpy(
        tile.data() + j * cut.Width * 4, frame + ((cut.Y + j) * w + cut.X) * 4, cut.Width * 4);
    }
    return tile;
  };
  // SSIM of the tile's part of two whole frames.
  const auto tileSsim = [&](const std::uint8_t* a, const std::uint8_t* b)
  { return Ssim(crop(a).data(), crop(b).data(), cut.Width, cut.Height, cut.Width * 4); };
  for (std::uint64_t f = 0; f < 4; ++f)
  {
    auto rgba = RenderedLikeFrame(w, h, static_cast<int>(f));
    DecodedTile tile = PushAndReceive(server, client, rgba, w, h, f);
    ASSERT_TRUE(tile.Rgba);
    EXPECT_EQ(client.GetConfig().TileWidth, 73u);
    EXPECT_EQ(client.GetConfig().TileHeight, 55u);
    EXPECT_EQ(client.GetConfig().TileX, 37u);
    ASSERT_EQ(tile.Rgba->size(), 73u * 55u * 4u);
    const double ssim =
      Ssim(crop(rgba.data()).data(), tile.Rgba->data(), cut.Width, cut.Height, cut.Width * 4);
    std::printf("odd tile, frame %d: SSIM %.5f\n", static_cast<int>(f), ssim);
    EXPECT_GT(ssim, 0.995) << "frame " << f; // measured 0.9984-0.9989
  }
  ExpectWrongPicturesFail(w, h, 3, 0.995, tileSsim, { "10% darker" });
}

// Simulate only what the scene calls for: a tile that did not change is not
// encoded, only announced.
TEST(VideoStreaming, UnchangedTilesAreSkippedAndCounted)
{
  const int w = 160, h = 120;
  TileStreamServer server(SmallServer());
  TileStreamClient client(ClientOf(server));
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  auto rgba = RenderedLikeFrame(w, h, 0);
  DecodedTile first = PushAndReceive(server, client, rgba, w, h, 0);
  for (std::uint64_t f = 1; f <= 4; ++f)
  {
    DecodedTile again = PushAndReceive(server, client, rgba, w, h, f);
    EXPECT_TRUE(again.Unchanged);
    EXPECT_EQ(again.Rgba, first.Rgba); // the same picture, not a new decode
  }
  auto changed = RenderedLikeFrame(w, h, 5);
  EXPECT_FALSE(PushAndReceive(server, client, changed, w, h, 5).Unchanged);
  const ServerCounters c = server.Counters();
  EXPECT_EQ(c.FramesEncoded, 2u);
  EXPECT_EQ(c.FramesUnchanged, 4u);
  EXPECT_EQ(client.Counters().TilesUnchanged, 4u);
  EXPECT_LT(c.BytesSent, 200000u);
}

TEST(VideoStreaming, InputEventsReachTheServer)
{
  TileStreamServer server(SmallServer());
  TileStreamClient client(ClientOf(server));
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  InputEventMessage press{ InputKind::MousePress, 1, 0, 0.5f, 0.5f, 0, 0 };
  InputEventMessage move{ InputKind::MouseMove, 1, 0, 0.6f, 0.5f, 0, 0 };
  client.SendInput(press);
  client.SendInput(move);
  std::vector<InputEventMessage> events;
  for (int i = 0; i < 50 && events.size() < 2; ++i)
  {
    std::this_thread::sleep_for(20ms);
    auto more = server.TakeInputEvents();
    events.insert(events.end(), more.begin(), more.end());
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].Kind, InputKind::MousePress);
  EXPECT_FLOAT_EQ(events[1].X, 0.6f);
}

TEST(VideoStreaming, TokensAreRequiredOffLoopbackAndChecked)
{
  StreamServerOptions open = SmallServer();
  open.Address = "0.0.0.0";
  EXPECT_THROW(TileStreamServer{ open }, std::invalid_argument);
  StreamServerOptions guarded = SmallServer();
  guarded.Token = "s3cret";
  LogCollector log;
  guarded.Log = log.Sink();
  TileStreamServer server(guarded);
  StreamClientOptions wrong = ClientOf(server);
  wrong.Token = "guess";
  try
  {
    TileStreamClient refused(wrong);
    ADD_FAILURE() << "a wrong token was accepted";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("wrong token"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(log.Contains("wrong token"));
  StreamClientOptions right = ClientOf(server);
  right.Token = "s3cret";
  TileStreamClient accepted(right);
  EXPECT_TRUE(server.WaitForClients(1, 5s));
  EXPECT_TRUE(Eventually([&] { return server.Counters().ConnectionsRefused >= 1u; }));
  EXPECT_EQ(server.Counters().ConnectionsRefused, 1u);
}

// Wrong magic, wrong version, truncated and oversized messages close that
// connection with a logged reason; the good client keeps streaming.
TEST(VideoStreaming, BadClientsAreClosedWhileOthersKeepStreaming)
{
  const int w = 160, h = 120;
  LogCollector log;
  StreamServerOptions options = SmallServer();
  options.Log = log.Sink();
  options.HandshakeTimeout = 1000ms;
  TileStreamServer server(options);
  TileStreamClient good(ClientOf(server));
  ASSERT_TRUE(server.WaitForClients(1, 5s));

  auto hello = Frame(MessageType::Hello, HelloMessage{ "", "bad", 0 }.Encode());
  std::vector<std::vector<std::uint8_t>> attacks;
  attacks.push_back(std::vector<std::uint8_t>(32, 0xab)); // wrong magic
  auto version = hello;
  version[4] = 9; // wrong version
  attacks.push_back(version);
  attacks.push_back(
    std::vector<std::uint8_t>(hello.begin(), hello.begin() + 14)); // truncated, then silence
  // A valid hello, then an input event claiming 1 MB.
  auto oversized = hello;
  std::vector<std::uint8_t> header(HeaderBytes);
  const std::uint32_t magic = ProtocolMagic, length = 1u << 20;
  const std::uint16_t v = ProtocolVersion,
                      type = static_cast<std::uint16_t>(MessageType::InputEvent);
  std::memcpy(header.data(), &magic, 4);
  std::memcpy(header.data() + 4, &v, 2);
  std::memcpy(header.data() + 6, &type, 2);
  std::memcpy(header.data() + 8, &length, 4);
  oversized.insert(oversized.end(), header.begin(), header.end());
  attacks.push_back(oversized);
  std::vector<TcpSocket> sockets;
  for (const auto& bytes : attacks)
  {
    sockets.push_back(TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms));
    sockets.back().SendAll(bytes.data(), bytes.size(), 1000ms);
  }
  for (std::uint64_t f = 0; f < 20; ++f)
  {
    auto rgba = RenderedLikeFrame(w, h, static_cast<int>(f));
    PushAndReceive(server, good, rgba, w, h, f);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(good.Connected());
  EXPECT_TRUE(log.Contains("wrong magic"));
  EXPECT_TRUE(log.Contains("protocol version 9"));
  EXPECT_TRUE(log.Contains("no Hello") || log.Contains("timed out"));
  EXPECT_TRUE(log.Contains("exceeds the bound"));
  EXPECT_EQ(server.Counters().Clients, 1);
}

// A client that stops reading for 5 s: the server drops frames at the
// grab queue (memory stays flat) and the client gets fresh frames after.
TEST(VideoStreaming, AStalledClientLeavesMemoryFlatAndGetsFreshFrames)
{
  const int w = 1280, h = 720;
  TileStreamServer server(SmallServer(8'000'000));
  TcpSocket raw = TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms);
  auto hello = Frame(MessageType::Hello, HelloMessage{ "", "stalled", 0 }.Encode());
  raw.SendAll(hello.data(), hello.size(), 1000ms);
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  std::vector<std::vector<std::uint8_t>> frames;
  for (int f = 0; f < 8; ++f)
  {
    frames.push_back(RenderedLikeFrame(w, h, f * 5));
  }
  std::uint64_t next = 0;
  auto pushFor = [&](std::chrono::milliseconds duration)
  {
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end)
    {
      server.PushFrame(frames[next % frames.size()].data(), w, h, w * 4, next);
      ++next;
      std::this_thread::sleep_for(16ms);
    }
  };
  pushFor(1500ms); // warm: pipelines, socket buffers and heap at their steady size
  const std::size_t before = ResidentBytes();
  pushFor(5000ms); // nobody reads
  const std::size_t after = ResidentBytes();
  EXPECT_LT(after, before + (48u << 20)) << "server memory grew while the client stalled";
  EXPECT_GT(server.Counters().FramesDropped, 50u);
  // Resume: read until a tile newer than the stall shows up.
  const std::uint64_t resumedAt = next;
  std::thread pusher([&] { pushFor(3000ms); });
  MessageReader reader;
  std::uint8_t buffer[65536];
  std::uint64_t newest = 0;
  const auto deadline = std::chrono::steady_clock::now() + 3000ms;
  while (newest < resumedAt && std::chrono::steady_clock::now() < deadline)
  {
    std::size_t got = raw.Receive(buffer, sizeof(buffer), 200ms);
    reader.Feed(buffer, got);
    Message m;
    while (reader.Next(m) == MessageReader::Status::Ready)
    {
      if (m.Type == MessageType::TileFrame)
      {
        newest = std::max(newest, TileFrameMessage::Decode(std::move(m.Payload)).FrameNumber);
      }
    }
  }
  pusher.join();
  EXPECT_GE(newest, resumedAt) << "no fresh frame after the stall";
}

TEST(VideoStreaming, ClientsCanLeaveAndComeBackMidStream)
{
  const int w = 160, h = 120;
  TileStreamServer server(SmallServer());
  std::uint64_t f = 0;
  for (int round = 0; round < 3; ++round)
  {
    TileStreamClient client(ClientOf(server));
    ASSERT_TRUE(WaitForAccepted(server, std::uint64_t(round) + 1, 5s));
    ASSERT_TRUE(server.WaitForClients(1, 5s));
    for (int i = 0; i < 4; ++i, ++f)
    {
      auto rgba = RenderedLikeFrame(w, h, static_cast<int>(f));
      DecodedTile tile = PushAndReceive(server, client, rgba, w, h, f);
      ASSERT_TRUE(tile.Rgba) << "round " << round << " frame " << i;
      EXPECT_EQ(tile.KeyFrame, i == 0) << "a new client starts with an IDR";
      const double ssim = Ssim(rgba.data(), tile.Rgba->data(), w, h, w * 4);
      std::printf("round %d frame %d: SSIM %.5f\n", round, i, ssim);
      EXPECT_GT(ssim, 0.99); // measured 0.9964 (key frames) to 0.9987
    }
  }
  ExpectWrongPicturesFail(w, h, 11, 0.99,
    [&](const std::uint8_t* a, const std::uint8_t* b) { return Ssim(a, b, w, h, w * 4); },
    { "10% darker" });
  EXPECT_EQ(server.Counters().ConnectionsAccepted, 3u);
}

// Four servers, one tile each, one client assembling whole frames; the
// clients join at different times, so the first tiles are out of step.
TEST(VideoStreaming, FourTilesAssembleIntoTheWholeFrame)
{
  const int w = 320, h = 240;
  std::vector<std::unique_ptr<TileStreamServer>> servers;
  for (int t = 0; t < 4; ++t)
  {
    StreamServerOptions o = SmallServer();
    o.Tile = TileRect{ (t % 2) * w / 2, (t / 2) * h / 2, w / 2, h / 2 };
    o.TileIndex = t;
    o.TileCount = 4;
    servers.push_back(std::make_unique<TileStreamServer>(o));
  }
  std::vector<std::unique_ptr<TileStreamClient>> clients;
  std::uint64_t f = 0;
  std::vector<std::vector<std::uint8_t>> sources;
  auto pushAll = [&]
  {
    sources.push_back(RenderedLikeFrame(w, h, static_cast<int>(f)));
    for (auto& s : servers)
    {
      s->PushFrame(sources.back().data(), w, h, w * 4, f);
    }
    ++f;
  };
  for (int t = 0; t < 4; ++t)
  {
    clients.push_back(
      std::make_unique<TileStreamClient>(ClientOf(*servers[static_cast<std::size_t>(t)])));
    ASSERT_TRUE(servers[static_cast<std::size_t>(t)]->WaitForClients(1, 5s));
    pushAll(); // tiles of this frame reach only the clients connected so far
  }
  FrameAssembler assembler(4);
  std::vector<std::uint8_t> frame;
  int assembled = 0;
  for (int round = 0; round < 6; ++round)
  {
    pushAll();
    const std::uint64_t target = f - 1;
    for (auto& c : clients)
    {
      for (int tries = 0; tries < 50; ++tries)
      {
        auto tile = c->Next(200ms);
        if (tile)
        {
          const std::uint64_t number = tile->FrameNumber;
          assembler.Add(std::move(*tile));
          if (number == target)
          {
            break;
          }
        }
      }
    }
    auto ready = assembler.NewestComplete();
    ASSERT_TRUE(ready.has_value());
    EXPECT_EQ(*ready, target);
    int vw = 0, vh = 0;
    ASSERT_TRUE(assembler.Take(*ready, frame, vw, vh));
    EXPECT_EQ(vw, w);
    EXPECT_EQ(vh, h);
    const double ssim = Ssim(sources[*ready].data(), frame.data(), w, h, w * 4);
    std::printf("assembled frame %d: SSIM %.5f\n", static_cast<int>(*ready), ssim);
    EXPECT_GT(ssim, 0.996); // measured 0.9987-0.9988
    ++assembled;
  }
  ExpectWrongPicturesFail(w, h, static_cast<int>(f) - 1, 0.996,
    [&](const std::uint8_t* a, const std::uint8_t* b) { return Ssim(a, b, w, h, w * 4); },
    { "10% darker" });
  EXPECT_EQ(assembled, 6);
  EXPECT_GT(assembler.TilesDropped(), 0u) << "the early, incomplete frames were dropped";
}

// The delay stage exists only when asked for (one more thread), and then
// holds every frame back by at least delay - jitter. No wall-time bounds
// (issue 22): what "off costs nothing" means is that no stage exists, and
// the schedule itself is checked on given clocks.
TEST(VideoStreaming, SimulatedDelayCostsNothingWhenOff)
{
  const int w = 160, h = 120;
  auto measure = [&](NetworkDelaySettings delay, int& threads)
  {
    StreamServerOptions o = SmallServer();
    o.Delay = delay;
    TileStreamServer server(o);
    const int base = ThreadCount();
    TileStreamClient client(ClientOf(server));
    EXPECT_TRUE(server.WaitForClients(1, 5s));
    std::this_thread::sleep_for(100ms);
    threads = ThreadCount() - base;
    for (std::uint64_t f = 0; f < 8; ++f)
    {
      auto rgba = RenderedLikeFrame(w, h, static_cast<int>(f));
      PushAndReceive(server, client, rgba, w, h, f);
    }
    return client.GetStatistics().Median("server.queue_send");
  };
  int threadsOff = 0, threadsOn = 0;
  const double off = measure({}, threadsOff);
  const double on = measure({ 40, 10, 7 }, threadsOn);
  EXPECT_EQ(threadsOn, threadsOff + 1);
  // The frames waited for the delay (a floor, which no slow machine can
  // break); the off pipeline's figure is printed, never bounded.
  EXPECT_GT(on, 28.0) << "off: " << off << " ms"; // 30 ms less the clocks' granularity
  // The schedule: each frame due delay +- jitter after it is ready, never
  // before the previous one (TCP keeps the order).
  NetworkDelay delay({ 40, 10, 7 });
  std::int64_t last = 0;
  for (std::int64_t k = 0; k < 200; ++k)
  {
    const std::int64_t ready = k * 5'000'000; // a frame every 5 ms: faster than the delay's spread
    const std::int64_t due = delay.DueNs(ready);
    EXPECT_GE(due, ready + 30'000'000) << k;
    EXPECT_GE(due, last) << k;
    EXPECT_LE(due, std::max(last, ready + 50'000'000)) << k;
    last = due;
  }
}

TEST(VideoStreaming, AssemblerRefusesForeignTiles)
{
  FrameAssembler assembler(2);
  DecodedTile tile;
  tile.Config.TileIndex = 2;
  tile.Config.TileCount = 2;
  EXPECT_THROW(assembler.Add(tile), std::invalid_argument);
}

// An unbalanced renderer: cost 1 per pixel plus 30 in a disk near a corner.
TEST(VideoStreaming, TilingTunerBalancesAnUnevenRenderer)
{
  const int w = 960, h = 540;
  auto cost = [&](const TileRect& r)
  {
    double sum = 0;
    for (int j = r.Y; j < r.Y + r.Height; j += 2)
    {
      for (int i = r.X; i < r.X + r.Width; i += 2)
      {
        const double dx = i - 0.2 * w, dy = j - 0.25 * h;
        sum += 1 + (dx * dx + dy * dy < 120.0 * 120.0 ? 30 : 0);
      }
    }
    return sum;
  };
  TilingAutoTuner tuner(w, h, 2, 4);
  auto slowest = [&]
  {
    double worst = 0;
    for (const TileRect& r : tuner.Tiles())
    {
      worst = std::max(worst, cost(r));
    }
    return worst;
  };
  const double regular = slowest();
  int steps = 0;
  while (steps < 500)
  {
    std::vector<double> times;
    for (const TileRect& r : tuner.Tiles())
    {
      times.push_back(cost(r));
    }
    ++steps;
    if (!tuner.Update(times))
    {
      break;
    }
  }
  EXPECT_TRUE(tuner.Converged());
  EXPECT_LT(steps, 500);
  const double tuned = slowest();
  EXPECT_LT(tuned, 0.6 * regular) << "regular " << regular << " tuned " << tuned;
  long area = 0;
  for (const TileRect& r : tuner.Tiles())
  {
    EXPECT_GE(r.Width, 16);
    EXPECT_GE(r.Height, 16);
    area += static_cast<long>(r.Width) * r.Height;
  }
  EXPECT_EQ(area, static_cast<long>(w) * h);
}

// The server sums its connections' counters (gone and open) and a client
// session its clients' with operator+=: every counter counts.
TEST(VideoStreaming, CountersSumEveryCounter)
{
  raysuite::testing::ExpectSumAddsEveryCounter<ConnectionCounters>();
  raysuite::testing::ExpectSumAddsEveryCounter<ClientCounters>();
}
