#!/usr/bin/env python3
"""2-rank against 1-rank ratios of a task_volume_scaling result.

    /usr/bin/python3 task_volume_scaling_ratios.py Documentation/Benchmarks/task_volume_scaling.json

For each 2-rank combination: the median frame time and the median of the
ratios of the runs made one after the other (repetitions go round-robin over
the combinations), against 1 rank pinned to core 0 and to core 1 at the same
size and block size. The two vCPUs of these machines can differ in speed, and
which one is faster changes, so a pair of runs made together says more than
a ratio of medians.
"""
import json
import statistics
import sys


def scaling_ratios(results):
    """One dict per 2-rank combination: params, seconds, ratios (core 0, core 1), helper_tasks."""
    single = {}
    for r in results:
        p = r["params"]
        if p["ranks"] == 1:
            single[(p["size"], p["block"], p["cpu"])] = [run["seconds"] for run in r["runs"]]
    rows = []
    for r in results:
        p = r["params"]
        if p["ranks"] != 2:
            continue
        times = [run["seconds"] for run in r["runs"]]
        ratios = []
        for cpu in (0, 1):
            one = single.get((p["size"], p["block"], cpu))
            if not one or len(one) != len(times):
                raise ValueError("no 1-rank run on core %d with as many repetitions for %s" % (cpu, p))
            ratios.append(statistics.median(a / b for a, b in zip(one, times)))
        rows.append({"params": p, "seconds": statistics.median(times), "ratios": ratios,
                     "helper_tasks": statistics.median(run.get("helper_tasks", 0) for run in r["runs"])})
    return rows


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        results = json.load(f)["results"]
    try:
        rows = scaling_ratios(results)
    except ValueError as e:
        sys.exit("task_volume_scaling_ratios.py: %s" % e)
    for row in rows:
        p = row["params"]
        print("%d^3 blocks %d slabs across %s helper %s: %.3f s, %.2fx / %.2fx against core 0 / core 1, "
              "%d helper tasks" % (p["size"], p["block"], "xyz"[p["split"]], p["helper"], row["seconds"],
                                   row["ratios"][0], row["ratios"][1], row["helper_tasks"]))


if __name__ == "__main__":
    main()
