#!/usr/bin/env python3
"""Small particle fluid frames of distinct shapes: sheet, tube, knot, splash.

    python3 Data/generate_shapes.py --shape sheet|tube|knot|splash --count N --seed S --output file.vtp

Frames of 5K-50K particles whose surfaces challenge a reconstruction in
different ways (issue 23's small real frames benchmark runs them beside the
real ones of Data/Particles/), y up as in those frames:

* sheet  - a thin wavy curtain curling forward at the top (0.07 thick,
           2 wide, 1.4 high: 2-3 particles across at 10^4), the plunging
           sheet of a breaking wave;
* tube   - a falling jet (radius 0.1) bent along a parabola, breaking up
           into a row of drops (spheres of radius 0.08-0.11) past its end;
* knot   - a trefoil knot tube (radius 0.22), curved in every direction,
           its strands 0.17 apart where they pass;
* splash - a crown splash: a pool (radius 1.2, 0.08 deep), a thin crown wall
           (radius 0.45-0.52, height 0.35-0.5 around the rim, 0.05 thick),
           a drop above each of its 12 points and isolated spray above those
           (about 1% of the particles, 3 spacings or more apart).

Particles sit on a cubic lattice of one spacing (the tube and the knot on
fibres parallel to their centre line, each sampled at that spacing along
its own length, so the density stays even through the bends), jittered by
+-10% of the spacing; the spacing is the largest that gives at least N
sites, and a seeded subset of N is kept. Output: VTK XML PolyData, inline
base64 (see vtk_xml_stream.py), Points (Float32) and Verts; no velocity or
smoothing length, like the real frames: readers of these files estimate h.
Every particle depends only on (shape, N, seed). Needs only numpy.
"""

import argparse
import sys
import time

import numpy as np

from generate_particles import HashRNG
from vtk_xml_stream import ArraySlot, InlineBinaryWriter

JITTER = 0.1  # of the spacing, per axis
S_JITTER = (0, 1, 2)
S_KEEP = 3


def cubic_sites(lo, hi, s):
    """Lattice sites of spacing s covering the box [lo, hi]."""
    axes = [np.arange(a + s / 2, b, s) for a, b in zip(lo, hi)]
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([c.ravel() for c in g], axis=1)


def sheet(s):
    p = cubic_sites((-1.0, 0.0, -0.4), (1.0, 1.4, 0.7), s)
    x, y, z = p.T
    mid = 0.3 * (y / 1.4) ** 2 + 0.12 * np.sin(np.pi * x) * np.cos(1.5 * y) + 0.05 * np.sin(4.0 * x + 3.0 * y)
    return p[np.abs(z - mid) < 0.035]


def balls(s, centres, radii):
    out = []
    for c, r in zip(centres, radii):
        p = cubic_sites(np.array(c) - r, np.array(c) + r, s)
        out.append(p[np.linalg.norm(p - c, axis=1) < r])
    return np.concatenate(out) if out else np.zeros((0, 3))


def frames(curve, closed):
    """Tangent and two normals along a polyline, parallel transported; on a
    closed curve the transport's twist is spread along it so the frame closes."""
    d = np.gradient(curve, axis=0) if not closed else np.roll(curve, -1, axis=0) - np.roll(curve, 1, axis=0)
    t = d / np.linalg.norm(d, axis=1)[:, None]
    n = np.zeros_like(t)
    first = np.cross(t[0], [0.0, 0.0, 1.0] if abs(t[0][2]) < 0.9 else [1.0, 0.0, 0.0])
    n[0] = first / np.linalg.norm(first)
    for i in range(1, len(t)):
        v = n[i - 1] - np.dot(n[i - 1], t[i]) * t[i]
        n[i] = v / np.linalg.norm(v)
    b = np.cross(t, n)
    if closed:
        end = n[-1] - np.dot(n[-1], t[0]) * t[0]
        twist = np.arctan2(np.dot(np.cross(n[0], end), t[0]), np.dot(n[0], end))
        angle = -twist * np.arange(len(t)) / len(t)
        n, b = n * np.cos(angle)[:, None] + b * np.sin(angle)[:, None], b * np.cos(angle)[:, None] - n * np.sin(angle)[:, None]
    return n, b


_FRAMES = {}


def curve_frames(curve, closed):
    """frames() once per curve: the spacing's bisection asks for the same one again and again."""
    key = (curve.tobytes(), closed)
    if key not in _FRAMES:
        _FRAMES[key] = frames(curve, closed)
    return _FRAMES[key]


def tube_sites(s, curve, radius, closed):
    """Fibres parallel to the centre line through a square lattice of the
    cross-section disc, each sampled every s along its own arc length."""
    n, b = curve_frames(curve, closed)
    ab = cubic_sites((-radius, -radius, 0), (radius, radius, s), s)[:, :2]
    ab = ab[np.hypot(ab[:, 0], ab[:, 1]) < radius]
    out = []
    for k, (u, v) in enumerate(ab):
        fibre = curve + u * n + v * b
        if closed:
            fibre = np.concatenate([fibre, fibre[:1]])
        length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(fibre, axis=0), axis=1))])
        count = int(length[-1] / s) if closed else int((length[-1] - s / 2) / s) + 1
        step = length[-1] / count if closed else s  # a closed fibre: a whole number of steps
        at = (0.5 + np.arange(count)) * step
        out.append(np.stack([np.interp(at, length, fibre[:, i]) for i in range(3)], axis=1))
    return np.concatenate(out) if out else np.zeros((0, 3))  # spacing wider than the tube


def tube(s):
    x = np.linspace(-1.0, 0.9, 4000)
    curve = np.stack([x, 0.8 - 0.25 * (x + 1.0) ** 2, 0.15 * np.sin(2.0 * x)], axis=1)
    jet = tube_sites(s, curve, 0.1, closed=False)
    drops_x = 0.9 + np.array([0.17, 0.36, 0.54, 0.74, 0.95])
    centres = [(dx, 0.8 - 0.25 * (dx + 1.0) ** 2, 0.15 * np.sin(2.0 * dx)) for dx in drops_x]
    return np.concatenate([jet, balls(s, centres, [0.11, 0.1, 0.105, 0.09, 0.08])])


def knot(s):
    t = np.linspace(0.0, 2.0 * np.pi, 6000, endpoint=False)
    curve = 0.5 * np.stack([np.sin(t) + 2.0 * np.sin(2.0 * t), -np.sin(3.0 * t), np.cos(t) - 2.0 * np.cos(2.0 * t)], axis=1)
    return tube_sites(s, curve, 0.22, closed=True)


def splash(s):
    p = cubic_sites((-1.2, 0.0, -1.2), (1.2, 0.56, 1.2), s)
    x, y, z = p.T
    r, theta = np.hypot(x, z), np.arctan2(z, x)
    rim = 0.425 + 0.075 * np.cos(12.0 * theta)
    wall = 0.45 + 0.15 * y
    keep = ((y < 0.08) & (r < 1.2)) | ((np.abs(r - wall) < 0.025) & (y < rim))
    crown = p[keep]
    tips = 2.0 * np.pi * np.arange(12) / 12.0
    tip_r = 0.45 + 0.15 * 0.56
    centres = [(tip_r * np.cos(a), 0.62 + 0.03 * (k % 3), tip_r * np.sin(a)) for k, a in enumerate(tips)]
    drops = balls(s, centres, [0.045 + 0.01 * (k % 2) for k in range(12)])
    spray = cubic_sites((-0.9, 0.85, -0.9), (0.9, 1.15, 0.9), 3.0 * s)  # 3 spacings apart: isolated
    sr = np.hypot(spray[:, 0], spray[:, 2])
    spray = spray[(sr > 0.3) & (sr < 0.9)]
    return np.concatenate([crown, drops, spray[::7]])


SHAPES = {"sheet": (sheet, 0.2), "tube": (tube, 0.1), "knot": (knot, 2.2), "splash": (splash, 0.45)}


def sites(shape, n):
    """Unjittered sites of the shape for the largest spacing that gives at
    least n (bisection: the count falls as the spacing grows, in steps where
    a whole layer of sites appears)."""
    make, volume = SHAPES[shape]
    fine = coarse = (volume / n) ** (1.0 / 3.0)
    while len(make(fine)) < n:
        fine *= 0.9
    while len(make(coarse)) >= n:
        coarse *= 1.1
    for _ in range(14):
        mid = 0.5 * (fine + coarse)
        if len(make(mid)) >= n:
            fine = mid
        else:
            coarse = mid
    return make(fine), fine


def particles(shape, n, seed):
    """(positions float32 (n, 3), spacing)."""
    p, s = sites(shape, n)
    rng = HashRNG(seed)
    ids = np.arange(len(p), dtype=np.uint64)
    keep = np.sort(np.argsort(rng.uniform(ids, S_KEEP), kind="stable")[:n])
    p = p[keep]
    kept = ids[keep]
    jitter = np.stack([rng.uniform(kept, S_JITTER[i]) for i in range(3)], axis=1) * 2.0 - 1.0
    return (p + JITTER * s * jitter).astype(np.float32), s


def write_vtp(path, points):
    n = len(points)
    parts = ['<?xml version="1.0"?>\n'
             '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
             '  <PolyData>\n'
             f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" '
             'NumberOfPolys="0">\n      <Points>\n'
             '        <DataArray type="Float32" Name="Points" NumberOfComponents="3" format="binary">\n',
             ArraySlot("Points", 12 * n),
             '\n        </DataArray>\n      </Points>\n      <Verts>\n'
             '        <DataArray type="Int64" Name="connectivity" format="binary">\n',
             ArraySlot("connectivity", 8 * n),
             '\n        </DataArray>\n        <DataArray type="Int64" Name="offsets" format="binary">\n',
             ArraySlot("offsets", 8 * n),
             '\n        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n']
    out = InlineBinaryWriter(path, parts)
    ids = np.arange(n, dtype=np.int64)
    out.write("Points", points)
    out.write("connectivity", ids)
    out.write("offsets", ids + 1)
    out.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shape", choices=sorted(SHAPES), required=True)
    ap.add_argument("--count", type=int, required=True, help="number of particles")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--output", required=True, help="output .vtp file")
    args = ap.parse_args(argv)
    if args.count < 1:
        ap.error("--count must be positive")
    t0 = time.perf_counter()
    points, s = particles(args.shape, args.count, args.seed)
    write_vtp(args.output, points)
    lo, hi = points.min(axis=0), points.max(axis=0)
    bbox = " x ".join(f"[{a:.3f},{b:.3f}]" for a, b in zip(lo, hi))
    print(f"{args.output}: {args.count} particles shape={args.shape} seed={args.seed} spacing={s:.4g} "
          f"bbox={bbox} time={time.perf_counter() - t0:.2f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
