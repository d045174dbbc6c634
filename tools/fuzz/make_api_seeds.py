#!/usr/bin/env python3
"""Writes hand-made programs for fuzz_api into corpus/api/ (the encoding
is fuzz_api.c's: an opcode byte, then its arguments).  Run from anywhere."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "api")


def f(v):
    """A grid float: marker byte 100, then 16 * v + 128 (v in -8..8)."""
    return bytes([100, max(0, min(255, int(round(v * 16)) + 128))])


def vec(x, y, z):
    return f(x) + f(y) + f(z)


def mid(i):
    return bytes([i + 2])  # small_id: byte % 10 - 2


CAP = bytes([7, 7, 3, 15, 7, 3, 31, 7, 5, 3, 0])
MAT = bytes([0, 0])                                  # default material
SPHERE = lambda x, y, z, r, m=0: bytes([1]) + vec(x, y, z) + f(r) + mid(m) + b"\0"
PLANE = bytes([2]) + vec(0, -1, 0) + vec(0, 1, 0) + mid(0)
TRI = bytes([3, 0]) + vec(-1, 0, 0) + vec(1, 0, 0) + vec(0, 1, 0) + mid(0)
TRI_N = bytes([3, 1]) + vec(-1, 0, 1) + vec(1, 0, 1) + vec(0, 1, 1) + vec(0, 0, 1) * 3 + mid(0)
QUAD = bytes([4, 4]) + vec(0, 0, 0) + vec(1, 0, 0) + vec(1, 1, 0) + vec(0, 1, 0) + mid(0)
CONCAVE = bytes([4, 5]) + vec(0, 0, 0) + vec(2, 0, 0) + vec(2, 2, 0) + vec(1, 0.5, 0) + vec(0, 2, 0) + mid(0)
CONE = bytes([5]) + vec(0, 0, 0) + f(1) + vec(0, 2, 0) + f(0.5) + mid(0) + b"\0"
LIGHT = bytes([6]) + vec(2, 5, 5) + vec(1, 1, 1) + bytes([1])
DIRL = bytes([7]) + vec(0, -1, -1) + vec(0.5, 0.5, 0.5)
RECT = bytes([8, 3]) + vec(1, 1, 1) + vec(-1, 4, -1) + vec(0, 0, 0) + vec(2, 0, 0) + vec(0, 0, 2) + f(0) + bytes([1, 2])
DISK = bytes([8, 4]) + vec(1, 1, 1) + vec(0, 4, 0) + vec(0, 0, 0) + vec(0, -1, 0) + vec(0, 0, 0) + f(1) + bytes([1, 0])
GLASS = bytes([0, 1]) + vec(0, 0, 0) + vec(0.1, 0.1, 0.1) + vec(0.5, 0.5, 0.5) + f(8) + vec(0.2, 0.2, 0.2) + \
    vec(0.8, 0.8, 0.8) + f(1.5) + vec(0, 0, 0) + bytes([1])
COMMIT = bytes([11])
SETTINGS = bytes([0, 3, 1, 0, 0, 1, 2, 1, 0, 1, 0]) + b"\1\2\3\4"
RENDER = bytes([12, 7, 7, 0]) + SETTINGS
TILE = bytes([12, 7, 7, 2]) + SETTINGS + bytes([3, 3, 8, 7])
SPD_RENDER = bytes([12, 5, 5, 0, 2, 3, 1, 0, 0, 1, 2, 1, 0, 1, 0]) + b"\0\0\0\0"
QUERY = bytes([14]) + vec(0, 0.5, 5) + vec(0, 0, -1) + b"\0\0"
MANY = bytes([15, 3]) + (vec(0, 0.5, 5) + vec(0, 0, -1)) * 4
PICK = bytes([16, 8, 8, 5, 5])
BIG = bytes([18]) + (65537).to_bytes(4, "little") + (2).to_bytes(4, "little")
OVER = bytes([18]) + (46341).to_bytes(4, "little", signed=True) + (46341).to_bytes(4, "little")
BUILTIN = bytes([19, 1])
# Meshes, a group of two and instances (mesh capacity derives from CAP's cones and lights,
# instances from its spheres, groups from its planes and polygons, members from its normals).
TET_POS = [(-0.5, 0, 0), (0.5, 0, 0), (0, 1, 0), (0, 0.25, 0.75)]
TET = bytes([20, 4, 4, 0]) + b"".join(vec(*p) for p in TET_POS) + bytes([0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0]) + \
    bytes([2, 2, 2, 2]) + mid(0)
XF = lambda m: b"".join(f(v) for v in m)
GROUP2 = bytes([22, 2, 1, 2, 0, 0, 0])              # objects 0 and 1 (byte % (objects + 3) - 1)
INST_GROUP = bytes([21, 3, 0, 1]) + XF([1, 0, 0, 2, 0, 1, 0, 0, 0, 0, 1, 0])
INST_MIRROR = bytes([21, 3, 0, 1]) + XF([-1, 0, 0, -2, 0, 0.5, 0, 0, 0, 0, 1, 0])
INST_MESH = bytes([21, 1, 0, 0])                     # object 0, identity

programs = {
    "spheres": CAP + MAT + SPHERE(0, 0, 0, 1) + SPHERE(2, 0, 0, -1) + LIGHT + COMMIT + RENDER + QUERY,
    "everything": CAP + MAT + GLASS + PLANE + SPHERE(0, 1, 0, 1, 1) + TRI + TRI_N + QUAD + CONCAVE + CONE +
                  LIGHT + DIRL + RECT + DISK + COMMIT + RENDER + TILE + QUERY + MANY + PICK,
    "spd": CAP + MAT + SPHERE(0, 0, 0, 1) + PLANE + LIGHT + COMMIT + SPD_RENDER,
    "full": bytes([1, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0]) + MAT + MAT + SPHERE(0, 0, 0, 1) + SPHERE(1, 0, 0, 1) + LIGHT + LIGHT,
    "after_commit": CAP + MAT + SPHERE(0, 0, 0, 1) + COMMIT + SPHERE(1, 0, 0, 1) + MAT + LIGHT + COMMIT + QUERY,
    "limits": CAP + MAT + SPHERE(0, 0, 0, 1) + COMMIT + BIG + OVER + PICK,
    "builtin": bytes([4, 3, 1, 0, 0, 0, 0, 0, 3, 5, 0]) + BUILTIN + RENDER,
    "builtin_small": bytes([1, 1, 1, 0, 0, 0, 0, 0, 1, 5, 0]) + BUILTIN,
    "before_commit": CAP + MAT + SPHERE(0, 0, 0, 1) + QUERY + RENDER + PICK,
    "groups": CAP + MAT + TET + TET + GROUP2 + INST_GROUP + INST_MIRROR + INST_MESH + LIGHT + COMMIT + RENDER +
              QUERY + MANY + PICK,
}

os.makedirs(OUT, exist_ok=True)
for name, data in programs.items():
    with open(os.path.join(OUT, name + ".bin"), "wb") as fh:
        fh.write(data)
print("wrote", len(programs), "programs to", OUT)
