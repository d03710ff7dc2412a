"""pvpython client of a 2-rank pvserver with a Render View (Video Delivery):
interactive frames come as H.264, still frames lossless; compared with a
plain Render View (ParaView's LZ4) showing the same scene.

Usage: pvpython client_server_video_view.py PORT - OUTPUT_DIR -
"""
import os
import sys

import paraview.simple as pvs
from paraview import servermanager
import raysuite_testing as rt
from video_view_checks import VIDEO_SSIM_MIN, client_picture, counters, require_server_rendering, scene
from video_ssim_controls import check_with_controls

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

# The lossless still against a plain Render View: measured identical (RMSE
# 0, largest difference 0); a little room for the GPU-less rasteriser. The wrong pictures of
# compare_images fail it (checked next to the comparison).
LOSSLESS_TOLERANCE = dict(rmse_tol=0.5, pixel_tol=2, max_bad_fraction=0.0005)


def main():
    port, out_dir = int(sys.argv[1]), sys.argv[3]
    os.makedirs(out_dir, exist_ok=True)
    pvs.Connect("localhost", port)
    # The cameras below, not a reset at each view's first render.
    pvs._DisableFirstRenderCameraReset()
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == 2, "the server must run 2 ranks")
    plugin = rt.plugin_path("RaySuiteVideoDelivery")
    pvs.LoadPlugin(plugin, remote=True, ns=globals())
    pvs.LoadPlugin(plugin, remote=False, ns=globals())
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0

    plain = pvs.CreateView("RenderView")
    scene(plain)
    pvs.Render(plain)
    reference = client_picture(plain)

    video = pvs.CreateView("VideoRenderView")
    scene(video)
    require_server_rendering(video)
    pvs.Render(video)
    still = client_picture(video)
    after_still = counters(video)
    print("after a still render:", after_still)
    rt.check(after_still["lossless_frames"] >= 1 and after_still["video_frames"] == 0,
             "a still render is delivered lossless: %s" % after_still)
    compare_images.write_png(os.path.join(out_dir, "plain_still.png"), reference)
    compare_images.write_png(os.path.join(out_dir, "video_first_still.png"), still)
    result = compare_images.compare(still, reference, **LOSSLESS_TOLERANCE)
    print("still frame vs ParaView's Render View:", result.message)
    rt.check(result.passed, "the lossless frame differs from ParaView's own: %s" % result.message)
    rejected = compare_images.assert_rejects_wrong_pictures(reference, **LOSSLESS_TOLERANCE)
    print("lossless still, negative controls rejected:", "; ".join(rejected))

    # Interaction: lossy video frames, one stream (one key frame), far fewer bytes.
    bytes_before = after_still["bytes"]
    for step in range(8):
        video.CameraPosition = [30 - step, 40, 60 + step]
        video.SMProxy.InteractiveRender()
    moving = counters(video)
    print("after 8 interactive renders:", moving, "decoder:", video.GetProperty("VideoCodecInUse").GetElement(0))
    rt.check(moving["video_frames"] == 8, "8 interactive frames as video: %s" % moving)
    rt.check(moving["key_frames"] == 1, "one key frame, then predicted frames: %s" % moving)
    video_bytes = (moving["bytes"] - bytes_before) / 8.0
    lossless_bytes = bytes_before / float(after_still["lossless_frames"])
    print("bytes per frame: video %.0f, lossless LZ4 %.0f" % (video_bytes, lossless_bytes))
    rt.check(video_bytes * 4 < lossless_bytes, "video frames are much smaller than LZ4 frames")
    interactive = client_picture(video)
    # The lossless stills of the previous camera step (a negative control)
    # and of the interactive frame's own.
    video.CameraPosition = [30 - 6, 40, 60 + 6]
    pvs.Render(video)
    previous_step = client_picture(video)
    video.CameraPosition = [30 - 7, 40, 60 + 7]
    pvs.Render(video)
    still_again = client_picture(video)
    compare_images.write_png(os.path.join(out_dir, "video_interactive.png"), interactive)
    compare_images.write_png(os.path.join(out_dir, "video_still.png"), still_again)
    # One camera step (1 of 78 units) changes the picture less than the codec
    # does (measured: SSIM 0.980 against the good frame's 0.985), so that
    # control is relative: the frame is nearer its own camera's still. The
    # still of 7 steps earlier (the first one) must fail the threshold.
    check_with_controls(interactive, still_again, VIDEO_SSIM_MIN, previous_step, "interactive video frame", out_dir,
                        earlier={"7 camera steps earlier": still}, previous_below_threshold=False)
    rt.finish_views()


rt.run_test(main)
