"""Rendered images: an (H, W, 3) float32 numpy array subclass when numpy is
installed, else a plain object with a flat array('f') of pixels.  Both
carry .stats and convert to sRGB or save through the C tools library
(wt_image_to_srgb8, wt_image_write), so no imaging package is needed."""
import ctypes
import os
from array import array
from dataclasses import dataclass, field

from . import _ffi

try:
    import numpy as np
except ImportError:  # numpy is optional; see PlainImage
    np = None

IMAGE_EXTENSIONS = (".png", ".ppm", ".pfm", ".exr")


@dataclass(frozen=True)
class RenderStats:
    """Exact ray counts of a render (rt_stats) plus its size, thread count
    and wall time in milliseconds (time of the C call, measured in Python)."""
    width: int
    height: int
    eye_rays: int
    eye_hits: int
    reflection_rays: int
    refraction_rays: int
    shadow_rays: int
    tests: dict = field(default_factory=dict)   # kind name -> ray/primitive tests
    node_visits: int = 0
    max_stack: int = 0
    threads: int = 1
    render_ms: float = 0.0

    @classmethod
    def from_c(cls, st, width, height, threads, render_ms):
        return cls(width=width, height=height, eye_rays=st.eye_rays, eye_hits=st.eye_hits,
                   reflection_rays=st.reflection_rays, refraction_rays=st.refraction_rays,
                   shadow_rays=st.shadow_rays,
                   tests={k: st.tests[i] for i, k in enumerate(_ffi.KIND_NAMES)},
                   node_visits=st.node_visits, max_stack=st.max_stack, threads=threads,
                   render_ms=render_ms)

    @property
    def total_rays(self):
        return self.eye_rays + self.reflection_rays + self.refraction_rays + self.shadow_rays


def _float_ptr(buf):
    """POINTER(c_float) to a writable buffer (array('f') or numpy array)."""
    if np is not None and isinstance(buf, np.ndarray):
        return buf.ctypes.data_as(ctypes.POINTER(ctypes.c_float))
    return ctypes.cast((ctypes.c_float * len(buf)).from_buffer(buf), ctypes.POINTER(ctypes.c_float))


class PlainImage:
    """A linear RGB float image without numpy: pixels is a flat array('f')
    of width*height*3 values, row 0 at the top."""

    def __init__(self, width, height, pixels=None, stats=None):
        self.width, self.height = width, height
        self.encoding = "srgb"    # what save() uses for .png/.ppm unless told
        self.pixels = pixels if pixels is not None else array("f", bytes(4 * width * height * 3))
        if len(self.pixels) != width * height * 3:
            raise ValueError("pixels must hold width*height*3 floats")
        self.stats = stats

    shape = property(lambda self: (self.height, self.width, 3))

    def pixel(self, x, y):
        i = (y * self.width + x) * 3
        return tuple(self.pixels[i:i + 3])

    def srgb8(self):
        """8-bit sRGB as bytes (height*width*3, row 0 first)."""
        return to_srgb8(self)

    def save(self, path, encoding=None, bits=8):
        save_image(self, path, encoding=encoding, bits=bits)


if np is not None:
    class RenderedImage(np.ndarray):
        """An (H, W, 3) float32 linear RGB image; .stats holds RenderStats."""

        def __array_finalize__(self, obj):
            self.stats = getattr(obj, "stats", None)
            # What save() uses for .png/.ppm unless told: Scene.render sets
            # "linear" for NFF scenes (their colours as they are), else "srgb".
            self.encoding = getattr(obj, "encoding", "srgb")

        width = property(lambda self: self.shape[1])
        height = property(lambda self: self.shape[0])

        def srgb8(self):
            """(H, W, 3) uint8 sRGB (IEC 61966-2-1, as the CLI writes PNGs)."""
            return to_srgb8(self)

        def save(self, path, encoding=None, bits=8, layers=None):
            """Writes .png/.ppm (8 or 16 bits, encoding "srgb" or "linear",
            default self.encoding), .pfm or .exr (linear float; layers, a
            dict from Scene.layers(), adds EXR channels Z, N.X/N.Y/N.Z, id)."""
            save_image(self, path, encoding=encoding, bits=bits, layers=layers)
else:
    RenderedImage = None


def new_image(width, height):
    """(image object, its rt_image) with zeroed pixels."""
    if np is not None:
        img = np.zeros((height, width, 3), np.float32).view(RenderedImage)
    else:
        img = PlainImage(width, height)
    return img, _rt_image(img)


def _rt_image(img):
    """An rt_image over img's own pixels (no copy: img must be C-contiguous
    float32 (H, W, 3) or a PlainImage).  The caller keeps img alive."""
    if isinstance(img, PlainImage):
        return _ffi.Image(img.width, img.height, _float_ptr(img.pixels))
    arr = img
    if arr.dtype != np.float32 or arr.ndim != 3 or arr.shape[2] != 3 or not arr.flags.c_contiguous:
        raise ValueError("expected a C-contiguous (H, W, 3) float32 array")
    return _ffi.Image(arr.shape[1], arr.shape[0], _float_ptr(arr))


def _as_image(img):
    """img itself if it is a PlainImage or a usable array, else a float32
    (H, W, 3) contiguous copy of any array-like."""
    if isinstance(img, PlainImage):
        return img
    if np is None:
        raise TypeError("without numpy only PlainImage (from Scene.render) is accepted")
    arr = np.ascontiguousarray(img, dtype=np.float32)
    if arr.ndim != 3 or arr.shape[2] != 3:
        raise ValueError("expected an (H, W, 3) image, got shape %s" % (arr.shape,))
    return arr


def to_srgb8(img):
    """8-bit sRGB of a linear image: (H, W, 3) uint8 with numpy, else bytes."""
    img = _as_image(img)
    ci = _rt_image(img)
    n = ci.width * ci.height * 3
    if np is not None:
        out = np.empty((ci.height, ci.width, 3), np.uint8)
        _ffi.tools.wt_image_to_srgb8(ctypes.byref(ci), out.ctypes.data)
        return out
    out = ctypes.create_string_buffer(n)
    _ffi.tools.wt_image_to_srgb8(ctypes.byref(ci), out)
    return out.raw[:n]


def _encoding(value):
    if value is None:
        return _ffi.WT_ENCODING_SRGB
    try:
        return _ffi.ENCODING_NAMES.index(str(value).lower())
    except ValueError:
        raise ValueError("encoding must be 'srgb' or 'linear', got %r" % (value,)) from None


def to_8bit(img, encoding="srgb"):
    """8-bit codes of a linear image by encoding ("srgb", or "linear": the
    values as they are, round(255 v)): (H, W, 3) uint8 with numpy, else bytes."""
    img = _as_image(img)
    ci = _rt_image(img)
    enc = _encoding(encoding)
    n = ci.width * ci.height * 3
    if np is not None:
        out = np.empty((ci.height, ci.width, 3), np.uint8)
        _ffi.tools.wt_image_to_8bit(ctypes.byref(ci), enc, out.ctypes.data)
        return out
    out = ctypes.create_string_buffer(n)
    _ffi.tools.wt_image_to_8bit(ctypes.byref(ci), enc, out)
    return out.raw[:n]


def _layer_ptr(layers, key, shape, keep):
    """POINTER(c_float) to layers[key] as float32 of shape, or None."""
    if not layers or layers.get(key) is None:
        return None
    if np is None:
        raise TypeError("layers need numpy")
    arr = np.ascontiguousarray(layers[key], dtype=np.float32)
    if arr.shape != shape:
        raise ValueError("layer %r: expected shape %s, got %s" % (key, shape, arr.shape))
    keep.append(arr)
    return arr.ctypes.data_as(ctypes.POINTER(ctypes.c_float))


def save_image(img, path, encoding=None, bits=8, layers=None):
    """Writes a linear image by extension, atomically (wt_image_write_with):
    .png / .ppm (8 or 16 bits; encoding "srgb" or "linear" = the values as
    they are; None = the image's .encoding, else "srgb"), .pfm or .exr
    (linear float; .exr takes layers = {"depth": (H, W), "normal": (H, W, 3),
    "object": (H, W)} as channels Z, N.X N.Y N.Z, id).  ValueError for
    another extension or an option the format cannot take, OSError if the
    file cannot be written."""
    path = os.fspath(path)
    if os.path.splitext(path)[1] not in IMAGE_EXTENSIONS:
        raise ValueError("%s: unknown image format (use .png, .ppm, .pfm or .exr)" % path)
    if encoding is None:
        encoding = getattr(img, "encoding", None)
    img = _as_image(img)
    ci = _rt_image(img)
    opts = _ffi.WriteOptions()
    opts.encoding = _encoding(encoding)
    if bits not in (8, 16):
        raise ValueError("bits must be 8 or 16, got %r" % (bits,))
    opts.bits = bits
    keep = []
    h, w = ci.height, ci.width
    opts.depth = _layer_ptr(layers, "depth", (h, w), keep)
    opts.normal = _layer_ptr(layers, "normal", (h, w, 3), keep)
    opts.object = _layer_ptr(layers, "object", (h, w), keep)
    err = ctypes.create_string_buffer(512)
    if _ffi.tools.wt_image_write_with(ctypes.byref(ci), os.fsencode(path), ctypes.byref(opts), err,
                                      len(err)) != 0:
        msg = err.value.decode(errors="replace")
        if "need an .exr" in msg or "16 bits is for" in msg or "no OpenEXR" in msg:
            raise ValueError(msg)
        raise OSError(msg)


_libc = ctypes.CDLL(None)
_libc.free.argtypes = [ctypes.c_void_p]


def exr_available():
    """True when the tools library was built with OpenEXR."""
    return bool(_ffi.tools.wt_exr_available())


def read_exr_channel(path, channel):
    """One float channel ("R", "Z", "N.X", "id", ...) of an EXR file, read
    by the OpenEXR library: an (H, W) float32 numpy array."""
    if np is None:
        raise TypeError("read_exr_channel needs numpy")
    w, h = ctypes.c_int32(), ctypes.c_int32()
    out = ctypes.POINTER(ctypes.c_float)()
    err = ctypes.create_string_buffer(512)
    if _ffi.tools.wt_exr_read_channel(os.fsencode(path), channel.encode(), ctypes.byref(w), ctypes.byref(h),
                                      ctypes.byref(out), err, len(err)) != 0:
        raise OSError(err.value.decode(errors="replace"))
    try:
        return np.ctypeslib.as_array(out, shape=(h.value, w.value)).copy()
    finally:
        _libc.free(ctypes.cast(out, ctypes.c_void_p))
