"""pvbatch (1 or N ranks): streams a render view with raysuite_video until a
stop file appears, then saves the server's own picture and camera.

    pvbatch video_stream_scene.py --connection-file F --stop-file S --screenshot P --camera-file C
        [--port N] [--restart-after SECONDS] [--whole-view] [--size W H] [--balance SECONDS]
        [--broadcast] [--frames N] [--control-azimuth DEGREES] [--push-count-file F]

--balance: the surface fills the left of the view and turns for SECONDS
(then stands still), streamed with balance_tiles=True.
--broadcast: rank 0 broadcasts the whole frame to every rank (compositor_tiles=False).
--frames: stop after N pushes (no stop file needed).
--control-azimuth: also save the server's picture with the camera turned back
by DEGREES (the previous camera step of a still view, a negative control).
--push-count-file: the number of pushes so far, rewritten after each push.
The camera file holds every rank's delivery counters ("ranks").
"""
import argparse
import json
import os
import sys
import time

from paraview.simple import *  # noqa: F401,F403

import raysuite_testing as rt

parser = argparse.ArgumentParser()
parser.add_argument("--connection-file", required=True)
parser.add_argument("--stop-file", required=True)
parser.add_argument("--screenshot", required=True)
parser.add_argument("--camera-file", required=True)
parser.add_argument("--port", type=int, default=0)
parser.add_argument("--restart-after", type=float, default=0)
parser.add_argument("--whole-view", action="store_true")
parser.add_argument("--size", type=int, nargs=2, default=[640, 360])
parser.add_argument("--timeout", type=float, default=90)
parser.add_argument("--balance", type=float, default=0)
parser.add_argument("--broadcast", action="store_true")
parser.add_argument("--frames", type=int, default=None)
parser.add_argument("--control-azimuth", type=float, default=0)
parser.add_argument("--push-count-file", default="")
args = parser.parse_args()


def camera_state(view):
    camera = view.GetActiveCamera()
    return {"position": list(camera.GetPosition()), "focal_point": list(camera.GetFocalPoint()),
            "view_up": list(camera.GetViewUp())}


def main():
    LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    import raysuite_video
    view = CreateRenderView(ViewSize=args.size)
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    surface = Elevation(Input=Contour(Input=Wavelet(), ContourBy=["POINTS", "RTData"], Isosurfaces=[150]),
                        LowPoint=[-10, -10, -10], HighPoint=[10, 10, 10])
    if args.balance:
        # Random colours per point: a surface that is costly to encode.
        surface = RandomAttributes(Input=surface, GeneratePointScalars=1, DataType="Float")
    display = Show(surface, view)
    ColorBy(display, ("POINTS", "RandomPointScalars" if args.balance else "Elevation"))
    if not args.balance:
        Show(Outline(Input=Wavelet()), view)
    ResetCamera(view)
    if args.balance:
        # All the detail in the left third: the right tile encodes a flat
        # background, the left one a turning surface.
        camera = view.GetActiveCamera()
        camera.Zoom(1.6)
        view.CenterOfRotation = [0, 0, 0]
        shift = [p - f for p, f in zip(camera.GetPosition(), camera.GetFocalPoint())]
        right = [0.0, 0.0, 0.0]
        up, d = camera.GetViewUp(), [-s for s in shift]
        right = [d[1] * up[2] - d[2] * up[1], d[2] * up[0] - d[0] * up[2], d[0] * up[1] - d[1] * up[0]]
        norm = sum(r * r for r in right) ** 0.5
        offset = [11.0 * r / norm for r in right]
        camera.SetFocalPoint(*[f + o for f, o in zip(camera.GetFocalPoint(), offset)])
        camera.SetPosition(*[p + o for p, o in zip(camera.GetPosition(), offset)])
    Render(view)
    start_camera = camera_state(view)
    stream = raysuite_video.stream_view(view, port=args.port, tile_per_rank=not args.whole_view,
                                        connection_file=args.connection_file, balance_tiles=args.balance > 0,
                                        compositor_tiles=not args.broadcast)
    # Every camera the clients' input moved the view to: the one before the
    # last is the previous camera step (a negative control of the tests).
    cameras = [camera_state(view)]

    def on_frame(s):
        if args.push_count_file:
            with open(args.push_count_file + ".part", "w") as f:
                f.write(str(s.frames))
            os.replace(args.push_count_file + ".part", args.push_count_file)
        if camera_state(view) != cameras[-1]:
            cameras.append(camera_state(view))
        return turn(s) if args.balance else False

    deadline = time.time() + args.timeout
    stop = lambda: os.path.exists(args.stop_file) or time.time() > deadline  # noqa: E731
    if args.restart_after > 0:
        # A server restart: the stream goes away, then comes back on the same ports.
        stream.serve(seconds=args.restart_after, until=stop, on_frame=on_frame)
        stream.close()
        time.sleep(1.0)
        # The same token: the clients that knew the first server reconnect.
        stream = raysuite_video.stream_view(view, port=args.port, tile_per_rank=not args.whole_view,
                                            connection_file=args.connection_file, token=stream.token,
                                            compositor_tiles=not args.broadcast)
    turn_until = time.time() + args.balance

    def turn(_):
        if time.time() > turn_until:
            return False
        display.Orientation = [0, (display.Orientation[1] + 3) % 360, 0]
        return True

    stream.serve(until=stop, on_frame=on_frame, frames=args.frames)
    tiles = stream.tile_layout()
    counters = stream.counters()
    ranks = stream.rank_counters()
    encoder = stream.encoder()
    stream.close()
    SaveScreenshot(args.screenshot, view, ImageResolution=args.size)
    if len(cameras) >= 2 and not args.balance:
        camera = view.GetActiveCamera()
        previous = cameras[-2]
        camera.SetPosition(*previous["position"])
        camera.SetFocalPoint(*previous["focal_point"])
        camera.SetViewUp(*previous["view_up"])
        SaveScreenshot(os.path.splitext(args.screenshot)[0] + ".previous_step.png", view, ImageResolution=args.size)
        print("camera steps: %d, the previous one saved" % (len(cameras) - 1))
    elif args.control_azimuth:
        view.GetActiveCamera().Azimuth(-args.control_azimuth)
        SaveScreenshot(os.path.splitext(args.screenshot)[0] + ".previous_step.png", view, ImageResolution=args.size)
        view.GetActiveCamera().Azimuth(args.control_azimuth)
    with open(args.camera_file, "w") as f:
        json.dump({"start": start_camera, "end": camera_state(view), "counters": counters, "encoder": encoder,
                   "tiles": tiles, "ranks": ranks, "size": args.size}, f)


rt.run_test(main)
