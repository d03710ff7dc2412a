#!/usr/bin/env python3
"""Self-check of the synthetic data generators (a few seconds).

    python3 Data/test_generators.py [--workdir DIR]

Generates small particle, shape and volume files and checks exact counts, byte-level
determinism (same seed, different chunk sizes), seed sensitivity, the .vtp and
.vti inline base64 layout (decoded independently of the writers), value
sanity, the presence of empty voxels and of small-scale noise, the uint8
mapping, and that bricks reassemble to the .raw volume.  Exits non-zero with a
message naming the first failed check.
"""

import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import generate_particles  # noqa: E402
import generate_shapes  # noqa: E402
import generate_volume  # noqa: E402
from vtk_xml_stream import decode_inline  # noqa: E402


class CheckFailed(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise CheckFailed(msg)


def run(module, *args):
    """Run a generator's CLI in-process (numpy is imported once), quietly."""
    with contextlib.redirect_stdout(io.StringIO()):
        rc = module.main([str(a) for a in args])
    check(rc == 0, f"{module.__name__} {' '.join(map(str, args))} returned {rc}")


def load_json(path):
    with open(path) as f:
        return json.load(f)


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


# ------------------------------------------------------------ VTK XML --

VTK_DTYPES = {"Float32": "<f4", "Float64": "<f8", "UInt8": "u1", "Int64": "<i8"}


def read_inline_xml(path):
    """Parse a VTK XML file with inline base64 arrays: (root element, {name: array}).

    Every array must be one base64 stream of a UInt64 byte count followed by
    exactly that many bytes (what ParaView's reader expects for "binary").
    """
    root = ET.parse(path).getroot()
    check(root.get("header_type") == "UInt64", f"{path}: header_type is not UInt64")
    check(root.get("byte_order") == "LittleEndian", f"{path}: not LittleEndian")
    arrays = {}
    for e in root.iter("DataArray"):
        check(e.get("format") == "binary", f"{path}: {e.get('Name')} is not inline binary")
        nbytes, raw = decode_inline(e.text)
        check(nbytes == len(raw), f"{path}: {e.get('Name')} declares {nbytes} bytes, holds {len(raw)}")
        dtype = np.dtype(VTK_DTYPES[e.get("type")])
        ncomp = int(e.get("NumberOfComponents", "1"))
        check(nbytes % (dtype.itemsize * ncomp) == 0, f"{path}: {e.get('Name')} ragged block")
        a = np.frombuffer(raw, dtype)
        arrays[e.get("Name")] = a.reshape(-1, ncomp) if ncomp > 1 else a
    return root, arrays


# ------------------------------------------------------------ particles --

def check_vtp(path, n, scene):
    root, a = read_inline_xml(path)
    check(root.get("type") == "PolyData", f"{path}: not PolyData")
    piece = root.find("PolyData/Piece")
    check(int(piece.get("NumberOfPoints")) == n, f"{path}: NumberOfPoints != {n}")
    check(int(piece.get("NumberOfVerts")) == n, f"{path}: NumberOfVerts != {n}")
    expect = {"Points": 3, "velocity": 3, "h": 1, "BoundaryKind": 1, "id": 1,
              "connectivity": 1, "offsets": 1}
    for name, ncomp in expect.items():
        check(name in a, f"{path}: array {name} missing")
        check(len(a[name]) == n, f"{path}: {name} has {len(a[name])} tuples, expected {n}")
        check(a[name].ndim == (2 if ncomp > 1 else 1), f"{path}: {name} components")
    p, v, h, k = a["Points"], a["velocity"], a["h"], a["BoundaryKind"]
    check(np.isfinite(p).all() and np.isfinite(v).all(), f"{path}: non-finite values")
    check(np.isfinite(h).all() and (h > 0).all(), f"{path}: h must be finite and > 0")
    lx, ly = generate_particles.LX, generate_particles.LY
    check((p.min(axis=0) >= 0).all() and p[:, 0].max() <= lx and p[:, 1].max() <= ly,
          f"{path}: points outside the tank")
    check(k.max() <= 3, f"{path}: BoundaryKind out of range")
    ids = np.arange(n)
    check((a["id"] == ids).all(), f"{path}: id is not 0..N-1")
    check((a["connectivity"] == ids).all(), f"{path}: Verts connectivity is not 0..N-1")
    check((a["offsets"] == ids + 1).all(), f"{path}: Verts offsets are not 1..N")
    kinds = np.bincount(k, minlength=4)
    if scene == "mixed" and n >= 10000:
        check((kinds > 0).all(), f"{path}: mixed scene lacks a BoundaryKind: {kinds}")
        check(len(np.unique(h)) >= 2, f"{path}: h does not vary between regions")
        drops = k == 2
        check(abs(drops.mean() - 0.02) < 0.002, f"{path}: droplet share {drops.mean():.3f}")
        speed = np.linalg.norm(v, axis=1)
        check(np.median(speed[drops]) > np.median(speed[~drops]),
              f"{path}: droplets are not faster than the fluid")
    if scene == "droplets":
        check(kinds[2] == n, f"{path}: droplets scene has non-isolated particles")
    return kinds


def test_particles(wd):
    gp = generate_particles
    f = lambda name: os.path.join(wd, name)  # noqa: E731
    run(gp, "--count", 10000, "--seed", 7, "--output", f("a.vtp"))
    run(gp, "--count", 10000, "--seed", 7, "--output", f("b.vtp"), "--chunk", 999)
    run(gp, "--count", 10000, "--seed", 8, "--output", f("c.vtp"))
    check_vtp(f("a.vtp"), 10000, "mixed")
    check(same_bytes(f("a.vtp"), f("b.vtp")), "particles: chunk size changed the output")
    check(not same_bytes(f("a.vtp"), f("c.vtp")), "particles: seed does not change the output")
    _, a = read_inline_xml(f("a.vtp"))
    _, c = read_inline_xml(f("c.vtp"))
    check(not np.array_equal(a["Points"], c["Points"]), "particles: seeds give equal points")
    for scene in sorted(gp.SCENES):
        run(gp, "--count", 1000, "--seed", 3, "--scene", scene, "--output", f(f"{scene}.vtp"),
            "--chunk", 128)
        check_vtp(f(f"{scene}.vtp"), 1000, scene)
    run(gp, "--count", 1000, "--seed", 3, "--scene", "mixed", "--output", f("mixed2.vtp"))
    check(same_bytes(f("mixed.vtp"), f("mixed2.vtp")), "particles: not deterministic at 1e3")
    for n in (1, 17, 1001):
        run(gp, "--count", n, "--seed", 1, "--output", f("odd.vtp"), "--chunk", 10)
        check_vtp(f("odd.vtp"), n, "mixed")


# --------------------------------------------------------------- shapes --

def nearest_distances(p):
    """Each point's distance to its nearest other point, brute force."""
    out = np.empty(len(p))
    for start in range(0, len(p), 512):
        d = np.linalg.norm(p[start:start + 512, None, :] - p[None, :, :], axis=2)
        d[np.arange(len(d)), np.arange(start, start + len(d))] = np.inf
        out[start:start + 512] = d.min(axis=1)
    return out


def evenly_spaced(nn):
    """No two particles much closer than the typical spacing, none of the
    fluid much farther (measured: min 0.82, 99th percentile 1.12-1.17 of the
    median; two copies of a frame 0.3 spacings apart fail it)."""
    median = np.median(nn)
    return nn.min() > 0.7 * median and np.percentile(nn, 99) < 1.3 * median


def test_shapes(wd):
    gs = generate_shapes
    f = lambda name: os.path.join(wd, name)  # noqa: E731
    for shape in sorted(gs.SHAPES):
        run(gs, "--shape", shape, "--count", 3000, "--seed", 5, "--output", f(f"{shape}.vtp"))
        run(gs, "--shape", shape, "--count", 3000, "--seed", 5, "--output", f(f"{shape}2.vtp"))
        run(gs, "--shape", shape, "--count", 3000, "--seed", 6, "--output", f(f"{shape}6.vtp"))
        check(same_bytes(f(f"{shape}.vtp"), f(f"{shape}2.vtp")), f"shapes: {shape} not deterministic")
        check(not same_bytes(f(f"{shape}.vtp"), f(f"{shape}6.vtp")), f"shapes: {shape} ignores the seed")
        root, a = read_inline_xml(f(f"{shape}.vtp"))
        piece = root.find("PolyData/Piece")
        check(int(piece.get("NumberOfPoints")) == 3000 and int(piece.get("NumberOfVerts")) == 3000,
              f"shapes: {shape} piece counts")
        p = a["Points"].astype(np.float64)
        check(p.shape == (3000, 3) and np.isfinite(p).all(), f"shapes: {shape} points")
        check((a["connectivity"] == np.arange(3000)).all() and (a["offsets"] == np.arange(1, 3001)).all(),
              f"shapes: {shape} Verts")
        nn = nearest_distances(p)
        fluid = nn < 2.5 * np.median(nn)  # the splash's spray is isolated on purpose
        check(evenly_spaced(nn[fluid]), f"shapes: {shape} unevenly spaced (nearest distances "
              f"{nn.min():.4f} .. {np.percentile(nn, 99):.4f}, median {np.median(nn):.4f})")
        isolated = 1.0 - fluid.mean()
        if shape == "splash":
            check(0.004 < isolated < 0.02, f"shapes: splash spray share {isolated:.4f}")
        else:
            check(isolated == 0.0, f"shapes: {shape} has isolated particles")
    twice = np.concatenate([p, p[:500] + 0.3 * np.median(nn) * np.array([1.0, 0.0, 0.0])])
    check(not evenly_spaced(nearest_distances(twice)), "shapes: the spacing check passes overlapping particles")
    for n in (1, 17):
        run(gs, "--shape", "knot", "--count", n, "--seed", 1, "--output", f("odd.vtp"))
        check(int(read_inline_xml(f("odd.vtp"))[0].find("PolyData/Piece").get("NumberOfPoints")) == n,
              f"shapes: --count {n}")


# --------------------------------------------------------------- volume --

def load_raw(path, dims, dtype):
    nx, ny, nz = dims
    v = np.fromfile(path, dtype)
    check(v.size == nx * ny * nz, f"{path}: {v.size} values, expected {nx * ny * nz}")
    return v.reshape(nz, ny, nx)


def check_field(v, name):
    check(np.isfinite(v).all(), f"{name}: non-finite values")
    check(v.min() == 0 and v.max() <= generate_volume.VMAX, f"{name}: outside [0, VMAX]")
    zero = np.mean(v == 0)
    check(0.3 < zero < 0.97, f"{name}: zero-voxel fraction {zero:.3f} is implausible")
    check(v[0, 0, 0] == 0 and v[-1, -1, -1] == 0, f"{name}: domain corners are not empty")
    # Small-scale structure, inside the jet: neighbouring voxels must differ
    # noticeably, and the second difference along x must flip sign often.
    # Noise makes it flip at nearly every other voxel (rate ~0.45); a smooth
    # blob only at a few inflections (rate ~0.1).
    both = (v[:, :, 1:] > 0) & (v[:, :, :-1] > 0)
    dx = np.abs(np.diff(v, axis=2))[both]
    check(np.mean(dx > 1e-3) > 0.5, f"{name}: neighbouring voxels are nearly identical")
    d2 = np.sign(np.diff(v.astype(np.float64), 2, axis=2))
    run3 = (v[:, :, 2:] > 0) & both[:, :, :-1]
    pair = run3[:, :, 1:] & run3[:, :, :-1]
    rate = np.mean((d2[:, :, 1:] != d2[:, :, :-1])[pair])
    check(rate > 0.3, f"{name}: no small-scale noise (curvature sign-change rate {rate:.2f})")


def test_volume(wd):
    gv = generate_volume
    f = lambda name: os.path.join(wd, name)  # noqa: E731
    run(gv, "--size", 32, "--seed", 5, "--output", f("v32a.raw"))
    run(gv, "--size", 32, "--seed", 5, "--output", f("v32b.raw"))
    run(gv, "--size", 32, "--seed", 6, "--output", f("v32c.raw"))
    check(same_bytes(f("v32a.raw"), f("v32b.raw")), "volume: same seed, different bytes")
    check(not same_bytes(f("v32a.raw"), f("v32c.raw")), "volume: seed does not change the data")
    check_field(load_raw(f("v32a.raw"), (32,) * 3, "<f4"), "32^3 float32")

    dims = (64, 64, 64)
    run(gv, "--size", 64, "--seed", 9, "--output", f("v64.raw"))
    run(gv, "--size", 64, "--seed", 9, "--output", f("v64.vti"))
    run(gv, "--size", 64, "--seed", 9, "--output", f("v64u.raw"), "--type", "uint8")
    run(gv, "--size", 64, "--seed", 9, "--output", f("bricks"), "--brick", 24)
    ref = load_raw(f("v64.raw"), dims, "<f4")
    check_field(ref, "64^3 float32")

    meta = load_json(f("v64.json"))
    check(meta["dims"] == list(dims) and meta["type"] == "float32", "v64.json: dims/type wrong")
    check(np.isclose(meta["data_range"][1], ref.max(), rtol=1e-6), "v64.json: wrong max")
    check(np.isclose(meta["zero_fraction"], np.mean(ref == 0)), "v64.json: wrong zero fraction")

    root, arrays = read_inline_xml(f("v64.vti"))
    img = root.find("ImageData")
    check(root.get("type") == "ImageData" and img.get("WholeExtent") == "0 63 0 63 0 63",
          "v64.vti: wrong type or extent")
    check(list(arrays) == ["scalar"], "v64.vti: expected one array named scalar")
    check(np.array_equal(arrays["scalar"], ref.ravel()), "v64.vti: data differ from .raw")

    u8 = load_raw(f("v64u.raw"), dims, "u1")
    expect = np.rint(ref.astype(np.float64) / gv.VMAX * 255)
    check(np.abs(u8 - expect).max() <= 1, "uint8: not the [0, VMAX] -> 0..255 mapping")
    check(((u8 == 0) == (ref == 0)).mean() > 0.99, "uint8: zero regions differ from float32")

    index = load_json(f("bricks/index.json"))
    check(len(index["bricks"]) == 27, f"bricks: {len(index['bricks'])} bricks, expected 27")
    whole = np.full(ref.shape, np.nan, np.float32)
    for b in index["bricks"]:
        (x0, y0, z0), (bx, by, bz) = b["offset"], b["dims"]
        part = load_raw(f("bricks/" + b["file"]), (bx, by, bz), "<f4")
        whole[z0:z0 + bz, y0:y0 + by, x0:x0 + bx] = part
    check(np.array_equal(whole, ref), "bricks do not reassemble to the .raw volume")


def test_head(wd):
    """The head phantom (--scene head): deterministic, about 60% air, a
    closed skull shell between the brain and the air, noise in air and
    tissue, the same values in .raw and .vti, uint8 the [0, 1] mapping."""
    gv = generate_volume
    f = lambda name: os.path.join(wd, name)  # noqa: E731
    dims = (100, 124, 106)   # a third of the default: the skull still 1.5 voxels thick
    base = ["--scene", "head", "--dims", *dims, "--type", "uint8"]
    run(gv, *base, "--seed", 4, "--output", f("head_a.raw"))
    run(gv, *base, "--seed", 4, "--output", f("head_b.raw"))
    run(gv, *base, "--seed", 5, "--output", f("head_c.raw"))
    run(gv, *base, "--seed", 4, "--output", f("head_a.vti"))
    run(gv, "--scene", "head", "--dims", *dims, "--seed", 4, "--output", f("head_f.raw"))
    check(same_bytes(f("head_a.raw"), f("head_b.raw")), "head: same seed, different bytes")
    check(not same_bytes(f("head_a.raw"), f("head_c.raw")), "head: seed does not change the data")
    v = load_raw(f("head_a.raw"), dims, "u1")
    _, arrays = read_inline_xml(f("head_a.vti"))
    check(np.array_equal(arrays["scalar"], v.ravel()), "head.vti: data differ from .raw")
    ref = load_raw(f("head_f.raw"), dims, "<f4")
    check(ref.min() >= 0 and ref.max() <= gv.VMAX, "head: float values outside [0, VMAX]")
    check(np.abs(v - np.rint(ref.astype(np.float64) * 255)).max() <= 1, "head uint8: not the [0, 1] mapping")
    meta = load_json(f("head_a.json"))
    check(meta["scene"] == "head" and meta["dims"] == list(dims), "head json: scene/dims wrong")
    air = np.mean(v < 0.5 * gv.HEAD_LEVELS["csf"] * 255)
    check(0.55 < air < 0.68, f"head: air fraction {air:.3f}, expected about 0.6")
    check(np.isclose(meta["air_fraction"], np.mean(ref < 0.5 * gv.HEAD_LEVELS["csf"]), atol=1e-9),
          "head json: wrong air fraction")
    # Transparent under a transfer function zero over the lower third: air,
    # fluid and eyes; what is left is tissue and bone, under half the volume.
    check(0.3 < np.mean(v >= 85) < 0.45, f"head: {np.mean(v >= 85):.3f} of the voxels above a third")
    # The corners are air, the centre tissue; along each of the six axis
    # rays from the centre outwards bone is crossed before the air.
    check(v[0, 0, 0] < 20 and v[-1, -1, -1] < 20, "head: corners are not air")
    cz, cy, cx = (d // 2 for d in dims[::-1])
    check(v[cz, cy, cx] > 100, "head: the centre is not tissue")
    rays = [v[cz, cy, cx:], v[cz, cy, cx::-1], v[cz, cy:, cx], v[cz, cy::-1, cx], v[cz:, cy, cx]]
    for i, ray in enumerate(rays):
        first_air = int(np.argmax(ray < 20))
        check(first_air > 0 and ray[:first_air].max() > 0.78 * 255, f"head: no skull on ray {i} before the air")
    # Noise: air is not all zero, and a flat tissue region varies.
    outside = v[v < 20]
    check(0.2 < np.mean(outside == 0) < 0.8, "head: air has no noise (or no zeros)")
    core = v[cz - 2:cz + 3, cy - 2:cy + 3, cx - 2:cx + 3].astype(np.float64)
    check(1.0 < core.std() < 12.0, f"head: noise in tissue {core.std():.2f} of 255 is implausible")


def test_cli(wd):
    """The scripts also run as programs, with the interpreter running this test,
    and give the same bytes as the in-process runs."""
    jobs = [("generate_particles.py", ["--count", "1000", "--seed", "3"], "mixed.vtp", "cli.vtp"),
            ("generate_volume.py", ["--size", "64", "--seed", "9"], "v64.vti", "cli.vti"),
            ("generate_shapes.py", ["--shape", "splash", "--count", "3000", "--seed", "5"], "splash.vtp", "cli_s.vtp")]
    for script, args, same_as, out in jobs:
        out = os.path.join(wd, out)
        r = subprocess.run([sys.executable, os.path.join(HERE, script), *args, "--output", out],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"{script} failed as a program: {r.stderr.strip()}")
        check(same_bytes(out, os.path.join(wd, same_as)), f"{script}: CLI output differs")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workdir", help="scratch directory (default: a new temporary one)")
    args = ap.parse_args()
    wd = args.workdir or tempfile.mkdtemp(prefix="raysuite-data-")
    os.makedirs(wd, exist_ok=True)
    t0 = time.perf_counter()
    try:
        for test in (test_particles, test_shapes, test_volume, test_head, test_cli):
            test(wd)
    except CheckFailed as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    print(f"test_generators: all checks passed in {time.perf_counter() - t0:.1f}s ({wd})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
