#!/usr/bin/env python3
"""spd_compare.py -- our SPD renders against the SPD's own reference
pictures (scenes/spd-ref/, POV-Ray 3.1 renders from the SPD's page), with
numbers that follow from the files:

  * sky: every pixel where a ray left the scene is the file's `b` colour,
    round(255 b) in ours (--encoding linear, the NFF default) and
    floor(255 b) in the reference (POV-Ray 3.1 truncates);
  * silhouettes: the pixels that are sky in one image and not in the
    other, and how many of them are more than 2 pixels from a sky/scene
    edge of ours (sub-pixel detail and edges are sampled differently: our
    SPD pixel is the mean of its four corner rays);
  * a lit patch: tree's ground (f 0.2 0.7 0.2, Kd 1, 7 lights) at pixels
    no shadow falls on is, from the file alone, 255 Kd c (I sum(n.l) + I)
    with the SPD rule I = sqrt(n)/(2n) for lights and ambient (ours, --spd),
    and 255 Kd c sum(n.l)/sqrt(n) in the reference (the SPD's POV-Ray
    output writes each light as 1/sqrt(n) and ambient 0);
  * the mean colour difference per scene (mostly the two light rules).

    tools/spd_compare.py [--check] [--pov-rule] WHITTED SCENES_DIR OUT_DIR

renders each scene with `WHITTED render SCENES_DIR/spd/X.nff --spd` (the
teapot: SCENES_DIR/spd-ref/teapot6.nff, the size the reference shows) into
OUT_DIR/X.ppm, prints a markdown table (docs/spd.md) and, with --check,
fails when a number is not what the file says.  --pov-rule adds a table
of the mean difference when we render with the light rule of the SPD's
POV-Ray output instead (uncoloured lights 1/sqrt(n), ambient 0: the
Python binding's Scene.from_nff(spd=False) with set_ambient(0), rendered
in SPD mode, truncated to 8 bits like POV-Ray); it needs $WHITTED_LIB.  Needs numpy; reads the
reference PNGs with zlib (8-bit RGB, as they are)."""
import math
import os
import subprocess
import sys
import zlib

import numpy as np

SCENES = ("balls", "gears", "mount", "rings", "teapot", "tetra", "tree")
# The reference teapot is the generator's default size 6 (6 x 6 checks),
# not the benchmark's 12: compared with the same file, made by teapot -s 6.
REF_FILES = {"teapot": "teapot6.nff"}
# tree's ground seen between the shadows (looked at in both images)
TREE_GROUND = ((20, 300), (500, 300), (100, 480))


def read_png(path):
    """8-bit RGB or RGBA, non-interlaced PNG -> (h, w, 3) uint8."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG" % path)
    pos, idat, ihdr = 8, [], None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            ihdr = body
        elif kind == b"IDAT":
            idat.append(body)
    w, h = int.from_bytes(ihdr[0:4], "big"), int.from_bytes(ihdr[4:8], "big")
    depth, ctype, interlace = ihdr[8], ihdr[9], ihdr[12]
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise ValueError("%s: only 8-bit RGB/RGBA non-interlaced PNGs" % path)
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = w * bpp
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        elif f != 0:
            raise ValueError("%s: bad filter %d" % (path, f))
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return np.frombuffer(bytes(out), np.uint8).reshape(h, w, bpp)[:, :, :3]


def read_ppm(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    if fields[0] != b"P6" or fields[3] != b"255":
        raise ValueError("%s: not an 8-bit P6 PPM" % path)
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos:pos + w * h * 3], np.uint8).reshape(h, w, 3)


def nff_lines(path, key):
    return [ln.split()[1:] for ln in open(path) if ln.split()[:1] == [key]]


def pov_rule(scenes):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
    import whitted
    print()
    print("| scene | mean abs difference, SPD light rule (above) | with the POV output's rule | "
          "pixels within 4 codes |")
    print("|---|--:|--:|--:|")
    for s in SCENES:
        nff = os.path.join(scenes, "spd-ref", REF_FILES[s]) if s in REF_FILES else \
            os.path.join(scenes, "spd", s + ".nff")
        ref = read_png(os.path.join(scenes, "spd-ref", s + ".png")).astype(int)
        sc = whitted.Scene.from_nff(nff, spd=True)
        spd = np.floor(np.asarray(sc.render(512, 512)) * 255 + 0.5).clip(0, 255).astype(int)
        sc = whitted.Scene.from_nff(nff, spd=False)
        sc.set_ambient((0, 0, 0))
        img = np.asarray(sc.render(512, 512, spd=True))
        pov = np.floor(img * 255).clip(0, 255).astype(int)
        d = np.abs(pov - ref)
        print("| %s | %.1f | %.1f | %.3f |" % (s, np.abs(spd - ref).mean(), d.mean(), (d.max(axis=2) <= 4).mean()))


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a not in ("--check", "--pov-rule")]
    if len(args) != 3:
        sys.exit(__doc__)
    cli, scenes, out = args
    os.makedirs(out, exist_ok=True)
    bad = []
    print("| scene | sky in ours (round 255 b) | sky in the reference (floor 255 b) "
          "| sky pixels ours / reference | sky in one only | of them > 2 px from an edge | "
          "mean abs difference (codes) |")
    print("|---|---|---|--:|--:|--:|--:|")
    for s in SCENES:
        nff = os.path.join(scenes, "spd", s + ".nff")
        if s in REF_FILES:
            nff = os.path.join(scenes, "spd-ref", REF_FILES[s])
        ppm = os.path.join(out, s + ".ppm")
        subprocess.run([cli, "render", nff, "--spd", "-q", "-o", ppm], check=True)
        ours = read_ppm(ppm).astype(int)
        ref = read_png(os.path.join(scenes, "spd-ref", s + ".png")).astype(int)
        if ours.shape != ref.shape:
            bad.append("%s: ours %s, reference %s" % (s, ours.shape, ref.shape))
            continue
        b = [float(v) for v in nff_lines(nff, "b")[0]]
        sky_ours = [int(math.floor(255 * v + 0.5)) for v in b]
        sky_ref = [int(math.floor(255 * v)) for v in b]
        m_ours = np.all(ours == sky_ours, axis=2)
        m_ref = np.all(ref == sky_ref, axis=2)
        differ = m_ours ^ m_ref
        h, w = m_ours.shape
        pad = np.pad(m_ours, 2, mode="edge")
        near = [pad[2 + dy:2 + dy + h, 2 + dx:2 + dx + w] for dy in range(-2, 3) for dx in range(-2, 3)]
        edge = np.any(near, axis=0) & ~np.all(near, axis=0)
        far = int((differ & ~edge).sum())
        diff = np.abs(ours - ref).mean()
        print("| %s | %s | %s | %d / %d | %d | %d | %.1f |" % (
            s, tuple(sky_ours), tuple(sky_ref), m_ours.sum(), m_ref.sum(), differ.sum(), far, diff))
        # The same geometry from the same view: the sky agrees but for
        # edges and sub-pixel detail (at most 0.05 % of the image).
        if abs(int(m_ours.sum()) - int(m_ref.sum())) > 0.02 * max(int(m_ref.sum()), 1) or far > h * w // 2000:
            bad.append("%s: sky pixels %d against the reference's %d, %d differ away from edges"
                       % (s, m_ours.sum(), m_ref.sum(), far))
        if s == "tree":
            tree = (nff, ours, ref)
    nff, ours, ref = tree
    lights = [[float(v) for v in l[:3]] for l in nff_lines(nff, "l")]
    n = len(lights)
    spd_i = math.sqrt(n) / (2 * n)
    print()
    print("| tree ground pixel | point (whitted pick) | sum n.l | ours: 255 c (I sum + I) | ours | "
          "reference: 255 c sum / sqrt(n) | reference |")
    print("|---|---|--:|---|---|---|---|")
    for x, y in TREE_GROUND:
        pick = subprocess.run([cli, "pick", nff, str(x), str(y), "--spd"], check=True,
                              capture_output=True, text=True).stdout.split()
        p = [float(v) for v in pick[pick.index("point") + 1:pick.index("point") + 4]]
        nrm = [float(v) for v in pick[pick.index("normal") + 1:pick.index("normal") + 4]]
        ndl = 0.0
        for l in lights:
            d = [l[i] - p[i] for i in range(3)]
            ndl += max(0.0, sum(nrm[i] * d[i] for i in range(3)) / math.sqrt(sum(v * v for v in d)))
        c = (0.2, 0.7, 0.2)   # the ground's f 0.2 0.7 0.2 1 ..., Kd 1
        want_ours = [255 * k * (spd_i * ndl + spd_i) for k in c]
        want_ref = [255 * k * ndl / math.sqrt(n) for k in c]
        got_ours, got_ref = tuple(int(v) for v in ours[y, x]), tuple(int(v) for v in ref[y, x])
        print("| %d %d | %.2f %.2f %.2f | %.4f | %s | %s | %s | %s |" % (
            x, y, p[0], p[1], p[2], ndl, " ".join("%.2f" % v for v in want_ours), got_ours,
            " ".join("%.2f" % v for v in want_ref), got_ref))
        # SPD mode averages four corner rays: allow one code.
        if any(abs(g - w) > 1 for g, w in zip(got_ours, want_ours)):
            bad.append("tree %d %d: ours %s, the file says %s" % (x, y, got_ours, want_ours))
        if any(abs(g - w) > 1 for g, w in zip(got_ref, want_ref)):
            bad.append("tree %d %d: reference %s, the file says %s" % (x, y, got_ref, want_ref))
    if "--pov-rule" in argv:
        pov_rule(scenes)
    if check and bad:
        for b in bad:
            print("spd_compare: " + b, file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main(sys.argv[1:])
