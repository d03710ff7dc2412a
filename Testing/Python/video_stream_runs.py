"""Starting a streamed pvbatch scene (video_stream_scene.py) on N ranks and
a headless raysuite-video-client against it, for the video tests."""
import json
import os
import socket
import subprocess
import time

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(path, timeout, server):
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path) and os.path.getsize(path) > 0:
            return
        if server.poll() is not None:
            break
        time.sleep(0.2)
    raise AssertionError("the server never wrote %s" % path)


def mpi(ranks, command):
    """command under mpiexec with `ranks` processes (as is for one)."""
    if ranks == 1:
        return command
    return ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)] + command


def scene_files(work):
    files = {k: os.path.join(work, k) for k in ("connection.json", "stop", "server.png", "camera.json",
                                                 "server.previous_step.png")}
    for path in files.values():
        if os.path.exists(path):
            os.remove(path)
    return files


def scene_command(files, port=0, extra=()):
    return [os.path.join(HERE, "video_stream_scene.py"), "--connection-file", files["connection.json"],
            "--stop-file", files["stop"], "--screenshot", files["server.png"], "--camera-file", files["camera.json"],
            "--port", str(port)] + list(extra)


def start_server(command, log_path, ready, timeout=45):
    """Starts command (under Xvfb) until it writes the file `ready`; two pvbatch
    ranks on one Xvfb now and then hang at start-up: at most three tries."""
    for attempt in range(3):
        log = open(log_path, "w")
        server = subprocess.Popen(rt.XVFB + command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            wait_for(ready, timeout, server)
            return server, log
        except AssertionError:
            os.killpg(server.pid, 9)
            server.wait()
            log.close()
            if attempt == 2:
                raise
            print("the server did not start (attempt %d), starting it again" % (attempt + 1))


def stop_server(server, log, stop_file, timeout=60):
    open(stop_file, "w").close()
    try:
        server.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(server.pid, 9)
        server.wait()
    log.close()


def run_client(client_binary, work, connection_file, extra, timeout=90):
    """The headless native client; its last frame is work/last_frame.png."""
    command = [client_binary, "--headless", "--output", work, "--stats", os.path.join(work, "stats.json"),
               "--connection-file", connection_file] + list(extra)
    client = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    print(client.stdout[-1500:], client.stderr[-1500:])
    rt.check(client.returncode == 0, "client failed: %s" % client.stderr[-2000:])
    return json.load(open(os.path.join(work, "stats.json")))


def stream_scene(client_binary, work, ranks, scene_extra=(), client_extra=("--frames", "30", "--seconds", "40"),
                 port=0, probe=None):
    """One streamed pvbatch scene with one client; returns the scene's camera
    file (counters, tiles, per-rank counters), the client's stats and the
    server log's text. probe(server), if given, runs after the client, while
    the scene still streams."""
    os.makedirs(work, exist_ok=True)
    files = scene_files(work)
    command = mpi(ranks, ["pvbatch"] + scene_command(files, port, scene_extra))
    server, log = start_server(command, os.path.join(work, "server.log"), files["connection.json"])
    try:
        stats = run_client(client_binary, work, files["connection.json"], client_extra)
        if probe:
            probe(server)
    finally:
        stop_server(server, log, files["stop"])
    text = open(os.path.join(work, "server.log")).read()
    rt.check(server.returncode == 0 and "PASSED" in text, "server failed:\n" + text[-3000:])
    return json.load(open(files["camera.json"])), stats, text


def surface_view(size):
    """A render view of the wavelet's contour coloured by elevation, as the
    client-server video tests stream it (call in pvpython, connected)."""
    import paraview.simple as pvs
    view = pvs.CreateRenderView(ViewSize=list(size))
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    surface = pvs.Elevation(Input=pvs.Contour(Input=pvs.Wavelet(), ContourBy=["POINTS", "RTData"],
                                              Isosurfaces=[150]), LowPoint=[-10, -10, -10], HighPoint=[10, 10, 10])
    pvs.ColorBy(pvs.Show(surface, view), ("POINTS", "Elevation"))
    pvs.ResetCamera(view)
    return view


def rank_read_bytes(session):
    """{MPI rank: bytes read so far (/proc/PID/io rchar)} of the pvbatch ranks
    started in `session` (the process group of start_server's command)."""
    found = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open("/proc/%s/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                command = f.read().split(b"\0")[0]
            if int(fields[3]) != session or not command.endswith(b"pvbatch"):
                continue
            with open("/proc/%s/environ" % pid, "rb") as f:
                env = dict(v.split(b"=", 1) for v in f.read().split(b"\0") if b"=" in v)
            with open("/proc/%s/io" % pid) as f:
                io = dict(line.split(": ") for line in f.read().splitlines())
            found[int(env[b"OMPI_COMM_WORLD_RANK"])] = int(io["rchar"])
        except (OSError, KeyError, IndexError, ValueError):
            continue  # a process that ended meanwhile, or not a rank
    return found
