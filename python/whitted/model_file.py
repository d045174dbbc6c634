"""Scene.from_file: any scene file the CLI reads, by extension -- .nff
through the core's reader, .obj (+ .mtl), .ply, .stl, .gltf and .glb
through libwhitted_tools.so's model readers (Assimp; see docs/formats.md
for the material mapping and the camera and lights a file without them
gets).  Kept apart from scene.py: it needs only the tools library's
model calls, declared here.  Textures (map_Kd, map_Ks, bump, glTF base
colour, normal and metallic-roughness maps, a .glb's embedded images) go
through wt_model_textures_open / _add, the CLI's own hand-over: the
decoded texels live in C memory the handle owns, and the Scene keeps the
handle, closed (weakref.finalize) when the Scene is collected."""
import ctypes
import os
import warnings
import weakref
from ctypes import POINTER, Structure, byref, c_char_p, c_int, c_int32, c_uint32, c_void_p

from . import _ffi
from .errors import RT_ERR_NOT_FOUND, RT_ERR_PARSE, WhittedError

FORMAT_NAMES = {1: "obj", 2: "ply", 3: "stl", 4: "gltf"}
MODEL_EXTENSIONS = (".obj", ".ply", ".stl", ".gltf", ".glb")


class ModelAdded(Structure):
    """wt_model_added (tools/whitted_tools.h)."""
    _fields_ = [("objects", c_int32), ("degenerate", c_uint32), ("default_lights", c_int32)]


def _declare(t):
    for name, res, args in [
        ("wt_model_format", c_int32, [c_char_p]),
        ("wt_model_have_assimp", c_int, []),
        ("wt_model_open", c_void_p, [c_char_p, c_char_p, ctypes.c_size_t]),
        ("wt_model_close", None, [c_void_p]),
        ("wt_model_notes", c_char_p, [c_void_p]),
        ("wt_model_counts", None, [c_void_p, POINTER(c_int32)]),
        ("wt_model_capacity", None, [c_void_p, POINTER(_ffi.Capacity)]),
        ("wt_model_add", c_int, [c_void_p, c_void_p, c_int32, c_int32, POINTER(_ffi.Camera),
                                 POINTER(ModelAdded), c_char_p, ctypes.c_size_t]),
        ("wt_model_textures_open", c_void_p, [c_void_p, c_char_p, POINTER(_ffi.Capacity), c_char_p,
                                              ctypes.c_size_t]),
        ("wt_model_textures_add", c_int, [c_void_p, c_void_p, c_void_p, c_char_p, ctypes.c_size_t]),
        ("wt_model_textures_close", None, [c_void_p]),
        ("wt_nff_textures_open", c_void_p, [c_char_p, c_char_p, ctypes.c_size_t, c_char_p, ctypes.c_size_t]),
        ("wt_textures_images", c_void_p, [c_void_p, POINTER(c_int32)]),
    ]:
        f = getattr(t, name)
        f.restype = res
        f.argtypes = args


_declare(_ffi.tools)


def have_assimp():
    """True if the tools library was built with Assimp (reads models)."""
    return bool(_ffi.tools.wt_model_have_assimp())


def nff_images(scene, data, path):
    """For rt_load_nff_counted: the images NFF text names on `ft SLOT image
    PATH` lines (relative to path's directory), decoded by
    wt_nff_textures_open as wt_scene_load_nff does; (pointer, count).  The
    scene keeps the handle, closed when it is collected."""
    err = _ffi.errbuf()
    t = _ffi.tools
    tex = t.wt_nff_textures_open(os.fspath(path).encode(), data, len(data), err, len(err))
    if not tex:
        raise WhittedError(RT_ERR_PARSE, err.value.decode(errors="replace"))
    scene._nff_textures = weakref.finalize(scene, t.wt_model_textures_close, tex)
    n = c_int32()
    return t.wt_textures_images(tex, byref(n)), n.value


def load(cls, path, width=None, height=None, spd=False, extra=None):
    """See Scene.from_file."""
    from .scene import Camera  # scene.py imports this module lazily
    path = os.fspath(path)
    name = os.path.basename(path)
    ext = os.path.splitext(name)[1].lower()
    if ext in ("", ".nff"):
        return cls.from_nff(path, spd=spd, extra=extra)
    if ext not in MODEL_EXTENSIONS:
        raise WhittedError(RT_ERR_NOT_FOUND, "%s: unknown file type '%s' (expected .nff, %s)"
                           % (name, ext, ", ".join(MODEL_EXTENSIONS)))
    if not os.path.exists(path):
        raise WhittedError(RT_ERR_NOT_FOUND, "%s: no such file" % path)
    w = 640 if width is None else int(width)
    h = 480 if height is None else int(height)
    err = _ffi.errbuf()
    t = _ffi.tools
    m = t.wt_model_open(path.encode(), err, len(err))
    if not m:
        raise WhittedError(RT_ERR_PARSE, _ffi.portable_hint(err.value.decode(errors="replace")))
    try:
        notes = [n for n in (t.wt_model_notes(m) or b"").decode(errors="replace").split("\n") if n]
        counts = (c_int32 * 6)()
        t.wt_model_counts(m, counts)
        cap = _ffi.Capacity()
        t.wt_model_capacity(m, byref(cap))
        tex = t.wt_model_textures_open(m, path.encode(), byref(cap), err, len(err))
        if not tex:
            raise WhittedError(RT_ERR_PARSE, err.value.decode(errors="replace"))
        try:
            self = cls._sized(cap, extra)
        except BaseException:
            t.wt_model_textures_close(tex)
            raise
        # The scene's textures point into the handle's texels: it lives as
        # long as the scene (closed when the Scene object is collected).
        self._model_textures = weakref.finalize(self, t.wt_model_textures_close, tex)
        cam = _ffi.Camera()
        added = ModelAdded()
        if (t.wt_model_add(m, self._s, w, h, byref(cam), byref(added), err, len(err)) or
                t.wt_model_textures_add(tex, m, self._s, err, len(err))):
            self._model_textures()
            raise WhittedError(RT_ERR_PARSE, "%s: %s" % (name, err.value.decode(errors="replace")))
    finally:
        t.wt_model_close(m)
    if added.default_lights:
        notes.append("note: %s has no lights; added the default rig (docs/formats.md)" % name)
    for n in notes:
        if n.startswith("warning:"):
            warnings.warn(n, stacklevel=3)
    self.camera = Camera._from_c(cam)
    self.name = name
    self.info = {"format": FORMAT_NAMES[counts[0]], "meshes": counts[1], "materials": counts[2],
                 "lights": counts[3] or 2, "has_camera": bool(counts[4]), "triangles": counts[5],
                 "objects": added.objects, "degenerate": added.degenerate,
                 "default_lights": bool(added.default_lights), "notes": notes,
                 "width": w if width is not None else 0, "height": h if height is not None else 0}
    return self
