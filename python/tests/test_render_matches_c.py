"""The same scene rendered from C and from Python gives identical pixels:
the CLI (which writes linear float PFM) for NFF files and built-ins, and a
tiny C program for a scene built call by call through the API."""
import os
import subprocess
import threading

import numpy as np

import whitted
from conftest import cc_build, read_pfm, scenes_dir


def cli_render(cli, tmp_path, args):
    out = str(tmp_path / "c.pfm")
    subprocess.run([cli, "render"] + args + ["-q", "-o", out], check=True)
    return read_pfm(out)


def test_nff_file_matches_cli(cli, tmp_path):
    path = os.path.join(scenes_dir(), "spd", "sizes", "balls1.nff")
    ref = cli_render(cli, tmp_path, [path, "-W", "96", "-H", "72", "--threads", "2"])
    img = whitted.Scene.from_nff(path).render(96, 72, threads=2)
    assert img.shape == (72, 96, 3) and img.dtype == np.float32
    assert np.array_equal(img, ref)
    assert img.pixels.max() > 0.1  # not trivially black


def test_nff_default_size_and_spd_procedure_match_cli(cli, tmp_path):
    # No size given: both take SPD's 512 x 512 (the file says 512 too); tetra
    # is four triangles, so this stays quick.
    path = os.path.join(scenes_dir(), "spd", "sizes", "tetra1.nff")
    ref = cli_render(cli, tmp_path, [path, "--spd", "--threads", "2"])
    img = whitted.Scene.from_nff(path, spd=True).render(threads=2)
    assert img.shape == ref.shape == (512, 512, 3)
    assert np.array_equal(img, ref)


def test_builtin_with_settings_matches_cli(cli, tmp_path):
    ref = cli_render(cli, tmp_path, ["--scene", "lights", "-W", "64", "-H", "48", "--spp", "2",
                                     "--depth", "3", "--light-samples", "3", "--sampling",
                                     "jitter", "--fresnel", "exact", "--threads", "1"])
    img = whitted.Scene.builtin("lights").render(64, 48, spp=2, depth=3, light_samples=3,
                                                 light_sampling="jitter", fresnel="exact",
                                                 threads=1)
    assert np.array_equal(img, ref)


def test_debug_mode_matches_cli(cli, tmp_path):
    ref = cli_render(cli, tmp_path, ["--scene", "default", "-W", "40", "-H", "30",
                                     "--debug", "normal"])
    img = whitted.Scene.builtin().render(40, 30, debug="normal")
    assert np.array_equal(img, ref)


API_C = r"""
#include <stdio.h>
#include <string.h>
#include "whitted_tools.h"
static rt_vec3 V(float x, float y, float z) { rt_vec3 v; v.x = x; v.y = y; v.z = z; return v; }
int main(int argc, char **argv)
{
    static unsigned char block[1 << 20];
    rt_capacity cap = {8, 8, 2, 8, 4, 2, 16, 2, 4};
    rt_scene *s;
    rt_material m;
    rt_camera cam;
    rt_settings st;
    rt_image img;
    static float px[80 * 60 * 3];
    int32_t red, glass, mirror, floor;
    rt_vec3 tri[3], nrm[3], poly[5];
    char err[256];
    (void)argc;
    if (rt_scene_bytes(&cap) > sizeof block) return 3;
    if (rt_scene_init(block, sizeof block, &cap, &s)) return 4;
    rt_scene_set_background(s, V(0.25f, 0.5f, 0.75f));
    rt_scene_set_ambient(s, V(0.125f, 0.125f, 0.125f));
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.75f, 0.25f, 0.125f);
    m.specular = V(0.5f, 0.5f, 0.5f); m.shininess = 32;
    red = rt_scene_add_material(s, &m);
    rt_material_default(&m);
    m.diffuse = m.ambient = V(0.0625f, 0.0625f, 0.0625f);
    m.transmissive = V(0.875f, 0.875f, 0.875f); m.ior = 1.5f; m.flags = RT_MAT_FRESNEL;
    m.absorption = V(0.25f, 0.0f, 0.0f);
    glass = rt_scene_add_material(s, &m);
    rt_material_default(&m);
    m.reflective = V(0.75f, 0.75f, 0.75f);
    mirror = rt_scene_add_material(s, &m);
    rt_material_default(&m);
    floor = rt_scene_add_material(s, &m);
    rt_scene_add_sphere(s, V(-1.0f, 1.0f, 0.0f), 1.0f, red, 0);
    rt_scene_add_sphere(s, V(1.25f, 0.75f, 0.5f), 0.75f, glass, 0);
    rt_scene_add_plane(s, V(0, 0, 0), V(0, 1, 0), floor);
    tri[0] = V(-3, 0, -2); tri[1] = V(-1, 0, -2); tri[2] = V(-2, 2.5f, -2);
    nrm[0] = V(-0.5f, 0, 1); nrm[1] = V(0.5f, 0, 1); nrm[2] = V(0, 0.5f, 1);
    rt_scene_add_triangle(s, tri, nrm, mirror);
    tri[0] = V(1, 0, -2.5f); tri[1] = V(3, 0, -2.5f); tri[2] = V(2, 2, -2.5f);
    rt_scene_add_triangle(s, tri, NULL, red);
    poly[0] = V(-0.5f, 0.01f, 1.5f); poly[1] = V(0.5f, 0.01f, 1.5f); poly[2] = V(0, 0.01f, 2);
    poly[3] = V(0.5f, 0.01f, 2.5f); poly[4] = V(-0.5f, 0.01f, 2.5f);
    rt_scene_add_polygon(s, poly, 5, mirror);
    rt_scene_add_cone(s, V(0, 0, -1), 0.5f, V(0, 1.5f, -1), 0.25f, glass, 0);
    rt_scene_add_point_light(s, V(-3, 5, 4), V(0.75f, 0.75f, 0.75f), RT_FALLOFF_NONE);
    rt_scene_add_point_light(s, V(3, 4, 2), V(8, 6, 4), RT_FALLOFF_QUADRATIC);
    rt_scene_add_directional_light(s, V(-1, -2, -0.5f), V(0.25f, 0.25f, 0.5f));
    if (rt_scene_commit(s)) return 5;
    memset(&cam, 0, sizeof cam);   /* a pinhole without a lens: the fields not set below */
    cam.from = V(0, 2, 6); cam.at = V(0, 0.75f, 0); cam.up = V(0, 1, 0);
    cam.fov = 40; cam.hither = 0;
    rt_settings_default(&st);
    st.max_depth = 6;
    img.width = 80; img.height = 60; img.pixels = px;
    if (rt_render(s, &cam, &st, &img, NULL)) return 6;
    if (wt_image_write(&img, argv[1], err, sizeof err)) { fprintf(stderr, "%s\n", err); return 7; }
    return 0;
}
"""


def api_scene():
    s = whitted.Scene(materials=8, spheres=8, planes=2, triangles=8, normals=4, polygons=2,
                      polygon_vertices=16, cones=2, lights=4)
    s.set_background((0.25, 0.5, 0.75))
    s.set_ambient(0.125)
    red = s.add_material((0.75, 0.25, 0.125), specular=0.5, shininess=32)
    glass = s.add_material(0.0625, transmissive=0.875, ior=1.5, fresnel=True,
                           absorption=(0.25, 0, 0))
    mirror = s.add_material(reflective=0.75)
    floor = s.add_material()
    s.add_sphere((-1, 1, 0), 1, red)
    s.add_sphere((1.25, 0.75, 0.5), 0.75, glass)
    s.add_plane((0, 0, 0), (0, 1, 0), floor)
    s.add_triangle((-3, 0, -2), (-1, 0, -2), (-2, 2.5, -2), mirror,
                   normals=[(-0.5, 0, 1), (0.5, 0, 1), (0, 0.5, 1)])
    s.add_triangle((1, 0, -2.5), (3, 0, -2.5), (2, 2, -2.5), red)
    s.add_polygon([(-0.5, 0.01, 1.5), (0.5, 0.01, 1.5), (0, 0.01, 2), (0.5, 0.01, 2.5),
                   (-0.5, 0.01, 2.5)], mirror)
    s.add_cone((0, 0, -1), 0.5, (0, 1.5, -1), 0.25, glass)
    s.add_point_light((-3, 5, 4), 0.75)
    s.add_point_light((3, 4, 2), (8, 6, 4), falloff="quadratic")
    s.add_directional_light((-1, -2, -0.5), (0.25, 0.25, 0.5))
    cam = whitted.Camera(eye=(0, 2, 6), at=(0, 0.75, 0), up=(0, 1, 0), fov=40)
    return s, cam


def test_api_built_scene_matches_c_program(tmp_path):
    exe = cc_build(tmp_path, "api_scene", API_C)
    out = str(tmp_path / "api.pfm")
    subprocess.run([exe, out], check=True)
    ref = read_pfm(out)
    s, cam = api_scene()
    c = s.counts()
    # The concave pentagon is ear-clipped into 3 triangles.
    assert (c["spheres"], c["planes"], c["triangles"], c["polygons"], c["cones"], c["lights"]) == (2, 1, 5, 0, 1, 3)
    img = s.render(80, 60, camera=cam, depth=6, threads=2)
    assert np.array_equal(img, ref)
    # Every kind of primitive shows up in the picture's eye-ray tests.
    assert all(img.stats.tests[k] > 0 for k in ("sphere", "plane", "triangle", "cone"))


def test_stats_are_exact_ray_counts():
    s, cam = api_scene()
    img = s.render(80, 60, camera=cam, threads=1)
    st = img.stats
    assert (st.width, st.height, st.threads) == (80, 60, 1)
    assert st.eye_rays == 80 * 60            # one ray per pixel centre
    assert 0 < st.eye_hits <= st.eye_rays
    assert st.shadow_rays > 0 and st.reflection_rays > 0 and st.refraction_rays > 0
    assert st.total_rays == st.eye_rays + st.reflection_rays + st.refraction_rays + st.shadow_rays
    # spp 3 -> 9 eye rays a pixel.
    assert s.render(20, 10, camera=cam, spp=3).stats.eye_rays == 20 * 10 * 9


def test_threads_do_not_change_the_image():
    s = whitted.Scene.builtin("default")
    one = s.render(64, 48, threads=1)
    two = s.render(64, 48, threads=2)
    assert np.array_equal(one, two)
    assert one.stats.eye_rays == two.stats.eye_rays
    assert one.stats.shadow_rays == two.stats.shadow_rays


def test_python_threads_render_one_scene_at_once():
    # The GIL is released in C, and a committed scene is read-only there.
    s = whitted.Scene.builtin("mirrors")
    ref = s.render(48, 32, threads=1)
    out = [None] * 3

    def work(i):
        out[i] = s.render(48, 32, threads=1)
    ts = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(np.array_equal(o, ref) for o in out)
