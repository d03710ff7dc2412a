"""Per-rank results of the pvbatch --symmetric benchmarks: each rank writes
its figures to OUT_DIR/rank_R.json, rank 0 reads them all after a barrier."""
import json
import os


def write_rank(out_dir, rank, figures):
    with open(os.path.join(out_dir, "rank_%d.json" % rank), "w") as f:
        json.dump(figures, f)


def read_ranks(out_dir, ranks):
    every = []
    for r in range(ranks):
        with open(os.path.join(out_dir, "rank_%d.json" % r)) as f:
            every.append(json.load(f))
    return every
