"""Runs raysuite_task_volume_benchmark on a generated volume (for the task_volume_*.json specs).

Usage: /usr/bin/python3 task_volume_benchmark.py FIELD [--ranks K] [ARGS...]
FIELD: jet<N> or noise<N> (see ctdi_benchmark.py); --ranks K runs it under mpiexec -n K
(which binds rank r to core r). --cpu C pins a 1-rank run to core C (taskset; "any": the
system's choice): the two vCPUs of these machines can differ in speed by a third for hours,
so a 1-rank figure says little unless one knows which core ran it.
ARGS "--bricks NAME" name a brick file in the benchmark data folder.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ctdi_benchmark import volume  # noqa: E402


def main():
    raw, n = volume(sys.argv[1])
    args = sys.argv[2:]
    launcher = []
    if "--ranks" in args:
        at = args.index("--ranks")
        ranks = int(args[at + 1])
        del args[at:at + 2]
        if ranks > 1:
            launcher = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)]
    if "--cpu" in args:
        at = args.index("--cpu")
        cpu = args[at + 1]
        del args[at:at + 2]
        if cpu != "any":
            if launcher:
                sys.exit("task_volume_benchmark.py: --cpu pins a 1-rank run (mpiexec binds the ranks itself)")
            launcher = ["taskset", "-c", str(int(cpu))]
    if "--bricks" in args:
        at = args.index("--bricks") + 1
        args[at] = os.path.join(os.path.dirname(raw), args[at])
    bin_dir = os.path.normpath(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "..", "..", "..", "bin"))
    out = subprocess.run(launcher + [os.path.join(bin_dir, "raysuite_task_volume_benchmark"), "--raw", raw,
                                     "--size", str(n)] + args, check=True, capture_output=True, text=True).stdout
    print(out.strip())


if __name__ == "__main__":
    main()
