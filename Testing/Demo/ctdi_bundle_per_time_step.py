"""One contour-tree depth image bundle per time step of a volume time series (pvbatch, in situ style).

Usage: [mpirun -np N] xvfb-run -a pvbatch ctdi_bundle_per_time_step.py --output DIR
       [--max-branches 256] [--resolution 1920 1080] [--orbit 1] VOLUME [VOLUME ...]
The volumes (e.g. jet_000.vti jet_001.vti ...) are read as one time series;
for each step the contour tree is computed, simplified and rendered into
DIR/step_<index>.ctdi, with a Cinema index (data.csv) per bundle. Loads every
RaySuite plugin from RAYSUITE_PLUGIN_DIR (or PV_PLUGIN_PATH).
"""
import argparse
import glob
import os
import sys

import paraview.simple as pvs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--output", required=True)
    parser.add_argument("--max-branches", type=int, default=256)
    parser.add_argument("--resolution", type=int, nargs=2, default=[1920, 1080])
    parser.add_argument("--orbit", type=int, default=1, help="cameras around the volume (1: the fitted view)")
    parser.add_argument("volumes", nargs="+")
    args = parser.parse_args()
    folder = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
    plugin = os.path.join(folder, "RaySuiteContourTreeDepthImages", "RaySuiteContourTreeDepthImages.so")
    if os.path.isfile(plugin):
        pvs.LoadPlugin(plugin, remote=False, ns=globals())
    if "ContourTreeSegmentation" not in globals() and not hasattr(pvs, "ContourTreeSegmentation"):
        sys.exit("the RaySuiteContourTreeDepthImages plugin is not loaded: set RAYSUITE_PLUGIN_DIR")
    os.makedirs(args.output, exist_ok=True)
    series = pvs.OpenDataFile(sorted(args.volumes))
    series.UpdatePipelineInformation()
    times = list(series.TimestepValues) or [0.0]
    seg = ContourTreeSegmentation(Input=series, MaximumBranches=args.max_branches)  # noqa: F821
    for index, t in enumerate(times):
        bundle = os.path.join(args.output, "step_%06d.ctdi" % index)
        writer = pvs.CreateWriter(bundle, seg, Resolution=args.resolution, WriteAllTimeSteps=0)
        if args.orbit > 1:
            # Around the volume, starting from a three-quarter view, about +z.
            b = series.GetDataInformation().GetBounds()
            center = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
            radius = 0.5 * sum((b[2 * a + 1] - b[2 * a]) ** 2 for a in range(3)) ** 0.5
            distance = radius / 0.2588  # sin(15 degrees): the sphere fills a 30 degree view
            direction = [0.62, -0.70, 0.35]
            writer.CameraMode, writer.OrbitCameras = "Orbit", args.orbit
            writer.CameraFocalPoint = center
            writer.CameraPosition = [c + distance * d for c, d in zip(center, direction)]
            writer.CameraViewUp = [0, 0, 1]
        writer.UpdatePipeline(t)  # this step only
        pvs.Delete(writer)
        print("time %g -> %s (%d bytes)" % (t, bundle, os.path.getsize(bundle)))


if __name__ == "__main__":
    main()
