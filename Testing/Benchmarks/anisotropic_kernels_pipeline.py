"""Whole-pipeline benchmark case: generated particles -> Anisotropic Kernels.

Usage: xvfb-run -a pvbatch anisotropic_kernels_pipeline.py COUNT MODE
reads $RAYSUITE_BENCH_DATA/particles_COUNT.vtp (made by ./raysuite.sh bench).
MODE 'given' takes h and kinds from the file's arrays, 'estimate' estimates
h and classifies kinds first. Prints RAYSUITE_METRICS with the filter time
and the peak memory it added per particle (ru_maxrss after the filter minus
before it, the reader's output already in memory).
"""
import json
import os
import resource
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
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
start = time.perf_counter()
f.UpdatePipeline()
seconds = time.perf_counter() - start
added = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
n = f.GetDataInformation().GetNumberOfPoints()
print("RAYSUITE_METRICS " + json.dumps({"seconds": seconds, "particles": n, "particles_per_second": n / seconds,
                                        "peak_bytes_per_particle": added / n}))
