#!/usr/bin/env python3
"""Tolerant PNG comparison for RaySuite regression tests.

Usable as a module (from pvpython/pvbatch or /usr/bin/python3) and as a CLI:

    python3 compare_images.py test.png baseline.png [--threshold T] [--diff out.png]

Only the standard library and numpy are needed; PNGs are read with VTK's
vtkPNGReader when VTK is importable, else with matplotlib.  Set
RAYSUITE_UPDATE_BASELINES=1 to (re)write baselines from the test images.
"""

import argparse
import dataclasses
import importlib
import os
import shutil
import struct
import sys
import zlib

import numpy as np

UPDATE_ENV = "RAYSUITE_UPDATE_BASELINES"

# Defaults are on the 0-255 scale.  They tolerate the last-bit differences of
# drivers / Mesa versions but not a visibly different picture.
RMSE_TOL = 2.0
PIXEL_TOL = 16
MAX_BAD_FRACTION = 0.001


# --------------------------------------------------------------------------
# PNG input/output
# --------------------------------------------------------------------------

def _read_vtk(path):
    try:
        from vtkmodules.vtkIOImage import vtkPNGReader
        from vtkmodules.util.numpy_support import vtk_to_numpy
    except ImportError:
        from paraview.vtk.vtkIOImage import vtkPNGReader
        from paraview.vtk.util.numpy_support import vtk_to_numpy
    reader = vtkPNGReader()
    if not reader.CanReadFile(path):
        raise ValueError("not a readable PNG: %s" % path)
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    if scalars is None:
        raise ValueError("could not read PNG: %s" % path)
    data = vtk_to_numpy(scalars).reshape(height, width, -1)
    data = data[::-1]  # VTK's origin is the lower-left corner
    if data.dtype == np.uint16:  # 16-bit PNG: keep the high byte
        data = (data >> 8).astype(np.uint8)
    return data


def _read_matplotlib(path):
    import matplotlib.image
    data = matplotlib.image.imread(path)
    if data.dtype.kind == "f":  # matplotlib returns PNGs as floats in [0, 1]
        data = np.rint(np.clip(data, 0.0, 1.0) * 255.0).astype(np.uint8)
    return data


def _vtk_available():
    for name in ("vtkmodules.vtkIOImage", "paraview.vtk"):
        try:
            importlib.import_module(name)
            return True
        except ImportError:
            pass
    return False


def normalize(image, alpha=False):
    """Return `image` as a C-contiguous uint8 HxWx3 array (HxWx4 with alpha).

    Grey images are expanded to RGB so every comparison sees the same layout.
    """
    image = np.asarray(image)
    if image.dtype != np.uint8:
        if image.dtype.kind == "f":
            image = np.rint(np.clip(image, 0.0, 1.0) * 255.0)
        image = np.clip(image, 0, 255).astype(np.uint8)
    if image.ndim == 2:
        image = image[:, :, None]
    if image.ndim != 3 or image.shape[2] not in (1, 2, 3, 4):
        raise ValueError("unsupported image shape %s" % (image.shape,))
    channels = image.shape[2]
    if channels <= 2:  # grey or grey+alpha
        rgb = np.repeat(image[:, :, :1], 3, axis=2)
        a = image[:, :, 1:2] if channels == 2 else None
    else:
        rgb = image[:, :, :3]
        a = image[:, :, 3:4] if channels == 4 else None
    if alpha:
        if a is None:
            a = np.full(rgb.shape[:2] + (1,), 255, np.uint8)
        rgb = np.concatenate([rgb, a], axis=2)
    return np.ascontiguousarray(rgb)


def load_png(path, alpha=False, backend=None):
    """Read a PNG as uint8 HxWx3 (HxWx4 if `alpha`).

    `backend` is "vtk" or "matplotlib"; by default VTK is used when it is
    importable (inside pvpython) so no extra package is needed there.
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError("no such image: %s" % path)
    backend = backend or ("vtk" if _vtk_available() else "matplotlib")
    readers = {"vtk": _read_vtk, "matplotlib": _read_matplotlib}
    return normalize(readers[backend](path), alpha=alpha)


def write_png(path, image):
    """Write an 8-bit grey/RGB/RGBA array as PNG with only zlib.

    A writer of our own keeps diff output and test fixtures independent of
    whichever imaging library happens to be installed.
    """
    image = np.asarray(image)
    if image.ndim == 2:
        image = image[:, :, None]
    image = np.ascontiguousarray(np.clip(image, 0, 255).astype(np.uint8))
    height, width, channels = image.shape
    color_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    # Each scanline is prefixed by filter type 0 (none).
    raw = np.concatenate(
        [np.zeros((height, 1), np.uint8), image.reshape(height, -1)], axis=1)

    def chunk(tag, data):
        body = tag + data
        return (struct.pack(">I", len(data)) + body
                + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
                + chunk(b"IDAT", zlib.compress(raw.tobytes(), 6))
                + chunk(b"IEND", b""))


def _as_image(image, alpha):
    if isinstance(image, (str, os.PathLike)):
        return load_png(image, alpha=alpha)
    return normalize(image, alpha=alpha)


# --------------------------------------------------------------------------
# Metrics
# --------------------------------------------------------------------------

def _luma(image):
    rgb = image[:, :, :3].astype(np.float64)
    return rgb @ np.array([0.299, 0.587, 0.114])  # ITU-R BT.601


def _gaussian_filter_valid(x, window):
    """Separable 'valid' convolution; avoids needing scipy."""
    n = len(window)
    rows = sum(w * x[i:x.shape[0] - n + 1 + i] for i, w in enumerate(window))
    return sum(w * rows[:, i:rows.shape[1] - n + 1 + i]
               for i, w in enumerate(window))


def ssim(a, b):
    """Mean SSIM of the luma of two images (Wang et al. 2004: 11x11 Gaussian
    window, sigma 1.5, K1=0.01, K2=0.03, L=255)."""
    x, y = _luma(normalize(a)), _luma(normalize(b))
    if x.shape != y.shape:
        raise ValueError("images differ in size")
    size = min(11, *x.shape)  # tiny images: shrink the window
    t = np.arange(size) - (size - 1) / 2.0
    window = np.exp(-t * t / (2 * 1.5 ** 2))
    window /= window.sum()
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    mu_x, mu_y = _gaussian_filter_valid(x, window), _gaussian_filter_valid(y, window)
    var_x = _gaussian_filter_valid(x * x, window) - mu_x ** 2
    var_y = _gaussian_filter_valid(y * y, window) - mu_y ** 2
    cov = _gaussian_filter_valid(x * y, window) - mu_x * mu_y
    s = ((2 * mu_x * mu_y + c1) * (2 * cov + c2)
         / ((mu_x ** 2 + mu_y ** 2 + c1) * (var_x + var_y + c2)))
    return float(s.mean())


def _shifted(padded, shift, dy, dx, shape):
    return padded[shift + dy:shift + dy + shape[0], shift + dx:shift + dx + shape[1]]


def abs_diff(test, baseline, shift=0):
    """Per-pixel, per-channel |test - baseline| as int16.

    With shift > 0 each test pixel is matched to the closest baseline pixel
    within +-shift pixels (like vtkImageDifference's AllowShift), so an edge
    that moved by a pixel after a driver change is not an error.  The baseline
    border is edge-replicated so the whole image stays comparable.
    """
    t, b = test.astype(np.int16), baseline.astype(np.int16)
    if shift <= 0:
        return np.abs(t - b)
    padded = np.pad(b, ((shift, shift), (shift, shift), (0, 0)), mode="edge")
    best, best_score = None, None
    for dy in range(-shift, shift + 1):
        for dx in range(-shift, shift + 1):
            d = np.abs(t - _shifted(padded, shift, dy, dx, t.shape))
            score = d.sum(axis=2)
            if best is None:
                best, best_score = d, score
            else:
                better = score < best_score
                best[better] = d[better]
                best_score = np.minimum(best_score, score)
    return best


def _best_shift_ssim(test, baseline, shift):
    if shift <= 0:
        return ssim(test, baseline)
    padded = np.pad(baseline, ((shift, shift), (shift, shift), (0, 0)), mode="edge")
    return max(ssim(test, _shifted(padded, shift, dy, dx, test.shape))
               for dy in range(-shift, shift + 1) for dx in range(-shift, shift + 1))


@dataclasses.dataclass
class Result:
    passed: bool
    rmse: float = float("nan")
    max_diff: int = 0
    bad_fraction: float = float("nan")
    ssim: float = float("nan")
    message: str = ""
    diff: np.ndarray = dataclasses.field(default=None, repr=False)  # HxWxC int16

    def __bool__(self):
        return self.passed


def compare(test, baseline, rmse_tol=RMSE_TOL, pixel_tol=PIXEL_TOL,
            max_bad_fraction=MAX_BAD_FRACTION, ssim_min=None, shift=0,
            alpha=False):
    """Compare two images (arrays or PNG paths).

    Passes when RMSE (0-255) <= rmse_tol, the fraction of pixels whose largest
    channel difference exceeds pixel_tol is <= max_bad_fraction and, if given,
    SSIM >= ssim_min.  A tolerance of None is not checked.  shift=1 enables the
    +-1 pixel shift-tolerant mode (SSIM then is the best over whole-image
    shifts).
    """
    t, b = _as_image(test, alpha), _as_image(baseline, alpha)
    if t.shape != b.shape:
        return Result(False, message="FAIL: image size %dx%d differs from baseline %dx%d"
                      % (t.shape[1], t.shape[0], b.shape[1], b.shape[0]))
    if shift and min(t.shape[:2]) <= 2 * shift:
        raise ValueError("image too small for shift %d" % shift)
    d = abs_diff(t, b, shift)
    rmse = float(np.sqrt(np.mean(d.astype(np.float64) ** 2)))
    max_diff = int(d.max())
    per_pixel = d.max(axis=2)
    bad_fraction = float(np.mean(per_pixel > (pixel_tol if pixel_tol is not None else 0)))
    s = _best_shift_ssim(t, b, shift)

    failures = []
    if rmse_tol is not None and rmse > rmse_tol:
        failures.append("rmse %.3f > %g" % (rmse, rmse_tol))
    if max_bad_fraction is not None and bad_fraction > max_bad_fraction:
        failures.append("%.4f%% of pixels differ by > %s (allowed %.4f%%)"
                        % (100 * bad_fraction, pixel_tol, 100 * max_bad_fraction))
    if ssim_min is not None and s < ssim_min:
        failures.append("ssim %.4f < %g" % (s, ssim_min))
    figures = ("rmse %.3f, max diff %d, bad pixels %.4f%% (> %s), ssim %.4f%s"
               % (rmse, max_diff, 100 * bad_fraction, pixel_tol, s,
                  ", shift +-%d" % shift if shift else ""))
    message = ("FAIL: " + "; ".join(failures) + " [" + figures + "]") if failures \
        else "PASS: " + figures
    return Result(not failures, rmse, max_diff, bad_fraction, s, message, d)


def diff_image(result, pixel_tol=PIXEL_TOL):
    """RGB visualisation of a Result: differences stretched to full range
    (small ones would be invisible otherwise), pixels over pixel_tol in red."""
    d = result.diff[:, :, :3].astype(np.float64)
    out = d * (255.0 / max(float(d.max()), 1.0))
    out[d.max(axis=2) > pixel_tol] = (255, 0, 0)
    return out.astype(np.uint8)


def image_stats(image, background=None, tol=8):
    """Sanity figures for "the picture is not empty" checks.

    background defaults to the most common colour on the image border.
    Returns dict(foreground_fraction, mean_color, background).
    """
    img = _as_image(image, alpha=False)
    if background is None:
        border = np.concatenate([img[0], img[-1], img[:, 0], img[:, -1]])
        colours, counts = np.unique(border, axis=0, return_counts=True)
        background = colours[counts.argmax()]
    background = np.asarray(background, np.int16)[:3]
    fg = np.abs(img.astype(np.int16) - background).max(axis=2) > tol
    return {
        "foreground_fraction": float(fg.mean()),
        "mean_color": tuple(float(c) for c in img.reshape(-1, 3).mean(axis=0)),
        "background": tuple(int(c) for c in background),
    }


# --------------------------------------------------------------------------
# Test helpers
# --------------------------------------------------------------------------

def wrong_pictures(reference):
    """Plausible wrong renderings of a reference picture, for negative
    controls: a threshold must reject every one of them. The foreground
    (what differs from the border's colour) 10% darker, the picture
    mirrored, background only, shifted by 3 pixels, flat (every
    foreground pixel the mean foreground colour, i.e. no shading) and half
    the tiles missing (the right half background, as when the tiles of
    half the ranks never arrive)."""
    img = _as_image(reference, alpha=False).astype(np.float64)
    stats = image_stats(img.astype(np.uint8))
    background = np.asarray(stats["background"], np.float64)
    fg = np.abs(img - background).max(axis=2) > 8
    flat, darker, half = img.copy(), img.copy(), img.copy()
    half[:, img.shape[1] // 2:] = background
    if fg.any():
        flat[fg] = img[fg].mean(axis=0)
        darker[fg] *= 0.9
    pictures = {
        "10% darker": darker,
        "mirrored": img[:, ::-1],
        "background only": np.broadcast_to(background, img.shape),
        "shifted by 3 pixels": np.roll(img, 3, axis=1),
        "flat": flat,
        "half the tiles missing": half,
    }
    return {k: np.clip(v, 0, 255).astype(np.uint8) for k, v in pictures.items()}


def assert_rejects_wrong_pictures(baseline_png, **tols):
    """Raises AssertionError if a plausible wrong picture of the baseline
    (a PNG path or an image array) passes these tolerances; returns
    {what: message} of the rejections."""
    rejected = {}
    for what, picture in wrong_pictures(_as_image(baseline_png, alpha=False)).items():
        result = compare(picture, baseline_png, **tols)
        if result.passed:
            raise AssertionError("the %s picture passes the tolerance: %s" % (what, result.message))
        rejected[what] = result.message
    return rejected


def default_diff_path(test_png):
    root, _ = os.path.splitext(os.fspath(test_png))
    return root + ".diff.png"


def check(test_png, baseline_png, diff_png=None, **tols):
    """compare() two PNG files, honouring RAYSUITE_UPDATE_BASELINES=1 and
    writing a diff image (default: <test>.diff.png) when they do not match."""
    test_png, baseline_png = os.fspath(test_png), os.fspath(baseline_png)
    if os.environ.get(UPDATE_ENV) == "1":
        if os.path.dirname(baseline_png):
            os.makedirs(os.path.dirname(baseline_png), exist_ok=True)
        shutil.copyfile(test_png, baseline_png)
        return Result(True, message="PASS: baseline %s updated from %s (%s=1)"
                      % (baseline_png, test_png, UPDATE_ENV))
    if not os.path.isfile(baseline_png):
        return Result(False, message="FAIL: no baseline %s (run with %s=1 to create it)"
                      % (baseline_png, UPDATE_ENV))
    result = compare(test_png, baseline_png, **tols)
    if not result.passed and result.diff is not None:
        diff_png = diff_png or default_diff_path(test_png)
        write_png(diff_png, diff_image(result, tols.get("pixel_tol", PIXEL_TOL) or 0))
        result.message += "; diff image: %s" % diff_png
    return result


def assert_image_matches(test_png, baseline_png, diff_png=None, **tols):
    """Raise AssertionError (with the figures) unless test_png matches."""
    result = check(test_png, baseline_png, diff_png, **tols)
    if not result.passed:
        raise AssertionError("%s vs %s: %s" % (test_png, baseline_png, result.message))
    return result


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("test")
    p.add_argument("baseline")
    p.add_argument("--threshold", type=float, default=RMSE_TOL,
                   help="max RMSE on the 0-255 scale (default %(default)s)")
    p.add_argument("--pixel-tol", type=int, default=PIXEL_TOL,
                   help="per-pixel difference that counts as bad (default %(default)s)")
    p.add_argument("--max-bad-fraction", type=float, default=MAX_BAD_FRACTION,
                   help="allowed fraction of bad pixels (default %(default)s)")
    p.add_argument("--ssim-min", type=float, default=None)
    p.add_argument("--shift", type=int, default=0,
                   help="tolerate shifts of up to this many pixels (e.g. 1)")
    p.add_argument("--alpha", action="store_true", help="compare the alpha channel too")
    p.add_argument("--diff", help="diff PNG path on failure (default <test>.diff.png)")
    a = p.parse_args(argv)
    try:
        result = check(a.test, a.baseline, a.diff, rmse_tol=a.threshold,
                       pixel_tol=a.pixel_tol, max_bad_fraction=a.max_bad_fraction,
                       ssim_min=a.ssim_min, shift=a.shift, alpha=a.alpha)
    except (OSError, ValueError) as e:
        print("FAIL: %s" % e)
        return 1
    print(result.message)
    return 0 if result.passed else 1


if __name__ == "__main__":
    sys.exit(main())
