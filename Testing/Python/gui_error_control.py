"""Runs inside the ParaView GUI, see test_gui_everything.py: the negative
control of its error check. An LDI Reader on a file that is no bundle must
put its error message into the output the driver checks."""
import json
import os

import paraview.simple as pvs

import raysuite_testing as rt

pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
bad = os.path.join(rt.WORK_DIR, "not_a_bundle.ctdi")
with open(bad, "w") as f:
    f.write("not HDF5\n")
LDIReader(FileName=bad).UpdatePipeline()  # noqa: F821 - from the plugin
with open(os.path.join(rt.WORK_DIR, "gui_error_control.json"), "w") as f:
    json.dump({"ok": True}, f)
