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


def test_the_gil_is_released_while_c_renders():
    # A pure-Python loop on this thread keeps running while another thread
    # is inside a render: if the C call held the GIL it could not.
    s = whitted.Scene.builtin("default")
    s.commit()
    inside = threading.Event()
    done = threading.Event()
    spins_inside = [0]

    def render():
        inside.set()
        s.render(160, 120, threads=1)
        done.set()
    t = threading.Thread(target=render)
    t.start()
    inside.wait()
    while not done.is_set():
        spins_inside[0] += 1
    t.join()
    # The render takes tens of milliseconds at least; a held GIL would
    # allow only the few switches before C is entered.
    assert spins_inside[0] > 10000, spins_inside[0]


def test_queries_release_the_gil_too():
    s = whitted.Scene.builtin("mirrors")
    s.commit()
    o = RNG.uniform(-3, 3, (16000, 3))      # one chunk: called on the calling thread
    d = RNG.normal(size=(16000, 3))
    done = threading.Event()
    spins = [0]

    def query():
        for _ in range(20):
            s.intersect(o, d)
        done.set()
    t = threading.Thread(target=query)
    t.start()
    while not done.is_set():
        spins[0] += 1
    t.join()
    assert spins[0] > 10000, spins[0]
