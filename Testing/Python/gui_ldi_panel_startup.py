"""Runs inside the ParaView GUI started with the ContourTreeDepthImages plugin
loaded at start-up (PV_PLUGIN_PATH), see test_gui_ldi_panel.py: writes
whether the LDI Branches panel is open ($RAYSUITE_WORK_DIR/gui_ldi_startup.json).
"""
import json
import os
import traceback

from paraview import servermanager as sm

import raysuite_testing as rt

result = {"ok": False}
try:
    panel = sm.ProxyManager().GetProxy("raysuite_panels", "LDIBranches")
    rt.check(panel is not None, "the plugin loaded at start-up made no LDI Branches panel")
    result = {"ok": True, "visible": panel.GetProperty("PanelVisible").GetElement(0)}
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
with open(os.path.join(rt.WORK_DIR, "gui_ldi_startup.json"), "w") as f:
    json.dump(result, f)
