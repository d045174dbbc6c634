"""NFF loading: counts and view against an independent reading of the
file, text input, and parse errors with file name and line."""
import math
import os

import pytest

import whitted
from conftest import scenes_dir


def read_nff_by_hand(path):
    """What a simple reading of the NFF file says: object and light counts,
    the view block and the resolution."""
    objects = lights = 0
    view = {}
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] in ("s", "p", "pp", "c"):
                objects += 1
            elif w[0] == "l":
                lights += 1
            elif w[0] in ("from", "at", "up"):
                view[w[0]] = tuple(float(x) for x in w[1:4])
            elif w[0] in ("angle", "hither"):
                view[w[0]] = float(w[1])
            elif w[0] == "resolution":
                view["resolution"] = (int(w[1]), int(w[2]))
    return objects, lights, view


@pytest.mark.parametrize("name", ["balls1.nff", "tetra1.nff"])
def test_spd_file_loads_as_the_file_says(name):
    path = os.path.join(scenes_dir(), "spd", "sizes", name)
    objects, lights, view = read_nff_by_hand(path)
    s = whitted.Scene.from_nff(path)
    assert s.info["objects"] == objects
    assert s.info["lights"] == lights
    assert s.info["has_view"] == 1
    assert (s.info["width"], s.info["height"]) == view["resolution"]
    assert s.counts()["lights"] == lights
    cam = s.camera
    for got, want in ((cam.eye, view["from"]), (cam.at, view["at"]), (cam.up, view["up"])):
        assert got == pytest.approx(want, rel=1e-6)
    assert cam.fov == pytest.approx(view["angle"])
    assert cam.hither == pytest.approx(view["hither"])
    # The block was sized by rt_nff_capacity: exactly enough objects.
    c, cap = s.counts(), s.capacity
    for k in ("spheres", "triangles", "polygons", "cones", "lights"):
        assert c[k] <= cap[k]
    assert c["bytes_used"] <= s.block_bytes
    assert not s.committed
    img = s.render(32, 32)
    assert s.committed and img.shape == (32, 32, 3)


TEXT = """v
from 0 0 5
at 0 0 0
up 0 1 0
angle 40
hither 0.5
resolution 24 16
b 0.25 0.25 0.25
l 5 5 5
f 1 0 0 0.7 0.3 20 0 1
s 0 0 0 1
f 0 1 0 0.7 0 1 0 1
p 3
-2 -1 -1
2 -1 -1
0 -1 -3
"""


def test_nff_text_sizes_and_defaults():
    s = whitted.Scene.from_nff_text(TEXT, name="mini.nff")
    c = s.counts()
    assert (c["spheres"], c["triangles"], c["lights"], c["materials"]) == (1, 1, 1, 2)
    assert s.camera.fov == 40 and s.camera.hither == 0.5
    img = s.render()                       # size and camera from the file
    assert img.shape == (16, 24, 3)
    # Background colour where nothing is hit (top-left corner).
    assert tuple(img[0, 0]) == pytest.approx((0.25, 0.25, 0.25))
    hit = s.pick(12, 8)                    # image centre: the sphere
    assert hit.kind == "sphere"
    # By hand: fov 40 spans the 15 pixel pitches between the top and
    # bottom row centres; pixel (12, 8)'s centre is half a pitch right of
    # and below the axis.  Eye at z=5, unit sphere at the origin.
    pitch = math.tan(math.radians(20)) / 7.5
    d = (0.5 * pitch, -0.5 * pitch, -1.0)
    n = math.sqrt(sum(c * c for c in d))
    b = 5 * d[2] / n                       # (o . d) with o = (0, 0, 5)
    t = -b - math.sqrt(b * b - (25 - 1))
    assert hit.t == pytest.approx(t, rel=1e-5)
    assert hit.point == pytest.approx(tuple(t * c / n + o for c, o in zip(d, (0, 0, 5))),
                                      abs=1e-5)


def test_nff_bytes_and_extra_capacity():
    s = whitted.Scene.from_nff_text(TEXT.encode(), extra={"spheres": 1, "materials": 1})
    m = s.add_material((0, 0, 1))
    s.add_sphere((2, 0, 0), 0.5, m)        # room made by extra
    assert s.counts()["spheres"] == 2
    with pytest.raises(whitted.WhittedError) as ei:
        s.add_sphere((3, 0, 0), 0.5, m)
    assert ei.value.status == -2           # RT_ERR_NO_MEMORY


def test_parse_error_names_file_and_line():
    bad = TEXT.replace("p 3\n-2 -1 -1\n", "p 3\n-2 -1\n")
    with pytest.raises(whitted.WhittedError) as ei:
        whitted.Scene.from_nff_text(bad, name="broken.nff")
    e = ei.value
    assert e.status == -5 and e.name == "RT_ERR_PARSE"
    assert e.message.startswith("broken.nff:")
    line = int(e.message.split(":")[1])
    # The library names the line the entity starts on (the `p 3` line).
    assert line == TEXT.split("\n").index("p 3") + 1
    assert "'p' expects 3 vertices" in e.message


def test_unknown_keyword_and_missing_file(tmp_path):
    with pytest.raises(whitted.WhittedError) as ei:
        whitted.Scene.from_nff_text("v\nfrom 0 0 1\nbogus 1 2 3\n", name="x.nff")
    assert ei.value.status == -5 and "x.nff:" in ei.value.message
    with pytest.raises(whitted.WhittedError, match="no-such.nff"):
        whitted.Scene.from_nff(tmp_path / "no-such.nff")


def test_spd_lighting_changes_light_intensity():
    # SPD: n lights of intensity sqrt(n)/(2n) and that as ambient; ours:
    # 1/sqrt(n) (docs/nff.md).  One light here: 0.5 vs 1, so the lit
    # pixel halves in its direct part while the background stays.
    ours = whitted.Scene.from_nff_text(TEXT).render(shadows=0, depth=0)
    spd = whitted.Scene.from_nff_text(TEXT, spd=True).render(24, 16, shadows=0, depth=0,
                                                             spd=0)
    assert tuple(spd[0, 0]) == pytest.approx(tuple(ours[0, 0]))
    assert not math.isclose(float(spd[8, 12, 0]), float(ours[8, 12, 0]))


def test_builtins():
    names = whitted.builtin_names()
    assert names[:3] == ["default", "lights", "mirrors"]
    for n in names:
        s = whitted.Scene.builtin(n)
        assert s.camera is not None
    with pytest.raises(whitted.WhittedError) as ei:
        whitted.Scene.builtin("nope")
    assert ei.value.status == -10 and "default" in ei.value.message


def big_nff(path, n=24000, bad=None):
    """A height field of n triangles ("p 3" and a vertex a line, 2 MB for
    24000), the triangle `bad` with a letter in its first vertex: its `p`
    is on line 10 + 4 * bad."""
    lines = ["v", "from 0.5 -0.9 0.9", "at 0.5 0.45 0", "up 0 0 1", "angle 40", "hither 0.001",
             "resolution 24 24", "l 2 -2 4", "f 0.7 0.6 0.45 0.8 0.2 20 0 0"]
    for i in range(n):
        x, y = (i % 155) / 155, (i // 155) / 155
        lines += ["p 3", "%.6f %.6f %s" % (x, y, "0.0x" if i == bad else "%.6f" % (0.1 * math.sin(9 * x))),
                  "%.6f %.6f %.6f" % (x + 0.0064, y, 0.1 * math.cos(7 * y)), "%.6f %.6f 0.050000" % (x, y + 0.0064)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_large_file_on_threads_is_the_same(tmp_path):
    """A file of 1 MiB or more is read in pieces on threads
    (rt_load_nff_pieces): the same counts, info, image and first error
    as on one thread."""
    f = big_nff(tmp_path / "big.nff")
    assert os.path.getsize(f) > 2 << 20 - 1
    one = whitted.Scene.from_nff(f, threads=1)
    two = whitted.Scene.from_nff(f, threads=2)
    assert one.counts() == two.counts() and one.info == two.info
    assert one.counts()["triangles"] == 24000
    a, b = one.render(24, 24, threads=1), two.render(24, 24, threads=1)
    assert (a.pixels == b.pixels).all()
    g = big_nff(tmp_path / "bad.nff", bad=20000)
    msgs = []
    for t in (1, 2):
        with pytest.raises(whitted.WhittedError) as ei:
            whitted.Scene.from_nff(g, threads=t)
        msgs.append(ei.value.message)
    assert msgs[0] == msgs[1] == "bad.nff:%d: 'p' expects 3 vertices, got 0" % (10 + 4 * 20000)
