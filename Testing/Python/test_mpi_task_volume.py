"""`mpirun -np 2 pvbatch`: Task Volume composites across the ranks to the picture one rank renders.

Run: /usr/bin/python3 test_mpi_task_volume.py
"""
import os

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))



def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    script = os.path.join(HERE, "mpi_task_volume.py")
    two, one = os.path.join(rt.WORK_DIR, "two"), os.path.join(rt.WORK_DIR, "one")
    # Retried when the two ranks hang or lose their X server at start-up
    # (Documentation/Development.md), like the other MPI picture tests.
    rt.run_logged(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "pvbatch", script, two],
                  os.path.join(rt.WORK_DIR, "mpirun.log"), timeout=120)
    out = rt.run_checked(rt.XVFB + ["pvbatch", script, one, two])
    rt.check("PASSED" in out, out)
    print("\n".join(line for line in out.splitlines() if "rank" in line))
    print("PASSED")


if __name__ == "__main__":
    main()
