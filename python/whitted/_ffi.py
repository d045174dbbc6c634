"""The one place that knows the C ABI: finds and loads the libraries,
mirrors the public structs of include/whitted.h, declares every prototype
and checks at import that the library matches these mirrors.

Nothing else in the package touches ctypes types by name; scene.py and
image.py go through what this module exports.
"""
import ctypes
import glob
import numbers
import os

import numpy as _np
from ctypes import (POINTER, Structure, c_char_p, c_float, c_int, c_int32, c_size_t, c_uint32,
                    c_uint64, c_void_p)

from . import _arrays
from .errors import (RT_OK, RT_HIT, RT_MISS, RT_ERR_INVALID_ARG, RT_ERR_NO_MEMORY,  # noqa: F401
                     RT_ERR_NOT_COMMITTED, RT_ERR_COMMITTED, RT_ERR_PARSE, RT_ERR_ABI,
                     RT_ERR_BAD_ID, RT_ERR_DEGENERATE, RT_ERR_RANGE, RT_ERR_NOT_FOUND,
                     RT_ERR_CANCELLED, WhittedError, WhittedLibraryError, make_error)

# ---------------------------------------------------------------- constants
# Version of the header these mirrors were written against.
VERSION_MAJOR, VERSION_MINOR, VERSION_PATCH = 0, 1, 0
VERSION = (VERSION_MAJOR << 16) | (VERSION_MINOR << 8) | VERSION_PATCH

KIND_NAMES = ("sphere", "plane", "triangle", "polygon", "cone", "mesh")
RT_KIND_COUNT = len(KIND_NAMES)

RT_MAT_FRESNEL = 1

RT_LIGHT_POINT, RT_LIGHT_DIRECTIONAL, RT_LIGHT_RECT, RT_LIGHT_DISK = 0, 1, 2, 3

RT_MAX_DEPTH = 64
RT_MAX_SPP = 64

# Names accepted for the enumerated settings (index = C value).
FALLOFF_NAMES = ("none", "linear", "quadratic")
ENUMS = {
    "aa": ("center", "grid", "jitter"),
    "filter": ("box", "tent"),
    "light_sampling": ("grid", "jitter", "halton", "sobol"),
    "fresnel": ("schlick", "exact"),
    "epsilon_mode": ("offset", "fixed", "relative"),
    "debug": ("none", "ambient", "noshadow", "normal", "depth", "object", "raydepth"),
}


# ---------------------------------------------------------------- structs
# Field for field as in include/whitted.h; rt_struct_size() checks them.
class Vec3(Structure):
    _fields_ = [("x", c_float), ("y", c_float), ("z", c_float)]


class Capacity(Structure):
    _fields_ = [(n, c_uint32) for n in (
        "materials", "spheres", "planes", "triangles", "normals", "polygons",
        "polygon_vertices", "cones", "lights", "meshes", "mesh_vertices", "mesh_triangles",
        "mesh_normals", "mesh_uvs", "mesh_materials", "instances", "textures", "groups",
        "group_members")]


class Camera(Structure):
    _fields_ = [("from_", Vec3), ("at", Vec3), ("up", Vec3), ("fov", c_float),
                ("hither", c_float), ("ortho_height", c_float),
                ("aperture", c_float), ("focal_distance", c_float),
                ("projection", c_int32)]

# rt_camera.projection: RT_CAMERA_PINHOLE, RT_CAMERA_ORTHO
PROJECTION_NAMES = ("pinhole", "ortho")


class Ray(Structure):
    _fields_ = [("origin", Vec3), ("dir", Vec3)]


class Hit(Structure):
    _fields_ = [("t", c_float), ("point", Vec3), ("normal", Vec3), ("geom_normal", Vec3),
                ("object", c_int32), ("material", c_int32), ("kind", c_int32),
                ("inside", c_int32), ("primitive", c_int32), ("u", c_float), ("v", c_float),
                ("tex_u", c_float), ("tex_v", c_float), ("has_tex", c_int32), ("mesh", c_int32)]


class Image(Structure):
    _fields_ = [("width", c_int32), ("height", c_int32), ("pixels", POINTER(c_float))]


class Stats(Structure):
    _fields_ = [("eye_rays", c_uint64), ("eye_hits", c_uint64), ("reflection_rays", c_uint64),
                ("refraction_rays", c_uint64), ("shadow_rays", c_uint64),
                ("tests", c_uint64 * RT_KIND_COUNT), ("node_visits", c_uint64),
                ("max_stack", c_uint64)]


class Material(Structure):
    _fields_ = [("ambient", Vec3), ("diffuse", Vec3), ("specular", Vec3), ("shininess", c_float),
                ("reflective", Vec3), ("transmissive", Vec3), ("ior", c_float),
                ("absorption", Vec3), ("flags", c_uint32), ("gloss_reflect", c_float),
                ("gloss_refract", c_float)]


class Light(Structure):
    _fields_ = [("kind", c_int32), ("color", Vec3), ("position", Vec3), ("direction", Vec3),
                ("u", Vec3), ("v", Vec3), ("radius", c_float), ("falloff", c_int32),
                ("samples", c_int32)]


class Settings(Structure):
    _fields_ = [("max_depth", c_int32), ("aa", c_int32), ("spp", c_int32), ("filter", c_int32),
                ("light_samples", c_int32), ("light_sampling", c_int32), ("fresnel", c_int32),
                ("epsilon_mode", c_int32), ("epsilon", c_float), ("shadows", c_int32),
                ("debug", c_int32), ("spd", c_int32), ("cutoff", c_float), ("seed", c_uint32),
                ("lens_samples", c_int32), ("glossy_samples", c_int32)]


class Texture(Structure):
    _fields_ = [("kind", c_int32), ("width", c_int32), ("height", c_int32), ("channels", c_int32),
                ("format", c_int32), ("wrap", c_int32), ("filter", c_int32), ("stride", c_int32),
                ("pixels", c_void_p), ("scale_u", c_float), ("scale_v", c_float),
                ("offset_u", c_float), ("offset_v", c_float), ("color0", Vec3), ("color1", Vec3),
                ("frequency", c_float), ("octaves", c_int32)]


RT_TEX_IMAGE, RT_TEX_CHECKER, RT_TEX_NOISE = 0, 1, 2
TEXEL_FORMATS = ("u8_srgb", "u8_linear", "f32")
WRAP_NAMES = ("repeat", "clamp")
TEXFILTER_NAMES = ("bilinear", "nearest")
MAP_SLOTS = ("ambient", "diffuse", "specular", "reflective", "transmissive", "bump", "normal", "shininess")


class WriteOptions(Structure):
    """wt_write_options of tools/whitted_tools.h (the tools library's, not
    an rt_ struct: no ABI id)."""
    _fields_ = [("encoding", c_int32), ("bits", c_int32), ("depth", POINTER(c_float)),
                ("normal", POINTER(c_float)), ("object", POINTER(c_float))]


WT_ENCODING_SRGB, WT_ENCODING_LINEAR = 0, 1
ENCODING_NAMES = ("srgb", "linear")


class NffImage(Structure):
    _fields_ = [("path", c_char_p), ("texture", Texture)]


class NffInfo(Structure):
    _fields_ = [("width", c_int32), ("height", c_int32), ("has_view", c_int32),
                ("lights", c_int32), ("objects", c_int32), ("line", c_int32),
                ("skipped", c_int32), ("skipped_polygons", c_int32), ("skipped_line", c_int32),
                ("view_line", c_int32), ("entities", c_int32)]


# rt_struct_id value -> mirror, in the header's order.
STRUCT_IDS = [(0, "rt_vec3", Vec3), (1, "rt_capacity", Capacity), (2, "rt_material", Material),
              (3, "rt_camera", Camera), (4, "rt_ray", Ray), (5, "rt_hit", Hit),
              (6, "rt_settings", Settings), (7, "rt_stats", Stats), (8, "rt_image", Image),
              (9, "rt_nff_info", NffInfo), (10, "rt_light", Light), (11, "rt_texture", Texture),
              (12, "rt_nff_image", NffImage)]


def abi_check_value(structs=None):
    """RT_ABI_CHECK of whitted.h, computed from these mirrors: (major << 24)
    plus RT_ABI_TERM(id, size) = (2 id + 1) * 2654435761 * size of every
    public struct, mod 2^32."""
    structs = STRUCT_IDS if structs is None else structs
    h = VERSION_MAJOR << 24
    for sid, _, mirror in structs:
        h += ((2 * sid + 1) * 2654435761 & 0xFFFFFFFF) * ctypes.sizeof(mirror)
    return h & 0xFFFFFFFF


ABI_CHECK = abi_check_value()

# ---------------------------------------------------------------- finding
_HERE = os.path.dirname(os.path.abspath(__file__))
# python/whitted -> the repository root, for running from a build tree.
_REPO = os.path.dirname(os.path.dirname(_HERE))


def _beside(directory, name):
    """lib<name>.so in directory, else its soname-versioned copy there
    (libwhitted.so.0: what a wheel holds), else the plain name."""
    plain = os.path.join(directory, name + ".so")
    if os.path.exists(plain):
        return plain
    found = sorted(glob.glob(os.path.join(directory, name + ".so.*")), key=len)
    return found[0] if found else plain


def _candidates():
    """(core, tools) path pairs to try, best first, each with a reason."""
    env = os.environ.get("WHITTED_LIB")
    if env:
        # An explicit choice is the only one tried: silently falling back to
        # another copy would hide exactly the mistake the user is fixing.
        return [(env, _beside(os.path.dirname(os.path.abspath(env)), "libwhitted_tools"),
                 "WHITTED_LIB")]
    out = [(_beside(_HERE, "libwhitted"), _beside(_HERE, "libwhitted_tools"),
            "installed next to the package")]
    build = os.path.join(_REPO, os.environ.get("WHITTED_BUILD", "build"))
    out.append((os.path.join(build, "libwhitted.so"), os.path.join(build, "libwhitted_tools.so"),
                "build tree"))
    return out


def _load():
    """Loads the first core library found, checks it against the mirrors,
    then loads the tools library beside it."""
    tried = []
    for core, tools, why in _candidates():
        if not os.path.exists(core):
            tried.append("%s (%s): not found" % (core, why))
            continue
        if not os.path.exists(tools):
            tried.append("%s (%s): found, but %s is missing" % (core, why, tools))
            continue
        try:
            lib = ctypes.CDLL(core)
        except OSError as e:
            raise WhittedLibraryError(RT_ERR_NOT_FOUND, "cannot load %s (%s): %s" % (core, why, e))
        check_abi(lib, core)
        try:
            # After the core: the tools library's DT_NEEDED libwhitted.so.0
            # then resolves to this very copy (matched by soname).
            tlib = ctypes.CDLL(tools)
        except OSError as e:
            raise WhittedLibraryError(RT_ERR_NOT_FOUND, "cannot load %s: %s" % (tools, e))
        return lib, tlib, core
    raise WhittedLibraryError(
        RT_ERR_NOT_FOUND,
        "libwhitted.so not found; run `make` in the whitted tree, then set "
        "WHITTED_LIB=/path/to/build/libwhitted.so or reinstall the package. Tried:\n  " +
        "\n  ".join(tried))


def check_abi(lib, path, structs=None, expect_version=VERSION, abi_check=None):
    """Raises WhittedLibraryError unless the library at path has this
    version and reports the sizes of these mirrors.  Only the three query
    calls are bound before this passes, so a stale library cannot be called
    with a wrong layout."""
    structs = STRUCT_IDS if structs is None else structs
    abi_check = ABI_CHECK if abi_check is None else abi_check
    try:
        lib.rt_version.restype = c_uint32
        lib.rt_version.argtypes = []
        lib.rt_struct_size.restype = c_size_t
        lib.rt_struct_size.argtypes = [c_int32]
        lib.rt_abi_check.restype = c_uint32
        lib.rt_abi_check.argtypes = []
    except AttributeError as e:
        raise WhittedLibraryError(RT_ERR_ABI, "%s is not a whitted library: %s" % (path, e))
    got = lib.rt_version()
    if got >> 16 != expect_version >> 16 or got < expect_version:
        raise WhittedLibraryError(
            RT_ERR_ABI, "%s is version %d.%d.%d; this package needs %d.%d.%d or a later %d.x "
            "(rebuild the library or reinstall the package)" % (
                path, got >> 16, (got >> 8) & 255, got & 255, expect_version >> 16,
                (expect_version >> 8) & 255, expect_version & 255, expect_version >> 16))
    bad = []
    for sid, cname, mirror in structs:
        n = lib.rt_struct_size(sid)
        if n != ctypes.sizeof(mirror):
            bad.append("%s is %d bytes in the library, %d in the binding" % (
                cname, n, ctypes.sizeof(mirror)))
    unknown = max(sid for sid, _, _ in structs) + 1
    if lib.rt_struct_size(unknown):
        bad.append("the library has a public struct (id %d) the binding does not mirror" % unknown)
    if bad:
        raise WhittedLibraryError(RT_ERR_ABI, "%s does not match the binding (stale build?): %s"
                                  % (path, "; ".join(bad)))
    if lib.rt_abi_check() != abi_check:
        raise WhittedLibraryError(RT_ERR_ABI, "%s: rt_abi_check() is 0x%08x, the binding computes "
                                  "0x%08x (stale build?)" % (path, lib.rt_abi_check(), abi_check))


# ---------------------------------------------------------------- prototypes
def _bind(lib, name, restype, *argtypes):
    try:
        f = getattr(lib, name)
    except AttributeError:
        raise WhittedLibraryError(RT_ERR_ABI, "%s has no %s(): it is older than this binding "
                                  "(rebuild it, or reinstall the package)" % (lib._name, name)) \
            from None
    f.restype = restype
    f.argtypes = list(argtypes)


PROGRESS_FN = ctypes.CFUNCTYPE(None, c_int, c_int, c_void_p)
# rt_progress_fn: int32_t (*)(void *user, int32_t done, int32_t total); non-zero stops.
PROGRESS_HOOK = ctypes.CFUNCTYPE(c_int32, c_void_p, c_int32, c_int32)
# rt_nff_piece_fn: the block of piece i (an address), or NULL.
PIECE_FN = ctypes.CFUNCTYPE(c_void_p, c_void_p, c_int32)

S = c_void_p  # rt_scene *: opaque, points into the Python-owned block
V = Vec3
P = POINTER


def _declare(lib, tlib):
    i32, u32 = c_int32, c_uint32
    for name, res, args in [
        ("rt_version_string", c_char_p, []),
        ("rt_status_string", c_char_p, [i32]),
        ("rt_stats_add", None, [P(Stats), P(Stats)]),
        ("rt_scene_bytes", c_size_t, [P(Capacity)]),
        ("rt_scene_init_abi", i32, [c_void_p, c_size_t, P(Capacity), u32, P(S)]),
        ("rt_scene_last_error", c_char_p, [S]),
        ("rt_scene_set_background", i32, [S, V]),
        ("rt_scene_set_ambient", i32, [S, V]),
        ("rt_material_default", None, [P(Material)]),
        ("rt_scene_add_material", i32, [S, P(Material)]),
        ("rt_scene_add_texture", i32, [S, P(Texture)]),
        ("rt_scene_set_material_map", i32, [S, i32, i32, i32, c_float]),
        ("rt_scene_add_sphere", i32, [S, V, c_float, i32, i32]),
        ("rt_scene_add_plane", i32, [S, V, V, i32]),
        ("rt_scene_add_triangle", i32, [S, P(Vec3), P(Vec3), i32]),
        ("rt_scene_add_polygon", i32, [S, P(Vec3), i32, i32]),
        ("rt_scene_add_cone", i32, [S, V, c_float, V, c_float, i32, i32]),
        ("rt_scene_add_mesh", i32, [S, c_void_p, u32, c_void_p, c_void_p, c_void_p, u32, i32,
                                    c_void_p, P(u32)]),
        ("rt_scene_add_instance", i32, [S, i32, P(c_float), i32]),
        ("rt_scene_add_group", i32, [S, P(i32), u32]),
        ("rt_scene_set_mesh_visible", i32, [S, i32, i32]),
        ("rt_scene_commit", i32, [S]),
        ("rt_scene_update_sphere", i32, [S, i32, V, c_float]),
        ("rt_scene_update_mesh", i32, [S, i32, c_void_p, u32]),
        ("rt_scene_refit", i32, [S]),
        ("rt_scene_counts", i32, [S, P(Capacity), P(c_size_t)]),
        ("rt_scene_add_point_light", i32, [S, V, V, i32]),
        ("rt_scene_add_directional_light", i32, [S, V, V]),
        ("rt_scene_add_light", i32, [S, P(Light)]),
        ("rt_settings_default", None, [P(Settings)]),
        ("rt_render_check", i32, [S, P(Camera), P(Settings), P(Image), c_char_p, c_size_t]),
        ("rt_render", i32, [S, P(Camera), P(Settings), P(Image), P(Stats)]),
        ("rt_render_progress", i32, [S, P(Camera), P(Settings), P(Image), P(Stats), PROGRESS_HOOK,
                                     c_void_p]),
        ("rt_render_layers", i32, [S, P(Camera), P(Settings), i32, i32, i32, i32, i32, i32,
                                   P(c_float), P(c_float), P(c_int32)]),
        ("rt_scene_bounds", i32, [S, P(Vec3), P(Vec3)]),
        ("rt_camera_ray", i32, [P(Camera), i32, i32, c_float, c_float, P(Ray), P(c_float)]),
        ("rt_camera_ray_lens", i32, [P(Camera), i32, i32, c_float, c_float, c_float, c_float, P(Ray),
                                     P(c_float)]),
        ("rt_intersect", i32, [S, P(Ray), c_float, c_float, P(Hit)]),
        # Batches pass numpy buffers' addresses: void * here.
        ("rt_intersect_many", i32, [S, c_void_p, i32, c_float, c_float, c_void_p]),
        ("rt_pick", i32, [S, P(Camera), i32, i32, i32, i32, P(Hit)]),
        ("rt_nff_capacity", i32, [c_char_p, c_size_t, P(Capacity), c_char_p, c_size_t]),
        ("rt_nff_capacity_bound", i32, [c_char_p, c_size_t, P(Capacity)]),
        ("rt_load_nff", i32, [S, c_char_p, c_size_t, c_char_p, i32, P(Camera), P(NffInfo)]),
        ("rt_load_nff_counted", i32, [S, c_char_p, c_size_t, c_char_p, i32, P(Camera), P(NffInfo), c_void_p, i32,
                                      P(Capacity)]),
        ("rt_nff_piece_bytes", c_size_t, [c_size_t]),
        ("rt_nff_read_piece", i32, [c_void_p, c_size_t, c_size_t, c_size_t, c_void_p, c_size_t]),
        ("rt_load_nff_pieces", i32, [S, c_char_p, c_size_t, c_char_p, i32, P(Camera), P(NffInfo), c_void_p, i32,
                                     P(Capacity), i32, PIECE_FN, c_void_p]),
        ("rt_builtin_capacity", i32, [c_char_p, P(Capacity)]),
        ("rt_load_builtin", i32, [S, c_char_p, P(Camera)]),
        ("rt_builtin_name", c_char_p, [i32]),
    ]:
        _bind(lib, name, res, *args)
    for name, res, args in [
        ("wt_image_to_srgb8", None, [P(Image), c_void_p]),
        ("wt_image_write", c_int, [P(Image), c_char_p, c_char_p, c_size_t]),
        ("wt_image_write_with", c_int, [P(Image), c_char_p, P(WriteOptions), c_char_p, c_size_t]),
        ("wt_image_to_8bit", None, [P(Image), i32, c_void_p]),
        ("wt_image_to_16bit", None, [P(Image), i32, c_void_p]),
        ("wt_png_available", c_int, []),
        ("wt_exr_available", c_int, []),
        ("wt_camera_frame", c_int, [Vec3, Vec3, c_int32, c_int32, P(Camera)]),
        ("wt_exr_read_channel", c_int, [c_char_p, c_char_p, P(c_int32), P(c_int32),
                                        P(P(c_float)), c_char_p, c_size_t]),
        ("wt_render_parallel", i32, [S, P(Camera), P(Settings), P(Image), i32, P(Stats),
                                     PROGRESS_FN, c_void_p, c_void_p]),
        ("wt_cpu_count", i32, []),
        ("wt_scene_commit", i32, [S]),
        ("wt_camera_hits", i32, [S, P(Camera), i32, i32, i32, i32, c_void_p]),
        ("wt_occluded_many", i32, [S, c_void_p, i32, c_float, c_float, c_void_p]),
    ]:
        _bind(tlib, name, res, *args)


lib, tools, LIB_PATH = _load()
_declare(lib, tools)


def portable_hint(msg):
    """msg, with a word on the wheels where the library is the portable
    build (no libpng: manylinux2014) and msg says "rebuild" (a feature it
    was built without): a wheel user cannot rebuild, but can install the
    full wheel."""
    if tools.wt_png_available() or "rebuild" not in msg:
        return msg
    return msg + "; this is the portable whitted wheel (manylinux2014): the manylinux_2_34 " \
        "wheel has it, on glibc 2.34 or later (python/README.md, Install)"


# ---------------------------------------------------------------- helpers
def fail(code, message=None):
    """The WhittedError subclass for status code (errors.py); message
    defaults to the library's description of the code."""
    if message is None:
        s = lib.rt_status_string(code)
        message = s.decode().split(": ", 1)[-1] if s else "status %d" % code
    return make_error(code, message)


def errbuf(n=512):
    return ctypes.create_string_buffer(n)


def vec3(v, what="vector"):
    """A Vec3 from any 3 numbers (tuple, list, numpy array); a scalar means
    (v, v, v), which is what colours usually want.  Bools (True would be
    1) and strings ("123" would be 1, 2, 3), alone or as components, and
    arrays of other than real dtypes raise a DtypeError (a TypeError and
    a ValueError, as the array checks do); other misfits a ValueError."""
    def wrong_kind(c):
        return _arrays.is_bool(c) or isinstance(c, (str, bytes))
    if wrong_kind(v) or (isinstance(v, _np.ndarray) and v.dtype.kind not in "fiu"):
        raise _arrays.DtypeError("%s: expected 3 numbers (or one for grey), got %r" % (what, v))
    try:
        if isinstance(v, numbers.Real):
            return Vec3(v, v, v)
        comps = list(v)
        if any(wrong_kind(c) for c in comps):
            raise _arrays.DtypeError("%s: expected 3 numbers, got %r (a %s among them)"
                                     % (what, v, type(next(c for c in comps if wrong_kind(c))).__name__))
        x, y, z = (float(c) for c in comps)
    except _arrays.DtypeError:
        raise
    except (TypeError, ValueError):
        raise ValueError("%s: expected 3 numbers, got %r" % (what, v)) from None
    return Vec3(x, y, z)


def tup(v):
    return (v.x, v.y, v.z)
