"""Task Volume in the ParaView GUI: paraview --script runs gui_task_volume.py in the GUI's own view.

Run: /usr/bin/python3 test_gui_task_volume.py
"""
import os
import sys

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    result = rt.run_gui_script("gui_task_volume.py", "gui_task_volume.json")
    rt.check("Task Volume" in result["representations"], "no Task Volume in %s" % result["representations"])
    for picture, work in ((result["screenshot"], result["counters"]),
                          (result["offline_screenshot"], result["offline_counters"])):
        stats = compare_images.image_stats(compare_images.load_png(picture))
        rt.check(stats["foreground_fraction"] > 0.1, "the GUI's Task Volume shows nothing: %s" % stats)
        rt.check(work["render_tasks"] > 0 and work["samples"] > 0, "GUI frame counters: %s" % work)
    rt.check(result["offline_counters"]["bricks_read"] > 0, "offline bricks read: %s" % result["offline_counters"])
    print("GUI ok:", result["counters"], result["offline_counters"])


if __name__ == "__main__":
    rt.run_driver(main)
