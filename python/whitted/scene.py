"""Scene: a whitted scene inside a Python-owned memory block.

The block is a ctypes buffer sized by the library itself (rt_scene_bytes of
a capacity, which rt_nff_capacity / rt_builtin_capacity compute for files
and built-ins); the rt_scene handle points into it, so the Scene object
keeps it alive and nothing is ever freed behind the library's back.
"""
from __future__ import annotations

import ctypes
import math
import mmap
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from ctypes import byref
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _arrays, _ffi, _run
from . import mesh as _mesh
from .errors import (RT_ERR_INVALID_ARG, RT_ERR_NO_MEMORY, RT_ERR_NOT_FOUND, RT_ERR_RANGE,  # noqa: F401
                     RT_HIT, WhittedError)
from .hits import HIT_DTYPE, RAY_DTYPE, Hit, Hits
from .image import Image, RenderStats, new_image

Vec = Union[float, Sequence[float], np.ndarray]   # a 3-vector, or one number for grey

# Default capacity of Scene(): room for a few thousand primitives, about
# half a megabyte of block (the exact size is rt_scene_bytes of this).
DEFAULT_CAPACITY = dict(materials=64, spheres=1024, planes=16, triangles=4096, normals=1024,
                        polygons=64, polygon_vertices=1024, cones=256, lights=16, textures=16)
CAPACITY_FIELDS = tuple(f[0] for f in _ffi.Capacity._fields_)
NFF_PIECE_BYTES = 1 << 19   # text per piece, as tools/nff_pieces.c
SETTINGS_FIELDS = tuple(f[0] for f in _ffi.Settings._fields_)


@dataclass
class Camera:
    """Camera as rt_camera (`eye` is C's `from`, a Python keyword).
    projection "pinhole" (the default): fov is the full vertical angle in
    degrees between the centres of the top and bottom pixel rows.
    projection "ortho" (or "orthographic"): parallel rays along at - eye,
    ortho_height scene units between those row centres; fov is not read."""
    eye: tuple = (0.0, 0.0, 5.0)
    at: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov: float = 45.0
    hither: float = 0.0
    ortho_height: float = 0.0      # projection="ortho": this many scene units tall
    aperture: float = 0.0          # thin-lens radius; 0 = pinhole
    focal_distance: float = 0.0    # 0 = |at - eye|
    projection: str = "pinhole"    # or "ortho"

    def _projection(self):
        p = self.projection
        if isinstance(p, str):
            name = "ortho" if p.lower() == "orthographic" else p.lower()
            if name not in _ffi.PROJECTION_NAMES:
                raise WhittedError(RT_ERR_INVALID_ARG, "camera: projection must be 'pinhole' or 'ortho', got %r"
                                   % (p,))
            return _ffi.PROJECTION_NAMES.index(name)
        return int(p)

    def _c(self):
        return _ffi.Camera(_ffi.vec3(self.eye, "camera eye"), _ffi.vec3(self.at, "camera at"),
                           _ffi.vec3(self.up, "camera up"), float(self.fov), float(self.hither),
                           float(self.ortho_height), float(self.aperture),
                           float(self.focal_distance), self._projection())

    @classmethod
    def _from_c(cls, c):
        p = c.projection
        return cls(_ffi.tup(c.from_), _ffi.tup(c.at), _ffi.tup(c.up), c.fov, c.hither, c.ortho_height,
                   c.aperture, c.focal_distance,
                   _ffi.PROJECTION_NAMES[p] if 0 <= p < len(_ffi.PROJECTION_NAMES) else p)


def _enum(key, value):
    """A settings enum from its C value or its name ("jitter")."""
    names = _ffi.ENUMS.get(key)
    if names and isinstance(value, str):
        try:
            return names.index(value.lower())
        except ValueError:
            raise WhittedError(RT_ERR_RANGE, "settings: %s must be one of %s, got %r"
                               % (key, ", ".join(names), value)) from None
    return value


def _name(names, value, what):
    """The index of value in names, else a ValueError listing them."""
    try:
        return names.index(value)
    except ValueError:
        raise WhittedError(RT_ERR_INVALID_ARG, "%s must be one of %s, got %r"
                           % (what, ", ".join(names), value)) from None


def _falloff(value):
    if isinstance(value, str):
        try:
            return _ffi.FALLOFF_NAMES.index(value.lower())
        except ValueError:
            raise WhittedError(RT_ERR_INVALID_ARG, "falloff must be one of %s, got %r"
                               % (", ".join(_ffi.FALLOFF_NAMES), value)) from None
    return int(value)


class Scene:
    """A scene: add materials, objects and lights, then render or query.

    Scene(capacity=None, **counts) makes an empty scene with room for
    DEFAULT_CAPACITY objects; `capacity` (a dict) or keyword counts
    (spheres=10000, ...) override single entries.  Adds raise
    WhittedError(RT_ERR_NO_MEMORY) when a capacity is full.  The scene is
    committed (its BVH built) on the first render or query; adds after
    that raise WhittedError(RT_ERR_COMMITTED).

    A committed scene may be rendered and queried from several Python
    threads at once: every call releases the GIL while in C.
    """

    def __init__(self, capacity: Optional[Dict[str, int]] = None, **counts: int):
        cap = dict(DEFAULT_CAPACITY)
        cap.update(capacity or {})
        cap.update(counts)
        self._setup(cap)

    # ---------------------------------------------------------- plumbing
    def _setup(self, cap):
        unknown = set(cap) - set(CAPACITY_FIELDS)
        if unknown:
            raise TypeError("unknown capacity fields: %s (known: %s)"
                            % (", ".join(sorted(unknown)), ", ".join(CAPACITY_FIELDS)))
        for k, v in cap.items():
            if not 0 <= int(v) <= 0x7fffffff:
                raise ValueError("capacity %s must be 0..2^31-1, got %r" % (k, v))
        c = _ffi.Capacity(**{k: int(v) for k, v in cap.items()})
        self._init_block(c)

    def _init_block(self, c):
        nbytes = _ffi.lib.rt_scene_bytes(byref(c))
        if nbytes == 0:
            raise WhittedError(RT_ERR_RANGE, "capacity too large to size a scene block")
        # The block: Python owns it, the library only writes inside it.
        # Not zeroed (the library writes what it reads, as the CLI's malloc'd
        # block): create_string_buffer zeroed every page of a 400 MB block
        # for a 1M-triangle file before the first triangle.
        self._block = np.empty(nbytes, dtype=np.uint8)
        self._bytes = nbytes
        self._capacity = c
        handle = ctypes.c_void_p()
        e = _ffi.lib.rt_scene_init_abi(self._block.ctypes.data_as(ctypes.c_void_p), nbytes, byref(c),
                                       _ffi.ABI_CHECK, byref(handle))
        if e:
            raise _ffi.fail(e, "rt_scene_init_abi: " + _ffi.fail(e).message)
        self._s = handle
        self._committed = False
        self._lock = threading.Lock()
        self.camera = None        # Camera from a file's view or a built-in
        self.info = None          # NffInfo fields as a dict, for NFF scenes
        self.spd = False          # loaded with SPD lighting: render uses the SPD procedure
        self.nff = False          # loaded from NFF: images save with encoding "linear" by default
        self.name = None
        self.skipped_triangles = {}   # mesh object id -> degenerate triangles skipped

    def _check(self, r, what=None):
        """r if >= 0, else raises with the scene's last error message."""
        if r < 0:
            msg = _ffi.lib.rt_scene_last_error(self._s).decode(errors="replace")
            raise _ffi.fail(r, msg or (what or "") + ": " + _ffi.fail(r).message)
        return r

    @property
    def capacity(self) -> Dict[str, int]:
        """The counts the scene's block was sized for (rt_capacity fields)."""
        return {k: getattr(self._capacity, k) for k in CAPACITY_FIELDS}

    @property
    def block_bytes(self) -> int:
        """Size of the memory block the scene lives in."""
        return self._bytes

    def counts(self) -> Dict[str, int]:
        """What the scene holds now: a dict like capacity plus bytes_used."""
        used = _ffi.Capacity()
        nb = ctypes.c_size_t()
        self._check(_ffi.lib.rt_scene_counts(self._s, byref(used), byref(nb)), "counts")
        d = {k: getattr(used, k) for k in CAPACITY_FIELDS}
        d["bytes_used"] = nb.value
        return d

    @property
    def committed(self) -> bool:
        """True once the BVH is built (after commit() or a render or query)."""
        return self._committed

    def commit(self) -> "Scene":
        """Builds the BVH; idempotent.  Render and queries call it."""
        # Locked: renders from several Python threads may all find the
        # scene open, and two BVH builds in one block must not overlap.
        with self._lock:
            if not self._committed:
                # On every core (libwhitted_tools' thread pool through
                # rt_scene_commit_parallel): the tree is the same as a
                # one-thread build's.
                self._check(_ffi.tools.wt_scene_commit(self._s), "commit")
                self._committed = True
        return self

    # ------------------------------------------------ moving geometry
    def update_sphere(self, sphere: int, center: Vec, radius: float) -> None:
        """Moves a sphere of a committed scene; call refit() (or
        rebuild()) before the next render or query, which until then raise."""
        self.commit()
        self._check(_ffi.lib.rt_scene_update_sphere(self._s, int(sphere), _ffi.vec3(center, "center"),
                                                    float(radius)), "update_sphere")

    def update_mesh(self, mesh: int, vertices: Any) -> None:
        """Replaces a committed mesh's vertex positions: an (n, 3) array of
        its n vertices (float64 is converted to float32); then refit()."""
        v = _arrays.points2d(vertices, "update_mesh: vertices")
        self.commit()
        self._check(_ffi.lib.rt_scene_update_mesh(self._s, int(mesh), v.ctypes.data, v.shape[0]),
                    "update_mesh")

    def refit(self) -> "Scene":
        """Refits the trees to update_sphere / update_mesh in linear time
        (faster than a rebuild; the tree fits large motions less well)."""
        with self._lock:
            self._check(_ffi.lib.rt_scene_refit(self._s), "refit")
        return self

    def rebuild(self) -> "Scene":
        """Rebuilds the trees after updates (slower than refit(); the tree
        is then the one a new scene with this geometry would get)."""
        with self._lock:
            self._check(_ffi.tools.wt_scene_commit(self._s), "rebuild")
        return self

    # ---------------------------------------------------------- loaders
    @classmethod
    def _sized(cls, cap, extra):
        """An uninitialised-by-__init__ Scene with the library's capacity
        cap plus extra entries (a dict) for objects added after loading."""
        for k, v in (extra or {}).items():
            if k not in CAPACITY_FIELDS:
                raise TypeError("unknown capacity field %r" % k)
            setattr(cap, k, getattr(cap, k) + int(v))
        self = cls.__new__(cls)
        self._init_block(cap)
        return self

    @classmethod
    def from_nff_text(cls, text: Union[str, bytes], name: Optional[str] = None, spd: bool = False,
                      extra: Optional[Dict[str, int]] = None, images_dir: Optional[str] = None) -> "Scene":
        """A scene from NFF text (str or bytes).  name is used in error
        messages ("gears.nff:17: ..."); spd=True applies the SPD light
        intensities and makes render() follow the SPD procedure.  The
        files of `ft SLOT image PATH` lines are read relative to
        images_dir (default: the current directory; from_nff: the file's)."""
        data = text.encode() if isinstance(text, str) else bytes(text)
        return cls._from_nff_data(data, name, spd, extra, images_dir)

    @staticmethod
    def _read_pieces(data, threads):
        """The pieces of a large text read on threads (rt_nff_read_piece;
        ctypes lets go of the GIL for each call), while this thread runs
        the size scan: (pool, read, blocks): read(k) fills blocks[k]; or None
        to read the text alone.  Pieces of half a megabyte cut anywhere (the reader starts
        at the next `p` line; docs/nff.md, "Reading in pieces")."""
        n_bytes = len(data)
        threads = threads if threads else (os.cpu_count() or 1)
        if threads < 2 or n_bytes < 2 * NFF_PIECE_BYTES:
            return None
        text = ctypes.addressof(data) if isinstance(data, ctypes.Array) else \
            ctypes.cast(ctypes.c_char_p(data), ctypes.c_void_p).value
        n = (n_bytes + NFF_PIECE_BYTES - 1) // NFF_PIECE_BYTES
        cut = [min(k * NFF_PIECE_BYTES, n_bytes) for k in range(n + 1)]
        blocks: List[Any] = [None] * n

        def read(k):
            size = _ffi.lib.rt_nff_piece_bytes(cut[k + 1] - cut[k])
            b = np.empty(size // 8 + 1, dtype=np.uint64)   # 8-byte aligned; pages touched only as used
            if _ffi.lib.rt_nff_read_piece(text, n_bytes, cut[k], cut[k + 1], b.ctypes.data, size) == 0:
                blocks[k] = b
        return ThreadPoolExecutor(min(threads, n)), read, blocks

    @classmethod
    def _from_nff_data(cls, data, name, spd, extra, images_dir, threads=None) -> "Scene":
        """from_nff_text of data: bytes, or a ctypes char array over a
        mapped file (from_nff)."""
        cap = _ffi.Capacity()
        pieces = cls._read_pieces(data, threads)
        futures = None
        if pieces:
            pool, read, blocks = pieces
            futures = [pool.submit(read, k) for k in range(len(blocks))]
        # Sized by a scan that reads no numbers (as the CLI does); the load
        # is the one real reading and names the line of any error.
        _ffi.lib.rt_nff_capacity_bound(data, len(data), byref(cap))
        if pieces:
            for f in futures:
                f.result()
            pool.shutdown()
            addresses = [b.ctypes.data if b is not None else None for b in blocks]
            get = _ffi.PIECE_FN(lambda ud, k: addresses[k])
        counted = _ffi.Capacity.from_buffer_copy(cap)  # before extra is added
        try:
            self = cls._sized(cap, extra)
            images, n_images = None, 0
            if counted.textures:   # `ft ... image` files, decoded as the CLI does them
                from .model_file import nff_images
                images, n_images = nff_images(self, data, os.path.join(images_dir or "", name or "scene.nff"))
        except (WhittedError, MemoryError):
            # A syntax error of the text comes first, as it did when the
            # counting pass ran before anything else.
            _raise_syntax_error(data, name)
            raise
        cam = _ffi.Camera()
        info = _ffi.NffInfo()
        if pieces:
            e = _ffi.lib.rt_load_nff_pieces(self._s, data, len(data), name.encode() if name else None,
                                            int(bool(spd)), byref(cam), byref(info), images, n_images,
                                            byref(counted), len(blocks), get, None)
        else:
            e = _ffi.lib.rt_load_nff_counted(self._s, data, len(data), name.encode() if name else None,
                                             int(bool(spd)), byref(cam), byref(info), images, n_images,
                                             byref(counted))
        self._check(e, name or "nff")
        self.info = {f[0]: getattr(info, f[0]) for f in _ffi.NffInfo._fields_}
        self.camera = Camera._from_c(cam) if info.has_view else None
        self.spd = bool(spd)
        self.nff = True
        self.name = name
        return self

    @classmethod
    def from_nff(cls, path: Union[str, "os.PathLike[str]"], spd: bool = False,
                 extra: Optional[Dict[str, int]] = None, threads: Optional[int] = None) -> "Scene":
        """A scene from an NFF file; see from_nff_text.  A file of 1 MiB or
        more is read on threads (None: all cores; 1: this one), as the CLI
        reads it: the same scene and errors."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                size = os.fstat(f.fileno()).st_size
                if size < (1 << 20):
                    data = f.read()
                else:
                    # A large file is mapped, not copied (as the CLI's
                    # wt_map_file): the library reads the page cache's pages.
                    mm = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_COPY)
                    data = None
        except OSError as e:
            raise WhittedError(RT_ERR_NOT_FOUND, "%s: %s" % (path, e.strerror)) from None
        if data is not None:
            return cls.from_nff_text(data, name=os.path.basename(path), spd=spd, extra=extra,
                                     images_dir=os.path.dirname(path))
        buf = (ctypes.c_char * size).from_buffer(mm)
        err = None
        try:
            return cls._from_nff_data(buf, os.path.basename(path), spd, extra, os.path.dirname(path), threads)
        except BaseException as e:
            # The traceback's frames hold the buffer, and a mapping with
            # a buffer on it cannot close: raised again without them.
            err = e.with_traceback(None)
            err.__context__ = None
        finally:
            del buf
            mm.close()
        assert err is not None
        raise err

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"], width: Optional[int] = None,
                  height: Optional[int] = None, spd: bool = False,
                  extra: Optional[Dict[str, int]] = None) -> "Scene":
        """A scene from any file the CLI reads, by extension: .nff (as
        from_nff), or a model (.obj with its .mtl, .ply, .stl, .gltf, .glb;
        through libwhitted_tools.so and Assimp, docs/formats.md).  A model
        without a camera gets one framing it for a width x height image
        (default 640x480), one without lights the default rig.  scene.info
        holds what was read (format, triangles, notes ...); a missing MTL
        is a warnings.warn and the default material.  Raises WhittedError
        naming the file (RT_ERR_PARSE: unreadable, truncated, bad indices;
        RT_ERR_NOT_FOUND: no file, unknown extension)."""
        from .model_file import load
        return load(cls, path, width=width, height=height, spd=spd, extra=extra)

    @classmethod
    def builtin(cls, name: str = "default", extra: Optional[Dict[str, int]] = None) -> "Scene":
        """A built-in scene (see builtin_names()) with its camera."""
        cap = _ffi.Capacity()
        e = _ffi.lib.rt_builtin_capacity(name.encode(), byref(cap))
        if e:
            raise _ffi.fail(e, "no built-in scene %r (known: %s)"
                            % (name, ", ".join(builtin_names())))
        self = cls._sized(cap, extra)
        cam = _ffi.Camera()
        self._check(_ffi.lib.rt_load_builtin(self._s, name.encode(), byref(cam)), name)
        self.camera = Camera._from_c(cam)
        self.name = name
        return self

    # ---------------------------------------------------------- textures
    def add_texture(self, pixels=None, *, kind="image", srgb=None, wrap="repeat", filter="bilinear",
                    scale=(1.0, 1.0), offset=(0.0, 0.0), colors=((0, 0, 0), (1, 1, 1)),
                    frequency=1.0, octaves=1):
        """Adds a texture and returns its id.  kind "image": pixels is a
        numpy array (H, W) or (H, W, C) with C in 1..4, uint8 (sRGB colour
        unless srgb=False: height and normal maps) or float32 (linear;
        float64 is converted to float32); any other dtype (uint16, int,
        bool, ...) raises a ValueError, its scale being unknown; row 0 is the top (v = 0).  The scene keeps a reference to the
        array, whose memory the library reads while rendering.  kind
        "checker" / "noise": two colours, noise frequency (features per
        scene unit) and octaves.  scale and offset map the surface's (u, v)
        to texture coordinates (see rt_texture in whitted.h)."""
        t = _ffi.Texture()
        t.wrap = _name(_ffi.WRAP_NAMES, wrap, "add_texture: wrap")
        t.filter = _name(_ffi.TEXFILTER_NAMES, filter, "add_texture: filter")
        t.scale_u, t.scale_v = float(scale[0]), float(scale[1])
        t.offset_u, t.offset_v = float(offset[0]), float(offset[1])
        t.color0 = _ffi.vec3(colors[0], "texture color0")
        t.color1 = _ffi.vec3(colors[1], "texture color1")
        t.frequency, t.octaves = float(frequency), int(octaves)
        keep = None
        kinds = ("image", "checker", "noise")
        _name(kinds, kind, "add_texture: kind")
        if kind == "image":
            if np is None:
                raise WhittedError(RT_ERR_INVALID_ARG, "image textures need numpy")
            keep = _arrays.texture_pixels(pixels)
            t.format = (1 if srgb is False else 0) if keep.dtype == np.uint8 else 2
            t.kind = _ffi.RT_TEX_IMAGE
            t.height, t.width, t.channels = keep.shape
            t.pixels = keep.ctypes.data
        else:
            t.kind = {"checker": _ffi.RT_TEX_CHECKER, "noise": _ffi.RT_TEX_NOISE}[kind]
        tid = self._check(_ffi.lib.rt_scene_add_texture(self._s, byref(t)), "add_texture")
        if keep is not None:
            if not hasattr(self, "_texture_arrays"):
                self._texture_arrays = []
            self._texture_arrays.append(keep)
        return tid

    def set_material_map(self, material, slot, texture, strength=1.0):
        """Takes a material's colour (slot "ambient", "diffuse", "specular",
        "reflective", "transmissive"; multiplied) or its bump ("bump",
        height = strength x texture), normal map ("normal") or Phong
        exponent ("shininess", multiplied by the first channel) from a
        texture; texture -1 removes it."""
        slot_id = _name(_ffi.MAP_SLOTS, slot, "set_material_map: slot")
        self._check(_ffi.lib.rt_scene_set_material_map(self._s, int(material), slot_id, int(texture),
                                                       float(strength)), "set_material_map")

    # ---------------------------------------------------------- editing
    def set_background(self, color: Vec) -> None:
        """Colour of rays that miss everything (default black)."""
        self._check(_ffi.lib.rt_scene_set_background(self._s, _ffi.vec3(color, "background")))

    def set_ambient(self, color: Vec) -> None:
        """Ambient light La (default 0.1 grey)."""
        self._check(_ffi.lib.rt_scene_set_ambient(self._s, _ffi.vec3(color, "ambient")))

    def add_material(self, color=None, *, ambient=None, diffuse=None, specular=None,
                     shininess=None, reflective=None, transmissive=None, ior=None,
                     absorption=None, fresnel=False, gloss_reflect=None, gloss_refract=None):
        """Adds a material and returns its id.  Unset fields keep
        rt_material_default (matte grey: kd = ka = 0.8).  color, when
        given, is the diffuse and ambient colour unless those are given.
        Colours are 3 numbers or one number for grey.  gloss_reflect and
        gloss_refract are Phong exponents of glossy lobes (0 = sharp)."""
        m = _ffi.Material()
        _ffi.lib.rt_material_default(byref(m))
        if color is not None:
            diffuse = color if diffuse is None else diffuse
            ambient = color if ambient is None else ambient
        for k, v in (("ambient", ambient), ("diffuse", diffuse), ("specular", specular),
                     ("reflective", reflective), ("transmissive", transmissive),
                     ("absorption", absorption)):
            if v is not None:
                setattr(m, k, _ffi.vec3(v, k))
        if shininess is not None:
            m.shininess = float(shininess)
        if ior is not None:
            m.ior = float(ior)
        if gloss_reflect is not None:
            m.gloss_reflect = float(gloss_reflect)
        if gloss_refract is not None:
            m.gloss_refract = float(gloss_refract)
        if fresnel:
            m.flags |= _ffi.RT_MAT_FRESNEL
        return self._check(_ffi.lib.rt_scene_add_material(self._s, byref(m)), "add_material")

    def add_sphere(self, center: Vec, radius: float, material: int,
                   inside_visible: bool = False) -> int:
        """Adds a sphere and returns its object id.  inside_visible: seen
        from inside too (for an opaque sphere a ray starts in)."""
        return self._check(_ffi.lib.rt_scene_add_sphere(
            self._s, _ffi.vec3(center, "center"), float(radius), int(material),
            int(bool(inside_visible))), "add_sphere")

    def add_plane(self, point: Vec, normal: Vec, material: int) -> int:
        """Adds an infinite plane through point (normal need not be unit)."""
        return self._check(_ffi.lib.rt_scene_add_plane(
            self._s, _ffi.vec3(point, "point"), _ffi.vec3(normal, "normal"), int(material)),
            "add_plane")

    def add_triangle(self, a: Vec, b: Vec, c: Vec, material: int,
                     normals: Optional[Sequence[Vec]] = None) -> int:
        """Counter-clockwise a, b, c seen from the front; normals: None or
        3 vertex normals for smooth shading."""
        v = (_ffi.Vec3 * 3)(_ffi.vec3(a, "a"), _ffi.vec3(b, "b"), _ffi.vec3(c, "c"))
        n = None
        if normals is not None:
            if len(normals) != 3:
                raise ValueError("normals: expected 3 vertex normals")
            n = (_ffi.Vec3 * 3)(*(_ffi.vec3(x, "normal") for x in normals))
        return self._check(_ffi.lib.rt_scene_add_triangle(self._s, v, n, int(material)),
                           "add_triangle")

    def add_polygon(self, vertices: Any, material: int) -> int:
        """Planar polygon of >= 3 vertices, convex or not."""
        vs = [_ffi.vec3(x, "vertex") for x in vertices]
        arr = (_ffi.Vec3 * max(len(vs), 1))(*vs)
        return self._check(_ffi.lib.rt_scene_add_polygon(self._s, arr, len(vs), int(material)),
                           "add_polygon")

    def add_cone(self, base: Vec, base_radius: float, apex: Vec, apex_radius: float,
                 material: int, inside_visible: bool = False) -> int:
        """Open cone or cylinder (no caps)."""
        return self._check(_ffi.lib.rt_scene_add_cone(
            self._s, _ffi.vec3(base, "base"), float(base_radius), _ffi.vec3(apex, "apex"),
            float(apex_radius), int(material), int(bool(inside_visible))), "add_cone")

    def add_cylinder(self, base: Vec, apex: Vec, radius: float, material: int,
                     inside_visible: bool = False) -> int:
        """Open cylinder: a cone with equal radii."""
        return self.add_cone(base, radius, apex, radius, material, inside_visible)

    # ------------------------------------------------- meshes, instances
    @classmethod
    def for_meshes(cls, *meshes: Any, smooth: bool = False, capacity=None, **counts) -> "Scene":
        """An empty Scene with room for these meshes on top of
        DEFAULT_CAPACITY (or capacity) and counts: each a tuple (vertices,
        faces[, normals[, uvs[, materials]]]), a dict with those keys, a
        trimesh.Trimesh or a trimesh.Scene (smooth as add_trimesh's)."""
        cap = dict(DEFAULT_CAPACITY)
        cap.update(capacity or {})
        cap.update(counts)
        for k, v in _mesh.mesh_capacity(*meshes, smooth=smooth).items():
            cap[k] = cap.get(k, 0) + v
        return cls(cap)

    def add_mesh(self, vertices: Any, faces: Any, normals: Any = None, uvs: Any = None,
                 material: int = 0, materials: Any = None) -> int:
        """An indexed triangle mesh in one call (rt_scene_add_mesh): vertices
        (n, 3), faces (m, 3) integer indices, counter-clockwise from the
        front; optional per-vertex normals (n, 3) and texture coordinates
        uvs (n, 2); one material, or materials: one id per face.  float64
        is converted to float32.  Degenerate faces (repeated index, zero
        area) are skipped; their count is skipped_triangles[id].  Needs
        mesh room in the scene's capacity (Scene.for_meshes).  Returns the
        object id; hits report the face index as `primitive`."""
        v, f, n, uv, m = _mesh.mesh_arrays(vertices, faces, normals, uvs, materials)
        deg = ctypes.c_uint32(0)
        r = _ffi.lib.rt_scene_add_mesh(
            self._s, v.ctypes.data, len(v), None if n is None else n.ctypes.data,
            None if uv is None else uv.ctypes.data, f.ctypes.data, len(f), int(material),
            None if m is None else m.ctypes.data, byref(deg))
        if r == RT_ERR_NO_MEMORY:
            msg = _ffi.lib.rt_scene_last_error(self._s).decode(errors="replace")
            raise _ffi.fail(r, msg + " (size the scene for its meshes: Scene.for_meshes(...), or "
                            "Scene(meshes=, mesh_vertices=, mesh_triangles=, ...))")
        self._check(r, "add_mesh")
        self.skipped_triangles[r] = deg.value
        return r

    def add_instance(self, mesh: int, transform: Any, material: Optional[int] = None) -> int:
        """Places mesh (an id from add_mesh, or a group from add_group)
        again under an affine map, a
        (3, 4) or (4, 4) array (world = A local + b), any invertible A:
        rotation, non-uniform scale, mirroring.  The mesh is stored once;
        an instance costs a few hundred bytes (capacity: instances).
        material None keeps the mesh's own.  Returns the object id."""
        xf = _mesh.affine(transform)
        return self._check(_ffi.lib.rt_scene_add_instance(
            self._s, int(mesh), xf.ctypes.data_as(ctypes.POINTER(ctypes.c_float)),
            -1 if material is None else int(material)), "add_instance")

    def add_group(self, meshes: Any) -> int:
        """A group of meshes (ids from add_mesh) that add_instance places
        as a whole (rt_scene_add_group): the group is stored once, each
        instance of it costs one instance record.  Only meshes can be
        members; the group itself is not drawn.  Needs capacity groups=
        and group_members=.  Hits on an instance of it report the
        instance as object and the member as mesh.  Returns the id.
        The ids must be integers (a list, tuple or integer array): a float
        or bool raises DtypeError (a TypeError and a ValueError)."""
        ids = [int(m) for m in _arrays.ids(meshes, "add_group: meshes")]
        arr = (ctypes.c_int32 * max(1, len(ids)))(*ids)
        return self._check(_ffi.lib.rt_scene_add_group(self._s, arr, len(ids)), "add_group")

    def set_mesh_visible(self, mesh: int, visible: bool) -> None:
        """visible False: the mesh itself is not drawn, only its instances."""
        self._check(_ffi.lib.rt_scene_set_mesh_visible(self._s, int(mesh), int(bool(visible))),
                    "set_mesh_visible")

    def add_trimesh(self, mesh: Any, material: Optional[int] = None, smooth: bool = False) -> List[int]:
        """A trimesh.Trimesh (one mesh) or trimesh.Scene (each geometry
        once, an instance per node that shows it) without a Python loop per
        face.  material None: matte in the mesh's main colour.  smooth:
        trimesh's vertex normals for smooth shading.  Returns the ids."""
        return _mesh.add_trimesh(self, mesh, material, smooth)

    def _add_trimesh_one(self, g: Any, material: Optional[int], smooth: bool) -> int:
        if material is None:
            c = _mesh._trimesh_colour(g)
            material = self.add_material(c if c is not None else 0.8)
        return self.add_mesh(g.vertices, g.faces, normals=_mesh.trimesh_vertex_normals(g) if smooth else None,
                             uvs=_mesh._trimesh_uvs(g), material=material)

    def add_point_light(self, position: Vec, color: Vec = 1.0, falloff: Union[str, int] = "none"
                        ) -> int:
        """falloff: "none", "linear" or "quadratic" (or RT_FALLOFF_*)."""
        return self._check(_ffi.lib.rt_scene_add_point_light(
            self._s, _ffi.vec3(position, "position"), _ffi.vec3(color, "color"),
            _falloff(falloff)), "add_point_light")

    def add_directional_light(self, direction: Vec, color: Vec = 1.0) -> int:
        """Light travelling along direction (need not be unit)."""
        return self._check(_ffi.lib.rt_scene_add_directional_light(
            self._s, _ffi.vec3(direction, "direction"), _ffi.vec3(color, "color")),
            "add_directional_light")

    def add_rect_light(self, corner: Vec, u: Vec, v: Vec, radiance: Vec, samples: int = 0) -> int:
        """One-sided rectangle emitter (towards u x v), area-sampled."""
        lt = _ffi.Light(kind=_ffi.RT_LIGHT_RECT, color=_ffi.vec3(radiance, "radiance"),
                        position=_ffi.vec3(corner, "corner"), u=_ffi.vec3(u, "u"),
                        v=_ffi.vec3(v, "v"), samples=int(samples))
        return self._check(_ffi.lib.rt_scene_add_light(self._s, byref(lt)), "add_rect_light")

    def add_disk_light(self, center: Vec, normal: Vec, radius: float, radiance: Vec,
                       samples: int = 0) -> int:
        """One-sided disk emitter (towards normal), area-sampled."""
        lt = _ffi.Light(kind=_ffi.RT_LIGHT_DISK, color=_ffi.vec3(radiance, "radiance"),
                        position=_ffi.vec3(center, "center"), u=_ffi.vec3(normal, "normal"),
                        radius=float(radius), samples=int(samples))
        return self._check(_ffi.lib.rt_scene_add_light(self._s, byref(lt)), "add_disk_light")

    # ---------------------------------------------------------- rendering
    def _camera(self, camera, width=None, height=None):
        cam = camera if camera is not None else self.camera
        if cam is None and getattr(self, "nff", False):
            # An NFF file without a `v` block: the camera the CLI gives it
            # (wt_camera_frame on the scene's bounds, docs/formats.md).
            lo, hi = _ffi.Vec3(), _ffi.Vec3()
            c = _ffi.Camera()
            w, h = self._size(width, height)
            if (_ffi.lib.rt_scene_bounds(self._s, byref(lo), byref(hi)) == 0 and
                    _ffi.tools.wt_camera_frame(lo, hi, w, h, byref(c)) == 0):
                return c
        if cam is None:
            raise WhittedError(RT_ERR_INVALID_ARG, "no camera: pass camera=Camera(...) or set "
                               "scene.camera (only NFF files with a `v` block and built-ins "
                               "have one)")
        if isinstance(cam, dict):
            cam = Camera(**{("eye" if k == "from" else k): v for k, v in cam.items()})
        return cam._c()

    def _size(self, width, height):
        """The CLI's rule: given size, else SPD's 512, else the file's
        resolution, else 640x480."""
        info = self.info or {}
        if width is None:
            width = 512 if self.spd else info.get("width") or 640
        if height is None:
            height = 512 if self.spd else info.get("height") or 480
        return int(width), int(height)

    def settings(self, spp: Optional[int] = None, depth: Optional[int] = None,
                 **settings: Any) -> "_ffi.Settings":
        """The rt_settings render() would use (a ctypes struct)."""
        st = _ffi.Settings()
        _ffi.lib.rt_settings_default(byref(st))
        st.spd = int(self.spd)
        if depth is not None:
            settings["max_depth"] = depth
        if spp is not None:
            settings["spp"] = spp
        for k, v in settings.items():
            if k not in SETTINGS_FIELDS:
                raise TypeError("unknown setting %r (known: depth, %s)"
                                % (k, ", ".join(SETTINGS_FIELDS)))
            v = _enum(k, v)
            setattr(st, k, float(v) if k in ("epsilon", "cutoff") else int(v))
        # As the CLI: several samples per pixel mean jittered unless told.
        if st.spp > 1 and "aa" not in settings:
            st.aa = _ffi.ENUMS["aa"].index("jitter")
        return st

    def render(self, width: Optional[int] = None, height: Optional[int] = None,
               camera: Optional[Camera] = None, spp: Optional[int] = None,
               depth: Optional[int] = None, threads: Optional[int] = None,
               progress: _run.ProgressArg = None, aov: bool = False, **settings: Any) -> Image:
        """Renders and returns an Image (img.pixels: (H, W, 3) float32
        linear RGB; img.stats: RenderStats).

        width, height and camera default to the NFF file's (or built-in's);
        spp is N of N x N samples per pixel, depth the maximum secondary
        bounces; other keywords are rt_settings fields (aa, filter,
        light_samples, light_sampling, fresnel, epsilon_mode, epsilon,
        shadows, debug, spd, cutoff, seed; enums by name too: aa="grid",
        debug="normal").  threads: None or 0 = all cores; the image does not
        depend on it.  aov=True also fills img.depth, img.normal and
        img.object_id from the pixel-centre eye rays (scene.camera_hits).

        Ctrl-C (or Jupyter's interrupt) stops the render within a fraction
        of a second and raises KeyboardInterrupt.  progress=True shows a
        tqdm bar (if tqdm is installed), progress=f calls f(done, total)
        in pixels a few times a second on the calling thread; an exception
        from f stops the render and propagates.  The GIL is released while
        the C threads render, so other Python threads run meanwhile."""
        self.commit()
        cam = self._camera(camera, width, height)
        st = self.settings(spp=spp, depth=depth, **settings)
        w, h = self._size(width, height)
        nthreads = _threads(threads)
        img, ci = _checked_image(self, cam, st, w, h)
        stats = _ffi.Stats()
        cancel = ctypes.c_int(0)
        rep = _run.Reporter(progress, w * h, "render")
        cb = _NO_PROGRESS
        if rep.active:
            state = rep.state

            def on_progress(done, total, _ud):   # on a C thread, with the GIL: store only
                state[0] = done
            cb = _ffi.PROGRESS_FN(on_progress)

        def work():
            return _ffi.tools.wt_render_parallel(self._s, byref(cam), byref(st), byref(ci),
                                                 nthreads, byref(stats), cb, None, byref(cancel))
        try:
            e, ms = _run.run(_run.timed(work), cancel, rep)
            if e:
                raise _ffi.fail(e, "render failed")
            rep.report(final=True)
        finally:
            rep.close()
        img.stats = RenderStats.from_c(stats, w, h, nthreads or _ffi.tools.wt_cpu_count(), ms)
        # NFF colours were meant to reach the screen as they are (as the CLI
        # writes them); our own and hand-built scenes are linear radiance.
        img.encoding = "linear" if (self.nff or self.spd) else "srgb"
        if aov:
            lay = self.layers(w, h, camera, **settings)
            img.depth, img.normal, img.object_id = lay["depth"], lay["normal"], lay["object"]
        return img

    def layers(self, width: Optional[int] = None, height: Optional[int] = None,
               camera: Optional[Camera] = None, threads: Optional[int] = None,
               **settings: Any) -> Dict[str, np.ndarray]:
        """Per-pixel layers of the image render() would make (rt_render_layers:
        one eye ray through each pixel centre): a dict of numpy arrays
        depth (H, W) float32, distance from the eye (inf for the background);
        normal (H, W, 3) float32 (zeros for the background); object (H, W)
        int32 (-1).  Pass it to image.save("x.exr", layers=...).  Row
        blocks go to `threads` Python threads; Ctrl-C stops it between them."""
        self.commit()
        cam = self._camera(camera, width, height)
        st = self.settings(**settings)
        w, h = self._size(width, height)
        e, msg = _render_check(self, cam, st, w, h)
        if e:
            raise _ffi.fail(e, msg)
        depth = np.empty((h, w), np.float32)
        normal = np.empty((h, w, 3), np.float32)
        obj = np.empty((h, w), np.int32)
        fp = ctypes.POINTER(ctypes.c_float)
        dp, np_, op = (depth.ctypes.data_as(fp), normal.ctypes.data_as(fp),
                       obj.ctypes.data_as(ctypes.POINTER(ctypes.c_int32)))

        def rows(y0, y1):   # the whole image's buffers; only these rows are written
            return _ffi.lib.rt_render_layers(self._s, byref(cam), byref(st), w, h, 0, y0, w, y1,
                                             dp, np_, op)
        _chunked(rows, h, max(1, _CHUNK // max(w, 1)), threads, "layers")
        return {"depth": depth, "normal": normal, "object": obj}

    def bounds(self) -> Optional[Tuple[Tuple[float, float, float], Tuple[float, float, float]]]:
        """(lo, hi) corners of the box round every finite object (planes
        left out), or None when there is none (rt_scene_bounds)."""
        lo, hi = _ffi.Vec3(), _ffi.Vec3()
        e = _ffi.lib.rt_scene_bounds(self._s, byref(lo), byref(hi))
        if e:
            return None
        return _ffi.tup(lo), _ffi.tup(hi)

    # ---------------------------------------------------------- queries
    def pick(self, x: int, y: int, width: Optional[int] = None, height: Optional[int] = None,
             camera: Optional[Camera] = None) -> Optional[Hit]:
        """The Hit under the centre of pixel (x, y) of a width x height
        image of camera (defaults as render), or None for background."""
        self.commit()
        cam = self._camera(camera, width, height)
        w, h = self._size(width, height)
        if not (0 <= x < w and 0 <= y < h):
            raise WhittedError(RT_ERR_RANGE, "pixel (%d, %d) is outside the %dx%d image"
                               % (x, y, w, h))
        hit = _ffi.Hit()
        e = _ffi.lib.rt_pick(self._s, byref(cam), w, h, int(x), int(y), byref(hit))
        if e < 0:
            raise _ffi.fail(e, _render_msg(self, cam, w, h) or "pick failed")
        return Hit._from_c(hit) if e == RT_HIT else None

    def camera_ray(self, x: float, y: float, width: Optional[int] = None,
                   height: Optional[int] = None, camera: Optional[Camera] = None
                   ) -> Tuple[Tuple[float, float, float], Tuple[float, float, float], float]:
        """(origin, unit direction, tmin) of the eye ray through image point
        (x, y) (pixel centres at +0.5)."""
        cam = self._camera(camera, width, height)
        w, h = self._size(width, height)
        r = _ffi.Ray()
        tmin = ctypes.c_float()
        e = _ffi.lib.rt_camera_ray(byref(cam), w, h, float(x), float(y), byref(r), byref(tmin))
        if e < 0:
            raise _ffi.fail(e, _render_msg(self, cam, w, h) or "camera_ray failed")
        return _ffi.tup(r.origin), _ffi.tup(r.dir), tmin.value

    def camera_hits(self, width: Optional[int] = None, height: Optional[int] = None,
                    camera: Optional[Camera] = None, threads: Optional[int] = None) -> Hits:
        """First hits of the eye rays through every pixel centre, as Hits
        of shape (height, width): hits.t is the depth map (distance along
        the unit eye ray, inf for background), hits.normal the normals,
        hits.object the object-id map.  Same defaults as render(); as
        pick() for every pixel (the pinhole ray, even with an aperture).
        Ctrl-C stops it between row blocks."""
        self.commit()
        cam = self._camera(camera, width, height)
        w, h = self._size(width, height)
        e, msg = _render_check(self, cam, self.settings(), w, h)
        if e:
            raise _ffi.fail(e, msg)
        rec = np.zeros(w * h, dtype=HIT_DTYPE)
        base = rec.ctypes.data
        size = HIT_DTYPE.itemsize

        def rows(y0, y1):
            return _ffi.tools.wt_camera_hits(self._s, byref(cam), w, h, y0, y1,
                                             base + y0 * w * size)
        step = max(1, _CHUNK // max(w, 1))
        _chunked(rows, h, step, threads, "camera_hits")
        return Hits(rec, (h, w))

    def intersect(self, origins: Any, directions: Any, tmin: float = 0.0,
                  tmax: float = math.inf, threads: Optional[int] = 1) -> Union[Hits, Hit, None]:
        """First hits of a batch of rays (rt_intersect_many).

        origins, directions: (..., 3) arrays (float64 converted to float32)
        that broadcast against each other, so one origin with (n, 3)
        directions is n rays; any other shape is a ValueError.  Returns
        Hits shaped like the batch ((n,) for (n, 3) input).  Directions need
        not be unit length: t is in units of the direction, so rays from a
        to b with directions b - a meet b at t = 1.  One ray given as two
        3-vectors returns a Hit or None.  threads > 1 (0 = all cores)
        splits a large batch over that many threads; Ctrl-C stops it
        between chunks."""
        self.commit()
        o, d, shape = _arrays.rays(origins, directions)
        single = shape == ()
        rays = _ray_records(o, d)
        n = len(rays)
        rec = np.zeros(n, dtype=HIT_DTYPE)
        tmin, tmax = _interval(tmin, tmax)
        rbase, hbase = rays.ctypes.data, rec.ctypes.data

        def part(i0, i1):
            return _ffi.lib.rt_intersect_many(self._s, rbase + i0 * RAY_DTYPE.itemsize, i1 - i0,
                                              tmin, tmax, hbase + i0 * HIT_DTYPE.itemsize)
        _chunked(part, n, _CHUNK, threads, "intersect", _ray_msg)
        res = Hits(rec, (1,) if single else shape)
        return res[0] if single else res

    def occluded(self, origins: Any, directions: Any, tmin: float = 0.0,
                 tmax: float = math.inf, threads: Optional[int] = 1) -> np.ndarray:
        """Whether anything lies on each ray with tmin < t < tmax (any hit,
        cheaper than intersect): a bool array shaped like the batch.
        Arguments as intersect()."""
        self.commit()
        o, d, shape = _arrays.rays(origins, directions)
        rays = _ray_records(o, d)
        n = len(rays)
        out = np.zeros(n, dtype=np.int32)
        tmin, tmax = _interval(tmin, tmax)
        rbase, obase = rays.ctypes.data, out.ctypes.data

        def part(i0, i1):
            return _ffi.tools.wt_occluded_many(self._s, rbase + i0 * RAY_DTYPE.itemsize, i1 - i0,
                                               tmin, tmax, obase + i0 * 4)
        _chunked(part, n, _CHUNK, threads, "occluded", _ray_msg)
        return (out != 0).reshape(shape)

    def visible(self, a: Any, b: Any, eps: float = 1e-4, threads: Optional[int] = 1
                ) -> np.ndarray:
        """Line of sight between points: for (..., 3) point arrays a and b
        (broadcast against each other), True where no surface lies on the
        segment between a and b.  The ends are left out by eps, a fraction
        of each segment's length, so points on surfaces see each other.
        As occluded(a, b - a, eps, 1 - eps)."""
        pa = _arrays.vectors(a, "a")
        pb = _arrays.vectors(b, "b")
        try:
            d = pb - pa
        except ValueError:
            raise ValueError("a %s and b %s do not broadcast" % (pa.shape, pb.shape)) from None
        if not 0 <= eps < 0.5:
            raise ValueError("eps must be in [0, 0.5), got %r" % eps)
        same = np.all(d == 0, axis=-1)
        d = np.where(same[..., None], np.float32(1), d)   # a point sees itself
        return ~self.occluded(pa, d, eps, 1 - eps, threads=threads) | same

    def __repr__(self) -> str:
        c = self.counts()
        parts = ["%d %s" % (c[k], k if c[k] > 1 else {"meshes": "mesh"}.get(k, k[:-1]))
                 for k in ("spheres", "planes", "triangles", "polygons", "cones", "meshes", "instances",
                           "lights")
                 if c.get(k)]
        size = "%.1f MB" % (self._bytes / 1e6) if self._bytes >= 1e6 else \
            "%.0f kB" % (self._bytes / 1e3)
        return "<whitted.Scene %s%s, %s, %s block>" % (
            "%r: " % self.name if self.name else "", ", ".join(parts) or "empty",
            "committed" if self._committed else "open", size)


# Rays (or pixels) per foreign call in batch queries: small enough for
# Ctrl-C to act within milliseconds, large enough that the per-call cost
# (a few microseconds) does not show.
_CHUNK = 16384

# A NULL progress callback (ctypes wants an instance, not None).
_NO_PROGRESS = _ffi.PROGRESS_FN()

_ray_msg = ("every ray needs a finite origin and a finite, non-zero direction, "
            "and tmin/tmax must not be NaN")


def _raise_syntax_error(data: bytes, name: Optional[str]) -> None:
    """Raises the first syntax error of NFF text data (rt_nff_capacity's
    counting pass, with the file named), if it has one."""
    cap = _ffi.Capacity()
    err = _ffi.errbuf()
    e = _ffi.lib.rt_nff_capacity(data, len(data), byref(cap), err, len(err))
    if e:
        msg = err.value.decode(errors="replace")
        # The counting pass names no file; put the name in front.
        if name:
            msg = name + (msg[msg.index(":"):] if ":" in msg else ": " + msg)
        raise _ffi.fail(e, msg)


def _threads(threads: Optional[int]) -> int:
    if threads is None:
        return 0
    if isinstance(threads, bool) or not 0 <= int(threads) <= 1024:
        raise WhittedError(RT_ERR_RANGE, "threads must be 0..1024, got %r" % (threads,))
    return int(threads)


def _interval(tmin: float, tmax: float) -> Tuple[float, float]:
    tmin, tmax = float(tmin), float(tmax)
    if math.isnan(tmin) or math.isnan(tmax):
        raise ValueError("tmin and tmax must not be NaN (got %r, %r)" % (tmin, tmax))
    return tmin, tmax


def _ray_records(o: np.ndarray, d: np.ndarray) -> np.ndarray:
    if len(o) > 0x7fffffff:
        raise WhittedError(RT_ERR_RANGE, "too many rays (%d)" % len(o))
    rays = np.empty(len(o), dtype=RAY_DTYPE)
    rays["origin"], rays["dir"] = o, d
    return rays


def _chunked(part, n: int, step: int, threads: Optional[int], what: str, msg: str = "") -> None:
    """part(i0, i1) over [0, n) in steps, on `threads` Python threads (the
    GIL is released in each C call), interruptible: Ctrl-C stops it after
    the chunks under way and raises KeyboardInterrupt."""
    nthreads = _threads(threads) or _ffi.tools.wt_cpu_count()
    chunks = [(i, min(i + step, n)) for i in range(0, n, step)]
    cancel = ctypes.c_int(0)
    errors: list = []

    def one(c):
        if cancel.value or errors:
            return
        e = part(*c)
        if e < 0:
            errors.append(e)

    def work():
        if nthreads == 1 or len(chunks) < 2:
            for c in chunks:
                one(c)
        else:
            with ThreadPoolExecutor(min(nthreads, len(chunks))) as ex:
                list(ex.map(one, chunks))
    if len(chunks) <= 1:
        work()   # one call of at most _CHUNK rays: over in milliseconds
    else:
        _run.run(work, cancel)
    if errors:
        if errors[0] == _ffi.RT_ERR_NOT_COMMITTED:
            msg = "the geometry was updated: call refit() or rebuild() first"
        raise _ffi.fail(errors[0], "%s: %s" % (what, msg or _ffi.fail(errors[0]).message))


def _render_check(scene, cam, st, w, h):
    """(status, message) of rt_render_check for this camera, settings and
    size; the image is a stand-in, only its size is looked at."""
    msg = _ffi.errbuf(256)
    dummy = (ctypes.c_float * 3)()
    img = _ffi.Image(w, h, ctypes.cast(dummy, ctypes.POINTER(ctypes.c_float)))
    e = _ffi.lib.rt_render_check(scene._s, byref(cam), byref(st), byref(img), msg, len(msg))
    return e, msg.value.decode(errors="replace")


def _render_msg(scene, cam, w, h):
    return _render_check(scene, cam, scene.settings(), w, h)[1]


def _checked_image(scene, cam, st, w, h):
    """Validates everything with rt_render_check before allocating the
    pixels, so a bad size fails with the library's message, not MemoryError."""
    e, msg = _render_check(scene, cam, st, w, h)
    if e:
        raise _ffi.fail(e, msg)
    return new_image(w, h)


def builtin_names() -> List[str]:
    """Names of the built-in scenes."""
    out: List[str] = []
    i = 0
    while True:
        n = _ffi.lib.rt_builtin_name(i)
        if not n:
            return out
        out.append(n.decode())
        i += 1
