"""Anisotropic Kernels against an independent numpy reference (issue 22).

The filter's KernelMatrix (G), Density (rho), KernelCoefficient (det G / rho),
PrincipalStretch and SmoothedPosition are recomputed per particle by
kernels_numpy_oracle.py, written from thesis eq. 3.2-3.9 with all-pairs
distances, on generated particles: a jittered block (h varying +-10% as an
array, so the k_s(h) fit is a real polynomial), and the same block next to a
jittered tilted sheet, a jittered tilted line, and two parallel sheets 0.6 h
apart (two components: the component rule of smoothing and PCA). h and the
boundary kinds are given as arrays (no estimate), velocity off.

Negative controls: plausible wrong variants of the equations, computed by
the same oracle, must fail the same tolerances where they change the result.

Mutation-checked from the filter side too: the same script with the
filter's AnisotropyRatio 8, SmoothingRadius 1.2 or IsolatedSize 0.36 (and
the oracle left at the thesis values) fails with G off by 0.92, 0.042 and
0.028.

Run: xvfb-run -a pvbatch test_kernels_numpy_oracle.py
"""
import os
import struct

import numpy as np
import paraview.simple as pvs
from paraview import servermanager

import kernels_numpy_oracle as oracle
import raysuite_testing as rt

INNER, KERNEL = 0, 1

# Tolerances, relative (G per particle to its largest entry, the others per
# value; SmoothedPosition in units of h, with positions up to ~10 h from the
# origin). Measured largest differences over the four scenes (double points,
# at the commit that added this test): G 9.0e-15, PrincipalStretch 1.2e-14,
# Density 1.7e-14, KernelCoefficient 2.1e-14, SmoothedPosition 7.3e-15 h:
# round-off of sums taken in another order. The tolerances are 3-5 times
# those, and orders of magnitude below every negative control below.
TOLERANCE = {
    "KernelMatrix": 5e-14,
    "PrincipalStretch": 5e-14,
    "Density": 5e-14,
    "KernelCoefficient": 1e-13,
    "SmoothedPosition": 3e-14,
}


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


TILT = rotation([1.0, 2.0, 0.5], 0.7)


def block(rng, cells=11, spacing=0.35):
    """A jittered cubic lattice; the outer lattice layer is free surface; h
    varies linearly in x over [0.9, 1.1]."""
    i = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    x = spacing * (i + rng.uniform(-0.15, 0.15, i.shape))
    edge = ((i == 0) | (i == cells - 1)).any(axis=1)
    h = 0.9 + 0.2 * x[:, 0] / (spacing * (cells - 1))
    return x, h, edge.astype(float)


def sheet(rng, cells=20, spacing=0.3, offset=(8.0, 0.0, 0.0), normal_shift=0.0):
    """A jittered square lattice in a tilted plane (normal jitter +-0.02 h), h = 1,
    every particle free surface."""
    i = np.stack(np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij"), axis=-1).reshape(-1, 2)
    p = np.zeros((len(i), 3))
    p[:, :2] = spacing * (i + rng.uniform(-0.15, 0.15, i.shape))
    p[:, 2] = normal_shift + rng.uniform(-0.02, 0.02, len(i))
    return p @ TILT.T + offset, np.ones(len(i)), np.ones(len(i))


def line(rng, count=120, spacing=0.08, offset=(8.0, 0.0, 0.0)):
    """A jittered tilted line (cross jitter +-0.01 h), h = 1, all free surface."""
    p = np.zeros((count, 3))
    p[:, 0] = spacing * (np.arange(count) + rng.uniform(-0.15, 0.15, count))
    p[:, 1:] = rng.uniform(-0.01, 0.01, (count, 2))
    return p @ TILT.T + offset, np.ones(count), np.ones(count)


def scenes():
    def joined(*parts):
        return tuple(np.concatenate(a) for a in zip(*parts))

    rng = np.random.default_rng(22)
    b = block(rng)
    return b, {
        "block": b,
        "block+sheet": joined(b, sheet(rng)),
        "block+line": joined(b, line(rng)),
        "block+two sheets": joined(b, sheet(rng), sheet(rng, normal_shift=0.6)),
    }


def write_legacy_vtk(path, x, h, kind):
    """Legacy binary polydata (big-endian doubles): points, h, BoundaryKind."""
    n = len(x)
    with open(path, "wb") as f:
        f.write(b"# vtk DataFile Version 3.0\nnumpy oracle particles\nBINARY\nDATASET POLYDATA\n")
        f.write(b"POINTS %d double\n" % n)
        f.write(np.ascontiguousarray(x, dtype=">f8").tobytes() + b"\n")
        f.write(b"POINT_DATA %d\n" % n)
        for name, values in (("h", h), ("BoundaryKind", kind)):
            f.write(b"SCALARS %s double 1\nLOOKUP_TABLE default\n" % name.encode())
            f.write(np.ascontiguousarray(values, dtype=">f8").tobytes() + b"\n")


def run_filter(path):
    reader = pvs.LegacyVTKReader(FileNames=[path])
    f = AnisotropicKernels(Input=reader, SmoothingLengthSource="Array",  # noqa: F821 - from the plugin
                           SmoothingLengthArray=["POINTS", "h"], BoundaryKindSource="Array",
                           BoundaryKindArray=["POINTS", "BoundaryKind"], UseVelocity=0)
    f.UpdatePipeline()
    out = servermanager.Fetch(f)
    fd = out.GetFieldData()
    fields = {name: [fd.GetArray(name).GetValue(i) for i in range(fd.GetArray(name).GetNumberOfTuples())]
              for name in ("KernelScalingFallback", "KernelCounts")}
    arrays = rt.point_arrays(out)
    pvs.Delete(f)
    pvs.Delete(reader)
    return arrays, fields


def differences(a, o, h, kernel, rows=None):
    """Largest per-particle difference of each compared array over the kernels
    (SmoothedPosition over `rows`, all particles by default)."""
    rows = np.ones(len(h), dtype=bool) if rows is None else rows
    g_f, g_o = a["KernelMatrix"][kernel], o["KernelMatrix"][kernel]
    scale = np.abs(g_o).max(axis=1)
    return {
        "KernelMatrix": float((np.abs(g_f - g_o).max(axis=1) / scale).max()),
        "PrincipalStretch": float((np.abs(a["PrincipalStretch"][kernel] - o["PrincipalStretch"][kernel])
                                   / o["PrincipalStretch"][kernel]).max()),
        "Density": float((np.abs(a["Density"][kernel] - o["Density"][kernel]) / o["Density"][kernel]).max()),
        "KernelCoefficient": float((np.abs(a["KernelCoefficient"][kernel] - o["KernelCoefficient"][kernel])
                                    / o["KernelCoefficient"][kernel]).max()),
        "SmoothedPosition": float((np.linalg.norm(a["SmoothedPosition"][rows] - o["SmoothedPosition"][rows], axis=1)
                                   / h[rows]).max()),
    }


def same_partition(p, q):
    """p and q label the same sets (a bijection between labels)."""
    pairs = set(zip(p.tolist(), q.tolist()))
    return len(pairs) == len(set(p.tolist())) == len(set(q.tolist()))


# Negative controls: (name, oracle keyword arguments, arrays that must fail,
# scenes where they must; None: all). Each changes one equation the way a
# plausible bug would; the differences (scored on each scene's own particles)
# are printed. Measured at the commit that added this test, largest relative
# difference on block / sheet / line / two sheets:
#   unweighted covariance            G 0.40 / 0.57 / 0.52 / 0.73
#   clamp removed                    G 0.48 / 1.0 / 1.0 / 1.0
#   clamp k_r = 8                    G 0.48 / 0.46 / 0.50 / 0.48
#   unsmoothed positions             G 1.6 / 0.51 / 0.075 / 1.1, rho 7.2 / 1.3 / 0.18 / 6.4
#   across components                xbar 0.23 h, G 0.29 (two sheets; one
#                                    component elsewhere: no change, as it must)
#   rho with 1/h^3 normalisation     rho 51 / 21 / 16 / 75
#   rho with cubic smoothstep        rho 0.17 / 0.12 / 0.032 / 0.083
#   rho with G_i instead of G_j      rho 2.2 / 0.56 / 0.71 / 0.77
#   lambda 0.9 with few neighbours   xbar 0.46 / 0.42 / 0.39 / 0.42 h
#   r_s = h                          xbar 0.14 / 0.11 / 0.08 / 0.11 h
# i.e. 10^11 to 10^15 times the tolerances.
CONTROLS = [
    ("unweighted covariance (w_ij = 1)", dict(weighted=False), ("KernelMatrix",), None),
    ("anisotropy clamp removed (k_r = inf)", dict(clamp=None), ("KernelMatrix",),
     ("block+sheet", "block+line", "block+two sheets")),
    ("clamp k_r = 8 instead of 4", dict(clamp=8.0), ("KernelMatrix",),
     ("block+sheet", "block+line", "block+two sheets")),
    ("PCA and densities on unsmoothed positions", dict(smoothing=False), ("KernelMatrix", "Density"), None),
    ("smoothing and PCA across components", dict(components=False), ("SmoothedPosition", "KernelMatrix"),
     ("block+two sheets",)),
    ("density normalised by 1/h^3, not det G", dict(normalisation="h3"), ("Density",), None),
    ("density with the cubic smoothstep", dict(spline=oracle.smoothstep_reversed), ("Density",), None),
    ("density with G_i instead of G_j", dict(density_kernel="i"), ("Density",), None),
    ("lambda 0.9 also with few neighbours", dict(lambda_few=0.9), ("SmoothedPosition",), None),
    ("smoothing radius h instead of 1.25 h", dict(smoothing_radius=1.0), ("SmoothedPosition",), None),
]


def main():
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    measured = {name: 0.0 for name in TOLERANCE}
    failures = []
    data = {}
    shared, cases = scenes()
    for scene, (x, h, kind) in cases.items():
        path = os.path.join(rt.WORK_DIR, "oracle_%s.vtk" % scene.replace(" ", "_").replace("+", "_"))
        write_legacy_vtk(path, x, h, kind)
        a, fields = run_filter(path)
        rt.check(np.array_equal(a["Points"], x), "%s: points not read back bit for bit" % scene)
        o = oracle.kernels(x, h, kind)
        kernel = o["thick"]
        # Discrete decisions first: the roles, components, isolated count, fallback.
        rt.check(np.array_equal(a["KernelRole"], np.where(kernel, KERNEL, INNER)), "%s: roles" % scene)
        rt.check(same_partition(a["ComponentId"][kernel], o["ComponentId"][kernel]), "%s: components" % scene)
        rt.check(int(fields["KernelCounts"][2]) == int(o["isolated"].sum()),
                 "%s: isolated kernels %d, oracle %d" % (scene, fields["KernelCounts"][2], o["isolated"].sum()))
        rt.check(int(fields["KernelScalingFallback"][0]) == int(o["fallback"]), "%s: k_s fallback" % scene)
        rt.check(np.all(a["KernelMatrix"][~kernel] == 0) and np.all(a["Density"][~kernel] == 0),
                 "%s: inner particles carry kernel values" % scene)
        diff = differences(a, o, h, kernel)
        print("%-17s %5d particles, %5d kernels (%d isolated), %d components: %s" % (
            scene, len(x), kernel.sum(), o["isolated"].sum(), len(set(o["ComponentId"][kernel].tolist())),
            ", ".join("%s %.2g" % kv for kv in diff.items())))
        for name, value in diff.items():
            measured[name] = max(measured[name], value)
            if not value <= TOLERANCE[name]:
                failures.append("%s: %s differs by %.3g > %.3g" % (scene, name, value, TOLERANCE[name]))
        # A control is scored on the scene's own particles (the sheet, the
        # line...), not on the block every scene shares for its k_s fit.
        own = np.arange(len(x)) >= (0 if scene == "block" else len(shared[0]))
        data[scene] = (x, h, kind, a, kernel, own)
    print("largest differences:", ", ".join("%s %.2g" % kv for kv in measured.items()))
    rt.check(not failures, "filter and numpy oracle differ:\n" + "\n".join(failures))

    # The wrong variants must fail the same tolerances.
    passed_wrong = []
    for label, wrong, arrays, where in CONTROLS:
        scores = []
        for scene, (x, h, kind, a, kernel, own) in data.items():
            o = oracle.kernels(x, h, kind, **wrong)
            diff = differences(a, o, h, kernel & own, own)
            score = max(diff[name] / TOLERANCE[name] for name in arrays)
            scores.append("%s %s" % (scene, "/".join("%.2g" % diff[name] for name in arrays)))
            if (where is None or scene in where) and not score > 1.0:
                passed_wrong.append("%s passes on %s (%s)" % (label, scene, scores[-1]))
        print("control %-40s %s: %s" % (label, "/".join(arrays), ", ".join(scores)))
    rt.check(not passed_wrong, "negative controls pass the tolerances:\n" + "\n".join(passed_wrong))


rt.run_test(main)
