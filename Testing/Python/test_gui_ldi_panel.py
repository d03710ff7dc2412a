"""The LDI Branches dock panel in the ParaView GUI: paraview --script runs
gui_ldi_panel.py, which drives the panel and checks the pipeline it builds.

Run: /usr/bin/python3 test_gui_ldi_panel.py
"""
import json
import os

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    report = os.path.join(rt.WORK_DIR, "gui_ldi_panel.json")
    if os.path.exists(report):
        os.remove(report)
    # Retried on X server start-up failures; a non-zero exit fails here.
    text = rt.run_logged(rt.XVFB + ["paraview", "--script=" + os.path.join(HERE, "gui_ldi_panel.py"), "--exit"],
                         os.path.join(rt.WORK_DIR, "paraview.log"), timeout=240)
    rt.check(os.path.exists(report), "the GUI did not run the script:\n%s" % text[-3000:])
    result = json.load(open(report))
    rt.check(result["ok"], "the panel test failed inside the GUI:\n%s\npanel said: %s\n%s"
             % (result.get("error"), result.get("statuses"), text[-2000:]))
    print("LDI Branches panel ok: %d branches, swatch error %g" % (result["branches"], result["swatch_error"]))
    print("panel said:", "; ".join(result["statuses"]))


if __name__ == "__main__":
    rt.run_driver(main)
