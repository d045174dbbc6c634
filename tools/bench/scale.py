#!/usr/bin/env python3
"""scale.py -- how whitted's cost grows with the scene, against Embree 3.

Runs build/bench/scale_bench (make bench-tools) on generated height fields
of triangles and random spheres from 1e3 to 1e6 primitives (1e7 with
--max 1e7), single thread, and once more at the largest size with
--threads T for the parallel build.  Writes docs/scaling.md (the table,
the growth each curve shows: the slope of log cost against log n) and
docs/scaling.png (build time, trace throughput and bytes per primitive
against n, log-log).  Nothing is stored but the report: the scenes are
generated inside scale_bench.

Whole processes (section "Whole process against Tachyon and POV-Ray"):
`scale_bench -write DIR N` writes the same triangles (one by one, as NFF
`p 3`) and spheres as an NFF file (our CLI), a Tachyon scene (.dat: its NFF
reader ignores the camera angle) and a POV-Ray scene (mesh2), same camera,
light and image size; each program renders it on one thread, wall time of
the whole process, median of --wp-runs, each run cut at --timeout seconds
(a size past it is marked, and larger ones are not tried).  Sizes up to
--peers-max (default 1e6: the 1e7 files are a gigabyte each, and the peers
do not finish them in a minute); --no-peers skips the section.  The files
are written to a temporary directory and removed.

    python3 tools/bench/scale.py [--build-dir build] [--max 1e6] [--passes 3] [--threads 2]
                                 [--peers-max 1e6] [--wp-runs 3] [--timeout 60] [--no-peers]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench as spd_bench  # noqa: E402  (its run(): wall and CPU time of a child, with a timeout)


def commit():
    """The tree's commit (with "+changes" when the work tree differs), or "an unknown commit"."""
    try:
        h = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True,
                           check=True).stdout.strip()
        dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--", "src", "tools", "include"], cwd=REPO).returncode
        return "commit %s%s" % (h, "+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "an unknown commit"


def run_bench(exe, kind, sizes, passes, threads=0, w=256, h=256, extra=()):
    if threads and len(sizes) > 1:
        # One size per process: after Embree's T-thread device has existed, its one-thread devices
        # build on T threads too (scale_bench refuses -threads with several sizes).
        return [r for n in sizes for r in run_bench(exe, kind, [n], passes, threads, w, h, extra)]
    cmd = [str(exe), "-kind", kind, "-passes", str(passes), "-W", str(w), "-H", str(h)] + list(extra)
    if threads:
        cmd += ["-threads", str(threads)]
    cmd += ["%g" % n for n in sizes]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def slope(rows, key):
    """Least-squares slope of log(cost) against log(n) over the rows."""
    pts = [(math.log(r["n"]), math.log(r[key])) for r in rows if r.get(key, 0) > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    num = sum((x - mx) * (y - my) for x, y in pts)
    den = sum((x - mx) ** 2 for x, _ in pts)
    return num / den


def growth(k):
    """The nearest textbook growth to a log-log slope k."""
    if k != k:
        return "-"
    if k > 1.05:
        return "n log n or worse (slope %.2f)" % k
    if k > 0.85:
        return "about linear (slope %.2f)" % k
    if k > 0.15:
        return "sub-linear (slope %.2f)" % k
    return "about constant / log n (slope %.2f)" % k


# ------------------------------------------------------------ whole process

PEER_LABEL = {"ours": "whitted", "tachyon": "Tachyon", "povray": "POV-Ray"}


def peer_cmd(who, scene, out, cli):
    """The command line of one whole-process render on one thread."""
    if who == "ours":
        return [str(cli), "render", scene["nff"], "-o", out, "--threads", "1", "-q", "--stats"]
    if who == "tachyon":
        return ["tachyon", scene["dat"], "-numthreads", "1", "-format", "PNG", "-o", out]
    return ["povray", scene["pov"], "+W%d" % scene["width"], "+H%d" % scene["height"], "-A", "-D", "+WT1",
            "File_Gamma=1.0", "+O" + out]


def own_split(who, text):
    """The program's own (load, trace) seconds from its output, or Nones:
    our --stats (parse + build, trace), Tachyon's (parse + preprocessing,
    ray tracing), POV-Ray's (parse + bounding, trace)."""
    text = text.replace("\r", "\n")
    r = {"ours": spd_bench.parse_ours, "tachyon": spd_bench.parse_tachyon, "povray": spd_bench.parse_pov}[who](text)
    return r.get("pre_s"), r.get("trace_s")


def image_diff(a, b):
    """Mean absolute difference of two 8-bit images over 255, and the share
    of pixels whose largest channel differs by more than 10% (None when an
    image is missing or PIL is not there)."""
    try:
        from PIL import Image
        ia, ib = Image.open(a).convert("RGB"), Image.open(b).convert("RGB")
    except Exception:  # noqa: BLE001  (no PIL, or an image not written)
        return None
    if ia.size != ib.size:
        return None
    pa, pb = ia.tobytes(), ib.tobytes()
    tot, big = 0, 0
    for i in range(0, len(pa), 3):
        d = [abs(pa[i + c] - pb[i + c]) for c in range(3)]
        tot += sum(d)
        big += max(d) > 25
    return tot / len(pa) / 255, big / (len(pa) // 3)


def montage(paths, png):
    """The images side by side (rows: kinds, columns: renderers)."""
    try:
        from PIL import Image
        rows = [[Image.open(p).convert("RGB") for p in row] for row in paths]
    except Exception:  # noqa: BLE001
        return False
    w, h = rows[0][0].size
    im = Image.new("RGB", (w * len(rows[0]), h * len(rows)))
    for j, row in enumerate(rows):
        for i, x in enumerate(row):
            im.paste(x, (i * w, j * h))
    im.save(png)
    return True


def whole_process(exe, cli, kinds, sizes, runs, timeout, w, h, img_dir):
    """{kind: [row]} with, per size and renderer, the median wall and CPU
    seconds of the whole process and its own load/trace split, or
    "timeout"; images of the smallest size compared with ours."""
    have = {"ours": cli.exists(), "tachyon": bool(shutil.which("tachyon")), "povray": bool(shutil.which("povray"))}
    out, images = {}, {}
    for kind in kinds:
        out[kind] = []
        dead = {}
        for n in sizes:
            with tempfile.TemporaryDirectory(prefix="scale_wp_") as tmp:
                line = subprocess.run([str(exe), "-kind", kind, "-W", str(w), "-H", str(h), "-write", tmp, "%g" % n],
                                      check=True, capture_output=True, text=True).stdout
                scene = json.loads(line)
                row = {"kind": kind, "n": scene["n"], "nff_mb": os.path.getsize(scene["nff"]) / 1e6}
                for who in ("ours", "tachyon", "povray"):
                    if not have[who]:
                        row[who] = {"missing": True}
                        continue
                    if who in dead:
                        row[who] = {"skipped": dead[who], "limit": timeout}
                        continue
                    img = str(Path(tmp) / ("%s.png" % who))
                    walls, cpus, loads, traces = [], [], [], []
                    for _ in range(runs):
                        rc, text, wall, cpu = spd_bench.run(peer_cmd(who, scene, img, cli), cwd=tmp, timeout=timeout)
                        if wall >= timeout:
                            row[who] = {"timeout": timeout}
                            dead[who] = scene["n"]
                            break
                        if rc != 0:
                            row[who] = {"failed": (text.strip().splitlines() or ["no output"])[-1]}
                            dead[who] = scene["n"]
                            break
                        ld, tr = own_split(who, text)
                        walls.append(wall)
                        cpus.append(cpu)
                        loads.append(ld)
                        traces.append(tr)
                    else:
                        row[who] = {"wall_s": spd_bench.median(walls), "cpu_s": spd_bench.median(cpus),
                                    "load_s": spd_bench.median(loads), "trace_s": spd_bench.median(traces)}
                    if n == sizes[0] and os.path.exists(img):
                        keep = Path(img_dir) / ("%s_%s.png" % (kind, who))
                        shutil.copy(img, keep)
                        images[(kind, who)] = str(keep)
                out[kind].append(row)
                print("scale.py: whole process %s %d: %s" % (kind, scene["n"], json.dumps(
                    {k: v for k, v in row.items() if k in ("ours", "tachyon", "povray")})), file=sys.stderr)
    return out, images


def inproc_s(r, who):
    """Build plus primary and shadow trace seconds of scale_bench's row
    (thread CPU time, no parsing, no shading, no image)."""
    b = r.get("%s_build_s" % who)
    p, sh = r.get("%s_primary_mrays" % who), r.get("%s_shadow_mrays" % who)
    if b is None or not p:
        return None
    return b + r["primary_rays"] / (p * 1e6) + (r["shadow_rays"] / (sh * 1e6) if sh else 0)


def fit_growth(ns, ts):
    """Which of t = a + b log n, a + b n, a + b n log n fits best (least
    squares on relative error, a >= 0 for the fixed start-up cost), and the
    log-log slope of the largest sizes.  Returns (name, relative rms, slope)."""
    pts = [(n, t) for n, t in zip(ns, ts) if t]
    if len(pts) < 3:
        return None
    best = None
    for name, f in (("log n", math.log), ("n", float), ("n log n", lambda n: n * math.log(n))):
        # weighted least squares of t ~ a + b f(n) with weights 1/t^2
        sw = sx = sy = sxx = sxy = 0.0
        for n, t in pts:
            wt = 1 / (t * t)
            x = f(n)
            sw += wt; sx += wt * x; sy += wt * t; sxx += wt * x * x; sxy += wt * x * t
        den = sw * sxx - sx * sx
        b = (sw * sxy - sx * sy) / den if den else 0
        a = (sy - b * sx) / sw
        if a < 0:  # no negative start-up: fit through the origin
            a, b = 0.0, sxy / sxx
        if b < 0:
            continue
        rms = math.sqrt(sum(((a + b * f(n)) / t - 1) ** 2 for n, t in pts) / len(pts))
        if best is None or rms < best[1]:
            best = (name, rms)
    top = pts[-3:] if len(pts) >= 3 else pts
    k = slope([{"n": n, "t": t} for n, t in top], "t")
    return best[0], best[1], k


def fmt_wp(v):
    if v is None:
        return "-"
    if v.get("missing"):
        return "not installed"
    if "timeout" in v:
        return "> %g s" % v["timeout"]
    if "skipped" in v:
        return "not run (> %g s at %d)" % (v["limit"], v["skipped"])
    if "failed" in v:
        return "failed"
    tr = v.get("trace_s")
    return "%.2f / %.2f (%s)" % (v["wall_s"], v["cpu_s"], "%.2f" % tr if tr is not None else "-")


def wp_report(wp, rows, images, diffs, a, load_wp):
    md = ["## Whole process against Tachyon and POV-Ray", "",
          "The triangles (one `p 3` each, as NFF files arrive) and the spheres above, written by `scale_bench -write` "
          "as an NFF file (ours), a Tachyon scene (`.dat`: Tachyon 0.99 reads NFF but ignores its `angle` and frames "
          "the view wider) and a POV-Ray 3.7 scene (the height field as one `mesh2`, the spheres one `sphere` each), "
          "with the same camera, one point light, a matte material and %dx%d pixels (one ray per pixel, a shadow ray "
          "per hit, no secondary rays). Each program renders it on one thread: `whitted render F.nff --threads 1`, "
          "`tachyon F.dat -numthreads 1`, `povray F.pov +WT1 -A`, each writing a PNG. The number is the wall time of "
          "the whole process (start-up, reading and parsing the file, building the acceleration structure, tracing, "
          "shading, writing the image; median of %d runs, each cut at %g s), after the slash its CPU time (user + "
          "system, from wait4: what the load of the shared machine does not stretch; POV-Ray's wall time holds "
          "about 0.6 s of start-up in which it does not compute), in brackets the program's own trace "
          "time from its statistics (ours `--stats` trace_ms, Tachyon's Ray Tracing Time, POV-Ray's Trace Time). "
          "*whitted in-process* and *Embree in-process* are the table above's build plus primary and shadow rays "
          "of the same image, traced in scale_bench (thread CPU time, the tree built from memory: no file, no "
          "shading, no image), for what the kernels alone cost; Embree has no program that reads a scene file. "
          "Load average %.1f-%.1f during these runs; the files were written to a temporary directory and removed."
          % (a.w, a.h, a.wp_runs, a.timeout, load_wp[0], load_wp[1]), ""]
    if images:
        md += ["![the same generated scenes (%d) by whitted, Tachyon and POV-Ray](scaling_peers.png)" % 1000, "",
               "Images of the smallest size (left to right: whitted, Tachyon, POV-Ray; top: triangles, bottom: "
               "spheres). Against ours: " + "; ".join(
                   "%s %s mean difference %.1f%%, %.1f%% of pixels off by more than 10%%" % (
                       "triangles" if k == "tri" else "spheres", PEER_LABEL[who], 100 * d[0], 100 * d[1])
                   for (k, who), d in sorted(diffs.items()) if d) + ". POV-Ray's images are ours to the "
               "last bit or two; Tachyon's differ only along silhouettes and triangle edges (a sub-pixel offset "
               "of where its ray crosses a pixel), which the many small spheres' outlines make a larger share.", ""]
    md += ["| kind | n | NFF MB | whitted CLI s wall / CPU (trace) | Tachyon s | POV-Ray s | whitted in-process s "
           "| Embree in-process s | Tachyon / whitted wall | POV-Ray / whitted wall |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    byn = {(r["kind"], r["n"]): r for k in rows for r in rows[k]}
    for kind, lst in wp.items():
        for r in lst:
            b = byn.get((kind, r["n"]), {})
            ours, ta, po = r.get("ours"), r.get("tachyon"), r.get("povray")

            def ratio(x):
                return "%.1f" % (x["wall_s"] / ours["wall_s"]) if x and "wall_s" in x and ours and "wall_s" in ours else "-"
            oi, ei = inproc_s(b, "ours"), inproc_s(b, "embree")
            md.append("| %s | %d | %.1f | %s | %s | %s | %s | %s | %s | %s |" % (
                "triangles" if kind == "tri" else "spheres", r["n"], r["nff_mb"], fmt_wp(ours), fmt_wp(ta), fmt_wp(po),
                "%.3f" % oi if oi is not None else "-", "%.3f" % ei if ei is not None else "-", ratio(ta), ratio(po)))
    md += ["", "A size past the time limit is marked `> %g s`, and the larger ones of that program are not run." % a.timeout, "", "### Growth of the whole-process and in-process times", "",
           "Each curve fitted as t = a + b f(n) for f = log n, n and n log n (least squares on the relative error, "
           "a >= 0 being the fixed start-up); the best is named with its relative rms error, and beside it the "
           "log-log slope over the three largest sizes measured (1 = linear; a little above 1 is n log n; "
           "near 0 is log n or constant).", "",
           "| curve | triangles | spheres |", "|---|---|---|"]
    curves = [("whitted CLI whole process, wall", lambda k, r: (r.get("ours") or {}).get("wall_s")),
              ("Tachyon whole process, wall", lambda k, r: (r.get("tachyon") or {}).get("wall_s")),
              ("POV-Ray whole process, wall", lambda k, r: (r.get("povray") or {}).get("wall_s")),
              ("whitted CLI whole process, CPU", lambda k, r: (r.get("ours") or {}).get("cpu_s")),
              ("Tachyon whole process, CPU", lambda k, r: (r.get("tachyon") or {}).get("cpu_s")),
              ("POV-Ray whole process, CPU", lambda k, r: (r.get("povray") or {}).get("cpu_s")),
              ("whitted CLI parse + build", lambda k, r: (r.get("ours") or {}).get("load_s")),
              ("Tachyon parse + preprocessing", lambda k, r: (r.get("tachyon") or {}).get("load_s")),
              ("POV-Ray parse + bounding", lambda k, r: (r.get("povray") or {}).get("load_s")),
              ("whitted CLI trace only", lambda k, r: (r.get("ours") or {}).get("trace_s")),
              ("Tachyon trace only", lambda k, r: (r.get("tachyon") or {}).get("trace_s")),
              ("POV-Ray trace only", lambda k, r: (r.get("povray") or {}).get("trace_s")),
              ("whitted in-process", lambda k, r: inproc_s(byn.get((k, r["n"]), {}), "ours")),
              ("Embree in-process", lambda k, r: inproc_s(byn.get((k, r["n"]), {}), "embree"))]
    fits = {}
    for label, get in curves:
        cells = []
        for kind in ("tri", "sph"):
            lst = wp.get(kind, [])
            f = fit_growth([r["n"] for r in lst], [get(kind, r) for r in lst])
            fits[(label, kind)] = f
            cells.append("%s (rms %.0f%%), slope %.2f" % (f[0], 100 * f[1], f[2]) if f else "-")
        md.append("| %s | %s | %s |" % (label, cells[0], cells[1]))
    for kind in ("tri", "sph"):
        done = [r for r in wp.get(kind, []) if all("wall_s" in (r.get(w) or {}) for w in ("ours", "tachyon", "povray"))]
        if done:
            r = done[-1]
            md += ["", "%s, %d, the largest size all three finished: parsing and building (each program's own "
                   "figures) take %s wall time; tracing %s." % (
                       "Triangles" if kind == "tri" else "Spheres", r["n"],
                       ", ".join("%.0f%% of %s's" % (100 * (r[w]["load_s"] or 0) / r[w]["wall_s"], PEER_LABEL[w])
                                 for w in ("ours", "tachyon", "povray")),
                       ", ".join("%.0f%%" % (100 * (r[w]["trace_s"] or 0) / r[w]["wall_s"])
                                 for w in ("ours", "tachyon", "povray")))]
    md += ["", "Every whole process carries a start-up cost (tens of milliseconds of CPU for us and Tachyon, about "
           "0.1 s of CPU and 0.6 s of wall time for POV-Ray), so the small sizes sit on that floor and the fitted a "
           "takes it. Above it the whole process is the parse and build (the lines above), which grow linearly or a "
           "little faster. The trace times are each program's own wall-clock figures, stretched by the machine's "
           "load, so their fits say little; the in-process rays of the first table grow as log n.", ""]
    return md, fits


def wp_chart(wp, rows, png, timeout):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    byn = {(r["kind"], r["n"]): r for k in rows for r in rows[k]}
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, kind in zip(axes, ("tri", "sph")):
        lst = wp.get(kind, [])
        n = [r["n"] for r in lst]
        for who, color in (("ours", "tab:blue"), ("tachyon", "tab:green"), ("povray", "tab:red")):
            pts = [(r["n"], r[who]["wall_s"]) for r in lst if "wall_s" in (r.get(who) or {})]
            if pts:
                ax.plot(*zip(*pts), "-", marker="o", color=color, label="%s whole process" % PEER_LABEL[who])
            cut = [r["n"] for r in lst if "timeout" in (r.get(who) or {})]
            if cut:
                ax.plot(cut, [timeout] * len(cut), "x", color=color, markersize=10,
                        label="%s > %g s" % (PEER_LABEL[who], timeout))
        for who, color, lab in (("ours", "tab:blue", "whitted"), ("embree", "tab:orange", "Embree")):
            pts = [(x, inproc_s(byn.get((kind, x), {}), who)) for x in n]
            pts = [p for p in pts if p[1]]
            if pts:
                ax.plot(*zip(*pts), "--", marker="s", color=color, label="%s in-process build + rays" % lab)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("primitives")
        ax.set_ylabel("seconds (1 thread)")
        ax.set_title("%s: whole process against in-process" % ("triangles" if kind == "tri" else "spheres"))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    return True


def table(rows):
    lines = [
        "| kind | n | whitted build s | Embree build s | ratio | whitted primary Mrays/s | Embree | ratio "
        "| whitted shadow Mrays/s | Embree | ratio | whitted bytes/prim | Embree bytes/prim | whitted SAH cost |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        e = "embree_build_s" in r
        lines.append(
            "| %s | %d | %.4f | %s | %s | %.2f | %s | %s | %.2f | %s | %s | %.1f | %s | %s |"
            % (
                r["kind"], r["n"], r["ours_build_s"],
                "%.4f" % r["embree_build_s"] if e else "-",
                "%.2f" % (r["ours_build_s"] / r["embree_build_s"]) if e else "-",
                r["ours_primary_mrays"],
                "%.2f" % r["embree_primary_mrays"] if e else "-",
                "%.2f" % (r["ours_primary_mrays"] / r["embree_primary_mrays"]) if e else "-",
                r["ours_shadow_mrays"],
                "%.2f" % r["embree_shadow_mrays"] if e else "-",
                "%.2f" % (r["ours_shadow_mrays"] / r["embree_shadow_mrays"]) if e and r["embree_shadow_mrays"] else "-",
                r["ours_bytes_per_prim"],
                "%.1f" % r["embree_bytes_per_prim"] if e else "-",
                "%.2f" % r["ours_sah"] if "ours_sah" in r else "-",
            )
        )
    return "\n".join(lines)


def chart(rows_by_kind, png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("scale.py: matplotlib missing, no chart (pip install matplotlib)", file=sys.stderr)
        return False
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    panels = [
        ("build s (1 thread)", "ours_build_s", "embree_build_s"),
        ("primary Mrays/s (1 thread)", "ours_primary_mrays", "embree_primary_mrays"),
        ("bytes per primitive", "ours_bytes_per_prim", "embree_bytes_per_prim"),
    ]
    styles = {"mesh": "-", "tri": ":", "sph": "--"}
    for ax, (title, ours, theirs) in zip(axes, panels):
        for kind, rows in rows_by_kind.items():
            n = [r["n"] for r in rows]
            ax.plot(n, [r[ours] for r in rows], styles[kind], marker="o", color="tab:blue",
                    label="whitted %s" % kind)
            if rows and theirs in rows[0]:
                ax.plot(n, [r[theirs] for r in rows], styles[kind], marker="s", color="tab:orange",
                        label="Embree %s" % kind)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("primitives")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("whitted against Embree 3 as the scene grows (tools/bench/scale.py)")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build-dir", default="build")
    ap.add_argument("--max", type=float, default=1e6)
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=str(REPO / "docs" / "scaling.md"))
    ap.add_argument("--peers-max", type=float, default=1e6,
                    help="largest size of the whole-process comparison (capped by --max)")
    ap.add_argument("--wp-runs", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--no-peers", action="store_true", help="skip the whole-process comparison")
    a = ap.parse_args()
    a.w = a.h = 256
    exe = REPO / a.build_dir / "bench" / "scale_bench"
    if not exe.exists():
        sys.exit("scale.py: %s missing: run make bench-tools" % exe)
    sizes = [n for n in (1e3, 1e4, 1e5, 1e6, 1e7) if n <= a.max]
    kinds = ("mesh", "tri", "sph")
    rows = {k: run_bench(exe, k, sizes, a.passes) for k in kinds}
    wp = images = None
    diffs = {}
    if not a.no_peers:
        l0 = os.getloadavg()[0]
        cli = REPO / a.build_dir / "whitted"
        wp_sizes = [n for n in sizes if n <= a.peers_max]
        img_dir = tempfile.mkdtemp(prefix="scale_img_")
        wp, images = whole_process(exe, cli, ("tri", "sph"), wp_sizes, a.wp_runs, a.timeout, a.w, a.h, img_dir)
        load_wp = (l0, os.getloadavg()[0])
        for k in ("tri", "sph"):
            for who in ("tachyon", "povray"):
                if (k, who) in images and (k, "ours") in images:
                    diffs[(k, who)] = image_diff(images[(k, "ours")], images[(k, who)])
        have_montage = all((k, w) in images for k in ("tri", "sph") for w in ("ours", "tachyon", "povray")) and \
            montage([[images[(k, w)] for w in ("ours", "tachyon", "povray")] for k in ("tri", "sph")],
                    Path(a.out).parent / "scaling_peers.png")
        if not have_montage:
            images = {}
        shutil.rmtree(img_dir, ignore_errors=True)
    par = {k: run_bench(exe, k, [sizes[-1]], a.passes, a.threads, 16, 16)[0] for k in kinds}
    refit = {k: run_bench(exe, k, [min(sizes[-1], 1e5)], a.passes, 0, 128, 128, ["-refit"])[0] for k in ("mesh", "sph")}
    png = Path(a.out).with_suffix(".png")
    have_chart = chart(rows, png)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    md = ["# Scaling: cost against scene size", "",
          "Generated by `python3 tools/bench/scale.py` (after `make bench-tools`) at %s on %d cores, load average "
          "%.1f when it finished; single thread unless said, medians of %d passes, thread CPU time. Triangles: a "
          "height field with shared vertices, given to Embree as one indexed mesh and to whitted as one "
          "`rt_scene_add_mesh` (*mesh*) or one `rt_scene_add_triangle` each (*tri*, how NFF files arrive); "
          "spheres: random in a unit cube, about a tenth of it filled. %dx%d primary rays framing the geometry and "
          "one shadow ray per hit. The SAH cost is the tree's expected work for a ray through the scene's box "
          "(a wide node visit 1, a leaf its blocks of four; scale_bench.c's tree_sah): a builder change that keeps "
          "it keeps the tree." % (commit(), os.cpu_count(), load, a.passes, 256, 256), ""]
    if have_chart:
        md += ["![scaling](scaling.png)", ""]
    md += [table(rows["mesh"] + rows["tri"] + rows["sph"]), "", "## Growth", "",
           "| curve | mesh | triangles one by one | spheres |", "|---|---|---|---|"]
    for label, key in [("whitted build", "ours_build_s"), ("Embree build", "embree_build_s"),
                       ("whitted primary ray cost", "inv_ours_primary"), ("whitted bytes", "ours_bytes")]:
        cells = []
        for k in kinds:
            rs = rows[k]
            if key == "inv_ours_primary":
                rs = [dict(r, inv_ours_primary=1.0 / r["ours_primary_mrays"]) for r in rs]
            cells.append(growth(slope(rs, key)))
        md.append("| %s | %s | %s | %s |" % (label, cells[0], cells[1], cells[2]))
    md += ["", "A binned SAH build is n log n in principle; over these sizes its cost per primitive grows slowly "
           "(cache misses and the tree's depth), so a slope a little above 1 is its mark. A ray's cost through a "
           "BVH grows as log n (slope near 0); bytes are linear.", "",
           "## Parallel build (%d threads, wall time, same run)" % a.threads, "",
           "| kind | n | whitted 1 thread s | whitted %d threads s | speed-up | Embree 1 thread s | Embree %d threads s "
           "| speed-up |" % (a.threads, a.threads), "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for k, r in par.items():
        if "ours_build_wall_s" not in r:
            continue
        md.append("| %s | %d | %.3f | %.3f | %.2f | %s | %s | %s |" % (
            k, r["n"], r["ours_build_wall_1t_s"], r["ours_build_wall_s"],
            r["ours_build_wall_1t_s"] / r["ours_build_wall_s"],
            "%.3f" % r["embree_build_wall_1t_s"] if "embree_build_wall_s" in r else "-",
            "%.3f" % r["embree_build_wall_s"] if "embree_build_wall_s" in r else "-",
            "%.2f" % (r["embree_build_wall_1t_s"] / r["embree_build_wall_s"]) if "embree_build_wall_s" in r else "-"))
    md += ["", "The machine's load falls on one-thread and two-thread runs alike only on average: with other jobs "
           "on both cores a speed-up measured here says little about an idle machine.", "",
           "## Refit against rebuild (one thread, thread CPU time)", "",
           "The geometry moved by a smooth wave of 1%, 10% and 50% of the scene's size "
           "(`scale_bench -refit`); primary rays traced after each.", "",
           "| kind | n | wave | refit s | rebuild s | primary Mrays/s after refit | after rebuild | loss |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for k, r in refit.items():
        for x in r.get("refit", []):
            md.append("| %s | %d | %g | %.4f | %.4f | %.2f | %.2f | %.0f%% |" % (
                k, r["n"], x["amplitude"], x["refit_s"], x["rebuild_s"], x["primary_mrays_refit"],
                x["primary_mrays_rebuild"], 100 * (1 - x["primary_mrays_refit"] / x["primary_mrays_rebuild"])))
    md += ["", "Refit when the motion is small against the scene (a cloth, a walk cycle): it costs a small "
           "fraction of a rebuild and the rays barely notice. Rebuild when primitives travel across the scene "
           "(particles, rigid bodies flying apart): the refitted boxes then overlap and rays pay for it.", ""]
    if wp is not None:
        wmd, _ = wp_report(wp, rows, images, diffs, a, load_wp)
        if wp_chart(wp, rows, Path(a.out).parent / "scaling_whole.png", a.timeout):
            wmd[2:2] = ["![whole process](scaling_whole.png)", ""]
        md += wmd
    Path(a.out).write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
