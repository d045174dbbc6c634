"""Renders and queries from several Python threads at once on one scene:
the same results as one at a time, and the GIL released while in C."""
import threading

import numpy as np

import whitted

RNG = np.random.default_rng(3)


def test_renders_and_queries_from_many_threads_on_one_scene():
    # Not committed yet: the first calls race to commit it (locked).
    s = whitted.Scene.builtin("mirrors")
    fresh = whitted.Scene.builtin("mirrors")
    o = RNG.uniform(-3, 3, (20000, 3))
    d = RNG.normal(size=(20000, 3))
    ref_img = fresh.render(48, 32, threads=1, spp=2)
    ref_hits = fresh.intersect(o, d)
    ref_occ = fresh.occluded(o, d, 0.0, 2.0)
    ref_gbuf = fresh.camera_hits(48, 32)
    jobs = [("render", lambda: s.render(48, 32, threads=1, spp=2)),
            ("render2", lambda: s.render(48, 32, threads=2, spp=2)),
            ("intersect", lambda: s.intersect(o, d)),
            ("intersect2", lambda: s.intersect(o, d, threads=2)),
            ("occluded", lambda: s.occluded(o, d, 0.0, 2.0)),
            ("camera_hits", lambda: s.camera_hits(48, 32))] * 2
    out = {}
    start = threading.Barrier(len(jobs))

    def run(i, fn):
        start.wait()
        out[i] = [fn() for _ in range(3)]
    ts = [threading.Thread(target=run, args=(i, fn)) for i, (_, fn) in enumerate(jobs)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert len(out) == len(jobs)
    for i, (name, _) in enumerate(jobs):
        for r in out[i]:
            if name.startswith("render"):
                assert np.array_equal(r.pixels, ref_img.pixels)
                assert r.stats.eye_rays == ref_img.stats.eye_rays
                assert r.stats.shadow_rays == ref_img.stats.shadow_rays
            elif name.startswith("intersect"):
                for k in whitted.Hits.FIELDS:
                    assert np.array_equal(r[k], ref_hits[k]), (name, k)
            elif name == "occluded":
                assert np.array_equal(r, ref_occ)
            else:
                assert np.array_equal(r.t, ref_gbuf.t) and np.array_equal(r.object,
                                                                           ref_gbuf.object)


def _spins_during(fn):
    """Iterations of a pure-Python loop on this thread while fn runs on
    another: near zero if fn holds the GIL, large if it lets go."""
    inside, done = threading.Event(), threading.Event()
    spins = 0

    def run():
        inside.set()
        fn()
        done.set()
    t = threading.Thread(target=run)
    t.start()
    inside.wait()
    while not done.is_set():
        spins += 1
    t.join()
    return spins


class _GilHeld:
    """A library loaded again with ctypes.PyDLL, which keeps the GIL
    during calls: the control that shows the test can tell the difference."""

    def __init__(self, tools):
        import ctypes
        self._held, self._tools = ctypes.PyDLL(tools._name), tools

    def __getattr__(self, name):
        f, g = getattr(self._held, name), getattr(self._tools, name)
        f.restype, f.argtypes = g.restype, g.argtypes
        return f


def test_the_gil_is_released_while_c_renders(monkeypatch):
    from whitted import _ffi
    s = whitted.Scene.builtin("default")
    s.commit()

    # Big enough that the C call dominates the Python around it (thread
    # start, buffers): the held control's spins come from that part only.
    def render():
        s.render(400, 300, spp=4, threads=1)
    released = _spins_during(render)
    monkeypatch.setattr(_ffi, "tools", _GilHeld(_ffi.tools))
    held = _spins_during(render)
    monkeypatch.undo()
    # Held, the loop runs only around the C call (thread start, Python
    # set-up); released, all through it.  At 160x120 x 3 spp it was 12-16x
    # idle and 2.6x once at load 3 (a CI run beside other builds); at this
    # size, 86x at load 2.
    assert released > 3 * held, (released, held)


def test_queries_release_the_gil_too():
    # One foreign call of the kind Scene.intersect makes per chunk, on a
    # batch large enough for the C part to dominate: the functions the
    # binding calls let go of the GIL, the PyDLL control does not.  (Through
    # Scene.intersect the chunks give the GIL back between calls anyway.)
    import os
    from conftest import scenes_dir
    from whitted import _ffi
    from whitted.hits import HIT_DTYPE, RAY_DTYPE
    s = whitted.Scene.from_nff(os.path.join(scenes_dir(), "spd", "sizes", "balls3.nff"))
    s.commit()
    n = 300000
    rays = np.zeros(n, RAY_DTYPE)
    rays["origin"] = RNG.uniform(-1, 1, (n, 3))
    rays["dir"] = RNG.normal(size=(n, 3))
    hits = np.zeros(n, HIT_DTYPE)

    def call(lib):
        def go():
            assert lib.rt_intersect_many(s._s, rays.ctypes.data, n, 0.0, np.inf,
                                         hits.ctypes.data) == 0
        return go
    released = _spins_during(call(_ffi.lib))
    held = _spins_during(call(_GilHeld(_ffi.lib)))
    assert released > 3 * held, (released, held)   # as in the render test above
