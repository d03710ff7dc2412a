"""Distributed layered depth images: the bundle written at 1, 2, 3 and 4 ranks
(`mpirun -np N pvbatch --symmetric`, ParaView's XML image reader handing each
rank its piece, each rank rendering its own block) reads back to the same
fragments as one rank's: the same counts per pixel and branch ids, normals,
depth within the 16-bit quantisation. The counters show the work divided: every
rank rendered only part of the fragments and sent O(fragments) bytes. Negative
control: keeping the block-entry fragments in the merge changes the bundle.
A bad piece on one rank: a clear error on every rank and no file.

Run: /usr/bin/python3 test_mpi_ldi_ranks.py
"""
import json
import os
import re
import subprocess

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    volume = os.path.join(rt.WORK_DIR, "jet.vti")
    subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"),
                    "--dims", "36", "30", "42", "--seed", "5", "--output", volume],
                   check=True, stdout=subprocess.DEVNULL)
    script = os.path.join(HERE, "mpi_ldi_ranks.py")
    prefixes = {}
    keep, bad = os.path.join(rt.WORK_DIR, "keep"), os.path.join(rt.WORK_DIR, "bad")
    for n in (1, 2, 3, 4):
        prefixes[n] = os.path.join(rt.WORK_DIR, "ranks%d" % n)
        # In the same runs: at 3 ranks the negative control, at 2 a bad piece.
        extra = {2: ["--bad", bad], 3: ["--keep", keep]}.get(n, [])
        run = subprocess.run(rt.XVFB + ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(n),
                                        "pvbatch", "--symmetric", script, volume, prefixes[n]] + extra,
                             capture_output=True, text=True, timeout=300)
        rt.check(run.returncode == 0, "%d ranks failed:\n%s\n%s" % (n, run.stdout[-3000:], run.stderr[-3000:]))
        if n == 2:
            text = run.stdout + run.stderr
            rt.check("RAYSUITE_BAD_FILE 0" in run.stdout and "RAYSUITE_BAD_FILE 1" not in run.stdout
                     and not os.path.exists(bad + ".ctdi"), "a bad piece left a file: %s" % run.stdout[-2000:])
            rank1 = re.search(r"pvbatch\.1 .*Contour Tree Depth Image writer: the input is not the image output "
                              r"of Contour Tree Segmentation", text)
            rank0 = re.search(r"pvbatch\.0 .*Contour Tree Depth Image writer: another rank rejected its piece", text)
            rt.check(rank1 and rank0, "the bad piece's error on every rank:\n%s" % text[-3000:])
            print("bad piece on rank 1: error on rank 1 (%s...) and on rank 0 (another rank rejected its piece), "
                  "no file" % rank1.group(0)[:60])

    # Counters: the work is divided, the bytes moved are O(fragments).
    one = json.load(open(prefixes[1] + ".json"))
    total = one["counters"][0][0]
    rt.check(one["counters"][0][1:] == [0, 0], "one rank moves nothing: %s" % one["counters"])
    for n in (2, 3, 4):
        c = json.load(open(prefixes[n] + ".json"))
        rows = c["counters"]
        rendered = [r[0] for r in rows]
        rt.check(len(rows) == n, "%d rows of counters" % n)
        rt.check(sum(1 for r in rendered if r > 0) >= 2, "%d ranks: several ranks rendered: %s" % (n, rendered))
        rt.check(max(rendered) < total, "%d ranks: each rank rendered part of the %d fragments: %s"
                 % (n, total, rendered))
        # The merge drops only entry fragments: at most one per block and pixel.
        rt.check(total <= sum(rendered) <= total + (n - 1) * c["views"] * c["pixels"],
                 "%d ranks: rendered %s against %d" % (n, rendered, total))
        sent = [r[1] for r in rows]
        rt.check(sent[0] == 0 and rows[0][2] == sum(sent), "%d ranks: rank 0 receives what the others send" % n)
        for r in range(1, n):
            # header + (pixel, count) per non-empty pixel + 10 bytes per fragment, per view
            rt.check(sent[r] <= c["views"] * 24 + 18 * rendered[r],
                     "%d ranks: rank %d sent %d bytes for %d fragments" % (n, r, sent[r], rendered[r]))
        print("%d ranks: fragments rendered per rank %s (one rank: %d), bytes sent %s, received on rank 0 %d"
              % (n, rendered, total, sent, rows[0][2]))

    out = rt.run_checked(rt.XVFB + ["pvbatch", os.path.join(HERE, "ldi_bundles_compare.py"), prefixes[1] + ".ctdi"]
                         + [prefixes[n] + ".ctdi" for n in (2, 3, 4)] + ["--differs", keep + ".ctdi", "--total", str(total)])
    rt.check("PASSED" in out, out)
    print("\n".join(l for l in out.splitlines() if l != "PASSED"))
    print("PASSED")


if __name__ == "__main__":
    main()
