"""Builds the `whitted` wheel: the pure-Python package (ctypes) plus the two
C libraries it loads, copied from a `make` build into the package directory.

The libraries come from $WHITTED_LIB's directory if set, else from
../$WHITTED_BUILD (default ../build); when neither holds them and the
whitted source tree is there, `make` is run first, so `pip wheel ./python`
works from a clean clone.  Editable installs copy nothing and load from the
build tree.

The wheel is tagged py3-none-<platform>: ctypes needs no CPython ABI, so one
wheel serves every CPython 3.9+ of the platform.  `auditwheel repair` (see
`make wheel`) then grafts libpng and zlib into it and retags it manylinux."""
import glob
import os
import re
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

try:  # setuptools >= 70.1 has its own; older ones use the wheel package's
    from setuptools.command.bdist_wheel import bdist_wheel
except ImportError:  # pragma: no cover
    from wheel.bdist_wheel import bdist_wheel

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def lib_dir():
    env = os.environ.get("WHITTED_LIB")
    if env:
        return os.path.dirname(os.path.abspath(env))
    return os.path.join(REPO, os.environ.get("WHITTED_BUILD", "build"))


def soname(path):
    """DT_SONAME of a shared library (readelf), or None."""
    try:
        out = subprocess.run(["readelf", "-d", path], capture_output=True, text=True).stdout
    except OSError:
        return None
    m = re.search(r"\(SONAME\)\s+Library soname: \[([^\]]+)\]", out)
    return m.group(1) if m else None


class BuildPyWithLibs(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        src = lib_dir()
        core = os.path.join(src, "libwhitted.so")
        tools = os.path.join(src, "libwhitted_tools.so")
        if not (os.path.exists(core) and os.path.exists(tools)):
            if os.environ.get("WHITTED_LIB") or not os.path.exists(os.path.join(REPO, "Makefile")):
                raise SystemExit("whitted: %s or %s not found; run `make` in the whitted tree "
                                 "first (or set WHITTED_LIB=/path/to/libwhitted.so)" % (core, tools))
            subprocess.check_call(["make", "-C", REPO, "-j2", "B=" + os.path.relpath(src, REPO)])
        dst = os.path.join(self.build_lib, "whitted")
        os.makedirs(dst, exist_ok=True)
        for old in glob.glob(os.path.join(dst, "libwhitted*.so*")):
            os.remove(old)
        # Each under its soname: that is the name libwhitted_tools.so's
        # DT_NEEDED (found through its rpath $ORIGIN) asks for.
        for lib in (core, tools):
            name = soname(lib) or os.path.basename(lib)
            shutil.copyfile(os.path.realpath(lib), os.path.join(dst, name))


class BinaryDistribution(Distribution):
    """The wheel carries shared libraries: not pure, so it goes to platlib
    and gets a platform tag."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    """Independent of the Python version and ABI: py3-none-<platform>."""

    def get_tag(self):
        return "py3", "none", super().get_tag()[2]


setup(cmdclass={"build_py": BuildPyWithLibs, "bdist_wheel": PlatformWheel},
      distclass=BinaryDistribution)
