"""Example benchmark payload for example_benchmark.json (run with pvbatch).

Renders a sphere tessellated with RES x RES facets and reports the time per
frame against the geometric error of the tessellation, the trade-off that
run_benchmarks.py is meant to show.

    xvfb-run -a pvbatch example_render.py RES [FRAMES]
"""
import json
import math
import sys
import time

from paraview.simple import GetActiveCamera, Render, Show, Sphere, CreateView

res = int(sys.argv[1])
frames = int(sys.argv[2]) if len(sys.argv) > 2 else 20
radius = 0.5

sphere = Sphere(Radius=radius, ThetaResolution=res, PhiResolution=res)
view = CreateView("RenderView")
view.ViewSize = [400, 400]
Show(sphere, view)
Render(view)  # the first frame pays for pipeline and OpenGL setup: not timed

start = time.perf_counter()
for _ in range(frames):
    GetActiveCamera().Azimuth(360.0 / frames)  # a changed camera forces a redraw
    Render(view)
seconds = (time.perf_counter() - start) / frames

print("RAYSUITE_METRICS " + json.dumps({
    "seconds": seconds,
    # Sagitta of one facet's chord: how far the flat facets sit off the sphere.
    "geometric_error": radius * (1 - math.cos(math.pi / res)),
    "cells": sphere.GetDataInformation().GetNumberOfCells(),
}))
