"""Checks built wheels against their manylinux tags (make wheel).

For each wheel: every shared library inside it may import glibc symbols
(GLIBC_x.y, objdump -T) no newer than its tag allows (manylinux2014 =
glibc 2.17, manylinux_2_34 = 2.34), and may need, from outside the wheel,
only the libraries every manylinux system has.  An independent check of
what `auditwheel repair` decided; prints one line per wheel.

    python wheel_check.py dist/whitted-*.whl
"""
import os
import re
import subprocess
import sys
import tempfile
import zipfile

# The manylinux policy's system libraries (PEP 599 / 600).
SYSTEM = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1",
          "libgcc_s.so.1", "libstdc++.so.6", "libz.so.1", "ld-linux-x86-64.so.2",
          "ld-linux-aarch64.so.1", "libutil.so.1", "libnsl.so.1", "libcrypt.so.1"}


def glibc_of_tag(name):
    if "manylinux2014" in name:
        return (2, 17)
    m = re.search(r"manylinux_(\d+)_(\d+)_", name)
    if not m:
        raise SystemExit("%s: not a manylinux wheel" % name)
    return int(m.group(1)), int(m.group(2))


def version_key(v):
    return tuple(int(x) for x in v.split("."))


def check(path):
    name = os.path.basename(path)
    limit = glibc_of_tag(name)
    with tempfile.TemporaryDirectory() as d:
        zipfile.ZipFile(path).extractall(d)
        libs = [os.path.join(r, f) for r, _, fs in os.walk(d) for f in fs if ".so" in f]
        inside = {os.path.basename(x) for x in libs}
        newest, needs, bad = (0, 0), set(), []
        for lib in libs:
            syms = subprocess.run(["objdump", "-T", lib], capture_output=True, text=True,
                                  check=True).stdout
            for v in set(re.findall(r"\bGLIBC_([0-9.]+)\b", syms)):
                k = version_key(v)
                newest = max(newest, k)
                if k > limit:
                    bad.append("%s imports GLIBC_%s" % (os.path.basename(lib), v))
            dyn = subprocess.run(["readelf", "-d", lib], capture_output=True, text=True,
                                 check=True).stdout
            for n in re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", dyn):
                if n not in inside:
                    needs.add(n)
                    if n not in SYSTEM:
                        bad.append("%s needs %s, which is not in the wheel" % (
                            os.path.basename(lib), n))
    if not libs:
        bad.append("no shared library inside")
    print("%s: %d libraries, newest glibc symbol %s (tag allows %s), from the system: %s" % (
        name, len(libs), ".".join(map(str, newest)), ".".join(map(str, limit)),
        " ".join(sorted(needs))))
    return bad


def main(paths):
    bad = []
    for p in paths:
        bad += ["%s: %s" % (os.path.basename(p), b) for b in check(p)]
    for b in bad:
        print("wheel_check: " + b, file=sys.stderr)
    return 1 if bad or not paths else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
