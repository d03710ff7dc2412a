#!/usr/bin/env python3
"""Sanity checks of raysuite_vtkm_contour_tree (the VTK-m contour tree peer).

usage: test_vtkm_contour_tree_sanity.py EXE WORKDIR

1. Tiny fields whose contour tree and branch decomposition are derived by
   hand (see the comments at each case).
2. Small random fields (noise, uint8 plateaus, checkerboard; 1-D, 2-D, 3-D,
   slabs) against an independent brute-force contour tree written here
   (join and split trees by union-find on the Freudenthal grid, merged as in
   Carr, Snoeyink and Axen 2003), and structural checks of the branches.
3. Bad input: wrong file size, NaN, single vertex, unknown type.
"""

import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "Python"))
import contour_tree_peer as ctp  # noqa: E402

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL:", message)
    return condition


def run(exe, workdir, name, array):
    raw = os.path.join(workdir, name + ".raw")
    dims, dtype = ctp.write_raw(raw, array)
    return ctp.run_peer(exe, raw, dims, dtype, output=os.path.join(workdir, name + ".json"))


# ---- brute-force reference --------------------------------------------------

def freudenthal_offsets(dims):
    """Neighbour offsets (dx, dy, dz) of VTK-m's Freudenthal meshes.

    2-D (Z == 1): +-(1,0), +-(0,1), +-(1,1); 3-D: +-d for d in {0,1}^3 \\ 0
    (MeshStructureFreudenthal2D/3D: 6 and 14 incident edges)."""
    if dims[2] == 1:
        base = [(1, 0, 0), (0, 1, 0), (1, 1, 0)]
    else:
        base = [(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1) if (a, b, c) != (0, 0, 0)]
    return base + [(-a, -b, -c) for a, b, c in base]


def neighbours(dims):
    X, Y, Z = dims
    offsets = freudenthal_offsets(dims)
    nbrs = []
    for v in range(X * Y * Z):
        x, y, z = v % X, (v // X) % Y, v // (X * Y)
        out = []
        for dx, dy, dz in offsets:
            u = (x + dx, y + dy, z + dz)
            if 0 <= u[0] < X and 0 <= u[1] < Y and 0 <= u[2] < Z:
                out.append(u[0] + X * (u[1] + Y * u[2]))
        nbrs.append(out)
    return nbrs


def merge_tree(order, nbrs, rank):
    """Merge tree swept in ``order``: arcs from each vertex to the vertex
    where its component is next extended (parent), by union-find."""
    parent_uf = {}
    lowest = {}
    arcs = {}  # child -> parent (towards the sweep's end)

    def find(a):
        while parent_uf[a] != a:
            parent_uf[a] = parent_uf[parent_uf[a]]
            a = parent_uf[a]
        return a

    for v in order:
        parent_uf[v] = v
        lowest[v] = v
        for u in nbrs[v]:
            if u in parent_uf:
                ru, rv = find(u), find(v)
                if ru != rv:
                    arcs[lowest[ru]] = v
                    parent_uf[ru] = rv
                    lowest[rv] = v
    return arcs


def reference_contour_tree(values, dims):
    """Fully augmented contour tree -> (supernodes, superarcs) in vertex ids."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    n = flat.size
    order = sorted(range(n), key=lambda v: (flat[v], v))  # simulation of simplicity
    rank = [0] * n
    for r, v in enumerate(order):
        rank[v] = r
    nbrs = neighbours(dims)
    join = merge_tree(order[::-1], nbrs, rank)  # maxima are leaves; arcs go down
    split = merge_tree(order, nbrs, rank)       # minima are leaves; arcs go up

    def adjacency(arcs):
        up = {v: set() for v in range(n)}    # neighbours above
        down = {v: set() for v in range(n)}  # neighbours below
        for a, b in arcs.items():
            lo, hi = (a, b) if rank[a] < rank[b] else (b, a)
            up[lo].add(hi)
            down[hi].add(lo)
        return up, down

    jup, jdown = adjacency(join)
    sup, sdown = adjacency(split)
    ct_arcs = []
    alive = set(range(n))
    queue = [v for v in range(n) if (not jup[v] and len(sdown[v]) <= 1) or
             (not sdown[v] and len(jup[v]) <= 1)]
    while len(alive) > 1:
        progressed = False
        for v in list(queue):
            queue.remove(v)
            if v not in alive:
                continue
            if not jup[v] and len(sdown[v]) == 1:      # upper leaf
                (w,) = jdown[v] if jdown[v] else sdown[v]
            elif not sdown[v] and len(jup[v]) == 1:    # lower leaf
                (w,) = sup[v] if sup[v] else jup[v]
            else:
                continue
            ct_arcs.append((v, w))
            alive.discard(v)
            progressed = True
            for up, down in ((jup, jdown), (sup, sdown)):
                above, below = list(up[v]), list(down[v])
                for a in above:
                    down[a].discard(v)
                for b in below:
                    up[b].discard(v)
                if len(above) == 1 and len(below) == 1:
                    up[below[0]].add(above[0])
                    down[above[0]].add(below[0])
                up[v].clear()
                down[v].clear()
            queue = [u for u in alive if (not jup[u] and len(sdown[u]) <= 1) or
                     (not sdown[u] and len(jup[u]) <= 1)]
            break
        if not progressed:
            raise RuntimeError("reference contour tree: no leaf to prune")

    up = {v: [] for v in range(n)}
    down = {v: [] for v in range(n)}
    for a, b in ct_arcs:
        lo, hi = (a, b) if rank[a] < rank[b] else (b, a)
        up[lo].append(hi)
        down[hi].append(lo)
    regular = {v for v in range(n) if len(up[v]) == 1 and len(down[v]) == 1}
    supernodes = sorted(set(range(n)) - regular)
    superarcs = set()
    for s in supernodes:
        for u in up[s]:
            while u in regular:
                u = up[u][0]
            superarcs.add((s, u))
    return supernodes, sorted(superarcs), rank


def reference_height_branches(superarcs, rank, values):
    """VTK-m's height branch decomposition, re-derived on a small tree.

    For a supernode v and a neighbour u in the tree of supernodes, the
    subtree behind u (the side away from v) plus v spans [lo, hi]; its height
    is value(hi) - value(lo). v's best upward (downward) neighbour is the one
    above (below) with the largest height; ties go to the smaller subtree
    minimum, then the larger subtree maximum, both by sort rank
    (EdgeDataHeight::operator<). u and v are on one branch when each is the
    other's best. A branch whose top has a best upward neighbour hangs off
    it (the saddle) and ends in its bottom; one whose bottom has a best
    downward neighbour hangs off that and ends in its top
    (BranchSaddleParentSet). The root branch has neither.
    Returns (sorted [saddle, extremum] list, [root min, root max])."""
    by_rank = np.sort(np.asarray(values, dtype=np.float64).ravel(), kind="stable")
    adj = {}
    for lo, hi in superarcs:
        adj.setdefault(lo, []).append(hi)
        adj.setdefault(hi, []).append(lo)

    def span(u, v):
        seen, stack, lo, hi = {v, u}, [u], rank[u], rank[u]
        while stack:
            w = stack.pop()
            lo, hi = min(lo, rank[w]), max(hi, rank[w])
            for x in adj[w]:
                if x not in seen:
                    seen.add(x)
                    stack.append(x)
        return lo, hi

    best_up, best_down = {}, {}
    for v in adj:
        for side, best in ((1, best_up), (-1, best_down)):
            options = []
            for u in adj[v]:
                if (rank[u] > rank[v]) == (side == 1):
                    lo, hi = span(u, v)
                    lo, hi = min(lo, rank[v]), max(hi, rank[v])
                    options.append((-(by_rank[hi] - by_rank[lo]), lo, -hi, u))
            if options:
                best[v] = min(options)[3]
    # Branches: chains of mutual best neighbours.
    branch_of = {}
    for v in sorted(adj, key=lambda w: rank[w]):
        if v in branch_of:
            continue
        chain, w = [v], v
        while w in best_down and best_up.get(best_down[w]) == w:
            w = best_down[w]
            chain.append(w)
        w = v
        while w in best_up and best_down.get(best_up[w]) == w:
            w = best_up[w]
            chain.append(w)
        for w in chain:
            branch_of[w] = v
    branches, roots = [], []
    for b in set(branch_of.values()):
        members = [w for w in branch_of if branch_of[w] == b]
        bottom = min(members, key=lambda w: rank[w])
        top = max(members, key=lambda w: rank[w])
        saddle = extremum = None
        if top in best_up:
            saddle, extremum = best_up[top], bottom
        if bottom in best_down:
            saddle, extremum = best_down[bottom], top
        if saddle is None:
            roots.append([bottom, top])
        else:
            branches.append([saddle, extremum])
    if len(roots) != 1:
        raise RuntimeError("reference branch decomposition: %d root branches" % len(roots))
    return sorted(branches), roots[0]


def check_branches(name, doc, rank):
    """Structure of a branch decomposition: every superarc lies on exactly one
    branch, each branch is a monotone path from its saddle to its extremum,
    and each leaf ends exactly one branch."""
    arcs = [tuple(a) for a in doc["superarcs"]]
    adj = {}
    for lo, hi in arcs:
        adj.setdefault(lo, []).append(hi)
        adj.setdefault(hi, []).append(lo)
    leaves = {v for v, ns in adj.items() if len(ns) == 1}
    ups = {lo: [] for lo, _ in arcs}
    downs = {hi: [] for _, hi in arcs}
    for lo, hi in arcs:
        ups[lo].append(hi)
        downs[hi].append(lo)

    def monotone_path(a, b):
        """Superarcs of the path from a up to b if it is monotone, else None."""
        lo, hi = (a, b) if rank[a] < rank[b] else (b, a)
        # DFS upwards from lo.
        stack = [(lo, [])]
        while stack:
            v, path = stack.pop()
            if v == hi:
                return path
            for u in ups.get(v, []):
                if rank[u] <= rank[hi]:
                    stack.append((u, path + [(v, u)]))
        return None

    used = []
    ends = []
    all_branches = [("branch", tuple(b)) for b in doc["branches"]] + [("root", tuple(doc["root"]))]
    for kind, (a, b) in all_branches:
        path = monotone_path(a, b)
        if not check(path is not None, "%s: %s %s is not a monotone path of superarcs" % (name, kind, [a, b])):
            continue
        used += path
        ends.append(b)
        if kind == "root":
            ends.append(a)
    check(sorted(used) == sorted(arcs),
          "%s: the branches do not cover each superarc exactly once" % name)
    if all(len(adj[v]) != 2 or len(ups.get(v, [])) == 1 for v in adj):
        # No degenerate extremum-saddles (1-D): branch ends are exactly the leaves.
        check(sorted(ends) == sorted(leaves), "%s: branch ends %s are not the leaves %s"
              % (name, sorted(ends)[:10], sorted(leaves)[:10]))
    check(len(doc["branches"]) + 1 == len(all_branches), "%s: branch count" % name)


def check_against_reference(exe, workdir, name, array):
    doc = run(exe, workdir, name, array)
    dims = ctp.dims_of(array)
    supernodes, superarcs, rank = reference_contour_tree(array, dims)
    ok = check(doc["dims"] == list(dims) and doc["vertices"] == int(np.prod(dims)),
               "%s: dims/vertices %s %s" % (name, doc["dims"], doc["vertices"]))
    ok &= check(doc["supernodes"] == supernodes, "%s: supernodes differ from the reference: %s"
                % (name, ctp.compare({"supernodes": supernodes}, doc, ("reference", "VTK-m"))))
    ok &= check([tuple(a) for a in doc["superarcs"]] == superarcs,
                "%s: superarcs differ from the reference: %s"
                % (name, ctp.compare({"superarcs": superarcs}, doc, ("reference", "VTK-m"))))
    check_branches(name, doc, rank)
    branches, root = reference_height_branches(superarcs, rank, array)
    ok &= check(doc["branches"] == branches and doc["root"] == root,
                "%s: height branches differ from the reference: %s"
                % (name, ctp.compare({"branches": branches, "root": root}, doc, ("reference", "VTK-m"))))
    print("%-28s dims %-12s %4d supernodes %4d branches  %s" %
          (name, dims, len(doc["supernodes"]), len(doc["branches"]) + 1, "ok" if ok else "DIFFERS"))
    return doc


def expect(name, doc, supernodes=None, superarcs=None, branches=None, root=None):
    want = {"supernodes": supernodes, "superarcs": superarcs, "branches": branches, "root": root}
    for key, value in want.items():
        if value is not None:
            check(doc[key] == value, "%s: %s is %s, expected %s" % (name, key, doc[key], value))


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    os.makedirs(workdir, exist_ok=True)

    # ---- 1. derived by hand ------------------------------------------------
    # Monotone ramp 0 1 2 3: one arc from the minimum 0 to the maximum 3; the
    # root is the only branch.
    for shape in ((4,), (4, 1), (4, 1, 1)):
        doc = run(exe, workdir, "ramp_%d" % len(shape),
                  np.arange(4, dtype=np.float64).reshape(shape[::-1] if len(shape) > 1 else shape))
    expect("ramp", doc, supernodes=[0, 3], superarcs=[[0, 3]], branches=[], root=[0, 3])
    ramp_y = run(exe, workdir, "ramp_y", np.arange(4, dtype=np.float64).reshape(1, 4, 1))
    expect("ramp 1x4x1", ramp_y, supernodes=[0, 3], superarcs=[[0, 3]], branches=[], root=[0, 3])
    ramp_z = run(exe, workdir, "ramp_z", np.arange(4, dtype=np.float64).reshape(4, 1, 1))
    expect("ramp 1x1x4", ramp_z, supernodes=[0, 3], superarcs=[[0, 3]], branches=[], root=[0, 3])
    # Two vertices, descending: the arc still goes from the lower (vertex 1) up.
    doc = run(exe, workdir, "pair", np.array([5, 2], dtype=np.uint8))
    expect("pair", doc, supernodes=[0, 1], superarcs=[[1, 0]], branches=[], root=[1, 0])
    # Constant field: simulation of simplicity orders by vertex id, so it is
    # the ramp 0 < 1 < 2 < 3 < 4 < 5 (2-D 3x2 here).
    doc = run(exe, workdir, "constant", np.full((2, 3), 7, dtype=np.uint8))
    expect("constant", doc, supernodes=[0, 5], superarcs=[[0, 5]], branches=[], root=[0, 5])

    # 1-D [0, 3, 1, 4, 2]: maxima at 1 and 3, minima at 0, 2, 4. In 1-D the
    # contour tree is the sequence itself (interior extrema are also saddles:
    # the maximum at 1 merges the sublevel sets of 0 and 2), so every vertex
    # is a supernode and the superarcs are the 4 grid edges, lower end first.
    # A branch is a monotone path, so each edge is its own branch.
    path = [[0, 1], [2, 1], [2, 3], [4, 3]]
    for label, shape in (("5x1x1", (1, 1, 5)), ("1x5x1", (1, 5, 1)), ("1x1x5", (5, 1, 1))):
        doc = run(exe, workdir, "zigzag_" + label, np.array([0, 3, 1, 4, 2], dtype=np.float32).reshape(shape))
        expect("zigzag " + label, doc, supernodes=[0, 1, 2, 3, 4], superarcs=path)
        pieces = sorted(sorted(b) for b in doc["branches"] + [doc["root"]])
        check(pieces == sorted(sorted(a) for a in path),
              "zigzag %s: branches %s + root %s are not the 4 edges" % (label, doc["branches"], doc["root"]))

    # 2-D 3x3, one join and one split saddle:
    #          values       ids        Freudenthal neighbours: +-x, +-y, +-(1,1)
    #   y=0:   0 2 5       0 1 2
    #   y=1:   6 3 7       3 4 5
    #   y=2:   1 8 4       6 7 8
    # Minima: 0 (neighbours 1, 3, 4 have 2, 6, 3) and 6 (neighbours 3, 7 have
    # 6, 8). Maxima: 7 (8; neighbours 3, 4, 6, 8 have 6, 3, 1, 4) and 5 (7;
    # neighbours 1, 2, 4, 8 have 2, 5, 3, 4).
    # Sweeping up, 1, 4, 8, 2 join the component of 0; 3 (value 6) touches 0,
    # 4 and 6: the join saddle of the minima 0 and 6.
    # Sweeping down, 3 joins 7 and 2 joins 5; 8 (value 4) touches 5 and 7:
    # the split saddle of the maxima 5 and 7.
    # Tree: 0 -> 8 (4), 8 -> 5, 8 -> 3 (6), 6 -> 3, 3 -> 7.
    # Height branches: the root is the monotone path 0 - 8 - 3 - 7 from the
    # global minimum to the global maximum; 6 hangs off 3 and 5 off 8.
    grid = np.array([[0, 2, 5], [6, 3, 7], [1, 8, 4]], dtype=np.float32)
    doc = run(exe, workdir, "grid3x3", grid)
    expect("grid3x3", doc, supernodes=[0, 3, 5, 6, 7, 8],
           superarcs=[[0, 8], [3, 7], [6, 3], [8, 3], [8, 5]],
           branches=[[3, 6], [8, 5]], root=[0, 7])

    # 3-D 3x3x3: f = 10 + vertex id, except three low vertices on the z axis
    # through the centre: (1,1,0) id 4 -> 0, (1,1,2) id 22 -> 1, and the
    # centre (1,1,1) id 13 -> 2, adjacent to both along z. Minima: 4 and 22
    # (every other vertex but 0 has a lower-id neighbour at -x, -y or -z, and
    # 0 is adjacent to 4 and 13). The centre merges their sublevel sets: the
    # join saddle. Only maximum: 26. Shifting the three vertices down keeps
    # every other link connected (checked against the reference below too),
    # so the tree is 4 -> 13, 22 -> 13, 13 -> 26; branches: 22 (the younger
    # minimum) hangs off 13, root from 4 to 26.
    cube = (10.0 + np.arange(27, dtype=np.float64)).reshape(3, 3, 3)
    cube.flat[4], cube.flat[22], cube.flat[13] = 0.0, 1.0, 2.0
    doc = run(exe, workdir, "cube3", cube)
    expect("cube3", doc, supernodes=[4, 13, 22, 26], superarcs=[[4, 13], [13, 26], [22, 13]],
           branches=[[13, 22]], root=[4, 26])
    check_against_reference(exe, workdir, "cube3_ref", cube)
    check_against_reference(exe, workdir, "grid3x3_ref", grid)

    # ---- 2. against the brute-force reference ------------------------------
    cases = [
        ("noise_1d", ctp.noise((17, 1, 1), 1)),
        ("noise_1xNx1", ctp.noise((1, 13, 1), 2)),
        ("noise_1x1xN", ctp.noise((1, 1, 11), 3)),
        ("noise_2d", ctp.noise((7, 6, 1), 4)),
        ("noise_2d_b", ctp.noise((9, 8, 1), 5)),
        ("noise_3d", ctp.noise((5, 4, 3), 6)),
        ("noise_3d_b", ctp.noise((6, 6, 6), 7)),
        ("noise_slab_xz", ctp.noise((6, 1, 5), 8)),
        ("noise_2x2x2", ctp.noise((2, 2, 2), 9)),
        ("plateaus_2d", ctp.plateaus((10, 9, 1), 10)),
        ("plateaus_3d", ctp.plateaus((7, 6, 5), 11)),
        ("checkerboard_2d", ctp.checkerboard((6, 5, 1))),
        ("checkerboard_3d", ctp.checkerboard((4, 4, 4))),
        ("noise_float64", ctp.noise((5, 5, 4), 12).astype(np.float64)),
        ("noise_uint8_ties", (ctp.noise((8, 7, 3), 13) * 6).astype(np.uint8)),
    ]
    for name, array in cases:
        check_against_reference(exe, workdir, name, array)

    # --repeat: same tree, timings present.
    raw = os.path.join(workdir, "repeat.raw")
    dims, dtype = ctp.write_raw(raw, ctp.noise((6, 5, 4), 14))
    once = ctp.run_peer(exe, raw, dims, dtype, output=raw + ".1.json")
    thrice = ctp.run_peer(exe, raw, dims, dtype, output=raw + ".3.json", repeat=3)
    check(ctp.compare(once, thrice) == [], "--repeat 3 changes the tree: %s" % ctp.compare(once, thrice))
    check(thrice["seconds"]["contour_tree"] > 0 and thrice["seconds"]["branch_decomposition"] > 0
          and thrice["peak_rss_bytes"] > 0, "timings / peak RSS missing")

    # ---- 3. bad input ------------------------------------------------------
    bad = os.path.join(workdir, "bad.raw")
    ctp.write_raw(bad, np.zeros(10, dtype=np.float32))
    for args, what in (((10, 1, 1), "float64"), ((11, 1, 1), "float32"), ((1, 1, 1), "uint8"),
                       ((10, 1, 1), "int16")):
        proc = subprocess.run([exe, "--dims"] + [str(d) for d in args] + ["--type", what, bad,
                                                                             bad + ".json"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        check(proc.returncode != 0 and proc.stderr.strip(),
              "bad input %s %s: exit %d, no message" % (args, what, proc.returncode))
    nan = os.path.join(workdir, "nan.raw")
    ctp.write_raw(nan, np.array([0, math.nan, 1], dtype=np.float32))
    proc = subprocess.run([exe, "--dims", "3", "1", "1", "--type", "float32", nan, nan + ".json"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    check(proc.returncode != 0 and "NaN" in proc.stderr, "NaN input not refused: %s" % proc.stderr)

    # compare() itself.
    a = {"supernodes": [0, 1, 2], "superarcs": [[0, 1], [2, 1]], "branches": [[1, 2]], "root": [0, 1]}
    b = {"supernodes": [0, 1, 3], "superarcs": [[0, 1], [3, 1]], "branches": [[1, 3]], "root": [0, 1]}
    check(ctp.compare(a, dict(a)) == [], "compare of equal trees is not empty")
    check(len(ctp.compare(a, b)) >= 6, "compare misses differences: %s" % ctp.compare(a, b))

    if FAILURES:
        print("%d check(s) failed" % len(FAILURES))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
