"""Task Volume in a `mpiexec -n 2 pvserver` session with a pvpython client, against one pvbatch rank.

Run: /usr/bin/python3 test_client_server_task_volume.py
"""
import os
import subprocess
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    one = os.path.join(rt.WORK_DIR, "one")
    subprocess.run(rt.XVFB + ["pvbatch", os.path.join(HERE, "mpi_task_volume.py"), one], check=True,
                   stdout=subprocess.DEVNULL)
    sys.exit(subprocess.run([rt.SYSTEM_PYTHON, os.path.join(HERE, "test_client_server.py"), "-", rt.WORK_DIR,
                             one + ".png", "client_server_task_volume.py"]).returncode)


if __name__ == "__main__":
    main()
