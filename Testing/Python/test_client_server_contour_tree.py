"""ContourTreeDepthImages in a `mpiexec -n 2 pvserver` session, against the one-process core.

Run: /usr/bin/python3 test_client_server_contour_tree.py
"""
import os
import subprocess
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    gen = [rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"), "--size", "36", "--seed", "4"]
    volume, raw = os.path.join(rt.WORK_DIR, "jet36.vti"), os.path.join(rt.WORK_DIR, "jet36.raw")
    for out in (volume, raw):
        subprocess.run(gen + ["--output", out], check=True, stdout=subprocess.DEVNULL)
    reference = os.path.join(rt.WORK_DIR, "reference.json")
    tool = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(rt.PLUGIN_DIR))), "bin", "raysuite_contour_tree")
    subprocess.run([tool, "--dims", "36", "36", "36", "--max-branches", "48", raw, reference], check=True)
    sys.exit(subprocess.run([rt.SYSTEM_PYTHON, os.path.join(HERE, "test_client_server.py"), volume, rt.WORK_DIR,
                             reference, "client_server_contour_tree.py"]).returncode)


if __name__ == "__main__":
    main()
