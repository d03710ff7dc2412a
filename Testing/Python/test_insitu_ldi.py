"""In situ (Catalyst): the example simulation writes layered depth image
bundles every N steps (Examples/Catalyst/catalyst_ldi_bundles.py).

Run: /usr/bin/python3 test_insitu_ldi.py SIMULATION RANKS
20 steps of a 32^3 jet on RANKS ranks, a bundle every 10 steps; the bundles
are then checked in pvbatch (insitu_ldi_check.py): the steps asked for at
the simulation's times, each step's fragments those of its own data
(against a bundle written offline from the same step's saved data), and no
error-level message in either run.
"""
import json
import os
import shutil
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(rt.SOURCE_DIR, "Examples", "Catalyst")
STEPS, EVERY, SIZE, RESOLUTION, BRANCHES = 20, 10, 32, "160 120", 24


def main():
    simulation, ranks = sys.argv[1], int(sys.argv[2])
    output = os.path.join(rt.WORK_DIR, "ranks%d" % ranks)
    shutil.rmtree(output, ignore_errors=True)
    os.makedirs(output)
    env = dict(os.environ, RAYSUITE_INSITU_OUTPUT=output, RAYSUITE_LDI_EVERY=str(EVERY),
               RAYSUITE_LDI_RESOLUTION=RESOLUTION, RAYSUITE_LDI_BRANCHES=str(BRANCHES),
               RAYSUITE_INSITU_SAVE_STEPS="3 4 16")
    timing = os.path.join(output, "timing.json")
    cmd = rt.XVFB + ["mpiexec", "--oversubscribe", "-n", str(ranks), simulation, "--steps", str(STEPS),
                     "--size", str(SIZE), "--timing", timing, os.path.join(EXAMPLE, "catalyst_ldi_bundles.py"),
                     os.path.join(HERE, "insitu_save_steps.py")]
    text = rt.run_logged(cmd, os.path.join(output, "simulation.log"), timeout=120, env=env)
    rt.check_no_vtk_errors(text, "the simulation")
    with open(timing) as f:
        t = json.load(f)
    rt.check(t["ranks"] == ranks, "the simulation ran on %s ranks" % t["ranks"])
    times = os.path.join(output, "times.json")
    with open(times, "w") as f:
        json.dump(t["times"], f)
    check = rt.run_logged(rt.XVFB + ["pvbatch", os.path.join(HERE, "insitu_ldi_check.py"), output, str(EVERY),
                                     str(STEPS), RESOLUTION, str(BRANCHES), times],
                          os.path.join(output, "check.log"), timeout=180)
    rt.check_no_vtk_errors(check, "the check")
    rt.check("PASSED" in check, "the check did not pass:\n" + check[-3000:])
    print(check)


rt.run_test(main)
