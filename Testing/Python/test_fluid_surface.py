"""The Fluid Surface representation in a builtin pvbatch session.

Run: xvfb-run -a pvbatch test_fluid_surface.py BASELINE_DIR
Checks the picture against a baseline, depth compositing with ordinary
geometry, the frame counters and that offset culling only changes work.
"""
import os
import sys

import numpy as np
import paraview.simple as pvs

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

SIZE = [320, 180]
WATER = np.array([0.3, 0.55, 0.9])
BALL = np.array([0.9, 0.4, 0.2])


def view_with(*shows):
    view = pvs.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    for source, color, representation in shows:
        display = pvs.Show(source, view)
        display.SetRepresentationType(representation)
        display.ColorArrayName = ["POINTS", ""]  # solid colour (ParaView would pick the active scalars)
        display.DiffuseColor = list(color)
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    return view


def snapshot(view, name):
    png = os.path.join(rt.WORK_DIR, name)
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    pvs.SaveScreenshot(png, view, ImageResolution=SIZE)
    return png, compare_images.load_png(png).astype(float) / 255.0


def share_of(image, color, tolerance=0.25):
    # Shaded pixels keep the hue: compare normalised colours.
    rgb = image[..., :3]
    norm = rgb / np.maximum(rgb.max(axis=2, keepdims=True), 1e-6)
    target = color / color.max()
    return float(np.mean(np.all(np.abs(norm - target) < tolerance, axis=2) & (rgb.max(axis=2) < 0.99)))


# Measured against the baseline: RMSE 0.25, 0.002% of pixels off by more
# than 48 (it was 6, which a 10% darker surface passed). A few times that, so that the
# plausible wrong pictures of compare_images.wrong_pictures all fail.
TOLERANCE = dict(rmse_tol=1.0, pixel_tol=32, max_bad_fraction=0.001, shift=1)


def check_same_picture(picture, reference, max_bad_fraction, what):
    """Two settings that change the work, not the picture: under
    max_bad_fraction of the pixels off by more than 2.5 levels, and the
    wrong pictures of compare_images (of the reference) are not."""
    tolerance = dict(rmse_tol=None, pixel_tol=2, max_bad_fraction=max_bad_fraction)
    result = compare_images.compare(picture, reference, **tolerance)
    print("%s: %s" % (what, result.message))
    rt.check(result.passed, "%s changed the picture: %s" % (what, result.message))
    rejected = compare_images.assert_rejects_wrong_pictures(reference, **tolerance)
    print("%s, negative controls rejected: %s" % (what, "; ".join("%s %.2f%%" % (k, float(m.split("bad pixels ")[1]
          .split("%")[0])) for k, m in rejected.items())))


def counters(view, source):
    display = pvs.GetDisplayProperties(source, view)
    display.SMProxy.UpdatePropertyInformation()
    return list(display.GetProperty("FrameCounters"))


def main():
    baselines = sys.argv[1]
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    dam = pvs.LegacyVTKReader(FileNames=[os.path.join(rt.SOURCE_DIR, "Data", "Particles",
                                                     "dam_break_frame_23_24389_particles.vtk")])

    view = view_with((dam, WATER, "Fluid Surface"))
    pvs.Render(view)
    png, image = snapshot(view, "fluid_surface_dam_break.png")
    rt.check(share_of(image, WATER) > 0.05, "no water in the picture")
    baseline = os.path.join(baselines, "fluid_surface_dam_break.png")
    result = compare_images.assert_image_matches(png, baseline, **TOLERANCE)
    print("dam break against its baseline: %s" % result.message)
    compare_images.assert_rejects_wrong_pictures(baseline, **TOLERANCE)
    c = counters(view, dam)
    rt.check(c[0] == SIZE[0] * SIZE[1], "one primary ray per pixel: %s" % c)
    rt.check(c[1] > 0 and c[3] > 0, "first-pass hits and kernel evaluations expected: %s" % c)
    rt.check(c[6] == 0, "a solid colour needs no attribute interpolation: %s" % c)
    rt.check(c[7] == 0, "0 ambient occlusion samples cast no AO rays: %s" % c)
    rt.check(c[9] == 0, "an opaque surface casts no continuation rays: %s" % c)
    rt.check(c[10] == 1, "preprocessed once: %s" % c)

    # Ambient occlusion: 8 rays per hit, only darker, in the creases.
    display = pvs.GetDisplayProperties(dam, view)
    display.AmbientOcclusionSamples = 8
    pvs.Render(view)
    _, occluded = snapshot(view, "fluid_surface_ao.png")
    c_ao = counters(view, dam)
    hits = int(np.count_nonzero(np.any(image[..., :3] < 0.99, axis=2)))
    # 8 per hit pixel (the screenshot's non-background pixels include a few
    # edge pixels that are not hits).
    rt.check(c_ao[7] % 8 == 0 and 0.9 * 8 * hits <= c_ao[7] <= 8 * hits,
             "8 AO rays per hit: %s for about %d hits" % (c_ao, hits))
    rt.check(c_ao[1:3] == c[1:3], "secondary rays must not count as primary passes: %s vs %s" % (c_ao, c))
    rt.check(occluded[..., :3].sum() < image[..., :3].sum() - 1.0, "AO must darken somewhere")
    luma = np.array([0.299, 0.587, 0.114])
    brighter = np.mean(occluded[..., :3] @ luma > image[..., :3] @ luma + 2.5 / 255)
    rt.check(brighter < 0.001, "AO brightened %.3f%% of the pixels" % (100 * brighter))
    display.AmbientOcclusionSamples = 0
    rt.check(c_ao[8] == 0, "shadows are off: no shadow rays: %s" % c_ao)

    # Hard shadows: the light kit's lights cast them, a headlight does not.
    display.Shadows = 1
    pvs.Render(view)
    _, shadowed = snapshot(view, "fluid_surface_shadows.png")
    c_sh = counters(view, dam)
    rt.check(0 < c_sh[8] <= 4 * c_sh[0], "shadow rays expected with the light kit: %s" % c_sh)
    rt.check(np.mean(np.abs(shadowed - image).max(axis=2) > 4 / 255) > 0.01, "shadows changed nothing")
    view.UseLight = 0  # light kit off: the headlight alone
    pvs.Render(view)
    c_head = counters(view, dam)
    rt.check(c_head[8] == 0 and c_head[0] == c[0], "a headlight casts no shadow rays: %s" % c_head)
    view.UseLight = 1
    display.Shadows = 0

    # Coloured by |velocity| through the display's own lookup table.
    display = pvs.GetDisplayProperties(dam, view)
    pvs.ColorBy(display, ("POINTS", "velocity", "Magnitude"))
    display.RescaleTransferFunctionToDataRange(True, False)
    pvs.Render(view)
    _, colored = snapshot(view, "fluid_surface_velocity.png")
    c_color = counters(view, dam)
    rt.check(c_color[6] > 0 and c_color[6] <= c_color[0], "attribute interpolated once per hit: %s" % c_color)
    lut = pvs.GetColorTransferFunction("velocity")
    slow = np.array(lut.RGBPoints[1:4])  # the colour of the lowest speed
    rt.check(share_of(colored, slow, 0.2) > 0.02, "most water is slow: its colour must show")
    rt.check(np.abs(colored - image).max() > 0.2, "colouring changed nothing")
    display.ColorArrayName = ["POINTS", ""]

    # Offset culling changes the work, not the picture.
    pvs.GetDisplayProperties(dam, view).OffsetCulling = 0
    pvs.Render(view)
    _, full = snapshot(view, "fluid_surface_no_culling.png")
    c_full = counters(view, dam)
    rt.check(c_full[1] == 0 and c_full[2] == 0 and c_full[0] == c[0],
             "without culling there is neither a first pass nor a fallback: %s" % c_full)
    # The first pass does not see the inner spheres (thesis 3.4.3); where the
    # classification leaves one poking through the surface the passes may
    # disagree. Anywhere else the picture is the same.
    # Measured: 0.024% of the pixels (max 150 levels: a sphere's edge).
    check_same_picture(full, image, 0.001, "offset culling on against off")
    # The full traversal gathered in segments (default) or along the whole
    # ray at once (the thesis): the same picture, and the same samples.
    pvs.GetDisplayProperties(dam, view).TraversalSegment = 0
    pvs.Render(view)
    _, whole = snapshot(view, "fluid_surface_whole_ray.png")
    c_whole = counters(view, dam)
    check_same_picture(whole, full, 0.0005, "segmented against whole-ray traversal")  # measured: identical
    rt.check(abs(c_whole[4] - c_full[4]) < 0.01 * c_full[4], "segments changed the samples: %s vs %s"
             % (c_whole, c_full))
    pvs.GetDisplayProperties(dam, view).TraversalSegment = 4

    # Depth: a ball half in the water shows its upper half; one inside the
    # bottom layer of water is hidden.
    half = pvs.Sphere(Center=[0.5, 0.4, 0.0], Radius=0.35, ThetaResolution=48, PhiResolution=48)
    view2 = view_with((dam, WATER, "Fluid Surface"), (half, BALL, "Surface"))
    pvs.Render(view2)
    _, both = snapshot(view2, "fluid_surface_half_ball.png")
    ball_alone_view = view_with((half, BALL, "Surface"))
    for camera in ("CameraPosition", "CameraFocalPoint", "CameraViewUp", "CameraViewAngle"):
        setattr(ball_alone_view, camera, getattr(view2, camera))
    pvs.Render(ball_alone_view)
    _, ball_alone = snapshot(ball_alone_view, "half_ball_alone.png")
    visible, alone = share_of(both, BALL), share_of(ball_alone, BALL)
    rt.check(0.2 * alone < visible < 0.9 * alone, "half-submerged ball shows %.4f of %.4f" % (visible, alone))
    hidden = pvs.Sphere(Center=[-0.8, 0.2, 0.0], Radius=0.08)
    view3 = view_with((dam, WATER, "Fluid Surface"), (hidden, BALL, "Surface"))
    pvs.Render(view3)
    _, inside = snapshot(view3, "fluid_surface_hidden_ball.png")
    rt.check(share_of(inside, BALL) < 1e-4, "a ball under water must be hidden")

    # Transparency: the ball under water shows through the layers of water
    # in front of it; continuation rays go on behind each crossing.
    ball3 = view_with((hidden, BALL, "Surface"))
    for camera in ("CameraPosition", "CameraFocalPoint", "CameraViewUp", "CameraViewAngle"):
        setattr(ball3, camera, getattr(view3, camera))
    pvs.Render(ball3)
    _, ball3_alone = snapshot(ball3, "hidden_ball_alone.png")
    ball_pixels = np.any(ball3_alone[..., :3] < 0.99, axis=2)
    rt.check(np.count_nonzero(ball_pixels) > 20, "the hidden ball must be in view")
    pvs.GetDisplayProperties(dam, view3).Opacity = 0.4
    pvs.Render(view3)
    _, through = snapshot(view3, "fluid_surface_transparent_ball.png")
    c_t = counters(view3, dam)
    rt.check(c_t[9] > c_t[0] // 20, "transparent water needs continuation rays: %s" % c_t)
    redder = np.mean(through[ball_pixels, 0] - inside[ball_pixels, 0])
    rt.check(redder > 0.05, "the ball must show through transparent water (red +%.3f)" % redder)
    water_pixels = np.any(inside[..., :3] < 0.99, axis=2) & ~ball_pixels
    lighter = np.mean(through[water_pixels, :3]) - np.mean(inside[water_pixels, :3])
    rt.check(lighter > 0.05, "transparent water over white must be lighter (+%.3f)" % lighter)
    rt.check(c_t[10] == 1, "opacity changes no kernels: %s" % c_t)

    # A time series: each step is preprocessed once, found again when the
    # animation comes back to it.
    frames = [os.path.join(rt.SOURCE_DIR, "Data", "Particles", name)
              for name in ("dam_break_frame_23_24389_particles.vtk", "bunny_frame_14_7705_particles.vtk")]
    series = pvs.LegacyVTKReader(FileNames=frames)
    view4 = view_with((series, WATER, "Fluid Surface"))
    for t in (0.0, 1.0, 0.0, 1.0, 0.0):
        view4.ViewTime = t
        pvs.Render(view4)
    c_s = counters(view4, series)
    rt.check(c_s[10] == 2, "two time steps, two preprocessings, whatever the playback: %s" % c_s)
    pvs.GetDisplayProperties(series, view4).KernelCacheSize = 0
    for t in (1.0, 0.0):
        view4.ViewTime = t
        pvs.Render(view4)
    rt.check(counters(view4, series)[10] == 4, "without a cache every change preprocesses")

    # Looking into the empty upper left of the tank (inside the data bounds,
    # so the actor is not culled): rays miss every AABB, no kernel work.
    view.CameraPosition = [-1.0, 3.0, 3.0]
    view.CameraFocalPoint = [-1.0, 3.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 5.0
    pvs.Render(view)
    c_away = counters(view, dam)
    rt.check(c_away[0] == SIZE[0] * SIZE[1] and c_away[3] == 0 and c_away[4] == 0,
             "rays that miss every kernel must cost no evaluation: %s" % c_away)
    rt.finish_views()


rt.run_test(main)
