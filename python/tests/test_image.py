"""Image helpers (sRGB, PNG, PFM) against formulas and independent
decoders; the Image wrapper; what image inputs are accepted."""

import numpy as np
import pytest

import whitted
from conftest import read_pfm, read_png_rgb8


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


def test_image_wraps_an_array_and_carries_stats():
    img = whitted.Scene.builtin().render(16, 12)
    # Not an ndarray subclass (help() and dir() stay short), but numpy
    # takes it: np.asarray gives its pixels without a copy.
    assert not isinstance(img, np.ndarray)
    assert np.asarray(img) is img.pixels
    assert img.pixels.shape == (12, 16, 3) and img.pixels.dtype == np.float32
    assert (img.shape, img.dtype, img.width, img.height) == ((12, 16, 3), np.float32, 16, 12)
    assert img.stats.eye_rays == 16 * 12
    assert np.array_equal(img[2:4], img.pixels[2:4])
    assert np.asarray(img, dtype=np.float64).dtype == np.float64
    assert "16x12" in repr(img) and "192 eye rays" in repr(img)
    assert len([n for n in dir(img) if not n.startswith("_")]) < 20


def test_repr_png_is_the_png_file(tmp_path):
    img = whitted.Scene.builtin().render(20, 10)
    data = img._repr_png_()
    p = tmp_path / "r.png"
    p.write_bytes(data)
    assert np.array_equal(read_png_rgb8(p), img.srgb8())


def test_uint8_is_read_as_srgb_and_round_trips(tmp_path):
    # Every 8-bit value, saved as PNG and read back with an independent
    # decoder: unchanged (uint8 means 8-bit sRGB, not linear 0..255).
    v = np.arange(256, dtype=np.uint8)
    img8 = np.stack([v, v[::-1], (v * 7).astype(np.uint8)], axis=-1).reshape(16, 16, 3)
    whitted.save_image(img8, tmp_path / "u8.png")
    assert np.array_equal(read_png_rgb8(tmp_path / "u8.png"), img8)
    assert np.array_equal(whitted.to_srgb8(img8), img8)
    # As PFM it is the linear value the formula decodes.
    whitted.save_image(img8, tmp_path / "u8.pfm")
    c = img8.astype(np.float64) / 255
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    assert np.allclose(read_pfm(tmp_path / "u8.pfm"), lin, atol=1e-6)


def test_image_inputs_are_checked(tmp_path):
    grey = np.linspace(0, 1, 12, dtype=np.float64).reshape(3, 4)
    whitted.save_image(grey, tmp_path / "g.pfm")          # (H, W): grey, float64 converted
    assert np.array_equal(read_pfm(tmp_path / "g.pfm"),
                          np.repeat(grey.astype(np.float32)[:, :, None], 3, axis=2))
    with pytest.raises(TypeError, match="uint16 pixels have no agreed scale"):
        whitted.save_image(np.zeros((4, 4, 3), np.uint16), tmp_path / "x.png")
    with pytest.raises(TypeError, match="bool"):
        whitted.save_image(np.zeros((4, 4, 3), bool), tmp_path / "x.png")
    with pytest.raises(ValueError, match=r"\(H, W, 3\).*got \(4, 4, 4\) \(drop alpha"):
        whitted.save_image(np.zeros((4, 4, 4), np.float32), tmp_path / "x.png")
    with pytest.raises(ValueError, match=r"got \(2, 3, 3, 3\)"):
        whitted.to_srgb8(np.zeros((2, 3, 3, 3)))
    with pytest.raises(ValueError, match="empty image"):
        whitted.save_image(np.zeros((0, 4, 3)), tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_jupyter_shows_images_and_scenes(tmp_path):
    # What a notebook cell does with a value: IPython's display formatter.
    formatters = pytest.importorskip("IPython.core.formatters")
    scene = whitted.Scene.builtin("default")
    img = scene.render(24, 16)
    data, _ = formatters.DisplayFormatter().format(img)
    assert data["image/png"][:8] == b"\x89PNG\r\n\x1a\n"
    p = tmp_path / "cell.png"
    p.write_bytes(data["image/png"])
    assert np.array_equal(read_png_rgb8(p), img.srgb8())
    assert data["text/plain"] == repr(img)
    data, _ = formatters.DisplayFormatter().format(scene)
    assert data["text/plain"].startswith("<whitted.Scene 'default': 3 spheres, 1 plane")
