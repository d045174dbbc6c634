"""whitted: a Whitted-style ray tracer (C library, ctypes binding, numpy).

    import whitted
    scene = whitted.Scene.from_nff("balls.nff")       # or Scene(), then add_*
    img = scene.render(640, 480, spp=2, progress=True)
    img.save("balls.png"); img                        # Jupyter shows it
    hits = scene.intersect(origins, directions)       # (n, 3) arrays -> Hits
    seen = scene.visible(points_a, points_b)          # bool line of sight

Scene       materials, objects, lights; render(), intersect(), occluded(),
            visible(), pick(), camera_hits() (depth / normal / id maps)
Camera      pinhole camera (eye, at, up, fov in degrees)
Image       a render: .pixels (H, W, 3) float32 linear, .stats, .save()
Hits        batch query results, a dict of arrays (t, point, normal, ...)
save_image, to_srgb8, to_8bit    image files (.png .ppm .pfm .exr) and 8-bit
            codes of any (H, W, 3) array; read_exr_channel, exr_available,
            png_native (False on the portable wheel: PNG encoded in Python)
WhittedError           base of the exceptions (whitted.errors lists them)

Arrays in are (..., 3) for points and directions; float64 is converted to
float32, the library's precision.  Renders and queries release the GIL
and may run from several threads at once on one scene; Ctrl-C stops them
with KeyboardInterrupt.  The library is found next to the package (a
wheel), else through $WHITTED_LIB, else in the build tree.
"""
from . import _ffi
from .errors import (CancelledError, CapacityError, InvalidArgumentError,  # noqa: F401
                     NotFoundError, ParseError, SceneStateError, STATUS_NAMES, WhittedError,
                     WhittedLibraryError)
from .hits import Hit, Hits, KIND_NAMES
from .image import (Image, RenderStats, exr_available, png_native, read_exr_channel, save_image,
                    to_8bit, to_srgb8)
from .scene import DEFAULT_CAPACITY, Camera, Scene, builtin_names

__version__: str = _ffi.lib.rt_version_string().decode()
library_path: str = _ffi.LIB_PATH


def cpu_count() -> int:
    """Cores the C thread pool uses when threads=0 or None (wt_cpu_count)."""
    return _ffi.tools.wt_cpu_count()


# The exception subclasses are importable from here but left out of
# __all__, so help(whitted) does not repeat BaseException's methods for
# each of them; help(whitted.errors) shows the hierarchy.
__all__ = ["Scene", "Camera", "Image", "Hit", "Hits", "RenderStats", "save_image", "to_srgb8",
           "to_8bit", "read_exr_channel", "exr_available", "png_native", "builtin_names", "cpu_count",
           "WhittedError", "KIND_NAMES", "DEFAULT_CAPACITY",
           "library_path", "__version__"]
