"""Runs a ContourTreeDepthImages benchmark program on a generated volume (for the ctdi_*.json specs).

Usage: /usr/bin/python3 ctdi_benchmark.py FIELD PROGRAM [ARGS...]
FIELD: jet<N> (Data/generate_volume.py, float32) or noise<N> (i.i.d. uniform float32), N^3.
PROGRAM: ours (raysuite_contour_tree), vtkm (raysuite_vtkm_contour_tree) or ctdi
(raysuite_ctdi_benchmark; ARGS are passed on). The volume is made once in
$RAYSUITE_BENCH_DATA; programs come from the build of $RAYSUITE_PLUGIN_DIR.
Prints one RAYSUITE_METRICS line.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))


def volume(field):
    kind, n = re.fullmatch(r"(jet|noise)(\d+)", field).groups()
    n = int(n)
    data = os.environ.get("RAYSUITE_BENCH_DATA", tempfile.gettempdir())
    os.makedirs(data, exist_ok=True)
    path = os.path.join(data, "%s.raw" % field)
    if not os.path.isfile(path):
        if kind == "jet":
            subprocess.run([sys.executable, os.path.join(SOURCE, "Data", "generate_volume.py"), "--size", str(n),
                            "--seed", "1", "--output", path], check=True, stdout=subprocess.DEVNULL)
        else:
            np.random.default_rng(1).random(n ** 3, dtype=np.float32).tofile(path)
    return path, n


def main():
    field, program, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    raw, n = volume(field)
    plugins = os.environ["RAYSUITE_PLUGIN_DIR"]
    bin_dir = os.path.normpath(os.path.join(plugins, "..", "..", "..", "bin"))
    dims = [str(n)] * 3
    if program == "ctdi":
        out = subprocess.run([os.path.join(bin_dir, "raysuite_ctdi_benchmark"), "--raw", raw, "--dims"] + dims + args,
                             check=True, capture_output=True, text=True).stdout
        print(out.strip())
        return
    exe = {"ours": "raysuite_contour_tree", "vtkm": "raysuite_vtkm_contour_tree"}[program]
    with tempfile.TemporaryDirectory() as tmp:
        result = os.path.join(tmp, "tree.json")
        subprocess.run([os.path.join(bin_dir, exe), "--dims"] + dims + ["--type", "float32", raw, result],
                       check=True, capture_output=True)
        doc = json.load(open(result))
    seconds = doc["seconds"]
    total = seconds["total"] if "total" in seconds else seconds["contour_tree"] + seconds["branch_decomposition"]
    print("RAYSUITE_METRICS " + json.dumps({
        "seconds": total, "peak_rss_bytes": doc["peak_rss_bytes"],
        "bytes_per_vertex": doc["peak_rss_bytes"] / n ** 3, "critical_points": len(doc["supernodes"]),
        "branches": len(doc["branches"]) + 1}))


if __name__ == "__main__":
    main()
