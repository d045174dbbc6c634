"""Indexed triangle meshes and instances from numpy (and trimesh).

Scene.add_mesh hands the arrays to rt_scene_add_mesh in one call: no
per-triangle Python loop, so a million triangles go in in a few tens of
milliseconds (the copy into the block and the checks run in C).  A
Scene's block is sized up front, so a scene with meshes needs room for
them: Scene.for_meshes(...) sizes one from the meshes themselves, or pass
meshes=, mesh_vertices=, mesh_triangles= (and mesh_normals=, mesh_uvs=,
mesh_materials=, instances=) to Scene().

trimesh (pip install trimesh) is optional: add_trimesh takes a
trimesh.Trimesh (one mesh) or a trimesh.Scene (each geometry once, each
node that places it as an instance with the node's transform).
"""
import logging
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _arrays

# What one mesh needs of the capacity: the counts rt_scene_add_mesh uses.
MESH_FIELDS = ("meshes", "mesh_vertices", "mesh_triangles", "mesh_normals", "mesh_uvs",
               "mesh_materials", "instances")


def mesh_arrays(vertices: Any, faces: Any, normals: Any = None, uvs: Any = None,
                materials: Any = None) -> Tuple[np.ndarray, np.ndarray, Optional[np.ndarray],
                                                Optional[np.ndarray], Optional[np.ndarray]]:
    """The arrays as C wants them: float32 (n, 3) vertices and normals,
    (n, 2) uvs, uint32 (m, 3) faces, int32 (m,) materials, C-contiguous.
    Shapes and dtypes are checked here (ValueError / TypeError naming the
    argument); index ranges, NaN/Inf and materials by the library."""
    v = _arrays.points2d(vertices, "add_mesh: vertices")
    f = _arrays._asarray(faces, "add_mesh: faces")
    if f.dtype.kind not in "iu":
        raise _arrays.DtypeError("add_mesh: faces: expected an integer array, got dtype %s" % f.dtype)
    if f.ndim != 2 or f.shape[1] != 3:
        raise ValueError("add_mesh: faces: expected shape (m, 3), got %s" % (f.shape,))
    if f.size and (f.min() < 0 or f.max() > 0xFFFFFFFF):
        raise ValueError("add_mesh: faces: indices must be in 0..%d (vertices), got %d..%d"
                         % (len(v) - 1, f.min(), f.max()))
    f = np.ascontiguousarray(f, dtype=np.uint32)
    n = None
    if normals is not None:
        n = _arrays.points2d(normals, "add_mesh: normals")
        if n.shape != v.shape:
            raise ValueError("add_mesh: normals: expected one per vertex, shape %s, got %s"
                             % (v.shape, n.shape))
    uv = None
    if uvs is not None:
        uv = _arrays.real(uvs, "add_mesh: uvs")
        if uv.shape != (len(v), 2):
            raise ValueError("add_mesh: uvs: expected shape (%d, 2), got %s" % (len(v), uv.shape))
    m = None
    if materials is not None:
        m = _arrays.per_item(materials, "add_mesh: materials", len(f), dtype=np.int32)
    return v, f, n, uv, m


def _counts_of(vertices, faces, normals=None, uvs=None, materials=None) -> Dict[str, int]:
    nv, nt = len(vertices), len(faces)
    return dict(meshes=1, mesh_vertices=nv, mesh_triangles=nt,
                mesh_normals=nv if normals is not None else 0,
                mesh_uvs=nv if uvs is not None else 0,
                mesh_materials=nt if materials is not None else 0, instances=0)


def mesh_capacity(*meshes: Any, smooth: bool = False) -> Dict[str, int]:
    """The capacity entries the given meshes need: each is a tuple
    (vertices, faces[, normals[, uvs[, materials]]]), a dict with those
    keys, a trimesh.Trimesh or a trimesh.Scene (its instances counted)."""
    total = {k: 0 for k in MESH_FIELDS}
    for m in meshes:
        for k, c in _capacity_one(m, smooth).items():
            total[k] += c
    return total


def _capacity_one(m: Any, smooth: bool) -> Dict[str, int]:
    if _is_trimesh_scene(m):
        total = {k: 0 for k in MESH_FIELDS}
        for g in m.geometry.values():
            if _is_trimesh(g):
                for k, c in _capacity_one(g, smooth).items():
                    total[k] += c
        total["instances"] += len(m.graph.nodes_geometry)
        return total
    if _is_trimesh(m):
        uv = _trimesh_uvs(m)
        return _counts_of(m.vertices, m.faces, m.vertices if smooth else None, uv)
    if isinstance(m, dict):
        return _counts_of(m["vertices"], m["faces"], m.get("normals"), m.get("uvs"), m.get("materials"))
    return _counts_of(*m)


def _is_trimesh(m: Any) -> bool:
    return type(m).__name__ == "Trimesh" and hasattr(m, "faces") and hasattr(m, "vertices")


def _is_trimesh_scene(m: Any) -> bool:
    return type(m).__name__ == "Scene" and hasattr(m, "graph") and hasattr(m, "geometry")


def _trimesh_uvs(m: Any) -> Optional[np.ndarray]:
    uv = getattr(getattr(m, "visual", None), "uv", None)
    return None if uv is None or len(uv) != len(m.vertices) else np.asarray(uv)


def _trimesh_colour(m: Any) -> Optional[Tuple[float, float, float]]:
    """The mesh's main colour as linear-ish floats in 0..1 (trimesh's
    ColorVisuals main_color, RGBA uint8), or None."""
    visual = getattr(m, "visual", None)
    try:
        c = visual.main_color if getattr(visual, "kind", None) in ("face", "vertex") else None
    except Exception:   # texture visuals and the like
        c = None
    if c is None:
        mat = getattr(visual, "material", None)
        c = getattr(mat, "main_color", None)
    if c is None:
        return None
    c = np.asarray(c, dtype=float)[:3] / 255.0
    return (float(c[0]), float(c[1]), float(c[2]))


class _NoSparseFallbackNote(logging.Filter):
    """Drops trimesh's "unable to use sparse matrix, falling back!"
    warning (logged with a traceback when scipy is missing)."""

    def filter(self, record: logging.LogRecord) -> bool:
        return "unable to use sparse matrix" not in record.getMessage()


def trimesh_vertex_normals(g: Any) -> np.ndarray:
    """g.vertex_normals (the file's, or trimesh's angle-weighted ones).
    trimesh computes them with scipy.sparse when it can; without scipy it
    logs a warning with a full traceback and computes the same normals by a
    loop.  Here that warning is silenced (only it, and only where scipy is
    missing): installing scipy is a speed-up, not a fix."""
    try:
        import scipy.sparse  # noqa: F401
        return np.asarray(g.vertex_normals)
    except ImportError:
        pass
    import trimesh.geometry
    log = getattr(trimesh.geometry, "log", None) or logging.getLogger("trimesh")
    quiet = _NoSparseFallbackNote()
    log.addFilter(quiet)
    try:
        return np.asarray(g.vertex_normals)
    finally:
        log.removeFilter(quiet)


def add_trimesh(scene: Any, mesh: Any, material: Optional[int] = None, smooth: bool = False) -> List[int]:
    """Adds a trimesh.Trimesh (one mesh) or trimesh.Scene (each geometry
    once, kept as a prototype, and placed by an instance at every node
    that shows it, with the node's 4 x 4 world transform).  material None:
    a matte material of the mesh's main colour (grey without one).
    smooth: per-vertex normals (trimesh's vertex_normals) for smooth
    shading; off by default, since a faceted file (STL) would be rounded
    across its edges.  Returns the object ids (of the mesh, or of the
    instances)."""
    if _is_trimesh_scene(mesh):
        ids, protos = [], {}
        for name, g in mesh.geometry.items():
            if not _is_trimesh(g) or len(g.faces) == 0:
                continue
            pid = scene._add_trimesh_one(g, material, smooth)
            scene.set_mesh_visible(pid, False)
            protos[name] = pid
        for node in mesh.graph.nodes_geometry:
            transform, name = mesh.graph[node]
            if name in protos:
                ids.append(scene.add_instance(protos[name], np.asarray(transform)))
        return ids
    if not _is_trimesh(mesh):
        raise TypeError("add_trimesh: expected a trimesh.Trimesh or trimesh.Scene, got %s"
                        % type(mesh).__name__)
    return [scene._add_trimesh_one(mesh, material, smooth)]


def affine(transform: Any) -> np.ndarray:
    """A (3, 4) float32 row-major affine map from a (3, 4) or (4, 4)
    array (whose last row must then be 0 0 0 1)."""
    t = _arrays.real(transform, "add_instance: transform")
    if t.shape == (4, 4):
        if not np.array_equal(t[3], np.array([0, 0, 0, 1], dtype=t.dtype)):
            raise ValueError("add_instance: transform: a 4 x 4 matrix must end in the row 0 0 0 1 "
                             "(projective maps are not affine), got %s" % (t[3].tolist(),))
        t = t[:3]
    if t.shape != (3, 4):
        raise ValueError("add_instance: transform: expected shape (3, 4) or (4, 4), got %s" % (t.shape,))
    return np.ascontiguousarray(t, dtype=np.float32)
