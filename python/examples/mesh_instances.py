"""docs/images/mesh_instances.png: one 200k-face mesh (a bumpy torus from
numpy, smooth normals) placed five times by instances -- rotated, scaled
unevenly, mirrored, one in glass -- on a mirror-tinted floor.  The mesh is
stored once; each instance costs a few hundred bytes of the block.

    WHITTED_LIB=build/libwhitted.so python3 python/examples/mesh_instances.py [out.png]
"""
import sys

import numpy as np

import whitted


def torus(n=224, r=0.35):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 2 * n, endpoint=False),
                       np.linspace(0, 2 * np.pi, n, endpoint=False))
    rr = r * (1 + 0.12 * np.sin(7 * u) * np.sin(5 * v))
    verts = np.stack([(1 + rr * np.cos(v)) * np.cos(u), rr * np.sin(v),
                      (1 + rr * np.cos(v)) * np.sin(u)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(2 * n), np.arange(n))
    a, b = j * 2 * n + i, j * 2 * n + (i + 1) % (2 * n)
    c, d = ((j + 1) % n) * 2 * n + i, ((j + 1) % n) * 2 * n + (i + 1) % (2 * n)
    faces = np.concatenate([np.stack([a, c, d], -1).reshape(-1, 3), np.stack([a, d, b], -1).reshape(-1, 3)])
    # vertex normals: the sum of the faces' (area-weighted) normals
    fn = np.cross(verts[faces[:, 1]] - verts[faces[:, 0]], verts[faces[:, 2]] - verts[faces[:, 0]])
    normals = np.zeros_like(verts)
    for k in range(3):
        np.add.at(normals, faces[:, k], fn)
    return verts, faces, normals


def rot(axis, angle):
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                     [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                     [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]])


def place(m, t):
    return np.hstack([m, np.reshape(t, (3, 1))])


out = sys.argv[1] if len(sys.argv) > 1 else "docs/images/mesh_instances.png"
v, f, n = torus()
scene = whitted.Scene.for_meshes((v, f, n), instances=5)
red = scene.add_material((0.75, 0.18, 0.12), specular=0.5, shininess=60)
gold = scene.add_material((0.8, 0.6, 0.2), specular=0.6, shininess=80, reflective=0.2)
blue = scene.add_material((0.15, 0.3, 0.7), specular=0.4, shininess=40)
glass = scene.add_material(0.02, transmissive=0.9, ior=1.45, fresnel=True, specular=0.8, shininess=120)
floor = scene.add_material((0.5, 0.5, 0.48), reflective=0.3)
scene.add_plane((0, -0.6, 0), (0, 1, 0), floor)
mesh = scene.add_mesh(v, f, normals=n, material=red)
scene.set_mesh_visible(mesh, False)
scene.add_instance(mesh, place(rot((1, 0, 0), 0.3), (-2.6, 0.2, -0.5)), red)
scene.add_instance(mesh, place(rot((0, 0, 1), 1.2) @ np.diag([0.6, 1.4, 0.6]), (0, 0.9, -1.8)), gold)
scene.add_instance(mesh, place(np.diag([-1.0, 0.5, 1.0]) @ rot((0, 1, 0), 0.5), (2.5, -0.35, -0.4)), blue)
scene.add_instance(mesh, place(rot((1, 0, 0), 1.4) * 0.7, (0.1, 0.15, 1.2)), glass)
scene.add_instance(mesh, place(np.diag([1.6, 0.25, 1.6]), (0, -0.5, -4.0)), gold)
scene.add_point_light((-5, 7, 6), 0.9)
scene.add_point_light((6, 4, 3), (0.5, 0.45, 0.4))
scene.set_background((0.55, 0.68, 0.85))
img = scene.render(640, 360, camera=whitted.Camera(eye=(0, 2.4, 6.5), at=(0, 0.2, -0.8), fov=40), spp=2)
img.save(out)
print("%d faces stored once, %d instances, block %.1f MB -> %s"
      % (len(f), 5, scene.block_bytes / 1e6, out))
