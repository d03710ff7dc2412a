"""One bad input for Particle Neighborhoods (run by test_bad_input.py).

Usage: pvbatch bad_input_case.py CASE. Prints RAYSUITE_OUTPUT_POINTS <n>.
"""
import sys

from paraview.simple import LoadPlugin, ProgrammableSource, Wavelet
from paraview import servermanager

import raysuite_testing as rt

# Five particles on a line; CASE decides what is wrong with them.
POINTS = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray
xyz = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [0.4, 0, 0]], dtype=float)
h = np.full(5, 0.15)
kind = np.zeros(5)
{edit}
pts = vtkPoints()
for p in xyz:
    pts.InsertNextPoint(*p)
out = self.GetPolyDataOutput()
out.SetPoints(pts)
for name, values in (("h", h), ("BoundaryKind", kind)):
    a = vtkDoubleArray()
    a.SetName(name)
    for v in values:
        a.InsertNextValue(v)
    out.GetPointData().AddArray(a)
"""

CASES = {
    "empty": ("", {}),
    "nan_coordinate": ("xyz[2, 1] = float('nan')", {}),
    "inf_coordinate": ("xyz[4, 2] = float('inf')", {}),
    "zero_h": ("h[3] = 0.0", {"SmoothingLengthSource": "Array", "SmoothingLengthArray": ["POINTS", "h"]}),
    "negative_h": ("h[1] = -0.5", {"SmoothingLengthSource": "Array", "SmoothingLengthArray": ["POINTS", "h"]}),
    "nan_h": ("h[0] = float('nan')", {"SmoothingLengthSource": "Array", "SmoothingLengthArray": ["POINTS", "h"]}),
    "missing_h_array": ("", {"SmoothingLengthSource": "Array", "SmoothingLengthArray": ["POINTS", "nope"]}),
    "zero_constant_h": ("", {"SmoothingLengthSource": "Constant", "SmoothingLength": 0.0}),
    "bad_kind": ("kind[2] = 7", {"BoundaryKindSource": "Array", "BoundaryKindArray": ["POINTS", "BoundaryKind"]}),
    "coincident": ("xyz[:] = 1.0", {}),
    # Anisotropic Kernels skips single bad particles, but not all of them.
    "kernels_empty": ("", {}),
    "kernels_all_nan": ("xyz[:] = float('nan')", {}),
}


def main():
    case = sys.argv[1]
    LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    if case == "not_point_set":
        source = Wavelet()
        properties = {}
    else:
        edit, properties = CASES[case]
        script = "" if case.endswith("empty") else POINTS.format(edit=edit)
        source = ProgrammableSource(OutputDataSetType="vtkPolyData", Script=script)
    make = AnisotropicKernels if case.startswith("kernels_") else ParticleNeighborhoods  # noqa: F821
    f = make(Input=source, **properties)
    f.UpdatePipeline()
    info = f.GetDataInformation()
    n = info.GetNumberOfPoints()
    arrays = info.GetPointDataInformation().GetNumberOfArrays()
    if info.GetDataSetType() >= 0:  # a failed RequestDataObject leaves nothing to fetch
        out = servermanager.Fetch(f)
        n += out.GetNumberOfPoints()
        arrays += out.GetPointData().GetNumberOfArrays()
    print("RAYSUITE_OUTPUT_POINTS %d %d" % (n, arrays))


rt.run_test(main)
