"""Scene.from_file applies a model's textures as the CLI does: an OBJ +
MTL with map_Kd naming a PNG, and a GLB whose base-colour texture is an
image embedded in its binary chunk, both written here.  The texture is
8x8 texels in four one-colour quadrants; the quad shows it upright (the
OBJ's v runs up, the glTF's down: both files put the PNG's top at +y).

Two checks: the Python render is the CLI's render of the same file bit
for bit (both go through wt_model_textures_open / _add), and, analytic,
each pixel well inside a quadrant is a * texel + b per channel with a > 0
(the texel's linear colour under grey lights: a the diffuse and ambient
factor, b the grey specular of the glTF's dielectric F0; b = 0 for the
OBJ, whose Ks is 0).  Without textures the pixels are grey (a = 0) and
both checks fail.  Last, an NFF file's `ft color image` texture through
Scene.from_nff (wt_nff_textures_open, as wt_scene_load_nff)."""
import gc
import json
import os
import struct
import subprocess
import zlib

import numpy as np
import pytest

import whitted
from whitted.model_file import have_assimp
from whitted.image import png_native
from conftest import read_pfm

needs_assimp = pytest.mark.skipif(not have_assimp(), reason="libwhitted_tools.so built without Assimp")

W, H = 64, 48
# sRGB codes of the quadrants: (top, left) -> colour
QUADRANTS = {(1, 0): (230, 40, 60), (1, 1): (40, 200, 70), (0, 0): (50, 80, 220), (0, 1): (220, 200, 30)}
XY = [(-1, -1), (1, -1), (1, 1), (-1, 1)]     # the quad's corners in the z = 0 plane


def texels():
    t = np.zeros((8, 8, 3), np.uint8)
    for (top, right), c in QUADRANTS.items():
        t[(0 if top else 4):(4 if top else 8), (4 if right else 0):(8 if right else 4)] = c
    return t


def png_bytes(t):
    """A plain 8-bit RGB PNG (zlib and struct only)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b"".join(b"\0" + row.tobytes() for row in t)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", t.shape[1], t.shape[0], 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def write_obj(d):
    with open(os.path.join(d, "quad.png"), "wb") as f:
        f.write(png_bytes(texels()))
    with open(os.path.join(d, "quad.mtl"), "w") as f:
        f.write("newmtl tex\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd quad.png\n")
    with open(os.path.join(d, "quad.obj"), "w") as f:
        f.write("mtllib quad.mtl\n")
        f.writelines("v %g %g 0\n" % p for p in XY)
        f.writelines("vt %g %g\n" % ((x + 1) / 2, (y + 1) / 2) for x, y in XY)   # OBJ: v up
        f.write("vn 0 0 1\nusemtl tex\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    return os.path.join(d, "quad.obj")


def write_glb(d):
    pos = np.array([(x, y, 0) for x, y in XY], np.float32).tobytes()
    nrm = np.array([(0, 0, 1)] * 4, np.float32).tobytes()
    uv = np.array([((x + 1) / 2, (1 - y) / 2) for x, y in XY], np.float32).tobytes()   # glTF: v down
    idx = np.array([0, 1, 2, 0, 2, 3], np.uint16).tobytes() + b"\0\0"
    img = png_bytes(texels())
    img += b"\0" * (-len(img) % 4)
    views, blob = [], b""
    for part in (pos, nrm, uv, idx, img):
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(part)})
        blob += part
    views[3]["byteLength"] = 12
    views[4]["byteLength"] = len(png_bytes(texels()))
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
        "materials": [{"name": "tex", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                               "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
        "textures": [{"source": 0}], "images": [{"bufferView": 4, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-1, -1, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}],
        "bufferViews": views, "buffers": [{"byteLength": len(blob)}],
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(blob), b"BIN\0") + blob
    path = os.path.join(d, "quad.glb")
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return path


WRITERS = {"obj": write_obj, "glb": write_glb}


def srgb_to_linear(c):
    c = np.asarray(c, np.float64) / 255
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


@needs_assimp
@pytest.mark.parametrize("kind", sorted(WRITERS))
def test_textured_model_matches_cli(cli, tmp_path, kind):
    path = WRITERS[kind](str(tmp_path))
    out = str(tmp_path / "c.pfm")
    subprocess.run([cli, "render", path, "-W", str(W), "-H", str(H), "-q", "--threads", "2", "-o", out],
                   check=True, stderr=subprocess.DEVNULL)
    s = whitted.Scene.from_file(path, W, H)
    assert s.counts()["textures"] >= 1
    img = np.asarray(s.render(W, H, threads=2))
    assert np.array_equal(img, read_pfm(out))


@needs_assimp
@pytest.mark.parametrize("kind", sorted(WRITERS))
def test_pixels_carry_the_texel_colour(tmp_path, kind):
    s = whitted.Scene.from_file(WRITERS[kind](str(tmp_path)), W, H)
    gc.collect()   # the texels must outlive everything but the scene
    img = np.asarray(s.render(W, H, threads=2), np.float64)
    hits = s.camera_hits(W, H)
    checked = {}
    for y in range(H):
        for x in range(W):
            if not hits.hit[y, x]:
                continue
            px, py = hits.point[y, x, 0], hits.point[y, x, 1]
            # well inside a quadrant: bilinear filtering sees one colour
            if not (0.2 < abs(px) < 0.8 and 0.2 < abs(py) < 0.8):
                continue
            q = (int(py > 0), int(px > 0))
            t = srgb_to_linear(QUADRANTS[q])
            (a, b), res, _, _ = np.linalg.lstsq(np.stack([t, np.ones(3)], 1), img[y, x], rcond=None)
            assert a > 0.1, (kind, x, y, img[y, x])
            assert np.allclose(a * t + b, img[y, x], atol=2e-4, rtol=0), (kind, x, y, img[y, x], a, b)
            if kind == "obj":
                assert abs(b) < 2e-4
            checked[q] = checked.get(q, 0) + 1
    assert len(checked) == 4 and min(checked.values()) >= 5, checked


@needs_assimp
def test_texels_are_freed_with_the_scene(tmp_path):
    s = whitted.Scene.from_file(write_glb(str(tmp_path)), W, H)
    closer = s._model_textures
    assert closer.alive
    del s
    gc.collect()
    assert not closer.alive


NFF = """v
from 0 0 5
at 0 0 0
up 0 1 0
angle 40
hither 0.01
resolution 32 32
b 0 0 0
l 0 2 10
f 1 1 1 1 0 0 0 0
ft color image %s
s 0 0 0 1
"""
NFF_TEXEL = (200, 50, 90)


@pytest.mark.skipif(not png_native(), reason="libwhitted_tools.so built without libpng (decodes no PNG)")
def test_nff_image_texture_as_the_cli(cli, tmp_path):
    """`ft color image PATH` (docs/nff-extensions.md) from Python: the file
    is read relative to the NFF file (pytest runs elsewhere), the render
    is the CLI's, and every lit pixel is a * texel (kd 1, ks 0)."""
    with open(str(tmp_path / "t.png"), "wb") as f:
        f.write(png_bytes(np.full((4, 4, 3), NFF_TEXEL, np.uint8)))
    path = str(tmp_path / "tex.nff")
    with open(path, "w") as f:
        f.write(NFF % "t.png")
    out = str(tmp_path / "c.pfm")
    subprocess.run([cli, "render", path, "-q", "--threads", "2", "-o", out], check=True, stderr=subprocess.DEVNULL)
    img = np.asarray(whitted.Scene.from_nff(path).render(32, 32, threads=2))
    assert np.array_equal(img, read_pfm(out))
    t = srgb_to_linear(NFF_TEXEL)
    lit = img[img[..., 0] > 0.02].astype(np.float64)
    assert len(lit) > 100
    a = lit[:, 0] / t[0]
    assert np.allclose(lit, a[:, None] * t, atol=2e-5, rtol=1e-4)
    # from text: relative to images_dir; a missing file names the line
    text = (NFF % "t.png").encode()
    b = whitted.Scene.from_nff_text(text, name="tex.nff", images_dir=str(tmp_path)).render(32, 32, threads=2)
    assert np.array_equal(np.asarray(b), img)
    with pytest.raises(whitted.WhittedError) as e:
        whitted.Scene.from_nff_text(text, name="tex.nff")   # not in the current directory
    assert "tex.nff:11:" in e.value.message and "t.png" in e.value.message
