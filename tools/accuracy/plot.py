#!/usr/bin/env python3
"""Charts of the accuracy study: reads the CSV tables that build/accuracy
wrote into DIR and writes DIR/*.png.  Error against time, log scales, one
point per setting and one line per method.

Time on the x axes is the median CPU time of the rendering thread
(cpu_ms).  The CSVs carry the median wall time too (ms); on a shared,
oversubscribed machine the wall time also counts the time the thread was
preempted, which is noise, not cost.  TIME=ms in the environment plots the
wall time instead."""
import csv
import math
import os
import sys

TIME = os.environ.get("TIME", "cpu_ms")
TIME_LABEL = "median CPU time" if TIME == "cpu_ms" else "median wall time"

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(d, name):
    with open(os.path.join(d, name + ".csv")) as f:
        return list(csv.DictReader(f))


def fl(r, k):
    return float(r[k])


def label_points(ax, xs, ys, labels, every=1):
    for i, (x, y, t) in enumerate(zip(xs, ys, labels)):
        if i % every == 0:
            ax.annotate(t, (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6)


def save(fig, d, name):
    fig.tight_layout()
    fig.savefig(os.path.join(d, name), dpi=110)
    plt.close(fig)


SAMPLER_STYLE = {"grid": ("tab:blue", "s"), "jitter": ("tab:orange", "o"), "halton": ("tab:green", "^"),
                 "sobol": ("tab:red", "D")}


def soft(d):
    data = rows(d, "soft")
    cases = [("rect", "none"), ("rect", "edge0"), ("rect", "edge30"),
             ("disk", "none"), ("disk", "edge0"), ("disk", "edge30")]
    for xkey, fname, xlabel in ((TIME, "soft_time.png", TIME_LABEL + " per 64x64 render (ms)"),
                                ("samples", "soft_samples.png", "shadow samples per point (N x N)")):
        fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
        for ax, (light, occ) in zip(axes.flat, cases):
            ekey = "rmse" if occ == "none" else "pen_rmse"
            for s, (col, mk) in SAMPLER_STYLE.items():
                sel = [r for r in data if r["light"] == light and r["occluder"] == occ and r["sampling"] == s]
                xs = [fl(r, xkey) for r in sel]
                ys = [fl(r, ekey) for r in sel]
                if s == "sobol":
                    # Only n = N^2 a power of two is a (0,m,2)-net: the line joins
                    # those; the other N are hollow markers off the line.
                    net = [(x, y) for x, y, r in zip(xs, ys, sel) if int(r["n"]) & (int(r["n"]) - 1) == 0]
                    other = [(x, y) for x, y, r in zip(xs, ys, sel) if int(r["n"]) & (int(r["n"]) - 1) != 0]
                    ax.plot([p[0] for p in net], [p[1] for p in net], marker=mk, color=col, label="sobol, N = 2^k",
                            lw=1.2, ms=4)
                    ax.plot([p[0] for p in other], [p[1] for p in other], marker=mk, color=col, ls="none",
                            mfc="none", label="sobol, other N", ms=5)
                else:
                    ax.plot(xs, ys, marker=mk, color=col, label=s, lw=1.2, ms=4)
                if s == "halton":
                    label_points(ax, xs, ys, ["N=" + r["n"] for r in sel], every=2)
            peak = max(fl(r, "rmse") * 10 ** (fl(r, "psnr") / 20) for r in data
                       if r["light"] == light and r["occluder"] == occ and fl(r, "rmse") > 0)
            ax.axhline(peak / 255, color="grey", ls=":", lw=1)
            ax.text(min(fl(r, xkey) for r in data), peak / 255,
                    " 1/255 of peak", fontsize=7, color="grey", va="bottom")
            ax.set_xscale("log")
            ax.set_yscale("log")
            where = "whole image (no occluder)" if occ == "none" else \
                ("penumbra, edge parallel to the light's edge" if occ == "edge0" else "penumbra, edge at 30 degrees")
            ax.set_title("%s light: %s" % (light, where), fontsize=9)
            ax.set_xlabel(xlabel, fontsize=8)
            ax.set_ylabel("RMSE of E (linear)", fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle("Area-light sampling against the closed-form irradiance (light_samples N = 1..32)")
        save(fig, d, fname)


def aa(d):
    data = rows(d, "aa")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    styles = {("grid", "box"): ("tab:blue", "s", "-"), ("jitter", "box"): ("tab:orange", "o", "-"),
              ("grid", "tent"): ("tab:blue", "s", "--"), ("jitter", "tent"): ("tab:orange", "o", "--")}
    for row, scene in enumerate(("circle", "triangle")):
        for col, (key, title) in enumerate((("edge_rmse", "RMSE over edge pixels"), ("edge_max", "max abs error"))):
            ax = axes[row][col]
            for (m, f), (c, mk, ls) in styles.items():
                sel = [r for r in data if r["scene"] == scene and r["filter"] == f and
                       (r["method"] == m or (r["method"] == "center" and m == "grid"))]
                if not sel:
                    continue
                sel.sort(key=lambda r: fl(r, "spp"))
                xs = [fl(r, TIME) for r in sel]
                ys = [fl(r, key) for r in sel]
                ax.plot(xs, ys, marker=mk, color=c, ls=ls, label="%s, %s filter" % (m, f), ms=4)
                if f == "box" and m == "grid":
                    label_points(ax, xs, ys, ["%sx%s" % (r["n"], r["n"]) for r in sel])
            ax.axhline(1 / 255, color="grey", ls=":", lw=1)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(TIME_LABEL + " per 64x64 render (ms)")
            ax.set_ylabel(title + " (white = 1)")
            ax.set_title("%s: %s vs exact coverage" % (scene, title), fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
    save(fig, d, "aa.png")


def fresnel(d):
    data = rows(d, "fresnel")
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for j, mat in enumerate(("glass", "water", "diamond")):
        for i, direction in enumerate(("entering", "leaving")):
            ax = axes[i][j]
            sel = [r for r in data if r["material"] == mat and r["direction"] == direction]
            a = [fl(r, "angle_deg") for r in sel]
            ax.plot(a, [fl(r, "reference") for r in sel], color="k", lw=2, label="exact (reference)")
            ax.plot(a, [fl(r, "schlick") for r in sel], color="tab:red", ls="--", label="Schlick")
            ax2 = ax.twinx()
            ax2.plot(a, [fl(r, "schlick") - fl(r, "reference") for r in sel], color="tab:red", lw=0.8, alpha=0.6)
            ax2.set_ylabel("Schlick - exact", fontsize=7, color="tab:red")
            ax2.tick_params(labelsize=7)
            ax.set_title("%s (n = %s), %s" % (mat, sel[0]["ior"], direction), fontsize=9)
            ax.set_xlabel("angle of incidence (degrees)", fontsize=8)
            ax.set_ylabel("reflectance F", fontsize=8)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
    save(fig, d, "fresnel_angle.png")
    cost = rows(d, "fresnel-cost")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for m, col, mk in (("schlick", "tab:red", "o"), ("exact", "k", "s")):
        sel = [r for r in cost if r["kind"] == "call" and r["method"] == m]
        xs = [fl(r, "ns_per_call_or_ms") for r in sel]
        ys = [fl(r, "max_abs") for r in sel]
        ax.plot(xs, ys, marker=mk, color=col, ls="none", label=m)
        label_points(ax, xs, ys, [r["case"] for r in sel])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ns per call (best of 3, 4M calls)")
    ax.set_ylabel("max |F - F_exact| over angles")
    ax.set_title("Fresnel: Schlick vs the library's exact equations", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, d, "fresnel_cost.png")


def depth(d):
    data = rows(d, "depth")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    ax = axes[0]
    sel = [r for r in data if r["scene"] == "corridor"]
    dep = [int(r["depth"]) for r in sel]
    for c, col, rho in (("r", "tab:red", 0.5), ("g", "tab:green", 0.8), ("b", "tab:blue", 0.95)):
        ax.plot(dep, [max(fl(r, "err_" + c), 1e-9) for r in sel], marker="o", color=col, ls="none",
                label="measured, rho = %g" % rho)
        ax.plot(dep, [max(fl(r, "pred_" + c), 1e-9) for r in sel], color=col, lw=1, label="a rho^(d+1)/(1-rho)")
    ax.set_yscale("log")
    ax.set_xlabel("max_depth")
    ax.set_ylabel("mean error (reference - image)")
    ax.set_title("Mirror corridor: error against the infinite-depth closed form", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[1]
    for scene, col in (("corridor", "k"), ("balls", "tab:blue"), ("mount", "tab:green"), ("mirrors", "tab:purple")):
        sel = [r for r in data if r["scene"] == scene and fl(r, "rmse") > 0]
        xs = [fl(r, TIME) for r in sel]
        ys = [fl(r, "rmse") for r in sel]
        ax.plot(xs, ys, marker="o", color=col, label=scene, ms=4)
        label_points(ax, xs, ys, ["d=" + r["depth"] for r in sel], every=2)
    ax.axhline(1 / 255, color="grey", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(TIME_LABEL + " per render (ms)")
    ax.set_ylabel("RMSE (corridor: vs closed form; SPD: vs a deep render)")
    ax.set_title("max_depth: error against time", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, d, "depth.png")


def cutoff(d):
    data = rows(d, "cutoff")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = {"corridor": "k", "balls": "tab:blue", "mount": "tab:green", "mirrors": "tab:purple"}
    for scene, col in colors.items():
        for depth_key, ls in (("5", "-"), ("deep", "--")):
            sel = [r for r in data if r["scene"] == scene and
                   ((r["max_depth"] == "5") == (depth_key == "5"))]
            if not sel:
                continue
            base = [r for r in sel if fl(r, "cutoff") == 0][0]
            pts = [r for r in sel if fl(r, "cutoff") > 0]
            xs = [fl(r, TIME) / fl(base, TIME) for r in pts]
            ys = [max(fl(r, "rmse"), 1e-7) for r in pts]
            axes[0].plot(xs, ys, marker="o", color=col, ls=ls, ms=4,
                         label="%s, depth %s" % (scene, sel[0]["max_depth"]))
            if depth_key == "deep":
                label_points(axes[0], xs, ys, ["c=" + r["cutoff"] for r in pts], every=2)
            axes[1].plot([fl(r, "cutoff") for r in pts], [fl(r, "rays") / fl(base, "rays") for r in pts],
                         marker="o", color=col, ls=ls, ms=4, label="%s, depth %s" % (scene, sel[0]["max_depth"]))
    axes[0].axhline(1 / 255, color="grey", ls=":", lw=1)
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel(TIME_LABEL + " relative to cutoff 0 (same depth)")
    axes[0].set_ylabel("RMSE added (vs cutoff 0, same depth; 1e-7 = none)")
    axes[0].set_title("Adaptive depth: error added against time", fontsize=9)
    axes[1].set_xscale("log")
    axes[1].set_xlabel("cutoff")
    axes[1].set_ylabel("rays traced relative to cutoff 0")
    axes[1].set_title("Adaptive depth: rays saved", fontsize=9)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    save(fig, d, "cutoff.png")


def profile(d):
    data = rows(d, "profile")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, occ, title in ((axes[0], "edge0", "edge parallel to the light's v edge"),
                           (axes[1], "edge30", "edge at 30 degrees")):
        sel = [r for r in data if r["occluder"] == occ]
        x = [fl(r, "x") for r in sel]
        ax.plot(x, [fl(r, "reference") for r in sel], color="k", lw=2, label="closed form")
        for s, (col, mk) in SAMPLER_STYLE.items():
            ax.plot(x, [fl(r, s) for r in sel], color=col, lw=0.9, label=s + ", 4x4")
        ax.set_xlim(-0.6, 0.9)
        ax.set_xlabel("x on the plane (one pixel row)")
        ax.set_ylabel("E (pixel value)")
        ax.set_title("Rect light penumbra, " + title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    save(fig, d, "profile.png")


def precision(d):
    data = rows(d, "precision")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for rho, col in (("0", "tab:blue"), ("1", "tab:orange")):
        sel = [r for r in data if r["rho_over_h"] == rho]
        ax.plot([fl(r, "R_over_h") for r in sel], [max(fl(r, "rel_err_float"), 1e-9) for r in sel], marker="o",
                color=col, label="receiver offset rho/h = %s" % rho)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("disk radius / height")
    ax.set_ylabel("relative error of the float formula")
    ax.set_title("Disk irradiance formula in float (naive) vs double", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, d, "precision.png")


def knob(d, name, key, styles, title, fname, default, nlabel):
    """Error against time of one sampling knob (issue 18 tables), one line
    per value of `key`; the default setting is ringed."""
    try:
        data = rows(d, name)
    except FileNotFoundError:
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, (col, mk) in styles.items():
        sel = [r for r in data if r[key] == k]
        if not sel:
            continue
        xs = [fl(r, TIME) for r in sel]
        ns = [fl(r, "samples") for r in sel]
        ys = [fl(r, "rmse") for r in sel]
        for ax, x in ((axes[0], xs), (axes[1], ns)):
            ax.plot(x, ys, marker=mk, color=col, label=k)
            label_points(ax, x, ys, [r["n"] if "n" in r else r["spp"] for r in sel])
            for r, xx, y in zip(sel, x, ys):
                if (r.get("n") or r.get("spp")) == str(default[1]) and k == default[0]:
                    ax.plot([xx], [y], "o", ms=14, mfc="none", mec="black")
    for ax, xl in ((axes[0], TIME_LABEL + " per 96x72 render (ms)"), (axes[1], nlabel)):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xl)
        ax.set_ylabel("RMSE vs converged reference")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title + " (ringed: the default)", fontsize=10)
    save(fig, d, fname)


def extensions(d):
    knob(d, "lens", "sampling", SAMPLER_STYLE, "Depth of field: lens samples N x N per camera sample",
         "lens.png", ("sobol", 4), "lens samples per camera sample (N x N)")
    knob(d, "glossy", "sampling", SAMPLER_STYLE, "Glossy floor (Phong exponent 60): rays per lobe N x N",
         "glossy.png", ("sobol", 4), "rays per glossy lobe (N x N)")
    knob(d, "texfilter", "filter", {"bilinear": ("tab:red", "D"), "nearest": ("tab:blue", "s")},
         "Texture filtering on a floor to the horizon, N x N jittered pixel samples", "texfilter.png",
         ("bilinear", 1), "pixel samples (N x N)")


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "docs/accuracy"
    for f in (soft, profile, aa, fresnel, depth, cutoff, precision, extensions):
        f(d)
    print("plot.py: charts written to", d)


if __name__ == "__main__":
    main()
