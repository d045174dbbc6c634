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

    python3 tools/bench/scale.py [--build-dir build] [--max 1e6] [--passes 3] [--threads 2]
"""
import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def run_bench(exe, kind, sizes, passes, threads=0, w=256, h=256, extra=()):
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
    a = ap.parse_args()
    exe = REPO / a.build_dir / "bench" / "scale_bench"
    if not exe.exists():
        sys.exit("scale.py: %s missing: run make bench-tools" % exe)
    sizes = [n for n in (1e3, 1e4, 1e5, 1e6, 1e7) if n <= a.max]
    kinds = ("mesh", "tri", "sph")
    rows = {k: run_bench(exe, k, sizes, a.passes) for k in kinds}
    par = {k: run_bench(exe, k, [sizes[-1]], a.passes, a.threads, 16, 16)[0] for k in kinds}
    refit = {k: run_bench(exe, k, [min(sizes[-1], 1e5)], a.passes, 0, 128, 128, ["-refit"])[0] for k in ("mesh", "sph")}
    png = Path(a.out).with_suffix(".png")
    have_chart = chart(rows, png)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    md = ["# Scaling: cost against scene size", "",
          "Generated by `python3 tools/bench/scale.py` (after `make bench-tools`) on %d cores, load average "
          "%.1f when it finished; single thread unless said, medians of %d passes, thread CPU time. Triangles: a "
          "height field with shared vertices, given to Embree as one indexed mesh and to whitted as one "
          "`rt_scene_add_mesh` (*mesh*) or one `rt_scene_add_triangle` each (*tri*, how NFF files arrive); "
          "spheres: random in a unit cube, about a tenth of it filled. %dx%d primary rays framing the geometry and "
          "one shadow ray per hit. The SAH cost is the tree's expected work for a ray through the scene's box "
          "(a wide node visit 1, a leaf its blocks of four; scale_bench.c's tree_sah): a builder change that keeps "
          "it keeps the tree." % (os.cpu_count(), load, a.passes, 256, 256), ""]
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
    Path(a.out).write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
