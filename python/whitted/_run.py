"""Long C calls that Ctrl-C can stop, with progress reports.

A C call made through ctypes releases the GIL, but Python runs its SIGINT
handler (which raises KeyboardInterrupt) only in the main thread and only
between bytecodes, so a render called directly would run to its end
whatever the user presses.  Instead the C call runs on a helper thread and
the calling thread waits for it in short, interruptible joins.  Between
joins it reports progress; on KeyboardInterrupt (Ctrl-C, Jupyter's
interrupt button) or any exception from a progress callback it sets the
call's cancel flag, which the C side reads while it works (the render
hook looks every 64 pixels, batch queries between chunks), waits for the
helper to return, and re-raises.  No Python code runs on the C threads
except a two-number store when progress is asked for.
"""
import ctypes
import sys
import threading
import time
from typing import Any, Callable, List, Optional, Union

ProgressArg = Union[None, bool, Callable[[int, int], Any]]

# How often the waiting thread wakes to report and to notice Ctrl-C.
POLL_SECONDS = 0.05


class _TextBar:
    """progress=True without tqdm: a percentage on stderr."""

    def __init__(self, total: int, desc: str):
        self.total, self.desc, self.last = total, desc, -1

    def update_to(self, done: int) -> None:
        pct = 100 * done // max(self.total, 1)
        if pct != self.last:
            self.last = pct
            sys.stderr.write("\r%s %3d%%" % (self.desc, pct))
            sys.stderr.flush()

    def close(self) -> None:
        sys.stderr.write("\n")


class _TqdmBar:
    def __init__(self, total: int, desc: str):
        from tqdm.auto import tqdm  # type: ignore
        self.bar = tqdm(total=total, desc=desc, unit="px", unit_scale=True, leave=False)

    def update_to(self, done: int) -> None:
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        self.bar.close()


class Reporter:
    """Turns the `progress` argument into calls made on the waiting thread.

    progress=None: nothing.  progress=True: a tqdm bar (tqdm.auto: a
    widget in Jupyter) when tqdm is installed, else a percentage on
    stderr.  progress=callable: called as progress(done, total) at most
    every POLL_SECONDS while the numbers change, and once at the end with
    done == total; if it raises, the call is cancelled and the exception
    propagates (raise KeyboardInterrupt from it to stop quietly)."""

    def __init__(self, progress: ProgressArg, total: int, desc: str):
        self.state: List[int] = [0, total]   # written by the C callback
        self.total = total
        self.fn: Optional[Callable[[int, int], Any]] = None
        self.bar: Any = None
        self.last = -1
        if progress is True:
            try:
                self.bar = _TqdmBar(total, desc)
            except ImportError:
                self.bar = _TextBar(total, desc)
        elif callable(progress):
            self.fn = progress
        elif progress not in (None, False):
            raise TypeError("progress must be None, True or a callable(done, total), got %r"
                            % (progress,))

    @property
    def active(self) -> bool:
        return self.bar is not None or self.fn is not None

    def report(self, final: bool = False) -> None:
        done = self.total if final else min(self.state[0], self.total)
        if done == self.last:
            return
        self.last = done
        if self.bar is not None:
            self.bar.update_to(done)
        if self.fn is not None:
            self.fn(done, self.total)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def run(work: Callable[[], Any], cancel: "ctypes.c_int", reporter: Optional[Reporter] = None) -> Any:
    """work() on a helper thread; returns its result or raises what it
    raised.  On KeyboardInterrupt or an exception from the reporter while
    waiting: cancel.value = 1, wait for work to stop, re-raise.  The
    caller makes the final report and closes the reporter."""
    box: List[Any] = []
    # Completion is a plain lock the helper releases, not Thread.join():
    # a join interrupted by Ctrl-C can mark a running thread as stopped
    # (CPython 3.11's _wait_for_tstate_lock), and a second join would then
    # return while C still writes into our buffers.
    finished = threading.Lock()
    finished.acquire()

    def target() -> None:
        try:
            box.append((True, work()))
        except BaseException as e:  # handed to the waiting thread
            box.append((False, e))
        finally:
            finished.release()

    t = threading.Thread(target=target, name="whitted-call", daemon=True)
    try:
        t.start()
        while not finished.acquire(timeout=POLL_SECONDS):
            if reporter is not None:
                reporter.report()
    except BaseException:
        cancel.value = 1
        # The C side stops within a few milliseconds of work; a second
        # Ctrl-C here is let through (the helper keeps what it uses alive).
        if t.ident is not None:
            finished.acquire()
        raise
    ok, value = box[0]
    if not ok:
        raise value
    return value


def timed(fn: Callable[[], Any]) -> Callable[[], Any]:
    """fn wrapped to return (result, milliseconds)."""
    def w():
        t0 = time.perf_counter()
        r = fn()
        return r, (time.perf_counter() - t0) * 1e3
    return w
