"""In situ (Catalyst): Catalyst Live (Examples/Catalyst/catalyst_live.py).
A pvpython Live client (insitu_live_client.py, what the GUI's Catalyst >
Connect does) listens; the example simulation connects at every step, the
client extracts its "input" and shows it as Task Volume.

Run: /usr/bin/python3 test_insitu_live.py SIMULATION RANKS [gui]
(gui: the ParaView GUI, paraview --script, is the Live client instead of pvpython)
The client must get at least 5 updates, at increasing times that are the
simulation's own steps' times, of the whole 32^3 grid (also from 2 ranks),
whose values change from update to update; its picture must show the volume
(not only the background); no error-level message in either process.
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import time

import numpy as np

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
# 60 steps: the client takes its 5 updates (about one every other step) and
# disconnects well before the simulation ends, also on a loaded machine.
STEPS, SIZE, UPDATES = 60, 32, 5


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    simulation, ranks = sys.argv[1], int(sys.argv[2])
    gui = len(sys.argv) > 3 and sys.argv[3] == "gui"
    work = os.path.join(rt.WORK_DIR, "ranks%d%s" % (ranks, "-gui" if gui else ""))
    shutil.rmtree(work, ignore_errors=True)  # no marker of an earlier run
    os.makedirs(work)
    files = {k: os.path.join(work, k) for k in ("ready", "live.png", "live.json", "timing.json", "client.log")}
    port = free_port()
    with open(files["client.log"], "w") as log:
        args = [str(port), files["ready"], files["live.png"], files["live.json"], str(UPDATES)]
        script = os.path.join(HERE, "insitu_live_client.py")
        if gui:  # the ParaView GUI is the Live client
            command, env = rt.XVFB + ["paraview", "--script=" + script, "--exit"], rt.gui_environment(work)
            env["RAYSUITE_LIVE_CLIENT_ARGS"] = "\n".join(args)
        else:
            command, env = rt.XVFB + ["pvpython", script] + args, None
        client = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env=env)
        try:
            end = time.time() + 60
            while not os.path.exists(files["ready"]):
                rt.check(client.poll() is None and time.time() < end, "the Live client never listened:\n"
                         + open(files["client.log"]).read()[-3000:])
                time.sleep(0.2)
            env = dict(os.environ, RAYSUITE_CATALYST_LIVE_URL="localhost:%d" % port)
            text = rt.run_logged(rt.XVFB + ["mpiexec", "--oversubscribe", "-n", str(ranks), simulation, "--steps",
                                            str(STEPS), "--size", str(SIZE), "--timing", files["timing.json"],
                                            os.path.join(rt.SOURCE_DIR, "Examples", "Catalyst", "catalyst_live.py")],
                                 os.path.join(work, "simulation.log"), timeout=120, env=env)
            code = client.wait(timeout=60)
        finally:
            if client.poll() is None:
                os.killpg(client.pid, 9)
                client.wait()
    client_text = open(files["client.log"]).read()
    rt.check(code == 0 and os.path.exists(files["live.json"] + ".passed"),
             "the Live client failed:\n" + client_text[-3000:])
    rt.check_no_vtk_errors(text, "the simulation")
    rt.check_no_vtk_errors(client_text, "the Live client")
    times = json.load(open(files["timing.json"]))["times"]
    report = json.load(open(files["live.json"]))
    updates = report["updates"]
    print(json.dumps(updates, indent=1))
    rt.check(len(updates) >= UPDATES, "%d Live updates" % len(updates))
    got = [u["time"] for u in updates]
    rt.check(all(b > a for a, b in zip(got, got[1:])), "Live times do not increase: %s" % got)
    rt.check(all(min(abs(t - s) for s in times) <= 1e-9 for t in got), "Live times %s are not the simulation's %s"
             % (got, times))
    rt.check(all(u["points"] == SIZE ** 3 for u in updates), "not the whole grid: %s" % [u["points"] for u in updates])
    ranges = [tuple(u["jet_range"]) for u in updates]
    rt.check(len(set(ranges)) == len(ranges), "the data did not change between updates: %s" % ranges)
    rt.check(all("Task Volume" in u["representation"] for u in updates), "not shown as Task Volume")
    picture = compare_images.load_png(files["live.png"]).astype(np.int32)
    background = picture[0, 0]
    volume = np.abs(picture - background).max(axis=2) > 12
    print("Live picture: %.2f%% of the pixels show the volume" % (100.0 * volume.mean()))
    rt.check(volume.mean() > 0.005, "the Live picture shows the background only")


rt.run_test(main)
