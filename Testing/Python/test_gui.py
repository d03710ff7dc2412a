"""The plugin in the ParaView GUI: paraview --script runs the filter in the GUI's view.

Run: /usr/bin/python3 test_gui.py
"""
import json
import os
import subprocess
import sys

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    out = os.path.join(rt.WORK_DIR, "gui_result.json")
    if os.path.exists(out):
        os.remove(out)
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui_particle_neighborhoods.py")
    run = subprocess.run(rt.XVFB + ["paraview", "--script=" + script, "--exit"],
                         capture_output=True, text=True, timeout=240)
    rt.check(os.path.exists(out), "the GUI did not run the script (rc %d):\n%s" % (run.returncode, run.stderr[-3000:]))
    with open(out) as f:
        result = json.load(f)
    rt.check(result["ok"], "the script failed inside the GUI:\n%s" % result.get("error"))
    rt.check(result["points"] == 24389, "points %s" % result["points"])
    for name in ("SmoothingLength", "NeighborCount", "BoundaryKind"):
        rt.check(name in result["arrays"], "%s missing in the GUI pipeline" % name)
    rt.check(result["kind_range"] == [0, 2], "kinds %s" % result["kind_range"])
    stats = compare_images.image_stats(compare_images.load_png(result["screenshot"]))
    rt.check(stats["foreground_fraction"] > 0.05, "empty GUI view: %s" % stats)
    rt.check("Fluid Surface" in result["representations"], "no Fluid Surface in %s" % result["representations"])
    image = compare_images.load_png(result["surface_screenshot"]).astype(float) / 255.0
    water = (image[..., 2] > image[..., 0] + 0.15) & (image[..., 2] > 0.3)
    rt.check(water.mean() > 0.02, "the GUI's Fluid Surface shows no water (%.4f)" % water.mean())
    counters = result["surface_counters"]
    rt.check(counters[0] == 400 * 300 and counters[7] > 0, "GUI frame counters: %s" % counters)
    rt.check(run.returncode == 0, "paraview exited with %d" % run.returncode)
    # Valid input, files without velocity among them: warnings, no errors.
    rt.check_no_vtk_errors(run.stdout + run.stderr, "the GUI session")
    print("GUI ok:", result["arrays"])


if __name__ == "__main__":
    rt.run_driver(main)
