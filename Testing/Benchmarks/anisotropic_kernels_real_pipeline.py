"""Anisotropic Kernels on real data at scale (issue 23): copies of the real
dam-break frame (24,389 SPH particles, splashing; no velocity array, as a
user who just opens positions has), h estimated or given.

Usage: xvfb-run -a pvbatch anisotropic_kernels_real_pipeline.py COPIES MODE
COPIES copies of Data/Particles/dam_break_frame_23_24389_particles.vtk on a
grid in x and z (86 copies: 2.10M particles; dam_break_copies.py). MODE
'estimate' runs the filter with its defaults (h estimated, kinds classified); 'given' takes h
and kinds from arrays that Particle Neighborhoods computed once before.
The tiled set (with those arrays) is written once to
$RAYSUITE_BENCH_DATA/dam_break_copies_COPIES.vtp by a separate pvbatch
process, so the measured process only reads it. Prints RAYSUITE_METRICS
with the filter time, throughput, peak memory added per particle
(ru_maxrss after the filter minus before it, the reader's output already in
memory), the CPU seconds of the filter (user + system: less noisy than the
wall time on a shared machine) and the filter's own step times (PreprocessingSeconds).
"""
import json
import os
import resource
import subprocess
import sys
import time

import paraview.simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dam_break_copies import tiled_polydata, write_polydata  # noqa: E402

PLUGIN = os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so")


def make_copies(copies, path):
    """The tiled set with the smoothing length and kinds Particle Neighborhoods estimates."""
    tiled = tiled_polydata(copies)
    pvs.LoadPlugin(PLUGIN, remote=False, ns=globals())
    source = pvs.TrivialProducer()
    source.GetClientSideObject().SetOutput(tiled)
    hoods = ParticleNeighborhoods(Input=source)  # noqa: F821 - from the plugin
    hoods.UpdatePipeline()
    result = pvs.servermanager.Fetch(hoods)
    for name in ("SmoothingLength", "BoundaryKind"):
        tiled.GetPointData().AddArray(result.GetPointData().GetArray(name))
    write_polydata(tiled, path)


def main():
    copies, mode = int(sys.argv[1]), sys.argv[2]
    folder = os.environ.get("RAYSUITE_BENCH_DATA", "/tmp")
    path = os.path.join(folder, "dam_break_copies_%d.vtp" % copies)
    if len(sys.argv) > 3 and sys.argv[3] == "make":
        make_copies(copies, path)
        return
    if not os.path.exists(path):
        os.makedirs(folder, exist_ok=True)
        subprocess.run([sys.executable if "pvbatch" in sys.executable else "pvbatch", os.path.abspath(__file__),
                        str(copies), mode, "make"], check=True)
    pvs.LoadPlugin(PLUGIN, remote=False, ns=globals())
    reader = pvs.XMLPolyDataReader(FileName=[path])
    reader.UpdatePipeline()
    f = AnisotropicKernels(Input=reader, UseVelocity=0)  # noqa: F821 - from the plugin
    if mode == "given":  # the arrays make_copies wrote
        pvs.SetProperties(f, SmoothingLengthSource="Array", SmoothingLengthArray=["POINTS", "SmoothingLength"],
                          BoundaryKindSource="Array", BoundaryKindArray=["POINTS", "BoundaryKind"])
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    cpu = resource.getrusage(resource.RUSAGE_SELF)
    start = time.perf_counter()
    f.UpdatePipeline()
    seconds = time.perf_counter() - start
    used = resource.getrusage(resource.RUSAGE_SELF)
    added = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
    n = f.GetDataInformation().GetNumberOfPoints()
    steps = f.GetClientSideObject().GetOutput().GetFieldData().GetArray("PreprocessingSeconds")
    metrics = {"seconds": seconds, "particles": n, "particles_per_second": n / seconds,
               "peak_bytes_per_particle": added / n,
               "cpu_seconds": used.ru_utime + used.ru_stime - cpu.ru_utime - cpu.ru_stime}
    for c in range(steps.GetNumberOfComponents()):
        metrics["step_" + steps.GetComponentName(c).replace(" ", "_")] = steps.GetComponent(0, c)
    print("RAYSUITE_METRICS " + json.dumps(metrics))


main()
