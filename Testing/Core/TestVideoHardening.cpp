// The stream server and the native client against hostile peers (issue 27):
// foreign Origin and Host headers, pre-auth announcements of big messages,
// trickled handshakes, floods of handshakes and clients, and servers that
// lie about their sizes.
#include "OriginPolicy.h"
#include "PixelConverter.h"
#include "RefusalLog.h"
#include "StreamToken.h"
#include "TileStreamClient.h"
#include "TileStreamServer.h"
#include "VideoEncoder.h"
#include "VideoFixtures.h"
#include "WebSocketTransport.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <sys/stat.h>
#include <thread>

extern "C"
{
#include <libavutil/pixfmt.h>
}

using namespace raysuite::video;
using namespace std::chrono_literals;
using namespace raysuite::video::testing;

namespace
{

StreamServerOptions QuietServer(LogCollector& log)
{
  StreamServerOptions o = SmallServer();
  o.Log = log.Sink();
  return o;
}

std::vector<std::uint8_t> Header(MessageType type, std::uint32_t length)
{
  std::vector<std::uint8_t> header(HeaderBytes);
  const std::uint32_t magic = ProtocolMagic;
  const std::uint16_t version = ProtocolVersion, kind = static_cast<std::uint16_t>(type);
  std::memcpy(header.data(), &magic, 4);
  std::memcpy(header.data() + 4, &version, 2);
  std::memcpy(header.data() + 6, &kind, 2);
  std::memcpy(header.data() + 8, &length, 4);
  return header;
}

// A client's WebSocket binary frame (masked, as RFC 6455 wants).
std::vector<std::uint8_t> MaskedFrame(const std::vector<std::uint8_t>& payload)
{
  std::vector<std::uint8_t> frame{ 0x82 };
  if (payload.size() < 126)
  {
    frame.push_back(static_cast<std::uint8_t>(0x80 | payload.size()));
  }
  else
  {
    frame.insert(frame.end(),
      { 0x80 | 126, static_cast<std::uint8_t>(payload.size() >> 8),
        static_cast<std::uint8_t>(payload.size()) });
  }
  const std::uint8_t mask[4] = { 0x12, 0x34, 0x56, 0x78 };
  frame.insert(frame.end(), mask, mask + 4);
  for (std::size_t i = 0; i < payload.size(); ++i)
  {
    frame.push_back(payload[i] ^ mask[i & 3]);
  }
  return frame;
}

std::string Upgrade(int port, const std::string& host, const std::string& origin)
{
  std::string request = "GET /stream HTTP/1.1\r\nHost: " + host + ":" + std::to_string(port) +
    "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: "
    "dGhlIHNhbXBsZSBub25jZQ==\r\n"
    "Sec-WebSocket-Version: 13\r\n";
  if (!origin.empty())
  {
    request += "Origin: " + origin + "\r\n";
  }
  return request + "\r\n";
}

// The HTTP status line the server answers `request` with.
std::string StatusOf(int port, const std::string& request, TcpSocket* keep = nullptr)
{
  TcpSocket socket = TcpSocket::Connect("127.0.0.1", port, 2000ms);
  socket.SendAll(request.data(), request.size(), 1000ms);
  std::string reply;
  char buffer[512];
  try
  {
    while (reply.find("\r\n") == std::string::npos)
    {
      const std::size_t got = socket.Receive(buffer, sizeof(buffer), 3000ms);
      if (got == 0)
      {
        break;
      }
      reply.append(buffer, got);
    }
  }
  catch (const ConnectionClosed&)
  {
  }
  if (keep)
  {
    *keep = std::move(socket);
  }
  return reply.substr(0, reply.find("\r\n"));
}

// Whether the server closes `socket` within `within` (reads and drops what it sends).
bool ClosedWithin(TcpSocket& socket, std::chrono::milliseconds within)
{
  const auto end = std::chrono::steady_clock::now() + within;
  char buffer[4096];
  try
  {
    while (std::chrono::steady_clock::now() < end)
    {
      socket.Receive(buffer, sizeof(buffer), 50ms);
    }
  }
  catch (const ConnectionClosed&)
  {
    return true;
  }
  return false;
}

// One key frame of a w x h picture, as a server would send it.
std::vector<std::uint8_t> EncodedKeyFrame(int w, int h)
{
  EncoderSettings settings;
  settings.Width = w;
  settings.Height = h;
  settings.BitRate = 1'000'000;
  settings.Threads = 1;
  settings.Encoder = "libx264";
  VideoEncoder encoder(settings);
  PixelConverter toYuv(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P, 1);
  auto rgba = RenderedLikeFrame(w, h, 0);
  return encoder.Encode(*toYuv.Convert(*WrapRgba(rgba.data(), w, h, w * 4)), true).Data;
}

// A server that lies about sizes: accepts one client, announces `config`,
// then sends one key frame `picture`.
class LyingServer
{
public:
  LyingServer(ConfigMessage config, std::vector<std::uint8_t> picture)
    : Listener(TcpSocket::Listen("127.0.0.1", 0))
  {
    Thread = std::thread(
      [this, config, picture]
      {
        TcpSocket client = Listener.Accept(5000ms);
        if (!client.Valid())
        {
          return;
        }
        TcpTransport transport(std::move(client), 64u << 20);
        Message hello;
        std::string error;
        transport.Receive(hello, error, 5000ms);
        transport.Send(
          Frame(MessageType::Stats, StatsMessage{ { { "accepted", 1 } } }.Encode()), 1000ms);
        transport.Send(Frame(MessageType::Config, config.Encode()), 1000ms);
        TileFrameMessage tile;
        tile.Flags = KeyFrame;
        tile.Data = picture;
        transport.Send(Frame(MessageType::TileFrame, tile.Encode()), 1000ms);
        Message ignored;
        try
        {
          transport.Receive(ignored, error, 3000ms); // until the client leaves
        }
        catch (const std::exception&)
        {
        }
      });
  }
  ~LyingServer() { Thread.join(); }
  int Port() const { return Listener.LocalPort(); }

private:
  TcpSocket Listener;
  std::thread Thread;
};

// The lying server's stream ends on the client with `reason`, and the
// client's memory grew by less than `ceiling` (what it was told to allocate).
void ExpectRefused(const ConfigMessage& config, const std::string& reason, std::size_t ceiling)
{
  const std::size_t before = ResidentBytes();
  LyingServer server(config, EncodedKeyFrame(320, 180));
  StreamClientOptions options;
  options.Port = server.Port();
  options.Decoder = "h264";
  options.DecoderThreads = 1;
  TileStreamClient client(options);
  for (int tries = 0; tries < 50 && client.Connected(); ++tries)
  {
    client.Next(100ms);
  }
  EXPECT_FALSE(client.Connected()) << "the client kept a stream of impossible sizes";
  EXPECT_NE(client.GetCloseReason().find(reason), std::string::npos) << client.GetCloseReason();
  EXPECT_LT(ResidentBytes(), before + ceiling) << "the client allocated for the announced size";
}

} // namespace

TEST(VideoHardening, OriginPolicyKnowsItsOwnNames)
{
  OriginPolicy loopback("127.0.0.1", 8765);
  std::string why;
  for (const char* host : { "127.0.0.1:8765", "localhost:8765", "LOCALHOST:8765", "[::1]:8765" })
  {
    EXPECT_TRUE(loopback.AcceptsHost(host, why)) << host << ": " << why;
  }
  for (const char* host :
    { "evil.example.com:8765", "127.0.0.1:8766", "127.0.0.1", "", "127.0.0.1:x" })
  {
    EXPECT_FALSE(loopback.AcceptsHost(host, why)) << host;
  }
  EXPECT_TRUE(loopback.AcceptsOrigin("", why)); // a native client
  EXPECT_TRUE(loopback.AcceptsOrigin("http://localhost:8765", why)) << why;
  for (const char* origin :
    { "http://evil.example.com", "http://evil.example.com:8765", "null", "https://127.0.0.1:8765",
      "http://127.0.0.1:80", "http://127.0.0.1.evil.example.com:8765" })
  {
    EXPECT_FALSE(loopback.AcceptsOrigin(origin, why)) << origin;
  }
  // Any interface: address literals are fine (rebinding needs a name), names are not.
  OriginPolicy any("0.0.0.0", 8765, { "viz.example.org" });
  EXPECT_TRUE(any.AcceptsHost("10.1.2.3:8765", why)) << why;
  EXPECT_TRUE(any.AcceptsHost("viz.example.org:8765", why)) << why;
  EXPECT_FALSE(any.AcceptsHost("evil.example.com:8765", why));
}

TEST(VideoHardening, HostileOriginWebSocketIsRefusedAndSameOriginAccepted)
{
  LogCollector log;
  TileStreamServer server(QuietServer(log));
  const int port = server.GetPort();
  EXPECT_EQ(StatusOf(port, Upgrade(port, "127.0.0.1", "http://evil.example.com")),
    "HTTP/1.1 403 Forbidden");
  EXPECT_TRUE(log.Contains("cross-site WebSocket"));
  // DNS rebinding: the attacker's name, now resolving to this address.
  EXPECT_EQ(StatusOf(port,
              Upgrade(port, "evil.example.com", "http://evil.example.com:" + std::to_string(port))),
    "HTTP/1.1 403 Forbidden");
  EXPECT_TRUE(log.Contains("DNS rebinding"));
  EXPECT_EQ(
    StatusOf(port, "GET / HTTP/1.1\r\nHost: evil.example.com:" + std::to_string(port) + "\r\n\r\n"),
    "HTTP/1.1 403 Forbidden");
  EXPECT_TRUE(Eventually([&] { return server.Counters().ConnectionsRefused >= 3u; }));
  EXPECT_EQ(server.Counters().ConnectionsRefused, 3u);
  EXPECT_EQ(server.Counters().Clients, 0);
  // The page's own origin gets the stream.
  TcpSocket browser;
  EXPECT_EQ(StatusOf(port, Upgrade(port, "localhost", "http://localhost:" + std::to_string(port)),
              &browser),
    "HTTP/1.1 101 Switching Protocols");
  const auto hello = MaskedFrame(Frame(MessageType::Hello, HelloMessage{ "", "page", 0 }.Encode()));
  browser.SendAll(hello.data(), hello.size(), 1000ms);
  EXPECT_TRUE(server.WaitForClients(1, 5s));
}

TEST(VideoHardening, ForeignOriginRefusalsAreLoggedOncePerQuietPeriod)
{
  LogCollector log;
  RefusalLog refusals(log.Sink(), 60s);
  for (int i = 0; i < 20; ++i)
  {
    refusals.Refuse("127.0.0.1:" + std::to_string(40000 + i),
      "Origin 'http://evil" + std::to_string(i) + "' refused");
  }
  refusals.Refuse("127.0.0.1:1", "wrong token");
  EXPECT_EQ(log.Count("Origin"), 1);
  EXPECT_EQ(log.Count("wrong token"), 1);
}

// Before a Hello only a Hello within its bound: the header alone closes the
// connection, and the transport holds no more than a Hello's size.
TEST(VideoHardening, PreAuthAnnouncementsAreRefusedBeforeTheirBody)
{
  TcpSocket listener = TcpSocket::Listen("127.0.0.1", 0);
  for (bool webSocket : { false, true })
  {
    TcpSocket peer = TcpSocket::Connect("127.0.0.1", listener.LocalPort(), 2000ms);
    TcpSocket accepted = listener.Accept(2000ms);
    std::unique_ptr<StreamTransport> transport;
    if (webSocket)
    {
      transport = std::make_unique<WebSocketTransport>(std::move(accepted), 64u << 20);
    }
    else
    {
      transport = std::make_unique<TcpTransport>(std::move(accepted), 64u << 20);
    }
    transport->Allow({ MessageType::Hello });
    auto bytes = Header(MessageType::TileFrame, 60u << 20);
    bytes.resize(60000, 0x55); // the body begins
    if (webSocket)
    {
      bytes = MaskedFrame(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + HeaderBytes));
    }
    std::thread sender([&] { peer.SendAll(bytes.data(), bytes.size(), 2000ms); });
    Message message;
    std::string error;
    EXPECT_EQ(transport->Receive(message, error, 2000ms), MessageReader::Status::Error);
    EXPECT_NE(error.find("TileFrame where only Hello may come"), std::string::npos) << error;
    EXPECT_LE(transport->Buffered(), 2048u) << (webSocket ? "websocket" : "tcp");
    transport->Shutdown();
    sender.join();
  }
}

TEST(VideoHardening, ServerClosesNonHelloAndOversizedHelloAtTheirHeader)
{
  LogCollector log;
  TileStreamServer server(QuietServer(log));
  const std::size_t before = ResidentBytes();
  std::vector<TcpSocket> attackers;
  for (auto header : { Header(MessageType::TileFrame, 64u << 20), Header(MessageType::Hello, 4096),
         Header(MessageType::Stats, 16000) })
  {
    attackers.push_back(TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms));
    attackers.back().SendAll(header.data(), header.size(), 1000ms);
  }
  for (auto& socket : attackers)
  {
    EXPECT_TRUE(ClosedWithin(socket, 3000ms))
      << "the server kept a connection that announced a non-Hello";
  }
  EXPECT_TRUE(log.Contains("TileFrame where only Hello may come"));
  EXPECT_TRUE(log.Contains("Hello of 4096 bytes exceeds the bound"));
  EXPECT_TRUE(log.Contains("Stats where only Hello may come"));
  EXPECT_LT(ResidentBytes(), before + (16u << 20));
  // After a Hello, a server-to-client type is refused too.
  TcpSocket client = TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms);
  auto bytes = Frame(MessageType::Hello, HelloMessage{ "", "then a tile", 0 }.Encode());
  const auto tile = Header(MessageType::TileFrame, 1u << 20);
  bytes.insert(bytes.end(), tile.begin(), tile.end());
  client.SendAll(bytes.data(), bytes.size(), 1000ms);
  EXPECT_TRUE(ClosedWithin(client, 3000ms));
  EXPECT_TRUE(log.Contains("TileFrame where only"));
}

// One deadline for the whole handshake: a Hello (or an HTTP request header)
// trickled a byte at a time is dropped when it passes, however fresh each
// byte is.
TEST(VideoHardening, TrickledHandshakesAreDroppedAtTheDeadline)
{
  LogCollector log;
  StreamServerOptions options = QuietServer(log);
  options.HandshakeTimeout = 1000ms;
  TileStreamServer server(options);
  const auto hello = Frame(MessageType::Hello, HelloMessage{ "", "slow", 0 }.Encode());
  const std::string request = Upgrade(server.GetPort(), "127.0.0.1", "");
  for (const std::string& bytes : { std::string(hello.begin(), hello.end()), request })
  {
    TcpSocket socket = TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms);
    const auto start = std::chrono::steady_clock::now();
    bool closed = false;
    for (std::size_t i = 0; i + 1 < bytes.size() && !closed; ++i)
    {
      try
      {
        socket.SendAll(&bytes[i], 1, 1000ms);
      }
      catch (const std::exception&)
      {
        closed = true;
        break;
      }
      closed = ClosedWithin(socket, 300ms); // a byte every 300 ms
    }
    EXPECT_TRUE(closed) << "a trickled handshake outlived its deadline";
    EXPECT_LT(std::chrono::steady_clock::now() - start, 4s); // liveness only: the deadline is 1 s
  }
  EXPECT_TRUE(log.Contains("no Hello within the handshake deadline"));
  EXPECT_TRUE(log.Contains("HTTP request header not complete within the handshake deadline"));
  EXPECT_EQ(server.Counters().Clients, 0);
}

TEST(VideoHardening, PendingHandshakesAndClientsAreBounded)
{
  LogCollector log;
  StreamServerOptions options = QuietServer(log);
  options.MaximumPendingHandshakes = 2;
  options.MaximumClients = 1;
  options.HandshakeTimeout = 3000ms;
  TileStreamServer server(options);
  std::vector<TcpSocket> silent;
  for (int i = 0; i < 2; ++i)
  {
    silent.push_back(TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms));
  }
  std::this_thread::sleep_for(500ms); // the acceptor took both
  TcpSocket third = TcpSocket::Connect("127.0.0.1", server.GetPort(), 2000ms);
  EXPECT_TRUE(ClosedWithin(third, 2000ms)) << "a third pending handshake was kept";
  EXPECT_TRUE(log.Contains("too many pending handshakes (2)"));
  silent.clear(); // their handshakes end; places free up
  std::this_thread::sleep_for(300ms);
  StreamClientOptions first;
  first.Port = server.GetPort();
  TileStreamClient one(first);
  ASSERT_TRUE(server.WaitForClients(1, 5s));
  try
  {
    TileStreamClient two(first);
    ADD_FAILURE() << "a second client was accepted with room for one";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("too many clients"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(log.Contains("too many clients (1)"));
  EXPECT_GE(server.Counters().ConnectionsRefused, 2u);
}

// Item 7 of issue 27: a 16384x16384 view with a 320x180 key frame grew the
// client to 3.1 GB. Now the view's bound refuses it before any allocation,
// and within the bound a picture much smaller than its tile is refused
// before the tile's RGBA buffer (64 MB at 4096x4096) is allocated.
TEST(VideoHardening, NativeClientRefusesSizesBeyondItsBoundsBeforeAllocating)
{
  ConfigMessage huge;
  huge.ViewWidth = huge.ViewHeight = huge.TileWidth = huge.TileHeight = 16384;
  ExpectRefused(huge, "16384x16384 exceeds this client's bound", 40u << 20);
  ConfigMessage big;
  big.ViewWidth = big.ViewHeight = big.TileWidth = big.TileHeight = 4096;
  ExpectRefused(big, "320x180 picture does not match its 4096x4096 tile", 40u << 20);
}

// A token by default (issue 27): 128 random bits as hex, never the same
// twice; tokens that would break the URL or the JSON are refused; the
// connection file hands servers, token and URL to the client, readable by
// its owner only.
TEST(VideoHardening, TokensAreRandomAndTheConnectionFileCarriesThem)
{
  std::set<std::string> drawn;
  for (int i = 0; i < 64; ++i)
  {
    const std::string token = GenerateToken();
    ASSERT_EQ(token.size(), 32u);
    EXPECT_EQ(token.find_first_not_of("0123456789abcdef"), std::string::npos) << token;
    EXPECT_TRUE(IsUsableToken(token));
    drawn.insert(token);
  }
  EXPECT_EQ(drawn.size(), 64u);
  for (const std::string& bad :
    std::vector<std::string>{ "", "a b", "a&b", "x\"y", "50%", "#frag", std::string(257, 'a') })
  {
    EXPECT_FALSE(IsUsableToken(bad)) << bad;
  }
  StreamServerOptions odd = SmallServer();
  odd.Token = "a&b";
  EXPECT_THROW(TileStreamServer{ odd }, std::invalid_argument);

  EXPECT_EQ(StreamUrl("127.0.0.1", 8765, "abc"), "http://127.0.0.1:8765/?token=abc");
  EXPECT_EQ(StreamUrl("0.0.0.0", 8765, ""), "http://127.0.0.1:8765/");
  EXPECT_EQ(StreamUrl("::1", 1, "t"), "http://[::1]:1/?token=t");

  const std::filesystem::path path =
    std::filesystem::temp_directory_path() / ("raysuite-connection-" + GenerateToken() + ".json");
  ConnectionInfo info;
  info.Tiles = 2;
  info.Servers = { "127.0.0.1:5000", "127.0.0.1:5001" };
  info.Token = GenerateToken();
  info.Url = StreamUrl("127.0.0.1", 5000, info.Token);
  {
    std::ofstream before(path);
    before << "an older, world-readable file";
  }
  std::filesystem::permissions(path, std::filesystem::perms::all);
  WriteConnectionFile(path.string(), info);
  struct stat status
  {
  };
  ASSERT_EQ(::stat(path.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0600u) << "the token is a secret: owner only";
  const ConnectionInfo read = ReadConnectionFile(path.string());
  EXPECT_EQ(read.Tiles, 2);
  EXPECT_EQ(read.Servers, info.Servers);
  EXPECT_EQ(read.Token, info.Token);
  EXPECT_EQ(read.Url, info.Url);
  std::filesystem::remove(path);
  EXPECT_THROW(ReadConnectionFile(path.string()), std::runtime_error);
}
