// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkVideoStreamServer
 * @brief Streams a render view as H.264/HEVC to RaySuite's native client and
 * to a browser, one tile per rank (sort-first, thesis 6.4).
 *
 * Lives where the view renders (pvbatch, or pvserver's ranks). Each rank runs
 * one tile server: rank r listens on Port + r (or any free port when Port is
 * 0), streams its tile of the view and serves the browser page. Push() is
 * collective: each rank takes its own tile's composited pixels from IceT
 * (vtkVideoTileCompositePass, see CompositorTiles) and streams it; where
 * IceT cannot give tiles, rank 0 reads the whole rendered view and
 * broadcasts it, and every rank streams its part. Mouse input from clients
 * is collected on rank 0 and turned into camera moves (rotate, pan, zoom)
 * that the caller applies to the view's camera (so it works in
 * client-server too, where the client owns the camera): see the
 * raysuite_video Python module.
 */
#ifndef vtkVideoStreamServer_h
#define vtkVideoStreamServer_h

#include "RaySuiteVideoDeliveryModule.h"
#include "vtkObject.h"
#include "vtkWeakPointer.h"

#include <memory>
#include <string>

class vtkPVRenderView;

class RAYSUITEVIDEODELIVERY_EXPORT vtkVideoStreamServer : public vtkObject
{
public:
  static vtkVideoStreamServer* New();
  vtkTypeMacro(vtkVideoStreamServer, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void SetView(vtkObject* view);

  ///@{ Settings, read by Start().
  vtkSetStringMacro(Address);
  vtkGetStringMacro(Address);
  vtkSetMacro(Port, int);
  vtkGetMacro(Port, int);
  vtkSetStringMacro(Token);
  /// On (the default), an empty Token is replaced at Start by a random one
  /// (128 bits, see GetActualToken). Off: no token, allowed on loopback only.
  vtkSetMacro(RequireToken, int);
  vtkGetMacro(RequireToken, int);
  /// The encoder's and the network delay's knobs take their defaults from
  /// the core's EncoderSettings and NetworkDelaySettings.
  vtkSetStringMacro(Codec);
  vtkGetStringMacro(Codec);
  vtkSetMacro(BitRate, double); // Mb/s
  vtkGetMacro(BitRate, double);
  vtkSetMacro(FrameRate, int);
  vtkGetMacro(FrameRate, int);
  vtkSetStringMacro(Preset);
  vtkGetStringMacro(Preset);
  vtkSetStringMacro(Encoder);
  vtkSetStringMacro(WebRoot);
  vtkSetMacro(TilePerRank, int);
  vtkGetMacro(TilePerRank, int);
  vtkSetMacro(DelayMs, double);
  vtkGetMacro(DelayMs, double);
  vtkSetMacro(JitterMs, double);
  vtkGetMacro(JitterMs, double);
  vtkSetStringMacro(ConnectionFile);
  ///@}

  /// With a tile per rank: move the tile borders so that every rank's
  /// encoder takes the same time per frame (thesis 6.5.3, TilingAutoTuner:
  /// row heights, then columns per row, every 15 pushes, best tiling kept).
  vtkSetMacro(BalanceTiles, int);
  vtkGetMacro(BalanceTiles, int);
  /// The tiles now streamed, "x y width height" per rank, ";" between them.
  const char* GetTileLayout();

  /// With a tile per rank over several ranks: on (the default), the
  /// compositor (IceT) composites each rank's tile straight onto that rank,
  /// which grabs and encodes it; no rank receives or holds the whole frame.
  /// Where the compositor cannot (not IceT, ParaView's tile-display mode, a
  /// view too small for the tiles, an image processing pass), the stream
  /// warns once and rank 0 broadcasts the whole frame, as with it off.
  vtkSetMacro(CompositorTiles, int);
  vtkGetMacro(CompositorTiles, int);
  /// Each rank's delivery counters as of the last Push (rank 0), JSON: one
  /// object per rank with its tile, frames streamed as a tile from the
  /// compositor and as a broadcast whole frame, pixels taken from the
  /// compositor, picture bytes received from other ranks, bytes IceT sent
  /// compositing, frames encoded and their encode time, peak memory.
  const char* GetRankCounters();

  /// Starts the tile servers (collective). Writes ConnectionFile (rank 0).
  void Start();
  /// Stops them (collective); clients see "Bye".
  void Stop();
  /// Streams the view's last rendered picture (collective).
  void Push();
  /// Moves rank 0's pending input into GetInteraction (not collective).
  void TakeInteraction();
  /// Rotate azimuth, elevation (degrees), pan x, y (view fractions), zoom
  /// factor and the number of input events, as taken by TakeInteraction.
  double* GetInteraction() VTK_SIZEHINT(6);
  /// Rank 0's port (0 before Start).
  int GetActualPort();
  /// The token clients must present ("" before Start, or when opted out).
  const char* GetActualToken();
  /// Rank 0's browser page with the token: http://host:port/?token=...
  const char* GetUrl();
  /// Frames pushed, encoded, unchanged (skipped), dropped; bytes sent;
  /// clients (totals over ranks, as of the last Push).
  vtkIdType* GetCounters() VTK_SIZEHINT(6);
  /// The encoder the newest client got on rank 0 ("" before any frame).
  const char* GetEncoderName();

protected:
  vtkVideoStreamServer();
  ~vtkVideoStreamServer() override;

private:
  vtkVideoStreamServer(const vtkVideoStreamServer&) = delete;
  void operator=(const vtkVideoStreamServer&) = delete;
  void CountRender();
  // Rank 0: the view's last rendered picture into Internal->Picture.
  void CapturePicture();
  // Tiles for a new view size, or one tuning step (collective).
  void LayOutTiles(int width, int height);
  void BalanceStep();
  // Sort-first delivery over several ranks (collective): the compositor's
  // pass installed at Start, each rank's tile taken from it, or today's
  // broadcast of rank 0's whole picture where it cannot.
  void StartTileDelivery();
  void RefuseTiles(const std::string& why);
  void PushTiles();
  int TakeLastRender();
  bool CaptureTile();
  void BroadcastPicture();
  void GatherCounters(int tiledFrames, int broadcastFrames);
  void ServerCountersInto(vtkIdType* local);

  struct Internals;
  std::unique_ptr<Internals> Internal;
  vtkWeakPointer<vtkPVRenderView> View;
  char* Address = nullptr;
  int Port = 0;
  char* Token = nullptr;
  int RequireToken = 1;
  std::string ActualToken;
  std::string Url;
  char* Codec = nullptr;
  double BitRate;
  int FrameRate;
  char* Preset = nullptr;
  char* Encoder = nullptr;
  char* WebRoot = nullptr;
  int TilePerRank = 1;
  int BalanceTiles = 0;
  int CompositorTiles = 1;
  std::string RankCountersText;
  double DelayMs;
  double JitterMs;
  char* ConnectionFile = nullptr;
  double Interaction[6] = {};
  vtkIdType Counters[6] = {};
  std::string EncoderName;
  std::string TileLayout;
};

#endif
