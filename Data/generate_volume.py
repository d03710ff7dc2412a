#!/usr/bin/env python3
"""Deterministic synthetic scalar volumes (a turbulent jet, a head phantom), streamed slice by slice.

The field is a round jet entering at z=0 and widening downstream in a box
x, y in [-1, 1], z in [0, 2].  Its concentration profile is deformed by

* helical modes (m = 1, 2, 3) whose amplitude grows downstream,
* a train of Kelvin-Helmholtz vortex rings: around each ring core the (r, z)
  plane is twisted by an angle that decays away from the core, which rolls the
  jet edge up into mushroom-shaped billows,
* multi-octave value noise (seeded lattice noise, smoothly interpolated) that
  roughens the edge and modulates the interior.

Outside the (deformed) jet edge the value is exactly 0, so the domain corners
and most of the region near the inlet are empty.  The analytic range is
[0, 1]: every factor of the value lies in [0, 1].

``--scene head`` is instead a proxy of a sparse scan (CT/MR of a head, by
default 300 x 370 x 316 voxels, about 60% air): nested ellipsoids of tissue
classes (scalp, a skull shell with a spongy middle layer, cerebrospinal
fluid, grey and white matter, ventricles, eyes, sinus air, a few small
lesions) on a neck, with partial-volume edges one voxel wide, a smooth
intensity bias and per-voxel scanner noise (air too: most air voxels are
small non-zero values, as in a real scan).  Its values lie in [0, 1]; the
tissue classes sit at fixed levels (HEAD_LEVELS) so a transfer function that
is transparent over the lower third of the range hides air, fluid and eyes.

Each z slice is a pure function of (seed, dims, k), computed with the same
array shapes whatever the output layout, so .raw, .vti and bricks hold
identical values, and memory stays at a few slices plus one write buffer.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

from vtk_xml_stream import ArraySlot, InlineBinaryWriter

from generate_particles import HashRNG

VMAX = 1.0                 # analytic maximum of the field
NOISE_BASE = 4             # cells across the domain of the coarsest octave
NOISE_OCTAVES = 6          # 4 .. 128 cells
NOISE_PERSISTENCE = 0.6    # amplitude ratio between successive octaves
NOISE_GAIN = 2.0           # the octave sum rarely leaves [-0.5, 0.5]; clip after gain
WRITE_BUFFER = 32 << 20    # bytes of slices collected before each write

# Helical modes: (azimuthal order m, axial wavenumber in cycles per unit z,
# amplitude relative to the local jet radius).
HELICAL_MODES = ((1, 1.5, 0.10), (2, 2.5, 0.07), (3, 3.5, 0.05))


def jet_radius(z):
    return 0.12 + 0.7 * (0.5 * z) ** 1.1


def growth(z):
    """0 in the laminar inlet region, rising smoothly to 1 downstream."""
    t = np.clip((z - 0.1) / 0.9, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


class JetField:
    """The scalar field, evaluated one z slice at a time."""

    def __init__(self, dims, seed):
        self.nx, self.ny, self.nz = dims
        rng = HashRNG(seed)
        self.spacing = (2.0 / self.nx, 2.0 / self.ny, 2.0 / self.nz)
        self.origin = (-1.0 + 0.5 * self.spacing[0], -1.0 + 0.5 * self.spacing[1],
                       0.5 * self.spacing[2])
        x = self.origin[0] + self.spacing[0] * np.arange(self.nx)
        y = self.origin[1] + self.spacing[1] * np.arange(self.ny)
        xx, yy = np.meshgrid(x, y)          # (ny, nx): x fastest in memory
        self.r = np.hypot(xx, yy)
        self.theta = np.arctan2(yy, xx)

        # All random choices are drawn from the hash of small counters.
        def draw(stream, n):
            return rng.uniform(np.arange(n, dtype=np.uint64), stream)

        self.phases = 2 * np.pi * draw(0, len(HELICAL_MODES))
        # Vortex rings every ~0.22 in z, jittered; strength grows downstream.
        zc = 0.25 + 0.22 * np.arange(9)
        self.rings = []
        for zn, dz, ph, m in zip(zc, draw(1, 9), draw(2, 9), draw(3, 9)):
            zn += 0.08 * (dz - 0.5)
            rn = jet_radius(zn)
            self.rings.append((zn, rn, 0.35 * rn, 1.0 + 2.0 * growth(zn),
                               2 * np.pi * ph, 2 + int(3 * m)))

        # Value-noise lattices, one per octave: values at (f+1)^3 nodes.
        self.noise = []
        for o in range(NOISE_OCTAVES):
            f = NOISE_BASE << o
            vals = 2.0 * draw(10 + o, (f + 1) ** 3) - 1.0
            self.noise.append((f, NOISE_PERSISTENCE ** o, vals.reshape(f + 1, f + 1, f + 1)))
        self.noise_norm = 1.0 / sum(a for _, a, _ in self.noise)
        self.noise_axes = [[self._cell_weights(n, f) for n in dims] for f, _, _ in self.noise]

    @staticmethod
    def _cell_weights(n, f):
        """Lattice cell index and smoothstep weight of each voxel along one axis."""
        g = (np.arange(n) + 0.5) / n * f
        i = np.minimum(g.astype(np.int64), f - 1)
        w = g - i
        return i, w * w * (3.0 - 2.0 * w)

    def value_noise(self, k):
        """fBm value noise in [-1, 1] on slice k, by separable interpolation:
        lattice planes -> slice plane (z), -> rows (y), -> voxels (x)."""
        total = np.zeros((self.ny, self.nx))
        for (_, amp, lat), ((ix, wx), (iy, wy), (iz, wz)) in zip(self.noise, self.noise_axes):
            plane = lat[iz[k]] * (1.0 - wz[k]) + lat[iz[k] + 1] * wz[k]   # (y, x) nodes
            rows = plane[iy] * (1.0 - wy)[:, None] + plane[iy + 1] * wy[:, None]
            total += amp * (rows[:, ix] * (1.0 - wx) + rows[:, ix + 1] * wx)
        return np.clip(NOISE_GAIN * self.noise_norm * total, -1.0, 1.0)

    def slice(self, k):
        """float64 (ny, nx) values of z slice k."""
        z = self.origin[2] + self.spacing[2] * k
        g = growth(z)
        rad = jet_radius(z)

        # Helical displacement of the edge, faded out towards the axis where
        # theta is undefined (it would leave a crease there).
        fade = g * rad * (1.0 - np.exp(-(self.r / (0.5 * rad)) ** 2))
        r = self.r.copy()
        for (m, kz, amp), ph in zip(HELICAL_MODES, self.phases):
            r += fade * amp * np.sin(2 * np.pi * kz * z - m * self.theta + ph)

        # Ring roll-ups: rotate (r, z) about each nearby core.  The core
        # radius is modulated in theta (bent rings, Widnall-like).
        zz = np.full_like(r, z)
        for zn, rn, sigma, omega, ph, m in self.rings:
            if abs(z - zn) > 3.0 * sigma:
                continue
            core = rn * (1.0 + 0.08 * np.cos(m * self.theta + ph))
            dr, dz = r - core, zz - zn
            ang = omega * np.exp(-(dr * dr + dz * dz) / (sigma * sigma))
            c, s = np.cos(ang), np.sin(ang)
            r, zz = core + dr * c - dz * s, zn + dr * s + dz * c

        zz = np.maximum(zz, 0.0)
        n = self.value_noise(k)
        rho = np.abs(r) / jet_radius(zz) * (1.0 + 0.4 * g * n)
        profile = np.clip(1.0 - rho * rho, 0.0, 1.0) ** 1.5   # exactly 0 outside
        decay = 1.0 / (1.0 + 0.6 * zz)                          # centreline decay
        return profile * decay * (1.0 - 0.6 * g * (0.5 - 0.5 * n))


# Head phantom: tissue levels in [0, VMAX] (uint8: x 255).
HEAD_LEVELS = {"air": 0.0, "csf": 0.18, "eye": 0.24, "scalp": 0.42, "grey": 0.47,
               "white": 0.55, "lesion": 0.66, "diploe": 0.74, "bone": 0.93}
HEAD_DIMS = (300, 370, 316)      # the default --scene head size (x, y, z)
HEAD_NOISE = 0.018               # per-voxel noise amplitude (about 4.6 of 255)
HEAD_AIR_NOISE = 0.025           # air: |noise| of this amplitude, so half of it is 0


class HeadField:
    """A head phantom, evaluated one z slice at a time.

    Normalised coordinates span [-1, 1] on every axis (voxels are isotropic:
    spacing 1 in x, y and z, so the box is nx x ny x nz units).  x is left to
    right, y back to front (the face at +y), z feet to crown.  Every
    structure is an ellipsoid (centre, semi-axes, a rotation about z) whose
    indicator is smoothed over one voxel; later structures replace the
    earlier ones where they are inside (painter's order).
    """

    def __init__(self, dims, seed):
        self.nx, self.ny, self.nz = dims
        self.rng = HashRNG(seed)
        self.spacing = (1.0, 1.0, 1.0)
        self.origin = (0.0, 0.0, 0.0)
        # Normalised coordinate of each voxel centre along each axis.
        self.u = [(np.arange(n) + 0.5) / n * 2.0 - 1.0 for n in dims]
        self.half = [0.5 * n for n in dims]     # voxels per normalised unit
        jit = self.rng.uniform(np.arange(32, dtype=np.uint64), 100)
        j = lambda i, s: s * (2.0 * jit[i] - 1.0)  # noqa: E731
        L = HEAD_LEVELS
        # (level, centre, semi-axes, rotation about z in radians)
        skull = ((0.0, 0.02 + j(0, 0.01), 0.12), (0.91, 0.94, 0.84), j(1, 0.03))
        self.shapes = [
            (L["scalp"], (0.0, -0.06, -0.62), (0.36, 0.40, 0.50), 0.0),             # neck
            (L["scalp"], skull[0], skull[1], skull[2]),                               # scalp
            (L["diploe"], skull[0], self._inset(skull[1], 0.045), skull[2]),          # skull (outer table)
            (L["bone"], skull[0], self._inset(skull[1], 0.045), skull[2]),
            (L["diploe"], skull[0], self._inset(skull[1], 0.060), skull[2]),          # spongy middle
            (L["bone"], skull[0], self._inset(skull[1], 0.075), skull[2]),            # inner table
            (L["csf"], skull[0], self._inset(skull[1], 0.090), skull[2]),             # fluid under the skull
            (L["grey"], skull[0], self._inset(skull[1], 0.105), skull[2]),            # cortex
            (L["white"], (0.0, 0.02, 0.16), (0.58, 0.62, 0.50), skull[2]),            # white matter
            (L["csf"], (-0.09, 0.06, 0.22), (0.06, 0.26, 0.12), 0.25 + j(2, 0.05)),   # ventricles
            (L["csf"], (0.09, 0.06, 0.22), (0.06, 0.26, 0.12), -0.25 + j(3, 0.05)),
            (L["grey"], (0.0, 0.0, -0.02), (0.16, 0.14, 0.10), 0.0),                  # deep grey nuclei
            (L["eye"], (-0.30, 0.62, -0.12), (0.12, 0.12, 0.12), 0.0),                # eyes
            (L["eye"], (0.30, 0.62, -0.12), (0.12, 0.12, 0.12), 0.0),
            (L["air"], (0.0, 0.60, -0.30), (0.10, 0.10, 0.12), 0.0),                  # sinus air
        ]
        for i in range(5):  # small lesions at seeded places in the white matter
            c = (j(4 + 3 * i, 0.35), j(5 + 3 * i, 0.40), 0.16 + j(6 + 3 * i, 0.25))
            r = 0.03 + 0.03 * jit[20 + i]
            self.shapes.append((L["lesion"], c, (r, r, r), 0.0))
        self.bias = [(self.rng.uniform(np.arange(3, dtype=np.uint64), 101 + a) * 2 * np.pi) for a in range(3)]

    @staticmethod
    def _inset(axes, d):
        return tuple(a - d for a in axes)

    def _inside(self, k, centre, axes, angle):
        """Smoothed indicator (1 inside, 0 outside, one voxel of ramp) on slice k."""
        z = (self.u[2][k] - centre[2]) / axes[2]
        if abs(z) >= 1.0 + 2.0 / (self.half[2] * axes[2]):
            return None
        c, s = np.cos(angle), np.sin(angle)
        x = self.u[0][None, :] - centre[0]
        y = self.u[1][:, None] - centre[1]
        xr, yr = (c * x + s * y) / axes[0], (-s * x + c * y) / axes[1]
        q = np.sqrt(xr * xr + yr * yr + z * z)   # 1 on the surface
        # Distance to the surface in voxels, roughly: (q - 1) * smallest semi-axis in voxels.
        scale = min(h * a for h, a in zip(self.half, axes))
        return np.clip(0.5 - (q - 1.0) * scale, 0.0, 1.0)

    def slice(self, k):
        """float64 (ny, nx) values of z slice k."""
        v = np.zeros((self.ny, self.nx))
        inside = np.zeros((self.ny, self.nx))
        for level, centre, axes, angle in self.shapes:
            w = self._inside(k, centre, axes, angle)
            if w is None:
                continue
            v += w * (level - v)
            if level > 0:
                inside = np.maximum(inside, w)
        # A smooth multiplicative bias (as a scanner's coil shading), +-4%.
        z = self.u[2][k]
        bias = 1.0 + 0.04 * (np.sin(2.1 * self.u[0][None, :] + self.bias[0][0])
                             * np.sin(1.7 * self.u[1][:, None] + self.bias[1][0])
                             * np.sin(1.3 * z + self.bias[2][0]))
        ids = np.uint64(k * self.nx * self.ny) + np.arange(self.nx * self.ny, dtype=np.uint64)
        # Roughly Gaussian noise: the sum of three uniforms, centred, unit-ish variance.
        n = (self.rng.uniform(ids, 110) + self.rng.uniform(ids, 111) + self.rng.uniform(ids, 112) - 1.5) * 2.0
        n = n.reshape(self.ny, self.nx)
        tissue = v * bias + HEAD_NOISE * n
        air = HEAD_AIR_NOISE * np.maximum(n, 0.0)
        return np.clip(inside * tissue + (1.0 - inside) * air, 0.0, VMAX)

    def air_mask(self, values):
        """Air: below the lowest tissue level's half (noise included)."""
        return values < 0.5 * HEAD_LEVELS["csf"]


SCENES = {"jet": JetField, "head": HeadField}


def quantize(values, vtype):
    """float32 as is; uint8 maps the analytic range [0, VMAX] to 0..255."""
    if vtype == "uint8":
        return np.rint(np.clip(values, 0.0, VMAX) * (255.0 / VMAX)).astype(np.uint8)
    return values.astype(np.float32)


def vti_skeleton(field, vtype, nbytes):
    ext = f"0 {field.nx - 1} 0 {field.ny - 1} 0 {field.nz - 1}"
    vtk_type = {"float32": "Float32", "uint8": "UInt8"}[vtype]
    return [
        '<?xml version="1.0"?>\n'
        '<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt64">\n'
        f'  <ImageData WholeExtent="{ext}" '
        f'Origin="{" ".join(repr(v) for v in field.origin)}" '
        f'Spacing="{" ".join(repr(v) for v in field.spacing)}">\n'
        f'    <Piece Extent="{ext}">\n'
        '      <PointData Scalars="scalar">\n'
        f'        <DataArray type="{vtk_type}" Name="scalar" format="binary">\n',
        ArraySlot("scalar", nbytes),
        '\n        </DataArray>\n'
        '      </PointData>\n'
        '      <CellData>\n      </CellData>\n'
        '    </Piece>\n'
        '  </ImageData>\n'
        '</VTKFile>\n']


class FileSink:
    """.vti (inline base64, streamed: see vtk_xml_stream.py) or bare .raw."""

    def __init__(self, path, field, vtype):
        self.vti = path.endswith(".vti")
        if self.vti:
            nbytes = field.nx * field.ny * field.nz * np.dtype(vtype).itemsize
            self.out = InlineBinaryWriter(path, vti_skeleton(field, vtype, nbytes))
        else:
            self.f = open(path, "wb")
        self.index_path = None if self.vti else os.path.splitext(path)[0] + ".json"
        self.layer = None                    # no alignment constraint on flushes

    def write(self, k0, slab):
        if self.vti:
            self.out.write("scalar", slab)
        else:
            self.f.write(slab.tobytes())

    def close(self, info):
        if self.vti:
            self.out.close()
        else:
            self.f.close()


class BrickSink:
    """B^3 raw bricks (x fastest within each brick) plus index.json."""

    def __init__(self, directory, field, brick):
        os.makedirs(directory, exist_ok=True)
        self.dir, self.layer = directory, brick
        self.ranges = [[(a, min(n, a + brick)) for a in range(0, n, brick)]
                       for n in (field.nx, field.ny, field.nz)]
        self.index_path = os.path.join(directory, "index.json")

    @staticmethod
    def name(i, j, k):
        return f"brick_{i}_{j}_{k}.raw"

    def write(self, k0, slab):
        # Flushes never straddle a brick layer (see generate), and a brick's
        # z-slices are contiguous, so each flush appends to every brick of the
        # current layer; the first flush of a layer starts the files afresh.
        kb = k0 // self.layer
        mode = "ab" if k0 % self.layer else "wb"
        for j, (y0, y1) in enumerate(self.ranges[1]):
            for i, (x0, x1) in enumerate(self.ranges[0]):
                with open(os.path.join(self.dir, self.name(i, j, kb)), mode) as f:
                    f.write(np.ascontiguousarray(slab[:, y0:y1, x0:x1]).tobytes())

    def close(self, info):
        (bx, by, bz) = self.ranges
        info["brick"] = self.layer
        info["bricks"] = [
            {"file": self.name(i, j, k), "index": [i, j, k], "offset": [x0, y0, z0],
             "dims": [x1 - x0, y1 - y0, z1 - z0]}
            for k, (z0, z1) in enumerate(bz) for j, (y0, y1) in enumerate(by)
            for i, (x0, x1) in enumerate(bx)]


def generate(dims, seed, output, vtype, brick, scene="jet"):
    """Compute the field slice by slice, writing through a bounded buffer."""
    field = SCENES[scene](dims, seed)
    sink = BrickSink(output, field, brick) if brick else FileSink(output, field, vtype)
    nx, ny, nz = dims
    buf = np.empty((max(1, WRITE_BUFFER // (nx * ny * np.dtype(vtype).itemsize)), ny, nx), vtype)
    fill = 0
    vmin, vmax, zeros, air = np.inf, -np.inf, 0, 0
    for k in range(nz):
        v = field.slice(k)
        vmin, vmax = min(vmin, v.min()), max(vmax, v.max())
        zeros += int(np.count_nonzero(v == 0.0))
        if scene == "head":
            air += int(np.count_nonzero(field.air_mask(v)))
        buf[fill] = quantize(v, vtype)
        fill += 1
        end_of_layer = sink.layer and (k + 1) % sink.layer == 0
        if fill == len(buf) or end_of_layer or k == nz - 1:
            sink.write(k + 1 - fill, buf[:fill])
            fill = 0

    stats = {"data_range": [float(vmin), float(vmax)], "zero_fraction": zeros / (nx * ny * nz)}
    if scene == "head":
        stats["air_fraction"] = air / (nx * ny * nz)
    info = {"dims": list(dims), "type": vtype, "byte_order": "little",
            "order": "x fastest, then y, then z", "scene": scene, "origin": list(field.origin),
            "spacing": list(field.spacing), "seed": seed,
            "analytic_range": [0.0, VMAX], **stats}
    if vtype == "uint8":
        info["uint8_mapping"] = f"value = byte * {VMAX} / 255"
    sink.close(info)
    if sink.index_path:
        with open(sink.index_path, "w") as f:
            json.dump(info, f, indent=1)
    return stats


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--size", type=int, help="cube edge N (N^3 voxels)")
    g.add_argument("--dims", type=int, nargs=3, metavar=("X", "Y", "Z"),
                   help=f"voxels per axis (--scene head default: {' '.join(map(str, HEAD_DIMS))})")
    ap.add_argument("--scene", choices=tuple(SCENES), default="jet",
                    help="jet (default): the turbulent jet; head: a head phantom (a sparse scan's proxy)")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--output", required=True,
                    help="file.vti, file.raw (+ file.json), or a directory with --brick")
    ap.add_argument("--type", choices=("float32", "uint8"), default="float32")
    ap.add_argument("--brick", type=int, metavar="B",
                    help="write B^3 raw bricks + index.json into the --output directory")
    args = ap.parse_args(argv)
    if args.dims is None and args.size is None and args.scene != "head":
        ap.error("one of --size or --dims is required")
    dims = tuple(args.dims) if args.dims else ((args.size,) * 3 if args.size else HEAD_DIMS)
    if min(dims) < 1 or (args.brick is not None and args.brick < 1):
        ap.error("dimensions and --brick must be positive")
    if not args.brick and not args.output.endswith((".vti", ".raw")):
        ap.error("--output must end in .vti or .raw (or use --brick B with a directory)")

    t0 = time.perf_counter()
    st = generate(dims, args.seed, args.output, args.type, args.brick, args.scene)
    dt = time.perf_counter() - t0
    air = f" air={100 * st['air_fraction']:.1f}%" if "air_fraction" in st else ""
    print(f"{args.output}: scene={args.scene} dims={'x'.join(map(str, dims))} type={args.type} seed={args.seed} "
          f"min={st['data_range'][0]:.4g} max={st['data_range'][1]:.4g} "
          f"zero={100 * st['zero_fraction']:.1f}%{air} time={dt:.2f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
