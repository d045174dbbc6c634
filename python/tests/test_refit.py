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
