"""Ctrl-C stops a render (KeyboardInterrupt within a second or two), and
progress goes to a callback or a tqdm bar on the calling thread."""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import whitted
from conftest import INSTALLED, PYDIR

# A render of several minutes (1600 x 1200, 8 x 8 samples per pixel), so
# an early end can only be the interrupt.  ROUNDS renders, each stopped by
# its own SIGINT; the last KeyboardInterrupt is let out.
ROUNDS = 3
LONG = r"""
import signal, sys, threading, time, whitted
# Python maps SIGINT to KeyboardInterrupt only when SIGINT was not ignored
# at start; a test run from a background job (`make test &`) inherits it
# ignored, so set the default handler a terminal's Python has.
signal.signal(signal.SIGINT, signal.default_int_handler)
s = whitted.Scene.builtin("default")
small = s.render(16, 12)
seen = []
def progress(done, total):
    seen.append(done)
    if len(seen) == 1:
        print("started", flush=True)
def watch():
    # Without a callback: say so once the render's C call is under way.
    while not any(t.name == "whitted-call" for t in threading.enumerate()):
        time.sleep(0.01)
    time.sleep(0.2)
    print("started", flush=True)
for round in range(%d):
    seen.clear()
    if sys.argv[1] == "plain":
        threading.Thread(target=watch, daemon=True).start()
    try:
        s.render(1600, 1200, spp=8, threads=2,
                 progress=progress if sys.argv[1] == "cb" else None)
        print("finished", flush=True)
    except KeyboardInterrupt:
        # The scene is intact and renders again, to the same pixels.
        again = s.render(16, 12)
        print("interrupted", len(seen), int((again.pixels == small.pixels).all()), flush=True)
        if round == %d:
            raise
""" % (ROUNDS, ROUNDS - 1)


def _interrupt(mode):
    """(seconds from each SIGINT to the render's end, return code, stdout,
    stderr) of LONG."""
    env = dict(os.environ)
    if not INSTALLED:
        env["PYTHONPATH"] = PYDIR + os.pathsep + env.get("PYTHONPATH", "")
    p = subprocess.Popen([sys.executable, "-c", LONG, mode], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env)
    lines, times = [], []
    # A render that ignores SIGINT would keep readline() waiting for
    # minutes: kill it then, so the test fails instead of hanging.
    watchdog = threading.Timer(120, p.kill)
    watchdog.start()
    try:
        for _ in range(ROUNDS):
            line = p.stdout.readline()
            assert line.strip() == "started", (line, p.stderr.read() if not line else "")
            t0 = time.monotonic()
            p.send_signal(signal.SIGINT)
            line = p.stdout.readline()    # printed as soon as the render has returned
            times.append(time.monotonic() - t0)
            lines.append(line)
        out, err = p.communicate(timeout=30)
        return times, p.returncode, "".join(lines) + out, err
    finally:
        watchdog.cancel()
        if p.poll() is None:
            p.kill()


@pytest.mark.parametrize("mode", ["cb", "plain"])
def test_sigint_stops_a_long_render_quickly(mode):
    times, rc, out, err = _interrupt(mode)
    assert "finished" not in out
    # Died of the re-raised KeyboardInterrupt (Python exits by SIGINT then),
    # not of anything else (a crash at exit would be -SIGSEGV).
    assert rc == -signal.SIGINT and err.rstrip().endswith("KeyboardInterrupt"), (rc, err)
    rounds = [line.split() for line in out.splitlines()]
    assert len(rounds) == ROUNDS and all(w[0] == "interrupted" and w[2] == "1" for w in rounds)
    if mode == "cb":
        assert all(int(w[1]) >= 1 for w in rounds)
    # The spec is "within a second"; slack for a loaded 2-core host.
    assert max(times) < 2.0, "took %s s to stop" % times


def test_progress_callback_counts_pixels_on_the_calling_thread():
    import threading
    s = whitted.Scene.builtin("default")
    seen = []
    me = threading.get_ident()

    def cb(done, total):
        seen.append((done, total, threading.get_ident()))
    img = s.render(96, 64, threads=2, spp=2, progress=cb)
    assert seen[-1][:2] == (96 * 64, 96 * 64)
    assert all(t == 96 * 64 and th == me for _, t, th in seen)
    done = [d for d, _, _ in seen]
    assert done == sorted(done) and len(set(done)) == len(done)   # only changes reported
    assert np.array_equal(img.pixels, s.render(96, 64, threads=1, spp=2).pixels)


def test_exception_in_progress_stops_and_propagates():
    s = whitted.Scene.builtin("default")
    calls = []

    def stop(done, total):
        calls.append(done)
        raise ValueError("stop here")
    with pytest.raises(ValueError, match="stop here"):
        s.render(1200, 900, spp=8, threads=2, progress=stop)
    assert len(calls) == 1
    assert s.render(8, 6).stats.eye_rays == 48   # and the scene still renders


FAKE_TQDM = '''
class tqdm:
    log = []
    def __init__(self, total=None, **kw):
        self.total, self.n = total, 0
        tqdm.log.append(("new", total, kw.get("unit")))
    def update(self, k):
        self.n += k
        tqdm.log.append(("update", self.n))
    def close(self):
        tqdm.log.append(("close", self.n))
'''


def test_progress_true_uses_tqdm_auto(tmp_path):
    # A stand-in tqdm package on the path: what render(progress=True) calls.
    pkg = tmp_path / "tqdm"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "auto.py").write_text(FAKE_TQDM)
    code = ("import whitted\nfrom tqdm.auto import tqdm\n"
            "whitted.Scene.builtin().render(64, 48, threads=1, progress=True)\n"
            "print(tqdm.log)\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(([] if INSTALLED else [PYDIR]) + [str(tmp_path)])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    log = eval(r.stdout)
    assert log[0] == ("new", 64 * 48, "px")
    assert log[-1] == ("close", 64 * 48) and log[-2] == ("update", 64 * 48)


def test_progress_true_without_tqdm_prints_percent():
    code = ("import sys\nsys.modules['tqdm'] = None\nimport whitted\n"
            "whitted.Scene.builtin().render(64, 48, threads=1, progress=True)\n")
    env = dict(os.environ)
    if not INSTALLED:
        env["PYTHONPATH"] = PYDIR
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stderr.rstrip().endswith("render 100%")


def test_progress_argument_is_checked():
    with pytest.raises(TypeError, match="progress must be"):
        whitted.Scene.builtin().render(8, 8, progress="yes")


@pytest.fixture
def default_sigint():
    """Python's own SIGINT handler for the test, even when the run
    inherited SIGINT ignored (a background job), and the old one after."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_sigint_stops_a_long_batch_query(default_sigint):
    # 3M rays into SPD balls3 (7382 spheres): seconds of work in chunks of
    # 16384 rays; SIGINT as soon as the C calls are under way.
    from conftest import scenes_dir
    s = whitted.Scene.from_nff(os.path.join(scenes_dir(), "spd", "sizes", "balls3.nff"))
    rng = np.random.default_rng(0)
    o = rng.uniform(-1, 1, (3_000_000, 3)).astype(np.float32)
    d = rng.normal(size=(3_000_000, 3)).astype(np.float32)
    sent = []

    def interrupt_when_under_way():
        while not any(t.name == "whitted-call" for t in threading.enumerate()):
            time.sleep(0.005)
        time.sleep(0.1)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    threading.Thread(target=interrupt_when_under_way, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        s.intersect(o, d, threads=1)
    elapsed = time.monotonic() - sent[0]
    assert elapsed < 1.0, elapsed
    h = s.intersect(o[:100], d[:100])            # the scene still answers
    assert h.shape == (100,)
