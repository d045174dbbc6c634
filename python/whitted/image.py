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

IMAGE_EXTENSIONS = (".png", ".ppm", ".pfm")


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

    def save(self, path):
        save_image(self, path)


if np is not None:
    class RenderedImage(np.ndarray):
        """An (H, W, 3) float32 linear RGB image; .stats holds RenderStats."""

        def __array_finalize__(self, obj):
            self.stats = getattr(obj, "stats", None)

        width = property(lambda self: self.shape[1])
        height = property(lambda self: self.shape[0])

        def srgb8(self):
            """(H, W, 3) uint8 sRGB (IEC 61966-2-1, as the CLI writes PNGs)."""
            return to_srgb8(self)

        def save(self, path):
            """Writes .png (8-bit sRGB), .ppm or .pfm (linear float)."""
            save_image(self, path)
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


def save_image(img, path):
    """Writes a linear image by extension: .png (8-bit sRGB), .ppm, or .pfm
    (linear float), atomically (wt_image_write).  ValueError for another
    extension, OSError if the file cannot be written."""
    path = os.fspath(path)
    if os.path.splitext(path)[1] not in IMAGE_EXTENSIONS:
        raise ValueError("%s: unknown image format (use .png, .ppm or .pfm)" % path)
    img = _as_image(img)
    ci = _rt_image(img)
    err = ctypes.create_string_buffer(512)
    if _ffi.tools.wt_image_write(ctypes.byref(ci), os.fsencode(path), err, len(err)) != 0:
        raise OSError(err.value.decode(errors="replace"))
