"""The Fluid Surface of particles split over the pvbatch ranks, as a picture.

Usage: [mpirun -np N] pvbatch mpi_fluid_surface.py INPUT OUTPUT.png COUNTERS.json [Opacity]
Each rank reads its piece (raysuite_testing.piece_source_script); the view
is rendered and composited by ParaView; rank 0 writes the picture and the
frame counters it reads back.
"""
import json
import sys

import paraview.simple as pvs

import raysuite_testing as rt

SIZE = [400, 240]


def main():
    source, png, counters = sys.argv[1], sys.argv[2], sys.argv[3]
    opacity = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    pieces = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=rt.piece_source_script(source))
    view = pvs.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    display = pvs.Show(pieces, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = [0.3, 0.55, 0.9]
    display.Opacity = opacity
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    print("showing", flush=True)
    pvs.Render(view)
    print("rendered", flush=True)
    pvs.SaveScreenshot(png, view, ImageResolution=SIZE)
    display.SMProxy.UpdatePropertyInformation()
    with open(counters, "w") as f:
        json.dump({"counters": list(display.GetProperty("FrameCounters")), "pixels": SIZE[0] * SIZE[1]}, f)


rt.run_test(main)
