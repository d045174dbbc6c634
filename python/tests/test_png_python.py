"""The PNG encoder of image.py (zlib), used where the tools library was
built without libpng (the portable manylinux2014 wheel, PNG_FOUND=0).

Checked against an independent decoder here, against the codes the C
writer stores in a PPM (both builds have PPM), and, where libpng is
there, against libpng's file of the same image: same pixels, same colour
chunks."""
import os
import struct
import zlib

import numpy as np
import pytest

import whitted
import whitted.image as wimage

SRGB_CHUNKS = (b"sRGB", b"gAMA", b"cHRM")


def chunks(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, out = 8, []
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        crc, = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF, kind
        out.append((kind, body))
        pos += 12 + n
    assert out[0][0] == b"IHDR" and out[-1] == (b"IEND", b"")
    return out


def decode(data):
    """RGB 8- or 16-bit, non-interlaced PNG -> (H, W, 3) uint8/uint16;
    all five row filters."""
    cs = chunks(data)
    w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", cs[0][1])
    assert ctype == 2 and interlace == 0 and depth in (8, 16)
    bpp = 3 * depth // 8
    raw = zlib.decompress(b"".join(b for k, b in cs if k == b"IDAT"))
    stride = w * bpp
    assert len(raw) == h * (stride + 1)
    out = np.zeros((h, stride), np.int64)
    prev = np.zeros(stride, np.int64)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int64)
        if ft == 1:
            line = np.cumsum(line.reshape(-1, bpp), axis=0).reshape(-1) & 255
        elif ft == 2:
            line = (line + prev) & 255
        elif ft in (3, 4):
            line = line.copy()
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
                if ft == 3:
                    pr = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        else:
            assert ft == 0, ft
        out[y] = line
        prev = line
    if depth == 16:
        return (out[:, 0::2] * 256 + out[:, 1::2]).astype(np.uint16).reshape(h, w, 3)
    return out.astype(np.uint8).reshape(h, w, 3)


def read_ppm(path):
    data = open(path, "rb").read()
    magic, w, h, maxval, rest = data.split(maxsplit=4)
    assert magic == b"P6"
    w, h, maxval = int(w), int(h), int(maxval)
    dt = ">u2" if maxval == 65535 else np.uint8
    return np.frombuffer(rest, dt, w * h * 3).reshape(h, w, 3)


@pytest.fixture
def image():
    # Values across the whole code range (and out of it), then a render.
    ramp = np.linspace(-0.1, 1.1, 37 * 23 * 3, dtype=np.float32).reshape(23, 37, 3)
    return ramp, whitted.Scene.builtin("default").render(48, 32)


@pytest.fixture
def python_png(monkeypatch):
    monkeypatch.setattr(wimage, "png_native", lambda: False)


@pytest.mark.parametrize("bits", [8, 16])
@pytest.mark.parametrize("encoding", ["srgb", "linear"])
def test_python_png_holds_the_ppm_codes(tmp_path, image, python_png, bits, encoding):
    for k, img in enumerate(image):
        png, ppm = tmp_path / ("%d.png" % k), tmp_path / ("%d.ppm" % k)
        whitted.save_image(img, png, encoding=encoding, bits=bits)
        whitted.save_image(img, ppm, encoding=encoding, bits=bits)   # the C writer's codes
        got, want = decode(png.read_bytes()), read_ppm(ppm)
        assert got.dtype == (np.uint16 if bits == 16 else np.uint8)
        assert np.array_equal(got, want)
        kinds = [c for c, _ in chunks(png.read_bytes())]
        assert all((c in kinds) == (encoding == "srgb") for c in SRGB_CHUNKS)
    assert sorted(os.listdir(tmp_path)) == ["0.png", "0.ppm", "1.png", "1.ppm"]   # no temporaries


@pytest.mark.skipif(not wimage.png_native(), reason="tools library built without libpng")
@pytest.mark.parametrize("bits", [8, 16])
@pytest.mark.parametrize("encoding", ["srgb", "linear"])
def test_python_png_equals_libpng(tmp_path, image, monkeypatch, bits, encoding):
    img = image[1]
    whitted.save_image(img, tmp_path / "c.png", encoding=encoding, bits=bits)
    monkeypatch.setattr(wimage, "png_native", lambda: False)
    whitted.save_image(img, tmp_path / "py.png", encoding=encoding, bits=bits)
    c, py = (tmp_path / "c.png").read_bytes(), (tmp_path / "py.png").read_bytes()
    assert np.array_equal(decode(c), decode(py))
    info = lambda cs: {k: b for k, b in cs if k in SRGB_CHUNKS + (b"IHDR",)}   # noqa: E731
    assert info(chunks(c)) == info(chunks(py))
    # _repr_png_ (Jupyter) goes the same way.
    assert np.array_equal(decode(img._repr_png_()), img.srgb8())


def test_python_png_refusals_and_atomicity(tmp_path, python_png):
    img = np.full((4, 5, 3), 0.5, np.float32)
    with pytest.raises(ValueError, match="need an .exr"):
        whitted.save_image(img, tmp_path / "l.png", layers={"depth": np.zeros((4, 5))})
    with pytest.raises(FileNotFoundError, match="does not exist"):
        whitted.save_image(img, tmp_path / "no" / "x.png")
    assert np.array_equal(decode(whitted.Image(img)._repr_png_()), whitted.to_srgb8(img))
    # A folder that cannot be written: an OSError, and a file already there stays.
    keep = tmp_path / "ro"
    keep.mkdir()
    whitted.save_image(img, keep / "k.png")
    before = (keep / "k.png").read_bytes()
    os.chmod(keep, 0o500)
    try:
        if os.access(keep, os.W_OK):
            pytest.skip("running as a user who may write anywhere (root)")
        with pytest.raises(OSError, match="could not write image"):
            whitted.save_image(np.zeros((4, 5, 3), np.float32), keep / "k.png")
    finally:
        os.chmod(keep, 0o700)
    assert (keep / "k.png").read_bytes() == before and os.listdir(keep) == ["k.png"]


@pytest.mark.skipif(wimage.png_native(), reason="the full build: EXR/models may be there")
def test_portable_build_names_the_full_wheel(tmp_path):
    # What a portable build lacks says which wheel has it (a wheel user
    # cannot "install libopenexr-dev and rebuild").
    if not whitted.exr_available():
        with pytest.raises(ValueError, match="manylinux_2_34 wheel has it"):
            whitted.save_image(np.zeros((2, 2, 3), np.float32), tmp_path / "a.exr")
    from whitted.model_file import have_assimp
    if not have_assimp():
        p = tmp_path / "t.obj"
        p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        with pytest.raises(whitted.WhittedError, match="built without Assimp.*manylinux_2_34 wheel"):
            whitted.Scene.from_file(p)
