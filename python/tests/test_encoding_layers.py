"""Colour encoding, 16 bits, EXR and layers through the binding (issue 21).
Expectations from formulas (the SPD sky's codes, round(255 v)), from
rt_pick for the layers, and from the OpenEXR library reading back."""
import os

import numpy as np
import pytest

import whitted
from conftest import read_png_rgb8, scenes_dir


def tetra(spd=True):
    return whitted.Scene.from_nff(os.path.join(scenes_dir(), "spd", "sizes", "tetra1.nff"), spd=spd)


def test_nff_images_save_as_the_file_says(tmp_path):
    img = tetra().render(64, 64, threads=1)
    assert img.encoding == "linear"
    img.save(str(tmp_path / "t.png"))
    px = read_png_rgb8(str(tmp_path / "t.png")).reshape(-1, 3)
    vals, counts = np.unique(px, axis=0, return_counts=True)
    assert tuple(vals[counts.argmax()]) == (20, 92, 192)       # b 0.078 0.361 0.753
    srgb = whitted.to_8bit(img, "srgb").reshape(-1, 3)
    vals, counts = np.unique(srgb, axis=0, return_counts=True)
    assert tuple(vals[counts.argmax()]) == (79, 162, 225)
    lin = whitted.to_8bit(img, "linear")
    want = np.floor(np.clip(img, 0, 1).astype(np.float64) * 255 + 0.5).astype(np.uint8)
    assert np.array_equal(lin, want)
    with pytest.raises(ValueError):
        whitted.to_8bit(img, "gamma")


def test_builtin_scenes_stay_srgb(tmp_path):
    s = whitted.Scene.builtin("default")
    img = s.render(32, 24, threads=1)
    assert img.encoding == "srgb"
    img.save(str(tmp_path / "d.png"))
    assert np.array_equal(read_png_rgb8(str(tmp_path / "d.png")), whitted.to_srgb8(img))
    img.save(str(tmp_path / "l.png"), encoding="linear")
    assert np.array_equal(read_png_rgb8(str(tmp_path / "l.png")), whitted.to_8bit(img, "linear"))


def test_16_bits_and_bad_options(tmp_path):
    img = whitted.Scene.builtin("default").render(16, 12, threads=1)
    img.save(str(tmp_path / "a.ppm"), bits=16, encoding="linear")
    data = open(str(tmp_path / "a.ppm"), "rb").read()
    assert data.startswith(b"P6\n16 12\n65535\n")
    codes = np.frombuffer(data[len(b"P6\n16 12\n65535\n"):], ">u2").reshape(12, 16, 3)
    want = np.floor(np.clip(img, 0, 1).astype(np.float64) * 65535 + 0.5)
    assert np.abs(codes - want).max() <= 1
    with pytest.raises(ValueError, match="16 bits is for"):
        img.save(str(tmp_path / "a.pfm"), bits=16)
    with pytest.raises(ValueError):
        img.save(str(tmp_path / "a.png"), bits=12)
    with pytest.raises(ValueError, match="need an .exr"):
        img.save(str(tmp_path / "a.png"), layers={"depth": np.zeros((12, 16), np.float32)})
    assert not (tmp_path / "a.png").exists()


def test_layers_match_pick():
    s = whitted.Scene.builtin("default")
    lay = s.layers(40, 30)
    assert lay["depth"].shape == (30, 40) and lay["normal"].shape == (30, 40, 3)
    for y in range(0, 30, 3):
        for x in range(0, 40, 3):
            h = s.pick(x, y, 40, 30)
            if h is None:
                assert np.isinf(lay["depth"][y, x]) and lay["object"][y, x] == -1
            else:
                assert lay["depth"][y, x] == np.float32(h.t)
                assert lay["object"][y, x] == h.object


@pytest.mark.skipif(not whitted.exr_available(), reason="built without OpenEXR")
def test_exr_round_trip_with_layers(tmp_path):
    s = whitted.Scene.builtin("default")
    img = s.render(32, 24, threads=1)
    lay = s.layers(32, 24)
    p = str(tmp_path / "x.exr")
    img.save(p, layers=lay)
    for i, c in enumerate("RGB"):
        assert np.array_equal(whitted.read_exr_channel(p, c), img[:, :, i])
    assert np.array_equal(whitted.read_exr_channel(p, "Z"), lay["depth"])
    for i, c in enumerate(("N.X", "N.Y", "N.Z")):
        assert np.array_equal(whitted.read_exr_channel(p, c), lay["normal"][:, :, i])
    assert np.array_equal(whitted.read_exr_channel(p, "id"), lay["object"].astype(np.float32))


def test_bounds():
    s = whitted.Scene.builtin("default")
    lo, hi = s.bounds()
    assert all(a < b for a, b in zip(lo, hi))


def test_orthographic_camera():
    s = whitted.Scene()
    m = s.add_material(0.5)
    s.add_sphere((0, 0, 0), 1.0, m)
    for z in (5.0, 50.0):
        cam = whitted.Camera(eye=(0, 0, z), projection="ortho", ortho_height=4.0)
        h = s.pick(29, 20, 41, 41, camera=cam)          # x = 0.9 on a 0.1 pitch
        assert h is not None and abs(h.t - (z - 0.19 ** 0.5)) < 1e-4
        assert s.pick(31, 20, 41, 41, camera=cam) is None   # x = 1.1
    with pytest.raises(whitted.WhittedError):
        s.render(8, 8, camera=whitted.Camera(projection="ortho"))   # no ortho_height
    with pytest.raises(whitted.WhittedError, match="RT_CAMERA_ORTHO"):
        s.render(8, 8, camera=whitted.Camera(fov=0))        # the old way says the new one
    with pytest.raises(whitted.WhittedError, match="'pinhole' or 'ortho'"):
        s.render(8, 8, camera=whitted.Camera(projection="fisheye"))
    c = whitted.Camera(projection="orthographic", ortho_height=2.0)
    assert whitted.Camera._from_c(c._c()).projection == "ortho"


def test_nff_without_view_is_framed_like_the_cli(cli, tmp_path):
    nff = tmp_path / "noview.nff"
    nff.write_text("l 4 4 4\nf 1 0 0 1 0 0 0 0\ns 0 0 0 1\n")
    out = str(tmp_path / "c.pfm")
    import subprocess
    from conftest import read_pfm
    subprocess.run([cli, "render", str(nff), "-W", "40", "-H", "30", "-q", "--threads", "1", "-o", out],
                   check=True, stderr=subprocess.DEVNULL)
    img = whitted.Scene.from_nff(str(nff)).render(40, 30, threads=1)
    assert np.array_equal(np.asarray(img), read_pfm(out))
    assert whitted.Scene.from_nff(str(nff)).pick(20, 15, 40, 30).object == 0
