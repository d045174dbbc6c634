#!/usr/bin/env python3
"""Writes the model behind docs/images/model.png: a (2, 3) torus knot in
red plastic with smooth normals, a glass ball (MTL illum 7), a chrome ball
(illum 3) and a checkered floor (two illum 2 materials), as one OBJ with
its MTL.  Made here, so it is ours to ship; `make model-image` renders it
with no camera and no lights in the file (the framing camera and the
default rig, docs/formats.md).

usage: showcase.py OUT.obj   (writes OUT.obj and OUT.mtl beside it)
"""
import math
import os
import sys


def knot_point(t, p=2, q=3, scale=1.0):
    r = 2 + math.cos(q * t)
    return (scale * r * math.cos(p * t), scale * -math.sin(q * t), scale * r * math.sin(p * t))


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return (a[0] / n, a[1] / n, a[2] / n)


class Obj:
    def __init__(self):
        self.v, self.vn, self.groups = [], [], []

    def vertex(self, p, n=None):
        self.v.append(p)
        if n is not None:
            self.vn.append(n)
        return len(self.v)

    def group(self, material, faces, smooth):
        self.groups.append((material, faces, smooth))


def tube(obj, centre_fn, n_along, n_around, radius, offset):
    """A closed tube round a closed curve: smooth normals from the ring's
    centre (the parallel-transport-free Frenet frame is fine for a knot)."""
    base = len(obj.v) + 1
    for i in range(n_along):
        t = 2 * math.pi * i / n_along
        c = centre_fn(t)
        d = unit(sub(centre_fn(t + 1e-4), centre_fn(t - 1e-4)))
        a = unit(cross(d, (0.0, 1.0, 0.0)) if abs(d[1]) < 0.9 else cross(d, (1.0, 0.0, 0.0)))
        b = cross(d, a)
        for j in range(n_around):
            s = 2 * math.pi * j / n_around
            nrm = tuple(math.cos(s) * a[k] + math.sin(s) * b[k] for k in range(3))
            p = tuple(c[k] + radius * nrm[k] + offset[k] for k in range(3))
            obj.vertex(p, nrm)
    faces = []
    for i in range(n_along):
        for j in range(n_around):
            a0 = base + i * n_around + j
            a1 = base + i * n_around + (j + 1) % n_around
            b0 = base + ((i + 1) % n_along) * n_around + j
            b1 = base + ((i + 1) % n_along) * n_around + (j + 1) % n_around
            faces += [(a0, b0, b1), (a0, b1, a1)]
    return faces


def sphere(obj, centre, radius, n_lat=32, n_lon=64):
    base = len(obj.v) + 1
    for i in range(n_lat + 1):
        th = math.pi * i / n_lat
        for j in range(n_lon):
            ph = 2 * math.pi * j / n_lon
            n = (math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph))
            obj.vertex(tuple(centre[k] + radius * n[k] for k in range(3)), n)
    faces = []
    for i in range(n_lat):
        for j in range(n_lon):
            a0 = base + i * n_lon + j
            a1 = base + i * n_lon + (j + 1) % n_lon
            b0 = a0 + n_lon
            b1 = a1 + n_lon
            if i > 0:
                faces.append((a0, a1, b1))
            if i < n_lat - 1:
                faces.append((a0, b1, b0))
    return faces


def floor(obj, half, tiles, y):
    light, dark = [], []
    step = 2 * half / tiles
    for i in range(tiles):
        for j in range(tiles):
            x0, z0 = -half + i * step, -half + j * step
            a = obj.vertex((x0, y, z0), (0.0, 1.0, 0.0))
            b = obj.vertex((x0, y, z0 + step), (0.0, 1.0, 0.0))
            c = obj.vertex((x0 + step, y, z0 + step), (0.0, 1.0, 0.0))
            d = obj.vertex((x0 + step, y, z0), (0.0, 1.0, 0.0))
            (light if (i + j) % 2 == 0 else dark).extend([(a, b, c), (a, c, d)])
    return light, dark


def main(out):
    obj = Obj()
    knot = tube(obj, lambda t: knot_point(t, scale=0.5), 480, 28, 0.28, (0.0, 1.9, -0.3))
    glass = sphere(obj, (1.7, 0.7, 1.5), 0.7)
    chrome = sphere(obj, (-1.8, 0.8, 1.1), 0.8)
    light, dark = floor(obj, 3.0, 8, 0.0)
    for name, faces in (("plastic", knot), ("glass", glass), ("chrome", chrome), ("tile_light", light),
                        ("tile_dark", dark)):
        obj.group(name, faces, True)
    mtl = os.path.splitext(out)[0] + ".mtl"
    with open(mtl, "w") as f:
        f.write("# showcase materials (tools/models/showcase.py); mapping in docs/formats.md\n"
                "newmtl plastic\nKd 0.7 0.08 0.06\nKs 0.6 0.6 0.6\nNs 80\nillum 2\n\n"
                "newmtl glass\nKd 0 0 0\nKs 0.5 0.5 0.5\nNs 300\nTf 0.92 0.97 1\nNi 1.5\nillum 7\n\n"
                "newmtl chrome\nKd 0.05 0.05 0.05\nKs 0.85 0.85 0.9\nNs 400\nillum 3\n\n"
                "newmtl tile_light\nKd 0.85 0.82 0.75\nKs 0.1 0.1 0.1\nNs 20\nillum 2\n\n"
                "newmtl tile_dark\nKd 0.15 0.2 0.3\nKs 0.1 0.1 0.1\nNs 20\nillum 2\n")
    with open(out, "w") as f:
        f.write("# showcase scene (tools/models/showcase.py): torus knot, glass and chrome balls, floor\n")
        f.write("mtllib %s\n" % os.path.basename(mtl))
        for p in obj.v:
            f.write("v %.6f %.6f %.6f\n" % p)
        for n in obj.vn:
            f.write("vn %.6f %.6f %.6f\n" % n)
        for name, faces, _ in obj.groups:
            f.write("usemtl %s\n" % name)
            for a, b, c in faces:
                f.write("f %d//%d %d//%d %d//%d\n" % (a, a, b, b, c, c))
    print("wrote %s (%d vertices, %d triangles)" % (out, len(obj.v), sum(len(g[1]) for g in obj.groups)))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "showcase.obj")
