"""Scene: a whitted scene inside a Python-owned memory block.

The block is a ctypes buffer sized by the library itself (rt_scene_bytes of
a capacity, which rt_nff_capacity / rt_builtin_capacity compute for files
and built-ins); the rt_scene handle points into it, so the Scene object
keeps it alive and nothing is ever freed behind the library's back.
"""
import ctypes
import math
import os
import threading
import time
from ctypes import byref
from dataclasses import dataclass

from . import _ffi
from .errors import RT_ERR_INVALID_ARG, RT_ERR_NOT_FOUND, RT_ERR_RANGE, RT_HIT, WhittedError
from .image import RenderStats, new_image, np

# Default capacity of Scene(): room for a few thousand primitives, about
# half a megabyte of block (the exact size is rt_scene_bytes of this).
DEFAULT_CAPACITY = dict(materials=64, spheres=1024, planes=16, triangles=4096, normals=1024,
                        polygons=64, polygon_vertices=1024, cones=256, lights=16)
CAPACITY_FIELDS = tuple(n for n, _ in _ffi.Capacity._fields_)
SETTINGS_FIELDS = tuple(n for n, _ in _ffi.Settings._fields_)


@dataclass
class Camera:
    """Pinhole camera as rt_camera (`eye` is C's `from`, a Python keyword).
    fov is the full vertical angle in degrees between the centres of the
    top and bottom pixel rows."""
    eye: tuple = (0.0, 0.0, 5.0)
    at: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov: float = 45.0
    hither: float = 0.0

    def _c(self):
        return _ffi.Camera(_ffi.vec3(self.eye, "camera eye"), _ffi.vec3(self.at, "camera at"),
                           _ffi.vec3(self.up, "camera up"), float(self.fov), float(self.hither))

    @classmethod
    def _from_c(cls, c):
        return cls(_ffi.tup(c.from_), _ffi.tup(c.at), _ffi.tup(c.up), c.fov, c.hither)


@dataclass(frozen=True)
class Hit:
    """First hit of a ray (rt_hit); kind is "sphere", "plane", ..."""
    t: float
    point: tuple
    normal: tuple
    geom_normal: tuple
    object: int
    material: int
    kind: str
    inside: bool

    @classmethod
    def _from_c(cls, h):
        return cls(h.t, _ffi.tup(h.point), _ffi.tup(h.normal), _ffi.tup(h.geom_normal),
                   h.object, h.material, _ffi.KIND_NAMES[h.kind], bool(h.inside))


class Hits:
    """Results of Scene.intersect for n rays, one entry per ray.  With numpy
    the fields are arrays: t (n,) float32 (inf on a miss), point, normal,
    geom_normal (n, 3), object, material, kind (n,) int32 (-1 on a miss),
    inside (n,) bool, hit (n,) bool.  Without numpy they are lists.
    hits[i] is a Hit, or None for a miss."""

    def __init__(self, c_hits, n):
        self._c = c_hits
        self._n = n
        if np is not None:
            rec = np.frombuffer(c_hits, dtype=_HIT_DTYPE, count=n)
            self.t = rec["t"].copy()
            for k in ("point", "normal", "geom_normal"):
                setattr(self, k, rec[k].copy())
            self.object = rec["object"].copy()
            self.material = rec["material"].copy()
            self.kind = rec["kind"].copy()
            self.inside = rec["inside"] != 0
            self.hit = self.object >= 0
        else:
            hs = [c_hits[i] for i in range(n)]
            self.t = [h.t for h in hs]
            for k in ("point", "normal", "geom_normal"):
                setattr(self, k, [_ffi.tup(getattr(h, k)) for h in hs])
            self.object = [h.object for h in hs]
            self.material = [h.material for h in hs]
            self.kind = [h.kind for h in hs]
            self.inside = [bool(h.inside) for h in hs]
            self.hit = [h.object >= 0 for h in hs]

    def __len__(self):
        return self._n

    def __getitem__(self, i):
        if not -self._n <= i < self._n:
            raise IndexError(i)
        h = self._c[i % self._n]
        return Hit._from_c(h) if h.object >= 0 else None


def _np_dtype(struct):
    """The numpy dtype of a ctypes struct, derived field by field from the
    one mirror in _ffi (Vec3 -> 3 float32s)."""
    m = {_ffi.Vec3: ("<f4", 3), ctypes.c_float: ("<f4",), ctypes.c_int32: ("<i4",),
         ctypes.c_uint32: ("<u4",)}
    dt = np.dtype([(n,) + m[t] for n, t in struct._fields_])
    assert dt.itemsize == ctypes.sizeof(struct)
    return dt


# A NULL progress callback (ctypes wants an instance, not None).
_NO_PROGRESS = _ffi.PROGRESS_FN()

_HIT_DTYPE = _np_dtype(_ffi.Hit) if np is not None else None
_RAY_DTYPE = _np_dtype(_ffi.Ray) if np is not None else None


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

    def __init__(self, capacity=None, **counts):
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
        self._block = ctypes.create_string_buffer(nbytes)
        self._bytes = nbytes
        self._capacity = c
        handle = ctypes.c_void_p()
        e = _ffi.lib.rt_scene_init_abi(self._block, nbytes, byref(c), _ffi.ABI_CHECK,
                                       byref(handle))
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

    def _check(self, r, what=None):
        """r if >= 0, else raises with the scene's last error message."""
        if r < 0:
            msg = _ffi.lib.rt_scene_last_error(self._s).decode(errors="replace")
            raise _ffi.fail(r, msg or (what or "") + ": " + _ffi.fail(r).message)
        return r

    @property
    def capacity(self):
        return {k: getattr(self._capacity, k) for k in CAPACITY_FIELDS}

    @property
    def block_bytes(self):
        """Size of the memory block the scene lives in."""
        return self._bytes

    def counts(self):
        """What the scene holds now: a dict like capacity plus bytes_used."""
        used = _ffi.Capacity()
        nb = ctypes.c_size_t()
        self._check(_ffi.lib.rt_scene_counts(self._s, byref(used), byref(nb)), "counts")
        d = {k: getattr(used, k) for k in CAPACITY_FIELDS}
        d["bytes_used"] = nb.value
        return d

    @property
    def committed(self):
        return self._committed

    def commit(self):
        """Builds the BVH; idempotent.  Render and queries call it."""
        # Locked: renders from several Python threads may all find the
        # scene open, and two BVH builds in one block must not overlap.
        with self._lock:
            if not self._committed:
                self._check(_ffi.lib.rt_scene_commit(self._s), "commit")
                self._committed = True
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
    def from_nff_text(cls, text, name=None, spd=False, extra=None):
        """A scene from NFF text (str or bytes).  name is used in error
        messages ("gears.nff:17: ..."); spd=True applies the SPD light
        intensities and makes render() follow the SPD procedure."""
        data = text.encode() if isinstance(text, str) else bytes(text)
        cap = _ffi.Capacity()
        err = _ffi.errbuf()
        e = _ffi.lib.rt_nff_capacity(data, len(data), byref(cap), err, len(err))
        if e:
            msg = err.value.decode(errors="replace")
            # The counting pass names no file; put the name in front.
            if name:
                msg = name + (msg[msg.index(":"):] if ":" in msg else ": " + msg)
            raise _ffi.fail(e, msg)
        self = cls._sized(cap, extra)
        cam = _ffi.Camera()
        info = _ffi.NffInfo()
        self._check(_ffi.lib.rt_load_nff(self._s, data, len(data),
                                         name.encode() if name else None, int(bool(spd)),
                                         byref(cam), byref(info)), name or "nff")
        self.info = {k: getattr(info, k) for k, _ in _ffi.NffInfo._fields_}
        self.camera = Camera._from_c(cam) if info.has_view else None
        self.spd = bool(spd)
        self.nff = True
        self.name = name
        return self

    @classmethod
    def from_nff(cls, path, spd=False, extra=None):
        """A scene from an NFF file; see from_nff_text."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError as e:
            raise WhittedError(RT_ERR_NOT_FOUND, "%s: %s" % (path, e.strerror)) from None
        return cls.from_nff_text(data, name=os.path.basename(path), spd=spd, extra=extra)

    @classmethod
    def from_file(cls, path, width=None, height=None, spd=False, extra=None):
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
    def builtin(cls, name="default", extra=None):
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

    # ---------------------------------------------------------- editing
    def set_background(self, color):
        self._check(_ffi.lib.rt_scene_set_background(self._s, _ffi.vec3(color, "background")))

    def set_ambient(self, color):
        """Ambient light La (default 0.1 grey)."""
        self._check(_ffi.lib.rt_scene_set_ambient(self._s, _ffi.vec3(color, "ambient")))

    def add_material(self, color=None, *, ambient=None, diffuse=None, specular=None,
                     shininess=None, reflective=None, transmissive=None, ior=None,
                     absorption=None, fresnel=False):
        """Adds a material and returns its id.  Unset fields keep
        rt_material_default (matte grey: kd = ka = 0.8).  color, when
        given, is the diffuse and ambient colour unless those are given.
        Colours are 3 numbers or one number for grey."""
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
        if fresnel:
            m.flags |= _ffi.RT_MAT_FRESNEL
        return self._check(_ffi.lib.rt_scene_add_material(self._s, byref(m)), "add_material")

    def add_sphere(self, center, radius, material, inside_visible=False):
        return self._check(_ffi.lib.rt_scene_add_sphere(
            self._s, _ffi.vec3(center, "center"), float(radius), int(material),
            int(bool(inside_visible))), "add_sphere")

    def add_plane(self, point, normal, material):
        return self._check(_ffi.lib.rt_scene_add_plane(
            self._s, _ffi.vec3(point, "point"), _ffi.vec3(normal, "normal"), int(material)),
            "add_plane")

    def add_triangle(self, a, b, c, material, normals=None):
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

    def add_polygon(self, vertices, material):
        """Planar polygon of >= 3 vertices, convex or not."""
        vs = [_ffi.vec3(x, "vertex") for x in vertices]
        arr = (_ffi.Vec3 * max(len(vs), 1))(*vs)
        return self._check(_ffi.lib.rt_scene_add_polygon(self._s, arr, len(vs), int(material)),
                           "add_polygon")

    def add_cone(self, base, base_radius, apex, apex_radius, material, inside_visible=False):
        """Open cone or cylinder (no caps)."""
        return self._check(_ffi.lib.rt_scene_add_cone(
            self._s, _ffi.vec3(base, "base"), float(base_radius), _ffi.vec3(apex, "apex"),
            float(apex_radius), int(material), int(bool(inside_visible))), "add_cone")

    def add_cylinder(self, base, apex, radius, material, inside_visible=False):
        return self.add_cone(base, radius, apex, radius, material, inside_visible)

    def add_point_light(self, position, color=1.0, falloff="none"):
        """falloff: "none", "linear" or "quadratic" (or RT_FALLOFF_*)."""
        return self._check(_ffi.lib.rt_scene_add_point_light(
            self._s, _ffi.vec3(position, "position"), _ffi.vec3(color, "color"),
            _falloff(falloff)), "add_point_light")

    def add_directional_light(self, direction, color=1.0):
        """Light travelling along direction (need not be unit)."""
        return self._check(_ffi.lib.rt_scene_add_directional_light(
            self._s, _ffi.vec3(direction, "direction"), _ffi.vec3(color, "color")),
            "add_directional_light")

    def add_rect_light(self, corner, u, v, radiance, samples=0):
        """One-sided rectangle emitter (towards u x v), area-sampled."""
        lt = _ffi.Light(kind=_ffi.RT_LIGHT_RECT, color=_ffi.vec3(radiance, "radiance"),
                        position=_ffi.vec3(corner, "corner"), u=_ffi.vec3(u, "u"),
                        v=_ffi.vec3(v, "v"), samples=int(samples))
        return self._check(_ffi.lib.rt_scene_add_light(self._s, byref(lt)), "add_rect_light")

    def add_disk_light(self, center, normal, radius, radiance, samples=0):
        """One-sided disk emitter (towards normal), area-sampled."""
        lt = _ffi.Light(kind=_ffi.RT_LIGHT_DISK, color=_ffi.vec3(radiance, "radiance"),
                        position=_ffi.vec3(center, "center"), u=_ffi.vec3(normal, "normal"),
                        radius=float(radius), samples=int(samples))
        return self._check(_ffi.lib.rt_scene_add_light(self._s, byref(lt)), "add_disk_light")

    # ---------------------------------------------------------- rendering
    def _camera(self, camera):
        cam = camera if camera is not None else self.camera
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

    def settings(self, spp=None, depth=None, **settings):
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

    def render(self, width=None, height=None, camera=None, spp=None, depth=None, threads=None,
               progress=None, **settings):
        """Renders and returns the linear RGB image: an (H, W, 3) float32
        numpy array (a RenderedImage, with .stats, .srgb8(), .save()), or a
        PlainImage without numpy.  width, height and camera default to the
        NFF file's; spp is N of N x N samples per pixel, depth the maximum
        secondary bounces; other keywords are rt_settings fields (aa,
        filter, light_samples, light_sampling, fresnel, epsilon_mode,
        epsilon, shadows, debug, spd, cutoff, seed; enums by name too,
        aa="grid", debug="normal").  threads: None or 0 = all cores.

        It runs wt_render_parallel, a C pthread pool over 16 to 64 pixel tiles; the
        GIL is released for the whole call, and the image does not depend
        on the thread count.  progress, if given, is called as
        progress(pixels_done, pixels_total) from one C thread at a time (it
        takes the GIL); if it raises, the render stops and the exception
        propagates."""
        self.commit()
        cam = self._camera(camera)
        st = self.settings(spp=spp, depth=depth, **settings)
        w, h = self._size(width, height)
        if threads is None:
            threads = 0
        if not 0 <= int(threads) <= 1024:
            raise WhittedError(RT_ERR_RANGE, "threads must be 0..1024, got %r" % threads)
        img, ci = _checked_image(self, cam, st, w, h)
        stats = _ffi.Stats()
        cancel = ctypes.c_int(0)
        failed = []
        cb = _NO_PROGRESS
        if progress is not None:
            def call(done, total, _ud):
                if failed:
                    return
                try:
                    progress(done, total)
                except BaseException as ex:  # cannot cross C: stop and re-raise below
                    failed.append(ex)
                    cancel.value = 1
            cb = _ffi.PROGRESS_FN(call)
        t0 = time.perf_counter()
        e = _ffi.tools.wt_render_parallel(self._s, byref(cam), byref(st), byref(ci),
                                          int(threads), byref(stats), cb, None, byref(cancel))
        ms = (time.perf_counter() - t0) * 1e3
        if failed:
            raise failed[0]
        if e:
            raise _ffi.fail(e, "render failed")
        img.stats = RenderStats.from_c(stats, w, h, int(threads) or _ffi.tools.wt_cpu_count(), ms)
        # NFF colours were meant to reach the screen as they are (as the CLI
        # writes them); our own and hand-built scenes are linear radiance.
        img.encoding = "linear" if (self.nff or self.spd) else "srgb"
        return img

    def layers(self, width=None, height=None, camera=None, **settings):
        """Per-pixel layers of the image render() would make (rt_render_layers:
        one eye ray through each pixel centre): a dict of numpy arrays
        depth (H, W) float32, distance from the eye (inf for the background);
        normal (H, W, 3) float32 (zeros for the background); object (H, W)
        int32 (-1).  Pass it to image.save("x.exr", layers=...)."""
        if np is None:
            raise TypeError("layers() needs numpy")
        self.commit()
        cam = self._camera(camera)
        st = self.settings(**settings)
        w, h = self._size(width, height)
        depth = np.empty((h, w), np.float32)
        normal = np.empty((h, w, 3), np.float32)
        obj = np.empty((h, w), np.int32)
        fp = ctypes.POINTER(ctypes.c_float)
        e = _ffi.lib.rt_render_layers(self._s, byref(cam), byref(st), w, h, 0, 0, w, h,
                                      depth.ctypes.data_as(fp), normal.ctypes.data_as(fp),
                                      obj.ctypes.data_as(ctypes.POINTER(ctypes.c_int32)))
        if e:
            raise _ffi.fail(e, _render_msg(self, cam, w, h) or "layers failed")
        return {"depth": depth, "normal": normal, "object": obj}

    def bounds(self):
        """(lo, hi) corners of the box round every finite object (planes
        left out), or None when there is none (rt_scene_bounds)."""
        lo, hi = _ffi.Vec3(), _ffi.Vec3()
        e = _ffi.lib.rt_scene_bounds(self._s, byref(lo), byref(hi))
        if e:
            return None
        return _ffi.tup(lo), _ffi.tup(hi)

    # ---------------------------------------------------------- queries
    def pick(self, x, y, width=None, height=None, camera=None):
        """The Hit under the centre of pixel (x, y) of a width x height
        image of camera (defaults as render), or None for background."""
        self.commit()
        cam = self._camera(camera)
        w, h = self._size(width, height)
        if not (0 <= x < w and 0 <= y < h):
            raise WhittedError(RT_ERR_RANGE, "pixel (%d, %d) is outside the %dx%d image"
                               % (x, y, w, h))
        hit = _ffi.Hit()
        e = _ffi.lib.rt_pick(self._s, byref(cam), w, h, int(x), int(y), byref(hit))
        if e < 0:
            raise _ffi.fail(e, _render_msg(self, cam, w, h) or "pick failed")
        return Hit._from_c(hit) if e == RT_HIT else None

    def camera_ray(self, x, y, width=None, height=None, camera=None):
        """(origin, unit direction, tmin) of the eye ray through image point
        (x, y) (pixel centres at +0.5)."""
        cam = self._camera(camera)
        w, h = self._size(width, height)
        r = _ffi.Ray()
        tmin = ctypes.c_float()
        e = _ffi.lib.rt_camera_ray(byref(cam), w, h, float(x), float(y), byref(r), byref(tmin))
        if e < 0:
            raise _ffi.fail(e, _render_msg(self, cam, w, h) or "camera_ray failed")
        return _ffi.tup(r.origin), _ffi.tup(r.dir), tmin.value

    def intersect(self, origins, directions, tmin=0.0, tmax=math.inf):
        """First hits of n rays in one C call (rt_intersect_many).  origins
        and directions: (n, 3) arrays or sequences of 3-tuples, or one ray
        as two 3-vectors (then a Hit or None is returned).  Returns Hits."""
        self.commit()
        single = _is_vec(origins) and _is_vec(directions)
        if single:
            origins, directions = [origins], [directions]
        if np is not None:
            o = np.asarray(origins, dtype=np.float32).reshape(-1, 3) if len(origins) else \
                np.zeros((0, 3), np.float32)
            d = np.asarray(directions, dtype=np.float32).reshape(-1, 3) if len(directions) else \
                np.zeros((0, 3), np.float32)
            if o.shape != d.shape:
                raise ValueError("origins and directions differ in shape: %s vs %s"
                                 % (o.shape, d.shape))
            n = o.shape[0]
            rays = np.empty(n, dtype=_RAY_DTYPE)
            rays["origin"], rays["dir"] = o, d
            c_rays = rays.ctypes.data_as(ctypes.POINTER(_ffi.Ray))
        else:
            if len(origins) != len(directions):
                raise ValueError("%d origins but %d directions" % (len(origins), len(directions)))
            n = len(origins)
            rays = (_ffi.Ray * max(n, 1))(*(_ffi.Ray(_ffi.vec3(a, "origin"), _ffi.vec3(b, "dir"))
                                            for a, b in zip(origins, directions)))
            c_rays = rays
        if n > 0x7fffffff:
            raise WhittedError(RT_ERR_RANGE, "too many rays")
        hits = (_ffi.Hit * max(n, 1))()
        e = _ffi.lib.rt_intersect_many(self._s, c_rays, n, float(tmin), float(tmax), hits)
        if e < 0:
            raise _ffi.fail(e, "intersect: every ray needs finite origin and direction, "
                               "direction not zero, and tmin/tmax not NaN")
        res = Hits(hits, n)
        return res[0] if single else res

    def __repr__(self):
        c = self.counts()
        return ("<whitted.Scene %s%d spheres, %d planes, %d triangles, %d polygons, %d cones, "
                "%d lights, %s>" % ("%s: " % self.name if self.name else "", c["spheres"],
                                    c["planes"], c["triangles"], c["polygons"], c["cones"],
                                    c["lights"], "committed" if self._committed else "open"))


def _is_vec(v):
    """A single 3-vector (not a list of them)."""
    try:
        return len(v) == 3 and all(not hasattr(c, "__len__") for c in v)
    except TypeError:
        return False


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


def builtin_names():
    """Names of the built-in scenes."""
    out, i = [], 0
    while True:
        n = _ffi.lib.rt_builtin_name(i)
        if not n:
            return out
        out.append(n.decode())
        i += 1
