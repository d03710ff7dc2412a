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
    two, one = os.path.join(rt.WORK_DIR, "two"), os.path.join(rt.WORK_DIR, "one")
    rt.run_checked(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "pvbatch", script, volume, two])
    out = rt.run_checked(rt.XVFB + ["pvbatch", script, volume, one, two])
    rt.check("PASSED" in out, out)
    print(out.strip().splitlines()[-2])
    print("PASSED")


if __name__ == "__main__":
    main()
