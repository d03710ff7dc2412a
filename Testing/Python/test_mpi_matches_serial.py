"""`mpirun -np N pvbatch` gives exactly the single-rank result.

Run: /usr/bin/python3 test_mpi_matches_serial.py INPUT [Ranks=N] [Split=S] [PROPERTY=VALUE ...]
INPUT is a particle file or generated:COUNT:SEED (Data/generate_particles.py);
N ranks (default 2) hold the pieces of split S (raysuite_testing's
piece_source_script: slab, random, one, empty-first).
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
    options = dict(p.split("=", 1) for p in properties if p.split("=", 1)[0] in ("Ranks", "Split"))
    properties = [p for p in properties if p.split("=", 1)[0] != "Ranks"]
    ranks, split = int(options.get("Ranks", 2)), options.get("Split", "slab")
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    if source.startswith("generated:"):
        _, count, seed = source.split(":")
        source = rt.generated_particles(int(count), seed=int(seed))
    one = run(1, source, os.path.join(rt.WORK_DIR, "one_rank.npz"), properties)
    two = run(ranks, source, os.path.join(rt.WORK_DIR, "%d_ranks.npz" % ranks), properties)
    rt.check(len(np.unique(one["id"])) == len(one["id"]), "ids must be unique")
    rt.check(np.array_equal(one["id"], two["id"]), "both runs see the same particles")
    holders = set(range(1, ranks)) if split in ("one", "empty-first") else set(range(ranks))
    holders = {ranks - 1} if split == "one" else holders
    rt.check(set(np.unique(two["rank"])) == holders, "the data must really be split over the ranks %s" % holders)
    share = np.mean(two["rank"] == 1)
    rt.check(np.array_equal(one["xyz"], two["xyz"]), "positions kept")
    compared = [k for k in one if k not in ("id", "rank", "xyz", "estimated", "worker")]
    rt.check("SmoothingLength" in compared, "results missing: %s" % compared)
    for name in compared:
        diff = np.count_nonzero(np.any((one[name] != two[name]).reshape(len(one["id"]), -1), axis=1))
        rt.check(diff == 0, "%s differs at %d of %d particles between 1 and 2 ranks" % (name, diff, len(one[name])))
    # The field value travels to the client from the first non-empty piece;
    # when rank 0 holds none, it arrives through ParaView's fetch with 11
    # significant digits (every per-particle h above is equal to the bit).
    digits = 1e-10 if split in ("one", "empty-first") else 0.0
    same = lambda a, b: np.allclose(a, b, rtol=digits, atol=0.0, equal_nan=True)  # noqa: E731
    rt.check(same(one["estimated"], two["estimated"]),
             "estimated h differs: %r vs %r" % (one["estimated"], two["estimated"]))
    # Measured: 2e-11 relative with an empty rank 0; an estimate 1e-9 off fails.
    # (With h from an array nothing is estimated: NaN on both, nothing to perturb.)
    if np.all(np.isfinite(one["estimated"])):
        rt.check(not same(one["estimated"], one["estimated"] * (1 + 1e-9)), "the h tolerance passes a wrong estimate")
    else:
        rt.check("SmoothingLengthArray=h" in properties, "estimated h is NaN: %r" % one["estimated"])
    print("1 rank == %d ranks (%s split) for %d particles (%s), rank 1 held %.0f%%"
          % (ranks, split, len(one["id"]), ", ".join(compared), 100 * share))
    if "worker" in one:
        # Each rank shapes the kernels of the particles in its own box of
        # space, once; a split already in space (these slabs) stays put.
        kernels = one["KernelRole"] == 1
        rt.check(np.all(one["worker"][kernels] == 0) and np.all(one["worker"][~kernels] == -1),
                 "one rank does all kernel work")
        rt.check(np.all(two["worker"][~kernels] == -1), "only kernels have a worker")
        rt.check(set(np.unique(two["worker"][kernels])) == set(range(ranks)), "every rank shapes kernels")
        at_home = np.mean(two["worker"][kernels] == two["rank"][kernels])
        rt.check(split != "slab" or at_home > 0.95,
                 "only %.1f%% of the kernels were shaped where their particle is" % (100 * at_home))
        shares = [np.mean(two["worker"][kernels] == r) for r in range(ranks)]
        print("kernel work per rank %s of %d kernels, %.2f%% shaped away from their particle's rank"
              % (["%.1f%%" % (100 * x) for x in shares], np.count_nonzero(kernels), 100 * (1 - at_home)))

if __name__ == "__main__":
    rt.run_driver(main)
