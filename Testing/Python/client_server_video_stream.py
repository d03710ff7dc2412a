"""pvpython client of a 2-rank pvserver: the server's view is streamed by its
ranks (one tile each) straight to raysuite-video-client, whose drag turns the
camera; the client's last frame equals the server's picture.

Usage: pvpython client_server_video_stream.py PORT CLIENT_BINARY OUTPUT_DIR -
"""
import json
import os
import subprocess
import sys

import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt
import video_stream_runs

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402
import video_ssim_controls  # noqa: E402


def main():
    port, client_binary, out_dir = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    os.makedirs(out_dir, exist_ok=True)
    pvs.Connect("localhost", port)
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == 2, "the server must run 2 ranks")
    plugin = rt.plugin_path("RaySuiteVideoDelivery")
    pvs.LoadPlugin(plugin, remote=True, ns=globals())
    pvs.LoadPlugin(plugin, remote=False, ns=globals())
    import raysuite_video
    view = video_stream_runs.surface_view([640, 360])
    start = list(view.CameraPosition)
    connection = os.path.join(out_dir, "connection.json")
    if os.path.exists(connection):
        os.remove(connection)
    stream = raysuite_video.stream_view(view, connection_file=connection)
    pvs.Render(view)
    stream.push()
    info = json.load(open(connection))
    servers = info["servers"]
    rt.check(len(servers) == 2, "one tile server per server rank: %s" % servers)
    # A token by default, the same for both ranks' servers, handed over in the file.
    rt.check(len(info["token"]) == 32 and info["token"] == stream.token and stream.token in stream.url,
             "the stream's token is not in the connection file and URL: %s, %r" % (info, stream.url))
    command = [client_binary, "--headless", "--frames", "30", "--seconds", "40", "--drag", "0.2,0",
               "--drag-after", "5", "--output", out_dir, "--stats", os.path.join(out_dir, "stats.json")]
    command += ["--connection-file", connection]
    client = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stream.serve(until=lambda: client.poll() is not None)
    print(client.stdout.read()[-2000:])
    rt.check(client.returncode == 0, "the native client failed")
    counters = stream.counters()
    print("server counters:", counters, "encoder:", stream.encoder())
    rt.check(list(view.CameraPosition) != start, "the client's drag did not turn the server's camera")
    shot = os.path.join(out_dir, "server.png")
    pvs.SaveScreenshot(shot, view, ImageResolution=[640, 360])
    # Measured SSIM 0.9997 (the codec's error 3e-4; the threshold is 10 times
    # it); the server's picture background only (0.906) or mirrored (0.927)
    # fails it.
    scores = video_ssim_controls.check_with_controls(
        compare_images.load_png(os.path.join(out_dir, "last_frame.png")), compare_images.load_png(shot), 0.997,
        label="client frame vs server picture")
    print("SSIM client frame vs server picture, and the controls: %s" % scores)
    stream.close()
    rt.finish_views()


rt.run_test(main)
