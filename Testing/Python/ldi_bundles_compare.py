"""Compares .ctdi bundles read back with the LDI Reader, view by view.

Run: xvfb-run -a pvbatch ldi_bundles_compare.py REFERENCE.ctdi SAME.ctdi... [--differs OTHER.ctdi...] [--total N]
Every SAME bundle must hold the reference's fragments (counts per pixel and
branch ids equal; depth within one 16-bit quantisation step; each normal
within one step of its 8+8-bit spheremap code, a rounding the float gradient
may flip when a block is entered from its box rather than stepped into); every OTHER
must differ from it (a negative control); with --total, the reference holds N
fragments over all its views. Prints the largest depth difference.
"""
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt


def views(path):
    r = LDIReader(FileName=path)  # noqa: F821 - from the plugin
    r.UpdatePipelineInformation()
    out = []
    for v in range(r.GetProperty("NumberOfViews").GetElement(0)):
        r.ViewIndex = v
        r.UpdatePipeline()
        img = sm.Fetch(r)
        fd = img.GetFieldData()
        a = {n: vtk_to_numpy(fd.GetArray(n)).copy() for n in ("FragmentDepth", "FragmentBranch", "FragmentNormal")}
        a["FragmentCount"] = vtk_to_numpy(img.GetPointData().GetArray("FragmentCount")).copy()
        out.append(a)
    pvs.Delete(r)
    return out


NORMALS_OFF = [0]  # fragments whose normal code differs (by one step)


def compare(ref, other):
    """None when the same, else what differs; and the largest depth difference in steps."""
    if len(ref) != len(other):
        return "%d views against %d" % (len(other), len(ref)), 0.0
    worst = 0.0
    for v, (a, b) in enumerate(zip(ref, other)):
        for name in ("FragmentCount", "FragmentBranch", "FragmentNormal"):
            if a[name].shape != b[name].shape:
                return "view %d: %s differs in size" % (v, name), worst
        for name in ("FragmentCount", "FragmentBranch"):
            if not np.array_equal(a[name], b[name]):
                return "view %d: %s differs" % (v, name), worst
        na, nb = a["FragmentNormal"].astype(np.int32).ravel(), b["FragmentNormal"].astype(np.int32).ravel()
        step = np.maximum(np.abs((na & 255) - (nb & 255)), np.abs((na >> 8) - (nb >> 8)))
        if step.max(initial=0) > 1:
            return "view %d: a normal differs by %d code steps" % (v, step.max()), worst
        NORMALS_OFF[0] += int(np.count_nonzero(step))
        d = a["FragmentDepth"].astype(np.float64)
        if len(d):
            step = (d.max() - d.min()) / 65535.0  # at most one step of [near, far]
            diff = np.abs(d - b["FragmentDepth"]).max()
            worst = max(worst, diff / step if step > 0 else diff)
            if diff > step:
                return "view %d: depth differs by %g (a step is at least %g)" % (v, diff, step), worst
    return None, worst


def main():
    args = sys.argv[1:]
    total = None
    if "--total" in args:
        total = int(args[args.index("--total") + 1])
        args = args[:args.index("--total")] + args[args.index("--total") + 2:]
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    split = args.index("--differs") if "--differs" in args else len(args)
    ref = views(args[0])
    stored = sum(len(v["FragmentDepth"]) for v in ref)
    rt.check(stored > 1000, "the reference holds fragments")
    rt.check(total is None or stored == total, "the reference stores %d fragments, its writer rendered %s"
             % (stored, total))
    for path in args[1:split]:
        NORMALS_OFF[0] = 0
        problem, worst = compare(ref, views(path))
        rt.check(problem is None, "%s: %s" % (path, problem))
        print("%s: same fragments as %s (%d), largest depth difference %.3g quantisation steps, "
              "%d normals one code step off" % (path.split("/")[-1], args[0].split("/")[-1], stored, worst,
                                                NORMALS_OFF[0]))
    for path in args[split + 1:]:
        problem, _ = compare(ref, views(path))
        rt.check(problem is not None, "%s should differ from the reference" % path)
        print("%s differs as it should: %s" % (path.split("/")[-1], problem))


rt.run_test(main)
