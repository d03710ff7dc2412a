"""The per-rank table of Documentation/ContourTreeDepthImages.md from a ctdi_ranks benchmark result.

Run: /usr/bin/python3 ctdi_ranks_table.py Documentation/Benchmarks/ctdi_ranks.json [more.json ...]
For every field and rank count: medians over the runs of the largest per-rank
memory growth and CPU time (segmentation, then writer), as fractions of one
rank's, the bytes a rank moved, and a critical-path estimate: the largest
per-rank CPU over the segmentation's compute steps (waiting in the exchange
left out), i.e. what N real cores would take if the exchange were free.
"""
import json
import statistics
import sys


def compute_cpu(run):
    return max(sum(v for k, v in rank["step_cpu_seconds"].items() if k != "exchange") for rank in run["per_rank"])


def rows(path):
    results = json.load(open(path))
    revision = results["machine"].get("revision", "?")
    by_field = {}
    for r in results["results"]:
        s = r["summary"]
        runs = [x for x in r["runs"] if "per_rank" in x]
        by_field.setdefault(r["params"]["field"], {})[r["params"]["ranks"]] = {
            "growth": s["max_growth_mib"]["median"], "cpu": s["max_cpu_seconds"]["median"],
            "path": statistics.median(compute_cpu(x) for x in runs),
            "writer_growth": s["writer_max_growth_mib"]["median"], "writer_cpu": s["writer_max_cpu_seconds"]["median"],
            "moved": s["max_bytes_moved"]["median"], "vertices": s["max_vertices"]["median"], "n": len(runs),
            "digest": {x["table_digest"] for x in runs}}
    for field, ranks in by_field.items():
        one = ranks[1]
        digests = set().union(*(v["digest"] for v in ranks.values()))
        for n, v in sorted(ranks.items()):
            yield ("| %s | %d | %.2fM | %.0f MiB (%.2f) | %.2f s (%.2f) | %.2f s | %.0f MiB (%.2f) | %.2f s (%.2f) | %.1f MB | %s | %d, %s |"
                   % (field, n, v["vertices"] / 1e6, v["growth"], v["growth"] / one["growth"], v["cpu"],
                      v["cpu"] / one["cpu"], v["path"], v["writer_growth"], v["writer_growth"] / one["writer_growth"],
                      v["writer_cpu"], v["writer_cpu"] / one["writer_cpu"], v["moved"] / 1e6,
                      "same" if len(digests) == 1 else "DIFFERENT", v["n"], revision))


def main():
    print("| field | ranks | vertices per rank (max) | segmentation: memory growth per rank (of 1 rank) | CPU per rank (of 1 rank) "
          "| critical path (compute CPU, max rank) | writer: memory growth per rank (of 1 rank) | writer CPU per rank (of 1 rank) "
          "| bytes moved per rank (max) | branch table vs 1 rank | runs, revision |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for path in sys.argv[1:]:
        for row in rows(path):
            print(row)


if __name__ == "__main__":
    main()
