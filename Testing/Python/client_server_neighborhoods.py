"""pvpython client of a 2-rank pvserver: Particle Neighborhoods runs on the server.

Usage: pvpython client_server_neighborhoods.py PORT INPUT OUTPUT_DIR BASELINE.png
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def server_against_client(view, display, out_dir, name):
    """The Fluid Surface rendered by both server ranks (sort-last, each rank
    its share of the kernels plus ghosts, composited by IceT) against the
    picture the client renders alone from all the particles (delivered).
    Returns the water's fraction of the server picture."""
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
    pvs.Render(view)
    surface_png = os.path.join(out_dir, "client_server_fluid_surface_%s.png" % name)
    pvs.SaveScreenshot(surface_png, view, ImageResolution=[480, 320])
    image = compare_images.load_png(surface_png).astype(float) / 255.0
    water = np.mean((image[..., 2] > image[..., 0] + 0.2) & (image[..., 2] > 0.3))
    rt.check(water > 0.03, "%s: the Fluid Surface rendered on the server shows no water (%.4f)" % (name, water))
    # Read on the server, where it rendered.
    probe = servermanager.misc.FluidSurfaceRankCounters(Display=display)
    probe.UpdatePropertyInformation()
    ranks = json.loads(probe.GetProperty("RankCounters").GetData())
    rt.check(len(ranks) == 2 and all(r["sort_last"] == 1 for r in ranks),
             "%s: not sort-last on the server: %s" % (name, ranks))
    total = sum(r["own_kernels"] for r in ranks)
    rt.check(all(r["own_kernels"] + r["ghost_kernels"] < 0.8 * total for r in ranks),
             "%s: a server rank held nearly every kernel: %s" % (name, ranks))
    transparent = display.Opacity < 1.0
    rt.check(all((r["composite_bytes"] > 0) == transparent for r in ranks),
             "%s: fragments exchanged only when transparent: %s" % (name, ranks))
    # (The counters below come from the client's copy of the display: the
    # rays of the server ranks are counted in mpi.FluidSurface.*.)
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 1e9
    pvs.Render(view)
    local_png = os.path.join(out_dir, "client_fluid_surface_%s.png" % name)
    pvs.SaveScreenshot(local_png, view, ImageResolution=[480, 320])
    display.SMProxy.UpdatePropertyInformation()
    rt.check(list(display.GetProperty("FrameCounters"))[0] == 480 * 320,
             "the client renders alone: every ray (is it really rendering locally?)")
    result = compare_images.assert_image_matches(surface_png, local_png, **RANKS_TOLERANCE)
    print("%s: 2 server ranks against the client alone: %s" % (name, result.message))
    compare_images.assert_rejects_wrong_pictures(local_png, **RANKS_TOLERANCE)
    return water


def main():
    port, source, out_dir, baseline = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
    pvs.Connect("localhost", port)
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == 2,
             "the server must run 2 ranks")
    # On both sides, as a user must: the plugin also adds the Fluid Surface
    # representation, whose class the client needs to create displays.
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=True, ns=globals())
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())

    pieces = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=rt.piece_source_script(source))
    f = ParticleNeighborhoods(Input=pieces)  # noqa: F821 - from the plugin
    f.UpdatePipeline()
    info = f.GetDataInformation()
    rt.check(info.GetPointDataInformation().GetArrayInformation("NeighborCount") is not None,
             "NeighborCount computed on the server")
    out = servermanager.Fetch(f)
    a = rt.point_arrays(out)
    rt.check(set(np.unique(a["Rank"])) == {0, 1}, "both server ranks held particles")
    h = rt.field_value(out, "EstimatedSmoothingLength")
    counts = rt.brute_force_counts(a["Points"], h)
    rt.check(np.array_equal(a["NeighborCount"], counts), "server counts differ from brute force")

    # Render on the server (composited over both ranks) and compare.
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
    view = pvs.CreateView("RenderView")
    view.ViewSize = [480, 320]
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    view.UseColorPaletteForBackground = 0
    display = pvs.Show(f, view)
    display.SetRepresentationType("Point Gaussian")  # particles need no vertex cells
    display.ShaderPreset = "Sphere"
    display.GaussianRadius = 0.025
    pvs.ColorBy(display, ("POINTS", "BoundaryKind"))
    lut = pvs.GetColorTransferFunction("BoundaryKind")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "inner", "1", "boundary", "2", "isolated", "3", "wall"]
    lut.IndexedColors = [0.23, 0.3, 0.75, 0.95, 0.6, 0.1, 0.85, 0.1, 0.1, 0.4, 0.4, 0.4]
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    pvs.Render(view)
    os.makedirs(out_dir, exist_ok=True)
    png = os.path.join(out_dir, "client_server_boundary_kind.png")
    pvs.SaveScreenshot(png, view, ImageResolution=[480, 320])
    stats = compare_images.image_stats(compare_images.load_png(png))
    rt.check(stats["foreground_fraction"] > 0.02, "the rendered image is empty: %s" % stats)
    result = compare_images.assert_image_matches(png, baseline, **BASELINE_TOLERANCE)
    print("boundary kinds against the baseline: %s" % result.message)
    compare_images.assert_rejects_wrong_pictures(baseline, **BASELINE_TOLERANCE)
    # The Fluid Surface rendered by both server ranks, composited by IceT.
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = [0.3, 0.55, 0.9]
    water = server_against_client(view, display, out_dir, "opaque")
    # Transparent: the server ranks blend their boxes' layers band by band.
    display.Opacity = 0.5
    server_against_client(view, display, out_dir, "transparent")
    print("client-server: %d particles on 2 ranks, h %.4f, image matches, surface covers %.1f%%"
          % (len(counts), h, 100 * water))


# Glyphs coloured by boundary kind against the stored baseline (measured
# RMSE 0.34, 0.002% of pixels off by more than 40; it was RMSE
# 8, which a flat-coloured picture passed), and the Fluid Surface of 2
# server ranks against the client's own; each rejects the plausible wrong
# pictures of compare_images.wrong_pictures.
BASELINE_TOLERANCE = dict(rmse_tol=1.2, pixel_tol=40, max_bad_fraction=0.001, shift=1)
# Measured: opaque RMSE 0.004, max 2; transparent (opacity 0.5, blended in
# bands) RMSE 0.095, max 9 in 0.0007% of pixels.
RANKS_TOLERANCE = dict(rmse_tol=0.5, pixel_tol=8, max_bad_fraction=0.0005, shift=0)

rt.run_test(main)
