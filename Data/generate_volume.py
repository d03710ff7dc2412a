#!/usr/bin/env python3
"""Deterministic synthetic turbulent-jet scalar volume, streamed slice by slice.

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


def generate(dims, seed, output, vtype, brick):
    """Compute the field slice by slice, writing through a bounded buffer."""
    field = JetField(dims, seed)
    sink = BrickSink(output, field, brick) if brick else FileSink(output, field, vtype)
    nx, ny, nz = dims
    buf = np.empty((max(1, WRITE_BUFFER // (nx * ny * np.dtype(vtype).itemsize)), ny, nx), vtype)
    fill = 0
    vmin, vmax, zeros = np.inf, -np.inf, 0
    for k in range(nz):
        v = field.slice(k)
        vmin, vmax = min(vmin, v.min()), max(vmax, v.max())
        zeros += int(np.count_nonzero(v == 0.0))
        buf[fill] = quantize(v, vtype)
        fill += 1
        end_of_layer = sink.layer and (k + 1) % sink.layer == 0
        if fill == len(buf) or end_of_layer or k == nz - 1:
            sink.write(k + 1 - fill, buf[:fill])
            fill = 0

    stats = {"data_range": [float(vmin), float(vmax)], "zero_fraction": zeros / (nx * ny * nz)}
    info = {"dims": list(dims), "type": vtype, "byte_order": "little",
            "order": "x fastest, then y, then z", "origin": list(field.origin),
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
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--size", type=int, help="cube edge N (N^3 voxels)")
    g.add_argument("--dims", type=int, nargs=3, metavar=("X", "Y", "Z"))
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--output", required=True,
                    help="file.vti, file.raw (+ file.json), or a directory with --brick")
    ap.add_argument("--type", choices=("float32", "uint8"), default="float32")
    ap.add_argument("--brick", type=int, metavar="B",
                    help="write B^3 raw bricks + index.json into the --output directory")
    args = ap.parse_args(argv)
    dims = tuple(args.dims) if args.dims else (args.size,) * 3
    if min(dims) < 1 or (args.brick is not None and args.brick < 1):
        ap.error("dimensions and --brick must be positive")
    if not args.brick and not args.output.endswith((".vti", ".raw")):
        ap.error("--output must end in .vti or .raw (or use --brick B with a directory)")

    t0 = time.perf_counter()
    st = generate(dims, args.seed, args.output, args.type, args.brick)
    dt = time.perf_counter() - t0
    print(f"{args.output}: dims={'x'.join(map(str, dims))} type={args.type} seed={args.seed} "
          f"min={st['data_range'][0]:.4g} max={st['data_range'][1]:.4g} "
          f"zero={100 * st['zero_fraction']:.1f}% time={dt:.2f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
