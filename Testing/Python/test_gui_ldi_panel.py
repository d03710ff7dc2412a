"""The LDI Branches dock panel in the ParaView GUI: paraview --script runs
gui_ldi_panel.py, which drives the panel and checks the pipeline it builds.

Run: /usr/bin/python3 test_gui_ldi_panel.py
"""
import json
import os
import shutil

import raysuite_testing as rt


def panel_open_at_start():
    """Starts the GUI with the plugin loaded at start-up (PV_PLUGIN_PATH) and
    settings never saved before; returns whether the panel is open."""
    work = os.path.join(rt.WORK_DIR, "startup")
    shutil.rmtree(work, ignore_errors=True)  # ParaView saves its docks' state on exit
    os.makedirs(work)
    env = rt.gui_environment(work)
    env["PV_PLUGIN_PATH"] = os.path.dirname(rt.plugin_path("RaySuiteContourTreeDepthImages"))
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui_ldi_panel_startup.py")
    text = rt.run_logged(rt.XVFB + ["paraview", "--script=" + script, "--exit"], os.path.join(work, "paraview.log"),
                         timeout=240, env=env)
    result = json.load(open(os.path.join(work, "gui_ldi_startup.json")))
    rt.check(result["ok"], "the start-up check failed inside the GUI:\n%s\n%s" % (result.get("error"), text[-2000:]))
    return result["visible"]


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    # Closed by default (issue 24): before this, ParaView opened it on every start.
    rt.check(panel_open_at_start() == 0, "the LDI Branches panel is open at start-up with no LDI source")
    print("LDI Branches panel closed at start-up")
    result = rt.run_gui_script("gui_ldi_panel.py", "gui_ldi_panel.json")
    print("LDI Branches panel ok: %d branches, swatch error %g" % (result["branches"], result["swatch_error"]))
    print("panel said:", "; ".join(result["statuses"]))
    print("picked:", result["picked"], "colour edit:", result["color_edit"])


if __name__ == "__main__":
    rt.run_driver(main)
