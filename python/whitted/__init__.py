"""whitted: Python binding of the whitted ray tracer (ctypes, no compiled
extension).  Loads libwhitted.so (and libwhitted_tools.so beside it) from,
in order: $WHITTED_LIB if set; the package directory (an installed copy);
the build tree this package sits in (../build, or ../$WHITTED_BUILD).
Import fails with WhittedLibraryError if the library is missing or its
version or struct sizes differ from this binding's mirrors.

    import whitted
    scene = whitted.Scene.from_nff("balls1.nff")
    img = scene.render(threads=2)          # (H, W, 3) float32, linear
    img.save("balls.png"); print(img.stats.eye_rays)
"""
from .errors import STATUS_NAMES, WhittedError, WhittedLibraryError  # noqa: F401
from . import _ffi
from .image import (PlainImage, RenderedImage, RenderStats, exr_available, read_exr_channel,  # noqa: F401
                    save_image, to_8bit, to_srgb8)
from .scene import DEFAULT_CAPACITY, Camera, Hit, Hits, Scene, builtin_names  # noqa: F401

__version__ = _ffi.lib.rt_version_string().decode()
library_path = _ffi.LIB_PATH
HAVE_NUMPY = RenderedImage is not None


def cpu_count():
    """Cores the C thread pool uses when threads=0 (wt_cpu_count)."""
    return _ffi.tools.wt_cpu_count()


__all__ = ["Scene", "Camera", "Hit", "Hits", "RenderStats", "RenderedImage", "PlainImage",
           "WhittedError", "WhittedLibraryError", "save_image", "to_srgb8", "to_8bit", "exr_available",
           "read_exr_channel", "builtin_names",
           "cpu_count", "library_path", "HAVE_NUMPY", "DEFAULT_CAPACITY"]
