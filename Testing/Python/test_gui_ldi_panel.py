"""The LDI Branches dock panel in the ParaView GUI: paraview --script runs
gui_ldi_panel.py, which drives the panel and checks the pipeline it builds.

Run: /usr/bin/python3 test_gui_ldi_panel.py
"""
import os

import raysuite_testing as rt


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    result = rt.run_gui_script("gui_ldi_panel.py", "gui_ldi_panel.json")
    print("LDI Branches panel ok: %d branches, swatch error %g" % (result["branches"], result["swatch_error"]))
    print("panel said:", "; ".join(result["statuses"]))


if __name__ == "__main__":
    rt.run_driver(main)
