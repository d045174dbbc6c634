"""Textures from numpy arrays, glossy and lens keywords through the binding."""
import numpy as np
import pytest

import whitted


def srgb(c):
    c = c / 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def floor_scene(pixels, **kw):
    s = whitted.Scene()
    m = s.add_material(ambient=1, diffuse=0)
    t = s.add_texture(pixels, **kw)
    s.set_material_map(m, "ambient", t)
    s.add_plane((0, 0, 0), (0, 1, 0), m)
    s.set_ambient(1)
    return s


def test_uint8_texture_is_srgb_decoded_float_is_linear():
    cam = whitted.Camera(eye=(0, 3, 0.01), at=(0, 0, 0), up=(0, 0, -1), fov=10)
    img = floor_scene(np.full((2, 2, 3), (200, 100, 50), np.uint8)).render(8, 8, camera=cam)
    assert np.allclose(img[4, 4], [srgb(200), srgb(100), srgb(50)], atol=1e-6)
    img = floor_scene(np.full((2, 2), 200, np.uint8), srgb=False).render(8, 8, camera=cam)
    assert np.allclose(img[4, 4], 200 / 255.0, atol=1e-6)
    img = floor_scene(np.full((3, 3, 3), 0.25, np.float32)).render(8, 8, camera=cam)
    assert np.allclose(img[4, 4], 0.25, atol=1e-6)


def test_the_scene_keeps_the_array_alive():
    s = floor_scene(np.full((2, 2, 3), 0.5, np.float32))
    import gc
    gc.collect()
    cam = whitted.Camera(eye=(0, 3, 0.01), at=(0, 0, 0), up=(0, 0, -1), fov=10)
    assert np.allclose(s.render(4, 4, camera=cam)[2, 2], 0.5, atol=1e-6)


def test_shininess_map_multiplies_the_exponent():
    def render(shininess, factor=None):
        s = whitted.Scene()
        m = s.add_material(diffuse=0.2, specular=0.8, shininess=shininess)
        if factor is not None:
            s.set_material_map(m, "shininess", s.add_texture(np.full((1, 1), factor, np.float32)))
        s.add_sphere((0, 0, 0), 1.3, m)
        s.add_point_light((2, 3, 6))
        return s.render(24, 18, camera=whitted.Camera(eye=(0, 0, 5), fov=40))
    mapped, plain, other = (np.asarray(render(*a)) for a in ((40, 0.25), (10,), (40,)))
    assert np.abs(mapped - plain).max() < 1e-6
    assert np.abs(mapped - other).max() > 0.05


def test_bad_textures_are_refused():
    s = whitted.Scene()
    with pytest.raises(whitted.WhittedError, match="channels"):
        s.add_texture(np.zeros((2, 2, 5), np.uint8))
    with pytest.raises(whitted.WhittedError, match="size"):
        s.add_texture(np.zeros((0, 2, 3), np.uint8))
    assert s.counts()["textures"] == 0


def test_lens_and_gloss_keywords():
    s = whitted.Scene()
    m = s.add_material(reflective=0.8, gloss_reflect=50, diffuse=0.1)
    s.add_sphere((0, 0, 0), 1, m)
    cam = whitted.Camera(eye=(0, 0, 5), aperture=0.1, focal_distance=5)
    img = s.render(16, 12, camera=cam, lens_samples=2, glossy_samples=2)
    assert img.stats.eye_rays == 16 * 12 * 4


def test_texture_dtypes_are_exactly_the_documented_ones():
    """uint8 and float32 are the library's formats, float64 becomes
    float32; integer codes of unknown scale and non-numbers are refused
    (as save_image refuses them) and the scene is unchanged."""
    s = whitted.Scene()
    for bad in (np.full((4, 4, 3), 60000, np.uint16), np.ones((4, 4), np.int64),
                np.ones((4, 4), np.int8), np.ones((4, 4, 3), bool), np.ones((4, 4), np.complex64),
                np.ones((4, 4), np.float16), [[1, 2], [3, 4]], np.array([[None, 1]], object)):
        with pytest.raises(ValueError, match="dtype|numbers") as e:
            s.add_texture(bad)
        assert "uint8" in str(e.value) or "numbers" in str(e.value)
    assert s.counts()["textures"] == 0
    a64 = np.linspace(0, 1, 12).reshape(2, 2, 3)
    t64 = s.add_texture(a64)
    t32 = s.add_texture(a64.astype(np.float32))
    assert s._texture_arrays[0].dtype == np.float32
    assert np.array_equal(s._texture_arrays[0], s._texture_arrays[1])
    assert s.add_texture(np.zeros((2, 2), np.uint8)) == t32 + 1 == t64 + 2
    assert s.counts()["textures"] == 3


def test_texture_names_are_checked():
    s = whitted.Scene()
    m = s.add_material(0.5)
    with pytest.raises(ValueError, match="wrap must be one of repeat, clamp"):
        s.add_texture(np.zeros((2, 2), np.uint8), wrap="mirror")
    with pytest.raises(ValueError, match="kind must be one of image, checker, noise"):
        s.add_texture(kind="marble")
    with pytest.raises(ValueError, match="slot must be one of ambient, diffuse"):
        s.set_material_map(m, "albedo", 0)
    assert s.counts()["textures"] == 0
