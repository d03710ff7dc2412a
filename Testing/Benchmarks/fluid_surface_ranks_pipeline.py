"""Fluid Surface data-parallel benchmark: per-rank memory and CPU over Show
and the first Render, at N ranks.

Usage: mpirun -np N pvbatch --symmetric fluid_surface_ranks_pipeline.py COUNT OUT_DIR
The scene is copies of the real dam-break frame on a grid of 8 columns
along x (about COUNT particles); each rank makes only the columns of its
x slab, as a simulation split by slabs holds them, in a Programmable
Source. Every rank measures its own VmHWM growth (/proc/self/status) and
CPU time (getrusage) over Show + the first Render at 960x540 (opaque, solid
colour), writes them to OUT_DIR/rank_R.json, and rank 0 prints
RAYSUITE_METRICS: the largest per-rank growth and CPU, their sums, the
bytes each rank moved in the sort-last exchange, and the wall time.
"""
import builtins
import json
import os
import resource
import sys
import time

import paraview.simple as pvs
from paraview import servermanager

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rank_files  # noqa: E402 - beside this script

DAM_BREAK = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                         "Data", "Particles", "dam_break_frame_23_24389_particles.vtk")
COLUMNS = 8

PIECE = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
from vtkmodules.vtkIOLegacy import vtkGenericDataObjectReader
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
reader = vtkGenericDataObjectReader()
reader.SetFileName({path!r})
reader.Update()
frame = reader.GetOutput()
xyz = vtk_to_numpy(frame.GetPoints().GetData())
velocity = vtk_to_numpy(frame.GetPointData().GetArray("velocity"))
info = self.GetOutputInformation(0)
piece, pieces = info.Get(sddp.UPDATE_PIECE_NUMBER()), info.Get(sddp.UPDATE_NUMBER_OF_PIECES())
rows = {rows}
size = xyz.max(axis=0) - xyz.min(axis=0)
step = size * 1.05
first, last = piece * {columns} // pieces, (piece + 1) * {columns} // pieces
parts, speeds = [], []
for i in range(first, last):
    for k in range(rows):
        parts.append(xyz + np.array([i * step[0], 0.0, k * step[2]], dtype=xyz.dtype))
        speeds.append(velocity)
out = self.GetPolyDataOutput()
points = vtkPoints()
points.SetData(numpy_to_vtk(np.ascontiguousarray(np.concatenate(parts) if parts else xyz[:0]), deep=True))
out.SetPoints(points)
v = numpy_to_vtk(np.ascontiguousarray(np.concatenate(speeds) if speeds else velocity[:0]), deep=True)
v.SetName("velocity")
out.GetPointData().AddArray(v)
"""


def high_water_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmHWM in /proc/self/status")


def cpu_seconds():
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


# pvbatch runs scripts with VTK's array algorithms (max, sum) in scope:
# the builtins are named explicitly below.
def main():
    count, out_dir = int(sys.argv[1]), sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    controller = servermanager.vtkProcessModule.GetProcessModule().GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    rows = builtins.max(1, -(-count // (24389 * COLUMNS)))
    pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
                   remote=False)
    source = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData",
                                    Script=PIECE.format(path=DAM_BREAK, rows=rows, columns=COLUMNS))
    source.UpdatePipeline()  # the simulation's data: not counted
    view = pvs.CreateView("RenderView")
    view.ViewSize = [960, 540]
    view.OrientationAxesVisibility = 0
    controller.Barrier()
    hwm, cpu, start = high_water_bytes(), cpu_seconds(), time.perf_counter()
    display = pvs.Show(source, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    view.ResetCamera(False)
    pvs.Render(view)
    mine = {"rank": rank, "growth_bytes": high_water_bytes() - hwm, "cpu_seconds": cpu_seconds() - cpu,
            "wall_seconds": time.perf_counter() - start}
    display.SMProxy.UpdatePropertyInformation()
    counters = list(display.GetProperty("FrameCounters"))
    mine.update({"own_kernels": counters[11], "ghost_kernels": counters[12], "bytes_exchanged": counters[13],
                 "sort_last": counters[14]})
    rank_files.write_rank(out_dir, rank, mine)
    controller.Barrier()
    if rank == 0:
        every = rank_files.read_ranks(out_dir, ranks)
        metrics = {
            "ranks": ranks, "particles": 24389 * COLUMNS * rows,
            "max_growth_mib": builtins.max(e["growth_bytes"] for e in every) / 2**20,
            "sum_growth_mib": builtins.sum(e["growth_bytes"] for e in every) / 2**20,
            "max_cpu_seconds": builtins.max(e["cpu_seconds"] for e in every),
            "sum_cpu_seconds": builtins.sum(e["cpu_seconds"] for e in every),
            "max_bytes_exchanged": builtins.max(e["bytes_exchanged"] for e in every),
            "seconds": builtins.max(e["wall_seconds"] for e in every),
            "per_rank": every,
        }
        print("RAYSUITE_METRICS " + json.dumps(metrics), flush=True)


main()
