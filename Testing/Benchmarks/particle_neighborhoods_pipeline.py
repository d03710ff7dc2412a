"""Whole-pipeline benchmark case: generated particles -> Particle Neighborhoods.

Usage: xvfb-run -a pvbatch particle_neighborhoods_pipeline.py COUNT MODE
reads $RAYSUITE_BENCH_DATA/particles_COUNT.vtp (made by ./raysuite.sh bench).
MODE is 'estimate' (h from the spacing) or 'given' (the file's h array).
Prints RAYSUITE_METRICS with the filter time (reader excluded).
"""
import json
import os
import sys
import time

import paraview.simple as pvs

count, mode = sys.argv[1], sys.argv[2]
path = os.path.join(os.environ["RAYSUITE_BENCH_DATA"], "particles_%s.vtp" % count)
folder = os.environ["RAYSUITE_PLUGIN_DIR"]
pvs.LoadPlugin(os.path.join(folder, "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"), remote=False, ns=globals())
reader = pvs.XMLPolyDataReader(FileName=[path])
reader.UpdatePipeline()
f = ParticleNeighborhoods(Input=reader)  # noqa: F821 - from the plugin
if mode == "given":
    f.SmoothingLengthSource = "Array"
    f.SmoothingLengthArray = ["POINTS", "h"]
start = time.perf_counter()
f.UpdatePipeline()
seconds = time.perf_counter() - start
n = f.GetDataInformation().GetNumberOfPoints()
print("RAYSUITE_METRICS " + json.dumps({"seconds": seconds, "particles": n,
                                        "particles_per_second": n / seconds}))
