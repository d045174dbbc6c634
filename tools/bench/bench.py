#!/usr/bin/env python3
"""bench.py -- whitted against Tachyon, POV-Ray 3.7 and Embree 3, in one
run on one machine; writes docs/benchmarks.md and docs/benchmarks.png.

    make bench                      # = python3 tools/bench/bench.py --build-dir build
    make B=build-bench bench BENCH_ARGS='--runs 5'
    python3 tools/bench/bench.py --report-only   # redo the report from the saved JSON

What it measures (each timed config is run --runs times, default 3, and the
median is kept; the runs go round-robin over every tool and scene so that
a change of load on a shared machine hits all of them alike):
  1. our CLI on every SPD scene at 512x512 (`--spd`), 1 thread and all
     threads: its own preprocessing_ms and trace_ms, and process wall time;
  2. Tachyon (`-raydepth 5`) and POV-Ray (max_trace_level 5 through a
     wrapper file) on the same scenes and thread counts: their own parse /
     trace times and wall time; our time divided by theirs, per scene and
     as a geometric mean; where the NFF puts a light inside the sphere
     Tachyon draws round each light (gears), also both of us on a copy with
     that light moved out of the way (tachyon_comparable);
  3. tools/bench/kernel_bench: million rays per second of rt_intersect /
     rt_occluded against Embree's rtcIntersect1 / rtcOccluded1 on the same
     primary and shadow rays, single thread, and their hit/miss agreement;
     and each API's fixed cost per call (`kernel_bench -call-cost`);
  3c. tools/bench/parse_bench: a 1M-triangle NFF file (about 87 MB) from
     file to loaded scene, the CLI's way and Python's Scene.from_nff,
     against `cat` of it (warm page cache) and `dd iflag=direct` (the disk);
  4. scaling: our trace time at SPD sizes 1-3 and standard, against the
     primitive count;
  5. optionally a callgrind profile of one small scene.
Peers that are missing are installed with apt-get; one that cannot be
installed is skipped with a note in the report.
"""
import argparse
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCENES = ["balls", "gears", "mount", "rings", "teapot", "tetra", "tree"]
SIZE = 512
DEPTH = 5
TIMEOUT = 900

# The targets issue 4 sets (single thread, medians of the same run).
TARGET_POV = 10.0      # at least 10x faster than POV-Ray
TARGET_TACHYON = 3.0   # at least 3x faster than Tachyon
TARGET_EMBREE = 0.7    # kernel throughput at least 0.7x Embree's

# Tachyon draws each NFF light as a visible sphere of radius 1 (found by
# moving gears' fifth light away from the eye: its image stays white up to
# 1.0 and shows the gears from 1.01 on).  A light that close to the eye
# hides the whole image, so for such a scene the benchmark also times both
# renderers on a copy with that light moved back along the same line to
# TACHYON_MOVE_TO from the eye: the same lights, the same geometry, and
# for gears, whose light sits behind the camera, nearly the same lighting.
TACHYON_LIGHT_RADIUS = 1.0
TACHYON_MOVE_TO = 1.5


def log(msg):
    print("bench: " + msg, file=sys.stderr, flush=True)


def run(cmd, cwd=None, timeout=TIMEOUT):
    """Runs cmd; returns (returncode, stdout+stderr text, wall seconds,
    CPU seconds).  CPU is the child's user + system time from wait4: for a
    single-threaded render it is the figure least disturbed by other jobs
    on a shared machine (time spent waiting for a core is not in it)."""
    with tempfile.TemporaryFile() as out:
        t0 = time.perf_counter()
        try:
            p = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        except OSError as e:
            return -1, str(e), 0.0, None
        deadline = t0 + timeout
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                p.kill()
                pid, status, ru = os.wait4(p.pid, 0)
                break
            time.sleep(0.002)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        text = out.read().decode("utf-8", "replace")
    return p.returncode, text, wall, ru.ru_utime + ru.ru_stime


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def geomean(xs):
    xs = [x for x in xs if x is not None and x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


# ------------------------------------------------------------------ peers

PEERS = {
    "tachyon": {"package": "tachyon", "probe": lambda: shutil.which("tachyon")},
    "povray": {"package": "povray", "probe": lambda: shutil.which("povray")},
    "embree": {"package": "libembree-dev",
               "probe": lambda: Path("/usr/include/embree3/rtcore.h").exists() or None},
}


def apt_install(packages):
    sudo = [] if os.geteuid() == 0 else (["sudo", "-n"] if shutil.which("sudo") else None)
    if sudo is None or not shutil.which("apt-get"):
        return False, "no apt-get (or no root and no sudo)"
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    cmd = sudo + ["apt-get", "install", "-y", "-qq"] + packages
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    if p.returncode != 0:
        # A fresh machine has no package lists yet.
        subprocess.run(sudo + ["apt-get", "update", "-qq"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, env=env)
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    tail = p.stdout.decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
    return p.returncode == 0, tail[0]


def ensure_peers(allow_install):
    """Returns {peer: None if usable else the reason it is skipped}."""
    status = {}
    missing = [k for k, v in PEERS.items() if not v["probe"]()]
    if missing and allow_install:
        pkgs = [PEERS[k]["package"] for k in missing]
        log("installing missing peers: " + " ".join(pkgs))
        ok, msg = apt_install(pkgs)
        if not ok:
            # One at a time, so one unavailable package does not sink the rest.
            for k in missing:
                apt_install([PEERS[k]["package"]])
    for k, v in PEERS.items():
        if v["probe"]():
            status[k] = None
        else:
            how = "apt-get install -y " + v["package"]
            status[k] = ("not installed and --no-install given (%s)" % how) if not allow_install \
                else ("could not be installed (%s failed)" % how)
            log("skipping %s: %s" % (k, status[k]))
    return status


def versions():
    v = {}
    for pkg in ("tachyon", "povray", "libembree-dev"):
        p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL)
        v[pkg] = p.stdout.decode().strip() if p.returncode == 0 else None
    return v


def machine():
    cpu = platform.processor() or "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    rc, out, _, _ = run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"])
    commit = out.strip() if rc == 0 else "?"
    rc, out, _, _ = run(["git", "-C", str(REPO), "status", "--porcelain", "--", "src", "include"])
    if rc == 0 and out.strip():
        commit += " (src/ or include/ modified)"
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "python": platform.python_version(), "commit": commit,
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}


# ------------------------------------------------------------------ parsers

def parse_ours(text):
    r = {}
    m = re.search(r"^trace_ms\s+([\d.]+)", text, re.M)
    r["trace_s"] = float(m.group(1)) / 1e3 if m else None
    # The process CPU time of the render (CLI --stats): what the floor
    # compares with Embree's thread CPU time; time spent waiting for a
    # core on a shared machine is not in it.
    m = re.search(r"^trace_cpu_ms\s+([\d.]+)", text, re.M)
    r["trace_cpu_s"] = float(m.group(1)) / 1e3 if m else None
    m = re.search(r"^preprocessing_ms\s+([\d.]+)", text, re.M)
    r["pre_s"] = float(m.group(1)) / 1e3 if m else None
    m = re.search(r"^primitives\s+(.*)$", text, re.M)
    if m:
        counts = dict((k, int(n)) for n, k in re.findall(r"(\d+) (\w+)", m.group(1)))
        r["primitives"] = sum(counts.get(k, 0) for k in ("spheres", "planes", "triangles", "polygons", "cones"))
        r["counts"] = counts
    m = re.search(r"^scene_bytes\s+(\d+)", text, re.M)
    r["scene_bytes"] = int(m.group(1)) if m else None
    for k in ("eye_rays", "reflection_rays", "refraction_rays", "shadow_rays"):
        m = re.search(r"^" + k + r"\s+(\d+)", text, re.M)
        r[k] = int(m.group(1)) if m else None
    r["rays"] = sum(r[k] or 0 for k in ("eye_rays", "reflection_rays", "refraction_rays", "shadow_rays"))
    return r


def parse_tachyon(text):
    def grab(label):
        m = re.search(label + r":\s+([\d.]+) seconds", text)
        return float(m.group(1)) if m else None
    parse, pre, trace = grab("Scene Parsing Time"), grab("Preprocessing Time"), grab("Ray Tracing Time")
    return {"trace_s": trace, "pre_s": (parse or 0) + (pre or 0) if parse is not None else None}


def parse_pov(text):
    def grab(label):
        m = re.search(label + r":.*?\(([\d.]+) seconds\)", text)
        return float(m.group(1)) if m else None
    parse, bound, trace = grab("Parse Time"), grab("Bounding Time"), grab("Trace Time")
    m = re.search(r"Max Level:\s*(\d+)/(\d+)", text)
    c = re.search(r"Trace Time:.*?\n\s*using \d+ thread\(s\) with ([\d.]+) CPU-seconds", text)
    return {"trace_s": trace, "pre_s": (parse or 0) + (bound or 0) if parse is not None else None,
            "max_level": m.group(0) if m else None, "trace_cpu_s": float(c.group(1)) if c else None}


def white_fraction(ppm):
    """Fraction of pure-white pixels of a binary P6 file (flags Tachyon's
    camera-inside-a-light-sphere images)."""
    try:
        data = Path(ppm).read_bytes()
        fields, pos = [], 0
        while len(fields) < 4:
            while data[pos:pos + 1].isspace():
                pos += 1
            if data[pos:pos + 1] == b"#":
                pos = data.index(b"\n", pos) + 1
                continue
            end = pos
            while not data[end:end + 1].isspace():
                end += 1
            fields.append(data[pos:end])
            pos = end
        pix = data[pos + 1:]
        n = len(pix) // 3
        white = sum(1 for i in range(0, 3 * n, 3 * 97) if pix[i] == 255 and pix[i + 1] == 255 and pix[i + 2] == 255)
        return white / max(1, len(range(0, 3 * n, 3 * 97)))
    except (OSError, ValueError, IndexError):
        return None


def tachyon_comparable(nff, out_dir):
    """A copy of nff with every light within Tachyon's light-sphere radius
    of the eye moved back to TACHYON_MOVE_TO from it, or None if no light
    is that close.  Returns (path, [(old, new) light positions])."""
    lines = Path(nff).read_text().split("\n")
    eye = None
    for ln in lines:
        f = ln.split()
        if f and f[0] == "from" and len(f) >= 4:
            eye = [float(x) for x in f[1:4]]
    if eye is None:
        return None
    moved, out = [], []
    for ln in lines:
        f = ln.split()
        if f and f[0] == "l" and len(f) >= 4:
            p = [float(x) for x in f[1:4]]
            d = [p[i] - eye[i] for i in range(3)]
            n = math.sqrt(sum(x * x for x in d))
            if 0 < n <= TACHYON_LIGHT_RADIUS:
                q = [eye[i] + d[i] / n * TACHYON_MOVE_TO for i in range(3)]
                moved.append((f[1:4], ["%.6g" % x for x in q]))
                ln = " ".join(["l"] + moved[-1][1] + f[4:])
        out.append(ln)
    if not moved:
        return None
    path = Path(out_dir) / (Path(nff).stem + "_tachyon_comparable.nff")
    path.write_text("\n".join(out))
    return path, moved


# ------------------------------------------------------------------ runners

class Bench:
    def __init__(self, args, tmp):
        self.args = args
        self.tmp = Path(tmp)
        self.build = (REPO / args.build_dir).resolve()
        self.cli = self.build / "whitted"
        self.kernel = self.build / "bench" / "kernel_bench"
        self.scenes = Path(args.scenes_dir).resolve() if args.scenes_dir else (REPO / "scenes").resolve()
        self.spd = self.scenes / "spd"
        self.pov = self.scenes / "spd-pov"
        self.threads_all = os.cpu_count() or 1
        self.failures = []

    def fail(self, what, text):
        msg = "%s: %s" % (what, text.strip().splitlines()[-1] if text.strip() else "no output")
        log(msg)
        if msg not in self.failures:
            self.failures.append(msg)

    def ours(self, nff, threads):
        out = self.tmp / ("ours_%s.png" % Path(nff).stem)
        rc, text, wall, cpu = run([str(self.cli), "render", str(nff), "--spd", "-q", "--stats",
                              "--threads", str(threads), "-W", str(SIZE), "-H", str(SIZE), "-o", str(out)])
        if rc != 0:
            self.fail("whitted on %s" % Path(nff).name, text)
            return None
        r = parse_ours(text)
        r["wall_s"] = wall
        r["cpu_s"] = cpu
        return r

    def tachyon(self, nff, threads):
        out = self.tmp / ("tachyon_%s.ppm" % Path(nff).stem)
        rc, text, wall, cpu = run(["tachyon", str(nff), "-raydepth", str(DEPTH), "-numthreads", str(threads),
                              "-res", str(SIZE), str(SIZE), "-format", "PPM", "-o", str(out)], cwd=str(self.tmp))
        text = text.replace("\r", "\n")
        if rc != 0:
            self.fail("tachyon on %s" % Path(nff).name, text)
            return None
        r = parse_tachyon(text)
        r["wall_s"] = wall
        r["cpu_s"] = cpu
        r["white"] = white_fraction(out)
        return r

    def povray(self, scene, threads):
        """The SPD .pov files set no max_trace_level and POV-Ray has no
        command-line option for it, so a wrapper sets it (5, counting the
        eye ray as level 1, as the SPD rules do) and includes the scene.
        -GA is not used: it silences the statistics stream whose parse and
        trace times we read; -A turns anti-aliasing off, -D the display."""
        wrapper = self.tmp / ("%s_wrap.pov" % scene)
        wrapper.write_text("global_settings { max_trace_level %d }\n#include \"%s\"\n"
                           % (DEPTH, self.pov / (scene + ".pov")))
        out = self.tmp / ("pov_%s.png" % scene)
        rc, text, wall, cpu = run(["povray", str(wrapper), "+W%d" % SIZE, "+H%d" % SIZE, "-A", "-D",
                              "+WT%d" % threads, "+O" + str(out)], cwd=str(self.tmp))
        text = text.replace("\r", "\n")
        if rc != 0:
            self.fail("povray on %s.pov" % scene, text)
            return None
        r = parse_pov(text)
        r["wall_s"] = wall
        r["cpu_s"] = cpu
        return r


def med_runs(runs):
    """Median of every numeric field over the successful runs."""
    runs = [r for r in runs if r]
    if not runs:
        return None
    out = dict(runs[0])
    for k, v in runs[0].items():
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[k] = median([r.get(k) for r in runs])
    out["n"] = len(runs)
    cpu = [r.get("trace_cpu_s") for r in runs]
    out["spread_cpu"] = max(cpu) / min(cpu) if all(cpu) else None
    out["spread"] = (max(r["trace_s"] for r in runs if r.get("trace_s")) /
                     min(r["trace_s"] for r in runs if r.get("trace_s"))) if all(r.get("trace_s") for r in runs) else None
    return out


def measure_renders(b, scenes, peers, runs):
    raw = {}
    threads = sorted(set([1, b.threads_all]))
    for i in range(runs):
        for s in scenes:
            nff = b.spd / (s + ".nff")
            for t in threads:
                log("run %d/%d %s %d thread(s)" % (i + 1, runs, s, t))
                raw.setdefault(("ours", s, t), []).append(b.ours(nff, t))
                if not peers["tachyon"]:
                    raw.setdefault(("tachyon", s, t), []).append(b.tachyon(nff, t))
                if not peers["povray"]:
                    raw.setdefault(("povray", s, t), []).append(b.povray(s, t))
    res = {}
    for (tool, s, t), rs in raw.items():
        res.setdefault(tool, {}).setdefault(s, {})[str(t)] = med_runs(rs)
    return res, threads


def measure_variants(b, scenes, peers, runs):
    """Scenes whose NFF puts a light inside Tachyon's light sphere round
    the eye: ours and Tachyon, 1 thread, on the copy tachyon_comparable
    writes, round-robin as above."""
    if peers["tachyon"]:
        return {}
    out = {}
    for s in scenes:
        v = tachyon_comparable(b.spd / (s + ".nff"), b.tmp)
        if not v:
            continue
        path, moved = v
        ours, tach = [], []
        for i in range(runs):
            log("run %d/%d %s (Tachyon-comparable copy)" % (i + 1, runs, s))
            ours.append(b.ours(path, 1))
            tach.append(b.tachyon(path, 1))
        out[s] = {"moved": moved, "ours": med_runs(ours), "tachyon": med_runs(tach)}
    return out


def measure_scaling(b, scenes, runs, standard):
    res = {}
    for s in scenes:
        res[s] = []
        for size in ("1", "2", "3"):
            nff = b.spd / "sizes" / ("%s%s.nff" % (s, size))
            if not nff.exists():
                continue
            log("scaling %s%s" % (s, size))
            m = med_runs([b.ours(nff, 1) for _ in range(runs)])
            if m:
                m["size"] = size
                res[s].append(m)
        st = standard.get(s, {}).get("1")
        if st:
            st = dict(st)
            st["size"] = "standard"
            res[s].append(st)
    return res


def measure_kernel(b, scenes, passes, make):
    rc, text, _, _ = run(make + ["B=" + b.args.build_dir, "bench-tools"], cwd=str(REPO))
    if rc != 0 or not b.kernel.exists():
        log("could not build kernel_bench:\n" + text[-2000:])
        return None
    res = {}
    for s in scenes:
        log("kernel %s" % s)
        rc, text, _, _ = run([str(b.kernel), "-passes", str(passes), str(b.spd / (s + ".nff"))])
        for line in text.splitlines():
            if line.startswith("{"):
                res[s] = json.loads(line)
        if s not in res:
            log("kernel_bench failed on %s: %s" % (s, text[-500:]))
    return res


MESH_PY = r"""
import json, sys, time
import numpy as np
import whitted
n = 500                                   # the torus of mesh_bench.c: 1M faces, 500k vertices
u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 2 * n, endpoint=False), np.linspace(0, 2 * np.pi, n, endpoint=False))
r = 0.35 * (1 + 0.08 * np.sin(17 * u) * np.sin(11 * v))
V = np.stack([(1 + r * np.cos(v)) * np.cos(u), r * np.sin(v), (1 + r * np.cos(v)) * np.sin(u)], -1).reshape(-1, 3)
i, j = np.meshgrid(np.arange(2 * n), np.arange(n))
a, b = j * 2 * n + i, j * 2 * n + (i + 1) % (2 * n)
c, d = ((j + 1) % n) * 2 * n + i, ((j + 1) % n) * 2 * n + (i + 1) % (2 * n)
F = np.concatenate([np.stack([a, c, d], -1).reshape(-1, 3), np.stack([a, d, b], -1).reshape(-1, 3)])
times, times32 = [], []
V32, F32 = V.astype(np.float32), F.astype(np.uint32)
for k in range(int(sys.argv[1])):
    for arr, out in ((V, times), (V32, times32)):
        s = whitted.Scene.for_meshes((V, F))
        m = s.add_material(0.7)
        t0 = time.perf_counter()
        s.add_mesh(arr, F if arr is V else F32, material=m)
        out.append(time.perf_counter() - t0)
        del s
print(json.dumps({"faces": len(F), "add_mesh_s": sorted(times)[len(times) // 2],
                  "add_mesh_f32_s": sorted(times32)[len(times32) // 2]}))
"""


def measure_mesh(b, passes):
    """The mesh row: build/bench/mesh_bench (a 1M-triangle indexed torus,
    ours against Embree: bytes per triangle, build, single-ray speed) and
    Scene.add_mesh from Python on the same mesh (median wall seconds)."""
    tool = b.build / "bench" / "mesh_bench"
    if not tool.exists():
        log("mesh_bench not built")
        return None
    log("mesh row: mesh_bench (1M triangles)")
    rc, text, _, _ = run([str(tool), "-passes", str(max(3, min(passes, 7)))], timeout=3600)
    res = None
    for line in text.splitlines():
        if line.startswith("{"):
            res = json.loads(line)
    if res is None:
        log("mesh_bench failed: %s" % text[-500:])
        return None
    # The instance row: 1000 instances of a 100k-triangle mesh, and the
    # same through a group (rt_scene_add_group) of the mesh cut in 8.
    for key, extra in (("instances", []), ("group_instances", ["-group", "8"])):
        log("mesh row: mesh_bench -instances 1000 %s" % " ".join(extra))
        rc, text, _, _ = run([str(tool), "-instances", "1000", "-rays", "250000",
                              "-passes", str(max(3, min(passes, 7)))] + extra, timeout=3600)
        for line in text.splitlines():
            if line.startswith("{"):
                res[key] = json.loads(line)
        if key not in res:
            log("mesh_bench -instances failed: %s" % text[-500:])
    env = dict(os.environ, WHITTED_LIB=str(b.build / "libwhitted.so"),
               PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    p = subprocess.run([sys.executable, "-c", MESH_PY, "5"], capture_output=True, text=True, env=env,
                       timeout=1800)
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            res["python"] = json.loads(line)
    if "python" not in res:
        log("Python add_mesh timing failed: %s" % p.stderr[-500:])
    return res


PARSE_PY = r"""
import json, sys, time, whitted
path, passes = sys.argv[1], int(sys.argv[2])
times = []
for _ in range(passes):
    t0 = time.perf_counter()
    s = whitted.Scene.from_nff(path)
    times.append(time.perf_counter() - t0)
    del s
print(json.dumps({"from_nff_s": sorted(times)[len(times) // 2]}))
"""


def measure_parse(b, passes, tmp):
    """The parse row (issue 19): build/bench/parse_bench on its 1M-triangle
    height field, written to a temporary file: `cat` of it with a warm
    cache, `dd iflag=direct` (the disk itself), and ours from file to loaded
    scene, one thread and all cores (medians); then Python's
    Scene.from_nff on the same file (median wall seconds, with the
    import and block allocation; no build)."""
    tool = b.build / "bench" / "parse_bench"
    if not tool.exists():
        log("parse_bench not built")
        return None
    nff = os.path.join(tmp, "parse_bench_1m.nff")
    log("parse row: parse_bench (1M triangles, ~87 MB)")
    rc, text, _, _ = run([str(tool), "-passes", str(max(5, min(passes, 9))), "-keep", nff], timeout=3600)
    res = None
    for line in text.splitlines():
        if line.startswith("{"):
            res = json.loads(line)
    if res is None:
        log("parse_bench failed: %s" % text[-500:])
    else:
        env = dict(os.environ, WHITTED_LIB=str(b.build / "libwhitted.so"),
                   PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
        p = subprocess.run([sys.executable, "-c", PARSE_PY, nff, "5"], capture_output=True, text=True, env=env,
                           timeout=1800)
        for line in p.stdout.splitlines():
            if line.startswith("{"):
                res["python"] = json.loads(line)
        if "python" not in res:
            log("Python from_nff timing failed: %s" % p.stderr[-500:])
    if os.path.exists(nff):
        os.remove(nff)
    return res


def measure_call_cost(b, passes):
    """kernel_bench -call-cost: ns per call of a ray that misses a
    one-triangle scene (ours and Embree's), i.e. each API's fixed cost."""
    if not b.kernel.exists():
        return None
    log("kernel call cost")
    rc, text, _, _ = run([str(b.kernel), "-passes", str(passes), "-call-cost"])
    for line in text.splitlines():
        if line.startswith("{") and rc == 0:
            return json.loads(line).get("call_cost")
    log("kernel_bench -call-cost failed: %s" % text[-500:])
    return None


def measure_profile(b, scene_file):
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        return {"skipped": "valgrind not installed (apt-get install -y valgrind)"}
    out = b.tmp / "callgrind.out"
    nff = b.spd / "sizes" / scene_file
    log("callgrind on %s (takes a minute)" % scene_file)
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + str(out), str(b.cli), "render", str(nff),
           "--spd", "-q", "--threads", "1", "-o", str(b.tmp / "cg.png")]
    rc, text, _, _ = run(cmd, timeout=1800)
    if rc != 0:
        return {"skipped": "valgrind failed: " + text[-300:]}
    prof = {"command": " ".join(["valgrind", "--tool=callgrind", "build/whitted", "render",
                                 "scenes/spd/sizes/" + scene_file, "--spd", "-q", "--threads", "1"])}
    for mode in ("self", "inclusive"):
        rc, text, _, _ = run(["callgrind_annotate", "--inclusive=" + ("yes" if mode == "inclusive" else "no"), str(out)])
        rows = []
        for line in text.splitlines():
            m = re.match(r"\s*([\d,]+)\s+\(\s*([\d.]+)%\)\s+(\S.*)$", line)
            if m and "PROGRAM TOTALS" not in line:
                fn = m.group(3)
                fn = re.sub(r"\s*\[.*\]$", "", fn)
                lib = re.search(r"\[(.*)\]\s*$", m.group(3))
                rows.append({"ir": int(m.group(1).replace(",", "")), "pct": float(m.group(2)),
                             "fn": fn.split(":")[-1], "obj": Path(lib.group(1)).name if lib else ""})
        prof[mode] = rows[:24]
    return prof


# ------------------------------------------------------------------ report

def fmt(x, nd=3, unit=""):
    if x is None:
        return "—"
    if isinstance(x, float):
        if abs(x) >= 100:
            return "%.0f%s" % (x, unit)
        if abs(x) >= 10:
            return "%.1f%s" % (x, unit)
        return ("%." + str(nd) + "f%s") % (x, unit)
    return str(x) + unit


def ratio(a, b):
    return a / b if a and b else None


def tachyon_invalid(res):
    """Scenes whose Tachyon image is (nearly) all white."""
    out = []
    for s in res["scenes"]:
        t = res.get("renders", {}).get("tachyon", {}).get(s, {}).get("1")
        if t and t.get("white") is not None and t["white"] > 0.9:
            out.append(s)
    return out


def variant_section(A, res, scenes, rt):
    """The Tachyon-comparable copies (measure_variants): a table, and the
    per-scene ours/Tachyon ratios with each copy's ratio in place of its
    scene's (None when there is no copy)."""
    var = res.get("variants") or {}
    if not var:
        return None
    A("Tachyon-comparable copies: Tachyon draws every NFF light as a visible sphere of radius %g; a light "
      "closer than that to the eye hides the whole image. These scenes were also rendered, by both "
      "programs, 1 thread, from a copy with that light moved back along the same line to %g from the eye "
      "(nothing else changed):" % (TACHYON_LIGHT_RADIUS, TACHYON_MOVE_TO))
    A("")
    A("| scene | light moved | ours trace | Tachyon trace | ours/Tachyon | Tachyon white pixels | our shadow rays: original, copy |")
    A("|---|---|---:|---:|---:|---:|---:|")
    out = list(rt)
    ours = (res.get("renders") or {}).get("ours") or {}
    for s in sorted(var):
        v = var[s]
        o, ta = v.get("ours") or {}, v.get("tachyon") or {}
        original = (ours.get(s) or {}).get("1") or {}
        r = ratio(o.get("trace_s"), ta.get("trace_s"))
        if ta.get("white") is not None and ta["white"] > 0.9:
            r = None        # still white: no comparison
        A("| %s | %s | %s | %s | %s | %s | %s |" % (
            s, "; ".join("(%s) to (%s)" % (" ".join(a), " ".join(b)) for a, b in v["moved"]),
            fmt(o.get("trace_s")), fmt(ta.get("trace_s")), fmt(r, 2),
            fmt(ta.get("white"), 2) if ta.get("white") is not None else "—",
            "%s, %s" % (fmt(original.get("shadow_rays")), fmt(o.get("shadow_rays")))))
        if s in scenes:
            out[scenes.index(s)] = r
    A("")
    A("Geometric mean of ours/Tachyon with these copies in place of their scenes: **%s** (worst scene %s)."
      % (fmt(geomean(out), 2), fmt(max([x for x in out if x] or [None]), 2) if any(out) else "—"))
    A("")
    return out


def scene_notes(s, res):
    notes = []
    tach = res.get("renders", {}).get("tachyon", {}).get(s, {}).get("1")
    if tach and tach.get("white") is not None and tach["white"] > 0.9:
        notes.append("Tachyon image all white (camera inside a light's sphere): its time is not comparable")
    counts = (res.get("renders", {}).get("ours", {}).get(s, {}).get("1") or {}).get("counts", {})
    if counts.get("cones"):
        notes.append("Tachyon draws the %d cones as cylinders" % counts["cones"])
    return "; ".join(notes)


# Callers above the shading loop, left out of the inclusive profile table.
DRIVERS = {"(below main)", "main", "cmd_render", "__libc_start_main@@GLIBC_2.34", "wt_render_parallel",
           "worker", "start_thread", "clone3", "sample", "spd_tile"}


def budget_section(A, res, scenes):
    """Why the 10x-POV-Ray target is missed: the time it allows per scene
    against what tracing every ray at Embree's measured speed would take."""
    ours = (res.get("renders") or {}).get("ours") or {}
    pov = (res.get("renders") or {}).get("povray") or {}
    kern = res.get("kernel") or {}
    A("## Where the 10x POV-Ray target fails")
    A("")
    rows, skipped = [], []
    for s in scenes:
        o, po, k = (ours.get(s) or {}).get("1") or {}, (pov.get(s) or {}).get("1") or {}, kern.get(s)
        if not (o.get("trace_s") and po.get("trace_s") and k and k["primary"].get("embree_mrays")
                and k["shadow"].get("embree_mrays")):
            continue
        if k.get("cones") or k.get("user_polygons", k.get("polygons")):
            skipped.append(s)      # Embree runs our own cone test there: not its speed
            continue
        closest = sum(o.get(x) or 0 for x in ("eye_rays", "reflection_rays", "refraction_rays"))
        shadow = o.get("shadow_rays") or 0
        def at(key):
            if not (k["primary"].get(key) and k["shadow"].get(key)):
                return None
            return closest / (k["primary"][key] * 1e6) + shadow / (k["shadow"][key] * 1e6)
        # Our trace as CPU time where the CLI reports it, like Embree's
        # rates (thread CPU time): a render that lost its core for a while
        # is not charged for the other job's time.
        rows.append((s, po["trace_s"] / TARGET_POV, closest, shadow, at("embree_mrays"), at("embree8_mrays"),
                     o.get("trace_cpu_s") or o["trace_s"]))
    cc = res.get("call_cost") or {}
    call = None
    if cc.get("embree_intersect_ns") and cc.get("embree_occluded_ns"):
        call = (cc["embree_intersect_ns"], cc["embree_occluded_ns"])
    if not rows:
        A("Not measured: this needs POV-Ray and the Embree kernel bench in the same run.")
        A("")
        return
    A("The target allows a tenth of POV-Ray's trace time per scene. The SPD procedure fixes the rays (the "
      "counts below are ours, from `--stats`). *floor* is what tracing every one of them in full at Embree's "
      "single-ray speed from section 3 would take (closest-hit rays at its primary rate, shadow rays at its "
      "shadow rate), with no shading and no ray set-up: an estimate, as reflection and refraction rays are "
      "less coherent than the primary rays measured. A renderer gets below it only by not walking the tree "
      "for some rays: our eye-ray bundles skip eye rays that provably miss, and the shadow cache answers most "
      "blocked shadow rays with one leaf test (POV-Ray has a shadow cache too); that is why *our trace/floor* "
      "can be below 1. Scenes with cones (%s) are left out: Embree has no cone primitive, so its rate there "
      "is its traversal with our cone test. *our trace* is the CPU time of the render (`trace_cpu_ms`, the "
      "median of the runs of section 2), as Embree's rates are thread CPU time; `bench.py --floor-only` "
      "measures this table alone, with more runs and optionally a second build side by side." % (
          ", ".join(skipped) if skipped else "none here"))
    A("")
    if call:
        A("Embree's fixed cost per call, measured in this run on rays that miss a one-triangle scene "
          "(`kernel_bench -call-cost`), is %.1f ns for `rtcIntersect1` and %.1f ns for `rtcOccluded1` (ours: "
          "%s and %s ns for `rt_intersect` / `rt_occluded`). *walk only* takes it off the floor: the time of "
          "the tree walks alone, a bound no single-ray tracer goes below however thin its API." % (
              call[0], call[1], fmt(cc.get("ours_intersect_ns"), 1), fmt(cc.get("ours_occluded_ns"), 1)))
        A("")
    A("| scene | 10x budget (s) | closest-hit rays | shadow rays | floor at Embree single-ray speed (s) | "
      "floor/budget | walk only (s) | walk only/budget | floor at Embree 8-packet speed (s) | packet floor/budget "
      "| our trace, CPU (s) | our trace/floor |")
    A("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    over, over8, measured8, over_walk = 0, 0, 0, 0
    cols = {"floor": [], "walk": [], "packet": [], "trace": []}
    for s, budget, closest, shadow, emb, emb8, trace in rows:
        over += emb > budget
        walk = emb - (closest * call[0] + shadow * call[1]) * 1e-9 if call else None
        over_walk += walk is not None and walk > budget
        if emb8 is not None:
            measured8 += 1
            over8 += emb8 > budget
        for k, v in (("floor", ratio(emb, budget)), ("walk", ratio(walk, budget)),
                     ("packet", ratio(emb8, budget)), ("trace", ratio(trace, emb))):
            cols[k].append(v)
        A("| %s | %s | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            s, fmt(budget), closest, shadow, fmt(emb), fmt(ratio(emb, budget), 2), fmt(walk),
            fmt(ratio(walk, budget), 2), fmt(emb8), fmt(ratio(emb8, budget), 2), fmt(trace), fmt(ratio(trace, emb), 2)))
    # The target is a geometric mean, so the bounds are compared as one too
    # (None where a column was not measured for every scene).
    gm = {k: geomean(v) if v and all(x for x in v) else None for k, v in cols.items()}
    A("| **geometric mean** | | | | | %s | | %s | | %s | | %s |" % (
        fmt(gm["floor"], 2), fmt(gm["walk"], 2), fmt(gm["packet"], 2), fmt(gm["trace"], 2)))
    A("")
    if gm["floor"] and gm["packet"]:
        A("The target is a geometric mean, so compare the means: tracing the rays of these %d scenes through "
          "Embree's single-ray API, with shading and ray set-up free, would take %.2f times the budget in "
          "geometric mean (a ratio to POV-Ray of %.3f where the target is %.2f); through its 8-ray packet API "
          "%.2f times (%.3f)%s." % (len(rows), gm["floor"], gm["floor"] / TARGET_POV, 1 / TARGET_POV,
                                    gm["packet"], gm["packet"] / TARGET_POV,
                         "; the bare tree walks alone, %.2f times (%.3f)" % (gm["walk"], gm["walk"] / TARGET_POV)
                         if gm["walk"] else ""))
        A("")
    if call:
        A("Without Embree's call cost the walks alone still take longer than the budget on %d of the %d scenes."
          % (over_walk, len(rows)))
        A("")
    A("On %d of these %d scenes the floor is above the budget: a tracer as fast as Embree's single-ray kernels "
      "that walks the tree for every ray cannot meet the target there, whatever its shading costs; at "
      "Embree's 8-ray packet speed %d of %d are still above. Closing the gap needs fewer traversal steps per "
      "ray than a full walk each: more rays answered without one (caches, bundles, as above) or packet and "
      "stream traversal of coherent rays, whose gain section 3 bounds." % (over, len(rows), over8, measured8))
    under = [(s, trace / emb, trace / budget) for s, budget, _, _, emb, _, trace in rows if emb <= budget]
    if under:
        def span(xs):
            lo, hi = "%.2f" % min(xs), "%.2f" % max(xs)
            return lo if lo == hi else lo + "-" + hi
        A("")
        A("Where the floor is within the budget (%s), the target is in reach of a tracer at Embree's speed; "
          "there our trace takes %s times the floor and %s times the budget: the rest is our kernels' "
          "distance from Embree's (section 3) plus shading." % (
              ", ".join(u[0] for u in under), span([u[1] for u in under]), span([u[2] for u in under])))
    A("")


def mesh_section(A, m):
    A("## 3b. Mesh row: a 1M-triangle indexed mesh against Embree")
    A("")
    if not m:
        A("Not measured (mesh_bench could not be built or run, or `--no-mesh`).")
        A("")
        return
    A("`build/bench/mesh_bench` (`tools/bench/mesh_bench.c`): a bumpy torus of %d triangles and %d "
      "shared vertices given to `rt_scene_add_mesh` and to an Embree 3 triangle geometry "
      "(`rtcSetNewGeometryBuffer`, so both hold their own copy). Bytes: ours is `rt_scene_bytes`, the "
      "whole block the caller allocates before the tree exists (tree, leaf blocks and build scratch "
      "included); Embree's from its device memory-monitor callback, after `rtcCommitScene` and at the "
      "peak during it. Speed: one thread, single-ray `rt_intersect` / `rt_occluded` (public API, full "
      "`rt_hit`) against `rtcIntersect1` / `rtcOccluded1` on the same rays, median of alternating "
      "passes (CPU time of the thread)." % (m["triangles"], m["vertices"]))
    A("")
    A("| | whitted | Embree 3 | ratio |")
    A("|---|---|---|---|")
    if "embree_bytes_per_tri" in m:
        A("| bytes per triangle | %.1f (block) | %.1f (final), %.1f (peak) | %.2f of final |"
          % (m["ours_bytes_per_tri"], m["embree_bytes_per_tri"], m["embree_peak_per_tri"],
             m["ours_bytes_per_tri"] / m["embree_bytes_per_tri"]))
        A("| build (s, 1 thread) | %.3f | %.3f | %.2f |" % (m["ours_commit_s"], m["embree_build_s"],
                                                         m["embree_build_s"] / m["ours_commit_s"]))
        for k, label in (("eye_intersect", "eye rays, intersect"), ("eye_occluded", "eye rays, occluded (t < 1)"),
                         ("random_intersect", "random rays, intersect"),
                         ("random_occluded", "random segments, occluded")):
            r = m.get(k)
            if r:
                A("| %s (Mrays/s) | %.2f | %.2f | %.2f |" % (label, r["ours_mrays"], r["embree_mrays"], r["ratio"]))
    else:
        A("| bytes per triangle | %.1f | not measured | |" % m["ours_bytes_per_tri"])
    A("| C `rt_scene_add_mesh` (s) | %.4f | | |" % m["ours_add_s"])
    py = m.get("python")
    if py:
        A("| Python `Scene.add_mesh` (s, float64 / float32 input) | %.3f / %.3f | | |"
          % (py["add_mesh_s"], py["add_mesh_f32_s"]))
    A("")
    A("Ratio: Embree's time over ours for speed (above 1: we are faster), ours over Embree's for bytes "
      "(below 1: we use less).")
    A("")
    for key, title in (("instances", "1000 instances of one mesh"),
                       ("group_instances", "1000 instances of a group of 8 meshes (the same triangles cut in 8)")):
        r = m.get(key)
        if not r:
            continue
        A("**%s** (`mesh_bench -instances 1000%s`: a %d-triangle torus placed on a grid, rotated, "
          "scaled unevenly, every third mirrored; Embree: instances of a scene holding the mesh):"
          % (title, " -group 8" if key == "group_instances" else "", r["triangles"]))
        A("")
        A("| | whitted | Embree 3 | ratio |")
        A("|---|---|---|---|")
        if "embree_bytes" in r:
            A("| bytes, 1 instance / 1000 | %d / %d | %d / %d | |"
              % (r["ours_bytes_1"], r["ours_bytes"], r["embree_bytes_1"], r["embree_bytes"]))
            A("| bytes per instance | %.1f | %.1f | %.2f |" % (r["ours_bytes_per_instance"],
                                                          r["embree_bytes_per_instance"],
                                                          r["ours_bytes_per_instance"] / r["embree_bytes_per_instance"]))
            for k, label in (("eye_intersect", "eye rays, intersect"), ("eye_occluded", "eye rays, occluded (t < 1)"),
                             ("random_intersect", "random rays, intersect"),
                             ("random_occluded", "random segments, occluded")):
                q = r.get(k)
                if q:
                    A("| %s (Mrays/s) | %.2f | %.2f | %.2f |" % (label, q["ours_mrays"], q["embree_mrays"], q["ratio"]))
        else:
            A("| bytes per instance | %.1f | not measured | |" % r["ours_bytes_per_instance"])
        A("")


def parse_section(A, p):
    A("## 3c. Parse row: a 1M-triangle NFF file against `cat` and the disk")
    A("")
    if not p:
        A("Not measured (parse_bench could not be built or run, or `--no-parse`).")
        A("")
        return
    A("`build/bench/parse_bench` (`tools/bench/parse_bench.c`) writes a height field of %s triangles "
      "as `p 3` with `%%.6f` vertices (%.1f MB, like `tools/bench/gen_terrain.py`) and reads it from file "
      "to loaded scene the CLI's way (`wt_map_file`, `rt_nff_capacity_bound`, `rt_load_nff_counted`; no "
      "build), beside `cat FILE > /dev/null` with the file in the page cache and `dd if=FILE of=/dev/null "
      "bs=1M iflag=direct`, which reads it from the disk past the cache. Medians of %d passes; ours in CPU "
      "time (of the thread) and wall time; cat in wall and CPU time, dd in wall time (both stretch with the "
      "machine's load, given at the top). Then the CLI's way on all cores (`wt_nff_read_parallel`: the "
      "pieces read on threads, `rt_load_nff_pieces`; docs/nff.md, \"Reading in pieces\"), warm and "
      "cold, and `cat` cold: the file's pages dropped from the page cache first (`posix_fadvise` "
      "DONTNEED, no root needed), so that it comes from the disk (on a virtual machine, maybe from the "
      "host's cache). The issue's bar: ours no slower than the disk gives the file to `cat`."
      % ("{:,}".format(p["triangles"]), p["bytes"] / 1e6, p["passes"]))
    A("")
    A("| way | seconds | MB/s | vs `cat` (warm) | vs disk (direct) |")
    A("|---|---:|---:|---:|---:|")
    mb = p["bytes"] / 1e6
    cat, direct = p.get("cat_wall_s"), p.get("direct_s")

    def row(name, t):
        if t is None:
            A("| %s | - | - | - | - |" % name)
            return
        A("| %s | %.3f | %.0f | %s | %s |" % (name, t, mb / t, "%.2fx" % (t / cat) if cat else "-",
                                            "%.2fx" % (t / direct) if direct else "-"))
    row("`cat` of the file, warm page cache (wall)", cat)
    row("`cat` of the file, warm page cache (its CPU time)", p.get("cat_cpu_s"))
    row("`dd iflag=direct`, the disk (wall)", direct)
    row("`cat` of the file, cold: its pages dropped first (posix_fadvise DONTNEED; wall)", p.get("cold_cat_wall_s"))
    row("ours, one thread (CPU)", p.get("ours_cpu_s"))
    row("ours, one thread (wall)", p.get("ours_wall_s"))
    if p.get("par_wall_s") is not None:
        row("ours, %d threads, read in pieces (wall)" % p["threads"], p.get("par_wall_s"))
        row("ours, %d threads, read in pieces (CPU of all threads)" % p["threads"], p.get("par_cpu_s"))
        row("ours, %d threads, cold (wall)" % p["threads"], p.get("cold_par_wall_s"))
        if p.get("par_load_thread_cpu_s") is not None:
            lt = p["par_load_thread_cpu_s"]
            row("ours, %d threads: the loading thread's CPU (the others': %.3f s); the larger bounds an idle "
                "machine's wall time" % (p["threads"], p["par_cpu_s"] - lt), lt)
    row("Python `Scene.from_nff` (wall)", (p.get("python") or {}).get("from_nff_s"))
    row("the way before, with today's reader: `wt_read_file` + `rt_nff_capacity` + `rt_load_nff_counted` (CPU)",
        p["read_cpu_s"] + p["capacity_cpu_s"] + p["load_counted_cpu_s"])
    A("")
    A("Steps alone (CPU): mapping %.3f s (reading into memory, as before: %.3f s), the capacity scan "
      "%.3f s (the counting pass that reads every number: %.3f s), the load %.3f s."
      % (p["map_cpu_s"], p["read_cpu_s"], p["bound_cpu_s"], p["capacity_cpu_s"], p["load_counted_cpu_s"]))
    A("")


def write_report(res, md_path, png_path):
    renders = res.get("renders", {})
    scenes = res["scenes"]
    threads = res["threads"]
    tall = str(max(threads))
    peers = res["peers"]
    ours = renders.get("ours", {})
    L = []
    A = L.append
    A("# Benchmarks")
    A("")
    A("Generated by `make bench` (`tools/bench/bench.py`, `tools/bench/kernel_bench.c`); "
      "do not edit by hand — rerun it, or `python3 tools/bench/bench.py --report-only` to redo this page "
      "from the saved `%s`." % res.get("json_name", "bench.json"))
    A("")
    m = res["machine"]
    A("- Date: %s; commit %s." % (m["date"], m["commit"]))
    A("- Machine: %s, %s cores, Linux %s. **The machine was shared**: other people were compiling on "
      "the same 2 cores during the run (load average %s at the start, %s at the end), so single numbers "
      "are noisy; every figure is the median of %d runs (kernel: %d passes), taken round-robin over all "
      "tools and scenes so that load changes hit every tool alike. `spread` is the slowest run over the "
      "fastest." % (m["cpu"], m["cores"], m["kernel"], res.get("load_start", "?"), res.get("load_end", "?"),
                    res["runs"], res.get("kernel_passes", 5)))
    v = res.get("versions", {})
    A("- Peers: Tachyon %s, POV-Ray %s, Embree %s (Debian packages `tachyon`, `povray`, `libembree-dev`)."
      % (v.get("tachyon") or "—", v.get("povray") or "—", v.get("libembree-dev") or "—"))
    for k, why in peers.items():
        if why:
            A("- **%s skipped**: %s." % (k, why))
    A("- Settings: 512x512, SPD procedure for us (`whitted render X --spd -q --stats --threads N`: "
      "513x513 corner rays, ray tree depth 5 counting the eye ray); Tachyon `-raydepth 5 -numthreads N "
      "-res 512 512`; POV-Ray `+W512 +H512 -A -D +WTN` on `scenes/spd-pov/*.pov` through a "
      "wrapper that sets `global_settings { max_trace_level 5 }` (the .pov files set none and POV-Ray has "
      "no command-line switch for it; its statistics confirm `Max Level: n/5`). `-GA` is not passed: it "
      "turns off the statistics stream that holds POV-Ray's parse and trace times.")
    A("- Times: *trace* is each program's own report (ours: `trace_ms`; Tachyon: `Ray Tracing Time`; "
      "POV-Ray: `Trace Time`); *pre* is parsing plus acceleration build (ours: `preprocessing_ms`; Tachyon: "
      "parse + preprocessing; POV-Ray: parse + bounding). *wall* is the whole process as seen by the "
      "script, including start-up and image writing (POV-Ray spends about 0.7 s starting up).")
    A("- Ratios are **our time / their time**: below 1 we are faster; 0.1 = 10x faster.")
    A("- Scenes of 1e3 to 1e6 (or 1e7) primitives, build time, trace speed and bytes per primitive against "
      "Embree, the parallel build, refit against rebuild, and the whole-process times of our CLI, Tachyon "
      "and POV-Ray on the same generated scenes: [scaling.md](scaling.md) "
      "(`python3 tools/bench/scale.py`, after `make bench-tools`).")
    A("- All-thread rows suffer most from the sharing: with %s cores and other jobs running, the threads "
      "of one render rarely get a core each, so a speed-up below the core count (even below 1) says more "
      "about the machine's load than about the renderer." % res["machine"]["cores"])
    for f in res.get("failures") or []:
        A("- **Failed run** (left out of the tables): %s" % f)
    A("")

    # -- 1. ours
    A("## 1. whitted on the SPD scenes")
    A("")
    A("| scene | primitives | scene bytes | bytes/prim | pre (s) | trace 1T (s) | trace %sT (s) | %sT speed-up | wall 1T (s) | spread 1T |"
      % (tall, tall))
    A("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for s in scenes:
        o1, on = ours.get(s, {}).get("1"), ours.get(s, {}).get(tall)
        if not o1:
            A("| %s | failed |" % s)
            continue
        bpp = o1["scene_bytes"] / o1["primitives"] if o1.get("scene_bytes") and o1.get("primitives") else None
        A("| %s | %d | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            s, o1["primitives"], o1["scene_bytes"], fmt(bpp, 1), fmt(o1["pre_s"]), fmt(o1["trace_s"]),
            fmt(on["trace_s"]) if on else "—", fmt(ratio(o1["trace_s"], on["trace_s"]) if on else None, 2),
            fmt(o1["wall_s"]), fmt(o1.get("spread"), 2)))
    A("")
    A("Bytes per primitive is `scene_bytes` (from `rt_scene_counts`: the whole caller block in use — "
      "primitives, materials, lights, BVH nodes and references) over the primitive count.")
    A("")

    # -- 2. peers
    A("## 2. Against Tachyon and POV-Ray")
    A("")
    verdicts = []
    for t in threads:
        ts = str(t)
        A("### %d thread%s" % (t, "" if t == 1 else "s (all cores)"))
        A("")
        A("| scene | ours trace | Tachyon trace | ours/Tachyon | POV-Ray trace | ours/POV-Ray | ours wall | Tachyon wall | POV-Ray wall | wall ours/Tachyon | wall ours/POV | notes |")
        A("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        rt, rp, wt, wp = [], [], [], []
        for s in scenes:
            o = ours.get(s, {}).get(ts) or {}
            ta = renders.get("tachyon", {}).get(s, {}).get(ts) or {}
            po = renders.get("povray", {}).get(s, {}).get(ts) or {}
            a, b_ = ratio(o.get("trace_s"), ta.get("trace_s")), ratio(o.get("trace_s"), po.get("trace_s"))
            c, d = ratio(o.get("wall_s"), ta.get("wall_s")), ratio(o.get("wall_s"), po.get("wall_s"))
            rt.append(a); rp.append(b_); wt.append(c); wp.append(d)
            A("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                s, fmt(o.get("trace_s")), fmt(ta.get("trace_s")), fmt(a, 2), fmt(po.get("trace_s")), fmt(b_, 2),
                fmt(o.get("wall_s")), fmt(ta.get("wall_s")), fmt(po.get("wall_s")), fmt(c, 2), fmt(d, 2),
                scene_notes(s, res)))
        A("| **geometric mean** | | | **%s** | | **%s** | | | | %s | %s | |" % (
            fmt(geomean(rt), 2), fmt(geomean(rp), 2), fmt(geomean(wt), 2), fmt(geomean(wp), 2)))
        bad = tachyon_invalid(res)
        if bad:
            keep = [i for i, s in enumerate(scenes) if s not in bad]
            A("| geometric mean without %s (Tachyon image invalid) | | | %s | | | | | | %s | | |" % (
                ", ".join(bad), fmt(geomean([rt[i] for i in keep]), 2), fmt(geomean([wt[i] for i in keep]), 2)))
        A("")
        if t == 1:
            rt_comparable = variant_section(A, res, scenes, rt)
            # Process CPU time: what the shared machine disturbs least.
            A("Process CPU time (user + system of the whole process from `wait4`, single thread: includes "
              "start-up, parsing and image writing, excludes time spent waiting for a core):")
            A("")
            A("| scene | ours CPU (s) | Tachyon CPU (s) | ours/Tachyon | POV-Ray CPU (s) | ours/POV-Ray |")
            A("|---|---:|---:|---:|---:|---:|")
            ct, cp = [], []
            for s in scenes:
                o = ours.get(s, {}).get(ts) or {}
                ta = renders.get("tachyon", {}).get(s, {}).get(ts) or {}
                po = renders.get("povray", {}).get(s, {}).get(ts) or {}
                a, b_ = ratio(o.get("cpu_s"), ta.get("cpu_s")), ratio(o.get("cpu_s"), po.get("cpu_s"))
                ct.append(a); cp.append(b_)
                A("| %s | %s | %s | %s | %s | %s |" % (s, fmt(o.get("cpu_s")), fmt(ta.get("cpu_s")), fmt(a, 2),
                                                      fmt(po.get("cpu_s")), fmt(b_, 2)))
            A("| **geometric mean** | | | **%s** | | **%s** |" % (fmt(geomean(ct), 2), fmt(geomean(cp), 2)))
            A("")
            verdicts.append(("trace time vs POV-Ray, 1 thread, geometric mean", geomean(rp), 1 / TARGET_POV))
            verdicts.append(("trace time vs POV-Ray, 1 thread, every scene (worst)",
                             max([x for x in rp if x] or [None]) if any(rp) else None, 1.0))
            verdicts.append(("trace time vs Tachyon, 1 thread, geometric mean", geomean(rt), 1 / TARGET_TACHYON))
            verdicts.append(("trace time vs Tachyon, 1 thread, every scene (worst)",
                             max([x for x in rt if x] or [None]) if any(rt) else None, 1.0))
            bad = tachyon_invalid(res)
            if bad:
                keep = [i for i, s in enumerate(scenes) if s not in bad and rt[i]]
                verdicts.append(("trace time vs Tachyon, 1 thread, geometric mean without %s" % ", ".join(bad),
                                 geomean([rt[i] for i in keep]), 1 / TARGET_TACHYON))
                verdicts.append(("trace time vs Tachyon, 1 thread, every scene but %s (worst)" % ", ".join(bad),
                                 max([rt[i] for i in keep]) if keep else None, 1.0))
            if rt_comparable:
                names = ", ".join(sorted(res.get("variants", {})))
                verdicts.append(("trace time vs Tachyon, 1 thread, geometric mean, %s on the Tachyon-comparable copy"
                                 % names, geomean(rt_comparable), 1 / TARGET_TACHYON))
                verdicts.append(("trace time vs Tachyon, 1 thread, every scene, %s on the Tachyon-comparable copy "
                                 "(worst)" % names, max([x for x in rt_comparable if x] or [None]), 1.0))
            verdicts.append(("process CPU vs POV-Ray, 1 thread, geometric mean", geomean(cp), 1 / TARGET_POV))
            verdicts.append(("process CPU vs Tachyon, 1 thread, geometric mean", geomean(ct), 1 / TARGET_TACHYON))
    A("What the peers render differs from ours, so these are comparisons of programs doing *about* the "
      "same work, not of identical images: Tachyon draws each NFF light as a visible sphere (in gears the "
      "camera sits inside one and its whole image is white, so that row says little), frames the view "
      "wider than the SPD camera, and draws NFF cones as cylinders; it shoots 512x512 pixel-centre rays "
      "where we shoot 513x513 corners. POV-Ray traces the converted .pov scenes with its own "
      "shading and adaptive ray-tree cut-off (`adc_bailout`), and its shadow cache.")
    A("")

    # -- 3. kernel
    kern = res.get("kernel") or {}
    A("## 3. Kernel throughput against Embree (single ray, single thread)")
    A("")
    if not kern:
        A("Not measured (kernel_bench could not be built or run).")
    else:
        A("`build/bench/kernel_bench`: 512x512 pixel-centre primary rays (`rt_camera_ray`), then from "
          "each primary hit one shadow ray to each point light its surface faces, the origin moved 1e-4 "
          "(relative) along the geometric normal. The same ray arrays go to `rt_intersect` / "
          "`rt_occluded` (public API: validates each ray, fills the full `rt_hit`), to the internal "
          "`rti_bvh_closest` / `rti_bvh_any` (\"core\": the bare traversal) and to Embree's `rtcIntersect1` / "
          "`rtcOccluded1` (device `threads=1`, default scene flags and build quality). Median of %d passes. "
          "*agree* is the fraction of rays on which both say hit or both say miss; *t agree* the fraction "
          "of common hits whose distance matches to 1e-3 (relative)." % res.get("kernel_passes", 5))
        A("")
        A("| scene | like for like | rays | ours API (Mrays/s) | ours core | Embree | ours/Embree (API) | agree | t agree |")
        A("|---|---|---:|---:|---:|---:|---:|---:|---:|")
        rp_, rs_ = [], []
        worst = {"primary": None, "shadow": None}   # (ratio, scene) over like-for-like rows
        for kind in ("primary", "shadow"):
            for s in scenes:
                k = kern.get(s)
                if not k:
                    continue
                d = k[kind]
                # Star polygons go to Embree as their fan triangles (like for
                # like); only point-in-polygon polygons are user geometry.
                users = k.get("user_polygons", k["polygons"])
                lfl = "yes" if not (k["cones"] or users) else \
                    "no: %s as user geometry" % " and ".join(
                        x for x, n in (("%d cones" % k["cones"], k["cones"]), ("%d polygons" % users, users)) if n)
                r = ratio(d.get("ours_api_mrays"), d.get("embree_mrays"))
                (rp_ if kind == "primary" else rs_).append(r)
                if r is not None and lfl == "yes" and (worst[kind] is None or r < worst[kind][0]):
                    worst[kind] = (r, s)
                A("| %s %s | %s | %d | %s | %s | %s | %s | %s | %s |" % (
                    s, kind, lfl, d["rays"], fmt(d["ours_api_mrays"], 2), fmt(d["ours_core_mrays"], 2),
                    fmt(d.get("embree_mrays"), 2), fmt(r, 2),
                    "%.4f" % d["agree"] if "agree" in d else "—",
                    "%.4f" % d["t_agree"] if kind == "primary" and "t_agree" in d else "—"))
        A("| **geometric mean, primary** | | | | | | **%s** | | |" % fmt(geomean(rp_), 2))
        A("| **geometric mean, shadow** | | | | | | **%s** | | |" % fmt(geomean(rs_), 2))
        A("")
        A("Like for like: triangles go to Embree as `RTC_GEOMETRY_TYPE_TRIANGLE` and spheres as "
          "`RTC_GEOMETRY_TYPE_SPHERE_POINT`, both tested by Embree's own code; a star polygon (gears' faces: one "
          "primitive for us, its wedge found by search) goes to Embree as the fan of triangles it stands for. "
          "Cones (rings, tree) and the polygons kept for the point-in-polygon test (where the loader keeps any) have "
          "no Embree primitive: they are user geometry whose callbacks "
          "call our `rti_cone_intersect` / `rti_polygon_intersect`, so those rows measure Embree's traversal with "
          "our primitive tests (plus a per-call `ray_ctx_init`). Embree's BVH build is not timed.")
        packet_rows = [(s, kind, kern[s][kind]) for kind in ("primary", "shadow") for s in scenes
                       if kern.get(s) and kern[s][kind].get("embree8_mrays")]
        if packet_rows:
            A("")
            A("Context, not a target: Embree's 8-ray packets (`rtcIntersect8` / `rtcOccluded8`) on the same rays in "
              "the most coherent grouping a renderer could make (primary rays in 4x2 pixel blocks, shadow rays in "
              "runs of 8 aimed at the same light, in pixel order), as a measure of what packet tracing would give "
              "over single rays. Only where Embree tests every primitive itself: our user-geometry callbacks "
              "take one ray at a time.")
            A("")
            A("| scene | Embree single (Mrays/s) | Embree 8-packets | packets/single | ours core/Embree 8-packets | agree |")
            A("|---|---:|---:|---:|---:|---:|")
            gain = []
            for s_, kind, d in packet_rows:
                g = ratio(d["embree8_mrays"], d.get("embree_mrays"))
                gain.append(g)
                A("| %s %s | %s | %s | %s | %s | %.4f |" % (
                    s_, kind, fmt(d.get("embree_mrays"), 2), fmt(d["embree8_mrays"], 2), fmt(g, 2),
                    fmt(ratio(d.get("ours_core_mrays"), d["embree8_mrays"]), 2), d.get("agree8", 0)))
            A("| **geometric mean** | | | **%s** | | |" % fmt(geomean(gain), 2))
        verdicts.append(("kernel throughput vs Embree, primary, geometric mean (ours/Embree)", geomean(rp_), TARGET_EMBREE))
        verdicts.append(("kernel throughput vs Embree, shadow, geometric mean (ours/Embree)", geomean(rs_), TARGET_EMBREE))
        for kind in ("primary", "shadow"):
            if worst[kind]:
                verdicts.append(("kernel throughput vs Embree, %s, every like-for-like scene (worst: %s)"
                                 % (kind, worst[kind][1]), worst[kind][0], TARGET_EMBREE))
    A("")

    # -- targets
    A("## Targets (issue 4)")
    A("")
    A("| target | measured | goal | met |")
    A("|---|---:|---:|---|")
    for name, val, goal in verdicts:
        if "Embree" in name:
            met = None if val is None else val >= goal
            A("| %s | %s | ≥ %s | %s |" % (name, fmt(val, 2), fmt(goal, 2), "—" if met is None else ("yes" if met else "**no**")))
        else:
            met = None if val is None else val <= goal
            A("| %s | %s | ≤ %s | %s |" % (name, fmt(val, 2), fmt(goal, 2), "—" if met is None else ("yes" if met else "**no**")))
    A("")

    budget_section(A, res, scenes)

    # -- 3b. mesh row
    mesh_section(A, res.get("mesh"))

    # -- 3c. parse row
    parse_section(A, res.get("parse"))

    # -- 4. scaling
    sc = res.get("scaling") or {}
    A("## 4. Scaling with scene size (ours, 1 thread)")
    A("")
    A("SPD sizes 1-3 (`scenes/spd/sizes/`) and the standard size; median of %d runs. With a "
      "BVH the cost per ray should grow about like log(primitives), so trace time should grow far "
      "slower than the primitive count (the chart plots both on log axes). Trace time also depends on "
      "how much of the image the objects cover and on how many reflection rays they spawn, so it is not "
      "a pure function of the count." % res["runs"])
    A("")
    A("| scene | size | primitives | trace (s) | pre (s) | process CPU (s) | rays traced | µs per ray |")
    A("|---|---|---:|---:|---:|---:|---:|---:|")
    for s in scenes:
        for r in sc.get(s, []):
            nrays = r.get("rays") or 0
            A("| %s | %s | %d | %s | %s | %s | %d | %s |" % (
                s, r["size"], r["primitives"], fmt(r["trace_s"]), fmt(r["pre_s"]), fmt(r.get("cpu_s")), nrays,
                fmt(r["trace_s"] / nrays * 1e6 if r.get("trace_s") and nrays else None, 2)))
    A("")
    A("(*rays traced*: eye, reflection, refraction and shadow rays from `--stats`; µs per ray is trace "
      "time over them, so it factors out how much ray work each size spawns.)")
    A("")

    # -- 5. profile
    prof = res.get("profile")
    A("## 5. Profile")
    A("")
    if not prof:
        A("Not run (`--no-profile`).")
        A("")
    elif "skipped" in prof:
        A("Skipped: %s." % prof["skipped"])
        A("")
    else:
        A("`%s` (instructions, Ir). Top functions by self cost:" % prof["command"])
        A("")
        A("| function | object | Ir (self) | % |")
        A("|---|---|---:|---:|")
        for r in prof["self"][:14]:
            A("| `%s` | %s | %s | %.2f |" % (r["fn"], r["obj"], format(r["ir"], ","), r["pct"]))
        A("")
        A("Inclusive (what each call costs with its callees), kernel part:")
        A("")
        A("| function | Ir (inclusive) | % |")
        A("|---|---:|---:|")
        for r in prof["inclusive"]:
            if r["fn"] in DRIVERS or r["fn"].startswith("0x") or r["fn"].startswith("rt_render_tile"):
                continue
            A("| `%s` | %s | %.2f |" % (r["fn"], format(r["ir"], ","), r["pct"]))
        A("")
        libm = [r for r in prof["self"] if r["fn"] in ("fminf", "fmaxf")]
        if libm:
            A("Note for the kernels: `fminf` / `fmaxf` are **calls into libm** (%.1f%% of all instructions "
              "here, before counting the call overhead): without `-ffinite-math-only` GCC cannot turn them "
              "into `minss`/`maxss`, because those differ from fmin on NaN. The slab test in `box_hit` "
              "(src/bvh.c) uses six of them per box; plain `a < b ? a : b` compiles to one instruction."
              % sum(r["pct"] for r in libm))
            A("")
    A("![benchmarks](%s)" % Path(png_path).name)
    A("")
    A("How to run: `make B=build-bench bench` (about 4 minutes on 2 cores, plus a minute for the profile; `BENCH_ARGS='--runs 5'`, "
      "`--no-profile`, `--no-install`, `--scenes balls,tetra` are accepted). It is not part of `make test` "
      "or CI.")
    A("")
    Path(md_path).write_text("\n".join(L))


def print_summary(md_text):
    """The single-thread comparison, the kernel table and the targets, on
    stdout (the whole report is in the .md)."""
    keep, out = False, []
    for line in md_text.splitlines():
        if line.startswith("### 1 thread") or line.startswith("## 3.") or line.startswith("## Targets"):
            keep = True
        elif line.startswith("### ") or line.startswith("## "):
            keep = False
        if keep and (line.startswith("|") or line.startswith("#")):
            out.append(line)
    print("\n".join(out))


def ensure_matplotlib(allow_install):
    try:
        import matplotlib  # noqa: F401
        return True
    except ImportError:
        pass
    if not allow_install:
        return False
    log("installing matplotlib with pip")
    for extra in ([], ["--user"], ["--break-system-packages"]):
        p = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "matplotlib"] + extra)
        if p.returncode == 0:
            break
    try:
        import matplotlib  # noqa: F401
        return True
    except ImportError:
        return False


def mark_invalid(ax, bars, scenes, bad):
    """Hatches the bars of scenes whose peer image is invalid."""
    for j, s in enumerate(scenes):
        if s in bad:
            bars.patches[j].set_hatch("//")
            bars.patches[j].set_alpha(0.45)
            ax.annotate("invalid\n(white)", (bars.patches[j].get_x() + bars.patches[j].get_width() / 2,
                                             bars.patches[j].get_height()),
                        ha="center", va="bottom", fontsize=7)


def write_chart(res, png_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenes = res["scenes"]
    renders = res.get("renders", {})
    bad = tachyon_invalid(res)
    fig, ax = plt.subplots(2, 2, figsize=(13, 9.5))
    fig.suptitle("whitted benchmarks, %s (%s, %s cores, shared machine; medians of %d runs)"
                 % (res["machine"]["date"], res["machine"]["cpu"], res["machine"]["cores"], res["runs"]),
                 fontsize=10)

    # (a) single-thread trace times.
    a = ax[0][0]
    tools = [("ours", "whitted"), ("tachyon", "Tachyon"), ("povray", "POV-Ray 3.7")]
    w = 0.27
    for i, (key, label) in enumerate(tools):
        vals = [((renders.get(key, {}).get(s, {}).get("1") or {}).get("trace_s") or 0) for s in scenes]
        if any(vals):
            bars = a.bar([j + (i - 1) * w for j in range(len(scenes))], vals, w, label=label)
            if key == "tachyon":
                mark_invalid(a, bars, scenes, bad)
    a.set_xticks(range(len(scenes)))
    a.set_xticklabels(scenes)
    a.set_yscale("log")
    a.set_ylabel("trace time, 1 thread (s, log)")
    a.set_title("Trace time at 512x512, depth 5 (lower is better)", fontsize=10)
    a.legend(fontsize=8)

    # (b) ratios against targets.
    a = ax[0][1]
    for i, (key, label, goal) in enumerate([("tachyon", "ours / Tachyon", 1 / TARGET_TACHYON),
                                            ("povray", "ours / POV-Ray", 1 / TARGET_POV)]):
        vals = []
        for s in scenes:
            o = (renders.get("ours", {}).get(s, {}).get("1") or {}).get("trace_s")
            t = (renders.get(key, {}).get(s, {}).get("1") or {}).get("trace_s")
            vals.append(o / t if o and t else 0)
        if any(vals):
            bars = a.bar([j + (i - 0.5) * 0.4 for j in range(len(scenes))], vals, 0.4, label=label)
            if key == "tachyon":
                mark_invalid(a, bars, scenes, bad)
                # The Tachyon-comparable copies (measure_variants), as points.
                var = res.get("variants") or {}
                pts = [(scenes.index(v), ratio((var[v].get("ours") or {}).get("trace_s"),
                                               (var[v].get("tachyon") or {}).get("trace_s")))
                       for v in var if v in scenes]
                pts = [(j, r) for j, r in pts if r]
                if pts:
                    a.plot([j - 0.2 for j, _ in pts], [r for _, r in pts], "kD", markersize=6,
                           label="ours / Tachyon, comparable copy")
            a.axhline(goal, color=bars.patches[0].get_facecolor(), linestyle="--", linewidth=1,
                      label="target %s" % ("1/%g" % (1 / goal)))
    a.axhline(1.0, color="black", linewidth=0.8)
    a.set_xticks(range(len(scenes)))
    a.set_xticklabels(scenes)
    a.set_yscale("log")
    a.set_ylabel("our trace time / theirs (log; < 1 = we are faster)")
    a.set_title("Single-thread trace-time ratio (target: at or below the dashed lines)", fontsize=10)
    a.legend(fontsize=8)

    # (c) kernel throughput.
    a = ax[1][0]
    kern = res.get("kernel") or {}
    ks = [s for s in scenes if s in kern]
    if ks:
        series = [("primary", "ours_api_mrays", "ours primary"), ("primary", "embree_mrays", "Embree primary"),
                  ("shadow", "ours_api_mrays", "ours shadow"), ("shadow", "embree_mrays", "Embree shadow")]
        w = 0.2
        for i, (kind, field, label) in enumerate(series):
            vals = [kern[s][kind].get(field) or 0 for s in ks]
            if any(vals):
                a.bar([j + (i - 1.5) * w for j in range(len(ks))], vals, w, label=label)
        a.set_xticks(range(len(ks)))
        a.set_xticklabels(ks)
        a.legend(fontsize=8)
    a.set_ylabel("million rays / s, 1 thread")
    a.set_title("Kernel throughput: rt_intersect / rt_occluded vs rtcIntersect1 / rtcOccluded1", fontsize=10)

    # (d) scaling.
    a = ax[1][1]
    sc = res.get("scaling") or {}
    for s in scenes:
        pts = [(r["primitives"], r["trace_s"]) for r in sc.get(s, []) if r.get("trace_s")]
        if pts:
            pts.sort()
            a.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=s)
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("primitives (log)")
    a.set_ylabel("trace time, 1 thread (s, log)")
    a.set_title("Scaling: SPD sizes 1, 2, 3 and standard", fontsize=10)
    if sc:
        a.legend(fontsize=8)
    a.grid(True, which="both", alpha=0.3)

    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(png_path, dpi=90)


# ------------------------------------------------------------------ floor only

FLOOR_SCENES = ["balls", "gears", "mount", "teapot", "tetra"]   # no cones: Embree's own primitives


def floor_only(args):
    """The SPD floor alone (issue 19: our trace within 1.2x of it, in
    geometric mean): in each of --runs rounds, per scene, kernel_bench
    (Embree's single-ray rates, median of --kernel-passes passes of thread
    CPU time) and then our CLI's 1-thread render of each build given
    (--build-dir, and --baseline-build side by side), so that a change of
    load hits every figure alike.  Medians over the rounds; spread is the
    slowest round over the fastest.  Writes build/bench/floor.json and
    floor.md and prints the table."""
    builds = [("ours", (REPO / args.build_dir).resolve())]
    if args.baseline_build:
        builds.append(("baseline", Path(args.baseline_build).resolve()))
    scenes = [s for s in args.scenes.split(",") if s in FLOOR_SCENES] if args.scenes != ",".join(SCENES) \
        else FLOOR_SCENES
    spd = (Path(args.scenes_dir).resolve() if args.scenes_dir else (REPO / "scenes").resolve()) / "spd"
    kernel = builds[0][1] / "bench" / "kernel_bench"
    if not kernel.exists():
        rc, text, _, _ = run(args.make.split() + ["B=" + args.build_dir, "bench-tools"], cwd=str(REPO))
        if rc != 0 or not kernel.exists():
            sys.exit("bench: could not build kernel_bench (needs libembree-dev):\n" + text[-2000:])
    raw = {}
    load0 = loadavg()
    with tempfile.TemporaryDirectory(prefix="whitted-floor-") as tmp:
        for i in range(args.runs):
            for s in scenes:
                nff = spd / (s + ".nff")
                log("floor round %d/%d %s" % (i + 1, args.runs, s))
                rc, text, _, _ = run([str(kernel), "-passes", str(args.kernel_passes), str(nff)])
                k = next((json.loads(l) for l in text.splitlines() if l.startswith("{")), None)
                if rc != 0 or not k or not k.get("embree"):
                    sys.exit("bench: kernel_bench failed on %s: %s" % (s, text[-500:]))
                raw.setdefault((s, "embree_primary"), []).append(k["primary"]["embree_mrays"])
                raw.setdefault((s, "embree_shadow"), []).append(k["shadow"]["embree_mrays"])
                for name, bdir in builds:
                    rc, text, _, _ = run([str(bdir / "whitted"), "render", str(nff), "--spd", "-q", "--stats",
                                          "--threads", "1", "-W", str(SIZE), "-H", str(SIZE),
                                          "-o", str(Path(tmp) / ("%s_%s.pfm" % (name, s)))])
                    r = parse_ours(text)
                    if rc != 0 or not r.get("trace_cpu_s"):
                        sys.exit("bench: %s/whitted on %s failed or printed no trace_cpu_ms: %s" % (
                            bdir, s, text[-300:]))
                    raw.setdefault((s, name), []).append(r)
    res = {"runs": args.runs, "kernel_passes": args.kernel_passes, "load_start": load0, "load_end": loadavg(),
           "builds": dict((n, str(b)) for n, b in builds), "scenes": {}}
    for s in scenes:
        e1, e2 = raw[(s, "embree_primary")], raw[(s, "embree_shadow")]
        row = {"embree_primary_mrays": median(e1), "embree_primary_spread": max(e1) / min(e1),
               "embree_shadow_mrays": median(e2), "embree_shadow_spread": max(e2) / min(e2)}
        for name, _ in builds:
            rs = raw[(s, name)]
            cpu = [r["trace_cpu_s"] for r in rs]
            closest = sum(rs[0][x] or 0 for x in ("eye_rays", "reflection_rays", "refraction_rays"))
            row[name] = {"trace_cpu_s": median(cpu), "spread": max(cpu) / min(cpu),
                         "trace_wall_s": median([r["trace_s"] for r in rs]), "closest": closest,
                         "shadow": rs[0]["shadow_rays"] or 0}
        o = row["ours"]
        row["floor_s"] = o["closest"] / (row["embree_primary_mrays"] * 1e6) + \
            o["shadow"] / (row["embree_shadow_mrays"] * 1e6)
        res["scenes"][s] = row
    lines = []
    A = lines.append
    base = len(builds) > 1
    A("SPD floor: %d rounds, kernel_bench -passes %d, 1 thread, 512x512 --spd; load %s at the start, %s at the end."
      % (args.runs, args.kernel_passes, res["load_start"], res["load_end"]))
    A("")
    A("| scene | closest-hit rays | shadow rays | Embree primary (Mrays/s) | spread | Embree shadow | spread "
      "| floor (s) | our trace, CPU (s) | spread | our trace/floor |" +
      (" baseline trace, CPU (s) | spread | baseline/floor | ours/baseline |" if base else ""))
    A("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|" + ("---:|---:|---:|---:|" if base else ""))
    gm = {"ours": [], "baseline": [], "change": []}
    for s in scenes:
        row = res["scenes"][s]
        o, fl = row["ours"], row["floor_s"]
        gm["ours"].append(o["trace_cpu_s"] / fl)
        cells = [s, "%d" % o["closest"], "%d" % o["shadow"], fmt(row["embree_primary_mrays"]),
                 "%.2f" % row["embree_primary_spread"], fmt(row["embree_shadow_mrays"]),
                 "%.2f" % row["embree_shadow_spread"], fmt(fl), fmt(o["trace_cpu_s"]), "%.2f" % o["spread"],
                 "%.2f" % (o["trace_cpu_s"] / fl)]
        if base:
            b = row["baseline"]
            if (b["closest"], b["shadow"]) != (o["closest"], o["shadow"]):
                log("warning: %s: the builds count different rays" % s)
            gm["baseline"].append(b["trace_cpu_s"] / fl)
            gm["change"].append(o["trace_cpu_s"] / b["trace_cpu_s"])
            cells += [fmt(b["trace_cpu_s"]), "%.2f" % b["spread"], "%.2f" % (b["trace_cpu_s"] / fl),
                      "%.3f" % (o["trace_cpu_s"] / b["trace_cpu_s"])]
        A("| " + " | ".join(cells) + " |")
    res["geomean"] = dict((k, geomean(v)) for k, v in gm.items() if v)
    A("| **geometric mean** | | | | | | | | | | **%.2f** |" % res["geomean"]["ours"] +
      (" | | %.2f | %.3f |" % (res["geomean"]["baseline"], res["geomean"]["change"]) if base else ""))
    md = "\n".join(lines) + "\n"
    out = REPO / args.build_dir / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "floor.json").write_text(json.dumps(res, indent=1))
    (out / "floor.md").write_text(md)
    log("wrote %s and %s" % (out / "floor.json", out / "floor.md"))
    print(md)


def loadavg():
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default="build", help="build directory, relative to the repo (make's B)")
    ap.add_argument("--make", default="make", help="make command used to build kernel_bench")
    ap.add_argument("--scenes-dir", help="folder holding spd/ and spd-pov/ (default: the repo's scenes/)")
    ap.add_argument("--runs", type=int, default=3, help="runs per configuration (median kept; >= 3)")
    # A kernel pass is ~0.1 s a tracer; on a shared machine the median of 5
    # moved gears' API/Embree ratio between 0.62 and 0.79 from run to run.
    ap.add_argument("--kernel-passes", type=int, default=11, help="kernel passes per tracer (median kept)")
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated subset of " + ",".join(SCENES))
    ap.add_argument("--no-install", action="store_true", help="do not apt-get / pip install missing peers")
    ap.add_argument("--no-profile", action="store_true", help="skip the callgrind profile")
    ap.add_argument("--profile-scene", default="rings2.nff")
    ap.add_argument("--no-scaling", action="store_true")
    ap.add_argument("--no-mesh", action="store_true", help="skip the mesh row (1M-triangle mesh against Embree)")
    ap.add_argument("--no-parse", action="store_true", help="skip the parse row (1M-triangle NFF against cat)")
    ap.add_argument("--out", default=str(REPO / "docs" / "benchmarks.md"))
    ap.add_argument("--report-only", action="store_true", help="rewrite the report from the saved JSON")
    ap.add_argument("--floor-only", action="store_true",
                    help="measure only the SPD floor table (our 1-thread trace CPU time against Embree's rates), "
                         "--runs rounds, into build/bench/floor.md; docs/benchmarks.md is not touched")
    ap.add_argument("--baseline-build", help="with --floor-only: a second build directory (e.g. of an older "
                                             "commit) timed in the same rounds")
    args = ap.parse_args()
    if args.floor_only:
        floor_only(args)
        return
    md = Path(args.out)
    png = md.with_suffix(".png")
    js = (REPO / args.build_dir / "bench" / "bench.json")
    if args.report_only:
        res = json.loads(js.read_text())
    else:
        if args.runs < 3:
            log("warning: --runs %d is below the 3 the report asks for" % args.runs)
        scenes = [s for s in args.scenes.split(",") if s]
        with tempfile.TemporaryDirectory(prefix="whitted-bench-") as tmp:
            b = Bench(args, tmp)
            if not b.spd.is_dir():
                sys.exit("bench: no scenes at %s (give --scenes-dir)" % b.spd)
            if not b.cli.exists():
                sys.exit("bench: %s not built (run make B=%s)" % (b.cli, args.build_dir))
            peers = ensure_peers(not args.no_install)
            res = {"scenes": scenes, "runs": args.runs, "kernel_passes": args.kernel_passes,
                   "machine": machine(), "versions": versions(), "peers": peers,
                   "load_start": loadavg(), "json_name": str(js.relative_to(REPO))}
            make = args.make.split()
            res["kernel"] = measure_kernel(b, scenes, args.kernel_passes, make)
            res["call_cost"] = measure_call_cost(b, args.kernel_passes)
            res["mesh"] = None if args.no_mesh else measure_mesh(b, args.kernel_passes)
            res["parse"] = None if args.no_parse else measure_parse(b, args.kernel_passes, tmp)
            res["renders"], res["threads"] = measure_renders(b, scenes, peers, args.runs)
            res["variants"] = measure_variants(b, scenes, peers, args.runs)
            res["scaling"] = {} if args.no_scaling else measure_scaling(b, scenes, args.runs,
                                                                         res["renders"].get("ours", {}))
            res["profile"] = None if args.no_profile else measure_profile(b, args.profile_scene)
            res["load_end"] = loadavg()
            res["failures"] = b.failures
        js.parent.mkdir(parents=True, exist_ok=True)
        js.write_text(json.dumps(res, indent=1))
        log("raw results in %s" % js)
    md.parent.mkdir(parents=True, exist_ok=True)
    write_report(res, md, png)
    log("wrote %s" % md)
    print_summary(md.read_text())
    if ensure_matplotlib(not args.no_install):
        write_chart(res, png)
        log("wrote %s" % png)
    else:
        log("matplotlib missing and not installable: no chart")


if __name__ == "__main__":
    main()
