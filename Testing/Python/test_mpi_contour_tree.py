"""`mpirun -np 2 pvbatch`: the contour tree and the depth image equal the single-rank ones.

Run: /usr/bin/python3 test_mpi_contour_tree.py
"""
import os
import subprocess

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))



def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    volume = os.path.join(rt.WORK_DIR, "jet40.vti")
    subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"), "--size", "40",
                    "--seed", "3", "--output", volume], check=True, stdout=subprocess.DEVNULL)
    script = os.path.join(HERE, "mpi_contour_tree.py")
    two, one, bumped = (os.path.join(rt.WORK_DIR, n) for n in ("two", "one", "bumped"))
    rt.run_checked(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "pvbatch", script, volume, two])
    # The negative control: the same volume with one voxel raised, on one rank.
    rt.run_checked(rt.XVFB + ["pvbatch", script, volume, bumped, "--bump"])
    out = rt.run_checked(rt.XVFB + ["pvbatch", script, volume, one, "--same", two, "--differs", bumped])
    rt.check("PASSED" in out, out)
    print("\n".join(line for line in out.splitlines() if line.startswith(("same tree", "negative control"))))
    print("PASSED")


if __name__ == "__main__":
    main()
