"""pvpython: a Catalyst Live client for the in-situ test, as the GUI's
Catalyst > Connect does it. Listens on PORT (paraview.live.ConnectToCatalyst),
writes READY once listening, extracts the simulation's "input" when it
connects, shows it as Task Volume in a render view, and after every update
records the extracted data (time, points, range of "jet"); after UPDATES
updates it saves the view as SCREENSHOT and REPORT (JSON), disconnects and
leaves.

Run: pvpython insitu_live_client.py PORT READY SCREENSHOT REPORT UPDATES
 or: RAYSUITE_LIVE_CLIENT_ARGS=$'PORT\nREADY\n...' paraview --script=insitu_live_client.py --exit
     (the GUI as the Live client)
"""
import json
import os
import sys
import time

from paraview.simple import *  # noqa: F401,F403
import paraview.simple as pvs
from paraview import live, servermanager

import raysuite_testing as rt

# In the ParaView GUI (paraview --script, which takes no arguments) the
# arguments come one per line in RAYSUITE_LIVE_CLIENT_ARGS.
IN_GUI = bool(os.environ.get("RAYSUITE_LIVE_CLIENT_ARGS"))
ARGS = os.environ["RAYSUITE_LIVE_CLIENT_ARGS"].split("\n") if IN_GUI else sys.argv[1:]
port, ready, screenshot, report_path, wanted = int(ARGS[0]), ARGS[1], ARGS[2], ARGS[3], int(ARGS[4])
state = {"connected": False, "updates": [], "closed": False, "shown": False}


def main():
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    if IN_GUI:  # the GUI's own view (a view outside its layout saves no picture)
        view = pvs.GetActiveViewOrCreate("RenderView")
        view.OrientationAxesVisibility, view.UseFXAA = 0, 0
    else:
        view = pvs.CreateRenderView(ViewSize=[320, 240], OrientationAxesVisibility=0, UseFXAA=0)
    link = live.ConnectToCatalyst("localhost", port)

    def connected(obj, event):
        state["connected"] = True
        live.ExtractCatalystData(obj, "input")

    def updated(obj, event):
        source = pvs.FindSource("input")
        if source is None:
            return
        if not state["shown"]:
            display = pvs.Show(source, view)
            display.SetRepresentationType("Task Volume")
            pvs.ColorBy(display, ("POINTS", "jet"))
            camera = view.GetActiveCamera()
            camera.SetFocalPoint(0.5, 0.5, 0.45)
            camera.SetPosition(0.5, -1.25, 0.75)
            camera.SetViewUp(0.0, 0.0, 1.0)
            state["shown"] = True
        pvs.Render(view)
        data = source.GetClientSideObject().GetOutputDataObject(0)
        info = source.GetDataInformation()
        jet = source.PointData["jet"]
        time_value = data.GetFieldData().GetArray("TimeValue") if data else None
        state["updates"].append({"time": time_value.GetValue(0) if time_value else None,
                                 "points": info.GetNumberOfPoints(), "jet_range": list(jet.GetRange()) if jet else None,
                                 "representation": str(pvs.GetDisplayProperties(source, view).Representation)})

    def closed(obj, event):
        state["closed"] = True

    link.AddObserver("ConnectionCreatedEvent", connected)
    link.AddObserver("UpdateEvent", updated)
    link.AddObserver("ConnectionClosedEvent", closed)
    open(ready, "w").close()
    end = time.time() + 60
    # One event at a time (live.ProcessServerNotifications() would go on as
    # long as the simulation sends).
    network = servermanager.vtkProcessModule.GetProcessModule().GetNetworkAccessManager()
    while time.time() < end and len(state["updates"]) < wanted and not state["closed"]:
        network.ProcessEvents(20)
    if state["shown"]:
        pvs.SaveScreenshot(screenshot, view, ImageResolution=[320, 240])
    with open(report_path, "w") as f:
        json.dump(state, f)
    link.RemoveObservers("UpdateEvent")
    link.RemoveObservers("ConnectionClosedEvent")
    # Disconnect (as the GUI's Catalyst > Disconnect): the simulation goes on
    # without Live; left open, the link would outlive this script and report
    # the simulation's end as a socket error.
    if not state["closed"]:
        link.GetClientSideObject().DropLiveInsituConnection()
    rt.check(state["connected"] and len(state["updates"]) >= wanted, "Live: %s" % state)
    # pvpython's own exit would wait for the simulation to end, and then
    # report its end as a socket error: leave now (the report is written).
    print("PASSED", flush=True)
    open(report_path + ".passed", "w").close()  # the GUI's Python prints to its own console
    sys.stdout.flush()
    os._exit(0)


rt.run_test(main)
