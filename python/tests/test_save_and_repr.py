"""What a new user met (issue 22's trial): save() into a folder that does
not exist names the file and the folder, layers= that is not a dict is a
TypeError, and a Scene's repr counts its meshes and instances."""
import numpy as np
import pytest

import whitted


def _image():
    s = whitted.Scene.builtin("default")
    return s.render(16, 12)


def test_save_into_a_missing_folder_names_it(tmp_path):
    out = tmp_path / "nope" / "x.png"
    with pytest.raises(FileNotFoundError, match="nope"):
        _image().save(str(out))
    assert not (tmp_path / "nope").exists()


def test_layers_must_be_a_dict(tmp_path):
    if not whitted.exr_available():
        pytest.skip("built without OpenEXR")
    with pytest.raises(TypeError, match="dict"):
        _image().save(str(tmp_path / "x.exr"), layers=["depth", "normal"])


def test_repr_counts_meshes_and_instances():
    s = whitted.Scene(meshes=1, mesh_vertices=3, mesh_triangles=1, instances=1)
    m = s.add_material(0.5)
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    f = np.array([[0, 1, 2]])
    mesh = s.add_mesh(v, f, material=m)
    s.add_instance(mesh, np.hstack([np.eye(3), [[2.0], [0.0], [0.0]]]))
    r = repr(s)
    assert "1 mesh, 1 instance," in r, r   # not "1 meshe"
