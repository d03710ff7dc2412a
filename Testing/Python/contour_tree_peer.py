"""Fields, runner and comparison for contour trees checked against a peer.

A contour tree program here (RaySuite's own tool, or the VTK-m peer
``raysuite_vtkm_contour_tree`` built from Testing/Peers) takes

    EXE --dims X Y Z --type float32|float64|uint8 INPUT.raw OUTPUT.json [--repeat N]

and writes a JSON object with ``dims``, ``vertices``, ``seconds``,
``peak_rss_bytes``, ``supernodes`` (grid vertex ids, x + X*(y + Y*z)),
``superarcs`` ([low, high] vertex ids, lower end by value then vertex id),
``branches`` ([saddle, leaf extremum] per non-root branch) and ``root``
([min, max] of the branch without a saddle).

Arrays follow numpy's C order with shape (Z, Y, X): x varies fastest, as in
the raw files.  Needs numpy only (runs under /usr/bin/python3, no ParaView).
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(os.path.dirname(HERE))
GENERATE_VOLUME = os.path.join(SOURCE_DIR, "Data", "generate_volume.py")

# numpy dtype -> --type name of the contour tree programs.
TYPE_NAMES = {np.dtype(np.float32): "float32",
              np.dtype(np.float64): "float64",
              np.dtype(np.uint8): "uint8"}


def _as_zyx(array):
    array = np.asarray(array)
    if array.ndim == 1:
        array = array.reshape(1, 1, -1)
    elif array.ndim == 2:
        array = array.reshape(1, *array.shape)
    elif array.ndim != 3:
        raise ValueError("expected a 1-D (X), 2-D (Y, X) or 3-D (Z, Y, X) array, got shape %s"
                         % (array.shape,))
    return array


def dims_of(array):
    """(X, Y, Z) of a (Z, Y, X), (Y, X) or (X,) array."""
    z, y, x = _as_zyx(array).shape
    return (x, y, z)


def type_name(array):
    """The --type name for the array's dtype (float32, float64 or uint8)."""
    dtype = np.dtype(np.asarray(array).dtype).newbyteorder("=")
    try:
        return TYPE_NAMES[dtype]
    except KeyError:
        raise ValueError("dtype %s is not one of float32, float64, uint8" % dtype) from None


def write_raw(path, array):
    """Writes the array as raw little-endian values, x fastest, then y, then z.

    ``array`` has shape (Z, Y, X) (or (Y, X), or (X,)) and dtype float32,
    float64 or uint8.  Returns ((X, Y, Z), type name) for the command line.
    """
    array = _as_zyx(array)
    name = type_name(array)
    little = np.ascontiguousarray(array, dtype=array.dtype.newbyteorder("<"))
    with open(path, "wb") as f:
        f.write(little.tobytes(order="C"))
    return dims_of(array), name


# ---- fields -----------------------------------------------------------------

def jet(n, seed=1):
    """The synthetic turbulent jet of Data/generate_volume.py, n^3, float32, shape (n, n, n).

    Smooth with exact zeros outside the jet (large flat region: ties)."""
    with tempfile.TemporaryDirectory(prefix="raysuite_jet_") as tmp:
        raw = os.path.join(tmp, "jet.raw")
        subprocess.run([sys.executable, GENERATE_VOLUME, "--size", str(n), "--seed", str(seed),
                        "--output", raw, "--type", "float32"],
                       check=True, stdout=subprocess.DEVNULL)
        values = np.fromfile(raw, dtype="<f4")
    if values.size != n ** 3:
        raise RuntimeError("generate_volume.py wrote %d values, expected %d" % (values.size, n ** 3))
    return values.astype(np.float32).reshape(n, n, n)


def noise(dims, seed):
    """I.i.d. uniform [0, 1) float32 noise; dims = (X, Y, Z), shape (Z, Y, X).

    About a third of all vertices are critical in 3-D: the hard case for time."""
    x, y, z = dims
    rng = np.random.default_rng(seed)
    return rng.random((z, y, x), dtype=np.float32)


def plateaus(dims, seed, levels=4, block=3):
    """uint8 field with a few distinct values constant on blocks: massive ties.

    Blocks of block^3 vertices take one of ``levels`` values at random, so
    flat regions span many vertices and everything hangs on the tie-break
    (simulation of simplicity: value, then vertex id)."""
    x, y, z = dims
    rng = np.random.default_rng(seed)
    coarse = rng.integers(0, levels, size=(-(-z // block), -(-y // block), -(-x // block)),
                          dtype=np.uint8)
    field = coarse.repeat(block, axis=0).repeat(block, axis=1).repeat(block, axis=2)
    return np.ascontiguousarray(field[:z, :y, :x] * np.uint8(255 // max(levels - 1, 1)))


def checkerboard(dims):
    """uint8 0/1 checkerboard ((x + y + z) % 2): ties everywhere, many saddles."""
    x, y, z = dims
    zz, yy, xx = np.meshgrid(np.arange(z), np.arange(y), np.arange(x), indexing="ij")
    return ((xx + yy + zz) % 2).astype(np.uint8)


# ---- running ----------------------------------------------------------------

def run_peer(exe, raw, dims, dtype, output=None, repeat=1, timeout=None):
    """Runs a contour tree program on a raw file and returns its parsed JSON.

    ``dims`` is (X, Y, Z); ``dtype`` a type name or numpy dtype; ``output``
    defaults to RAW's name with .json (replacing .raw).  Raises
    subprocess.CalledProcessError (with the program's stderr) on failure."""
    if not isinstance(dtype, str):
        dtype = TYPE_NAMES[np.dtype(dtype).newbyteorder("=")]
    if output is None:
        output = (raw[:-4] if raw.endswith(".raw") else raw) + "." + os.path.basename(exe) + ".json"
    cmd = [str(exe), "--dims"] + [str(int(d)) for d in dims] + ["--type", dtype, str(raw), str(output)]
    if repeat != 1:
        cmd += ["--repeat", str(repeat)]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=timeout)
    if proc.returncode != 0:
        raise subprocess.CalledProcessError(proc.returncode, cmd, proc.stdout, proc.stderr)
    with open(output) as f:
        return json.load(f)


# ---- comparing --------------------------------------------------------------

def _pairs(doc, key):
    return {tuple(int(v) for v in p) for p in doc.get(key, [])}


def _show(items, limit):
    items = sorted(items)
    text = ", ".join(str(list(i)) if isinstance(i, tuple) else str(i) for i in items[:limit])
    return text + (", ... (%d in all)" % len(items) if len(items) > limit else "")


def compare(ours, peer, names=("ours", "peer"), limit=10):
    """Differences between two contour tree JSON dicts, as readable lines.

    Compares dims, supernodes, superarcs, branches and root; an empty list
    means the trees and branch decompositions are the same."""
    a, b = names
    diffs = []
    if "dims" in ours and "dims" in peer and list(ours["dims"]) != list(peer["dims"]):
        diffs.append("dims: %s %s, %s %s" % (a, list(ours["dims"]), b, list(peer["dims"])))

    sa = {int(v) for v in ours.get("supernodes", [])}
    sb = {int(v) for v in peer.get("supernodes", [])}
    if sa != sb:
        diffs.append("supernodes: %d %s, %d %s" % (len(sa), a, len(sb), b))
        if sa - sb:
            diffs.append("  only in %s: %s" % (a, _show(sa - sb, limit)))
        if sb - sa:
            diffs.append("  only in %s: %s" % (b, _show(sb - sa, limit)))

    for key in ("superarcs", "branches"):
        pa, pb = _pairs(ours, key), _pairs(peer, key)
        if pa != pb:
            diffs.append("%s: %d %s, %d %s, %d shared" % (key, len(pa), a, len(pb), b, len(pa & pb)))
            if pa - pb:
                diffs.append("  only in %s: %s" % (a, _show(pa - pb, limit)))
            if pb - pa:
                diffs.append("  only in %s: %s" % (b, _show(pb - pa, limit)))
        for name, doc in ((a, ours), (b, peer)):
            count = len(doc.get(key, []))
            if count != len(_pairs(doc, key)):
                diffs.append("%s: %s lists %d entries, %d distinct" % (key, name, count, len(_pairs(doc, key))))

    ra, rb = [int(v) for v in ours.get("root", [])], [int(v) for v in peer.get("root", [])]
    if ra != rb:
        diffs.append("root: %s %s, %s %s" % (a, ra, b, rb))
    return diffs
