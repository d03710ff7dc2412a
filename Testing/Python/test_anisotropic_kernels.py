"""Anisotropic Kernels in a builtin pvbatch session.

Run: xvfb-run -a pvbatch test_anisotropic_kernels.py
"""
import os

import numpy as np
import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt

PARTICLES = os.path.join(rt.SOURCE_DIR, "Data", "Particles")
INNER, KERNEL, SKIPPED = 0, 1, 2
BREAK_PARTICLE_17 = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
data = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(data)
v = vtk_to_numpy(data.GetPointData().GetArray("velocity")).copy()
v[17, 1] = np.nan
a = numpy_to_vtk(v, deep=True)
a.SetName("velocity")
out.GetPointData().AddArray(a)
"""

POINTS_AS = """
from vtkmodules.vtkCommonCore import vtkPoints, VTK_DOUBLE, VTK_FLOAT
data = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(data)
points = vtkPoints()
points.SetDataType(%s)
points.DeepCopy(data.GetPoints())
out.SetPoints(points)
"""
KERNEL_ARRAYS = ("KernelMatrix", "KernelCoefficient", "Density", "KernelExtent", "PrincipalStretch",
                 "PrincipalRotation", "SmoothedPosition", "InnerSphereRadius")


def kernels(source, **properties):
    f = AnisotropicKernels(Input=source, **properties)  # noqa: F821 - from the plugin
    f.UpdatePipeline()
    out = servermanager.Fetch(f)
    return out, rt.point_arrays(out)


def check_finite_kernels(a):
    kernel = a["KernelRole"] == KERNEL
    for name in KERNEL_ARRAYS:
        rt.check(np.all(np.isfinite(a[name][a["KernelRole"] != SKIPPED])), "%s has NaN/Inf" % name)
    c = a["KernelCoefficient"][kernel]
    rt.check(np.all((c > 0) & (c <= 1 + 1e-12)), "det(G)/rho must lie in (0, 1]: rho includes det(G)")
    g = a["KernelMatrix"][kernel].reshape(-1, 3, 3)
    rt.check(np.allclose(g, np.transpose(g, (0, 2, 1)), rtol=1e-9, atol=1e-9 * np.abs(g).max()), "G symmetric")
    q = a["PrincipalRotation"][kernel]
    rt.check(np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9), "unit quaternions")
    s = a["PrincipalStretch"][kernel]
    det = np.linalg.det(g)
    rt.check(np.allclose(det * s.prod(axis=1), 1.0, rtol=1e-6), "det(G) = 1 / (a1 a2 a3)")
    # eq. 3.11: AABB half sizes are the row norms of G^-1
    rt.check(np.allclose(np.linalg.norm(np.linalg.inv(g), axis=2), a["KernelExtent"][kernel], rtol=1e-6),
             "KernelExtent is not the tight ellipsoid bound")


def main():
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())

    dam = pvs.LegacyVTKReader(FileNames=[os.path.join(PARTICLES, "dam_break_frame_23_24389_particles.vtk")])
    dam.UpdatePipeline()
    out, a = kernels(dam, VelocityArray=["POINTS", "velocity"])
    check_finite_kernels(a)
    # The kernel arrays come in the points' precision: float for particles
    # given in float (half the memory), double for double, with the same
    # kernels to float accuracy.
    _, af = kernels(pvs.ProgrammableFilter(Input=dam, Script=POINTS_AS % "VTK_FLOAT"), VelocityArray=["POINTS", "velocity"])
    _, ad = kernels(pvs.ProgrammableFilter(Input=dam, Script=POINTS_AS % "VTK_DOUBLE"), VelocityArray=["POINTS", "velocity"])
    rt.check({af[name].dtype for name in KERNEL_ARRAYS} == {np.dtype(np.float32)}, "float points, float kernel arrays")
    rt.check({ad[name].dtype for name in KERNEL_ARRAYS} == {np.dtype(np.float64)}, "double points, double kernel arrays")
    rt.check(np.array_equal(af["KernelRole"], ad["KernelRole"]), "float and double points, other roles")
    for name in KERNEL_ARRAYS:
        scale = float(np.abs(ad[name]).max()) or 1.0
        rt.check(np.allclose(af[name], ad[name], rtol=1e-5, atol=1e-5 * scale), "%s: float and double differ" % name)
    roles = np.bincount(a["KernelRole"], minlength=3)
    rt.check(roles[INNER] > 1000 and roles[KERNEL] > 1000 and roles[SKIPPED] == 0, "roles %s" % roles)
    inner = a["KernelRole"] == INNER
    rt.check(np.allclose(a["InnerSphereRadius"][inner], 0.5 * a["SmoothingLength"][inner]), "s = 0.5")
    rt.check(np.array_equal(a["SmoothedPosition"][inner], a["Points"][inner]), "inner particles are not smoothed")
    rt.check(np.all(a["ComponentId"][inner] == -1) and np.all(a["ComponentId"][~inner] >= 0), "components")
    counts = [out.GetFieldData().GetArray("KernelCounts").GetValue(i) for i in range(5)]
    rt.check(counts[0] == roles[INNER] and counts[1] == roles[KERNEL], "KernelCounts field data")
    rt.check(out.GetFieldData().GetArray("KernelScalingFallback").GetValue(0) == 0, "k_s fitted on inner particles")
    # Splashing droplets move: some isolated kernels are elongated along v.
    s = a["PrincipalStretch"][a["KernelRole"] == KERNEL]
    rt.check(np.any(s[:, 0] > 1.05 * s[:, 1]), "no stretched kernel at all")

    # Every particle isolated: all kernels, no inner spheres, k_s falls back.
    free = pvs.LegacyVTKReader(FileNames=[os.path.join(PARTICLES, "free_particles_1000_particles.vtk")])
    out, a = kernels(free, SmoothingLengthSource="Constant", SmoothingLength=0.125)
    check_finite_kernels(a)
    rt.check(np.all(a["KernelRole"] == KERNEL), "free particles are all kernels")
    rt.check(out.GetFieldData().GetArray("KernelScalingFallback").GetValue(0) == 1, "no inner: fallback")
    rt.check(np.allclose(a["PrincipalStretch"], 0.35 * 0.125), "isolated at rest: spheres of k_n h")

    # Generated data with h, kinds and velocities from arrays; a NaN particle
    # is skipped with a warning, not fatal.
    gen = pvs.XMLPolyDataReader(FileName=[rt.generated_particles(8000, seed=4)])
    broken = pvs.ProgrammableFilter(Input=gen, Script=BREAK_PARTICLE_17)
    broken.UpdatePipeline()
    _, a = kernels(broken, SmoothingLengthSource="Array", SmoothingLengthArray=["POINTS", "h"],
                   BoundaryKindSource="Array", BoundaryKindArray=["POINTS", "BoundaryKind"],
                   VelocityArray=["POINTS", "velocity"])
    rt.check(np.count_nonzero(a["KernelRole"] == SKIPPED) == 1 and a["KernelRole"][17] == SKIPPED,
             "particle 17 (NaN velocity) must be the one skipped")
    check_finite_kernels(a)
    rt.check(len(np.unique(a["SmoothingLength"][a["KernelRole"] != SKIPPED])) == 2, "variable h used")


rt.run_test(main)
