"""Offline Task Volume: a brick file written and read back by the plugin, rendered on demand on 1 and 2 ranks.

Run: /usr/bin/python3 test_task_volume_offline.py
"""
import os

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    script = os.path.join(HERE, "task_volume_offline.py")
    out = rt.run_checked(rt.XVFB + ["pvbatch", script, rt.WORK_DIR, "write"])
    rt.check("PASSED" in out, out)
    print("\n".join(line for line in out.splitlines() if "offline" in line or "negative controls" in line))
    # Retried when the two ranks hang or lose their X server at start-up
    # (Documentation/Development.md), like the other MPI picture tests.
    out = rt.run_logged(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "pvbatch", script,
                                   rt.WORK_DIR], os.path.join(rt.WORK_DIR, "mpirun.log"), timeout=120)
    rt.check("PASSED" in out, out)
    print("\n".join(line for line in out.splitlines() if "offline" in line or "negative controls" in line))
    print("PASSED")


if __name__ == "__main__":
    main()
