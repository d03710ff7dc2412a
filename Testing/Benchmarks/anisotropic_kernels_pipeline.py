"""Whole-pipeline benchmark case: generated particles -> Anisotropic Kernels.

Usage: xvfb-run -a pvbatch anisotropic_kernels_pipeline.py COUNT MODE
reads $RAYSUITE_BENCH_DATA/particles_COUNT.vtp (made by ./raysuite.sh bench).
MODE 'given' takes h and kinds from the file's arrays, 'estimate' estimates
h and classifies kinds first. Prints RAYSUITE_METRICS with the filter time.
"""
import json
import os
import sys
import time

import paraview.simple as pvs

count, mode = sys.argv[1], sys.argv[2]
pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
               remote=False, ns=globals())
reader = pvs.XMLPolyDataReader(FileName=[os.path.join(os.environ["RAYSUITE_BENCH_DATA"], "particles_%s.vtp" % count)])
reader.UpdatePipeline()
f = AnisotropicKernels(Input=reader, VelocityArray=["POINTS", "velocity"])  # noqa: F821 - from the plugin
if mode == "given":
    f.SmoothingLengthSource = "Array"
    f.SmoothingLengthArray = ["POINTS", "h"]
    f.BoundaryKindSource = "Array"
    f.BoundaryKindArray = ["POINTS", "BoundaryKind"]
start = time.perf_counter()
f.UpdatePipeline()
seconds = time.perf_counter() - start
n = f.GetDataInformation().GetNumberOfPoints()
print("RAYSUITE_METRICS " + json.dumps({"seconds": seconds, "particles": n, "particles_per_second": n / seconds}))
