"""Scene.from_file on the model files of tests/models (written by
tests/models/make_models.py): hits agree with the same 12 triangles added
by hand through add_triangle, the framing camera follows the rule
docs/formats.md states (computed here again in double), the image is the
CLI's bit for bit, and the error cases raise WhittedError naming the
file."""
import math
import os
import subprocess

import numpy as np
import pytest

import whitted
from whitted.model_file import have_assimp
from conftest import REPO, read_pfm, scenes_dir

MODELS = os.path.join(REPO, "tests", "models")
pytestmark = [pytest.mark.skipif(not os.path.isdir(MODELS), reason="needs the source tree's tests/models"),
              pytest.mark.skipif(not have_assimp(), reason="libwhitted_tools.so built without Assimp")]

LO, HI = (-0.75, -0.5, -1.25), (1.25, 1.0, 0.75)
CORNERS = [(HI[0] if i & 4 else LO[0], HI[1] if i & 2 else LO[1], HI[2] if i & 1 else LO[2]) for i in range(8)]
QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
TRIS = [t for a, b, c, d in QUADS for t in ((a, b, c), (a, c, d))]
FILE_ORDER = TRIS[4:] + TRIS[:4]          # "red" faces, then "mirror"
FILES = ["cube.obj", "cube_ascii.ply", "cube_binary.ply", "cube_ascii.stl", "cube_binary.stl",
         "cube.gltf", "cube.glb"]


def model(name):
    return os.path.join(MODELS, name)


def rays(n=3000, seed=7):
    """Rays from a sphere of radius 6 round the box towards points in it."""
    g = np.random.default_rng(seed)
    o = g.normal(size=(n, 3))
    o = 6 * o / np.linalg.norm(o, axis=1, keepdims=True)
    target = np.asarray(LO) + g.random((n, 3)) * (np.asarray(HI) - np.asarray(LO))
    return o.astype(np.float32), (target - o).astype(np.float32)


@pytest.mark.parametrize("name", FILES)
def test_hits_match_triangles_by_hand(name):
    s = whitted.Scene.from_file(model(name), 64, 48)
    two = s.info["materials"] == 2
    hand = whitted.Scene(triangles=12, materials=2)
    ma = hand.add_material(0.5)
    mb = hand.add_material(0.25) if two else ma
    for i, t in enumerate(FILE_ORDER):
        hand.add_triangle(*(CORNERS[k] for k in t), mb if two and i >= 8 else ma)
    o, d = rays()
    a, b = s.intersect(o, d), hand.intersect(o, d)
    assert a.hit.sum() > 1000
    assert np.array_equal(a.hit, b.hit)
    assert np.array_equal(a.t, b.t)
    assert np.array_equal(a.material, b.material)
    assert np.array_equal(a.normal, b.normal)
    assert s.info["triangles"] == 12 and s.info["default_lights"]


def test_framing_camera_follows_the_documented_rule():
    s = whitted.Scene.from_file(model("cube.obj"), 80, 60)
    c = [(lo + hi) / 2 for lo, hi in zip(LO, HI)]
    r = 0.5 * math.dist(LO, HI)
    t = math.tan(math.radians(20)) * min(1.0, 79 / 59)   # narrower side, pixel centres
    d = r / math.sin(math.atan(t))
    az, el = math.radians(30), math.radians(25)
    want = (c[0] + d * math.cos(el) * math.sin(az), c[1] + d * math.sin(el), c[2] + d * math.cos(el) * math.cos(az))
    assert s.camera.at == pytest.approx(c, abs=1e-6)
    assert s.camera.eye == pytest.approx(want, abs=1e-5)
    assert s.camera.fov == 40 and s.camera.up == (0, 1, 0)


@pytest.mark.parametrize("name", ["cube.obj", "cube_binary.stl", "camera_light.gltf"])
def test_render_matches_cli(cli, tmp_path, name):
    out = str(tmp_path / "c.pfm")
    subprocess.run([cli, "render", model(name), "-W", "80", "-H", "60", "-q", "--threads", "2", "-o", out],
                   check=True, stderr=subprocess.DEVNULL)
    img = whitted.Scene.from_file(model(name), 80, 60).render(80, 60, threads=2)
    assert np.array_equal(img, read_pfm(out))
    assert img.max() > 0.05


def test_gltf_camera_and_light_are_the_files():
    s = whitted.Scene.from_file(model("camera_light.gltf"))
    assert s.info["has_camera"] and not s.info["default_lights"] and s.info["lights"] == 1
    assert s.camera.eye == (0.25, 0.25, 6.0)
    assert s.camera.fov == pytest.approx(math.degrees(0.5), abs=1e-4)


def test_missing_mtl_warns_and_loads():
    with pytest.warns(UserWarning, match="no_such_file.mtl' not found"):
        s = whitted.Scene.from_file(model("missing_mtl.obj"))
    assert s.info["triangles"] == 12


@pytest.mark.parametrize("name, status, says", [
    ("bad_index.obj", "RT_ERR_PARSE", "vertex index out of range"),
    ("truncated.ply", "RT_ERR_PARSE", "cannot read"),
    ("truncated_ascii.ply", "RT_ERR_PARSE", "truncated"),
    ("truncated.stl", "RT_ERR_PARSE", "cannot read"),
    ("truncated_ascii.stl", "RT_ERR_PARSE", "truncated"),
    ("truncated.gltf", "RT_ERR_PARSE", "truncated, or not glTF"),
    ("truncated.glb", "RT_ERR_PARSE", "cannot read"),
    ("unknown.xyz", "RT_ERR_NOT_FOUND", "unknown file type"),
    ("no_such_file.glb", "RT_ERR_NOT_FOUND", "no such file"),
])
def test_errors_name_the_file(name, status, says):
    with pytest.raises(whitted.WhittedError) as e:
        whitted.Scene.from_file(model(name))
    assert e.value.name == status
    assert name in e.value.message and says in e.value.message and "\n" not in e.value.message


def test_nff_goes_through_from_nff():
    path = os.path.join(scenes_dir(), "spd", "sizes", "tetra1.nff")
    a = whitted.Scene.from_file(path).render(32, 32)
    b = whitted.Scene.from_nff(path).render(32, 32)
    assert np.array_equal(a, b)
