"""Task Volume of a 3-component array renders what ParaView's Volume
representation renders, per component (X, Y) and for the Magnitude; the
pictures of X and of the Magnitude differ beyond the tolerance (the negative
control: Task Volume once rendered component 0 for every choice); components
mapped together (Map Scalars off) are refused with an error.

Run: xvfb-run -a pvbatch test_task_volume_components.py
"""
import os
import sys

import paraview.simple as pvs

import raysuite_testing as rt
import task_volume_scene

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

# Measured Task Volume vs ParaView's Volume on this scene (2-core VM,
# llvmpipe): RMSE X 1.10, Y 1.33, Magnitude 1.17 of 255 (largest
# differences, up to 25, at the volume's outline, where the two mappers
# place their samples differently); Task Volume X against ParaView's
# Magnitude 10.5, against its Y 43. The tolerance: about twice the largest
# measured error, under half the nearest negative control.
RMSE_TOLERANCE = 2.5
PIXEL_TOLERANCE = 24
BAD_FRACTION = 0.01
COMPONENTS = ("X", "Y", "Magnitude")
# Translucent: an opaque face shows each mapper's own sampling pattern.
OPACITY = 0.15


def scene():
    wavelet = pvs.Wavelet(WholeExtent=[-24, 24, -24, 24, -24, 24])
    # Three components unlike each other: RTData, a slab across x, waves
    # along y; all lower at the volume's faces than inside (high values on a
    # face would show each mapper's way of sampling the outline instead).
    vectors = pvs.Calculator(Input=wavelet, ResultArrayName="V", ResultArrayType="Float",
                             Function="RTData*iHat + (250-0.15*coordsX*coordsX)*jHat + (90+70*cos(coordsY*0.2))*kHat")
    view = task_volume_scene.plain_view(pvs, [320, 240])
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [95, -75, 55], [0, 0, 0], [0, 0, 1]
    display = pvs.Show(vectors, view)
    # ParaView's Volume gives the display's unit distance to component 0's
    # opacity only (vtkSmartVolumeMapper copies the transfer functions to the
    # chosen component, not the unit distance, which stays 1 there): at 1 for
    # every component the two mappers agree on what the opacity means.
    display.ScalarOpacityUnitDistance = 1.0
    return view, display


def render(view, display, representation, component, path):
    """Saves view with display as representation, coloured by V's component."""
    display.SetRepresentationType(representation)
    pvs.ColorBy(display, ("POINTS", "V", component))
    display.RescaleTransferFunctionToDataRange(False, True)  # the component's range
    lut = pvs.GetColorTransferFunction("V")
    lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]
    pvs.GetOpacityTransferFunction("V").Points = [lo, 0, 0.5, 0, hi, OPACITY, 0.5, 0]
    pvs.SaveScreenshot(path, view)
    return path


def compare(a, b):
    return compare_images.compare(a, b, rmse_tol=RMSE_TOLERANCE, pixel_tol=PIXEL_TOLERANCE,
                                  max_bad_fraction=BAD_FRACTION)


def check_mapped_components_are_refused(view, display):
    """Map Scalars off maps the components together (IndependentComponents
    off): Task Volume says so and draws nothing."""
    from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
    previous = vtkOutputWindow.GetInstance()
    log = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(log)
    try:
        display.MapScalars = 0
        path = os.path.join(rt.WORK_DIR, "mapped_components.png")
        pvs.SaveScreenshot(path, view)
    finally:
        vtkOutputWindow.SetInstance(previous)
        display.MapScalars = 1
    text = log.GetOutput()
    print("mapped components:", text.strip().splitlines()[-1:] if text.strip() else "no message")
    rt.check("Multi Components Mapping" in text and "3-component array (V)" in text,
             "a clear error for components mapped together: %r" % text[-600:])
    stats = compare_images.image_stats(compare_images.load_png(path))
    rt.check(stats["foreground_fraction"] < 0.001, "nothing drawn for a refused array: %s" % stats)


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    view, display = scene()
    ours, theirs = {}, {}
    for component in COMPONENTS:
        theirs[component] = render(view, display, "Volume", component,
                                   os.path.join(rt.WORK_DIR, "paraview_%s.png" % component))
        ours[component] = render(view, display, "Task Volume", component,
                                 os.path.join(rt.WORK_DIR, "task_volume_%s.png" % component))
        result = compare(ours[component], theirs[component])
        print("Task Volume vs ParaView's Volume, component %s:" % component, result.message)
        rt.check(result.passed, "component %s differs from ParaView's Volume: %s" % (component, result.message))
        stats = compare_images.image_stats(compare_images.load_png(ours[component]))
        rt.check(stats["foreground_fraction"] > 0.2, "the volume shows (%s): %s" % (component, stats))
    # Negative controls: another component's picture is beyond the tolerance.
    for a, b in (("X", "Magnitude"), ("X", "Y")):
        control = compare(ours[a], theirs[b])
        print("negative control, Task Volume %s vs ParaView %s:" % (a, b), control.message)
        rt.check(not control.passed and control.rmse > 2 * RMSE_TOLERANCE,
                 "the %s and %s pictures must differ beyond the tolerance: %s" % (a, b, control.message))
    check_mapped_components_are_refused(view, display)
    rt.finish_views()


rt.run_test(main)
