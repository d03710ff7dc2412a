"""Catalyst script (c): Catalyst Live. The simulation offers its data
("input") to a ParaView GUI (Catalyst > Connect...) or a pvpython client
(paraview.live.ConnectToCatalyst) listening at RAYSUITE_CATALYST_LIVE_URL
(default localhost:22222), every step. In the GUI, load the RaySuite plugins
(Tools > Manage Plugins, or PV_PLUGIN_PATH), click the eye next to "input" in
the Pipeline Browser to extract it, and show it as Task Volume (or segment
it with Contour Tree Segmentation there). Pausing in the GUI pauses the
simulation.
"""
import os

from paraview import catalyst
import paraview.simple as pvs

options = catalyst.Options()
options.GlobalTrigger = "TimeStep"
options.EnableCatalystLive = 1
options.CatalystLiveTrigger = "TimeStep"
options.CatalystLiveURL = os.environ.get("RAYSUITE_CATALYST_LIVE_URL", "localhost:22222")

producer = pvs.TrivialProducer(registrationName="input")


def catalyst_execute(info):
    pass  # Live takes what the client asks for, after each step
