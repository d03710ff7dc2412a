#!/usr/bin/env python3
"""Deterministic synthetic FPM-like particle fluid, streamed to VTK XML PolyData.

The scene is a dam break in a tank (floor z=0, walls x=0, x=LX, y=0, y=LY,
open top) at one instant:

* column   - the collapsing water column plus the thin layer running ahead of
             it, on a jittered lattice with the coarse spacing ``alpha``;
* front    - the surge front (a hump with a steep toe) on a finer lattice,
             spacing ``alpha * FINE``;
* sheet    - a thin plunging wave sheet thrown forward from the crest of the
             front, same fine spacing;
* droplets - isolated particles above the front, flying forward and outward
             faster than the fluid, on a coarse, strongly jittered lattice
             that keeps them about h apart and clear of the fluid surface.

Every particle is a pure function of (seed, global index): lattice regions map
the index to a lattice site through per-column site counts, and all random
numbers come from a counter-based hash (splitmix64) of the index.  The output
is therefore independent of the chunk size, and chunks can be produced and
written in any order, which is what lets arrays of any length be streamed
straight into their places in the .vtp file (inline base64, see
vtk_xml_stream.py for why not raw appended data).

The smoothing length follows the FPM rule of thumb that a particle distance of
about 0.4 h is ideal: h = spacing / 0.4 for each region.

BoundaryKind is derived from the generator geometry, measured on the
unjittered lattice in units of the region's spacing: 1 = within one spacing of
a free surface (takes precedence), 3 = within one spacing of the floor or a
wall, 2 = droplet, 0 = inner.
"""

import argparse
import sys
import time

import numpy as np

from vtk_xml_stream import ArraySlot, InlineBinaryWriter

# ---------------------------------------------------------------- hash RNG --

_MASK64 = (1 << 64) - 1
_GOLDEN = 0x9E3779B97F4A7C15


def _splitmix_int(z):
    """splitmix64 finaliser on a Python int (used for per-stream keys)."""
    z &= _MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
    return z ^ (z >> 31)


def _splitmix_array(z):
    """splitmix64 finaliser on a uint64 array (wrap-around is intended)."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


class HashRNG:
    """Counter-based generator: uniform(ids, stream) depends only on its inputs."""

    def __init__(self, seed):
        self.key = _splitmix_int(seed)

    def uniform(self, ids, stream):
        """Uniform float64 in [0, 1) for each uint64 counter in ``ids``."""
        key = np.uint64(_splitmix_int(self.key + (stream + 1) * _GOLDEN))
        z = _splitmix_array(ids * np.uint64(_GOLDEN) + key)
        return (z >> np.uint64(11)).astype(np.float64) * (1.0 / (1 << 53))


# Independent random streams, one per use.
S_JITTER = (0, 1, 2)
S_VNOISE = (3, 4, 5)

# ------------------------------------------------------------- geometry --

LX, LY = 1.6, 0.5        # tank extent in x and y
X_COLUMN = 0.85          # where the collapsing column has thinned to a layer
X_FRONT_START = 1.0      # start of the finely resolved front region
LAYER = 0.09             # thickness of the layer ahead of the column
SHEET_LEN = 0.32         # x length of the plunging sheet
U = 2.0                  # reference front speed
FINE = 0.5               # spacing of the front and sheet relative to the column
JITTER = 0.12            # lattice jitter, fraction of the spacing
H_FACTOR = 1.0 / 0.4     # h = spacing / 0.4


def front_x(y):
    """x of the toe of the surge front; it varies along y to make the scene 3D."""
    return 1.36 + 0.03 * np.sin(3.0 * np.pi * y / LY)


def crest_x(y):
    return front_x(y) - 0.13


def column_top(x, y):
    xi = np.clip(1.0 - x / X_COLUMN, 0.0, 1.0)
    return LAYER + 0.5 * xi ** 1.6 * (1.0 + 0.04 * np.sin(4.0 * np.pi * y / LY))


def surge_top(x, y):
    xf = front_x(y)
    hump = LAYER + 0.11 * np.exp(-(((x - (xf - 0.13)) / 0.09) ** 2))
    toe = np.sqrt(np.clip((xf - x) / 0.06, 0.0, 1.0))   # steep, rounded toe
    return hump * toe


def sheet_param(x, y):
    return (x - crest_x(y)) / SHEET_LEN


def sheet_bounds(x, y):
    """Lower/upper surface of the sheet; empty (lo >= hi) outside 0 <= u <= 1.

    The centreline starts just above the crest of the front (crest height is
    LAYER + 0.11 = 0.2) so the sheet never overlaps the front's lattice sites.
    """
    u = sheet_param(x, y)
    zc = 0.23 + 0.08 * u - 0.2 * u * u
    half = 0.5 * (0.045 * (1.0 - u) + 0.006)
    inside = (u >= 0.0) & (u <= 1.0)
    return np.where(inside, zc - half, 1.0), np.where(inside, zc + half, 0.0)


def fluid_top(x, y):
    """Highest fluid surface at (x, y) in the front/sheet area."""
    _, sheet_hi = sheet_bounds(x, y)
    return np.maximum(surge_top(x, y), sheet_hi)


# --------------------------------------------------------- lattice regions --

class Region:
    """Particles between two height fields on a regular lattice of spacing s.

    Sites are ((i+0.5)*s, y0+(j+0.5)*s, (k+0.5)*s) with x_lo <= x < x_hi,
    rows centred across 0 < y < LY, and z_lo(x,y) <= z < z_hi(x,y) evaluated
    at the (i, j) column centre.  The sites are enumerated column by column
    (x slowest, then y, then z), so a local index maps to its site with one
    searchsorted over the cumulative column counts.

    ratio: lattice spacing / alpha; h_ratio: (h * 0.4) / alpha.
    """

    jitter = JITTER

    def __init__(self, name, ratio, x_lo, x_hi, bounds, velocity, free_bottom):
        self.name = name
        self.ratio = self.h_ratio = ratio
        self.x_lo, self.x_hi = x_lo, x_hi
        self._bounds, self._velocity = bounds, velocity
        self.free_bottom = free_bottom

    def bounds(self, x, y, alpha):
        return self._bounds(x, y)

    def velocity(self, x, y, z, top):
        return self._velocity(x, y, z, top)

    @staticmethod
    def _y0(s):
        return 0.5 * (LY - int(LY / s) * s)

    def _columns(self, s):
        i0 = int(np.ceil(self.x_lo / s - 0.5))
        i1 = int(np.ceil(self.x_hi / s - 0.5))
        # Centre the rows in y so that jittered particles stay inside the walls.
        nj = int(LY / s)
        x = (np.arange(i0, max(i1, i0)) + 0.5) * s
        y = (np.arange(nj) + 0.5) * s + self._y0(s)
        xx, yy = np.meshgrid(x, y, indexing="ij")
        return i0, nj, xx.ravel(), yy.ravel()

    def count_sites(self, alpha):
        s = alpha * self.ratio
        _, _, x, y = self._columns(s)
        lo, hi = self.bounds(x, y, alpha)
        k0 = np.ceil(lo / s - 0.5)
        k1 = np.ceil(hi / s - 0.5)
        return int(np.maximum(k1 - k0, 0).sum())

    def build(self, alpha):
        """Fix the lattice for the final alpha and precompute per-column data."""
        s = self.s = alpha * self.ratio
        self.h = alpha * self.h_ratio * H_FACTOR
        self.i0, self.nj, x, y = self._columns(s)
        lo, hi = self.bounds(x, y, alpha)
        self.k0 = np.ceil(lo / s - 0.5).astype(np.int64)
        self.count = np.maximum(np.ceil(hi / s - 0.5).astype(np.int64) - self.k0, 0)
        self.z_hi = hi
        # Surface slope factors: the distance to a tilted surface is the
        # vertical distance times cos(tilt) = 1/sqrt(1+|grad z|^2).
        e = 0.5 * s
        lo_x, hi_x = [np.subtract(*p) / (2 * e) for p in
                      zip(self.bounds(x + e, y, alpha), self.bounds(x - e, y, alpha))]
        lo_y, hi_y = [np.subtract(*p) / (2 * e) for p in
                      zip(self.bounds(x, y + e, alpha), self.bounds(x, y - e, alpha))]
        self.cos_top = 1.0 / np.sqrt(1.0 + hi_x ** 2 + hi_y ** 2)
        self.cos_bot = 1.0 / np.sqrt(1.0 + lo_x ** 2 + lo_y ** 2)
        self._update_cumsum()

    def _update_cumsum(self):
        self.cum_end = np.cumsum(self.count)
        self.n = int(self.cum_end[-1]) if len(self.cum_end) else 0

    def trim(self, excess):
        """Drop the top site of evenly spread columns until ``excess`` are gone."""
        while excess > 0:
            filled = np.flatnonzero(self.count)
            k = min(excess, len(filled))
            pick = filled[np.round(np.linspace(0, len(filled) - 1, k)).astype(np.int64)]
            self.count[pick] -= 1
            excess -= k
        self._update_cumsum()

    def classify(self, lat, iz, c):
        """BoundaryKind from the unjittered lattice position, in spacings."""
        s = self.s
        kind = np.zeros(len(iz), np.uint8)
        near_wall = ((lat[:, 2] < s) | (lat[:, 0] < s) | (lat[:, 0] > LX - s)
                     | (lat[:, 1] < s) | (lat[:, 1] > LY - s))
        kind[near_wall] = 3
        surface = (self.count[c] - iz - 0.5) * self.cos_top[c] < 1.0
        if self.free_bottom:
            surface |= (iz + 0.5) * self.cos_bot[c] < 1.0
        kind[surface] = 1          # free surface wins over wall proximity
        return kind

    def particles(self, local, gid, rng):
        """Positions, velocities, kinds of the region's sites ``local``."""
        s = self.s
        c = np.searchsorted(self.cum_end, local, side="right")
        iz = local - (self.cum_end[c] - self.count[c])
        lat = np.empty((len(local), 3))
        lat[:, 0] = (c // self.nj + self.i0 + 0.5) * s
        lat[:, 1] = (c % self.nj + 0.5) * s + self._y0(s)
        lat[:, 2] = (self.k0[c] + iz + 0.5) * s
        pos = lat.copy()
        for a in range(3):
            pos[:, a] += (rng.uniform(gid, S_JITTER[a]) - 0.5) * (2 * self.jitter * s)
        vel = self.velocity(pos[:, 0], pos[:, 1], pos[:, 2], self.z_hi[c])
        return pos, vel, self.classify(lat, iz, c)


# Spray cloud above the front.  Droplets sit on a coarse lattice with a large
# jitter: that keeps them apart (nearest neighbour >= (1 - 2*SPRAY_JITTER) *
# spacing, about 1.0 h), so they really are isolated, unlike uniform random
# points, which would often land within h of each other.
SPRAY_RATIO = 2.0          # droplet lattice spacing / alpha
SPRAY_JITTER = 0.2
SPRAY_GAP = 2.5            # clearance above the fluid surface, in droplet h
SPRAY_DX = 0.36            # extent ahead of the crest
SPRAY_HEIGHT = 0.45        # cloud height when droplets are the whole scene


class Spray(Region):
    """Isolated droplets above the front, flying forward/outward, fast."""

    jitter = SPRAY_JITTER

    def __init__(self, height=SPRAY_HEIGHT):
        super().__init__("droplets", SPRAY_RATIO, 1.0, LX, None, None, False)
        self.h_ratio = FINE
        self.height = height

    def bounds(self, x, y, alpha):
        u = (x - crest_x(y)) / SPRAY_DX
        lo = fluid_top(x, y) + SPRAY_GAP * alpha * FINE * H_FACTOR
        hi = lo + self.height * (1.0 - 0.6 * np.clip(u, 0.0, 1.0))
        # Keep whole jitter cells inside the tank.
        margin = SPRAY_JITTER * SPRAY_RATIO * alpha
        inside = ((u > 0.05) & (u <= 1.0) & (x < LX - margin)
                  & (y > margin) & (y < LY - margin))
        return np.where(inside, lo, 1.0), np.where(inside, hi, 0.0)

    def fit_height(self, alpha, n):
        """Smallest cloud height that holds at least n droplets."""
        lo, hi = 0.0, 0.5
        self.height = hi
        while self.count_sites(alpha) < n:
            lo, self.height = self.height, 2 * self.height
        hi = self.height
        for _ in range(50):
            self.height = 0.5 * (lo + hi)
            if self.count_sites(alpha) >= n:
                hi = self.height
            else:
                lo = self.height
        self.height = hi

    def velocity(self, x, y, z, top):
        # Ballistic: droplets that got farther from the crest are the faster ones.
        d = np.stack([x - (crest_x(y) - 0.05), 0.6 * (y - 0.5 * LY), z - 0.18], axis=1)
        dist = np.linalg.norm(d, axis=1)
        return d * (U * (1.0 + 2.0 * dist) / dist)[:, None]

    def classify(self, lat, iz, c):
        return np.full(len(iz), 2, np.uint8)


def _column_velocity(x, y, z, top):
    xi = np.clip(x / X_FRONT_START, 0.0, 1.0)
    eta = np.clip(z / top, 0.0, 1.0)
    return np.stack([U * (0.1 + 0.6 * xi) * (0.75 + 0.25 * eta),
                     0.04 * U * np.sin(2 * np.pi * y / LY) * xi,
                     -0.3 * U * (1.0 - xi) * eta], axis=1)


def _front_velocity(x, y, z, top):
    xi = np.clip((x - X_FRONT_START) / (front_x(y) - X_FRONT_START), 0.0, 1.0)
    eta = np.clip(z / np.maximum(top, 1e-6), 0.0, 1.0)
    return np.stack([U * (0.7 + 0.35 * xi) * (0.85 + 0.15 * eta),
                     0.05 * U * np.sin(2 * np.pi * y / LY),
                     0.3 * U * eta * np.sin(np.pi * xi)], axis=1)


def _sheet_velocity(x, y, z, top):
    u = np.clip(sheet_param(x, y), 0.0, 1.0)
    vx = 1.15 * U * (1.0 + 0.1 * u)
    slope = (0.08 - 0.4 * u) / SHEET_LEN      # d(centreline)/dx
    return np.stack([vx, 0.06 * U * np.sin(2 * np.pi * y / LY), vx * slope], axis=1)


def _column_bounds(x, y):
    return np.zeros_like(x), column_top(x, y)


def _front_bounds(x, y):
    return np.zeros_like(x), np.where(x < front_x(y), surge_top(x, y), 0.0)


REGIONS = {
    "column": lambda: Region("column", 1.0, 0.0, X_FRONT_START,
                             _column_bounds, _column_velocity, False),
    "front": lambda: Region("front", FINE, X_FRONT_START, 1.40,
                            _front_bounds, _front_velocity, False),
    "sheet": lambda: Region("sheet", FINE, 1.18, LX,
                            sheet_bounds, _sheet_velocity, True),
}

# scene -> (fluid regions, fraction of droplets)
SCENES = {
    "dambreak": (("column", "front"), 0.0),
    "splash": (("front", "sheet"), 0.03),
    "droplets": ((), 1.0),
    "mixed": (("column", "front", "sheet"), 0.02),
}


def _solve_alpha(regions, n):
    """Largest alpha (coarse spacing) whose lattices hold at least n sites."""
    def total(a):
        return sum(r.count_sites(a) for r in regions)
    ref = 0.05
    guess = ref * (max(total(ref), 1) / n) ** (1.0 / 3.0)
    lo, hi = 0.8 * guess, 1.25 * guess
    while total(lo) < n:
        lo *= 0.8
    while total(hi) >= n:
        hi *= 1.25
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if total(mid) >= n:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * hi:
            break
    return lo


class Scene:
    """Partition of the global index range into regions, sized to exactly N.

    The fluid lattices fix alpha; the spray cloud's height is then fitted to
    hold the droplet share.  Any surplus from the discrete lattice counts is
    trimmed from the top of the largest region.
    """

    def __init__(self, name, n):
        fluid_names, drop_frac = SCENES[name]
        n_drop = n if not fluid_names else int(round(drop_frac * n))
        n_fluid = n - n_drop
        fluid = [REGIONS[r]() for r in fluid_names]
        spray = Spray() if n_drop else None
        if n_fluid:
            alpha = _solve_alpha(fluid, n_fluid)
            if spray:
                spray.fit_height(alpha, n_drop)
        else:
            alpha = _solve_alpha([spray], n_drop)
        self.parts = fluid + ([spray] if spray else [])
        for reg in self.parts:
            reg.build(alpha)
        if fluid:
            max(fluid, key=lambda r: r.n).trim(sum(r.n for r in fluid) - n_fluid)
        if spray:
            spray.trim(spray.n - n_drop)
        self.offsets = np.cumsum([0] + [p.n for p in self.parts])
        assert self.offsets[-1] == n

    def chunk(self, start, stop, rng):
        """All particle data for global indices [start, stop)."""
        m = stop - start
        pos = np.empty((m, 3), np.float32)
        vel = np.empty((m, 3), np.float32)
        h = np.empty(m, np.float32)
        kind = np.empty(m, np.uint8)
        for part, p0, p1 in zip(self.parts, self.offsets[:-1], self.offsets[1:]):
            a, b = max(start, p0), min(stop, p1)
            if a >= b:
                continue
            gid = np.arange(a, b, dtype=np.uint64)
            sl = slice(a - start, b - start)
            p, v, k = part.particles(np.arange(a - p0, b - p0, dtype=np.int64), gid, rng)
            pos[sl], kind[sl], h[sl] = p, k, part.h
            noise = np.stack([rng.uniform(gid, st) for st in S_VNOISE], axis=1)
            vel[sl] = v + 0.03 * U * (2.0 * noise - 1.0)
        return pos, vel, h, kind


# ------------------------------------------------------------- VTP writer --

# (name, VTK type, numpy dtype, components, section)
ARRAYS = [
    ("Points", "Float32", np.float32, 3, "Points"),
    ("velocity", "Float32", np.float32, 3, "PointData"),
    ("h", "Float32", np.float32, 1, "PointData"),
    ("BoundaryKind", "UInt8", np.uint8, 1, "PointData"),
    ("id", "Int64", np.int64, 1, "PointData"),
    ("connectivity", "Int64", np.int64, 1, "Verts"),
    ("offsets", "Int64", np.int64, 1, "Verts"),
]


def vtp_skeleton(n):
    """XML text and array slots of the .vtp, in file order."""
    def da(name):
        _, vtype, dtype, ncomp, _ = next(a for a in ARRAYS if a[0] == name)
        comps = f' NumberOfComponents="{ncomp}"' if ncomp > 1 else ""
        return [f'        <DataArray type="{vtype}" Name="{name}"{comps} format="binary">\n',
                ArraySlot(name, n * ncomp * np.dtype(dtype).itemsize),
                "\n        </DataArray>\n"]

    def section(kind):
        return [p for a in ARRAYS if a[4] == kind for p in da(a[0])]

    return (['<?xml version="1.0"?>\n'
             '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
             'header_type="UInt64">\n  <PolyData>\n'
             f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" '
             'NumberOfStrips="0" NumberOfPolys="0">\n'
             '      <PointData Scalars="h" Vectors="velocity">\n']
            + section("PointData") + ["      </PointData>\n      <Points>\n"]
            + section("Points") + ["      </Points>\n      <Verts>\n"]
            + section("Verts") + ["      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n"])


def write_vtp(path, n, seed, scene_name, chunk):
    """Generate and write; returns summary statistics."""
    rng = HashRNG(seed)
    scene = Scene(scene_name, n)
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    kinds = np.zeros(4, np.int64)
    out = InlineBinaryWriter(path, vtp_skeleton(n))
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        pos, vel, h, kind = scene.chunk(start, stop, rng)
        ids = np.arange(start, stop, dtype=np.int64)
        values = {"Points": pos, "velocity": vel, "h": h, "BoundaryKind": kind,
                  "id": ids, "connectivity": ids, "offsets": ids + 1}
        for name, _, dtype, _, _ in ARRAYS:
            out.write(name, np.asarray(values[name], dtype=dtype))
        lo = np.minimum(lo, pos.min(axis=0))
        hi = np.maximum(hi, pos.max(axis=0))
        kinds += np.bincount(kind, minlength=4)
    out.close()
    hs = [p.h for p in scene.parts]
    return {"bbox": (lo, hi), "h": (min(hs), max(hs)), "kinds": kinds}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, required=True, help="number of particles")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--output", required=True, help="output .vtp file")
    ap.add_argument("--scene", choices=sorted(SCENES), default="mixed")
    ap.add_argument("--chunk", type=int, default=1_000_000,
                    help="particles generated per step (does not change the output)")
    args = ap.parse_args(argv)
    if args.count < 1 or args.chunk < 1:
        ap.error("--count and --chunk must be positive")

    t0 = time.perf_counter()
    st = write_vtp(args.output, args.count, args.seed, args.scene, args.chunk)
    dt = time.perf_counter() - t0
    lo, hi = st["bbox"]
    k = st["kinds"]
    bbox = " x ".join(f"[{a:.3f},{b:.3f}]" for a, b in zip(lo, hi))
    print(f"{args.output}: {args.count} particles scene={args.scene} seed={args.seed} "
          f"bbox={bbox} h=[{st['h'][0]:.4g},{st['h'][1]:.4g}] "
          f"kinds inner={k[0]} surface={k[1]} isolated={k[2]} wall={k[3]} "
          f"time={dt:.2f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
