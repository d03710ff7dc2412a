"""Runs raysuite_task_volume_benchmark on a generated volume (for the task_volume_*.json specs).

Usage: /usr/bin/python3 task_volume_benchmark.py FIELD [ARGS...]   (FIELD: jet<N> or noise<N>, see ctdi_benchmark.py)
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ctdi_benchmark import volume  # noqa: E402


def main():
    raw, n = volume(sys.argv[1])
    bin_dir = os.path.normpath(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "..", "..", "..", "bin"))
    out = subprocess.run([os.path.join(bin_dir, "raysuite_task_volume_benchmark"), "--raw", raw, "--size", str(n)]
                         + sys.argv[2:], check=True, capture_output=True, text=True).stdout
    print(out.strip())


if __name__ == "__main__":
    main()
