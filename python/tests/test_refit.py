"""Moving geometry after commit: update_sphere / update_mesh, then refit()
(or rebuild()).  Hits are checked against where the geometry
was moved to (analytic), not against an earlier run."""
import numpy as np
import pytest

import whitted


def _scene():
    s = whitted.Scene()
    m = s.add_material(0.7)
    ids = [s.add_sphere((x, 0.0, 0.0), 0.4, m) for x in (-2.0, 0.0, 2.0)]
    s.add_point_light((0, 5, 5), 1.0)
    s.commit()
    return s, ids


def test_moved_sphere_is_hit_where_it_went():
    s, ids = _scene()
    down = np.array([[0.0, 0.0, -1.0]])
    assert s.intersect(np.array([[5.0, 0.0, 5.0]]), down)["object"][0] == -1
    s.update_sphere(ids[2], (5.0, 0.0, 0.0), 0.5)
    with pytest.raises(whitted.WhittedError, match="refit"):
        s.intersect(np.array([[5.0, 0.0, 5.0]]), down)   # stale until refit
    s.refit()
    h = s.intersect(np.array([[5.0, 0.0, 5.0]]), down)
    assert h["object"][0] == ids[2]
    assert abs(float(h["t"][0]) - 4.5) < 1e-5             # top of the sphere at z = 0.5
    # rebuild instead of refit gives the same answer
    s.update_sphere(ids[2], (5.0, 0.0, 1.0), 0.5)
    s.rebuild()
    assert abs(float(s.intersect(np.array([[5.0, 0.0, 5.0]]), down)["t"][0]) - 3.5) < 1e-5


def test_bad_updates_raise_and_change_nothing():
    s, ids = _scene()
    with pytest.raises(whitted.WhittedError):
        s.update_sphere(ids[0], (np.nan, 0, 0), 1.0)
    with pytest.raises(whitted.WhittedError):
        s.update_sphere(12345, (0, 0, 0), 1.0)
    h = s.intersect(np.array([[-2.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -1.0]]))
    assert h["object"][0] == ids[0]
    with pytest.raises(ValueError):
        s.update_mesh(0, np.zeros((4, 2)))


def test_update_mesh_refuses_non_real_vertices():
    """update_mesh checks dtypes like add_mesh: bool or complex vertices
    are not silently cast to float32 (which would move the mesh)."""
    s = whitted.Scene(meshes=1, mesh_vertices=3, mesh_triangles=1)
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    mid = s.add_mesh(v, [[0, 1, 2]], material=s.add_material(0.5))
    s.commit()
    for bad in (v.astype(bool), v.astype(np.complex128)):
        with pytest.raises(ValueError, match="update_mesh: vertices.*dtype"):
            s.update_mesh(mid, bad)
    s.update_mesh(mid, v.astype(np.float64) + 0.5)   # float64 is converted
    s.refit()
