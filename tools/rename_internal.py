#!/usr/bin/env python3
"""rename_internal.py -- gives every global symbol the core defines that is
not public (rt_*) the reserved prefix rti_ ("rt internal"), the way Lua
has luaH_/luaK_: in src/, tests/, tools/ and docs/, file names such as
bvh_build.c left alone.  Idempotent.  Run from the top of the tree after
`make` (it reads the names from build/core/*.o); a branch that conflicts
with the rename commit: take your side, `make`, run this, commit.
(libwhitted.a and libwhitted.so export only rt_* anyway; the prefix is
for builds that compile src/*.c into a larger program.)"""
import re, subprocess, sys, glob
PREFIX = "rti_"
names = set()
for line in subprocess.run("nm -g --defined-only build/core/*.o", shell=True, capture_output=True,
                           text=True, check=True).stdout.splitlines():
    f = line.split()
    if len(f) == 3 and not f[2].startswith("rt_") and not f[2].startswith(PREFIX):
        names.add(f[2])
# _base / _avx2 variants come from one name pasted with BVH_SUFFIX: rename the stem too.
stems = set()
for n in names:
    for suf in ("_base", "_avx2"):
        if n.endswith(suf):
            stems.add(n[: -len(suf)])
names |= stems
files = subprocess.run(["git", "ls-files", "src", "tests", "tools", "docs"], capture_output=True, text=True,
                       check=True).stdout.split()
skip = {"tools/check_layers.sh", "tools/rename_internal.py", "docs/benchmarks.md"}
pat = re.compile(r"(?<![A-Za-z0-9_])(%s)(?![A-Za-z0-9_])(?!\.(?:c|h|o)\b)" %
                 "|".join(sorted(map(re.escape, names), key=len, reverse=True)))
changed = 0
for p in files:
    if p in skip or not re.search(r"\.(c|h|md|py|sh)$", p):
        continue
    s = open(p, encoding="utf-8").read()
    t = pat.sub(lambda m: PREFIX + m.group(1), s)
    if t != s:
        open(p, "w", encoding="utf-8").write(t)
        changed += 1
print("renamed %d names in %d files" % (len(names), changed))
