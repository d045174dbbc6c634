#!/usr/bin/env python3
"""mpi_scaling.py -- whitted-mpi against the threaded single process.

    python3 tools/bench/mpi_scaling.py [--size 4096] [--repeat 3] [--build-dir build] SCENE ...

For each scene: `whitted render` on all cores, then `whitted-mpi` on 1, 2
and 3 ranks of 1 thread (mpirun --oversubscribe), each --repeat times,
alternating.  Every image is compared with the single-process one byte for
byte.  Reports medians of the wall-clock trace time (from --stats), the
speed-up and efficiency per rank against 1 rank, the CPU seconds the whole
job used (its processes' user + system time: what MPI adds in total, which
a busy machine disturbs less than wall time), rank 0's tiles, bytes per
tile and assembling time, and the scene broadcast.  Prints a markdown
table (docs/distributed.md)."""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def timed(cmd):
    """Runs cmd; returns (stdout, wall s, CPU s of its process tree)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=ENV).stdout
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out, wall, cpu


def stat(out, key):
    for line in out.splitlines():
        if line.startswith(key + " ") or line.startswith(key + "\t"):
            return line.split()[1:]
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=4096)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--build-dir", default="build")
    ap.add_argument("scenes", nargs="*", default=["scenes/spd/balls.nff", "scenes/spd/gears.nff"])
    a = ap.parse_args()
    b = REPO / a.build_dir
    tmp = Path(tempfile.mkdtemp())
    rows = ["| scene | %dx%d | trace s (median) | speed-up vs 1 rank | efficiency per rank | job CPU s "
            "| tiles by rank 0 | bytes per tile | rank 0 assembling ms | broadcast |" % (a.size, a.size),
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for scene in a.scenes:
        name = Path(scene).stem
        common = [scene, "-W", str(a.size), "-H", str(a.size), "-q", "--stats"]
        runs = {k: [] for k in ("single", 1, 2, 3)}
        last = {}
        for _ in range(a.repeat):
            out, wall, cpu = timed([str(b / "whitted"), "render"] + common + ["-o", str(tmp / "one.pfm")])
            runs["single"].append((float(stat(out, "trace_ms")[0]) / 1e3, cpu))
            last["single"] = out
            ref = (tmp / "one.pfm").read_bytes()
            for np in (1, 2, 3):
                out, wall, cpu = timed(["mpirun", "-q", "--oversubscribe", "-np", str(np), str(b / "whitted-mpi"),
                                        "render"] + common + ["--threads", "1", "-o", str(tmp / "m.pfm")])
                if (tmp / "m.pfm").read_bytes() != ref:
                    sys.exit("mpi_scaling: %s: the %d-rank image differs from whitted's" % (name, np))
                runs[np].append((float(stat(out, "trace_ms")[0]) / 1e3, cpu))
                last[np] = out
        med = {k: statistics.median(t for t, _ in v) for k, v in runs.items()}
        cpu = {k: statistics.median(c for _, c in v) for k, v in runs.items()}
        rows.append("| %s | whitted, %d threads | %.2f | | | %.1f | | | | |" % (name, os.cpu_count(), med["single"],
                                                                            cpu["single"]))
        for np in (1, 2, 3):
            o = last[np]
            tiles = stat(o, "mpi_tiles")
            rank0 = tiles[-1].rstrip(")") if tiles else "-"
            per_tile = stat(o, "mpi_bytes_received")
            bc = stat(o, "mpi_broadcast")
            rows.append("| %s | %d rank%s x 1 thread | %.2f | %.2f | %.2f | %.1f | %s of %s | %s | %s | %s B in %s ms |" % (
                name, np, "" if np == 1 else "s", med[np], med[1] / med[np], med[1] / med[np] / np, cpu[np],
                rank0, tiles[0] if tiles else "-", per_tile[1].lstrip("(") if per_tile and np > 1 else "-",
                stat(o, "mpi_assemble_ms")[0], bc[0] if bc else "-", bc[3] if bc else "-"))
    print("load average at the end: %.1f on %d cores\n" % (os.getloadavg()[0], os.cpu_count()))
    print("\n".join(rows))


if __name__ == "__main__":
    main()
