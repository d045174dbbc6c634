"""A real Jupyter kernel (ipykernel, driven by jupyter_client as a
notebook front end drives it): the interrupt button stops a long render
with KeyboardInterrupt within a second or so, the kernel stays usable, and
an Image shows as image/png.  Skipped only where jupyter_client or
ipykernel is not installed (make test-wheel installs both in its venvs)."""
import base64
import os
import queue
import struct
import time

import pytest

jupyter_client = pytest.importorskip("jupyter_client")
pytest.importorskip("ipykernel")

from conftest import INSTALLED, PYDIR  # noqa: E402

# The whole round trip, interrupt_kernel() to the error reply: generous for
# a loaded 2-core machine (measured ~0.9 s at load 12, most of it IPython
# formatting the traceback); the binding's own part, SIGINT to
# KeyboardInterrupt inside the kernel, must be under 1 s (measured 2 ms).
INTERRUPT_BOUND_S = 3.0


@pytest.fixture(scope="module")
def kernel():
    env = dict(os.environ)
    if not INSTALLED:
        env["PYTHONPATH"] = PYDIR + os.pathsep + env.get("PYTHONPATH", "")
    km, kc = jupyter_client.manager.start_new_kernel(kernel_name="python3", startup_timeout=120,
                                                     env=env)
    try:
        yield km, kc
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


def run(kc, code, timeout=60, on_output=None):
    """Executes code; returns (shell reply content, iopub messages of it).
    on_output(kc, msg) is called for each stream message as it comes."""
    msg_id = kc.execute(code)
    got, end = [], time.monotonic() + timeout
    while True:
        try:
            m = kc.get_iopub_msg(timeout=max(0.1, end - time.monotonic()))
        except queue.Empty:
            pytest.fail("no idle status from the kernel within %s s for %r" % (timeout, code))
        if m["parent_header"].get("msg_id") != msg_id:
            continue
        got.append(m)
        if m["msg_type"] == "stream" and on_output:
            on_output(m)
        if m["msg_type"] == "status" and m["content"]["execution_state"] == "idle":
            break
    while True:   # replies to earlier requests (start_new_kernel's kernel_info) are skipped
        reply = kc.get_shell_msg(timeout=timeout)
        if reply["parent_header"].get("msg_id") == msg_id:
            return reply["content"], got


def ok(kc, code):
    reply, msgs = run(kc, code)
    assert reply["status"] == "ok", reply
    return msgs


def png_size(data):
    raw = base64.b64decode(data)
    assert raw[:8] == b"\x89PNG\r\n\x1a\n" and raw[12:16] == b"IHDR"
    return struct.unpack(">II", raw[16:24])


def test_interrupt_stops_a_render_and_the_kernel_stays_usable(kernel):
    km, kc = kernel
    ok(kc, "import whitted; s = whitted.Scene.builtin('default'); print(whitted.library_path)")
    sent = {}

    def interrupt_once_started(m):
        if "rendering" in m["content"]["text"] and not sent:
            time.sleep(0.5)              # well inside the C call
            sent["t"] = time.monotonic()
            km.interrupt_kernel()

    # Minutes of work uninterrupted (3000 x 3000, 16 samples a pixel).  The
    # cell notes when SIGINT arrived (its handler then calls the kernel's)
    # and when KeyboardInterrupt reached it, and re-raises.
    cell = """
import signal, time
t = {}
_h = signal.getsignal(signal.SIGINT)
def _note(*a):
    t.setdefault("sigint", time.monotonic())
    return _h(*a)
signal.signal(signal.SIGINT, _note)
print("rendering", flush=True)
try:
    img = s.render(3000, 3000, spp=16)
except KeyboardInterrupt:
    t["raised"] = time.monotonic()
    raise
finally:
    signal.signal(signal.SIGINT, _h)
"""
    reply, msgs = run(kc, cell, timeout=120, on_output=interrupt_once_started)
    took = time.monotonic() - sent["t"]
    assert reply["status"] == "error" and reply["ename"] == "KeyboardInterrupt", reply
    msgs = ok(kc, "print('%.6f' % (t['raised'] - t['sigint']))")
    inside = float("".join(m["content"]["text"] for m in msgs if m["msg_type"] == "stream"))
    print("SIGINT -> KeyboardInterrupt in the kernel %.3f s; interrupt_kernel() -> error "
          "reply %.3f s (IPython's traceback included)" % (inside, took))
    assert 0 <= inside < 1.0, "KeyboardInterrupt %.3f s after SIGINT in the kernel" % inside
    assert took < INTERRUPT_BOUND_S, "error reply %.2f s after the interrupt" % took
    # Usable after: the same scene renders, and the variable was never bound.
    msgs = ok(kc, "print(s.render(8, 6).pixels.shape, 'img' in dir())")
    out = "".join(m["content"]["text"] for m in msgs if m["msg_type"] == "stream")
    assert out.strip() == "(6, 8, 3) False", out


def test_image_displays_as_png(kernel):
    _, kc = kernel
    ok(kc, "import whitted; s2 = whitted.Scene.builtin('default')")
    # As a cell's value: execute_result with image/png beside text/plain.
    res = [m for m in ok(kc, "s2.render(32, 24)") if m["msg_type"] == "execute_result"]
    assert len(res) == 1
    data = res[0]["content"]["data"]
    assert png_size(data["image/png"]) == (32, 24)
    assert "<whitted.Image 32x24" in data["text/plain"]
    # Through display(): display_data.
    shown = [m for m in ok(kc, "from IPython.display import display\n"
                               "display(s2.render(20, 10))") if m["msg_type"] == "display_data"]
    assert len(shown) == 1 and png_size(shown[0]["content"]["data"]["image/png"]) == (20, 10)
    # A scene shows its short repr, no picture.
    res = [m for m in ok(kc, "s2") if m["msg_type"] == "execute_result"]
    assert list(res[0]["content"]["data"]) == ["text/plain"]
    assert res[0]["content"]["data"]["text/plain"].startswith("<whitted.Scene")
