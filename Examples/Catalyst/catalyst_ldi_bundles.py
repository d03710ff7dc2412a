"""Catalyst script (a): contour-tree segmentation in situ, one layered depth
image bundle every N steps.

Every time step the simulation hands over, the volume ("input", its point
scalars "jet") is segmented by its contour tree (Contour Tree Segmentation,
the RaySuite ContourTreeDepthImages plugin) and the segmentation is rendered
into layered depth images appended to the open bundle: the writer's Time
Steps Per Bundle = N keeps one .ctdi open across steps and closes it (with
its Cinema data.csv) once it holds N steps, each with its own data. Bundle b
holds steps b*N .. b*N+N-1: OUTPUT/ldi_<b>/jet.ctdi.

Environment: RAYSUITE_PLUGIN_DIR (the build's lib/paraview-5.11/plugins),
RAYSUITE_INSITU_OUTPUT (folder, default insitu-output), RAYSUITE_LDI_EVERY
(N, default 10), RAYSUITE_LDI_RESOLUTION ("W H", default "256 192"),
RAYSUITE_LDI_BRANCHES (default 32).
"""
import os

from paraview import catalyst
from paraview.simple import *  # noqa: F401,F403
import paraview.simple as pvs

options = catalyst.Options()
options.GlobalTrigger = "TimeStep"

PLUGIN_DIR = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
OUTPUT = os.environ.get("RAYSUITE_INSITU_OUTPUT", "insitu-output")
EVERY = int(os.environ.get("RAYSUITE_LDI_EVERY", "10"))
RESOLUTION = [int(v) for v in os.environ.get("RAYSUITE_LDI_RESOLUTION", "256 192").split()]
BRANCHES = int(os.environ.get("RAYSUITE_LDI_BRANCHES", "32"))

pvs.LoadPlugin(os.path.join(PLUGIN_DIR, "RaySuiteContourTreeDepthImages", "RaySuiteContourTreeDepthImages.so"),
               remote=False, ns=globals())

# registrationName: the adaptor's channel ("input").
producer = pvs.TrivialProducer(registrationName="input")
segmentation = ContourTreeSegmentation(Input=producer, Scalars=["POINTS", "jet"],  # noqa: F405
                                       MaximumBranches=BRANCHES)
writer = pvs.CreateWriter(os.path.join(OUTPUT, "ldi_0000", "jet.ctdi"), segmentation,
                          Resolution=RESOLUTION, TimeStepsPerBundle=EVERY)


def bundle_path(timestep):
    return os.path.join(OUTPUT, "ldi_%04d" % (timestep // EVERY), "jet.ctdi")


def catalyst_execute(info):
    path = bundle_path(info.timestep)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    writer.FileName = path
    writer.UpdatePipeline(info.time)


def catalyst_finalize():
    # Closes a partial last bundle (fewer than N steps) while HDF5 and MPI
    # are still up.
    writer.InvokeCommand("CloseBundle")
