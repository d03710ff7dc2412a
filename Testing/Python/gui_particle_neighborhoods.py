"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui.py.

Loads the plugin as Tools > Manage Plugins does, applies the filter to the
dam break in the GUI's own render view, shows it as a Fluid Surface, then two
files without a velocity array one after the other, and writes what it saw to
$RAYSUITE_WORK_DIR/gui_result.json (exceptions included).
"""
import json
import os
import traceback

import paraview.simple as pvs

import raysuite_testing as rt



def write_points_only(source, path, half):
    """Half of source's particles (every other one), their positions only,
    as a legacy .vtk file."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
    data = pvs.servermanager.Fetch(source)
    points = vtkPoints()
    for i in range(half, data.GetNumberOfPoints(), 2):
        points.InsertNextPoint(data.GetPoint(i))
    poly = vtkPolyData()
    poly.SetPoints(points)
    writer = vtkPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(poly)
    writer.Write()
    return path


result = {"ok": False}
try:
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    frame = pvs.OpenDataFile(os.path.join(rt.SOURCE_DIR, "Data", "Particles",
                                          "dam_break_frame_23_24389_particles.vtk"))
    hoods = ParticleNeighborhoods(Input=frame)  # noqa: F821 - from the plugin
    view = pvs.GetActiveViewOrCreate("RenderView")
    display = pvs.Show(hoods, view)
    pvs.ColorBy(display, ("POINTS", "BoundaryKind"))
    pvs.ResetCamera(view)
    png = os.path.join(rt.WORK_DIR, "gui_boundary_kind.png")
    pvs.SaveScreenshot(png, view, ImageResolution=[400, 300])
    info = hoods.GetDataInformation()
    # The Fluid Surface representation is in the GUI's list for the file.
    surface = pvs.Show(frame, view)
    representations = list(surface.GetProperty("Representation").Available)
    surface.SetRepresentationType("Fluid Surface")
    surface.ColorArrayName = ["POINTS", ""]
    surface.DiffuseColor = [0.3, 0.55, 0.9]
    surface.AmbientOcclusionSamples = 4
    pvs.Hide(hoods, view)
    surface_png = os.path.join(rt.WORK_DIR, "gui_fluid_surface.png")
    pvs.SaveScreenshot(surface_png, view, ImageResolution=[400, 300])
    surface.SMProxy.UpdatePropertyInformation()
    # Files without a velocity array, shown one after the other as a user
    # opens them (issue 24: the second one printed a red error).
    bare = []
    for k, name in enumerate(("no_velocity_a.vtk", "no_velocity_b.vtk")):
        bare.append(pvs.OpenDataFile(write_points_only(frame, os.path.join(rt.WORK_DIR, name), k)))
        shown = pvs.Show(bare[-1], view)
        shown.SetRepresentationType("Fluid Surface")
        pvs.Render(view)
    result = {
        "representations": representations,
        "surface_screenshot": surface_png,
        "surface_counters": list(surface.GetProperty("FrameCounters")),
        "ok": True,
        "points": info.GetNumberOfPoints(),
        "arrays": [info.GetPointDataInformation().GetArrayInformation(i).GetName()
                   for i in range(info.GetPointDataInformation().GetNumberOfArrays())],
        "kind_range": list(hoods.PointData["BoundaryKind"].GetRange()),
        "screenshot": png,
    }
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
os.makedirs(rt.WORK_DIR, exist_ok=True)
with open(os.path.join(rt.WORK_DIR, "gui_result.json"), "w") as f:
    json.dump(result, f)
