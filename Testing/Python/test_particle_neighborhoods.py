"""Particle Neighborhoods in a builtin pvbatch session, checked against brute force.

Run: xvfb-run -a pvbatch test_particle_neighborhoods.py
"""
import os

import numpy as np
from paraview.simple import LegacyVTKReader, LoadPlugin, XMLPolyDataReader
from paraview import servermanager

import raysuite_testing as rt

SHARED = os.path.join(rt.SOURCE_DIR, "Data", "Particles")  # the real SPH frames
KIND_INNER, KIND_BOUNDARY, KIND_ISOLATED = 0, 1, 2


def expected_kinds(counts, isolated=20, ratio=0.7):
    full = np.sort(counts[counts >= isolated])
    reference = full[(3 * (len(full) - 1)) // 4] if len(full) else 0.0
    kinds = np.full(len(counts), KIND_INNER)
    kinds[counts < ratio * reference] = KIND_BOUNDARY
    kinds[counts < isolated] = KIND_ISOLATED
    return kinds, reference


def run(source, **properties):
    f = ParticleNeighborhoods(Input=source, **properties)  # noqa: F821 - from the plugin
    f.UpdatePipeline()
    return servermanager.Fetch(f)


def check_estimated(source, expected_type):
    out = run(source)
    rt.check(out.GetClassName() == expected_type, "output type %s" % out.GetClassName())
    a = rt.point_arrays(out)
    for name, dtype in (("SmoothingLength", np.float64), ("NeighborCount", np.int32),
                        ("BoundaryKind", np.uint8)):
        rt.check(name in a and a[name].dtype == dtype, "array %s missing or wrong type" % name)
    h = rt.field_value(out, "EstimatedSmoothingLength")
    rt.check(h > 0 and np.all(a["SmoothingLength"] == h), "h is the global estimate")
    counts = rt.brute_force_counts(a["Points"], h)
    rt.check(np.array_equal(a["NeighborCount"], counts),
             "neighbour counts differ from brute force at %d points" %
             np.count_nonzero(a["NeighborCount"] != counts))
    kinds, reference = expected_kinds(counts)
    rt.check(rt.field_value(out, "ReferenceNeighborCount") == reference, "reference count")
    rt.check(np.array_equal(a["BoundaryKind"], kinds), "classification differs from the rule")
    return out, a, h


def main():
    LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())

    # Real SPH frame (unstructured grid of vertices): an irregular cloud whose
    # full neighbourhoods must come out near the ideal 4/3 pi 2.5^3 = 65.
    dam = LegacyVTKReader(FileNames=[os.path.join(SHARED, "dam_break_frame_23_24389_particles.vtk")])
    out, a, h = check_estimated(dam, "vtkUnstructuredGrid")
    reference = rt.field_value(out, "ReferenceNeighborCount")
    rt.check(55 <= reference <= 75, "full neighbourhood %g far from 65" % reference)
    share = np.bincount(a["BoundaryKind"], minlength=3) / len(a["BoundaryKind"])
    rt.check(share[KIND_INNER] > 0.5 and 0.05 < share[KIND_BOUNDARY] < 0.4 and share[KIND_ISOLATED] < 0.1,
             "implausible kind shares %s" % share)
    rt.check("velocity" in a, "input arrays pass through")

    # 1000 spread-out particles: no dense fluid to measure a spacing in, so
    # the estimate only keeps most of them isolated; with the dam break's h
    # (particle radius 0.025, spacing 0.05 = 0.4 h) every one is isolated.
    free = LegacyVTKReader(FileNames=[os.path.join(SHARED, "free_particles_1000_particles.vtk")])
    _, a, _ = check_estimated(free, "vtkUnstructuredGrid")
    rt.check(np.mean(a["BoundaryKind"] == KIND_ISOLATED) > 0.5, "free particles mostly isolated")
    a = rt.point_arrays(run(free, SmoothingLengthSource="Constant", SmoothingLength=0.125))
    rt.check(np.all(a["SmoothingLength"] == 0.125), "constant h used")
    rt.check(np.all(a["BoundaryKind"] == KIND_ISOLATED), "free particles must all be isolated")

    # Generated FPM-like data (polydata) with variable h and given kinds.
    gen = XMLPolyDataReader(FileName=[rt.generated_particles(6000, seed=3)])
    # The file's active scalars are h: the defaults must still estimate and
    # classify, not pick the active scalars (also once the input has updated).
    gen.UpdatePipeline()
    defaults = ParticleNeighborhoods(Input=gen)  # noqa: F821 - from the plugin
    rt.check(defaults.SmoothingLengthSource == "Estimate" and defaults.BoundaryKindSource == "Classify",
             "defaults %s %s" % (defaults.SmoothingLengthSource, defaults.BoundaryKindSource))
    check_estimated(gen, "vtkPolyData")
    out = run(gen, SmoothingLengthSource="Array", SmoothingLengthArray=["POINTS", "h"],
              BoundaryKindSource="Array", BoundaryKindArray=["POINTS", "BoundaryKind"])
    a = rt.point_arrays(out)
    rt.check(np.array_equal(a["SmoothingLength"], a["h"].astype(np.float64)), "h taken from the input")
    rt.check(len(np.unique(a["h"])) > 1, "the generated data has a variable h")
    counts = rt.brute_force_counts(a["Points"], a["h"].astype(np.float64))
    rt.check(np.array_equal(a["NeighborCount"], counts), "variable-h counts differ from brute force")
    given = servermanager.Fetch(gen)
    from vtkmodules.util.numpy_support import vtk_to_numpy
    rt.check(np.array_equal(vtk_to_numpy(given.GetPointData().GetArray("BoundaryKind")), a["BoundaryKind"]),
             "the input's boundary kinds are kept")
    rt.check(np.isnan(rt.field_value(out, "EstimatedSmoothingLength")), "nothing estimated")

    # A smaller spacing factor means a larger h and more neighbours.
    out_wide = run(dam, SpacingFactor=0.3)
    rt.check(rt.field_value(out_wide, "EstimatedSmoothingLength") > h, "SpacingFactor is used")


rt.run_test(main)
