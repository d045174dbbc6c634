"""Bad input becomes WhittedError with the status and the library's own
message, and a failed call leaves the scene as it was."""
import math

import numpy as np
import pytest

import whitted
from whitted import WhittedError


def small():
    s = whitted.Scene(materials=2, spheres=2, planes=1, triangles=2, polygons=1,
                      polygon_vertices=8, cones=1, lights=1)
    m = s.add_material()
    return s, m


def raises(status, fn, *a, **k):
    with pytest.raises(WhittedError) as ei:
        fn(*a, **k)
    assert ei.value.status == status, str(ei.value)
    assert ei.value.message and ei.value.name == whitted.STATUS_NAMES[status]
    return ei.value


def test_bad_material_id_and_unchanged_scene():
    s, m = small()
    before = s.counts()
    e = raises(-7, s.add_sphere, (0, 0, 0), 1, m + 5)
    assert str(e).startswith("RT_ERR_BAD_ID: ")
    assert s.counts() == before


def test_invalid_numbers():
    s, m = small()
    raises(-1, s.add_sphere, (0, 0, 0), math.nan, m)
    raises(-1, s.add_sphere, (0, math.inf, 0), 1, m)
    raises(-1, s.add_material, diffuse=-0.5)
    raises(-1, s.add_material, transmissive=0.5, ior=0)
    with pytest.raises(ValueError, match="center"):
        s.add_sphere((0, 0), 1, m)
    with pytest.raises(ValueError):
        s.add_sphere("abc", 1, m)


def test_bools_and_strings_are_not_3_vectors():
    """True is an int to Python, so it used to pass as (1, 1, 1) or as a
    component, and "123" as (1, 2, 3); both raise DtypeError (a TypeError
    and a ValueError) naming the argument, and change nothing."""
    from whitted._arrays import DtypeError
    s, m = small()
    before = s.counts()
    for bad in (True, np.bool_(False), (True, 0, 0), [0, 0, np.bool_(True)], np.array([True, False, True]),
                "123", b"abc"):
        for call in (lambda: s.add_sphere(bad, 1, m), lambda: s.add_point_light(bad),
                     lambda: s.add_point_light((0, 5, 0), bad), lambda: s.set_background(bad),
                     lambda: s.add_material(diffuse=bad)):
            with pytest.raises(DtypeError, match="expected 3 numbers"):
                call()
            with pytest.raises(TypeError):
                call()
            with pytest.raises(ValueError):
                call()
    assert s.counts() == before
    with pytest.raises(DtypeError, match="camera eye"):
        whitted.Camera(eye=(0, 0, True))._c()
    # numbers of every real kind still are 3-vectors
    s.add_sphere(np.array([0, 0, 0], np.int32), 1, m)
    s.add_sphere((np.float32(1), 2, np.int64(3)), 1, m)
    s.set_background(0.5)


def test_degenerate_geometry():
    s, m = small()
    raises(-8, s.add_triangle, (0, 0, 0), (1, 1, 1), (2, 2, 2), m)
    raises(-8, s.add_cone, (0, 0, 0), 1, (0, 0, 0), 1, m)


def test_capacity_full():
    s, m = small()
    s.add_point_light((0, 5, 0))
    e = raises(-2, s.add_point_light, (0, 6, 0))
    assert "light" in e.message


def test_committed_scene_refuses_adds():
    s, m = small()
    s.add_sphere((0, 0, 0), 1, m)
    s.commit()
    s.commit()  # idempotent
    e = raises(-4, s.add_sphere, (0, 2, 0), 1, m)
    assert "committed" in e.message


def test_render_errors_carry_render_check_message():
    s, m = small()
    s.add_sphere((0, 0, 0), 1, m)
    e = raises(-1, s.render, 8, 8)
    assert "camera" in e.message
    cam = whitted.Camera(eye=(0, 0, 5), at=(0, 0, 0), up=(0, 0, 1))
    e = raises(-1, s.render, 8, 8, camera=cam)
    assert "up is zero or parallel" in e.message
    s.camera = whitted.Camera(eye=(0, 0, 5))
    e = raises(-9, s.render, 8, 8, depth=100)
    assert "max_depth must be 0..64, got 100" in e.message
    raises(-9, s.render, 8, 8, spp=0)
    raises(-9, s.render, 8, 8, aa="wobbly")
    raises(-9, s.render, 70000, 8)
    raises(-9, s.render, 0, 8)             # 0 is a size, not "the default"
    raises(-1, s.render, 8, 8, camera=whitted.Camera(eye=(0, 0, 5), fov=0))
    with pytest.raises(TypeError, match="unknown setting"):
        s.render(8, 8, colour=1)
    assert s.render(8, 8).shape == (8, 8, 3)  # the scene still works


def test_query_errors():
    s, m = small()
    s.add_sphere((0, 0, 0), 1, m)
    raises(-1, s.intersect, [(0, 0, 5)], [(0, 0, 0)])
    raises(-1, s.intersect, [(0, 0, math.nan)], [(0, 0, -1)])
    with pytest.raises(ValueError, match=r"origins \(2, 3\) and directions \(3, 3\) do not "
                       "broadcast"):
        s.intersect(np.zeros((2, 3)), np.ones((3, 3)))


def test_bad_capacity_and_builtin_names():
    with pytest.raises(TypeError, match="unknown capacity"):
        whitted.Scene(sphres=3)
    with pytest.raises(ValueError, match="spheres"):
        whitted.Scene(spheres=-1)
    raises(-10, whitted.Scene.builtin, "nope")


def test_bad_image_path(tmp_path):
    img = whitted.Scene.builtin().render(4, 4)
    with pytest.raises(ValueError, match="unknown image format"):
        img.save(tmp_path / "x.jpg")
    with pytest.raises(OSError, match="No such file"):
        img.save(tmp_path / "no-dir" / "x.png")


def test_statuses_map_to_a_small_hierarchy():
    from whitted import errors as E
    s, m = small()
    cases = [
        (lambda: s.add_sphere((0, 0, 0), math.nan, m), E.InvalidArgumentError, ValueError),
        (lambda: s.add_sphere((0, 0, 0), 1, m + 9), E.InvalidArgumentError, ValueError),
        (lambda: s.add_triangle((0, 0, 0), (1, 1, 1), (2, 2, 2), m), E.InvalidArgumentError,
         ValueError),
        (lambda: whitted.Scene.builtin().render(70000, 8), E.InvalidArgumentError, ValueError),
        (lambda: whitted.Scene.from_nff_text("s 0 0\n", name="bad.nff"), E.ParseError, ValueError),
        (lambda: [s.add_sphere((0, 0, i), 1, m) for i in range(5)], E.CapacityError, MemoryError),
        (lambda: whitted.Scene.builtin("nope"), E.NotFoundError, LookupError),
        (lambda: whitted.Scene.from_nff("/no/such.nff"), E.NotFoundError, LookupError),
    ]
    for fn, cls, base in cases:
        with pytest.raises(cls) as ei:
            fn()
        assert isinstance(ei.value, base) and isinstance(ei.value, WhittedError)
        assert type(ei.value) is E.error_class(ei.value.status)
    t = whitted.Scene(spheres=1)
    t.add_sphere((0, 0, 0), 1, t.add_material())
    t.commit()
    with pytest.raises(E.SceneStateError) as ei:
        t.add_sphere((0, 0, 0), 1, 0)
    assert isinstance(ei.value, RuntimeError) and ei.value.status == E.RT_ERR_COMMITTED
    # Every status the library names has a class; building the base class
    # from a status gives the subclass (so old `WhittedError(code, msg)`
    # call sites raise the right thing).
    for code, name in whitted.STATUS_NAMES.items():
        e = WhittedError(code, "x")
        assert type(e) is E.error_class(code) and e.name == name and str(e) == name + ": x"
        assert _lib_names(code) == name
    assert issubclass(whitted.WhittedLibraryError, ImportError)
    assert type(WhittedError(-6, "x")) is whitted.WhittedLibraryError
    import pickle
    e = pickle.loads(pickle.dumps(WhittedError(-5, "a.nff:3: bad")))
    assert type(e) is E.ParseError and e.message == "a.nff:3: bad"


def _lib_names(code):
    # rt_status_string names the code as the binding does.
    from whitted import _ffi
    return _ffi.lib.rt_status_string(code).decode().split(":")[0]


def test_help_is_short_and_every_public_name_has_a_docstring():
    import inspect
    import pydoc
    text = pydoc.render_doc(whitted, renderer=pydoc.plaintext)
    assert len(text.splitlines()) < 900, len(text.splitlines())
    img_help = pydoc.render_doc(whitted.Image, renderer=pydoc.plaintext)
    assert "inherited from numpy" not in img_help and len(img_help.splitlines()) < 150
    missing = []
    for name in whitted.__all__:
        obj = getattr(whitted, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            if inspect.isclass(obj):
                for k, v in vars(obj).items():
                    if k.startswith("_") or not (inspect.isfunction(v) or isinstance(
                            v, (property, classmethod, staticmethod))):
                        continue
                    f = v.__func__ if isinstance(v, (classmethod, staticmethod)) else v
                    if not (f.__doc__ or "").strip():
                        missing.append("%s.%s" % (name, k))
    assert not missing, missing
