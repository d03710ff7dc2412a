#!/usr/bin/env python3
"""Self-test of compare_images.py: python3 test_compare_images.py (exit 0 = ok)."""

import os
import subprocess
import sys
import tempfile
import unittest
from unittest import mock

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare_images as ci  # noqa: E402

# Under pvpython sys.executable names a binary that does not exist; the
# system interpreter is the one with numpy (a python3 on PATH may not be).
PYTHON = sys.executable if os.path.isfile(sys.executable) else "/usr/bin/python3"


def scene(h=48, w=64):
    """A picture with edges and smooth regions, like a small rendering."""
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 3), np.uint8)
    img[..., 0] = (xx * 255 // (w - 1)).astype(np.uint8)
    img[..., 1] = (yy * 255 // (h - 1)).astype(np.uint8)
    disc = (yy - h / 2) ** 2 + (xx - w / 2) ** 2 < (h / 3) ** 2
    img[disc] = (240, 240, 30)
    img[5:10, 5:50] = (10, 10, 200)
    return img


class CompareImagesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.img = scene()

    def tearDown(self):
        self.tmp.cleanup()

    def png(self, name, image):
        path = os.path.join(self.dir, name)
        ci.write_png(path, image)
        return path

    def test_roundtrip_all_backends(self):
        rgba = np.dstack([self.img, np.full(self.img.shape[:2], 128, np.uint8)])
        path = self.png("rgba.png", rgba)
        grey = self.png("grey.png", self.img[..., 1])
        backends = ["matplotlib"] + (["vtk"] if ci._vtk_available() else [])
        for backend in backends:
            with self.subTest(backend=backend):
                np.testing.assert_array_equal(ci.load_png(path, backend=backend), self.img)
                loaded = ci.load_png(path, alpha=True, backend=backend)
                self.assertEqual(loaded.shape, (48, 64, 4))
                self.assertEqual(loaded.dtype, np.uint8)
                np.testing.assert_array_equal(loaded, rgba)
                g = ci.load_png(grey, backend=backend)
                np.testing.assert_array_equal(g, np.repeat(self.img[..., 1:2], 3, axis=2))

    def test_identical(self):
        r = ci.compare(self.png("a.png", self.img), self.png("b.png", self.img))
        self.assertTrue(r.passed, r.message)
        self.assertEqual(r.rmse, 0.0)
        self.assertEqual(r.max_diff, 0)
        self.assertEqual(r.bad_fraction, 0.0)
        self.assertAlmostEqual(r.ssim, 1.0, places=12)

    def test_wrong_pictures_differ_and_are_rejected(self):
        base = self.png("base.png", self.img)
        wrong = ci.wrong_pictures(self.img)
        self.assertEqual(set(wrong), {"10% darker", "mirrored", "background only", "shifted by 3 pixels", "flat",
                                       "half the tiles missing"})
        for what, picture in wrong.items():
            self.assertEqual(picture.shape, self.img.shape[:2] + (3,), what)
            self.assertFalse(ci.compare(picture, base, rmse_tol=1.0).passed, what)
        # A tolerance loose enough to pass them is reported.
        with self.assertRaises(AssertionError):
            ci.assert_rejects_wrong_pictures(base, rmse_tol=200.0, pixel_tol=255, max_bad_fraction=1.0)
        self.assertEqual(len(ci.assert_rejects_wrong_pictures(base, rmse_tol=1.0)), 6)
        # An array works as the baseline too.
        self.assertEqual(len(ci.assert_rejects_wrong_pictures(self.img, rmse_tol=1.0)), 6)

    def test_noise_within_tolerance(self):
        rng = np.random.default_rng(1)
        noisy = np.clip(self.img.astype(int) + rng.integers(-3, 4, self.img.shape), 0, 255)
        r = ci.compare(noisy, self.img, ssim_min=0.9)
        self.assertTrue(r.passed, r.message)
        self.assertGreater(r.rmse, 0.5)
        self.assertLessEqual(r.max_diff, 3)

    def test_shift_by_one(self):
        # Move the picture right by one pixel, repeating the first column (no wrap).
        shifted = np.concatenate([self.img[:, :1], self.img[:, :-1]], axis=1)
        self.assertFalse(ci.compare(shifted, self.img).passed)
        r = ci.compare(shifted, self.img, shift=1)
        self.assertTrue(r.passed, r.message)
        self.assertIn("shift", r.message)
        self.assertFalse(ci.compare(np.concatenate([self.img[:3], self.img[:-3]], axis=0), self.img, shift=1).passed)

    def test_different_image_fails(self):
        other = 255 - self.img
        r = ci.compare(other, self.img)
        self.assertFalse(r.passed)
        self.assertIn("rmse", r.message)
        self.assertLess(r.ssim, 0.5)
        # A small object missing from the picture: RMSE stays low, bad pixels catch it.
        patched = self.img.copy()
        patched[20:24, 2:6] = 0
        r = ci.compare(patched, self.img, rmse_tol=None)
        self.assertFalse(r.passed)
        self.assertIn("pixels differ", r.message)

    def test_size_mismatch(self):
        r = ci.compare(self.img[:, :60], self.img)
        self.assertFalse(r.passed)
        self.assertIn("60x48", r.message)
        self.assertIn("64x48", r.message)

    def test_assert_writes_diff(self):
        base = self.png("base.png", self.img)
        good = self.png("good.png", self.img)
        bad = self.png("bad.png", 255 - self.img)
        ci.assert_image_matches(good, base)
        with self.assertRaises(AssertionError) as cm:
            ci.assert_image_matches(bad, base, pixel_tol=10)
        self.assertIn("rmse", str(cm.exception))
        diff = os.path.join(self.dir, "bad.diff.png")
        self.assertTrue(os.path.isfile(diff))
        self.assertEqual(ci.load_png(diff).shape, self.img.shape)
        with self.assertRaises(AssertionError) as cm:
            ci.assert_image_matches(good, os.path.join(self.dir, "missing.png"))
        self.assertIn(ci.UPDATE_ENV, str(cm.exception))

    def test_update_baselines(self):
        test = self.png("t.png", 255 - self.img)
        base = os.path.join(self.dir, "sub", "baseline.png")
        with mock.patch.dict(os.environ, {ci.UPDATE_ENV: "1"}):
            self.assertTrue(ci.assert_image_matches(test, base).passed)
        np.testing.assert_array_equal(ci.load_png(base), 255 - self.img)

    def test_image_stats(self):
        empty = np.full((20, 30, 3), 76, np.uint8)
        self.assertEqual(ci.image_stats(empty)["foreground_fraction"], 0.0)
        empty[5:15, 10:20] = (255, 0, 0)
        stats = ci.image_stats(empty)
        self.assertAlmostEqual(stats["foreground_fraction"], 100 / 600)
        self.assertEqual(stats["background"], (76, 76, 76))
        self.assertEqual(len(stats["mean_color"]), 3)

    def test_cli(self):
        base = self.png("base.png", self.img)
        bad = self.png("bad.png", 255 - self.img)
        cli = [PYTHON, os.path.join(HERE, "compare_images.py")]
        ok = subprocess.run(cli + [base, base], capture_output=True, text=True)
        self.assertEqual(ok.returncode, 0, ok.stdout + ok.stderr)
        self.assertIn("PASS", ok.stdout)
        diff = os.path.join(self.dir, "d.png")
        fail = subprocess.run(cli + [bad, base, "--threshold", "5", "--diff", diff],
                              capture_output=True, text=True)
        self.assertEqual(fail.returncode, 1)
        self.assertIn("FAIL", fail.stdout)
        self.assertTrue(os.path.isfile(diff))


if __name__ == "__main__":
    unittest.main()
