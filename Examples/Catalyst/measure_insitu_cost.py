"""Cost per step of each Catalyst action of the in-situ example, against the
simulation step (Documentation/InSitu.md).

Run (from the build folder's environment):
  RAYSUITE_PLUGIN_DIR=build/lib/paraview-5.11/plugins /usr/bin/python3 \\
      Examples/Catalyst/measure_insitu_cost.py build/bin/raysuite-jet-simulation \\
      build/bin/raysuite-video-client [--size 48] [--steps 20] [--ranks 1 2] [--repeat 3] [--output cost.json]
Each configuration runs the simulation once under xvfb-run: no script (the
simulation alone), an empty Catalyst script (the adaptor's own cost), script
(a) (contour tree segmentation and a layered depth image bundle every 10
steps) and script (b) (Task Volume render and video push, one headless
client connected). The figures are medians over the steps after the first
(which holds the pipelines' set-up), of the slowest rank's seconds per step;
with --repeat R each configuration runs R times, interleaved, and the
median of the R medians is reported with their range (a shared machine's
load moves single runs).
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
XVFB = [os.path.join(os.path.dirname(HERE), "..", "Testing", "Tools", "xvfb-run-retry")]
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "..", "Testing", "Tools"))
from run_benchmarks import run_record  # noqa: E402
EMPTY = '''from paraview import catalyst
from paraview.simple import *
options = catalyst.Options()
producer = TrivialProducer(registrationName="input")
def catalyst_execute(info):
    producer.UpdatePipeline(info.time)
'''


def run(args, ranks, scripts, work, client=False):
    timing = os.path.join(work, "timing.json")
    env = dict(os.environ, RAYSUITE_INSITU_OUTPUT=work, RAYSUITE_VIDEO_PORT="0",
               RAYSUITE_VIDEO_CONNECTION_FILE=os.path.join(work, "video.json"),
               RAYSUITE_VIDEO_WAIT_CLIENT="30" if client else "0",
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = XVFB + ["mpiexec", "--oversubscribe", "-n", str(ranks), args.simulation, "--steps", str(args.steps),
                  "--size", str(args.size), "--timing", timing] + scripts
    with open(os.path.join(work, "log.txt"), "w") as log:
        sim = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
        if client:
            connection = os.path.join(work, "video.json")
            while not os.path.exists(connection) or os.path.getsize(connection) == 0:
                if sim.poll() is not None:
                    raise RuntimeError("the simulation ended before streaming, see " + log.name)
                time.sleep(0.2)
            viewer = subprocess.Popen([args.client, "--connection-file", connection, "--headless",
                                       "--seconds", "120"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        code = sim.wait(timeout=600)
        if client:
            viewer.terminate()
            viewer.wait()
    if code != 0:
        raise RuntimeError("the simulation failed, see " + os.path.join(work, "log.txt"))
    with open(timing) as f:
        t = json.load(f)
    return (statistics.median(t["simulation_seconds"][1:]), statistics.median(t["catalyst_seconds"][1:]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("simulation")
    parser.add_argument("client")
    parser.add_argument("--size", type=int, default=48)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--output", default="")
    args = parser.parse_args()
    record = run_record(HERE, [os.path.dirname(os.path.abspath(args.output))] if args.output else [])
    root = tempfile.mkdtemp(prefix="insitu-cost-")
    empty = os.path.join(root, "empty.py")
    with open(empty, "w") as f:
        f.write(EMPTY)
    actions = [("simulation only", [], False), ("empty Catalyst script", [empty], False),
               ("(a) segmentation + LDI bundle", [os.path.join(HERE, "catalyst_ldi_bundles.py")], False),
               ("(b) Task Volume + video stream", [os.path.join(HERE, "catalyst_video_stream.py")], True)]
    runs = {}
    for repeat in range(args.repeat):
        for ranks in args.ranks:
            for name, scripts, client in actions:
                work = os.path.join(root, "%d-%d-%s" % (repeat, ranks, name.split()[0].strip("()")))
                os.makedirs(work)
                runs.setdefault((ranks, name), []).append(run(args, ranks, scripts, work, client))
    results = []
    for (ranks, name), values in runs.items():
        sims, cats = [v[0] for v in values], [v[1] for v in values]
        sim, catalyst = statistics.median(sims), statistics.median(cats)
        results.append({"ranks": ranks, "action": name, "simulation_s": sim, "catalyst_s": catalyst,
                        "simulation_s_runs": sims, "catalyst_s_runs": cats})
        print("%d rank(s), %-32s simulation step %.4f s (%.4f-%.4f), Catalyst %.4f s (%.4f-%.4f): %.1fx the step"
              % (ranks, name, sim, min(sims), max(sims), catalyst, min(cats), max(cats), catalyst / sim), flush=True)
    report = {"machine": record, "size": args.size, "steps": args.steps, "substeps": 8, "repeat": args.repeat, "median_over": "steps 1..%d" % (args.steps - 1),
              "results": results}
    if args.output:
        with open(args.output, "w") as f:
            json.dump(report, f, indent=1)
    shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
