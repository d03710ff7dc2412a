"""Checks the bundles that Examples/Catalyst/catalyst_ldi_bundles.py wrote in
situ (pvbatch, one rank).

Run: xvfb-run -a pvbatch insitu_ldi_check.py OUTPUT EVERY STEPS "W H" BRANCHES TIMES.json
OUTPUT holds ldi_<b>/jet.ctdi and input_<k>.pvti (insitu_save_steps.py);
TIMES.json the simulation's time of every step. Each bundle must hold exactly
its N steps at the simulation's times; for every saved step k the offline
bundle (the same step's data segmented and written here by pvbatch) must
hold the in-situ bundle's fragments of step k, and must differ from those
of another step (a negative control); consecutive steps must differ. The
savedata_<k>/jet.ctdi written in situ by SaveData with the writer's defaults
must hold step k only, with step k's fragments.
"""
import glob
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt


def fragments(path, time):
    """The fragments of a bundle's first view at a time step."""
    r = LDIReader(FileName=path)  # noqa: F821 - from the plugin
    r.UpdatePipeline(time)
    img = sm.Fetch(r)
    fd = img.GetFieldData()
    out = {n: vtk_to_numpy(fd.GetArray(n)).copy() for n in ("FragmentDepth", "FragmentBranch")}
    out["FragmentCount"] = vtk_to_numpy(img.GetPointData().GetArray("FragmentCount")).copy()
    pvs.Delete(r)
    return out


def difference(a, b):
    """None when b holds a's fragments (depth within one 16-bit step), else what differs."""
    for name in ("FragmentCount", "FragmentBranch"):
        if a[name].shape != b[name].shape or not np.array_equal(a[name], b[name]):
            return name + " differs"
    d = a["FragmentDepth"].astype(np.float64)
    quantum = (d.max() - d.min()) / 65535.0 if len(d) else 0.0
    worst = np.abs(d - b["FragmentDepth"]).max(initial=0.0)
    return None if worst <= quantum else "depth differs by %g (a step is %g)" % (worst, quantum)


def offline_bundle(pvti, path, resolution, branches):
    """The step's saved data segmented and written by pvbatch, as a user would."""
    data = pvs.XMLPartitionedImageDataReader(FileName=[pvti])
    seg = ContourTreeSegmentation(Input=data, Scalars=["POINTS", "jet"], MaximumBranches=branches)  # noqa: F821
    writer = pvs.CreateWriter(path, seg, Resolution=resolution, WriteAllTimeSteps=0)
    writer.UpdatePipeline()
    for proxy in (writer, seg, data):
        pvs.Delete(proxy)


def main():
    output, every, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    resolution = [int(v) for v in sys.argv[4].split()]
    branches = int(sys.argv[5])
    with open(sys.argv[6]) as f:
        times = json.load(f)
    rt.check(len(times) == steps, "the simulation ran %d steps, not %d" % (len(times), steps))
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    bundles = sorted(glob.glob(os.path.join(output, "ldi_*", "jet.ctdi")))
    rt.check(len(bundles) == (steps + every - 1) // every, "%d bundles for %d steps every %d"
             % (len(bundles), steps, every))
    in_situ = {}
    for b, path in enumerate(bundles):
        r = LDIReader(FileName=path)  # noqa: F821
        r.UpdatePipelineInformation()
        got = list(r.TimestepValues)
        pvs.Delete(r)
        want = times[b * every:(b + 1) * every]
        rt.check(len(got) == len(want) and np.allclose(got, want, rtol=0, atol=2e-6),
                 "%s holds times %s, the simulation's steps %d-%d were at %s"
                 % (path, got, b * every, b * every + len(want) - 1, want))
        for k, t in enumerate(got):
            in_situ[b * every + k] = fragments(path, t)
        print("%s: steps %d-%d at the simulation's times" % (path, b * every, b * every + len(got) - 1))
    same = [k for k in range(1, steps) if difference(in_situ[k - 1], in_situ[k]) is None]
    rt.check(not same, "steps %s hold the same fragments as the step before" % same)
    saved = sorted(int(p[-9:-5]) for p in glob.glob(os.path.join(output, "input_*.pvti")))
    rt.check(len(saved) >= 2, "saved steps: %s" % saved)
    for k in saved:
        reference = os.path.join(output, "offline_%04d.ctdi" % k)
        offline_bundle(os.path.join(output, "input_%04d.pvti" % k), reference, resolution, branches)
        ref = fragments(reference, 0.0)
        rt.check(len(ref["FragmentDepth"]) > 500, "the offline bundle of step %d holds %d fragments"
                 % (k, len(ref["FragmentDepth"])))
        problem = difference(ref, in_situ[k])
        rt.check(problem is None, "step %d in situ against offline: %s" % (k, problem))
        other = saved[0] if k != saved[0] else saved[1]
        control = difference(ref, in_situ[other])
        rt.check(control is not None, "negative control: step %d in situ matches step %d offline" % (other, k))
        saved_data = os.path.join(output, "savedata_%04d" % k, "jet.ctdi")
        r = LDIReader(FileName=saved_data)  # noqa: F821
        r.UpdatePipelineInformation()
        got = list(r.TimestepValues)
        pvs.Delete(r)
        rt.check(len(got) == 1 and abs(got[0] - times[k]) <= 2e-6,
                 "SaveData in situ at step %d wrote times %s, not the step's %r only" % (k, got, times[k]))
        problem = difference(ref, fragments(saved_data, got[0]))
        rt.check(problem is None, "SaveData in situ at step %d against offline: %s" % (k, problem))
        print("step %d: in situ = SaveData in situ = offline (%d fragments); step %d differs (%s)"
              % (k, len(ref["FragmentDepth"]), other, control))


rt.run_test(main)
