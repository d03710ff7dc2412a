"""Contour Tree Segmentation of fields split into pieces over the ranks, under pvbatch --symmetric.

Run: [mpirun -np N] xvfb-run -a pvbatch --symmetric mpi_contour_tree_pieces.py CASES.npz CASES.json OUTDIR
CASES.json lists {"name", "split"}; CASES.npz holds each case's field (shape Z, Y, X).
A case named "reader:PATH.vti" is read by ParaView's own XML image reader, which
gives each rank its piece. Splits (point extents along x, neighbours sharing a
plane): "even", "uneven" (the first piece two planes thick), "one-layer" (the
second piece a single plane), "empty-last" (the last rank holds nothing).
Every rank writes OUTDIR/NAME.rankR.npz: its extent and labels, and rank 0 the
tree, the branch table and the per-rank counters; "failed" when the filter
refused the input.
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import raysuite_testing as rt

SOURCE_SCRIPT = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkParallelCore import vtkMultiProcessController
c = vtkMultiProcessController.GetGlobalController()
rank, ranks = c.GetLocalProcessId(), c.GetNumberOfProcesses()
field = np.load({cases!r})[{name!r}]
nz, ny, nx = field.shape
split = {split!r}
cuts = [int(round(v)) for v in np.linspace(0, nx - 1, ranks + 1)]
if split == "uneven" and ranks > 1:
    cuts = [0, 1] + [int(round(v)) for v in np.linspace(1, nx - 1, ranks)][1:]
elif split == "one-layer" and ranks > 2:
    cuts = [int(round(v)) for v in np.linspace(0, nx - 1, ranks)]
    cuts = cuts[:2] + [cuts[1]] + cuts[2:]
elif split == "empty-last" and ranks > 1:
    cuts = [int(round(v)) for v in np.linspace(0, nx - 1, ranks)] + [None]
x0, x1 = cuts[rank], cuts[rank + 1]
out = self.GetImageDataOutput()
if x1 is None:
    out.SetExtent(0, -1, 0, -1, 0, -1)
else:
    out.SetExtent(x0, x1, 0, ny - 1, 0, nz - 1)
    a = numpy_to_vtk(np.ascontiguousarray(field[:, :, x0:x1 + 1]).ravel(), deep=True)
    a.SetName("f")
    out.GetPointData().SetScalars(a)
"""

INFORMATION_SCRIPT = """
import numpy as np
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm, vtkStreamingDemandDrivenPipeline as sddp
nz, ny, nx = np.load({cases!r})[{name!r}].shape
info = self.GetOutputInformation(0)
info.Set(sddp.WHOLE_EXTENT(), 0, nx - 1, 0, ny - 1, 0, nz - 1)
info.Set(vtkAlgorithm.CAN_PRODUCE_SUB_EXTENT(), 1)
"""


def segment_case(case, cases):
    name = case["name"]
    if name.startswith("reader:"):
        source = pvs.XMLImageDataReader(FileName=[name[len("reader:"):]])
    else:
        source = pvs.ProgrammableSource(OutputDataSetType="vtkImageData")
        source.Script = SOURCE_SCRIPT.format(cases=cases, name=name, split=case["split"])
        source.ScriptRequestInformation = INFORMATION_SCRIPT.format(cases=cases, name=name)
    seg = ContourTreeSegmentation(Input=source, MaximumBranches=8)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    return seg


def save_piece(seg, path, rank):
    local = seg.GetClientSideObject().GetOutputDataObject(0)
    pd = local.GetPointData()
    out = {"extent": np.array(local.GetExtent())}
    if pd.GetArray("BranchId") is None:
        out["failed"] = np.array(1)
    else:
        for n in ("BranchId", "UnsimplifiedBranchId", "ArcId"):
            out[n] = vtk_to_numpy(pd.GetArray(n)).astype(np.int64)
        counters = local.GetFieldData().GetArray("ContourTreeRankCounters")
        out["counters"] = vtk_to_numpy(counters).copy()
        out["pieces"] = np.array(local.GetFieldData().GetArray("ContourTreeInputPieces").GetValue(0))
        if rank == 0:
            tree = seg.GetClientSideObject().GetOutputDataObject(2)
            out["supernodes"] = vtk_to_numpy(tree.GetPointData().GetArray("VertexId")).copy()
            out["superarcs"] = vtk_to_numpy(tree.GetLines().GetConnectivityArray()).reshape(-1, 2).copy()
            table = seg.GetClientSideObject().GetOutputDataObject(1)
            for i in range(table.GetNumberOfColumns()):
                column = vtk_to_numpy(table.GetColumn(i))
                if column.ndim == 1:
                    out["table_" + table.GetColumnName(i)] = column.copy()
    np.savez(path, **out)


def main():
    cases, listing, outdir = sys.argv[1:4]
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
    for case in json.load(open(listing)):
        seg = segment_case(case, cases)
        tag = case["name"].replace("reader:", "reader-").replace("/", "_")
        save_piece(seg, os.path.join(outdir, "%s.%s.rank%d.npz" % (tag, case["split"], rank)), rank)
        pvs.Delete(seg)
    sm.vtkProcessModule.GetProcessModule().GetGlobalController().Barrier()


rt.run_test(main)
