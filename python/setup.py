"""Copies the C libraries into the package when building a wheel, so an
installed `whitted` finds libwhitted.so.0 and libwhitted_tools.so next to
itself.  The package is pure Python (ctypes); the libraries come from a
`make` run: $WHITTED_LIB's directory if set, else ../$WHITTED_BUILD (default
../build).  Editable installs copy nothing and load from the build tree."""
import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def lib_dir():
    env = os.environ.get("WHITTED_LIB")
    if env:
        return os.path.dirname(os.path.abspath(env))
    return os.path.join(HERE, "..", os.environ.get("WHITTED_BUILD", "build"))


class BuildPyWithLibs(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        src = lib_dir()
        core = os.path.join(src, "libwhitted.so")
        tools = os.path.join(src, "libwhitted_tools.so")
        for p in (core, tools):
            if not os.path.exists(p):
                raise SystemExit("whitted: %s not found; run `make` in the whitted tree first "
                                 "(or set WHITTED_LIB=/path/to/libwhitted.so)" % p)
        dst = os.path.join(self.build_lib, "whitted")
        os.makedirs(dst, exist_ok=True)
        # Under its soname, which libwhitted_tools.so (rpath $ORIGIN) needs.
        shutil.copyfile(os.path.realpath(core), os.path.join(dst, "libwhitted.so.0"))
        shutil.copyfile(os.path.realpath(tools), os.path.join(dst, "libwhitted_tools.so"))


class BinaryDistribution(Distribution):
    """The wheel carries shared libraries: tag it for this platform."""

    def has_ext_modules(self):
        return True


setup(cmdclass={"build_py": BuildPyWithLibs}, distclass=BinaryDistribution)
