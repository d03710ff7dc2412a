// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVideoStreamServer.h"

#include "CompositorTiles.h"
#include "DeliveryCounters.h"
#include "Premultiplied.h"
#include "StreamToken.h"
#include "TileStreamServer.h"
#include "TilingAutoTuner.h"

#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkLogger.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPVSynchronizedRenderer.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSynchronizedRenderers.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVideoTileCompositePass.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace raysuite::video;

struct vtkVideoStreamServer::Internals
{
  std::unique_ptr<TileStreamServer> Server;
  vtkMTimeType StartedAt = 0;
  std::uint64_t Frame = 0;
  std::vector<unsigned char> Picture; // top row first
  int PictureSize[2] = { 0, 0 };
  // Renders of the view's window, and the render the picture is from: a push
  // without a render in between streams the same picture again.
  unsigned long Renders = 0, PictureRender = 0;
  vtkWeakPointer<vtkRenderWindow> Observed;
  unsigned long ObserverTag = 0;
  int TileIndex = 0, TileCount = 1;
  int LastWidth = 0, LastHeight = 0;
  std::vector<TileRect> Tiles; // every rank's, the same on all ranks
  // Sort-first delivery: the compositor's pass that hands each rank its own
  // tile, whether the held Picture is that tile (PictureTile in the view)
  // or the whole view, and whether the compositor refused (said once, then
  // every rank gets the whole frame from rank 0 until the next Start).
  vtkWeakPointer<vtkVideoTileCompositePass> Pass;
  bool PictureTiled = false;
  TileRect PictureTile;
  bool Refused = false;
  DeliveryCounters Delivery;                  // this rank's, since Start
  std::vector<DeliveryCounters> RankDelivery; // every rank's, on rank 0
  std::vector<std::string> RankTiles;
  // Tile balancing: the tuner and the encoder time already weighed.
  std::unique_ptr<TilingAutoTuner> Tuner;
  int PushesSinceBalance = 0;
  std::uint64_t FramesMark = 0, EncodeNsMark = 0;
  // After a new layout every encoder starts a new stream with an IDR: the
  // next window only settles, the one after it is weighed.
  bool Settling = false;
  // Input taken from the clients, folded into camera moves until taken.
  double Pending[6] = {};
  float LastX = 0, LastY = 0;
  bool Dragging = false;
  // Warnings of the pipeline threads, shown from the main thread: in a
  // pvserver the output window forwards to the client over ParaView's own
  // socket, which a second thread writing to would corrupt.
  std::mutex WarningMutex;
  std::vector<std::string> Warnings;
  std::set<std::string> Shown; // each warning once (every client's encoder would repeat it)

  void ShowWarnings()
  {
    std::vector<std::string> shown;
    {
      std::lock_guard<std::mutex> lock(this->WarningMutex);
      shown.swap(this->Warnings);
    }
    for (const std::string& w : shown)
    {
      if (this->Shown.insert(w).second)
      {
        vtkGenericWarningMacro(<< w);
      }
    }
  }
};

vtkStandardNewMacro(vtkVideoStreamServer);

namespace
{
vtkMultiProcessController* Controller()
{
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  return c && c->GetNumberOfProcesses() > 1 ? c : nullptr;
}

int Rank()
{
  vtkMultiProcessController* c = Controller();
  return c ? c->GetLocalProcessId() : 0;
}

// rows x columns, as square as the rank count allows (2: 1x2, 4: 2x2, 6: 2x3).
void Layout(int count, int& rows, int& columns)
{
  rows = static_cast<int>(std::floor(std::sqrt(static_cast<double>(count))));
  while (rows > 1 && count % rows)
  {
    --rows;
  }
  columns = count / rows;
}

TileRect TileOf(int index, int count, int width, int height)
{
  int rows = 1, columns = 1;
  Layout(count, rows, columns);
  const int r = index / columns, c = index % columns;
  TileRect t;
  t.X = c * width / columns;
  t.Width = (c + 1) * width / columns - t.X;
  t.Y = r * height / rows;
  t.Height = (r + 1) * height / rows - t.Y;
  return t;
}

// Whether the tuner's smallest tiles (16 pixels) fit the view: smaller views
// keep the regular tiling.
bool TunerFits(int count, int width, int height)
{
  int rows = 1, columns = 1;
  Layout(count, rows, columns);
  return width >= 16 * columns && height >= 16 * rows;
}

// The view's synchronizer and the parallel one's last composited picture are
// protected; pointers to them formed in derived classes are the way in.
struct ViewAccess : vtkPVRenderView
{
  static vtkPVSynchronizedRenderer* Synchronizer(vtkPVRenderView* view)
  {
    return view->*(&ViewAccess::SynchronizedRenderers);
  }
};
struct CaptureAccess : vtkSynchronizedRenderers
{
  static vtkSynchronizedRenderers::vtkRawImage& Capture(vtkSynchronizedRenderers* synchronizer)
  {
    return (synchronizer->*(&CaptureAccess::CaptureRenderedImage))();
  }
};

const char* Or(const char* value, const char* fallback)
{
  return value && *value ? value : fallback;
}
}

vtkVideoStreamServer::vtkVideoStreamServer()
  : Internal(new Internals)
{
  this->SetAddress("127.0.0.1");
  const EncoderSettings encoder;
  this->SetCodec(CodecName(encoder.Codec));
  this->SetPreset(encoder.Preset.c_str());
  this->BitRate = double(encoder.BitRate) / 1e6;
  this->FrameRate = encoder.FrameRate;
  const NetworkDelaySettings delay;
  this->DelayMs = delay.DelayMs;
  this->JitterMs = delay.JitterMs;
}

vtkVideoStreamServer::~vtkVideoStreamServer()
{
  if (this->Internal->Observed)
  {
    this->Internal->Observed->RemoveObserver(this->Internal->ObserverTag);
  }
  this->Internal->Server.reset();
  for (char** s : { &this->Address, &this->Token, &this->Codec, &this->Preset, &this->Encoder,
         &this->WebRoot, &this->ConnectionFile })
  {
    delete[] * s;
  }
}

void vtkVideoStreamServer::SetView(vtkObject* view)
{
  Internals& in = *this->Internal;
  if (in.Observed)
  {
    in.Observed->RemoveObserver(in.ObserverTag);
  }
  this->View = vtkPVRenderView::SafeDownCast(view);
  in.Observed = this->View ? this->View->GetRenderWindow() : nullptr;
  if (in.Observed)
  {
    in.ObserverTag =
      in.Observed->AddObserver(vtkCommand::EndEvent, this, &vtkVideoStreamServer::CountRender);
  }
  in.Picture.clear();
  in.Pass = nullptr;
  this->Modified();
}

void vtkVideoStreamServer::Start()
{
  this->Internal->Server.reset();
  vtkMultiProcessController* c = Controller();
  Internals& in = *this->Internal;
  in.TileCount = this->TilePerRank && c ? c->GetNumberOfProcesses() : 1;
  in.TileIndex = in.TileCount > 1 ? Rank() : 0;
  int port = 0;
  std::string error;
  // Unless opted out (loopback only, the core refuses it elsewhere), a token:
  // rank 0 draws it, every rank's server asks for the same.
  std::string token = Or(this->Token, "");
  if (token.empty() && this->RequireToken)
  {
    char drawn[33] = {};
    if (Rank() == 0)
    {
      try
      {
        std::strncpy(drawn, GenerateToken().c_str(), sizeof(drawn) - 1);
      }
      catch (const std::exception& e)
      {
        error = e.what();
      }
    }
    if (c)
    {
      c->Broadcast(drawn, static_cast<vtkIdType>(sizeof(drawn)), 0);
    }
    token = drawn;
    if (token.empty() && error.empty())
    {
      error = "rank 0 could not draw a token";
    }
  }
  this->ActualToken = token;
  if (error.empty() && (in.TileCount > 1 || Rank() == 0))
  {
    StreamServerOptions options;
    options.Address = Or(this->Address, "127.0.0.1");
    options.Port = this->Port > 0 ? this->Port + in.TileIndex : 0;
    options.Token = token;
    options.TileIndex = in.TileIndex;
    options.TileCount = in.TileCount;
    options.Encoder.BitRate = static_cast<std::int64_t>(this->BitRate * 1e6);
    options.Encoder.FrameRate = this->FrameRate;
    options.Encoder.Preset = Or(this->Preset, EncoderSettings().Preset.c_str());
    options.Encoder.Encoder = Or(this->Encoder, "");
    options.Delay.DelayMs = this->DelayMs;
    options.Delay.JitterMs = this->JitterMs;
    const char* web = std::getenv("RAYSUITE_VIDEO_WEB_ROOT");
    options.WebRoot = Or(this->WebRoot, Or(web, RAYSUITE_VIDEO_WEB_ROOT));
    options.Log = [](const std::string& line) { vtkLog(INFO, << line); };
    options.Warn = [&in](const std::string& line)
    {
      std::lock_guard<std::mutex> lock(in.WarningMutex);
      if (in.Warnings.size() < 100)
      {
        in.Warnings.push_back(line);
      }
    };
    try
    {
      options.Encoder.Codec = ParseCodec(Or(this->Codec, CodecName(EncoderSettings().Codec)));
      in.Server = std::make_unique<TileStreamServer>(options);
      port = in.Server->GetPort();
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  // Every rank learns the ports (for the connection file) and whether all started.
  std::vector<int> ports(static_cast<std::size_t>(c ? c->GetNumberOfProcesses() : 1), port);
  if (c)
  {
    c->AllGather(&port, ports.data(), 1);
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< "video stream server did not start: " << error);
  }
  in.StartedAt = this->GetMTime();
  this->StartTileDelivery();
  this->Url = port > 0 ? StreamUrl(Or(this->Address, "127.0.0.1"), port, token) : std::string();
  if (Rank() == 0 && this->ConnectionFile && *this->ConnectionFile)
  {
    ConnectionInfo info;
    info.Tiles = in.TileCount;
    for (int i = 0; i < in.TileCount; ++i)
    {
      info.Servers.push_back(std::string(Or(this->Address, "127.0.0.1")) + ":" +
        std::to_string(ports[static_cast<std::size_t>(i)]));
    }
    info.Token = token;
    info.Url = this->Url;
    try
    {
      WriteConnectionFile(this->ConnectionFile, info);
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro(<< e.what());
    }
  }
}

void vtkVideoStreamServer::StartTileDelivery()
{
  Internals& in = *this->Internal;
  in.Delivery = DeliveryCounters();
  in.RankDelivery.clear();
  in.RankTiles.clear();
  in.Refused = false;
  vtkMultiProcessController* c = Controller();
  if (in.Pass)
  {
    in.Pass->ClearStreamTiles();
  }
  if (!c || in.TileCount < 2)
  {
    return;
  }
  in.PictureTiled = false;
  in.Picture.clear();
  in.LastWidth = in.LastHeight = 0; // tiles laid out again, and handed to the pass
  // Installed on the broadcast path too (without tiles it composites as
  // ParaView's pass does), for its count of IceT's bytes.
  std::string why;
  in.Pass = vtkVideoTileCompositePass::Install(this->View, why);
  int mine = in.Pass ? 1 : 0, all = 0;
  c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  if (!this->CompositorTiles)
  {
    return;
  }
  if (!all)
  {
    this->RefuseTiles(why.empty() ? "another rank's view does not composite with IceT" : why);
    return;
  }
  // Tiles for the view's size now, so that even the first render is
  // composited into them (the size is the same on every rank).
  const int* size = this->View->GetSize();
  if (size[0] > 0 && size[1] > 0)
  {
    this->LayOutTiles(size[0], size[1]);
    in.Pass->SetStreamTiles(in.Tiles, size[0], size[1]);
  }
}

void vtkVideoStreamServer::RefuseTiles(const std::string& why)
{
  Internals& in = *this->Internal;
  if (in.Pass)
  {
    in.Pass->ClearStreamTiles();
  }
  if (!in.Refused && Rank() == 0)
  {
    vtkWarningMacro(<< "video stream: the compositor cannot give each rank its own tile (" << why
                    << "); rank 0 broadcasts the whole frame to every rank instead");
  }
  in.Refused = true;
}

void vtkVideoStreamServer::Stop()
{
  if (this->Internal->Pass)
  {
    this->Internal->Pass->ClearStreamTiles(); // the view renders as ParaView's again
  }
  this->Internal->Server.reset();
  this->Internal->ShowWarnings();
}

void vtkVideoStreamServer::CountRender()
{
  ++this->Internal->Renders;
}

void vtkVideoStreamServer::CapturePicture()
{
  Internals& in = *this->Internal;
  vtkRenderWindow* window = this->View->GetRenderWindow();
  // With several ranks the composited picture is IceT's (in client-server
  // it never reaches rank 0's window); with one, the window's.
  vtkPVSynchronizedRenderer* synchronizer = ViewAccess::Synchronizer(this->View);
  vtkSynchronizedRenderers* parallel =
    synchronizer ? synchronizer->GetParallelSynchronizer() : nullptr;
  vtkNew<vtkUnsignedCharArray> read;
  vtkUnsignedCharArray* pixels = nullptr;
  int size[2] = { 0, 0 };
  if (parallel)
  {
    vtkSynchronizedRenderers::vtkRawImage& image = CaptureAccess::Capture(parallel);
    if (!image.IsValid() || image.GetRawPtr()->GetNumberOfComponents() != 4)
    {
      return; // nothing composited since: keep the last picture
    }
    size[0] = image.GetWidth();
    size[1] = image.GetHeight();
    pixels = image.GetRawPtr();
  }
  else
  {
    const int* s = window->GetActualSize();
    size[0] = s[0];
    size[1] = s[1];
    window->GetRGBACharPixelData(0, 0, size[0] - 1, size[1] - 1, 0, read);
    pixels = read;
  }
  // OpenGL rows go bottom up, the stream's top down; IceT leaves the
  // background transparent (premultiplied colours), as the client would
  // fill it.
  in.Picture.resize(static_cast<std::size_t>(size[0]) * size[1] * 4);
  const std::size_t row = static_cast<std::size_t>(size[0]) * 4;
  for (int j = 0; j < size[1]; ++j)
  {
    std::memcpy(in.Picture.data() + j * row, pixels->GetPointer(0) + (size[1] - 1 - j) * row, row);
  }
  if (parallel)
  {
    LayOverBackground(in.Picture.data(), size[0], size[1], static_cast<int>(row),
      this->View->GetRenderer()->GetBackground());
  }
  in.PictureSize[0] = size[0];
  in.PictureSize[1] = size[1];
  in.PictureRender = in.Renders;
}

void vtkVideoStreamServer::Push()
{
  Internals& in = *this->Internal;
  if (!in.Server && in.StartedAt == 0)
  {
    this->Start();
  }
  in.ShowWarnings();
  vtkMultiProcessController* c = Controller();
  if (c && in.TileCount > 1)
  {
    this->PushTiles();
    ++in.Frame;
    return;
  }
  // One tile (one rank, or rank 0 streaming the whole view).
  int size[2] = { 0, 0 };
  if (Rank() == 0)
  {
    if (!this->View || !this->View->GetRenderWindow())
    {
      vtkErrorMacro(<< "no render view to stream: set View");
    }
    else
    {
      if (in.Picture.empty() || in.Renders != in.PictureRender)
      {
        this->CapturePicture();
      }
      size[0] = in.PictureSize[0];
      size[1] = in.PictureSize[1];
    }
  }
  vtkIdType local[6] = {};
  if (size[0] > 0 && size[1] > 0 && (size[0] != in.LastWidth || size[1] != in.LastHeight))
  {
    this->LayOutTiles(size[0], size[1]);
  }
  if (in.Server && size[0] > 0 && size[1] > 0)
  {
    in.Server->PushFrame(in.Picture.data(), size[0], size[1], size[0] * 4, in.Frame);
    this->ServerCountersInto(local);
  }
  ++in.Frame;
  std::copy(local, local + 6, this->Counters);
}

void vtkVideoStreamServer::ServerCountersInto(vtkIdType* local)
{
  const ServerCounters s = this->Internal->Server->Counters();
  local[0] = static_cast<vtkIdType>(s.FramesGrabbed);
  local[1] = static_cast<vtkIdType>(s.FramesEncoded);
  local[2] = static_cast<vtkIdType>(s.FramesUnchanged);
  local[3] = static_cast<vtkIdType>(s.FramesDropped);
  local[4] = static_cast<vtkIdType>(s.BytesSent);
  local[5] = s.Clients;
}

namespace
{
// What a rank's last render left it: nothing new (push the held picture
// again), its own tile from the compositor, ParaView's picture (the whole
// view on rank 0), a tiled render without a usable image; or no tiles at all
// (the broadcast path, chosen or after a refusal).
enum Fresh : int
{
  Held = 0,
  OwnTile = 1,
  WholeView = 2,
  Unusable = 3,
  NoTiles = 4
};
}

bool vtkVideoStreamServer::CaptureTile()
{
  Internals& in = *this->Internal;
  vtkPVSynchronizedRenderer* synchronizer = ViewAccess::Synchronizer(this->View);
  vtkSynchronizedRenderers* parallel =
    synchronizer ? synchronizer->GetParallelSynchronizer() : nullptr;
  if (!parallel)
  {
    return false;
  }
  vtkSynchronizedRenderers::vtkRawImage& image = CaptureAccess::Capture(parallel);
  const TileRect tile = in.Pass->GetLastTile();
  if (!image.IsValid() || image.GetRawPtr()->GetNumberOfComponents() != 4 ||
    image.GetWidth() != tile.Width || image.GetHeight() != tile.Height)
  {
    return false;
  }
  // IceT's rows go bottom up, the stream's top down; its background is left
  // transparent (premultiplied colours), as in CapturePicture.
  const std::size_t row = static_cast<std::size_t>(tile.Width) * 4;
  in.Picture.resize(row * tile.Height);
  const unsigned char* pixels = image.GetRawPtr()->GetPointer(0);
  for (int j = 0; j < tile.Height; ++j)
  {
    std::memcpy(in.Picture.data() + j * row, pixels + (tile.Height - 1 - j) * row, row);
  }
  LayOverBackground(in.Picture.data(), tile.Width, tile.Height, static_cast<int>(row),
    this->View->GetRenderer()->GetBackground());
  in.PictureTiled = true;
  in.PictureTile = tile;
  in.PictureSize[0] = in.Pass->GetLastPictureSize()[0];
  in.PictureSize[1] = in.Pass->GetLastPictureSize()[1];
  in.PictureRender = in.Renders;
  in.Delivery.PixelsFromCompositor += static_cast<std::uint64_t>(tile.Width) * tile.Height;
  return true;
}

int vtkVideoStreamServer::TakeLastRender()
{
  Internals& in = *this->Internal;
  if (!this->View || !this->View->GetRenderWindow() ||
    (!in.Picture.empty() && in.Renders == in.PictureRender))
  {
    return Held;
  }
  if (in.Pass && in.Pass->GetLastRenderTiled())
  {
    return this->CaptureTile() ? OwnTile : Unusable;
  }
  if (in.Pass && !in.Pass->GetLastRefusal().empty())
  {
    this->RefuseTiles(in.Pass->GetLastRefusal());
  }
  return WholeView;
}

void vtkVideoStreamServer::BroadcastPicture()
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* c = Controller();
  int size[2] = { 0, 0 };
  if (Rank() == 0)
  {
    if (!this->View || !this->View->GetRenderWindow())
    {
      vtkErrorMacro(<< "no render view to stream: set View");
    }
    else
    {
      if (in.Picture.empty() || in.PictureTiled || in.Renders != in.PictureRender)
      {
        this->CapturePicture();
        in.Delivery.PixelsFromCompositor +=
          static_cast<std::uint64_t>(in.PictureSize[0]) * in.PictureSize[1];
      }
      size[0] = in.PictureSize[0];
      size[1] = in.PictureSize[1];
    }
  }
  c->Broadcast(size, 2, 0);
  in.Picture.resize(static_cast<std::size_t>(size[0]) * size[1] * 4);
  if (size[0] > 0)
  {
    c->Broadcast(in.Picture.data(), static_cast<vtkIdType>(in.Picture.size()), 0);
  }
  in.PictureSize[0] = size[0];
  in.PictureSize[1] = size[1];
  in.PictureTiled = false;
  in.PictureRender = in.Renders;
  if (Rank() != 0)
  {
    in.Delivery.PictureBytesReceived += in.Picture.size();
  }
}

void vtkVideoStreamServer::PushTiles()
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* c = Controller();
  const int processes = c->GetNumberOfProcesses();
  // Every rank learns what every other one holds, so that all take the same
  // path (the broadcast and the balancing are collectives).
  const bool tiles = this->CompositorTiles && !in.Refused && in.Pass;
  const bool wasTiled = in.PictureTiled;
  if (in.Pass && (in.Picture.empty() || in.Renders != in.PictureRender))
  {
    in.Delivery.CompositorBytesSent += in.Pass->GetLastBytesSent(); // a render since the last push
  }
  int mine = tiles ? this->TakeLastRender() : NoTiles;
  std::vector<int> fresh(static_cast<std::size_t>(processes), Held);
  c->AllGather(&mine, fresh.data(), 1);
  // Decided from what all ranks said (and the last push's agreed path)
  // only, so that every rank takes the same branch.
  if (tiles && std::count(fresh.begin(), fresh.end(), NoTiles) > 0)
  {
    this->RefuseTiles("another rank's compositor refused them");
  }
  const bool allTiles = std::all_of(fresh.begin(), fresh.end(), [](int f) { return f == OwnTile; });
  const bool allHeld = std::all_of(fresh.begin(), fresh.end(), [](int f) { return f == Held; });
  const bool wholeOnRank0 =
    fresh[0] == WholeView || fresh[0] == NoTiles || (fresh[0] == Held && !wasTiled);
  int tiled = 0, broadcast = 0;
  if (allTiles || (allHeld && wasTiled))
  {
    tiled = 1;
  }
  else if (wholeOnRank0)
  {
    // Today's path: rank 0's picture (captured anew after a render) to all.
    this->BroadcastPicture();
    broadcast = 1;
  }
  else
  {
    // Rank 0 holds only its tile and another rank no tile: nothing whole to
    // stream this time (the next render is tiled again).
    in.Picture.clear();
    this->GatherCounters(0, 0);
    return;
  }
  const int size[2] = { in.PictureSize[0], in.PictureSize[1] };
  // The same decisions on every rank (size and settings are), so that the
  // balancing's collectives meet.
  const bool balance = this->BalanceTiles && TunerFits(in.TileCount, size[0], size[1]);
  if (size[0] > 0 && size[1] > 0 &&
    (size[0] != in.LastWidth || size[1] != in.LastHeight || balance != static_cast<bool>(in.Tuner)))
  {
    this->LayOutTiles(size[0], size[1]);
  }
  else if (balance && ++in.PushesSinceBalance >= 15)
  {
    this->BalanceStep();
  }
  if (in.Server && size[0] > 0 && size[1] > 0)
  {
    if (in.PictureTiled)
    {
      in.Server->PushTile(
        in.Picture.data(), in.PictureTile.Width * 4, in.PictureTile, size[0], size[1], in.Frame);
    }
    else
    {
      in.Server->PushFrame(in.Picture.data(), size[0], size[1], size[0] * 4, in.Frame);
    }
  }
  // The next render composites into the tiles as laid out now.
  if (this->CompositorTiles && !in.Refused && in.Pass && !in.Tiles.empty())
  {
    in.Pass->SetStreamTiles(in.Tiles, in.LastWidth, in.LastHeight);
  }
  this->GatherCounters(tiled, broadcast);
}

void vtkVideoStreamServer::GatherCounters(int tiled, int broadcast)
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* c = Controller();
  DeliveryCounters frame;
  frame.TiledFrames = static_cast<std::uint64_t>(tiled);
  frame.BroadcastFrames = static_cast<std::uint64_t>(broadcast);
  in.Delivery += frame;
  vtkIdType local[6 + DeliveryCounters::Fields] = {};
  if (in.Server)
  {
    this->ServerCountersInto(local);
    const ServerCounters s = in.Server->Counters();
    in.Delivery.FramesEncoded = s.FramesEncoded;
    in.Delivery.EncodeNs = s.EncodeNs;
  }
  in.Delivery.PeakResidentBytes = PeakResidentBytes();
  const auto delivery = in.Delivery.ToArray();
  std::copy(delivery.begin(), delivery.end(), local + 6);
  const std::size_t width = 6 + DeliveryCounters::Fields;
  std::vector<vtkIdType> all(width * static_cast<std::size_t>(c->GetNumberOfProcesses()));
  c->Gather(local, all.data(), static_cast<vtkIdType>(width), 0);
  if (Rank() != 0)
  {
    return;
  }
  std::fill(this->Counters, this->Counters + 6, 0);
  in.RankDelivery.clear();
  in.RankTiles.clear();
  for (std::size_t r = 0; r * width < all.size(); ++r)
  {
    const vtkIdType* row = all.data() + r * width;
    for (int k = 0; k < 6; ++k)
    {
      this->Counters[k] += row[k];
    }
    std::uint64_t values[DeliveryCounters::Fields];
    std::copy(row + 6, row + width, values);
    in.RankDelivery.push_back(DeliveryCounters::FromArray(values));
    const TileRect t = r < in.Tiles.size() ? in.Tiles[r] : TileRect{};
    in.RankTiles.push_back(std::to_string(t.X) + " " + std::to_string(t.Y) + " " +
      std::to_string(t.Width) + " " + std::to_string(t.Height));
  }
}

const char* vtkVideoStreamServer::GetRankCounters()
{
  this->RankCountersText =
    RankCountersJson(this->Internal->RankDelivery, this->Internal->RankTiles);
  return this->RankCountersText.c_str();
}

void vtkVideoStreamServer::LayOutTiles(int width, int height)
{
  Internals& in = *this->Internal;
  in.LastWidth = width;
  in.LastHeight = height;
  in.Tiles.clear();
  in.Tuner.reset();
  in.PushesSinceBalance = 0;
  in.Settling = true;
  if (this->BalanceTiles && in.TileCount > 1 && Controller() &&
    TunerFits(in.TileCount, width, height))
  {
    int rows = 1, columns = 1;
    Layout(in.TileCount, rows, columns);
    in.Tuner = std::make_unique<TilingAutoTuner>(width, height, rows, columns);
    in.Tiles = in.Tuner->Tiles();
  }
  else
  {
    for (int t = 0; t < in.TileCount; ++t)
    {
      in.Tiles.push_back(TileOf(t, in.TileCount, width, height));
    }
  }
  if (in.Server)
  {
    const ServerCounters s = in.Server->Counters();
    in.FramesMark = s.FramesEncoded;
    in.EncodeNsMark = s.EncodeNs;
    in.Server->SetTile(in.Tiles[static_cast<std::size_t>(in.TileIndex)]);
  }
}

void vtkVideoStreamServer::BalanceStep()
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* c = Controller();
  in.PushesSinceBalance = 0;
  // This rank's encoder milliseconds per frame since the last step (0: none
  // encoded, e.g. no client or an unchanged picture: nothing to weigh).
  double cost = 0.0;
  if (in.Server)
  {
    const ServerCounters s = in.Server->Counters();
    if (s.FramesEncoded > in.FramesMark && !in.Settling)
    {
      cost = static_cast<double>(s.EncodeNs - in.EncodeNsMark) * 1e-6 /
        static_cast<double>(s.FramesEncoded - in.FramesMark);
    }
    in.FramesMark = s.FramesEncoded;
    in.EncodeNsMark = s.EncodeNs;
  }
  if (in.Settling)
  {
    in.Settling = false;
    return; // the same on every rank: no collective skipped by one of them
  }
  std::vector<double> costs(static_cast<std::size_t>(in.TileCount), 0.0);
  c->Gather(&cost, costs.data(), 1, 0);
  std::vector<int> rects(4 * static_cast<std::size_t>(in.TileCount), 0);
  if (Rank() == 0)
  {
    const bool measured = std::all_of(costs.begin(), costs.end(), [](double v) { return v > 0.0; });
    if (measured && !in.Tuner->Converged())
    {
      in.Tuner->Update(costs);
    }
    vtkVLog(vtkLogger::VERBOSITY_TRACE, << "tile balancing: encoder ms per frame " << costs[0]
                                        << " (rank 0), " << costs.back()
                                        << " (last rank); converged " << in.Tuner->Converged());
    const std::vector<TileRect> tiles = in.Tuner->Tiles();
    for (std::size_t t = 0; t < tiles.size(); ++t)
    {
      rects[4 * t] = tiles[t].X;
      rects[4 * t + 1] = tiles[t].Y;
      rects[4 * t + 2] = tiles[t].Width;
      rects[4 * t + 3] = tiles[t].Height;
    }
  }
  c->Broadcast(rects.data(), static_cast<vtkIdType>(rects.size()), 0);
  const std::vector<TileRect> previous = in.Tiles;
  for (std::size_t t = 0; t < in.Tiles.size(); ++t)
  {
    in.Tiles[t] = TileRect{ rects[4 * t], rects[4 * t + 1], rects[4 * t + 2], rects[4 * t + 3] };
  }
  bool changed = false;
  for (std::size_t t = 0; t < in.Tiles.size(); ++t)
  {
    const TileRect& a = in.Tiles[t];
    const TileRect& b = previous[t];
    changed = changed || a.X != b.X || a.Y != b.Y || a.Width != b.Width || a.Height != b.Height;
  }
  in.Settling = changed;
  if (in.Server && changed)
  {
    in.Server->SetTile(in.Tiles[static_cast<std::size_t>(in.TileIndex)]);
  }
}

const char* vtkVideoStreamServer::GetTileLayout()
{
  std::ostringstream text;
  for (std::size_t t = 0; t < this->Internal->Tiles.size(); ++t)
  {
    const TileRect& r = this->Internal->Tiles[t];
    text << (t ? ";" : "") << r.X << " " << r.Y << " " << r.Width << " " << r.Height;
  }
  this->TileLayout = text.str();
  return this->TileLayout.c_str();
}

void vtkVideoStreamServer::TakeInteraction()
{
  Internals& in = *this->Internal;
  std::fill(this->Interaction, this->Interaction + 6, 0.0);
  in.ShowWarnings();
  if (!in.Server)
  {
    return;
  }
  for (const InputEventMessage& e : in.Server->TakeInputEvents())
  {
    in.Pending[5] += 1;
    if (e.Kind == InputKind::MousePress)
    {
      in.Dragging = true;
      in.LastX = e.X;
      in.LastY = e.Y;
    }
    else if (e.Kind == InputKind::MouseRelease)
    {
      in.Dragging = false;
    }
    else if (e.Kind == InputKind::MouseMove && in.Dragging && e.Buttons)
    {
      const double dx = e.X - in.LastX, dy = e.Y - in.LastY;
      in.LastX = e.X;
      in.LastY = e.Y;
      if (e.Buttons & 1)
      {
        // Left: orbit, a full view width turns the camera by 360 degrees.
        in.Pending[0] += -360.0 * dx;
        in.Pending[1] += 180.0 * dy;
      }
      else if (e.Buttons & 2)
      {
        in.Pending[2] += dx;
        in.Pending[3] += dy;
      }
      else
      {
        in.Pending[4] += -2.0 * dy; // right: zoom, log factor
      }
    }
    else if (e.Kind == InputKind::Wheel)
    {
      in.Pending[4] += std::log(1.1) * e.Delta;
    }
  }
  std::copy(in.Pending, in.Pending + 6, this->Interaction);
  this->Interaction[4] = std::exp(in.Pending[4]);
  std::fill(in.Pending, in.Pending + 6, 0.0);
}

double* vtkVideoStreamServer::GetInteraction()
{
  return this->Interaction;
}

int vtkVideoStreamServer::GetActualPort()
{
  return this->Internal->Server ? this->Internal->Server->GetPort() : 0;
}

const char* vtkVideoStreamServer::GetActualToken()
{
  return this->Internal->Server ? this->ActualToken.c_str() : "";
}

const char* vtkVideoStreamServer::GetUrl()
{
  return this->Internal->Server ? this->Url.c_str() : "";
}

vtkIdType* vtkVideoStreamServer::GetCounters()
{
  return this->Counters;
}

const char* vtkVideoStreamServer::GetEncoderName()
{
  this->EncoderName =
    this->Internal->Server ? this->Internal->Server->EncoderName() : std::string();
  return this->EncoderName.c_str();
}

void vtkVideoStreamServer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Address: " << Or(this->Address, "") << "\n"
     << indent << "Port: " << this->Port << "\n";
}
