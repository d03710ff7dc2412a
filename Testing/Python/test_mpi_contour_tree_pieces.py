"""Contour Tree Segmentation on 2, 3 and 4 ranks equals one rank's, piece by piece, and VTK-m's tree.

Run: /usr/bin/python3 test_mpi_contour_tree_pieces.py VTKM_PEER_EXE
Hard cases as fields split by a Programmable Source (plateaus and critical
points on a border, uint8 ties, a checkerboard, a constant field, a 2-D image,
uneven pieces, a one-plane piece, an empty piece, NaN), and a generated jet
read by ParaView's own XML image reader, which hands each rank its piece.
Every rank's BranchId, UnsimplifiedBranchId and ArcId at every vertex, the
tree and the branch table must equal one rank's; the work must be divided
(no rank holds more than its piece); the trees at every rank count must equal VTK-m's.
"""
import glob
import json
import os
import subprocess
import sys

import numpy as np

import contour_tree_peer as peer
import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))
LABELS = ("BranchId", "UnsimplifiedBranchId", "ArcId")


def fields():
    z, y, x = 9, 10, 21
    zz, yy, xx = np.meshgrid(np.arange(z), np.arange(y), np.arange(x), indexing="ij")
    c = 10.0  # the 2-rank border (x = 10) and, at 3 and 4 ranks, near one
    rng = np.random.default_rng(11)
    noise = rng.random((z, y, x), dtype=np.float32)
    bump = np.exp(-0.15 * ((yy - 4.5) ** 2 + (zz - 4) ** 2))
    return {
        "noise": noise,
        "plateau-on-border": np.where(np.abs(xx - c) <= 3, np.float32(0.5), noise),
        "maximum-on-border": (-((xx - c) ** 2 + (yy - 5) ** 2 + (zz - 4) ** 2)).astype(np.float32),
        "minimum-on-border": ((xx - c) ** 2 + (yy - 5) ** 2 + (zz - 4) ** 2).astype(np.float32),
        "saddle-on-border": (np.cos(0.6 * (xx - c)) * bump).astype(np.float32),
        "uint8-ties": peer.plateaus((x, y, z), 6),
        "checkerboard": peer.checkerboard((x, y, z)),
        "constant": np.full((z, y, x), 3.0, dtype=np.float32),
        "image-2d": rng.random((1, 31, 41), dtype=np.float32),
        "nan": np.where((xx == 19) & (yy == 2) & (zz == 1), np.float32(np.nan), noise),
    }


CASES = [("noise", "even"), ("noise", "uneven"), ("noise", "one-layer"), ("noise", "empty-last"),
         ("plateau-on-border", "even"), ("maximum-on-border", "even"), ("minimum-on-border", "even"),
         ("saddle-on-border", "even"),
         ("uint8-ties", "even"), ("checkerboard", "even"), ("constant", "even"), ("image-2d", "uneven"),
         ("nan", "even")]


def run(ranks, work, listing, cases):
    out = os.path.join(work, "ranks%d" % ranks)
    os.makedirs(out, exist_ok=True)
    for f in glob.glob(os.path.join(out, "*.npz")):
        os.remove(f)
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = rt.XVFB + mpi + ["pvbatch", "--symmetric", os.path.join(HERE, "mpi_contour_tree_pieces.py"),
                           cases, listing, out]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if done.returncode != 0 or "PASSED" not in done.stdout:
        raise AssertionError("%s failed:\n%s\n%s" % (" ".join(cmd), done.stdout[-3000:], done.stderr[-3000:]))
    return out, done.stderr


def load(out, tag, ranks):
    return [dict(np.load(os.path.join(out, "%s.rank%d.npz" % (tag, r)))) for r in range(ranks)]


def assemble(pieces, shape):
    """Labels on the whole grid from the pieces; a vertex several pieces
    hold must get the same labels from each."""
    whole = {n: np.full(shape, -1, dtype=np.int64) for n in LABELS}
    for p in pieces:
        e = p["extent"]
        if e[1] < e[0]:
            continue
        box = (slice(e[4], e[5] + 1), slice(e[2], e[3] + 1), slice(e[0], e[1] + 1))
        for n in LABELS:
            mine = p[n].reshape(e[5] - e[4] + 1, e[3] - e[2] + 1, e[1] - e[0] + 1)
            seen = whole[n][box]
            rt.check(np.all((seen == -1) | (seen == mine)), "%s differs between two pieces sharing vertices" % n)
            whole[n][box] = mine
    return whole


def differences(reference, other):
    """Names of what differs between two assembled runs (labels, tree, table)."""
    diffs = [n for n in LABELS if not np.array_equal(reference[n], other[n])]
    for key in reference:
        if key.startswith(("table_", "supernodes", "superarcs")) and not np.array_equal(reference[key], other[key]):
            diffs.append(key)
    return diffs


def as_peer_json(rank0):
    nodes = rank0["supernodes"]
    saddle, extremum = rank0["table_SaddleVertex"], rank0["table_ExtremumVertex"]
    return {"supernodes": nodes.tolist(),
            "superarcs": [[int(nodes[a]), int(nodes[b])] for a, b in rank0["superarcs"]],  # low, high by value
            "branches": [[int(s), int(e)] for s, e in zip(saddle[1:], extremum[1:])],
            "root": [int(saddle[0]), int(extremum[0])]}


def main():
    vtkm = sys.argv[1]
    work = os.path.join(rt.WORK_DIR, "contour_tree_pieces")
    os.makedirs(work, exist_ok=True)
    data = fields()
    cases = os.path.join(work, "fields.npz")
    np.savez(cases, **data)
    jet = os.path.join(work, "jet48.vti")
    subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"), "--size", "48",
                    "--seed", "5", "--output", jet], check=True, stdout=subprocess.DEVNULL)
    listing = os.path.join(work, "cases.json")
    json.dump([{"name": n, "split": s} for n, s in CASES] + [{"name": "reader:" + jet, "split": "reader"}],
              open(listing, "w"))
    tags = ["%s.%s" % (n, s) for n, s in CASES] + ["reader-%s.reader" % jet.replace("/", "_")]
    shapes = [data[n].shape for n, _ in CASES] + [(48, 48, 48)]

    one, _ = run(1, work, listing, cases)
    reference = {}
    for tag, shape in zip(tags, shapes):
        [p] = load(one, tag, 1)
        if "failed" not in p:
            reference[tag] = dict(assemble([p], shape), **{k: v for k, v in p.items() if k not in LABELS})
    rt.check(set(reference) == set(tags) - {"nan.even"}, "one rank segmented %s" % sorted(reference))

    for ranks in (2, 3, 4):
        out, stderr = run(ranks, work, listing, cases)
        for tag, shape in zip(tags, shapes):
            pieces = load(out, tag, ranks)
            if tag == "nan.even":
                rt.check(all("failed" in p for p in pieces), "NaN: a rank produced labels")
                rt.check(stderr.count("Contour Tree Segmentation of 'f' failed") >= ranks,
                         "NaN: every rank must say why:\n" + stderr[-2000:])
                continue
            whole = dict(assemble(pieces, shape), **{k: v for k, v in pieces[0].items() if k not in LABELS})
            diffs = differences(reference[tag], whole)
            rt.check(not diffs, "%d ranks, %s: %s differ from one rank's" % (ranks, tag, diffs))
            held = [p["counters"][r][0] for r, p in enumerate(pieces)]
            holders = sum(1 for p in pieces if p["extent"][1] >= p["extent"][0])
            rt.check(int(pieces[0]["pieces"]) == holders, "%s: ContourTreeInputPieces is wrong" % tag)
            rt.check(holders > 1 or tag == "noise.empty-last", "%s: the field was not split: %s" % (tag, held))
            if tag.endswith((".even", ".reader")):
                # Divided: each rank holds its piece, one shared plane per border.
                bound = np.prod(shape) / ranks + 2 * max(shape[0] * shape[1], shape[1] * shape[2], shape[0] * shape[2])
                rt.check(max(held) <= bound, "%d ranks, %s: a rank held %d of %d vertices"
                         % (ranks, tag, max(held), np.prod(shape)))
            diffs = peer.compare(as_peer_json(whole), vtkm_tree(vtkm, work, tag, data),
                                 names=("RaySuite %d ranks" % ranks, "VTK-m"))
            rt.check(not diffs, "%s at %d ranks against VTK-m:\n%s" % (tag, ranks, "\n".join(diffs)))
        print("%d ranks: %d cases equal to one rank's" % (ranks, len(reference)))
        if ranks == 2:
            # Negative control: a rank that put its piece one plane off.
            tag = "noise.even"
            right = dict(assemble(load(out, tag, ranks), data["noise"].shape))
            wrong = {n: v.copy() for n, v in right.items()}
            for n in LABELS:
                wrong[n][:, :, 11:] = right[n][:, :, 10:-1]
            wrong.update({k: v for k, v in reference[tag].items() if k not in LABELS})
            rt.check(differences(reference[tag], wrong), "a piece one plane off passes the comparison")
    jet_rank0 = load(os.path.join(work, "ranks4"), tags[-1], 4)[0]
    print("jet 48^3 by ParaView's reader at 4 ranks: per-rank vertices %s, boundary vertices sent %s"
          % ([int(c[0]) for c in jet_rank0["counters"]], [int(c[1]) for c in jet_rank0["counters"]]))


VTKM_TREES = {}


def vtkm_tree(vtkm, work, tag, data):
    """VTK-m's tree of a case's field (run once per case)."""
    if tag not in VTKM_TREES:
        VTKM_TREES[tag] = peer.run_peer(vtkm, *write_raw(work, tag, data))
    return VTKM_TREES[tag]


def write_raw(work, tag, data):
    raw = os.path.join(work, tag[:40].replace("/", "_") + ".raw")
    name = tag.split(".")[0]
    field = data[name] if name in data else peer.jet(48, seed=5)  # the generator's .vti values
    dims, dtype = peer.write_raw(raw, field)
    return raw, dims, dtype


if __name__ == "__main__":
    main()
    print("PASSED")
