"""Image helpers (sRGB, PNG, PFM) against formulas and independent
decoders, and the same API without numpy."""
import json

import numpy as np
import pytest

import whitted
from conftest import read_pfm, read_png_rgb8, run_python


def srgb8_formula(x):
    """IEC 61966-2-1 encoding, clamped, rounded to 8 bits."""
    x = min(max(float(x), 0.0), 1.0)
    v = 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055
    return int(v * 255 + 0.5)


def test_srgb8_matches_formula():
    vals = np.array([[[0.0, 0.001, 0.0031308], [0.02, 0.18, 0.5]],
                     [[0.9, 1.0, 1.5], [-0.25, 0.7353569, 0.2140411]]], np.float32)
    out = whitted.to_srgb8(vals)
    assert out.dtype == np.uint8 and out.shape == (2, 2, 3)
    want = np.array([[[srgb8_formula(v) for v in px] for px in row] for row in vals])
    assert np.abs(out.astype(int) - want).max() <= 1   # float vs double rounding at .5
    assert out[1, 0, 2] == 255 and out[1, 1, 0] == 0 and out[0, 0, 0] == 0


def test_png_and_pfm_round_trip(tmp_path):
    img = whitted.Scene.builtin("default").render(40, 30)
    img.save(tmp_path / "a.png")
    img.save(tmp_path / "a.pfm")
    assert np.array_equal(read_png_rgb8(tmp_path / "a.png"), img.srgb8())
    assert np.array_equal(read_pfm(tmp_path / "a.pfm"), img)
    # Any (H, W, 3) array works, e.g. a slice (copied to contiguous).
    whitted.save_image(img[::2, ::2], str(tmp_path / "b.pfm"))
    assert np.array_equal(read_pfm(tmp_path / "b.pfm"), img[::2, ::2])


def test_result_is_an_ndarray_subclass_with_stats():
    img = whitted.Scene.builtin().render(16, 12)
    assert isinstance(img, np.ndarray) and isinstance(img, whitted.RenderedImage)
    assert img.stats.eye_rays == 16 * 12
    assert (img.width, img.height) == (16, 12)
    assert img[2:4].stats is img.stats


NO_NUMPY = r"""
import sys, json
sys.modules["numpy"] = None          # import numpy now raises ImportError
import whitted
assert not whitted.HAVE_NUMPY
s = whitted.Scene.builtin("default")
img = s.render(24, 16, threads=2)
assert isinstance(img, whitted.PlainImage) and img.shape == (16, 24, 3)
img.save(sys.argv[1])
h = s.intersect([(0, 1, 10), (0, 100, 0)], [(0, 0, -1), (0, 1, 0)])
print(json.dumps({"pixels": list(img.pixels), "srgb": list(img.srgb8()),
                  "eye_rays": img.stats.eye_rays, "object": list(h.object), "t": h.t[0],
                  "pick": s.pick(12, 8, width=24, height=16).object,
                  "p00": list(img.pixel(0, 0))}))
"""


def test_without_numpy_same_results(tmp_path):
    out = tmp_path / "plain.pfm"
    r = run_python(NO_NUMPY.replace("sys.argv[1]", repr(str(out))))
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    s = whitted.Scene.builtin("default")
    ref = s.render(24, 16, threads=1)
    assert np.array_equal(np.array(got["pixels"], np.float32).reshape(16, 24, 3), ref)
    assert np.array_equal(np.array(got["srgb"], np.uint8).reshape(16, 24, 3), ref.srgb8())
    assert np.array_equal(read_pfm(out), ref)
    assert got["p00"] == pytest.approx(list(ref[0, 0]))
    assert got["eye_rays"] == 24 * 16
    h = s.intersect([(0, 1, 10), (0, 100, 0)], [(0, 0, -1), (0, 1, 0)])
    assert got["object"] == list(h.object) and got["t"] == pytest.approx(float(h.t[0]))
    assert got["pick"] == s.pick(12, 8, width=24, height=16).object
