"""Stream a ParaView render view as H.264/HEVC video to RaySuite's native
client (raysuite-video-client) and to a browser.

In pvbatch (also ``mpirun -np N pvbatch``) or in pvpython connected to
pvserver, after loading the RaySuiteVideoDelivery plugin::

    import raysuite_video
    stream = raysuite_video.stream_view(view, port=8765)   # rank r: port + r
    print(stream.url)          # the browser page, with its token: ?token=...
    stream.serve(seconds=60)   # render, stream, apply the clients' mouse input

Every client must present a token: a random one (128 bits) unless you give
``token=...``; it is in ``stream.url``, ``stream.token`` and the connection
file (``connection_file=...``, which ``raysuite-video-client
--connection-file`` reads). ``require_token=False`` opts out, on loopback
only: then any local user and any web page open in a local browser can
watch and drive the view.

Each rank streams its own tile of the view (``tile_per_rank=True``); the
native client connects to all of them: ``raysuite-video-client --connect
127.0.0.1:8765 --connect 127.0.0.1:8766``. The browser shows rank 0's
stream, so use ``tile_per_rank=False`` for a browser on a multi-rank server.
"""
import json
import math
import os
import sys
import time

from paraview import servermanager as _sm


class ViewStream(object):
    """A running stream of one render view (see stream_view)."""

    def __init__(self, view, **settings):
        self.view = view
        # The stream shows the server's picture: in client-server sessions it
        # must render there, never on the client (a session-wide setting).
        if _sm.ActiveConnection and _sm.ActiveConnection.IsRemote():
            from paraview.simple import GetSettingsProxy
            GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
            if not view.GetClientSideObject().GetRemoteRenderingAvailable():
                raise RuntimeError("stream_view: the server cannot render (a server rank has no OpenGL window: "
                                   "check its DISPLAY, e.g. a bad X server connection); the stream would stay empty")
        self.proxy = _sm.misc.VideoStreamServer(View=view, **settings)
        self.proxy.SMProxy.InvokeCommand("Start")
        self.proxy.UpdatePropertyInformation()
        self.frames = 0
        self._token = self.proxy.GetProperty("ActualToken").GetElement(0)
        self._url = self.proxy.GetProperty("Url").GetElement(0)
        if self.port == 0:
            self.close()
            raise RuntimeError("stream_view: the video stream server did not start: " + _why_not_started(settings))

    @property
    def port(self):
        """Rank 0's port."""
        self.proxy.UpdatePropertyInformation()
        return int(self.proxy.GetProperty("ActualPort").GetElement(0))

    @property
    def token(self):
        """The token every client must present ("" when opted out)."""
        return self._token

    @property
    def url(self):
        """Rank 0's browser page, with ?token= when there is one."""
        return self._url

    def counters(self):
        """Frames pushed, encoded, unchanged, dropped, bytes sent, clients (totals over ranks)."""
        self.proxy.UpdatePropertyInformation()
        names = ("frames_pushed", "frames_encoded", "frames_unchanged", "frames_dropped", "bytes_sent", "clients")
        values = [int(v) for v in self.proxy.GetProperty("Counters")]
        return dict(zip(names, values))

    def rank_counters(self):
        """Each rank's delivery counters as of the last push, a list of dicts (rank order):
        tile (x, y, width, height), tiled_frames and broadcast_frames (pictures streamed as
        its own tile from the compositor, and as the whole frame broadcast from rank 0),
        pixels_from_compositor, picture_bytes_received (from other ranks, after compositing),
        compositor_bytes_sent (IceT's own count), frames_encoded, encode_ns (its tile's
        encoders), peak_resident_bytes; plus per_frame figures: picture bytes received and
        encode milliseconds per frame."""
        self.proxy.UpdatePropertyInformation()
        ranks = json.loads(self.proxy.GetProperty("RankCounters").GetElement(0) or "[]")
        for r in ranks:
            r["tile"] = tuple(int(v) for v in r["tile"].split())
            frames = r["tiled_frames"] + r["broadcast_frames"]
            r["picture_bytes_per_frame"] = r["picture_bytes_received"] / float(frames) if frames else 0.0
            r["encode_ms_per_frame"] = r["encode_ns"] * 1e-6 / r["frames_encoded"] if r["frames_encoded"] else 0.0
        return ranks

    def encoder(self):
        self.proxy.UpdatePropertyInformation()
        return self.proxy.GetProperty("EncoderName").GetElement(0)

    def tile_layout(self):
        """The tiles streamed now, one (x, y, width, height) per rank."""
        self.proxy.UpdatePropertyInformation()
        text = self.proxy.GetProperty("TileLayout").GetElement(0)
        return [tuple(int(v) for v in tile.split()) for tile in text.split(";") if tile]

    def push(self):
        """Streams the view's last rendered picture."""
        self.proxy.SMProxy.InvokeCommand("Push")
        self.frames += 1

    def apply_input(self):
        """Applies the clients' mouse input to the view's camera; True if it moved."""
        self.proxy.SMProxy.InvokeCommand("TakeInteraction")
        self.proxy.UpdatePropertyInformation()
        azimuth, elevation, pan_x, pan_y, zoom, events = list(self.proxy.GetProperty("Interaction"))
        if not events:
            return False
        if os.environ.get("RAYSUITE_VIDEO_TRACE"):
            print("raysuite_video: %d input events: azimuth %.1f, elevation %.1f, pan %.3f %.3f, zoom %.3f" %
                  (events, azimuth, elevation, pan_x, pan_y, zoom), flush=True)
        camera = self.view.GetActiveCamera()
        moved = False
        if azimuth or elevation:
            camera.Azimuth(azimuth)
            camera.Elevation(elevation)
            camera.OrthogonalizeViewUp()
            moved = True
        if pan_x or pan_y:
            _pan(camera, self.view, pan_x, pan_y)
            moved = True
        if zoom != 1.0:
            camera.Dolly(zoom)
            moved = True
        return moved  # the next Render resets the clipping range

    def serve(self, seconds=None, frames=None, until=None, on_frame=None, frame_rate=None):
        """Renders and streams until `seconds` pass, `frames` are pushed or
        `until()` is true; re-renders when input moved the camera or
        `on_frame(stream)` returns True (e.g. it advanced the time)."""
        from paraview.simple import Render
        period = 1.0 / (frame_rate or self.proxy.FrameRate)
        start = time.time()
        Render(self.view)
        self.push()
        while True:
            if seconds is not None and time.time() - start >= seconds:
                break
            if frames is not None and self.frames >= frames:
                break
            if until is not None and until():
                break
            tick = time.time()
            changed = self.apply_input()
            if on_frame is not None and on_frame(self):
                changed = True
            if changed:
                Render(self.view)
            self.push()
            time.sleep(max(0.0, period - (time.time() - tick)))

    def close(self):
        self.proxy.SMProxy.InvokeCommand("Stop")


def _is_loopback(address):
    """As the server decides it (TileStreamServer.cpp, IsLoopbackAddress)."""
    return address in ("localhost", "::1") or address.startswith("127.")


def _why_not_started(settings):
    address = settings.get("Address") or "127.0.0.1"
    if not _is_loopback(address) and not settings.get("Token") and not settings.get("RequireToken"):
        return ("listening on %s (not loopback) needs a token that clients must present: "
                "stream_view(view, address=%r, token=...)" % (address, address))
    return "see the error logged above (port %s taken? unknown codec or encoder?)" % settings.get("Port")


def _pan(camera, view, dx, dy):
    position = list(camera.GetPosition())
    focal = list(camera.GetFocalPoint())
    up = list(camera.GetViewUp())
    direction = [f - p for f, p in zip(focal, position)]
    distance = math.sqrt(sum(d * d for d in direction)) or 1.0
    right = [direction[1] * up[2] - direction[2] * up[1], direction[2] * up[0] - direction[0] * up[2],
             direction[0] * up[1] - direction[1] * up[0]]
    norm = math.sqrt(sum(r * r for r in right)) or 1.0
    right = [r / norm for r in right]
    height = 2 * distance * math.tan(math.radians(camera.GetViewAngle()) / 2)
    width = height * view.ViewSize[0] / float(max(1, view.ViewSize[1]))
    shift = [-dx * width * r + dy * height * u for r, u in zip(right, up)]
    camera.SetPosition(*[p + s for p, s in zip(position, shift)])
    camera.SetFocalPoint(*[f + s for f, s in zip(focal, shift)])


def stream_view(view, port=0, address="127.0.0.1", token="", codec="h264", bitrate_mbps=16.0,
                frame_rate=60, preset="ultrafast", encoder="", tile_per_rank=True, delay_ms=0.0,
                jitter_ms=0.0, connection_file="", balance_tiles=False, require_token=True, quiet=False,
                compositor_tiles=True):
    """Starts streaming `view`; returns a ViewStream and prints its URL (unless quiet).
    token: the secret clients must present; "" draws a random one (stream.token, stream.url,
    the connection file). require_token=False: no token at all, allowed on loopback only.
    balance_tiles: move the ranks' tile borders until their encoders take the same time.
    compositor_tiles: with a tile per rank, each rank gets only its own tile from the compositor
    (IceT); False: rank 0 broadcasts the whole frame to every rank (the fallback, which the
    stream also takes, with one warning, where the compositor cannot give tiles)."""
    if not require_token:
        if token:
            raise ValueError("stream_view: require_token=False and a token contradict each other")
        if not _is_loopback(address or "127.0.0.1"):
            raise ValueError("stream_view: require_token=False is allowed on loopback only, not on %r: "
                             "anyone who reaches %s could watch and drive the view" % (address, address))
    stream = ViewStream(view, Address=address, Port=port, Token=token or "", RequireToken=1 if require_token else 0,
                        Codec=codec, BitRate=bitrate_mbps, FrameRate=frame_rate, Preset=preset, Encoder=encoder,
                        TilePerRank=1 if tile_per_rank else 0, DelayMs=delay_ms, JitterMs=jitter_ms,
                        ConnectionFile=connection_file, BalanceTiles=1 if balance_tiles else 0,
                        CompositorTiles=1 if compositor_tiles else 0)
    if not quiet:
        print("raysuite_video: streaming at %s%s" % (stream.url, "" if stream.token else " (no token: loopback only)"),
              flush=True)
    return stream


# The GUI's Video Streaming toolbar (Plugins/VideoDelivery/Qt) drives one
# stream through these: the same ViewStream as stream_view.
_gui_stream = None
_GUI_GROUP, _GUI_NAME = "raysuite_streams", "GUIStream"


def gui_start(view=None, connection_file=""):
    """Starts streaming `view` (default: the active view) for the GUI's toolbar;
    registers the stream's proxy as raysuite_streams/GUIStream (where the
    toolbar reads its URL). A failure is reported, not raised."""
    global _gui_stream
    from paraview.simple import GetActiveView, Render
    if _gui_stream is not None:
        return _gui_stream
    view = view or GetActiveView()
    try:
        if view is None or not view.IsA("vtkSMRenderViewProxy"):
            raise RuntimeError("make a render view active first")
        # The GUI shows this view too, from rank 0's picture of the whole
        # view: on a multi-rank server the ranks get their tiles from rank 0
        # (the broadcast path), not from the compositor.
        _gui_stream = stream_view(view, connection_file=connection_file, quiet=True, compositor_tiles=False)
    except (RuntimeError, ValueError) as e:
        print("raysuite_video: could not start streaming: %s" % e, file=sys.stderr, flush=True)
        return None
    _sm.ProxyManager().RegisterProxy(_GUI_GROUP, _GUI_NAME, _gui_stream.proxy)
    Render(view)
    _gui_stream.push()
    print("raysuite_video: streaming at %s" % _gui_stream.url, flush=True)
    return _gui_stream


def gui_tick():
    """One tick of the toolbar's timer: the clients' input applied, the picture pushed."""
    from paraview.simple import Render
    if _gui_stream is None:
        return False
    if _gui_stream.apply_input():
        Render(_gui_stream.view)
    _gui_stream.push()
    return True


def gui_stop():
    global _gui_stream
    if _gui_stream is not None:
        _gui_stream.close()
        _sm.ProxyManager().UnRegisterProxy(_GUI_GROUP, _GUI_NAME, _gui_stream.proxy)
        _gui_stream = None


def read_connection_file(path):
    """What a stream with connection_file=path wrote: {"tiles", "servers", "token", "url"}."""
    with open(path) as f:
        return json.load(f)
