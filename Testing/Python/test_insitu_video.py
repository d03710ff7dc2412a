"""In situ (Catalyst): the example simulation's Task Volume view streamed
live (Examples/Catalyst/catalyst_video_stream.py) to raysuite-video-client.

Run: /usr/bin/python3 test_insitu_video.py SIMULATION CLIENT RANKS
20 steps of a 32^3 jet on RANKS ranks (a tile per rank); the headless client
connects at the first step (the script waits for it), takes 50 frames and
leaves while the script streams the last step's picture. Its last frame must
match the simulation's own render of the last step (SSIM), and the negative
controls must not: the render of step 10, the background only, the picture
mirrored. No error-level message in the simulation's output.
"""
import json
import os
import shutil
import subprocess
import sys
import time

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402
from video_ssim_controls import check_with_controls  # noqa: E402

EXAMPLE = os.path.join(rt.SOURCE_DIR, "Examples", "Catalyst")
STEPS, SIZE, FRAMES = 20, 32, 50
# SSIM of the client's last frame against the simulation's screenshot of the
# last step. Measured (shared 2-core VM, libx264 ultrafast): good 0.9996 on
# 1 and 2 ranks (error 0.0004); negative controls: step 10's render 0.990,
# background only 0.987, mirrored 0.987. 0.998 allows 5x the measured error
# and rejects the closest control (step 10) by 0.008.
SSIM_MIN = 0.998


def main():
    simulation, client_binary, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
    work = os.path.join(rt.WORK_DIR, "ranks%d" % ranks)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "client"))
    connection = os.path.join(work, "video.json")
    env = dict(os.environ, RAYSUITE_INSITU_OUTPUT=work, RAYSUITE_VIDEO_PORT="0",
               RAYSUITE_VIDEO_CONNECTION_FILE=connection, RAYSUITE_VIDEO_WAIT_CLIENT="30",
               RAYSUITE_VIDEO_LINGER="20", RAYSUITE_INSITU_SCREENSHOT_STEPS="10 %d" % (STEPS - 1))
    cmd = rt.XVFB + ["mpiexec", "--oversubscribe", "-n", str(ranks), simulation, "--steps", str(STEPS),
                     "--size", str(SIZE), os.path.join(EXAMPLE, "catalyst_video_stream.py")]
    log_path = os.path.join(work, "simulation.log")
    with open(log_path, "w") as log:
        sim = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            end = time.time() + 60
            while not (os.path.exists(connection) and os.path.getsize(connection) > 0):
                rt.check(sim.poll() is None and time.time() < end, "the simulation never started streaming:\n"
                         + open(log_path).read()[-3000:])
                time.sleep(0.2)
            client = subprocess.run([client_binary, "--connection-file", connection, "--headless", "--output",
                                     os.path.join(work, "client"), "--stats", os.path.join(work, "stats.json"),
                                     "--frames", str(FRAMES), "--seconds", "40"],
                                    capture_output=True, text=True, timeout=60)
            print(client.stdout, client.stderr[-1500:])
            rt.check(client.returncode == 0, "the client failed: %s" % client.stderr[-2000:])
            code = sim.wait(timeout=60)
        finally:
            if sim.poll() is None:
                os.killpg(sim.pid, 9)
                sim.wait()
    text = open(log_path).read()
    rt.check(code == 0, "the simulation failed (%s):\n%s" % (code, text[-3000:]))
    rt.check_no_vtk_errors(text, "the simulation")
    steps = [line for line in text.splitlines() if line.startswith("jet simulation: step")]
    rt.check(len(steps) == STEPS, "the simulation ran %d steps" % len(steps))
    stats = json.load(open(os.path.join(work, "stats.json")))
    rt.check(stats["frames"] >= FRAMES and stats["decode_errors"] == 0,
             "frames %s, decode errors %s" % (stats["frames"], stats["decode_errors"]))
    picture = compare_images.load_png(os.path.join(work, "client", "last_frame.png"))
    own = compare_images.load_png(os.path.join(work, "view_%04d.png" % (STEPS - 1)))
    rt.check(picture.shape == own.shape, "client frame %s, simulation's render %s" % (picture.shape, own.shape))
    step10 = compare_images.load_png(os.path.join(work, "view_0010.png"))
    check_with_controls(picture, own, SSIM_MIN, label="client picture", out_dir=work,
                        earlier={"render of step 10": step10})


rt.run_test(main)
