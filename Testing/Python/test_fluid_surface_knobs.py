"""Fluid Surface: the query and shading knobs reach the renderer per frame
without rebuilding the scene (kernel copy, Embree BVHs).

Run: xvfb-run -a pvbatch test_fluid_surface_knobs.py
For each knob changed on a shown display: the mapper's scene_builds counter
(RankCounters) stays at 1, and the picture equals that of a fresh display
given the same knob from the start (so the change did reach the renderer),
while the picture before the change does not (the negative control). A
change of the colouring array, which is part of the scene, rebuilds it once.
"""
import json
import os
import sys

import paraview.simple as pvs

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

SIZE = [240, 160]
# The same renderer, settings and view: the pictures should be equal to the
# bit (measured: RMSE 0.000); a different knob value moves them by RMSE > 1.
SAME = dict(rmse_tol=0.05, pixel_tol=1, max_bad_fraction=0.0)


def show(source, **knobs):
    view = rt.white_view(SIZE)
    display = pvs.Show(source, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    for name, value in knobs.items():
        setattr(display, name, value)
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    pvs.Render(view)
    return view, display


def picture(view, name):
    png = os.path.join(rt.WORK_DIR, name + ".png")
    pvs.SaveScreenshot(png, view, ImageResolution=SIZE)
    return png


def scene_builds(display):
    display.SMProxy.UpdatePropertyInformation()
    return [r["scene_builds"] for r in json.loads(display.GetProperty("RankCounters").GetData())]


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    dam = pvs.LegacyVTKReader(FileNames=[os.path.join(rt.SOURCE_DIR, "Data", "Particles",
                                                     "dam_break_frame_23_24389_particles.vtk")])
    view, display = show(dam)
    rt.check(scene_builds(display) == [1], "one build for the first frame: %s" % scene_builds(display))
    before = picture(view, "default")
    applied = {}
    for name, value in (("SamplingStep", 0.4), ("AmbientOcclusionSamples", 4), ("Shadows", 1),
                        ("BisectionSteps", 0), ("OffsetCulling", 0), ("TraversalSegment", 0.0),
                        ("SurfaceThreshold", 0.35)):
        setattr(display, name, value)
        applied[name] = value
        pvs.Render(view)
        rt.check(scene_builds(display) == [1], "%s rebuilt the scene: %s" % (name, scene_builds(display)))
        changed = picture(view, "changed_" + name)
        fresh_view, _ = show(dam, **applied)
        fresh = picture(fresh_view, "fresh_" + name)
        pvs.Delete(fresh_view)
        same = compare_images.compare(changed, fresh, **SAME)
        print("%s = %s: against a fresh display %s" % (name, value, same.message))
        rt.check(same.passed, "%s did not reach the renderer as a fresh display's: %s" % (name, same.message))
        control = compare_images.compare(before, fresh, **SAME)
        print("  the picture before the change against it: %s" % control.message)
        rt.check(not control.passed, "%s changed nothing visible: the check proves nothing" % name)
        before = changed
    # Colouring by an array is part of the scene (the kernels carry it).
    pvs.ColorBy(display, ("POINTS", "velocity", "Magnitude"))
    pvs.Render(view)
    rt.check(scene_builds(display) == [2], "a new colouring array rebuilds once: %s" % scene_builds(display))
    rt.finish_views()


if __name__ == "__main__":
    rt.run_test(main)
