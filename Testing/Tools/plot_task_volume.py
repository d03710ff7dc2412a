"""Pictures of Task Volume runs: the block x tile heat map (thesis Fig. 5.4) and a task trace (Fig. 5.6).

Usage: /usr/bin/python3 plot_task_volume.py heatmap REPORT.json OUT.png [TITLE]
       /usr/bin/python3 plot_task_volume.py trace TRACE.json OUT.png
REPORT.json is run_benchmarks.py's --json output of task_volume_granularity.json;
TRACE.json a frame's Chrome trace (the representation's TraceFile).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def heatmap(report, out, title="Task Volume: seconds per frame (median)"):
    results = json.load(open(report))["results"]
    blocks = sorted({r["params"]["block"] for r in results})
    tiles = sorted({r["params"]["tile"] for r in results})
    grid = np.full((len(blocks), len(tiles)), np.nan)
    for r in results:
        runs = [run["seconds"] for run in r["runs"] if "seconds" in run]
        if runs:
            grid[blocks.index(r["params"]["block"]), tiles.index(r["params"]["tile"])] = np.median(runs)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    im = ax.imshow(grid, cmap="viridis_r", origin="lower")
    for i in range(len(blocks)):
        for j in range(len(tiles)):
            dark = grid[i, j] > 0.5 * (np.nanmin(grid) + np.nanmax(grid))
            ax.text(j, i, "%.2f" % grid[i, j], ha="center", va="center", color="white" if dark else "black", fontsize=8)
    ax.set_xticks(range(len(tiles)), [str(t) for t in tiles])
    ax.set_yticks(range(len(blocks)), [str(b) for b in blocks])
    ax.set_xlabel("tile size (pixels)")
    ax.set_ylabel("block size (cells)")
    ax.set_title(title)
    fig.colorbar(im, ax=ax, label="seconds")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def trace(path, out):
    events = json.load(open(path))["traceEvents"]
    threads = sorted({(e["pid"], e["tid"]) for e in events})
    fig, ax = plt.subplots(figsize=(9, 1 + 0.6 * len(threads)))
    colors = {"io": "tab:green", "render": "tab:blue", "composite": "tab:orange", "send": "tab:red"}
    labelled = set()
    for row, key in enumerate(threads):
        mine = [e for e in events if (e["pid"], e["tid"]) == key]
        for kind in colors:
            bars = [(e["ts"] / 1000.0, max(e["dur"] / 1000.0, 0.01)) for e in mine if e["cat"] == kind]
            if bars:
                ax.broken_barh(bars, (row - 0.4, 0.8), facecolors=colors[kind],
                               label=kind if kind not in labelled else None)
                labelled.add(kind)
    # Thread -1: a rank's MPI thread outside the render threads' arena.
    ax.set_yticks(range(len(threads)), ["rank %d thread %s" % (p, t if t >= 0 else "main") for p, t in threads])
    ax.set_xlabel("milliseconds since the frame began")
    ax.set_title("Task Volume: the tasks of one frame per rank and thread")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    {"heatmap": heatmap, "trace": trace}[sys.argv[1]](*sys.argv[2:])
