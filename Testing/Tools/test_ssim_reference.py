#!/usr/bin/env python3
"""SSIM of compare_images.py against the definition and against the C++ one.

    python3 test_ssim_reference.py [PATH/TO/raysuite_image_quality]   (exit 0 = ok)

compare_images.ssim is held against (1) values computed by hand from Wang
et al. 2004 on pictures where the equations reduce to a number, (2) a plain
implementation here that sums each 11x11 window with explicit 2-D Gaussian
weights (sigma 1.5) and takes variances as weighted squared deviations, and
(3) raysuite::video::Ssim (C++, through the raysuite_image_quality tool built
from Testing/Core/ImageQualityTool.cpp) on the same pairs. The C++ part is
skipped when no tool path is given (RAYSUITE_IMAGE_QUALITY also names it).
"""

import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare_images  # noqa: E402

TOOL = os.environ.get("RAYSUITE_IMAGE_QUALITY")
C1, C2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2


def plain_ssim(a, b):
    """Mean SSIM of the BT.601 luma over every 11x11 window that fits."""
    def luma(img):
        img = img.astype(np.float64)
        return 0.299 * img[:, :, 0] + 0.587 * img[:, :, 1] + 0.114 * img[:, :, 2]
    x, y = luma(a), luma(b)
    g = [math.exp(-((i - 5) ** 2) / (2 * 1.5 ** 2)) for i in range(11)]
    s = sum(g)
    w = [[g[i] * g[j] / (s * s) for i in range(11)] for j in range(11)]
    total, windows = 0.0, 0
    for y0 in range(x.shape[0] - 10):
        for x0 in range(x.shape[1] - 10):
            mx = sum(w[j][i] * x[y0 + j, x0 + i] for j in range(11) for i in range(11))
            my = sum(w[j][i] * y[y0 + j, x0 + i] for j in range(11) for i in range(11))
            vx = sum(w[j][i] * (x[y0 + j, x0 + i] - mx) ** 2 for j in range(11) for i in range(11))
            vy = sum(w[j][i] * (y[y0 + j, x0 + i] - my) ** 2 for j in range(11) for i in range(11))
            cxy = sum(w[j][i] * (x[y0 + j, x0 + i] - mx) * (y[y0 + j, x0 + i] - my)
                      for j in range(11) for i in range(11))
            total += (2 * mx * my + C1) * (2 * cxy + C2) / ((mx * mx + my * my + C1) * (vx + vy + C2))
            windows += 1
    return total / windows


def pairs():
    """Fixed picture pairs (RGB uint8): name, a, b."""
    rng = np.random.default_rng(1)
    noise = rng.integers(0, 256, (17, 23, 3), dtype=np.uint8)
    noisy = np.clip(noise.astype(int) + rng.integers(-12, 13, noise.shape), 0, 255).astype(np.uint8)
    yy, xx = np.mgrid[0:24, 0:31]
    ramp = np.stack([(xx * 8) % 256, (yy * 10) % 256, ((xx + yy) * 4) % 256], axis=2).astype(np.uint8)
    blurred = ramp.copy()
    blurred[:, 1:] = ((ramp[:, 1:].astype(int) + ramp[:, :-1]) // 2).astype(np.uint8)
    other = rng.integers(0, 256, (17, 23, 3), dtype=np.uint8)
    return [("noise + noise", noise, noisy), ("ramp blurred", ramp, blurred),
            ("two noises", noise, other), ("ramp against itself shifted", ramp, np.roll(ramp, 1, axis=1)),
            ("flat 100 against 120", np.full((13, 16, 3), 100, np.uint8), np.full((13, 16, 3), 120, np.uint8))]


def cxx_ssim(a, b):
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for k, img in enumerate((a, b)):
            rgba = np.concatenate([img, np.full(img.shape[:2] + (1,), 255, np.uint8)], axis=2)
            paths.append(os.path.join(tmp, "%d.rgba" % k))
            rgba.tofile(paths[-1])
        out = subprocess.run([TOOL] + paths + [str(a.shape[1]), str(a.shape[0])],
                             capture_output=True, text=True, check=True).stdout.split()
        return float(out[0]), float(out[1])


class SsimReferenceTest(unittest.TestCase):
    def test_hand_computed_values(self):
        # Flat grey 100 against flat 120: sigma = 0 in every window, so
        # SSIM = (2 p q + C1) / (p^2 + q^2 + C1) = 24006.5025 / 24406.5025.
        a = np.full((13, 16, 3), 100, np.uint8)
        b = np.full((13, 16, 3), 120, np.uint8)
        hand = 24006.5025 / 24406.5025
        self.assertAlmostEqual(plain_ssim(a, b), hand, delta=1e-12)
        self.assertAlmostEqual(compare_images.ssim(a, b), hand, delta=1e-9)
        self.assertEqual(compare_images.ssim(a, a), 1.0)
        # b = a + 20 everywhere on a picture with structure: per window the
        # structure terms are 1 (same deviations) and only the luminance
        # term (2 mx (mx + 20) + C1) / (mx^2 + (mx + 20)^2 + C1) is left.
        rng = np.random.default_rng(3)
        c = rng.integers(0, 200, (12, 12, 3), dtype=np.uint8)
        grey = np.repeat(c[:, :, :1], 3, axis=2)
        mx = plain_ssim_window_mean(grey)
        hand = (2 * mx * (mx + 20) + C1) / (mx * mx + (mx + 20) ** 2 + C1)
        self.assertAlmostEqual(compare_images.ssim(grey, grey + 20), float(np.mean(hand)), delta=1e-9)

    def test_against_the_plain_definition(self):
        worst = 0.0
        for name, a, b in pairs():
            with self.subTest(pair=name):
                plain, ours = plain_ssim(a, b), compare_images.ssim(a, b)
                worst = max(worst, abs(plain - ours))
                self.assertAlmostEqual(ours, plain, delta=1e-9)
        print("python SSIM against the plain definition: largest difference %.3g" % worst)
        # Negative control: a picture and its mirror image are not the pair.
        _, a, b = pairs()[0]
        self.assertGreater(abs(compare_images.ssim(a, b[:, ::-1]) - plain_ssim(a, b)), 1e-2)

    def test_against_scikit_image(self):
        """Pinned to an external implementation: scikit-image's
        structural_similarity with Wang et al.'s setup (Gaussian weights,
        sigma 1.5 over 11x11, population variances, data range 255) on the
        same BT.601 luma, and its PSNR on the RGB values. python3-skimage is
        one of the packages ./raysuite.sh installs: without it this fails."""
        from skimage.metrics import peak_signal_noise_ratio, structural_similarity
        worst = 0.0
        for name, a, b in pairs():
            with self.subTest(pair=name):
                x, y = (0.299 * i[:, :, 0] + 0.587 * i[:, :, 1] + 0.114 * i[:, :, 2]
                        for i in (a.astype(np.float64), b.astype(np.float64)))
                reference = structural_similarity(x, y, gaussian_weights=True, sigma=1.5,
                                                  use_sample_covariance=False, data_range=255)
                ours = compare_images.ssim(a, b)
                worst = max(worst, abs(ours - reference))
                self.assertAlmostEqual(ours, reference, delta=1e-9)
                if TOOL:
                    cxx, psnr = cxx_ssim(a, b)
                    self.assertAlmostEqual(cxx, reference, delta=2e-5)
                    self.assertAlmostEqual(psnr, peak_signal_noise_ratio(a, b, data_range=255), delta=1e-9)
        print("python SSIM against scikit-image: largest difference %.3g" % worst)
        # Negative control: scikit-image's own default (a 7x7 uniform window,
        # sample variances) is a different SSIM, and the pin tells them apart
        # (0.967 against 0.998 on the shifted ramp).
        _, a, b = pairs()[3]
        x, y = (0.299 * i[:, :, 0] + 0.587 * i[:, :, 1] + 0.114 * i[:, :, 2]
                for i in (a.astype(np.float64), b.astype(np.float64)))
        self.assertGreater(abs(structural_similarity(x, y, data_range=255) - compare_images.ssim(a, b)), 1e-2)

    def test_cxx_and_python_agree(self):
        if not TOOL:
            self.skipTest("no raysuite_image_quality tool given")
        worst = 0.0
        for name, a, b in pairs():
            with self.subTest(pair=name):
                cxx, psnr = cxx_ssim(a, b)
                ours = compare_images.ssim(a, b)
                worst = max(worst, abs(cxx - ours))
                # Measured 5.1e-6 on the flat pair (the C++ float maps' E[x^2] - mu^2),
                # 1.5e-7 on the others; the issue asks 1e-4.
                self.assertAlmostEqual(cxx, ours, delta=2e-5)
                mse = np.mean((a.astype(float) - b.astype(float)) ** 2)
                self.assertAlmostEqual(psnr, 10 * math.log10(255 ** 2 / mse), delta=1e-9)
        print("C++ against python SSIM: largest difference %.3g" % worst)
        # Negative control: the C++ SSIM of a wrong pair (the second picture
        # mirrored) is not within the agreement bound of the right pair's.
        for name, a, b in pairs()[:2]:
            wrong, _ = cxx_ssim(a, np.ascontiguousarray(b[:, ::-1]))
            self.assertGreater(abs(wrong - compare_images.ssim(a, b)), 100 * 2e-5, name)


def plain_ssim_window_mean(img):
    """Per-window Gaussian mean of the luma (for the hand value above)."""
    x = 0.299 * img[:, :, 0] + 0.587 * img[:, :, 1] + 0.114 * img[:, :, 2]
    g = np.exp(-((np.arange(11) - 5) ** 2) / (2 * 1.5 ** 2))
    w = np.outer(g, g) / g.sum() ** 2
    return np.array([[np.sum(w * x[j:j + 11, i:i + 11]) for i in range(x.shape[1] - 10)]
                     for j in range(x.shape[0] - 10)])


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        TOOL = sys.argv.pop(1)
    unittest.main()
