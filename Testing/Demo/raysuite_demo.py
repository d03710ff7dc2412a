"""RaySuite demo pipeline (pvbatch): a particle frame as ParaView draws it and
through every RaySuite part that has landed.

Usage: xvfb-run -a pvbatch raysuite_demo.py --input FRAME --output DIR
(`./raysuite.sh demo` runs it on the dam-break frame.) Writes PNG pictures,
the filter output as .vtu and summary.json into DIR. The ContourTreeDepthImages
part segments a generated jet volume (Data/generate_volume.py), writes a
layered depth image bundle (.ctdi), reads it back and saves the explorer's
pictures at two simplification levels.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import paraview.simple as pvs
from paraview import servermanager

KIND_NAMES = ["inner", "boundary", "isolated", "wall"]

# G^-1 of each kernel: the ellipsoid of influence as a tensor for Tensor Glyph.
KERNEL_SHAPE = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
data = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(data)
g = vtk_to_numpy(data.GetPointData().GetArray("KernelMatrix")).reshape(-1, 3, 3)
a = numpy_to_vtk(np.linalg.inv(g).reshape(-1, 9), deep=True)
a.SetName("KernelShape")
out.GetPointData().AddArray(a)
"""


def plugin_paths():
    folder = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
    # Each plugin sits in a folder of its name, next to its module libraries.
    paths = sorted(p for p in glob.glob(os.path.join(folder, "*", "*.so"))
                   if os.path.basename(p) == os.path.basename(os.path.dirname(p)) + ".so")
    if not paths:
        sys.exit("no RaySuite plugins in RAYSUITE_PLUGIN_DIR=%r: build first (./raysuite.sh build)" % folder)
    return paths


def view_of(size=(960, 640)):
    view = pvs.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    return view


def particles_display(source, view, radius):
    display = pvs.Show(source, view)
    display.SetRepresentationType("Point Gaussian")
    display.ShaderPreset = "Sphere"
    display.GaussianRadius = radius
    return display


def dark_scalar_bar(array, view):
    bar = pvs.GetScalarBar(pvs.GetColorTransferFunction(array), view)
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.Title, bar.ComponentTitle = array, ""
    bar.Visibility = 1


def snapshot(view, path, title):
    caption = pvs.FindSource("Caption") or pvs.Text(registrationName="Caption")
    caption.Text = title
    label = pvs.Show(caption, view)
    label.FontSize = 14
    label.Color = [0.1, 0.1, 0.1]
    label.WindowLocation = "Upper Left Corner"
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    pvs.SaveScreenshot(path, view, ImageResolution=view.ViewSize)
    print("wrote", path)
    return path


def contour_tree_depth_images(output, view, pictures):
    """Segment a jet, write its depth images, read them back and explore."""
    from vtkmodules.vtkIOImage import vtkPNGWriter
    jet = os.path.join(output, "jet96.vti")
    source = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    subprocess.run(["/usr/bin/python3", os.path.join(source, "Data", "generate_volume.py"), "--size", "96",
                    "--seed", "1", "--output", jet], check=True, stdout=subprocess.DEVNULL)
    volume = pvs.OpenDataFile(jet)
    start = time.perf_counter()
    seg = ContourTreeSegmentation(Input=volume, MaximumBranches=256)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    seconds = time.perf_counter() - start
    for p in pvs.GetSources().values():
        pvs.Hide(p, view)
    # The segmentation on a slice along the jet's axis (branches in colour,
    # the root branch, the region around everything, transparent), and the
    # tree's critical points in the same view.
    cut = pvs.Slice(Input=pvs.OutputPort(seg, 0))
    cut.SliceType.Normal = [1, 0, 0]
    sliced = pvs.Show(cut, view)
    pvs.ColorBy(sliced, ("POINTS", "BranchId"))
    lut = pvs.GetColorTransferFunction("BranchId")
    lut.ApplyPreset("Rainbow Uniform", True)
    lut.RescaleTransferFunction(1.0, 255.0)
    lut.UseBelowRangeColor = 1
    lut.BelowRangeColor = [0.85, 0.85, 0.85]
    dark_scalar_bar("BranchId", view)
    critical = pvs.Show(pvs.OutputPort(seg, 2), view)
    critical.SetRepresentationType("Points")
    critical.PointSize = 2
    critical.AmbientColor = critical.DiffuseColor = [0.1, 0.1, 0.1]
    critical.ColorArrayName = ["POINTS", ""]
    outline = pvs.Outline(Input=volume)
    pvs.Show(outline, view)
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [6.0, 0, 1.0], [0, 0, 1], [0, 0, 1]
    view.CameraViewAngle = 30
    pictures.append(snapshot(view, os.path.join(output, "09_contour_tree_segmentation.png"),
                             "Contour Tree Segmentation of a jet: 256 branches on a slice (grey: root), critical points"))
    pvs.HideScalarBarIfNotNeeded(lut, view)
    bundle = os.path.join(output, "jet96.ctdi")
    start = time.perf_counter()
    pvs.SaveData(bundle, proxy=seg, CameraMode="Given Camera", CameraPosition=[5.5, -2.2, 1.6],
                 CameraFocalPoint=[0, 0, 1], CameraViewUp=[0, 0, 1], Resolution=[960, 640])
    write_seconds = time.perf_counter() - start
    ldi = LDIReader(FileName=bundle)  # noqa: F821
    levels = {}
    for branches, name in ((256, "10_depth_image_256_branches.png"), (24, "11_depth_image_24_branches.png")):
        explorer = LDIExplorer(Input=ldi, SelectionMode="Most Persistent", SelectionCount=branches,  # noqa: F821
                               Action="Simplify to Selected", Opacity=0.55)
        explorer.UpdatePipeline()
        image = servermanager.Fetch(explorer)
        writer = vtkPNGWriter()
        writer.SetInputData(image)
        writer.SetFileName(os.path.join(output, name))
        writer.Write()
        pictures.append(os.path.join(output, name))
        fd = image.GetFieldData()
        levels[str(branches)] = {"branches": fd.GetArray("LdiBranchId").GetNumberOfTuples(),
                                 "fragments": fd.GetArray("FragmentDepth").GetNumberOfTuples()}
    table = servermanager.Fetch(seg, idx=1)

    # 6. The same jet as a volume: ParaView's Volume representation, then
    # Task Volume (blocks x tiles) with the same transfer function and view.
    for p in pvs.GetSources().values():
        pvs.Hide(p, view)
    pvs.Hide(pvs.OutputPort(seg, 2), view)
    pvs.Hide(outline, view)
    volume_display = pvs.Show(volume, view)
    volume_display.SetRepresentationType("Volume")
    pvs.ColorBy(volume_display, ("POINTS", "scalar"))
    volume_display.RescaleTransferFunctionToDataRange(True, False)
    opacity = pvs.GetOpacityTransferFunction("scalar")
    opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.08, 0.0, 0.5, 0.0, 1.0, 0.6, 0.5, 0.0]
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [5.5, -2.2, 1.6], [0, 0, 1], [0, 0, 1]
    pictures.append(snapshot(view, os.path.join(output, "12_jet_paraview_volume.png"),
                             "The jet with ParaView's Volume representation"))
    volume_display.SetRepresentationType("Task Volume")
    start = time.perf_counter()
    pictures.append(snapshot(view, os.path.join(output, "13_jet_task_volume.png"),
                             "The jet with Task Volume: blocks x tiles, tree compositing, culling"))
    task_seconds = time.perf_counter() - start
    volume_display.SMProxy.UpdatePropertyInformation()
    task_counters = dict(zip(["blocks_visible", "blocks_empty", "render_tasks", "cancelled", "samples",
                              "gradients", "composites"], volume_display.GetProperty("FrameCounters")))
    pvs.Hide(volume, view)
    return {"volume": os.path.basename(jet), "vertices": 96 ** 3, "branches": table.GetNumberOfRows(),
            "segmentation_seconds": round(seconds, 3), "bundle": os.path.basename(bundle),
            "bundle_bytes": os.path.getsize(bundle), "input_bytes": 96 ** 3 * 4,
            "bundle_write_seconds": round(write_seconds, 3), "explorer": levels,
            "task_volume_seconds": round(task_seconds, 3), "task_volume_counters": task_counters}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--input", required=True)
    parser.add_argument("--output", required=True)
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    for path in plugin_paths():
        pvs.LoadPlugin(path, remote=False, ns=globals())

    frame = pvs.OpenDataFile(args.input)
    if frame is None:
        sys.exit("ParaView cannot read %s" % args.input)
    frame.UpdatePipeline()
    pictures = []

    # 1. The particles as ParaView draws them: Point Gaussian spheres.
    view = view_of()
    display = particles_display(frame, view, 0.025)
    if frame.PointData.GetArray("velocity") is not None:
        pvs.ColorBy(display, ("POINTS", "velocity", "Magnitude"))
        dark_scalar_bar("velocity", view)
    pictures.append(snapshot(view, os.path.join(args.output, "01_particles.png"),
                             "Particles as ParaView draws them (Point Gaussian, |velocity|)"))

    # 2. FluidSurface preprocessing: Particle Neighborhoods.
    start = time.perf_counter()
    hoods = ParticleNeighborhoods(Input=frame)  # noqa: F821 - from the plugin
    hoods.UpdatePipeline()
    seconds = time.perf_counter() - start
    result = servermanager.Fetch(hoods)
    if result is None or result.GetNumberOfPoints() == 0:
        sys.exit("Particle Neighborhoods produced no output (see the error above)")
    pvs.Hide(frame, view)
    display = particles_display(hoods, view, 0.025)
    pvs.ColorBy(display, ("POINTS", "BoundaryKind"))
    lut = pvs.GetColorTransferFunction("BoundaryKind")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = sum(([str(i), n] for i, n in enumerate(KIND_NAMES)), [])
    lut.IndexedColors = [0.23, 0.3, 0.75, 0.95, 0.6, 0.1, 0.85, 0.1, 0.1, 0.4, 0.4, 0.4]
    pvs.HideScalarBarIfNotNeeded(pvs.GetColorTransferFunction("velocity"), view)
    dark_scalar_bar("BoundaryKind", view)
    pictures.append(snapshot(view, os.path.join(args.output, "02_boundary_kind.png"),
                             "Particle Neighborhoods: boundary kind"))
    pvs.ColorBy(display, ("POINTS", "NeighborCount"))
    display.RescaleTransferFunctionToDataRange(True, False)
    pvs.HideScalarBarIfNotNeeded(lut, view)
    dark_scalar_bar("NeighborCount", view)
    pictures.append(snapshot(view, os.path.join(args.output, "03_neighbor_count.png"),
                             "Particle Neighborhoods: neighbours within h"))

    # 3. Anisotropic Kernels: the thick boundary as ellipsoids of influence
    # (half their support), coloured by how stretched they are.
    start = time.perf_counter()
    kernels = AnisotropicKernels(Input=frame)  # noqa: F821 - from the plugin
    if frame.PointData.GetArray("velocity") is not None:
        kernels.VelocityArray = ["POINTS", "velocity"]
    kernels.UpdatePipeline()
    kernel_seconds = time.perf_counter() - start
    thick = pvs.Threshold(Input=kernels, Scalars=["POINTS", "KernelRole"], LowerThreshold=1, UpperThreshold=1)
    shaped = pvs.ProgrammableFilter(Input=thick, Script=KERNEL_SHAPE)
    anisotropy = pvs.Calculator(Input=shaped, ResultArrayName="Anisotropy",
                                Function="PrincipalStretch_X/PrincipalStretch_Z")
    glyphs = pvs.TensorGlyph(Input=anisotropy, Tensors=["POINTS", "KernelShape"],
                             Scalars=["POINTS", "Anisotropy"], ExtractEigenvalues=1, ScaleFactor=0.5)
    glyphs.GlyphType.Radius = 1.0  # unit sphere: the glyph's semi-axes are 0.5 a
    pvs.Hide(hoods, view)
    pvs.HideScalarBarIfNotNeeded(pvs.GetColorTransferFunction("NeighborCount"), view)
    ellipsoids = pvs.Show(glyphs, view)
    pvs.ColorBy(ellipsoids, ("POINTS", "Anisotropy"))
    ellipsoids.RescaleTransferFunctionToDataRange(True, False)
    dark_scalar_bar("Anisotropy", view)
    pictures.append(snapshot(view, os.path.join(args.output, "04_anisotropic_kernels.png"),
                             "Anisotropic Kernels: thick boundary ellipsoids, longest / shortest axis"))
    info = servermanager.Fetch(kernels).GetFieldData().GetArray("KernelCounts")
    kernel_counts = [int(info.GetValue(i)) for i in range(info.GetNumberOfTuples())]

    # 4. Fluid Surface: the free surface ray traced from the kernels (Embree),
    # solid and coloured by |velocity|, composited by depth with geometry.
    pvs.Hide(glyphs, view)
    pvs.HideScalarBarIfNotNeeded(pvs.GetColorTransferFunction("Anisotropy"), view)
    surface = pvs.Show(frame, view)
    surface.SetRepresentationType("Fluid Surface")
    surface.ColorArrayName = ["POINTS", ""]
    surface.DiffuseColor = [0.3, 0.55, 0.9]
    start = time.perf_counter()
    pictures.append(snapshot(view, os.path.join(args.output, "05_fluid_surface.png"),
                             "Fluid Surface: ray traced from anisotropic kernels (threshold 0.2)"))
    surface_seconds = time.perf_counter() - start
    surface.SMProxy.UpdatePropertyInformation()
    frame_counters = list(surface.GetProperty("FrameCounters"))
    # Effects, each only when asked for: ambient occlusion and the light
    # kit's shadows; then transparency with continuation rays.
    surface.AmbientOcclusionSamples = 16
    surface.Shadows = 1
    pictures.append(snapshot(view, os.path.join(args.output, "06_fluid_surface_ao_shadows.png"),
                             "Fluid Surface: ambient occlusion (16 rays) and shadows of the light kit"))
    surface.AmbientOcclusionSamples = 0
    surface.Shadows = 0
    surface.Opacity = 0.35
    pictures.append(snapshot(view, os.path.join(args.output, "07_fluid_surface_transparent.png"),
                             "Fluid Surface, opacity 0.35: every layer blended, front to back"))
    surface.Opacity = 1.0
    if frame.PointData.GetArray("velocity") is not None:
        pvs.ColorBy(surface, ("POINTS", "velocity", "Magnitude"))
        surface.RescaleTransferFunctionToDataRange(True, False)
        dark_scalar_bar("velocity", view)
        surface.AmbientOcclusionSamples = 8
        pictures.append(snapshot(view, os.path.join(args.output, "08_fluid_surface_velocity.png"),
                                 "Fluid Surface coloured by |velocity|, ambient occlusion (8 rays)"))

    # 5. ContourTreeDepthImages on a generated jet volume (and 6. TaskVolume on it).
    contour_tree = contour_tree_depth_images(args.output, view, pictures)

    data_path = os.path.join(args.output, "particle_neighborhoods.vtu")
    # Inline binary: this ParaView cannot read appended XML data back (Data/README.md).
    pvs.SaveData(data_path, proxy=hoods, DataMode="Binary")
    kinds = result.GetPointData().GetArray("BoundaryKind")
    histogram = [0] * len(KIND_NAMES)
    for i in range(kinds.GetNumberOfTuples()):
        histogram[int(kinds.GetValue(i))] += 1
    summary = {
        "input": os.path.abspath(args.input),
        "particles": result.GetNumberOfPoints(),
        "estimated_smoothing_length": result.GetFieldData().GetArray("EstimatedSmoothingLength").GetValue(0),
        "reference_neighbor_count": result.GetFieldData().GetArray("ReferenceNeighborCount").GetValue(0),
        "boundary_kinds": dict(zip(KIND_NAMES, histogram)),
        "particle_neighborhoods_seconds": round(seconds, 3),
        "anisotropic_kernels_seconds": round(kernel_seconds, 3),
        "fluid_surface_first_image_seconds": round(surface_seconds, 3),
        "fluid_surface_frame_counters": dict(zip(
            ["primary_rays", "first_pass_hits", "full_traversals", "kernel_evaluations", "samples",
             "bisection_steps", "attribute_interpolations", "ambient_occlusion_rays", "shadow_rays",
             "continuation_rays", "preprocessings"], frame_counters)),
        "kernels": dict(zip(["inner_spheres", "kernels", "isolated_kernels", "skipped", "components"],
                            kernel_counts)),
        "contour_tree_depth_images": contour_tree,
        "pictures": [os.path.basename(p) for p in pictures],
        "data": os.path.basename(data_path),
    }
    with open(os.path.join(args.output, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    for v in list(pvs.GetViews()):
        pvs.Delete(v)


main()
