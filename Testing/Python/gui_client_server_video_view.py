"""Runs inside the ParaView GUI connected to a 2-rank pvserver
(paraview --server-url=cs://... --script=... --exit), see
test_client_server.py: a Render View (Video Delivery) in the GUI's layout
delivers interactive frames as H.264 and still frames lossless. Writes what
it saw to $RAYSUITE_WORK_DIR/gui_client_server_video_view.json.
"""
import os
import sys
import traceback

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt
from video_view_checks import VIDEO_SSIM_MIN, client_picture, counters, require_server_rendering, scene
from video_ssim_controls import check_with_controls

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

result = {"ok": False}
try:
    pvs._DisableFirstRenderCameraReset()
    result["ranks"] = sm.ActiveConnection.GetNumberOfDataPartitions()
    plugin = rt.plugin_path("RaySuiteVideoDelivery")
    pvs.LoadPlugin(plugin, remote=True, ns=globals())
    pvs.LoadPlugin(plugin, remote=False, ns=globals())
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
    video = pvs.CreateView("VideoRenderView")
    pvs.AssignViewToLayout(view=video)
    scene(video)
    require_server_rendering(video)
    # The GUI renders the new view itself too (interactive renders while
    # the layout settles): what follows is measured from here.
    result["before"] = counters(video)
    pvs.Render(video)
    result["after_still"] = counters(video)
    first_still = client_picture(video)  # 7 camera steps before the last: a negative control
    for step in range(8):
        video.CameraPosition = [30 - step, 40, 60 + step]
        video.SMProxy.InteractiveRender()
    result["after_interaction"] = counters(video)
    interactive = client_picture(video)
    pvs.Render(video)
    still = client_picture(video)
    compare_images.write_png(os.path.join(rt.WORK_DIR, "gui_video_interactive.png"), interactive)
    compare_images.write_png(os.path.join(rt.WORK_DIR, "gui_video_still.png"), still)
    # The lossless still of the previous camera step: a negative control.
    video.CameraPosition = [30 - 6, 40, 60 + 6]
    pvs.Render(video)
    previous_step = client_picture(video)
    video.CameraPosition = [30 - 7, 40, 60 + 7]
    pvs.Render(video)
    result["ssim_interactive_vs_still"] = float(compare_images.ssim(interactive, still))
    result["foreground"] = compare_images.image_stats(still)["foreground_fraction"]
    result["decoder"] = video.GetProperty("VideoCodecInUse").GetElement(0)
    rt.check(result["ranks"] == 2, "the server must run 2 ranks")
    before, after_still, moving = result["before"], result["after_still"], result["after_interaction"]
    still_render = {k: after_still[k] - before[k] for k in before}
    interaction = {k: moving[k] - after_still[k] for k in before}
    rt.check(still_render["lossless_frames"] >= 1 and still_render["video_frames"] == 0,
             "a still render is delivered lossless: %s" % still_render)
    rt.check(interaction["video_frames"] >= 8 and interaction["lossless_frames"] == 0,
             "interactive frames as video: %s" % interaction)
    video_bytes = interaction["bytes"] / float(interaction["video_frames"])
    lossless_bytes = still_render["bytes"] / float(still_render["lossless_frames"])
    rt.check(video_bytes * 4 < lossless_bytes, "video %.0f B against lossless %.0f B" % (video_bytes, lossless_bytes))
    rt.check(result["foreground"] > 0.05, "the GUI's video view shows nothing")
    # As in client_server_video_view.py: the previous step relatively, 7 steps earlier below the threshold.
    result["ssim"] = check_with_controls(interactive, still, VIDEO_SSIM_MIN, previous_step,
                                         "GUI interactive video frame", rt.WORK_DIR,
                                         earlier={"7 camera steps earlier": first_still},
                                         previous_below_threshold=False)
    result["ok"] = True
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
rt.write_report(result, "gui_client_server_video_view.json")
