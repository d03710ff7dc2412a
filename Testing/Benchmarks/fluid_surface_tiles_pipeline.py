"""Fluid Surface camera rays: per-tile kernel lists (Screen Tile Size 8) against
Embree's BVH for every ray (0), alternating in one pvbatch session.

Usage: xvfb-run -a pvbatch fluid_surface_tiles_pipeline.py SCENE WIDTH HEIGHT
SCENE is "dam_break" (the shared frame, the accuracy benchmark's view) or a
particle count (generated FPM-like particles in $RAYSUITE_BENCH_DATA, reset
camera). Prints RAYSUITE_METRICS with the median over 3 alternating rounds of
the median of 5 re-renders for each tile size, and their ratio.
"""
import json
import os
import statistics
import sys

import paraview.simple as pvs

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SOURCE, "Testing", "Tools"))
from render_timing import median_frame_seconds  # noqa: E402
scene, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
               remote=False, ns=globals())
view = pvs.CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
if scene == "dam_break":
    reader = pvs.LegacyVTKReader(FileNames=[os.path.join(SOURCE, "Data", "Particles",
                                                         "dam_break_frame_23_24389_particles.vtk")])
else:
    path = os.path.join(os.environ.get("RAYSUITE_BENCH_DATA", "."), "particles_%s.vtp" % scene)
    if not os.path.exists(path):
        raise SystemExit("missing %s: Data/generate_particles.py --count %s --seed 1 --output %s" % (path, scene, path))
    reader = pvs.XMLPolyDataReader(FileName=[path])
display = pvs.Show(reader, view)
display.SetRepresentationType("Fluid Surface")
display.ColorArrayName = ["POINTS", ""]
if scene == "dam_break":
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
else:
    view.ResetCamera()
pvs.Render(view)  # preprocessing
rounds = {0: [], 8: []}
for _ in range(3):
    for tile in rounds:
        display.ScreenTileSize = tile
        pvs.Render(view)  # the scene is rebuilt with the new setting
        rounds[tile].append(median_frame_seconds(view, 5))
bvh, tiles = statistics.median(rounds[0]), statistics.median(rounds[8])
print("RAYSUITE_METRICS " + json.dumps({"seconds": tiles, "bvh_seconds": bvh, "tiles_seconds": tiles,
                                        "speedup": bvh / tiles}))
