"""Contour Tree Segmentation over MPI ranks: per-rank memory growth and CPU.

Usage: mpirun -np N pvbatch --symmetric ctdi_ranks_pipeline.py FIELD OUT_DIR [--writer]
FIELD: jetS (the generated jet of Data/generate_volume.py, S^3 float32),
jetSu8 (the same quantised to uint8), noiseS (uniform float32 noise, S^3).
The volume is written once to /tmp (rank 0) and read by ParaView's own XML
image reader, which gives each rank its piece (not counted). Each rank then
measures, over Contour Tree Segmentation (256 branches) and, with --writer,
over the depth-image bundle writer (640x360, one camera), its peak memory
growth (VmHWM after the step minus VmRSS before it, the peak reset first
through /proc/self/clear_refs) and its CPU time (getrusage); rank 0 prints
RAYSUITE_METRICS with the largest and summed figures, the bytes each rank
moved, a digest of the branch table (equal at every N) and the wall time.
"""
import builtins
import hashlib
import json
import os
import resource
import subprocess
import sys
import time

import paraview.simple as pvs
from paraview import servermanager
from vtkmodules.vtkCommonCore import vtkIntArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rank_files  # noqa: E402 - beside this script

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def memory_kib(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise RuntimeError("no %s in /proc/self/status" % key)


def reset_peak():
    """VmHWM back to the current RSS (Linux: clear_refs 5)."""
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def cpu_seconds():
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def volume_path(field):
    """Writes the volume once; returns its path."""
    path = "/tmp/raysuite_ctdi_ranks_%s.vti" % field
    if os.path.exists(path):
        return path
    if field.startswith("jet"):
        size, kind = (int(field[3:-2]), "uint8") if field.endswith("u8") else (int(field[3:]), "float32")
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "Data", "generate_volume.py"), "--size", str(size),
                        "--seed", "1", "--type", kind, "--output", path[:-4] + ".part.vti"], check=True,
                       stdout=subprocess.DEVNULL)
    else:
        import numpy as np
        from vtkmodules.util.numpy_support import numpy_to_vtk
        from vtkmodules.vtkCommonDataModel import vtkImageData
        from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
        size = int(field[5:])
        image = vtkImageData()
        image.SetDimensions(size, size, size)
        values = numpy_to_vtk(np.random.default_rng(1).random(size ** 3, dtype=np.float32), deep=True)
        values.SetName("noise")
        image.GetPointData().SetScalars(values)
        writer = vtkXMLImageDataWriter()
        writer.SetInputData(image)
        writer.SetFileName(path[:-4] + ".part.vti")
        writer.Write()
    os.rename(path[:-4] + ".part.vti", path)
    return path


def measured(step):
    reset_peak()
    rss, cpu, start = memory_kib("VmRSS"), cpu_seconds(), time.perf_counter()
    step()
    return {"growth_bytes": (memory_kib("VmHWM") - rss) * 1024, "cpu_seconds": cpu_seconds() - cpu,
            "wall_seconds": time.perf_counter() - start}


def main():
    field, out_dir = sys.argv[1], sys.argv[2]
    writer = "--writer" in sys.argv[3:]
    os.makedirs(out_dir, exist_ok=True)
    controller = servermanager.vtkProcessModule.GetProcessModule().GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    # Rank 0 writes the volume; every rank learns whether it could, so that
    # a failure there does not leave the others waiting.
    ok = vtkIntArray()
    ok.InsertNextValue(1)
    if rank == 0:
        try:
            volume_path(field)
        except Exception as e:  # noqa: BLE001 - reported, then every rank stops
            print("could not write the volume: %s" % e, file=sys.stderr)
            ok.SetValue(0, 0)
    controller.Broadcast(ok, 0)
    if ok.GetValue(0) != 1:
        sys.exit(1)
    pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteContourTreeDepthImages",
                                "RaySuiteContourTreeDepthImages.so"), remote=False, ns=globals())
    reader = pvs.XMLImageDataReader(FileName=[volume_path(field)])
    reader.UpdatePipeline()  # the data as a simulation holds it: not counted
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=256)  # noqa: F821 - from the plugin
    controller.Barrier()
    mine = {"rank": rank, "segmentation": measured(seg.UpdatePipeline)}
    local = seg.GetClientSideObject().GetOutputDataObject(0)
    counters = local.GetFieldData().GetArray("ContourTreeRankCounters")
    mine["vertices"], mine["boundary_vertices"], mine["received_vertices"], mine["bytes_moved"] = \
        [counters.GetComponent(rank, c) for c in range(4)]
    names, cpu = (local.GetFieldData().GetAbstractArray(n) for n in ("ContourTreeSteps", "ContourTreeCpuSeconds"))
    mine["step_cpu_seconds"] = {names.GetValue(i): cpu.GetValue(i) for i in range(names.GetNumberOfValues())}
    if rank == 0:
        table = seg.GetClientSideObject().GetOutputDataObject(1)
        digest = hashlib.sha1()
        for i in range(table.GetNumberOfColumns()):
            column = table.GetColumn(i)
            digest.update(repr([column.GetTuple(j) for j in range(column.GetNumberOfTuples())]).encode())
        mine["branches"], mine["table_digest"] = table.GetNumberOfRows(), digest.hexdigest()[:12]
    if writer:
        controller.Barrier()
        bundle = os.path.join(out_dir, "bundle.ctdi")
        mine["writer"] = measured(lambda: pvs.SaveData(bundle, proxy=seg, Resolution=[640, 360], MaximumLayers=16))
    rank_files.write_rank(out_dir, rank, mine)
    controller.Barrier()
    if rank == 0:
        every = rank_files.read_ranks(out_dir, ranks)
        metrics = {"ranks": ranks, "field": field, "branches": every[0]["branches"],
                   "table_digest": every[0]["table_digest"],
                   "max_bytes_moved": builtins.max(e["bytes_moved"] for e in every),
                   "max_vertices": builtins.max(e["vertices"] for e in every), "per_rank": every}
        for step in ("segmentation", "writer") if writer else ("segmentation",):
            prefix = "" if step == "segmentation" else "writer_"
            metrics[prefix + "max_growth_mib"] = builtins.max(e[step]["growth_bytes"] for e in every) / 2**20
            metrics[prefix + "sum_growth_mib"] = builtins.sum(e[step]["growth_bytes"] for e in every) / 2**20
            metrics[prefix + "max_cpu_seconds"] = builtins.max(e[step]["cpu_seconds"] for e in every)
            metrics[prefix + "sum_cpu_seconds"] = builtins.sum(e[step]["cpu_seconds"] for e in every)
            metrics[prefix + "seconds"] = builtins.max(e[step]["wall_seconds"] for e in every)
        print("RAYSUITE_METRICS " + json.dumps(metrics), flush=True)


main()
