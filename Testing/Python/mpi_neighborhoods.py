"""A FluidSurface filter on particles split over the pvbatch ranks.

Usage: [mpirun -np N] pvbatch mpi_neighborhoods.py INPUT OUTPUT.npz [Filter=NAME] [PROPERTY=VALUE ...]
(Filter: ParticleNeighborhoods, the default, or AnisotropicKernels).

Each rank reads its piece (raysuite_testing.piece_source_script); the
results are gathered on rank 0 with the rank each particle was on.
"""
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt

# Outputs that must not depend on how the particles are split.
RESULTS = ("SmoothingLength", "NeighborCount", "BoundaryKind", "KernelRole", "ComponentId",
           "SmoothedPosition", "KernelMatrix", "KernelCoefficient", "Density", "KernelExtent",
           "InnerSphereRadius", "PrincipalStretch", "PrincipalRotation")



def main():
    source, output = sys.argv[1], sys.argv[2]
    properties = dict(arg.split("=", 1) for arg in sys.argv[3:])
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    split = properties.pop("Split", "slab")
    pieces = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=rt.piece_source_script(source, split))
    make = globals()[properties.pop("Filter", "ParticleNeighborhoods")]
    f = make(Input=pieces)
    for name, value in properties.items():
        if name.endswith("Array"):
            value = ["POINTS", value]
        elif value.isdigit():
            value = int(value)  # integer properties (switches, counts) refuse floats
        elif value.replace(".", "", 1).isdigit():
            value = float(value)
        setattr(f, name, value)  # enumerations take their text, e.g. Array
    f.UpdatePipeline()
    out = servermanager.Fetch(f)
    a = rt.point_arrays(out)
    results = {name: a[name] for name in RESULTS if name in a}
    if "PreprocessedByRank" in a:  # which rank did a kernel's work: differs by design
        results["worker"] = a["PreprocessedByRank"]
    np.savez(output, id=a["id"], rank=a["Rank"], xyz=a["Points"],
             estimated=rt.field_value(out, "EstimatedSmoothingLength"), **results)
    print("ranks used:", sorted(set(a["Rank"].tolist())), "points:", len(a["id"]))


rt.run_test(main)
