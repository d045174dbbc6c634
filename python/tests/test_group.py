"""Scene.add_group: a group of meshes placed by instances, against the same
meshes baked into world space (hits name the instance and the member), the
bytes an instance of a group costs, and the errors."""
import numpy as np
import pytest

import whitted
from whitted.errors import WhittedError

from test_mesh import torus, light, random_rays


def box(center, size):
    c = np.asarray(center, float)
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * size / 2 + c
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return v, f


XFS = [np.array([[1.4, 0, 0, -1.5], [0, 0.5, 0.2, 0.3], [0, 0, 0.9, 0]]),
       np.array([[-1, 0, 0, 1.6], [0, 1, 0, -0.4], [0, 0, 0.7, 0.2], [0, 0, 0, 1]])]   # mirrored


def test_group_instances_against_baked_meshes():
    tv, tf, tn, _ = torus(16)
    parts = [(tv, tf, tn)] + [box((np.cos(a) * 1.6, 0.3 * np.sin(3 * a), np.sin(a) * 1.6), 0.3) + (None,)
                              for a in np.linspace(0, 2 * np.pi, 12, endpoint=False)]
    a = whitted.Scene.for_meshes(*[p[:2] if p[2] is None else p for p in parts], instances=len(XFS),
                                 groups=1, group_members=len(parts))
    baked = []
    for x in XFS:
        for v, f, n in parts:
            bn = None if n is None else n @ np.linalg.inv(x[:3, :3])
            baked.append((v @ x[:3, :3].T + x[:3, 3], f, bn))
    b = whitted.Scene.for_meshes(*[p[:2] if p[2] is None else p for p in baked])
    for s in (a, b):
        s.add_material((0.8, 0.6, 0.4), specular=0.3, shininess=20)
        light(s)
        s.add_plane((0, -1.5, 0), (0, 1, 0), 0)
    members = []
    for v, f, n in parts:
        members.append(a.add_mesh(v, f, normals=n, material=0))
        a.set_mesh_visible(members[-1], False)
    g = a.add_group(members)
    ids = [a.add_instance(g, x) for x in XFS]
    bids = [b.add_mesh(v, f, normals=n, material=0) for v, f, n in baked]
    o, d = random_rays(4000, seed=3)
    ha, hb = a.intersect(o, d), b.intersect(o, d)
    assert (ha.hit == hb.hit).mean() > 0.998
    mesh = whitted.KIND_NAMES.index("mesh")
    both = ha.hit & hb.hit & (hb.kind == mesh)
    assert both.sum() > 500
    # the baked mesh k * len(parts) + j is member j of instance k
    k = (hb.object[both] - bids[0]) // len(parts)
    j = (hb.object[both] - bids[0]) % len(parts)
    same = (ha.object[both] == np.array(ids)[k]) & (ha.mesh[both] == np.array(members)[j]) & \
        (ha.primitive[both] == hb.primitive[both])
    assert same.mean() > 0.995
    assert len(np.unique(ha.mesh[both])) > len(parts) // 2
    assert np.all(ha.mesh[~ha.hit] == -1)
    assert np.all(ha.mesh[ha.hit & (ha.kind != mesh)] == -1)
    assert np.abs(ha.t[both] - hb.t[both]).max() < 1e-4
    cam = whitted.Camera(eye=(0, 2, 7), at=(0, 0, 0))
    ia, ib = a.render(80, 60, camera=cam), b.render(80, 60, camera=cam)
    assert np.abs(ia.pixels - ib.pixels).mean() < 1e-3


def test_instances_of_a_group_cost_a_record_each():
    v, f, _, _ = torus(40)
    base = dict(meshes=2, mesh_vertices=2 * len(v), mesh_triangles=2 * len(f), groups=1, group_members=2)
    one = whitted.Scene(instances=1, **base).block_bytes
    many = whitted.Scene(instances=1000, **base).block_bytes
    assert (many - one) / 999 <= 640           # RT_INSTANCE_BYTES


def test_group_errors():
    v, f = box((0, 0, 0), 1)
    s = whitted.Scene(meshes=1, mesh_vertices=8, mesh_triangles=12, groups=1, group_members=2, instances=2)
    s.add_material(0.5)
    m = s.add_mesh(v, f)
    sph = s.add_sphere((0, 0, 0), 1, 0)
    with pytest.raises(WhittedError, match="empty|at least one"):
        s.add_group([])
    with pytest.raises(WhittedError, match="not a mesh"):
        s.add_group([m, sph])
    g = s.add_group([m])
    with pytest.raises(WhittedError, match="not finite"):
        s.add_instance(g, np.array([[1, 0, 0, np.nan], [0, 1, 0, 0], [0, 0, 1, 0]]))
    i = s.add_instance(g, np.eye(4))
    with pytest.raises(WhittedError, match="instances cannot be instanced"):
        s.add_instance(i, np.eye(4))
    assert s.counts()["instances"] == 1 and s.counts()["groups"] == 1


def test_group_ids_must_be_integers():
    """A float id is refused, not truncated (1.7 used to become mesh 1),
    and so is a bool; the scene is unchanged and integer ids of any kind
    (int, numpy integers, an int array) still work."""
    from whitted._arrays import DtypeError
    v, f = box((0, 0, 0), 1)
    s = whitted.Scene(meshes=2, mesh_vertices=16, mesh_triangles=24, groups=1, group_members=4)
    s.add_material(0.5)
    m0 = s.add_mesh(v, f)
    m1 = s.add_mesh(v + 3, f)
    for bad in ([m0 + 0.7], [float(m0)], [m0, m1 + 0.5], np.array([m0, m1], float), [True], [m0, False],
                np.array([True, False]), "01", 1.5):
        with pytest.raises(DtypeError, match="integer|ids"):
            s.add_group(bad)
        with pytest.raises(TypeError):
            s.add_group(bad)
        with pytest.raises(ValueError):
            s.add_group(bad)
    assert s.counts()["groups"] == 0
    with pytest.raises(ValueError, match="shape"):
        s.add_group(np.array([[m0, m1]]))
    g = s.add_group((np.int64(m0), np.int32(m1)))
    assert s.counts()["groups"] == 1 and g >= 0
