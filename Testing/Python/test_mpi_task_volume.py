"""`mpirun -np 2 pvbatch`: Task Volume composites across the ranks to the picture one rank renders.

Run: /usr/bin/python3 test_mpi_task_volume.py
"""
import os
import subprocess

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def run(command):
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    if done.returncode != 0:
        raise AssertionError("%s failed:\n%s\n%s" % (" ".join(command), done.stdout[-3000:], done.stderr[-3000:]))
    return done.stdout


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    script = os.path.join(HERE, "mpi_task_volume.py")
    two, one = os.path.join(rt.WORK_DIR, "two"), os.path.join(rt.WORK_DIR, "one")
    run(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "pvbatch", script, two])
    out = run(rt.XVFB + ["pvbatch", script, one, two])
    rt.check("PASSED" in out, out)
    print("\n".join(line for line in out.splitlines() if "rank" in line))
    print("PASSED")


if __name__ == "__main__":
    main()
