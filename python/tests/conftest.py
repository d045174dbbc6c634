"""Shared fixtures.

Two ways to run:
- from the source tree (make test-python): the package is python/whitted,
  the library $WHITTED_LIB (<build>/libwhitted.so), the CLI beside it;
- against an installed wheel (make test-wheel): WHITTED_TEST_INSTALLED=1,
  run from outside the source tree; the package and its libraries are the
  installed copy, checked below, and $WHITTED_TEST_BUILD names a build
  directory for what only it has (the CLI, libraries to link C tests with).
"""
import os
import struct
import subprocess
import sys

import numpy as np
import pytest

PYDIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(PYDIR)
INSTALLED = os.environ.get("WHITTED_TEST_INSTALLED") == "1"
if not INSTALLED:
    sys.path.insert(0, PYDIR)

import whitted  # noqa: E402

if INSTALLED:
    # The point of this mode: the package is not python/whitted and its
    # library is the copy installed inside it, not a build tree's.
    _pkg = os.path.dirname(os.path.abspath(whitted.__file__))
    assert not _pkg.startswith(PYDIR + os.sep), "WHITTED_TEST_INSTALLED=1 but whitted is " + _pkg
    assert os.path.dirname(os.path.abspath(whitted.library_path)) == _pkg, whitted.library_path


def build_dir():
    """The directory with the CLI and the linkable libraries."""
    return os.environ.get("WHITTED_TEST_BUILD") or \
        os.path.dirname(os.path.abspath(whitted.library_path))


def scenes_dir():
    for d in (os.environ.get("WHITTED_SCENES"), os.path.join(REPO, "scenes")):
        if d and os.path.isdir(os.path.join(d, "spd", "sizes")):
            return os.path.abspath(d)
    pytest.fail("SPD scenes not found: set WHITTED_SCENES to a folder holding spd/sizes/")


def read_pfm(path):
    """An independent PFM reader: (H, W, 3) float32, row 0 at the top
    (PFM stores rows bottom to top; a negative scale means little-endian)."""
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    assert parts[0] == b"PF"
    w, h = map(int, parts[1].split())
    scale = float(parts[2])
    a = np.frombuffer(parts[3], dtype="<f4" if scale < 0 else ">f4", count=w * h * 3)
    return a.reshape(h, w, 3)[::-1].astype(np.float32)


def read_png_rgb8(path):
    """An independent PNG decoder for 8-bit RGB non-interlaced files (what
    wt_image_write makes): zlib plus the five PNG row filters."""
    import zlib
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, ctype, interlace) == (8, 2, 0)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * 3
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b = prev[i]
            c = prev[i - 3] if i >= 3 else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return np.frombuffer(bytes(out), np.uint8).reshape(h, w, 3)


def cc_build(tmp_path, name, source, shared=False, link_whitted=True):
    """Compiles a small C file against include/ (and the build's libraries)."""
    src = tmp_path / (name + ".c")
    src.write_text(source)
    out = tmp_path / (name + (".so" if shared else ""))
    cmd = [os.environ.get("CC", "cc"), "-std=c99", "-Wall", "-Werror",
           "-I" + os.path.join(REPO, "include"), "-I" + os.path.join(REPO, "tools"),
           str(src), "-o", str(out)]
    if shared:
        cmd[1:1] = ["-shared", "-fPIC", "-Wl,-soname,libwhitted.so.0"]
    if link_whitted:
        cmd += ["-L" + build_dir(), "-lwhitted_tools", "-lwhitted", "-lm",
                "-Wl,-rpath," + build_dir()]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return str(out)


def run_python(code, env_extra=None):
    """Runs code in a fresh interpreter that imports this source tree."""
    env = dict(os.environ)
    if not INSTALLED:
        env["PYTHONPATH"] = PYDIR + os.pathsep + env.get("PYTHONPATH", "")
    env.update(env_extra or {})
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)


@pytest.fixture
def cli():
    p = os.path.join(build_dir(), "whitted")
    assert os.path.exists(p), "the CLI is built with the library: %s" % p
    return p
