"""Render View (Video Delivery) in the ParaView GUI: paraview --script runs gui_video_view.py.

Run: /usr/bin/python3 test_gui_video_view.py
"""
import os
import sys

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402
import video_ssim_controls  # noqa: E402


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    result = rt.run_gui_script("gui_video_view.py", "gui_video_view.json")
    rt.check(result["label"] == "Render View (Video Delivery)", "view label: %s" % result["label"])
    rt.check("VideoRenderView" in result["views"], "the GUI has no video view: %s" % result["views"])
    rt.check(result["codec"] == "h264" and result["bit_rate"] == 16, "defaults: %s" % result)
    plain = compare_images.load_png(result["screenshots"]["plain"])
    video = compare_images.load_png(result["screenshots"]["video"])
    stats = compare_images.image_stats(video)
    rt.check(stats["foreground_fraction"] > 0.05, "the video view shows nothing: %s" % stats)
    # Builtin session: nothing is compressed, the picture is the render view's.
    # Measured SSIM 1.0000 (builtin: the picture is not encoded); the
    # background only (0.853) and mirrored (0.836) render views fail it.
    scores = video_ssim_controls.check_with_controls(video, plain, 0.999, label="GUI video view")
    print("GUI ok: SSIM %s, %s" % (scores, stats))


if __name__ == "__main__":
    rt.run_driver(main)
