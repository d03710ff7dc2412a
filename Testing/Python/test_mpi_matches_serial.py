"""`mpirun -np 2 pvbatch` gives exactly the single-rank result.

Run: /usr/bin/python3 test_mpi_matches_serial.py INPUT [PROPERTY=VALUE ...]
INPUT is a particle file or generated:COUNT:SEED (Data/generate_particles.py).
"""
import os
import subprocess
import sys

import numpy as np

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def run(ranks, source, output, properties):
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = rt.XVFB + mpi + ["pvbatch", os.path.join(HERE, "mpi_neighborhoods.py"),
                                      source, output] + properties
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if done.returncode != 0 or "PASSED" not in done.stdout:
        raise AssertionError("%s failed:\n%s\n%s" % (" ".join(cmd), done.stdout[-3000:], done.stderr[-3000:]))
    print(done.stdout.strip().splitlines()[0])
    result = np.load(output)
    order = np.argsort(result["id"], kind="stable")
    return {k: (result[k][order] if result[k].ndim else result[k]) for k in result.files}


def main():
    source, properties = sys.argv[1], sys.argv[2:]
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    if source.startswith("generated:"):
        _, count, seed = source.split(":")
        source = rt.generated_particles(int(count), seed=int(seed))
    one = run(1, source, os.path.join(rt.WORK_DIR, "one_rank.npz"), properties)
    two = run(2, source, os.path.join(rt.WORK_DIR, "two_ranks.npz"), properties)
    rt.check(len(np.unique(one["id"])) == len(one["id"]), "ids must be unique")
    rt.check(np.array_equal(one["id"], two["id"]), "both runs see the same particles")
    rt.check(set(np.unique(two["rank"])) == {0, 1}, "the data must really be split over 2 ranks")
    share = np.mean(two["rank"] == 1)
    rt.check(0.1 < share < 0.9, "rank 1 holds %.0f%% of the particles" % (100 * share))
    rt.check(np.array_equal(one["xyz"], two["xyz"]), "positions kept")
    compared = [k for k in one if k not in ("id", "rank", "xyz", "estimated", "worker")]
    rt.check("SmoothingLength" in compared, "results missing: %s" % compared)
    for name in compared:
        diff = np.count_nonzero(np.any((one[name] != two[name]).reshape(len(one["id"]), -1), axis=1))
        rt.check(diff == 0, "%s differs at %d of %d particles between 1 and 2 ranks" % (name, diff, len(one[name])))
    rt.check(np.array_equal(one["estimated"], two["estimated"], equal_nan=True), "estimated h differs")
    print("1 rank == 2 ranks for %d particles (%s), rank 1 held %.0f%%"
          % (len(one["id"]), ", ".join(compared), 100 * share))
    if "worker" in one:
        # Thesis 3.5: the ranks split the kernel work, they do not each redo it.
        kernels = one["KernelRole"] == 1
        rt.check(np.all(one["worker"][kernels] == 0) and np.all(one["worker"][~kernels] == -1),
                 "one rank does all kernel work")
        rt.check(np.all(two["worker"][~kernels] == -1), "only kernels have a worker")
        by1 = np.mean(two["worker"][kernels] == 1)
        rt.check(set(np.unique(two["worker"][kernels])) == {0, 1} and 0.45 < by1 < 0.55,
                 "2 ranks must split the kernels evenly: rank 1 did %.1f%%" % (100 * by1))
        print("kernel work split: rank 0 %.1f%%, rank 1 %.1f%% of %d kernels"
              % (100 * (1 - by1), 100 * by1, np.count_nonzero(kernels)))


if __name__ == "__main__":
    rt.run_driver(main)
