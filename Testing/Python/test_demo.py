"""The README's demo pipeline runs and writes sensible pictures and files.

Run: /usr/bin/python3 test_demo.py
"""
import json
import os
import subprocess
import sys

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def main():
    out = os.path.join(rt.WORK_DIR, "demo")
    frame = os.path.join(rt.SOURCE_DIR, "Data", "Particles", "dam_break_frame_23_24389_particles.vtk")
    run = subprocess.run(rt.XVFB + ["pvbatch", os.path.join(rt.SOURCE_DIR, "Testing", "Demo", "raysuite_demo.py"),
                          "--input", frame, "--output", out], capture_output=True, text=True, timeout=300)
    if run.returncode != 0:
        raise AssertionError("demo failed:\n%s\n%s" % (run.stdout[-3000:], run.stderr[-3000:]))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    rt.check(summary["particles"] == 24389, "all particles in the output")
    rt.check(sum(summary["boundary_kinds"].values()) == 24389, "every particle classified")
    rt.check(0.05 < summary["estimated_smoothing_length"] < 0.2, "h of the dam break")
    kernels = summary["kernels"]
    rt.check(kernels["inner_spheres"] + kernels["kernels"] == 24389 and kernels["skipped"] == 0,
             "every particle is an inner sphere or a kernel: %s" % kernels)
    rt.check(len(summary["pictures"]) == 13, "13 pictures: %s" % summary["pictures"])
    ctdi = summary["contour_tree_depth_images"]
    rt.check(ctdi["explorer"]["256"]["branches"] <= 256 and ctdi["explorer"]["24"]["branches"] <= 24,
             "explorer at two simplification levels: %s" % ctdi["explorer"])
    rt.check(ctdi["explorer"]["24"]["fragments"] < ctdi["explorer"]["256"]["fragments"], "simplified: fewer fragments")
    rt.check(0 < ctdi["bundle_bytes"] < ctdi["input_bytes"], "bundle smaller than the volume: %s" % ctdi)
    tv = ctdi["task_volume_counters"]
    rt.check(tv["render_tasks"] > 0 and tv["blocks_empty"] > 0, "Task Volume rendered, skipping empty blocks: %s" % tv)
    ours = compare_images.load_png(os.path.join(out, "13_jet_task_volume.png"))
    theirs = compare_images.load_png(os.path.join(out, "12_jet_paraview_volume.png"))
    # Below the titles, which differ.
    # The two renderers differ in sampling and interpolation: measured RMSE
    # 0.25, largest difference 6 levels; the bounds are 3 and 2 times those.
    # The wrong pictures of compare_images (3-pixel shift: RMSE 1.0) fail them.
    against_paraview = dict(rmse_tol=0.75, pixel_tol=12, max_bad_fraction=0.001)
    r = compare_images.compare(ours[40:], theirs[40:], **against_paraview)
    rt.check(r.passed, "Task Volume and ParaView's volume rendering of the jet differ: %s" % r.message)
    rejected = compare_images.assert_rejects_wrong_pictures(theirs[40:], **against_paraview)
    print("Task Volume vs ParaView:", r.message, "; negative controls rejected:", rejected)
    rt.check(summary["fluid_surface_frame_counters"]["primary_rays"] == 960 * 640, "one ray per pixel")
    for name in summary["pictures"]:
        stats = compare_images.image_stats(compare_images.load_png(os.path.join(out, name)))
        rt.check(stats["foreground_fraction"] > 0.05, "%s is nearly empty: %s" % (name, stats))
    rt.check(os.path.getsize(os.path.join(out, summary["data"])) > 100000, "the .vtu holds the particles")
    print("demo ok:", summary["pictures"])


if __name__ == "__main__":
    rt.run_driver(main)
