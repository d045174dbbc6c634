#!/usr/bin/env python3
"""Writes the small model files tests/check_model.c reads: one box of 12
triangles in two materials, in every format the model readers take, plus
broken copies for the error cases.  Run from anywhere; writes next to
itself.  The files are committed; this script is how they were made.

Coordinates are multiples of 1/8 so that every reader's decimal parser
(Assimp's fast_atof is not correctly rounded for every decimal) gives
exactly the floats tests/check_model.c adds by hand.  Triangles are
written as triangles (no quads) and grouped by material, in the order the
test adds them.
"""
import base64, json, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))
LO, HI = (-0.75, -0.5, -1.25), (1.25, 1.0, 0.75)
CORNERS = [(HI[0] if i & 4 else LO[0], HI[1] if i & 2 else LO[1], HI[2] if i & 1 else LO[2]) for i in range(8)]
# Quads counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
TRIS = [t for a, b, c, d in QUADS for t in ((a, b, c), (a, c, d))]
# Material of each triangle: the +-x faces (triangles 0-3) are "mirror",
# the rest "red"; written red first.
RED = [t for i, t in enumerate(TRIS) if i >= 4]
MIRROR = [t for i, t in enumerate(TRIS) if i < 4]
ORDERED = RED + MIRROR


def path(name):
    return os.path.join(HERE, name)


def fmt(x):
    return repr(float(x))


def write_obj():
    with open(path("cube.obj"), "w") as f:
        f.write("# box of 12 triangles, two materials (tests/models/make_models.py)\nmtllib cube.mtl\no box\n")
        for c in CORNERS:
            f.write("v %s %s %s\n" % tuple(fmt(x) for x in c))
        for name, tris in (("red", RED), ("mirror", MIRROR)):
            f.write("usemtl %s\n" % name)
            for t in tris:
                f.write("f %d %d %d\n" % tuple(i + 1 for i in t))
    with open(path("cube.mtl"), "w") as f:
        f.write("newmtl red\nKa 0 0 0\nKd 0.75 0.125 0.125\nKs 0.5 0.5 0.5\nNs 32\nd 1\nillum 2\n\n"
                "newmtl mirror\nKd 0.125 0.125 0.125\nKs 0.75 0.75 0.75\nNs 200\nillum 3\n")
    # Error cases: a missing material library, a face past the last vertex.
    text = open(path("cube.obj")).read()
    with open(path("missing_mtl.obj"), "w") as f:
        f.write(text.replace("mtllib cube.mtl", "mtllib no_such_file.mtl"))
    with open(path("bad_index.obj"), "w") as f:
        f.write(text + "f 1 2 9\n")
    # Two zero-area triangles (a repeated index, three collinear corners
    # along an edge) after the box: skipped and counted, the box unchanged.
    with open(path("degenerate.obj"), "w") as f:
        f.write(text + "v %s %s %s\n" % tuple(fmt(0.5 * (CORNERS[0][k] + CORNERS[1][k])) for k in range(3)) +
                "f 1 1 2\nf 1 9 2\n")
    # Materials for the mapping test, one per illum model.
    with open(path("materials.mtl"), "w") as f:
        f.write("newmtl matte\nKd 0.5 0.25 0.125\nKs 0.5 0.5 0.5\nNs 10\nillum 1\n\n"
                "newmtl plastic\nKd 0.5 0.25 0.125\nKs 0.25 0.25 0.25\nNs 64\nillum 2\n\n"
                "newmtl chrome\nKd 0.0625 0.0625 0.0625\nKs 0.875 0.875 0.875\nNs 500\nillum 3\n\n"
                "newmtl glass\nKd 0.0625 0.0625 0.0625\nKs 0.5 0.5 0.5\nNs 100\nd 0.125\nNi 1.5\nillum 4\n\n"
                "newmtl fresnel_glass\nKd 0 0 0\nKs 1 1 1\nNs 100\nTf 0.75 0.875 1\nNi 1.25\nillum 7\n\n"
                "newmtl faded\nKd 0.5 0.5 0.5\nd 0.25\nillum 2\n")
    with open(path("materials.obj"), "w") as f:
        f.write("mtllib materials.mtl\n")
        names = ["matte", "plastic", "chrome", "glass", "fresnel_glass", "faded"]
        for i, n in enumerate(names):
            x = 2.0 * i
            f.write("v %s 0 0\nv %s 0 0\nv %s 1 0\n" % (fmt(x), fmt(x + 1), fmt(x)))
        for i, n in enumerate(names):
            f.write("usemtl %s\nf %d %d %d\n" % (n, 3 * i + 1, 3 * i + 2, 3 * i + 3))


def write_ply():
    head = ("ply\nformat %s 1.0\ncomment box of 12 triangles\nelement vertex 8\n"
            "property float x\nproperty float y\nproperty float z\nelement face 12\n"
            "property list uchar int vertex_indices\nend_header\n")
    with open(path("cube_ascii.ply"), "w") as f:
        f.write(head % "ascii")
        for c in CORNERS:
            f.write("%s %s %s\n" % tuple(fmt(x) for x in c))
        for t in ORDERED:
            f.write("3 %d %d %d\n" % t)
    # Cut two face lines short (Assimp alone reads it as 12 faces).
    with open(path("truncated_ascii.ply"), "w") as f:
        f.write(open(path("cube_ascii.ply")).read().rsplit("\n", 3)[0] + "\n")
    body = b"".join(struct.pack("<3f", *c) for c in CORNERS) + \
        b"".join(struct.pack("<B3i", 3, *t) for t in ORDERED)
    data = (head % "binary_little_endian").encode() + body
    with open(path("cube_binary.ply"), "wb") as f:
        f.write(data)
    # Truncated in the middle of the face list.
    with open(path("truncated.ply"), "wb") as f:
        f.write(data[:len(data) - 30])


def normal(t):
    a, b, c = (CORNERS[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    ln = sum(x * x for x in n) ** 0.5
    return tuple(x / ln for x in n)


def write_stl():
    with open(path("cube_ascii.stl"), "w") as f:
        f.write("solid box\n")
        for t in ORDERED:
            f.write("  facet normal %s %s %s\n    outer loop\n" % tuple(fmt(x) for x in normal(t)))
            for i in t:
                f.write("      vertex %s %s %s\n" % tuple(fmt(x) for x in CORNERS[i]))
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid box\n")
    # Cut after the ninth facet: no endsolid (Assimp alone reads 9 facets).
    with open(path("truncated_ascii.stl"), "w") as f:
        f.write("".join(open(path("cube_ascii.stl")).readlines()[:1 + 7 * 9]))
    data = b"box of 12 triangles (tests/models/make_models.py)".ljust(80, b" ")
    data += struct.pack("<I", len(ORDERED))
    for t in ORDERED:
        data += struct.pack("<3f", *normal(t))
        for i in t:
            data += struct.pack("<3f", *CORNERS[i])
        data += struct.pack("<H", 0)
    with open(path("cube_binary.stl"), "wb") as f:
        f.write(data)
    # Says 12 facets, holds 10 and a half.
    with open(path("truncated.stl"), "wb") as f:
        f.write(data[:84 + 50 * 10 + 25])


def gltf_doc(uri=None):
    """A glTF document and its binary buffer: one mesh, two primitives
    (red, then mirror), each with its own index accessor."""
    pos = b"".join(struct.pack("<3f", *c) for c in CORNERS)
    red = b"".join(struct.pack("<3I", *t) for t in RED)
    mir = b"".join(struct.pack("<3I", *t) for t in MIRROR)
    buf = pos + red + mir
    doc = {
        "asset": {"version": "2.0", "generator": "tests/models/make_models.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "box"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0},
                                   {"attributes": {"POSITION": 0}, "indices": 2, "material": 1}]}],
        "materials": [
            {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.75, 0.125, 0.125, 1],
                                                    "metallicFactor": 0.0, "roughnessFactor": 0.5}},
            {"name": "mirror", "pbrMetallicRoughness": {"baseColorFactor": [0.875, 0.875, 0.875, 1],
                                                       "metallicFactor": 1.0, "roughnessFactor": 0.0}}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(red), "target": 34963},
                        {"buffer": 0, "byteOffset": len(pos) + len(red), "byteLength": len(mir), "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
             "min": list(LO), "max": list(HI)},
            {"bufferView": 1, "componentType": 5125, "count": 3 * len(RED), "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5125, "count": 3 * len(MIRROR), "type": "SCALAR"}],
    }
    if uri is not None:
        doc["buffers"][0]["uri"] = uri
    return doc, buf


def write_gltf():
    doc, buf = gltf_doc()
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    with open(path("cube.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
    # GLB: the same document with the buffer in the BIN chunk.
    doc, buf = gltf_doc()
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    bin_ = buf + b"\0" * (-len(buf) % 4)
    glb = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(bin_))
    glb += struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(bin_), b"BIN\0") + bin_
    with open(path("cube.glb"), "wb") as f:
        f.write(glb)
    with open(path("truncated.glb"), "wb") as f:
        f.write(glb[:len(glb) - 40])
    with open(path("truncated.gltf"), "w") as f:
        f.write(open(path("cube.gltf")).read()[:300])
    # A node transform that scales unevenly and mirrors (det < 0), under a
    # parent that translates: column-major as glTF stores it.
    doc, buf = gltf_doc()
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    doc["scenes"][0]["nodes"] = [1]
    doc["nodes"][0]["matrix"] = [2, 0, 0, 0,  0, -1, 0, 0,  0, 0, 0.5, 0,  0, 0, 0, 1]
    doc["nodes"].append({"name": "parent", "children": [0], "translation": [1.0, 2.0, -3.0]})
    with open(path("transformed.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
    # A camera and a light: the camera looks down -z from z = 6 (glTF
    # cameras look along their local -z), yfov 0.5 rad; a point light.
    doc, buf = gltf_doc()
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    doc["scenes"][0]["nodes"] = [0, 1, 2]
    doc["nodes"] += [{"name": "eye", "camera": 0, "translation": [0.25, 0.25, 6.0]},
                     {"name": "lamp", "translation": [2.0, 4.0, 3.0],
                      "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 1.5,
                                                              "znear": 0.1, "zfar": 100}}]
    doc["extensionsUsed"] = ["KHR_lights_punctual"]
    doc["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point", "color": [1, 1, 1],
                                                             "intensity": 2.0}]}}
    with open(path("camera_light.gltf"), "w") as f:
        json.dump(doc, f, indent=1)


def write_shared_gltf(n=24):
    """shared.gltf: the box mesh shown by n nodes on a ring (rotated,
    scaled unevenly, every third mirrored), which the reader should place
    as instances; shared_baked.gltf: the same nodes, each with its own
    copy of the mesh (the same accessors), which it bakes as before."""
    import math
    doc, buf = gltf_doc()
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    nodes = []
    for i in range(n):
        a = 2 * math.pi * i / n
        c, s_ = math.cos(a), math.sin(a)
        sx, sy, sz = (-1 if i % 3 == 0 else 1) * (0.6 + 0.25 * math.sin(3 * a)), 0.5 + 0.1 * (i % 4), 0.8
        # column-major: columns are the images of x, y, z, then translation
        m = [c * sx, 0, -s_ * sx, 0,  0.2 * sy, sy, 0, 0,  s_ * sz, 0, c * sz, 0,
             5 * c, 0.3 * math.sin(2 * a), 5 * s_, 1]
        nodes.append({"name": "box%d" % i, "mesh": 0, "matrix": m})
    doc["nodes"] = nodes
    doc["scenes"][0]["nodes"] = list(range(n))
    with open(path("shared.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
    doc["meshes"] = [json.loads(json.dumps(doc["meshes"][0])) for _ in range(n)]
    for i, nd in enumerate(doc["nodes"]):
        nd["mesh"] = i
    with open(path("shared_baked.gltf"), "w") as f:
        json.dump(doc, f, indent=1)


if __name__ == "__main__":
    write_obj()
    write_ply()
    write_stl()
    write_gltf()
    write_shared_gltf()
    with open(path("unknown.xyz"), "w") as f:
        f.write("1 2 3\n")
