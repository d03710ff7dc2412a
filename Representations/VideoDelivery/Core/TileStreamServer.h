#pragma once
// Streams one tile of a rendered view to every client that connects
// (native client over TCP, browser over WebSocket on the same port).
// The renderer calls PushFrame after each frame; it never blocks on a client.
// Listens on loopback unless told otherwise, and then requires a token.
#include "GrabbedTile.h"
#include "NetworkDelay.h"
#include "OriginPolicy.h"
#include "PixelConverter.h"
#include "RefusalLog.h"
#include "ServerConnection.h"
#include "StageStatistics.h"
#include "StreamProtocol.h"
#include "TcpSocket.h"
#include "VideoCodec.h"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace raysuite::video
{

struct TileRect
{
  int X = 0, Y = 0, Width = 0, Height = 0; // width 0: the whole view
};

struct StreamServerOptions
{
  std::string Address = "127.0.0.1";
  int Port = 0; // 0: any free port (see GetPort())
  /// Required of every client when non-empty; mandatory off loopback. The
  /// entry points (stream_view, VideoStreamServer, the test server) fill it
  /// with GenerateToken() unless the user opts out on loopback.
  std::string Token;
  EncoderSettings Encoder; // width/height come from the tile
  TileRect Tile;
  int TileIndex = 0, TileCount = 1;
  std::size_t QueueFrames = 2;
  std::size_t FrameLimit = 64u << 20;
  std::chrono::milliseconds SendTimeout{ 30000 };
  /// One deadline for a client's whole handshake (a browser's HTTP request
  /// header, then the Hello), however slowly its bytes trickle.
  std::chrono::milliseconds HandshakeTimeout{ 5000 };
  /// Connections not yet past their Hello (each holds a thread); more are
  /// closed at once.
  int MaximumPendingHandshakes = 16;
  /// Clients streaming at once (each holds four threads and an encoder).
  int MaximumClients = 64;
  /// Names besides the bound address (and loopback names on a loopback
  /// bind) that browsers may use in Host and Origin: a proxy, an FQDN.
  std::vector<std::string> AllowedHosts;
  NetworkDelaySettings Delay;
  /// Folder with the browser page (index.html, ...); empty: no web clients.
  std::string WebRoot;
  /// Connections coming and going, refused clients.
  std::function<void(const std::string&)> Log;
  /// Problems an operator should see: a hardware encoder that did not open.
  std::function<void(const std::string&)> Warn;
};

/// The connections' counters summed (those gone and those open), and the server's own.
struct ServerCounters : ConnectionCounters
{
  std::uint64_t FramesGrabbed = 0;
  std::uint64_t ConnectionsAccepted = 0;
  std::uint64_t ConnectionsRefused = 0;
  int Clients = 0;
};

class TileStreamServer
{
public:
  explicit TileStreamServer(StreamServerOptions options);
  ~TileStreamServer();
  TileStreamServer(const TileStreamServer&) = delete;
  TileStreamServer& operator=(const TileStreamServer&) = delete;

  int GetPort() const { return Port; }

  /// Grabs this server's tile out of a whole rendered view (packed RGBA, top
  /// row first), converted to I420 on the caller's thread (0.4 ms at
  /// 1080p), and hands it to every client's pipeline. Never blocks on a
  /// client; does nothing while there is none.
  void PushFrame(const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride,
    std::uint64_t frameNumber);
  /// The same for a rank that holds only its tile (sort-first delivery):
  /// `tileRgba` is that tile's pixels (packed RGBA, top row first), `tile`
  /// where it lies in the viewWidth x viewHeight view; the server's own tile
  /// (SetTile) is not used.
  void PushTile(const std::uint8_t* tileRgba, int rowStride, const TileRect& tile, int viewWidth,
    int viewHeight, std::uint64_t frameNumber);
  /// Input events from all clients since the last call, oldest first.
  std::vector<InputEventMessage> TakeInputEvents();
  /// Waits up to `timeout` for at least `count` clients.
  bool WaitForClients(int count, std::chrono::milliseconds timeout);
  ServerCounters Counters() const;
  StageStatistics& GetStatistics() { return Statistics; }
  /// The encoder the newest client's pipeline opened ("" before any frame).
  std::string EncoderName() const;
  void SetTile(const TileRect& tile);

private:
  // PushFrame's and PushTile's grab: `given` null takes Options.Tile out of a whole view.
  void Push(const std::uint8_t* rgba, int viewWidth, int viewHeight, int rowStride,
    std::uint64_t frameNumber, const TileRect* given);
  void AcceptLoop();
  void Handshake(TcpSocket socket);
  std::unique_ptr<StreamTransport> OpenTransport(
    TcpSocket socket, Deadline deadline, const std::function<void(const std::string&)>& refuse);
  // A place among the clients, or false when they are at the maximum.
  bool ReserveClient();
  void Admit(std::unique_ptr<StreamTransport> transport, const HelloMessage& hello);
  void Log(const std::string& text) const;

  StreamServerOptions Options;
  TcpSocket Listener;
  int Port = 0;
  std::unique_ptr<OriginPolicy> Policy;
  RefusalLog Refusals;
  std::atomic<bool> Stopping{ false };
  std::thread Acceptor;

  mutable std::mutex Mutex;
  std::vector<std::unique_ptr<ServerConnection>> Connections;
  struct PendingHandshake
  {
    std::thread Thread;
    std::shared_ptr<std::atomic<bool>> Done;
  };
  std::vector<PendingHandshake> Handshakes;
  int Admitting = 0;         // clients past their Hello, not yet in Connections
  ConnectionCounters Closed; // totals of connections already gone
  ServerCounters Totals;
  std::vector<InputEventMessage> Events;
  std::condition_variable ClientsChanged;

  std::mutex GrabMutex;
  std::unique_ptr<PixelConverter> Converter;
  std::shared_ptr<GrabbedTile> Previous;
  std::vector<std::shared_ptr<GrabbedTile>> Pool;
  std::uint64_t ContentVersion = 0;
  StageStatistics Statistics;
};

/// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& address);

} // namespace raysuite::video
