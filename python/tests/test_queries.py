"""pick and batch intersect against a pure-Python ray/sphere reference."""
import math
import random

import numpy as np
import pytest

import whitted

SPHERES = [((0.0, 0.0, 0.0), 1.0), ((2.5, 0.5, -1.0), 0.75), ((-2.0, -0.5, 1.0), 0.5),
           ((0.0, 3.0, -4.0), 1.5)]


def sphere_scene():
    s = whitted.Scene()
    mats = [s.add_material((0.2 * i, 0.5, 0.5)) for i in range(len(SPHERES))]
    ids = [s.add_sphere(c, r, m) for (c, r), m in zip(SPHERES, mats)]
    s.camera = whitted.Camera(eye=(0, 0, 8), at=(0, 0, 0), up=(0, 1, 0), fov=50)
    return s, ids, mats


def ref_hit(o, d, tmin=0.0, tmax=math.inf):
    """Closest sphere hit by solving |o + t d - c|^2 = r^2 in double."""
    best = (math.inf, -1)
    for i, (c, r) in enumerate(SPHERES):
        oc = [o[k] - c[k] for k in range(3)]
        a = sum(x * x for x in d)
        b = sum(oc[k] * d[k] for k in range(3))
        cc = sum(x * x for x in oc) - r * r
        disc = b * b - a * cc
        if disc < 0:
            continue
        for t in ((-b - math.sqrt(disc)) / a, (-b + math.sqrt(disc)) / a):
            if tmin < t < tmax and t < best[0]:
                best = (t, i)
                break
    return best


def random_rays(n, seed):
    rng = random.Random(seed)
    rays = []
    for _ in range(n):
        o = (rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(4, 9))
        # Aim near one of the spheres so most rays hit, some graze or miss.
        c, r = SPHERES[rng.randrange(len(SPHERES))]
        tgt = [c[k] + rng.uniform(-1.6, 1.6) * r for k in range(3)]
        d = tuple(tgt[k] - o[k] for k in range(3))
        rays.append((o, d))
    return rays


def test_batch_intersect_matches_reference():
    s, ids, mats = sphere_scene()
    rays = random_rays(40, 7)
    o = np.array([r[0] for r in rays], np.float32)
    d = np.array([r[1] for r in rays], np.float32)
    hits = s.intersect(o, d)
    assert len(hits) == 40 and hits.t.shape == (40,) and hits.point.shape == (40, 3)
    nhit = 0
    for i, (oi, di) in enumerate(zip(o.tolist(), d.tolist())):
        t, k = ref_hit(oi, di)
        if k < 0:
            assert not hits.hit[i] and hits.object[i] == -1 and math.isinf(hits.t[i])
            assert hits[i] is None
            continue
        nhit += 1
        assert hits.object[i] == ids[k] and hits.material[i] == mats[k]
        assert hits.t[i] == pytest.approx(t, rel=1e-4)
        p = [oi[j] + t * di[j] for j in range(3)]
        assert hits.point[i] == pytest.approx(p, abs=1e-4)
        c, r = SPHERES[k]
        n = [(p[j] - c[j]) / r for j in range(3)]
        assert hits.normal[i] == pytest.approx(n, abs=1e-4)
        h = hits[i]
        assert h.kind == "sphere" and not h.inside and h.object == ids[k]
    assert 10 < nhit < 40  # the sample has both hits and misses


def test_intersect_from_lists_and_single_ray():
    s, ids, _ = sphere_scene()
    rays = random_rays(5, 3)
    hl = s.intersect([r[0] for r in rays], [r[1] for r in rays])
    ha = s.intersect(np.array([r[0] for r in rays]), np.array([r[1] for r in rays]))
    assert list(hl.object) == list(ha.object)
    h = s.intersect((0, 0, 5), (0, 0, -1))
    assert isinstance(h, whitted.Hit) and h.t == pytest.approx(4.0) and h.object == ids[0]
    assert s.intersect((0, 0, 5), (0, 0, 1)) is None
    assert len(s.intersect(np.zeros((0, 3)), np.zeros((0, 3)))) == 0


def test_intersect_respects_tmin_tmax_and_inside():
    s, ids, _ = sphere_scene()
    # From the centre of sphere 0 outwards: the inside of its far wall.
    h = s.intersect((0, 0, 0), (1, 0, 0))
    assert h.t == pytest.approx(1.0) and h.inside and h.object == ids[0]
    assert h.normal == pytest.approx((-1, 0, 0), abs=1e-6)  # faces the ray
    # tmax before the sphere: a miss; tmin past the front wall: the back.
    assert s.intersect([(0, 0, 5)], [(0, 0, -1)], tmax=3.5).object[0] == -1
    assert s.intersect([(0, 0, 5)], [(0, 0, -1)], tmin=4.5).t[0] == pytest.approx(6.0)


def test_pick_matches_camera_ray_and_reference():
    s, ids, _ = sphere_scene()
    w, hgt = 64, 48
    for px, py in ((32, 24), (10, 40), (50, 5), (0, 0), (63, 47)):
        o, d, tmin = s.camera_ray(px + 0.5, py + 0.5, w, hgt)
        assert math.sqrt(sum(c * c for c in d)) == pytest.approx(1.0, abs=1e-6)
        t, k = ref_hit(o, d, tmin)
        hit = s.pick(px, py, width=w, height=hgt)
        if k < 0:
            assert hit is None
        else:
            assert hit.object == ids[k] and hit.t == pytest.approx(t, rel=1e-4)
    # The image centre looks straight down -z at the unit sphere.
    h = s.pick(32, 24, width=64, height=48)
    assert h.object == ids[0] and h.t == pytest.approx(7.0, rel=1e-3)


def test_pick_defaults_to_render_size_and_rejects_outside_pixels():
    s, ids, _ = sphere_scene()
    assert s.pick(320, 240).object == ids[0]         # 640 x 480 by default
    with pytest.raises(whitted.WhittedError) as ei:
        s.pick(64, 0, width=64, height=48)
    assert ei.value.status == -9 and "outside the 64x48 image" in ei.value.message
