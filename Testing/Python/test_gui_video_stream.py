"""Streaming from the ParaView GUI with the Video Streaming toolbar (issue 24):
paraview --script runs gui_video_stream.py, which presses Stream View, lets
the native client receive frames and turn the camera, checks the picture,
and releases it.

Run: /usr/bin/python3 test_gui_video_stream.py CLIENT_BINARY
"""
import os
import sys

import raysuite_testing as rt


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    result = rt.run_gui_script("gui_video_stream.py", "gui_video_stream.json",
                               env={"RAYSUITE_VIDEO_CLIENT": sys.argv[1]})
    rt.check_no_vtk_errors(open(os.path.join(rt.WORK_DIR, "paraview.log")).read(), "the GUI streaming session")
    print("streamed from the GUI at %s; SSIM and controls: %s; %s" % (result["url"], result["ssim"], result["grab"]))
    print("with a spreadsheet view active the toolbar said: %s" % result["refused"])


if __name__ == "__main__":
    rt.run_driver(main)
