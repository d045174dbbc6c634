"""Scene.add_mesh, add_instance and the trimesh adapter: against the same
triangles added one by one (to the bit), a brute-force nearest face, baked
instances, and trimesh's own geometry."""
import numpy as np
import pytest

import whitted
from whitted.errors import WhittedError


def torus(n=24, r=0.35):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 2 * n, endpoint=False),
                       np.linspace(0, 2 * np.pi, n, endpoint=False))
    rr = r * (1 + 0.1 * np.sin(5 * u) * np.sin(3 * v))
    verts = np.stack([(1 + rr * np.cos(v)) * np.cos(u), rr * np.sin(v),
                      (1 + rr * np.cos(v)) * np.sin(u)], -1).reshape(-1, 3)
    normals = np.stack([np.cos(v) * np.cos(u), np.sin(v), np.cos(v) * np.sin(u)], -1).reshape(-1, 3)
    uvs = np.stack([u / (2 * np.pi), v / (2 * np.pi)], -1).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(2 * n), np.arange(n))
    a = j * 2 * n + i
    b = j * 2 * n + (i + 1) % (2 * n)
    c = ((j + 1) % n) * 2 * n + i
    d = ((j + 1) % n) * 2 * n + (i + 1) % (2 * n)
    faces = np.concatenate([np.stack([a, c, d], -1).reshape(-1, 3), np.stack([a, d, b], -1).reshape(-1, 3)])
    return verts, faces, normals, uvs


CAM = whitted.Camera(eye=(0.5, 2.2, 3.0), at=(0, 0, 0), fov=45)


def light(scene):
    scene.add_point_light((3, 5, 4))
    scene.add_point_light((-4, 2, 1), (0.4, 0.3, 0.2))


def random_rays(n=4000, seed=1):
    g = np.random.default_rng(seed)
    o = g.uniform(-4, 4, (n, 3))
    d = g.uniform(-1.2, 1.2, (n, 3)) - o
    return o, d


def test_mesh_is_the_triangles_one_by_one():
    v, f, nrm, uv = torus()
    mats = (np.arange(len(f)) % 3).astype(np.int32)
    a = whitted.Scene.for_meshes((v, f, nrm, uv, mats))
    b = whitted.Scene(triangles=len(f), normals=len(f))
    for s in (a, b):
        s.add_material((0.8, 0.5, 0.3), specular=0.4, shininess=30)
        s.add_material(0.3, reflective=0.5)
        s.add_material(0.05, transmissive=0.8, ior=1.4)
        light(s)
    mid = a.add_mesh(v, f, normals=nrm, uvs=uv, materials=mats)
    v32, n32 = v.astype(np.float32), nrm.astype(np.float32)
    for k, (i, j, l) in enumerate(f):
        b.add_triangle(v32[i], v32[j], v32[l], int(mats[k]), normals=(n32[i], n32[j], n32[l]))
    assert a.skipped_triangles[mid] == 0
    o, d = random_rays()
    ha, hb = a.intersect(o, d), b.intersect(o, d)
    assert ha.count > 1000
    for k in ("hit", "t", "point", "normal", "geom_normal", "material", "inside", "u", "v"):
        assert np.array_equal(ha[k], hb[k]), k
    hit = ha.hit
    assert np.array_equal(ha.primitive[hit], hb.object[hit])     # b's ids are the face indices
    assert (ha.kind[hit] == whitted.KIND_NAMES.index("mesh")).all()
    assert ha.has_tex[hit].all() and not hb.has_tex.any()
    ia, ib = a.render(96, 72, camera=CAM), b.render(96, 72, camera=CAM)
    assert np.array_equal(ia.pixels, ib.pixels)
    assert ia.stats.refraction_rays == ib.stats.refraction_rays > 0


def test_primitive_and_uv_against_brute_force():
    v, f, nrm, uv = torus(16)
    s = whitted.Scene.for_meshes((v, f, None, uv))
    s.add_mesh(v, f, uvs=uv, material=s.add_material(0.7))
    o, d = random_rays(1500, seed=4)
    h = s.intersect(o, d)
    # Moeller-Trumbore in float64 over every face
    tri = v[f]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    for k in np.nonzero(h.hit)[0][:400]:
        p = np.cross(d[k], e2)
        det = np.einsum("ij,ij->i", e1, p)
        ok = np.abs(det) > 1e-14
        tv = o[k] - tri[:, 0]
        uu = np.einsum("ij,ij->i", tv, p) / np.where(ok, det, 1)
        q = np.cross(tv, e1)
        vv = (q @ d[k]) / np.where(ok, det, 1)
        tt = np.einsum("ij,ij->i", e2, q) / np.where(ok, det, 1)
        inside = ok & (uu >= 0) & (vv >= 0) & (uu + vv <= 1) & (tt > 0)
        best = np.argmin(np.where(inside, tt, np.inf))
        margin = min(uu[best], vv[best], 1 - uu[best] - vv[best])
        if margin < 1e-4:
            continue            # within rounding of an edge: either face is right
        assert h.primitive[k] == best
        assert abs(h.u[k] - uu[best]) < 1e-4 and abs(h.v[k] - vv[best]) < 1e-4
        w = 1 - uu[best] - vv[best]
        expect = w * uv[f[best, 0]] + uu[best] * uv[f[best, 1]] + vv[best] * uv[f[best, 2]]
        assert np.allclose(h.tex[k], expect, atol=1e-4)


def test_degenerate_faces_skipped_and_bad_input_refused():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    f = np.array([[0, 1, 2], [0, 0, 1], [0, 1, 3]])
    s = whitted.Scene.for_meshes((v, f), meshes=1, mesh_vertices=4, mesh_triangles=3)
    m = s.add_material(0.5)
    with pytest.raises(ValueError, match="faces"):
        s.add_mesh(v, np.array([[0, 1, -1]]), material=m)
    with pytest.raises(TypeError, match="integer"):
        s.add_mesh(v, f.astype(float), material=m)
    with pytest.raises(ValueError, match="normals"):
        s.add_mesh(v, f, normals=v[:2], material=m)
    with pytest.raises(WhittedError, match="index 7"):
        s.add_mesh(v, np.array([[0, 1, 7]]), material=m)
    bad = v.copy()
    bad[2, 1] = np.nan
    with pytest.raises(WhittedError, match="vertex 2"):
        s.add_mesh(bad, f, material=m)
    before = s.counts()
    mid = s.add_mesh(v, f, material=m)
    assert s.skipped_triangles[mid] == 2
    assert s.counts()["meshes"] == before["meshes"] + 1
    small = whitted.Scene()
    with pytest.raises(WhittedError, match="for_meshes"):
        small.add_mesh(v, f, material=small.add_material(0.5))


def test_instances_against_baked_meshes():
    v, f, nrm, _ = torus(16)
    xfs = [np.array([[1.5, 0, 0, -1.2], [0, 0.6, 0.2, 0.3], [0, 0, 1.1, 0]]),
           np.array([[-1, 0, 0, 1.3], [0, 1, 0, -0.4], [0, 0, 0.8, 0.2], [0, 0, 0, 1]])]   # mirrored
    a = whitted.Scene.for_meshes((v, f, nrm), instances=2)
    baked = [((v @ x[:3, :3].T + x[:3, 3]), nrm @ np.linalg.inv(x[:3, :3])) for x in xfs]
    b = whitted.Scene.for_meshes(*[(bv, f, bn) for bv, bn in baked])
    for s in (a, b):
        s.add_material((0.8, 0.6, 0.4), specular=0.3, shininess=20)
        light(s)
        s.add_plane((0, -1, 0), (0, 1, 0), 0)
    mid = a.add_mesh(v, f, normals=nrm, material=0)
    a.set_mesh_visible(mid, False)
    ids = [a.add_instance(mid, x) for x in xfs]
    for bv, bn in baked:
        b.add_mesh(bv, f, normals=bn, material=0)
    o, d = random_rays(3000, seed=7)
    ha, hb = a.intersect(o, d), b.intersect(o, d)
    same = ha.hit == hb.hit
    assert same.mean() > 0.998          # rays through an edge or silhouette may differ
    both = ha.hit & hb.hit & (ha.kind == whitted.KIND_NAMES.index("mesh"))
    assert both.sum() > 500
    assert set(np.unique(ha.object[both])) <= set(ids)
    # float64 baking here against float32 in the library: agree to ~1e-5
    assert np.abs(ha.t[both] - hb.t[both]).max() < 1e-4
    assert np.abs(ha.point[both] - hb.point[both]).max() < 1e-4
    close = np.abs(ha.normal[both] - hb.normal[both]).max(axis=-1) < 1e-3
    assert close.mean() > 0.995
    ia, ib = a.render(80, 60, camera=whitted.Camera(eye=(0, 2, 6), at=(0, 0, 0))), \
        b.render(80, 60, camera=whitted.Camera(eye=(0, 2, 6), at=(0, 0, 0)))
    assert np.abs(ia.pixels - ib.pixels).mean() < 1e-3


def test_a_million_triangles_without_a_python_loop():
    v, f, _, _ = torus(500)                 # 1e6 faces
    assert len(f) == 1000000
    s = whitted.Scene.for_meshes((v, f))
    s.add_mesh(v, f, material=s.add_material(0.7))   # timed in make bench, not here
    assert s.counts()["mesh_triangles"] == 1000000


trimesh = pytest.importorskip("trimesh")


def test_trimesh_mesh_is_add_mesh():
    m = trimesh.creation.icosphere(subdivisions=3)
    m.visual.face_colors = [200, 120, 40, 255]
    a = whitted.Scene.for_meshes(m, smooth=True)
    ids = a.add_trimesh(m, smooth=True)
    b = whitted.Scene.for_meshes((m.vertices, m.faces, m.vertex_normals))
    b.add_mesh(m.vertices, m.faces, normals=m.vertex_normals, material=b.add_material((200 / 255, 120 / 255, 40 / 255)))
    for s in (a, b):
        light(s)
    assert len(ids) == 1
    ia, ib = a.render(64, 48, camera=CAM), b.render(64, 48, camera=CAM)
    assert np.array_equal(ia.pixels, ib.pixels)


def test_trimesh_smooth_without_scipy_is_quiet(caplog):
    # trimesh without scipy logs "unable to use sparse matrix, falling
    # back!" with a traceback when it computes vertex normals, then gets
    # them by a loop; add_trimesh(smooth=True) silences only that note.
    try:
        import scipy.sparse  # noqa: F401
        pytest.skip("scipy is installed: trimesh has nothing to warn about")
    except ImportError:
        pass
    import logging
    caplog.set_level(logging.WARNING)
    m = trimesh.creation.icosphere(subdivisions=2)
    s = whitted.Scene.for_meshes(m, smooth=True)
    s.add_trimesh(m, smooth=True)
    assert not [r for r in caplog.records if "sparse" in r.getMessage()], caplog.text
    # The normals are trimesh's own; on a fresh copy trimesh does warn (so
    # the check above could fail).
    fresh = trimesh.Trimesh(m.vertices.copy(), m.faces.copy())
    normals = fresh.vertex_normals
    assert [r for r in caplog.records if "sparse" in r.getMessage()]
    assert np.allclose(normals, m.vertex_normals)
    # A sphere's vertex normals point away from its centre.
    unit = m.vertices / np.linalg.norm(m.vertices, axis=1)[:, None]
    assert np.min(np.sum(unit * normals, axis=1)) > 0.99


def test_trimesh_scene_becomes_instances():
    box = trimesh.creation.box(extents=(1, 0.5, 0.8))
    sc = trimesh.Scene()
    t1 = trimesh.transformations.rotation_matrix(0.6, (0, 1, 0))
    t1[:3, 3] = (-1, 0, 0)
    t2 = np.diag([1.4, 0.7, -1.0, 1.0])          # non-uniform and mirrored
    t2[:3, 3] = (1, 0.2, 0)
    sc.add_geometry(box, geom_name="box", node_name="a", transform=t1)
    sc.graph.update(frame_to="b", matrix=t2, geometry="box")   # the same geometry again
    a = whitted.Scene.for_meshes(sc)
    ids = a.add_trimesh(sc, material=a.add_material(0.7))
    assert len(ids) == len(sc.graph.nodes_geometry) == 2
    assert a.counts()["meshes"] == 1 and a.counts()["instances"] == 2
    # trimesh bakes the same placements into world space itself (float64)
    flat = sc.to_geometry() if hasattr(sc, "to_geometry") else sc.dump(concatenate=True)
    b = whitted.Scene.for_meshes((flat.vertices, flat.faces))
    b.add_mesh(flat.vertices, flat.faces, material=b.add_material(0.7))
    o, d = random_rays(3000, seed=3)
    ha, hb = a.intersect(o, d), b.intersect(o, d)
    assert ha.count > 300
    assert (ha.hit == hb.hit).mean() > 0.998
    both = ha.hit & hb.hit
    assert np.abs(ha.t[both] - hb.t[both]).max() < 1e-4
    assert np.abs(ha.point[both] - hb.point[both]).max() < 1e-4
    assert (np.abs(ha.geom_normal[both] - hb.geom_normal[both]).max(axis=-1) < 1e-4).mean() > 0.99


def test_top_readme_mesh_example_runs():
    import os
    from conftest import REPO, run_python
    with open(os.path.join(REPO, "README.md")) as fh:
        text = fh.read()
    section = text[text.index("## Meshes and instances"):]
    code = section[section.index("```python\n") + 10:]
    code = code[:code.index("```")]
    code = code.replace("render(320, 240", "render(32, 24") + "\nprint(img.shape, scene.counts()['instances'])\n"
    r = run_python(code, {"WHITTED_LIB": whitted.library_path})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[-4:] == ["(24,", "32,", "3)", "1"]
