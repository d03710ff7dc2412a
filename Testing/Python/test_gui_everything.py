"""Every RaySuite filter, reader, writer, representation and view on valid
data in one ParaView GUI session, with no error-level message in its output
(issue 24), and a montage of what it showed.

Run: /usr/bin/python3 test_gui_everything.py
"""
import os
import sys

import numpy as np

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

EXPECTED = ("particle_neighborhoods", "fluid_surface", "fluid_surface_transparent_ao_shadows",
            "contour_tree_segmentation", "ldi_reader", "ldi_explorer", "task_volume", "task_volume_bricks",
            "task_volume_render_view", "video_render_view")


# The video view's still against the render view's: measured identical.
VIDEO_TOLERANCE = dict(rmse_tol=0.5, pixel_tol=2, max_bad_fraction=0.0005)


def montage(paths, out):
    pictures = [compare_images.load_png(p) for p in paths]
    rows = [np.concatenate(pictures[i:i + 3], axis=1) for i in range(0, len(pictures), 3)]
    compare_images.write_png(out, np.concatenate(rows, axis=0))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    result = rt.run_gui_script("gui_everything.py", "gui_everything.json")
    log = open(os.path.join(rt.WORK_DIR, "paraview.log")).read()
    rt.check_no_vtk_errors(log, "the GUI session showing every RaySuite part on valid data")
    shots = result["screenshots"]
    rt.check(tuple(shots) == EXPECTED, "screenshots: %s" % list(shots))
    for name, path in shots.items():
        stats = compare_images.image_stats(compare_images.load_png(path))
        rt.check(stats["foreground_fraction"] > 0.02, "%s shows nothing: %s" % (name, stats))
    # The video view shows what the render view shows (lossless still).
    same = compare_images.compare(shots["video_render_view"], shots["task_volume_render_view"], **VIDEO_TOLERANCE)
    print("Render View (Video Delivery) against the Render View:", same.message)
    rt.check(same.passed, "the video view's picture differs from the render view's: %s" % same.message)
    compare_images.assert_rejects_wrong_pictures(shots["task_volume_render_view"], **VIDEO_TOLERANCE)
    montage([shots[n] for n in EXPECTED if n != "task_volume_render_view"],
            os.path.join(rt.WORK_DIR, "gui_everything.png"))
    # Negative control: an error in a GUI session does reach the output checked.
    rt.run_gui_script("gui_error_control.py", "gui_error_control.json")
    control = open(os.path.join(rt.WORK_DIR, "paraview.log")).read()
    try:
        rt.check_no_vtk_errors(control, "control")
    except AssertionError:
        print("negative control: a reader error in the GUI is seen by the check")
    else:
        raise AssertionError("an LDI Reader error in the GUI left no error message in the checked output")
    print("every RaySuite part shown in the GUI without errors: %s" % ", ".join(EXPECTED))


if __name__ == "__main__":
    rt.run_driver(main)
