"""Catalyst script for the in-situ tests: saves the simulation's own data of
the steps listed in RAYSUITE_INSITU_SAVE_STEPS ("3 16") as
RAYSUITE_INSITU_OUTPUT/input_<step>.pvti (each rank its piece), so that a
test can redo offline what the other scripts did in situ; and, as a user
would, SaveData(savedata_<step>.ctdi) of its segmentation with the writer's
defaults (Write All Time Steps on): that must write the current step only
(the producer announces every step so far but holds only this one).
Settings as catalyst_ldi_bundles.py's (RAYSUITE_LDI_RESOLUTION, _BRANCHES)."""
import os

from paraview import catalyst
import paraview.simple as pvs

options = catalyst.Options()
options.GlobalTrigger = "TimeStep"

OUTPUT = os.environ.get("RAYSUITE_INSITU_OUTPUT", "insitu-output")
STEPS = {int(s) for s in os.environ.get("RAYSUITE_INSITU_SAVE_STEPS", "").split()}
RESOLUTION = [int(v) for v in os.environ.get("RAYSUITE_LDI_RESOLUTION", "256 192").split()]
BRANCHES = int(os.environ.get("RAYSUITE_LDI_BRANCHES", "32"))
pvs.LoadPlugin(os.path.join(os.environ.get("RAYSUITE_PLUGIN_DIR", ""), "RaySuiteContourTreeDepthImages",
                            "RaySuiteContourTreeDepthImages.so"), remote=False, ns=globals())
producer = pvs.TrivialProducer(registrationName="input")
segmentation = ContourTreeSegmentation(Input=producer, Scalars=["POINTS", "jet"],  # noqa: F821
                                       MaximumBranches=BRANCHES)


def catalyst_execute(info):
    if info.timestep in STEPS:
        pvs.SaveData(os.path.join(OUTPUT, "input_%04d.pvti" % info.timestep), producer)
        folder = os.path.join(OUTPUT, "savedata_%04d" % info.timestep)
        os.makedirs(folder, exist_ok=True)
        pvs.SaveData(os.path.join(folder, "jet.ctdi"), segmentation, Resolution=RESOLUTION)
