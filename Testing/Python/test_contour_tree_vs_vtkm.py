"""Our contour tree against VTK-m's (ContourTreeAugmented, Freudenthal, serial) on the same fields.

Both must give the same critical points, superarcs and persistence pairs of the
height branch decomposition (the rule VTK-m's ComputeHeightBranchDecomposition
uses), on smooth, noisy, flat, 1-D/2-D and tie-heavy fields.
Run: /usr/bin/python3 test_contour_tree_vs_vtkm.py OURS_EXE VTKM_EXE WORKDIR
"""
import os
import sys

import numpy as np

import contour_tree_peer as peer

FIELDS = [
    ("jet 40^3", lambda: peer.jet(40, seed=2)),
    ("noise 24x20x16", lambda: peer.noise((24, 20, 16), 1)),
    ("noise 2-D 60x50", lambda: peer.noise((60, 50, 1), 2)),
    ("noise 1-D 200", lambda: peer.noise((200, 1, 1), 3)),
    ("noise x-z slab 30x1x20", lambda: peer.noise((30, 1, 20), 4)),
    ("noise float64 16^3", lambda: peer.noise((16, 16, 16), 5).astype(np.float64)),
    ("uint8 plateaus 30x28x26", lambda: peer.plateaus((30, 28, 26), 6)),
    ("uint8 checkerboard 11^3", lambda: peer.checkerboard((11, 11, 11))),
]


def main():
    ours, vtkm, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    failures = []
    for name, make in FIELDS:
        field = make()
        raw = os.path.join(work, name.replace(" ", "_").replace("^", "") + ".raw")
        peer.write_raw(raw, field)
        dims, dtype = peer.dims_of(field), peer.type_name(field)
        a = peer.run_peer(ours, raw, dims, dtype, output=raw + ".ours.json")
        b = peer.run_peer(vtkm, raw, dims, dtype, output=raw + ".vtkm.json")
        diffs = peer.compare(a, b, names=("RaySuite", "VTK-m"))
        print("%-26s %7d vertices: %6d critical points, %6d branches: %s"
              % (name, a["vertices"], len(a["supernodes"]), len(a["branches"]) + 1, "same" if not diffs else "DIFFERENT"))
        if diffs:
            failures.append(name + ":\n  " + "\n  ".join(diffs))
    if failures:
        print("\n".join(failures))
        sys.exit(1)
    print("PASSED")


if __name__ == "__main__":
    main()
