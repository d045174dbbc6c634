"""Rendered images and image files.

Image is a small wrapper, not an ndarray subclass: `img.pixels` is the
(H, W, 3) float32 linear RGB array (row 0 at the top) and `np.asarray(img)`
gives it too; `img[y, x]`, `img.shape` and `img.dtype` pass through.  It
carries the render's RenderStats, converts to 8-bit codes, saves through
the C tools library (libpng, OpenEXR) and shows itself in Jupyter
(_repr_png_).  Where the tools library was built without libpng (the
portable manylinux2014 wheel), PNG files are encoded here with zlib from
the same C-made codes: the pixels are the same, only the deflate stream
differs.

Encodings of 8- and 16-bit files: "srgb" (IEC 61966-2-1, tagged) or
"linear" (the values as they are, round(255 v)).  An image's .encoding is
what save() and the notebook use unless told: "linear" for NFF scenes
(their colours were meant to reach the screen as they are, as the CLI
writes them), "srgb" for built-in and hand-built scenes (linear radiance).
"""
import ctypes
import os
import struct
import tempfile
import zlib
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from . import _arrays, _ffi

IMAGE_EXTENSIONS = (".png", ".ppm", ".pfm", ".exr")
PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class RenderStats:
    """Exact ray counts of a render (rt_stats), its size, thread count and
    wall time in milliseconds (of the C call, measured in Python)."""
    width: int
    height: int
    eye_rays: int
    eye_hits: int
    reflection_rays: int
    refraction_rays: int
    shadow_rays: int
    tests: Dict[str, int] = field(default_factory=dict)   # kind name -> ray/primitive tests
    node_visits: int = 0
    max_stack: int = 0
    threads: int = 1
    render_ms: float = 0.0

    @classmethod
    def from_c(cls, st: "_ffi.Stats", width: int, height: int, threads: int,
               render_ms: float) -> "RenderStats":
        """From an rt_stats struct."""
        return cls(width=width, height=height, eye_rays=st.eye_rays, eye_hits=st.eye_hits,
                   reflection_rays=st.reflection_rays, refraction_rays=st.refraction_rays,
                   shadow_rays=st.shadow_rays,
                   tests={k: st.tests[i] for i, k in enumerate(_ffi.KIND_NAMES)},
                   node_visits=st.node_visits, max_stack=st.max_stack, threads=threads,
                   render_ms=render_ms)

    @property
    def total_rays(self) -> int:
        """Eye, reflection, refraction and shadow rays together."""
        return self.eye_rays + self.reflection_rays + self.refraction_rays + self.shadow_rays


class Image:
    """A rendered linear RGB image.

    pixels    -- (H, W, 3) float32 array, linear, row 0 at the top
    stats     -- RenderStats of the render (None for an image made by hand)
    depth     -- (H, W) float32 distance along each pixel-centre eye ray to
                 the first hit, inf for background (render(..., aov=True))
    normal    -- (H, W, 3) float32 shading normal there, 0 for background
    object_id -- (H, W) int32 object id there, -1 for background
    encoding  -- "srgb" or "linear": the default of save() and _repr_png_

    np.asarray(img) is img.pixels; img[y, x] indexes it; other ndarray
    attributes (img.max(), img.mean(axis=2)) are the pixels'.
    """

    __slots__ = ("pixels", "stats", "depth", "normal", "object_id", "encoding")

    def __init__(self, pixels: Any, stats: Optional[RenderStats] = None, encoding: str = "srgb"):
        self.pixels = _arrays.image(pixels, "pixels")
        self.stats = stats
        _encoding(encoding)
        self.encoding = encoding
        self.depth: Optional[np.ndarray] = None
        self.normal: Optional[np.ndarray] = None
        self.object_id: Optional[np.ndarray] = None

    @property
    def width(self) -> int:
        """Width in pixels."""
        return self.pixels.shape[1]

    @property
    def height(self) -> int:
        """Height in pixels."""
        return self.pixels.shape[0]

    @property
    def shape(self) -> Tuple[int, int, int]:
        """(height, width, 3), as numpy says it."""
        return self.pixels.shape

    @property
    def dtype(self) -> np.dtype:
        """float32."""
        return self.pixels.dtype

    def __array__(self, dtype=None, copy=None):
        if dtype is None or np.dtype(dtype) == self.pixels.dtype:
            return self.pixels.copy() if copy else self.pixels
        return self.pixels.astype(dtype)

    def __getitem__(self, index):
        return self.pixels[index]

    def __getattr__(self, name: str):
        # Other ndarray attributes (img.max(), img.mean(axis=2), img.astype)
        # come from the pixels, without putting numpy's hundreds of methods
        # into help(Image) or dir(img).
        if name.startswith("_") or name in Image.__slots__:
            raise AttributeError(name)
        try:
            return getattr(self.pixels, name)
        except AttributeError:
            raise AttributeError("'Image' object has no attribute %r" % name) from None

    def __len__(self) -> int:
        return self.pixels.shape[0]

    def srgb8(self) -> np.ndarray:
        """(H, W, 3) uint8 sRGB (IEC 61966-2-1, as the CLI writes PNGs)."""
        return to_srgb8(self.pixels)

    def save(self, path: PathLike, encoding: Optional[str] = None, bits: int = 8,
             layers: Optional[Dict[str, np.ndarray]] = None) -> None:
        """Writes .png / .ppm (8 or 16 bits, encoding "srgb" or "linear",
        default self.encoding), .pfm or .exr (linear float; layers adds EXR
        channels Z, N.X N.Y N.Z, id: Scene.layers()'s dict, or True for this
        image's own depth/normal/object_id from render(aov=True)),
        atomically: a failed write leaves no partial file."""
        if layers is True:
            if self.depth is None:
                raise ValueError("layers=True needs an image rendered with aov=True")
            layers = {"depth": self.depth, "normal": self.normal, "object": self.object_id}
        save_image(self.pixels, path, encoding=encoding or self.encoding, bits=bits,
                   layers=layers)

    def _repr_png_(self) -> bytes:
        """PNG bytes (in self.encoding), so Jupyter shows the image."""
        return png_bytes(self.pixels, self.encoding)

    def __repr__(self) -> str:
        s = self.stats
        extra = "" if s is None else ", %d eye rays, %d rays in all, %.0f ms on %d thread%s" % (
            s.eye_rays, s.total_rays, s.render_ms, s.threads, "" if s.threads == 1 else "s")
        return "<whitted.Image %dx%d linear RGB float32%s>" % (self.width, self.height, extra)


def new_image(width: int, height: int) -> Tuple[Image, "_ffi.Image"]:
    """(Image with zeroed pixels, an rt_image over them)."""
    img = Image.__new__(Image)
    img.pixels = np.zeros((height, width, 3), np.float32)
    img.stats = img.depth = img.normal = img.object_id = None
    img.encoding = "srgb"
    return img, rt_image(img.pixels)


def rt_image(arr: np.ndarray) -> "_ffi.Image":
    """An rt_image over arr's own memory (a C-contiguous (H, W, 3)
    float32 array); the caller keeps arr alive."""
    assert arr.dtype == np.float32 and arr.ndim == 3 and arr.shape[2] == 3 \
        and arr.flags.c_contiguous
    return _ffi.Image(arr.shape[1], arr.shape[0], arr.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))


# The exact inverses of the 8-bit encodings: _DECODE8[e][v] encodes back to
# v (checked in the tests), so an 8-bit image survives a round trip.
def _srgb_decode(v: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 decoding of values in [0, 1]."""
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


_DECODE8 = {"srgb": _srgb_decode(np.arange(256) / 255.0).astype(np.float32),
            "linear": (np.arange(256) / 255.0).astype(np.float32)}


def _encoding(value: Optional[str]) -> int:
    """WT_ENCODING_* of a name (None: sRGB)."""
    if value is None:
        return _ffi.WT_ENCODING_SRGB
    try:
        return _ffi.ENCODING_NAMES.index(str(value).lower())
    except ValueError:
        raise ValueError("encoding must be 'srgb' or 'linear', got %r" % (value,)) from None


def as_linear(img: Any, what: str = "image", encoding: Optional[str] = None) -> np.ndarray:
    """Any image-like as (H, W, 3) float32 linear: float arrays as they
    are (float64 converted), uint8 arrays read as 8-bit codes in encoding
    (default "srgb": what srgb8() gives, what PNG viewers show), grey
    (H, W) repeated into 3 channels.  Other integer dtypes are refused:
    their scale is unknown."""
    if isinstance(img, Image):
        return img.pixels
    a = np.asarray(img)
    if a.dtype == np.uint8:
        return _arrays.image(_DECODE8[_ffi.ENCODING_NAMES[_encoding(encoding)]][a], what)
    if a.dtype.kind in "iub":
        raise TypeError("%s: %s pixels have no agreed scale; pass float linear values "
                        "(0..1) or uint8 sRGB" % (what, a.dtype))
    return _arrays.image(a, what)


def to_srgb8(img: Any) -> np.ndarray:
    """8-bit sRGB of a linear image: (H, W, 3) uint8.  A uint8 image is
    already 8-bit sRGB and comes back unchanged."""
    arr = as_linear(img)
    out = np.empty(arr.shape, np.uint8)
    _ffi.tools.wt_image_to_srgb8(ctypes.byref(rt_image(arr)), out.ctypes.data)
    return out


def to_8bit(img: Any, encoding: str = "srgb") -> np.ndarray:
    """8-bit codes of a linear image by encoding ("srgb", or "linear": the
    values as they are, round(255 v)): (H, W, 3) uint8."""
    enc = _encoding(encoding)
    arr = as_linear(img, encoding=encoding)
    out = np.empty(arr.shape, np.uint8)
    _ffi.tools.wt_image_to_8bit(ctypes.byref(rt_image(arr)), enc, out.ctypes.data)
    return out


def _layer_ptr(layers, key, shape, keep):
    """POINTER(c_float) to layers[key] as float32 of shape, or None."""
    if layers is not None and not hasattr(layers, "get"):
        raise TypeError("layers must be a dict of arrays as Scene.layers() returns "
                        "({'depth': ..., 'normal': ..., 'object': ...}), got %s" % type(layers).__name__)
    if not layers or layers.get(key) is None:
        return None
    arr = np.ascontiguousarray(layers[key], dtype=np.float32)
    if arr.shape != shape:
        raise ValueError("layer %r: expected shape %s, got %s" % (key, shape, arr.shape))
    keep.append(arr)
    return arr.ctypes.data_as(ctypes.POINTER(ctypes.c_float))


def save_image(img: Any, path: PathLike, encoding: Optional[str] = None, bits: int = 8,
               layers: Optional[Dict[str, np.ndarray]] = None) -> None:
    """Writes an image by extension, atomically (wt_image_write_with: a
    temporary file renamed on success).

    img: an Image, an (H, W, 3) or (H, W) float array of linear values, or
    a uint8 array of 8-bit codes in `encoding` (written to 8-bit files as
    they are).  .png / .ppm: 8 or 16 bits, encoding "srgb" or "linear"
    (None: the image's .encoding, else "srgb"); .pfm or .exr: linear float;
    .exr takes layers = {"depth": (H, W), "normal": (H, W, 3), "object":
    (H, W)} as channels Z, N.X N.Y N.Z, id.  ValueError for another
    extension, shape or an option the format cannot take, OSError if the
    file cannot be written."""
    path = os.fspath(path)
    if os.path.splitext(path)[1].lower() not in IMAGE_EXTENSIONS:
        raise ValueError("%s: unknown image format (use .png, .ppm, .pfm or .exr)" % path)
    if encoding is None:
        encoding = getattr(img, "encoding", None)
    opts = _ffi.WriteOptions()
    opts.encoding = _encoding(encoding)
    arr = as_linear(img, encoding=encoding)
    if bits not in (8, 16):
        raise ValueError("bits must be 8 or 16, got %r" % (bits,))
    opts.bits = bits
    keep: list = []
    h, w = arr.shape[:2]
    opts.depth = _layer_ptr(layers, "depth", (h, w), keep)
    opts.normal = _layer_ptr(layers, "normal", (h, w, 3), keep)
    opts.object = _layer_ptr(layers, "object", (h, w), keep)
    err = ctypes.create_string_buffer(512)
    folder = os.path.dirname(os.fspath(path)) or "."
    if not os.path.isdir(folder):
        # Said here: the library's message would name its temporary file.
        raise FileNotFoundError("%s: No such file or directory (the folder %s does not exist)" % (os.fspath(path), folder))
    if path.lower().endswith(".png") and not png_native():
        if opts.depth or opts.normal or opts.object:   # NULL pointers are false
            raise ValueError("%s: depth, normal and object layers need an .exr file" % path)
        _write_atomic(path, _png_encode(arr, opts.encoding, bits))
        return
    if _ffi.tools.wt_image_write_with(ctypes.byref(rt_image(arr)), os.fsencode(path),
                                      ctypes.byref(opts), err, len(err)) != 0:
        msg = err.value.decode(errors="replace")
        if "need an .exr" in msg or "16 bits is for" in msg or "no OpenEXR" in msg:
            raise ValueError(_ffi.portable_hint(msg))
        raise OSError(msg)


def png_bytes(img: Any, encoding: Optional[str] = None) -> bytes:
    """The PNG file save_image would write, as bytes."""
    if not png_native():
        if encoding is None:
            encoding = getattr(img, "encoding", None)
        return _png_encode(as_linear(img, encoding=encoding), _encoding(encoding), 8)
    with tempfile.TemporaryDirectory(prefix="whitted-") as d:
        p = os.path.join(d, "image.png")
        save_image(img, p, encoding=encoding)
        with open(p, "rb") as f:
            return f.read()


def png_native() -> bool:
    """True when the tools library writes PNG through libpng; False in a
    build without it (the portable wheel), where this module encodes PNG
    with zlib instead (same pixels, same colour chunks)."""
    return bool(_ffi.tools.wt_png_available())


def _png_chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + \
        struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)


def _png_encode(arr: np.ndarray, encoding: int, bits: int) -> bytes:
    """A PNG file of a linear (H, W, 3) float32 image: the codes the C
    writer would store (wt_image_to_8bit / wt_image_to_16bit), RGB, no
    interlace, each row Sub-filtered as the libpng path does, sRGB, gAMA
    and cHRM chunks for sRGB (what libpng's png_set_sRGB_gAMA_and_cHRM
    writes)."""
    h, w = arr.shape[:2]
    c_img = rt_image(arr)
    if bits == 16:
        codes = np.empty((h, w * 6), np.uint8)
        _ffi.tools.wt_image_to_16bit(ctypes.byref(c_img), encoding, codes.ctypes.data)
        bpp = 6
    else:
        codes = np.empty((h, w * 3), np.uint8)
        _ffi.tools.wt_image_to_8bit(ctypes.byref(c_img), encoding, codes.ctypes.data)
        bpp = 3
    rows = np.empty((h, codes.shape[1] + 1), np.uint8)
    rows[:, 0] = 1                                    # filter type Sub
    rows[:, 1:bpp + 1] = codes[:, :bpp]
    rows[:, bpp + 1:] = codes[:, bpp:] - codes[:, :-bpp]   # uint8 wraps mod 256, as Sub wants
    out = [b"\x89PNG\r\n\x1a\n",
           _png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, 2, 0, 0, 0))]
    if encoding != _ffi.WT_ENCODING_LINEAR:
        out += [_png_chunk(b"sRGB", b"\x00"), _png_chunk(b"gAMA", struct.pack(">I", 45455)),
                _png_chunk(b"cHRM", struct.pack(">8I", 31270, 32900, 64000, 33000, 30000, 60000,
                                                15000, 6000))]
    out += [_png_chunk(b"IDAT", zlib.compress(rows.tobytes(), 3)), _png_chunk(b"IEND", b"")]
    return b"".join(out)


def _write_atomic(path: str, data: bytes) -> None:
    """data to path through a temporary file beside it, renamed on
    success, as the C writer does: a failed write leaves no partial file."""
    tmp = "%s.tmp%d" % (path, os.getpid())
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise OSError("%s: could not write image (%s)" % (path, e.strerror or e)) from None


_libc = ctypes.CDLL(None)
_libc.free.argtypes = [ctypes.c_void_p]


def exr_available() -> bool:
    """True when the tools library was built with OpenEXR."""
    return bool(_ffi.tools.wt_exr_available())


def read_exr_channel(path: PathLike, channel: str) -> np.ndarray:
    """One float channel ("R", "Z", "N.X", "id", ...) of an EXR file, read
    by the OpenEXR library: an (H, W) float32 array."""
    w, h = ctypes.c_int32(), ctypes.c_int32()
    out = ctypes.POINTER(ctypes.c_float)()
    err = ctypes.create_string_buffer(512)
    if _ffi.tools.wt_exr_read_channel(os.fsencode(path), channel.encode(), ctypes.byref(w),
                                      ctypes.byref(h), ctypes.byref(out), err, len(err)) != 0:
        raise OSError(err.value.decode(errors="replace"))
    try:
        return np.ctypeslib.as_array(out, shape=(h.value, w.value)).copy()
    finally:
        _libc.free(ctypes.cast(out, ctypes.c_void_p))
