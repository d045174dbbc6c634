"""numpy in and out: batch queries against analytic answers and second
methods, shapes and dtypes checked, float64 converted to float32."""
import numpy as np
import pytest

import whitted

RNG = np.random.default_rng(7)


def spheres_scene(centers, radii):
    s = whitted.Scene(spheres=len(centers))
    m = s.add_material(0.5)
    for c, r in zip(centers, radii):
        s.add_sphere(c, r, m)
    return s


def unit_sphere():
    return spheres_scene([(0.0, 0.0, 0.0)], [1.0])


def test_intersect_unit_sphere_matches_the_quadratic():
    n = 2000
    o = RNG.uniform(-4, 4, (n, 3))
    o[:, 2] = 6.0
    d = RNG.uniform(-1.5, 1.5, (n, 3)) - o      # towards the sphere, not unit length
    h = unit_sphere().intersect(o, d)
    assert isinstance(h, whitted.Hits) and h.shape == (n,)
    # |o + t d|^2 = 1, in float64 from the float32 inputs.
    o64, d64 = o.astype(np.float32).astype(float), d.astype(np.float32).astype(float)
    a = (d64 * d64).sum(1)
    b = 2 * (o64 * d64).sum(1)
    c = (o64 * o64).sum(1) - 1
    disc = b * b - 4 * a * c
    hit = disc > 0
    t = (-b - np.sqrt(np.where(hit, disc, 0))) / (2 * a)
    clear = np.abs(disc) > 1e-3 * (b * b)       # leave grazing rays out
    assert np.array_equal(h.hit[clear], hit[clear])
    both = clear & hit
    assert both.sum() > 200 and (~hit).sum() > 200
    assert np.allclose(h.t[both], t[both], rtol=1e-5, atol=1e-5)
    p = o64 + t[:, None] * d64
    assert np.allclose(h.point[both], p[both], atol=1e-4)
    assert np.allclose(h.normal[both], p[both], atol=1e-4)        # unit sphere: n = p
    assert np.all(np.isinf(h.t[~h.hit])) and np.all(h.object[~h.hit] == -1)
    assert np.all(h.object[h.hit] == 0) and np.all(h.kind[h.hit] == 0)


def test_hits_is_a_dict_of_arrays_and_agrees_with_single_rays():
    s = unit_sphere()
    o = np.array([[0, 0, 5], [3, 3, 5], [0.5, 0, 5]], np.float32)
    d = np.array([[0, 0, -1]] * 3, np.float32)
    h = s.intersect(o, d)
    assert set(dict(h)) == set(whitted.Hits.FIELDS) and dict(h)["t"] is h.t
    assert h["object"] is h.object
    assert h.t.dtype == np.float32 and h.object.dtype == np.int32 and h.hit.dtype == bool
    assert h.point.shape == (3, 3) and h.records.dtype.names[0] == "t"
    assert len(h) == 3 and h.count == 2 and h[1] is None
    for i in (0, 2):
        one = s.intersect(o[i], d[i])
        assert isinstance(one, whitted.Hit) and h[i] == one
        assert one.t == pytest.approx(5 - np.sqrt(1 - o[i, 0] ** 2), abs=1e-6)
    assert s.intersect((3, 3, 5), (0, 0, -1)) is None
    assert [x is None for x in h] == [False, True, False]


def test_ray_shapes_are_checked_not_reshaped():
    s = unit_sphere()
    with pytest.raises(ValueError, match=r"3-vectors, shape \(\.\.\., 3\), got shape \(3, 3, 2\)"):
        s.intersect(np.zeros((3, 3, 2)), np.ones((3, 3, 2)))
    with pytest.raises(ValueError, match=r"got shape \(6,\)"):
        s.intersect(np.zeros(6), np.ones(6))
    with pytest.raises(ValueError, match="do not broadcast"):
        s.intersect(np.zeros((4, 3)), np.ones((5, 3)))
    with pytest.raises(TypeError, match="dtype complex128"):
        s.intersect(np.zeros((2, 3), complex), np.ones((2, 3)))
    with pytest.raises(TypeError, match="dtype bool"):
        s.intersect(np.zeros((2, 3), bool), np.ones((2, 3)))
    with pytest.raises(ValueError, match="ragged"):
        s.intersect([(0, 0, 1), (0, 1)], [(0, 0, -1), (0, 0, -1)])
    with pytest.raises(TypeError, match="dtype <U"):
        s.intersect([["a", "b", "c"]], [(0, 0, -1)])
    with pytest.raises(ValueError, match="NaN"):
        s.intersect([(0, 0, 5)], [(0, 0, -1)], tmin=float("nan"))


def test_batches_keep_their_shape_and_broadcast():
    s = unit_sphere()
    # A (4, 5) grid of rays from one origin: Hits of shape (4, 5).
    ys, xs = np.mgrid[-0.6:0.6:4j, -0.6:0.6:5j]
    d = np.stack([xs, ys, -np.ones_like(xs)], axis=-1)
    grid = s.intersect((0, 0, 5), d)
    assert grid.shape == (4, 5) and grid.t.shape == (4, 5) and grid.normal.shape == (4, 5, 3)
    flat = s.intersect(np.tile([0, 0, 5], (20, 1)), d.reshape(-1, 3))
    for k in ("t", "point", "normal", "object", "hit"):
        assert np.array_equal(getattr(grid, k).reshape(flat[k].shape), flat[k])
    with pytest.raises(TypeError, match="1-D batch"):
        grid[0]


def test_float64_and_ints_are_converted_to_float32():
    s = unit_sphere()
    o64 = np.array([[0.1234567891234, 0.2, 5.0]])
    d64 = np.array([[0.0, 0.0, -1.0]])
    a = s.intersect(o64, d64)
    b = s.intersect(o64.astype(np.float32), d64.astype(np.float32))
    assert np.array_equal(a.t, b.t) and np.array_equal(a.point, b.point)
    # Integer coordinates are numbers too.
    c = s.intersect(np.array([[0, 0, 5]]), np.array([[0, 0, -1]]))
    assert c.t[0] == 4.0


def test_large_batches_on_threads_equal_one_thread():
    s = spheres_scene(RNG.uniform(-5, 5, (50, 3)), RNG.uniform(0.2, 1.0, 50))
    n = 50000                                # several chunks
    o = RNG.uniform(-8, 8, (n, 3))
    d = RNG.normal(size=(n, 3))
    one = s.intersect(o, d, threads=1)
    two = s.intersect(o, d, threads=2)
    for k in whitted.Hits.FIELDS:
        assert np.array_equal(one[k], two[k], equal_nan=True), k
    assert np.array_equal(s.occluded(o, d, 0.0, 3.0, threads=2),
                          s.occluded(o, d, 0.0, 3.0, threads=1))


def test_occluded_agrees_with_intersect():
    s = spheres_scene(RNG.uniform(-5, 5, (40, 3)), RNG.uniform(0.2, 1.0, 40))
    o = RNG.uniform(-8, 8, (5000, 3))
    d = RNG.normal(size=(5000, 3))
    for tmax in (0.5, 2.0, np.inf):
        h = s.intersect(o, d, 0.0, tmax)
        occ = s.occluded(o, d, 0.0, tmax)
        assert occ.dtype == bool and occ.shape == (5000,)
        assert np.array_equal(occ, h.hit)
        assert 0 < occ.sum() < 5000


def segment_blocked(a, b, centers, radii):
    """Brute force in float64: does segment a-b pass through any sphere?
    Returns (blocked, margin): margin is how far from a tangent or an end
    the closest call was, to leave doubtful cases out."""
    d = b - a
    blocked = np.zeros(len(a), bool)
    margin = np.full(len(a), np.inf)
    for c, r in zip(centers, radii):
        f = a - c
        A = (d * d).sum(1)
        B = 2 * (f * d).sum(1)
        C = (f * f).sum(1) - r * r
        disc = B * B - 4 * A * C
        sq = np.sqrt(np.maximum(disc, 0))
        t0, t1 = (-B - sq) / (2 * A), (-B + sq) / (2 * A)
        inside = disc > 0
        hit = inside & (((t0 > 0) & (t0 < 1)) | ((t1 > 0) & (t1 < 1)))
        blocked |= hit
        L = np.sqrt(A)
        line_dist = np.sqrt(np.maximum((f * f).sum(1) - (f * d).sum(1) ** 2 / A, 0))
        ends = np.minimum.reduce([np.abs(t0), np.abs(t0 - 1), np.abs(t1), np.abs(t1 - 1)]) * L
        m = np.minimum(np.abs(line_dist - r), np.where(inside, ends, np.inf))
        margin = np.minimum(margin, m)
    return blocked, margin


def test_visible_between_points_matches_brute_force():
    centers = RNG.uniform(-4, 4, (30, 3))
    radii = RNG.uniform(0.3, 0.9, 30)
    s = spheres_scene(centers, radii)
    a = RNG.uniform(-6, 6, (4000, 3))
    b = RNG.uniform(-6, 6, (4000, 3))
    vis = s.visible(a, b)
    assert vis.dtype == bool and vis.shape == (4000,)
    blocked, margin = segment_blocked(a.astype(np.float32).astype(float),
                                      b.astype(np.float32).astype(float), centers, radii)
    sure = margin > 1e-3
    assert sure.sum() > 3500
    assert np.array_equal(vis[sure], ~blocked[sure])
    assert 0.2 < vis.mean() < 0.9
    # One point against many (broadcast), and a point sees itself.
    many = s.visible(a[0], b)
    assert np.array_equal(many, s.visible(np.broadcast_to(a[0], b.shape), b))
    assert s.visible(a[:3], a[:3]).all()


def test_visible_between_points_on_surfaces():
    # Points on a floor see each other over it (the ends are left out by
    # eps), and not through a wall standing on it.
    s = whitted.Scene()
    m = s.add_material(0.5)
    s.add_plane((0, 0, 0), (0, 1, 0), m)
    s.add_polygon([(0, 0, -5), (0, 0, 5), (0, 2, 5), (0, 2, -5)], m)
    a = np.array([[-3, 0, 0], [-3, 0, 0], [1, 0, 1]], float)
    b = np.array([[-1, 0, 2], [3, 0, 0], [2, 0, -3]], float)
    assert s.visible(a, b).tolist() == [True, False, True]


def test_camera_hits_are_pick_for_every_pixel():
    s = whitted.Scene.builtin("default")
    w, h = 24, 16
    g = s.camera_hits(w, h)
    assert g.shape == (h, w) and g.t.shape == (h, w) and g.normal.shape == (h, w, 3)
    for y in range(h):
        for x in range(w):
            p = s.pick(x, y, w, h)
            if p is None:
                assert g.object[y, x] == -1 and np.isinf(g.t[y, x])
            else:
                assert (g.object[y, x], g.t[y, x]) == (p.object, np.float32(p.t))
                assert tuple(g.normal[y, x]) == tuple(np.float32(p.normal))
    assert 0 < g.count < w * h


def test_depth_of_a_plane_is_the_distance_formula():
    # Camera above the floor y = 0 looking down at it: depth along the unit
    # eye ray is eye_y / -dir_y, from rt_camera_ray's own directions.
    s = whitted.Scene()
    s.add_plane((0, 0, 0), (0, 1, 0), s.add_material(0.5))
    s.add_point_light((0, 5, 0))
    cam = whitted.Camera(eye=(0, 3, 0), at=(0, 0, -0.5), up=(0, 0, -1), fov=50)
    img = s.render(20, 14, camera=cam, aov=True)
    assert img.depth.shape == (14, 20) and img.object_id.shape == (14, 20)
    for y in range(14):
        for x in range(20):
            _, d, _ = s.camera_ray(x + 0.5, y + 0.5, 20, 14, camera=cam)
            assert img.depth[y, x] == pytest.approx(3 / -d[1], rel=1e-5)
    assert np.all(img.object_id == 0)
    assert np.allclose(img.normal, (0, 1, 0))


def test_camera_hits_size_checked():
    s = whitted.Scene.builtin("default")
    with pytest.raises(whitted.InvalidArgumentError, match="RT_ERR_RANGE"):
        s.camera_hits(0, 10)


def test_dtype_refusals_are_value_errors_too():
    """A wrong dtype raises DtypeError, which `except ValueError` catches
    as for every other bad argument (and `except TypeError`, as before)."""
    s = whitted.Scene()
    bad = np.ones((1, 3), bool)
    for call in (lambda: s.intersect(bad, bad), lambda: s.occluded(np.zeros((1, 3)), bad),
                 lambda: s.add_mesh(bad, [[0, 0, 0]], material=0),
                 lambda: s.add_mesh(np.zeros((3, 3)), np.zeros((1, 3)), material=0),
                 lambda: s.add_texture(np.zeros((2, 2), np.uint16))):
        with pytest.raises(ValueError, match="dtype"):
            call()
        with pytest.raises(TypeError, match="dtype"):
            call()
