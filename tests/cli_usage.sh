#!/bin/sh
# cli_usage.sh CLI SCENES -- the CLI as people and scripts use it (issue
# 21): exit codes, messages, progress, Ctrl-C, output checked before the
# render.  Each check states what it expects and fails otherwise; run by
# `make test-cli-usage` (mk/cli.mk), part of `make test`.
#   CLI     path of build/whitted
#   SCENES  the scenes directory (holds spd/sizes/balls1.nff)
set -u
CLI=${1:?usage: cli_usage.sh CLI SCENES}
SCENES=${2:?usage: cli_usage.sh CLI SCENES}
BALLS=$SCENES/spd/sizes/balls1.nff
DIR=$(mktemp -d "${TMPDIR:-/tmp}/whitted-usage.XXXXXX")
trap 'rm -rf "$DIR"' EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
# expect NAME RC PATTERN: the last command's exit code and stderr ($DIR/err).
expect() {
  if [ "$rc" -eq "$2" ] && grep -q -- "$3" "$DIR/err"; then pass "$1"
  else fail "$1: rc=$rc (want $2), stderr: $(cat "$DIR/err")"; fi
}

# ---- --help names the new options and the exit codes
"$CLI" --help > "$DIR/help"; rc=$?
if [ $rc -eq 0 ] && grep -q -- '--partial' "$DIR/help" && grep -q '130 interrupted' "$DIR/help"; then
  pass "--help lists --partial and exit 130"
else fail "--help (rc=$rc)"; fi

# ---- the output is checked before the scene is even read: the scene
# below does not exist, yet the message is about the output.
"$CLI" render "$DIR/missing.nff" -q -o "$DIR/out.jpg2" 2> "$DIR/err"; rc=$?
expect "unknown extension fails first" 1 "out.jpg2: unknown image format '.jpg2'"
"$CLI" render "$DIR/missing.nff" -q -o "$DIR/no/such/dir/out.png" 2> "$DIR/err"; rc=$?
expect "missing directory fails first" 1 "directory $DIR/no/such/dir/ does not exist"
"$CLI" render "$DIR/missing.nff" -q -o "$DIR" 2> "$DIR/err"; rc=$?
expect "output is a directory" 1 "is a directory"
"$CLI" render "$DIR/missing.nff" -q -o "$DIR/noext" 2> "$DIR/err"; rc=$?
expect "output without extension" 1 "no file extension"
if [ "$(id -u)" != 0 ]; then
  mkdir "$DIR/ro"; chmod 555 "$DIR/ro"
  "$CLI" render "$DIR/missing.nff" -q -o "$DIR/ro/out.png" 2> "$DIR/err"; rc=$?
  expect "unwritable directory fails first" 1 "cannot write in directory"
  chmod 755 "$DIR/ro"
else pass "unwritable directory: not tried here (root passes permission bits; /proc below)"; fi
[ "$(wc -l < "$DIR/err")" -eq 1 ] && pass "one line each" || fail "more than one line: $(cat "$DIR/err")"
# A directory no one can make files in, root included: permission bits
# (access()) allow it for root, so the check has to try a file.
if [ -d /proc ] && [ -e /proc/self ]; then
  "$CLI" render "$DIR/missing.nff" -q -o /proc/whitted-out.png 2> "$DIR/err"; rc=$?
  expect "directory that refuses files (/proc) fails first" 1 "cannot write in directory /proc/"
  ls -a /proc | grep -q whitted-probe && fail "probe file left in /proc" || true
fi

# ---- colour encoding.  NFF files and --spd default to the file's numbers
# as they are: the SPD sky `b 0.078 0.361 0.753` is (20, 92, 192); sRGB
# gives (79, 162, 225).  The most common colour of tetra's image is the sky.
TETRA=$SCENES/spd/sizes/tetra1.nff
top_colour() {  # most common RGB triple of a binary 8-bit PPM
  tail -c +$(( $(head -3 "$1" | wc -c) + 1 )) "$1" | od -An -v -tu1 -w3 | sort | uniq -c | sort -rn | head -1 |
    awk '{print $2, $3, $4}'
}
"$CLI" render "$TETRA" --spd -W 64 -H 64 -q -o "$DIR/lin.ppm" && c=$(top_colour "$DIR/lin.ppm")
[ "$c" = "20 92 192" ] && pass "NFF default: sky is the file's numbers ($c)" || fail "NFF default sky: $c"
"$CLI" render "$TETRA" -W 64 -H 64 -q -o "$DIR/lin2.ppm" && c=$(top_colour "$DIR/lin2.ppm")
[ "$c" = "20 92 192" ] && pass "NFF without --spd: the same ($c)" || fail "NFF sky without --spd: $c"
"$CLI" render "$TETRA" --spd -W 64 -H 64 -q --encoding srgb -o "$DIR/srgb.ppm" && c=$(top_colour "$DIR/srgb.ppm")
[ "$c" = "79 162 225" ] && pass "--encoding srgb: sky sRGB-encoded ($c)" || fail "--encoding srgb sky: $c"
# the float image does not depend on the encoding
"$CLI" render "$TETRA" --spd -W 32 -H 32 -q -o "$DIR/a.pfm" && "$CLI" render "$TETRA" --spd -W 32 -H 32 -q --encoding srgb -o "$DIR/b.pfm"
cmp -s "$DIR/a.pfm" "$DIR/b.pfm" && pass "PFM identical for both encodings" || fail "PFM depends on the encoding"
# built-in scenes stay sRGB: the default equals --encoding srgb, not linear
"$CLI" render --scene default -W 32 -H 24 -q -o "$DIR/d.ppm"
"$CLI" render --scene default -W 32 -H 24 -q --encoding srgb -o "$DIR/ds.ppm"
"$CLI" render --scene default -W 32 -H 24 -q --encoding linear -o "$DIR/dl.ppm"
if cmp -s "$DIR/d.ppm" "$DIR/ds.ppm" && ! cmp -s "$DIR/d.ppm" "$DIR/dl.ppm"; then pass "built-in scene: sRGB by default"
else fail "built-in scene default encoding"; fi
"$CLI" render --scene default -q --encoding gamma -o "$DIR/x.png" 2> "$DIR/err"; rc=$?
expect "bad --encoding is a usage error" 2 "--encoding expects srgb or linear, got 'gamma'"

# ---- 16 bits, EXR and layers; options a format cannot take fail before rendering
"$CLI" render "$TETRA" -W 16 -H 16 -q --bits 16 -o "$DIR/t16.ppm" && [ "$(head -3 "$DIR/t16.ppm" | tail -1)" = 65535 ] &&
  [ "$(wc -c < "$DIR/t16.ppm")" -eq $(( $(head -3 "$DIR/t16.ppm" | wc -c) + 16 * 16 * 6 )) ] &&
  pass "--bits 16 writes a 16-bit PPM" || fail "--bits 16 PPM"
"$CLI" render "$DIR/missing.nff" -q --bits 16 -o "$DIR/x.pfm" 2> "$DIR/err"; rc=$?
expect "--bits 16 with .pfm fails first" 1 "16 bits is for .png and .ppm"
"$CLI" render "$DIR/missing.nff" -q --layers depth -o "$DIR/x.png" 2> "$DIR/err"; rc=$?
expect "--layers with .png fails first" 1 "need an .exr file"
"$CLI" render --scene default -q --layers depth,colour -o "$DIR/x.exr" 2> "$DIR/err"; rc=$?
expect "--layers with an unknown layer" 2 "--layers expects a comma-separated list"
if "$CLI" render --scene default -W 8 -H 8 -q -o "$DIR/probe.exr" 2> "$DIR/err"; then
  "$CLI" render --scene default -W 32 -H 24 -q --layers depth,normal,object -o "$DIR/l.exr" 2> "$DIR/err"; rc=$?
  if [ $rc -eq 0 ] && [ "$(od -An -tx1 -N4 "$DIR/l.exr" | tr -d ' ')" = 762f3101 ]; then
    pass "EXR with layers written (magic 76 2f 31 01)"
  else fail "EXR with layers: rc=$rc $(cat "$DIR/err")"; fi
  # Read back with the library itself (the binding's read_exr_channel, over
  # the tools library's wt_exr_read_channel): R, G, B bit for bit as the
  # same render written as .pfm (parsed here), Z, N.*, id as the API's
  # rt_render_layers arrays for the same scene and size.
  "$CLI" render --scene default -W 32 -H 24 -q -o "$DIR/l.pfm" 2> "$DIR/err"
  if WHITTED_LIB=$(dirname "$CLI")/libwhitted.so PYTHONPATH=$(cd "$(dirname "$0")/.." && pwd)/python${PYTHONPATH:+:$PYTHONPATH} \
     python3 - "$DIR/l.exr" "$DIR/l.pfm" > "$DIR/out" 2>&1 <<'PY'
import sys
import numpy as np
import whitted
exr, pfm = sys.argv[1], sys.argv[2]
with open(pfm, "rb") as f:
    assert f.readline() == b"PF\n"
    w, h = map(int, f.readline().split())
    scale = float(f.readline())
    rgb = np.frombuffer(f.read(), "<f4" if scale < 0 else ">f4").reshape(h, w, 3)[::-1]
bad = []
for i, c in enumerate("RGB"):
    if not np.array_equal(whitted.read_exr_channel(exr, c).view(np.uint32), rgb[..., i].astype(np.float32).view(np.uint32)):
        bad.append(c)
lay = whitted.Scene.builtin("default").layers(w, h)
if not np.array_equal(whitted.read_exr_channel(exr, "Z"), lay["depth"]):
    bad.append("Z")
for i, c in enumerate(("N.X", "N.Y", "N.Z")):
    if not np.array_equal(whitted.read_exr_channel(exr, c), lay["normal"][..., i]):
        bad.append(c)
ids = whitted.read_exr_channel(exr, "id")
if not np.array_equal(ids, lay["object"].astype(np.float32)) or len(np.unique(ids)) < 3:
    bad.append("id")
print("%dx%d, channels differing: %s" % (w, h, " ".join(bad) or "none"))
sys.exit(1 if bad else 0)
PY
  then pass "EXR read back: R G B = the .pfm bit for bit, Z N.X N.Y N.Z id = rt_render_layers ($(cat "$DIR/out"))"
  else fail "EXR read back: $(cat "$DIR/out")"; fi
else
  grep -q 'no OpenEXR support' "$DIR/err" && pass "EXR: this build says it has no OpenEXR" || fail "EXR: $(cat "$DIR/err")"
fi

# ---- NFF input as real files have it: exit codes and the one line each gets.
nff() { printf "$2" > "$DIR/$1"; }
VIEWB='v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 32 24\n'
nff empty.nff ''
"$CLI" render "$DIR/empty.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "empty file is an error that says so" 1 "^whitted: empty.nff: the file is empty$"
nff comments.nff '# nothing\n\n'
"$CLI" render "$DIR/comments.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "comments only: empty" 1 "the file is empty (only blanks and comments)"
nff noview.nff 'l 4 4 4\nf 1 0 0 1 0 0 0 0\ns 0 0 0 1\n'
"$CLI" render "$DIR/noview.nff" -W 32 -H 24 -o "$DIR/nv.png" 2> "$DIR/err"; rc=$?
expect "no 'v' block: framed, with a note" 0 "^whitted: note: noview.nff has no 'v' block: the camera frames the scene's bounding box"
"$CLI" pick "$DIR/noview.nff" 16 12 -W 32 -H 24 > "$DIR/out" 2>/dev/null
grep -q "object 0 (sphere)" "$DIR/out" && pass "the framed camera looks at the sphere" || fail "framed camera: $(cat "$DIR/out")"
nff planes.nff 'l 4 4 4\np 4\n-1 0 -1\n1 0 -1\n1 0 1\n-1 0 1\n'
nff onlyplane.nff 'l 1 1 1\n'
"$CLI" render "$DIR/onlyplane.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "no 'v' and nothing to frame" 1 "no 'v' block, and nothing finite to frame"
nff nolight.nff "${VIEWB}f 1 0 0 1 0 0 0 0\ns 0 0 0 1\n"
"$CLI" render "$DIR/nolight.nff" -o "$DIR/nl.png" 2> "$DIR/err"; rc=$?
expect "no lights: one-line warning" 0 "^whitted: warning: nolight.nff has no lights: the image is ambient light only$"
[ "$(wc -l < "$DIR/err")" -eq 1 ] && pass "... and only that line" || fail "no-lights stderr: $(cat "$DIR/err")"
nff mesh.nff "${VIEWB}l 1 1 1\np 3\n0 0 0\n1 0 0\n0 1 0\np 3\n2 2 2\n2 2 2\n2 2 2\n"
"$CLI" render "$DIR/mesh.nff" -q -o "$DIR/m.png" 2> "$DIR/err"; rc=$?
expect "zero-area p skipped with a note naming file and line" 0 "^whitted: note: mesh.nff: skipped 1 zero-area 'p' polygons (they cover nothing; first at line 13)$"
printf '\357\273\277' > "$DIR/bom.nff"; printf "${VIEWB}l 1 1 1\ns 0 0 0 1\n" >> "$DIR/bom.nff"
"$CLI" render "$DIR/bom.nff" -q -o "$DIR/b.png" 2> "$DIR/err"; rc=$?
if [ $rc -eq 0 ] && [ ! -s "$DIR/err" ]; then pass "UTF-8 BOM skipped"; else fail "BOM: rc=$rc $(cat "$DIR/err")"; fi
nff fromat.nff 'l 1 1 1\nv\nfrom 1 1 1\nat 1 1 1\nup 0 1 0\nangle 40\nhither 0\nresolution 32 24\ns 0 0 0 1\n'
"$CLI" render "$DIR/fromat.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "from = at names file and v line" 1 "^whitted: fromat.nff:2: 'v': 'from' and 'at' are the same point (1 1 1): no view direction$"
"$CLI" pick "$DIR/fromat.nff" 3 3 2> "$DIR/err"; rc=$?
expect "pick reports the camera error as such" 1 "fromat.nff:2: 'v': 'from' and 'at' are the same point"
"$CLI" pick --scene default 5000 3 2> "$DIR/err"; rc=$?
expect "pick outside the image is still a range error" 2 "pixel (5000, 3) is outside the 640x480 image"
nff sense8.nff 'nff\nversion 2.0\n'
"$CLI" render "$DIR/sense8.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "Sense8 dialect hint" 1 "sense8.nff:1: 'nff' header: this is Sense8's NFF"
nff bart.nff "${VIEWB}tt 1 2 3\n"
"$CLI" render "$DIR/bart.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "BART dialect hint" 1 "bart.nff:8: unknown entity 'tt': this is BART's NFF extension"
"$CLI" render "$DIR" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "a directory as the scene" 1 "is a directory, not a scene file"
"$CLI" render --scene default -W 8 -H 8 -q -o "$DIR/pic.png"
"$CLI" render "$DIR/pic.png" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "a PNG as the scene" 1 "pic.png: is an image, not a scene"
cp "$DIR/pic.png" "$DIR/pic.nff"
"$CLI" render "$DIR/pic.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "a PNG named .nff" 1 "^whitted: pic.nff: is a PNG image, not an NFF scene (did you mean -o?)$"
head -c 2000 "$CLI" > "$DIR/bin.nff"
"$CLI" render "$DIR/bin.nff" -q -o "$DIR/e.png" 2> "$DIR/err"; rc=$?
expect "a binary file as the scene" 1 "bin.nff: is a program (ELF executable), not an NFF scene"
[ ! -e "$DIR/e.png" ] && pass "no output written by any failed input" || fail "a failed input wrote e.png"

# ---- --region: the crop of the full frame, pixel for pixel (PFM floats
# compared with python's struct), and bad regions refused before rendering.
"$CLI" render "$TETRA" --spd -W 48 -H 40 -q -o "$DIR/full.pfm" &&
  "$CLI" render "$TETRA" --spd -W 48 -H 40 -q --region 5 7 30 21 -o "$DIR/crop.pfm"; rc=$?
if [ $rc -eq 0 ] && python3 - "$DIR/full.pfm" "$DIR/crop.pfm" <<'PY'
import sys
def pfm(p):
    d = open(p, "rb").read()
    parts = d.split(b"\n", 3)
    w, h = map(int, parts[1].split())
    px = parts[3]
    rows = [px[(h - 1 - y) * w * 12:(h - y) * w * 12] for y in range(h)]   # bottom-up -> top-down
    return w, h, rows
fw, fh, full = pfm(sys.argv[1]); cw, ch, crop = pfm(sys.argv[2])
assert (fw, fh, cw, ch) == (48, 40, 25, 14), (fw, fh, cw, ch)
for y in range(ch):
    assert crop[y] == full[7 + y][5 * 12:30 * 12], y
PY
then pass "--region writes the crop of the full render, bit for bit"; else fail "--region crop (rc=$rc)"; fi
"$CLI" render "$TETRA" -W 48 -H 40 -q --region 5 7 49 21 -o "$DIR/x.png" 2> "$DIR/err"; rc=$?
expect "--region outside the image" 2 "--region 5 7 49 21 is not inside the 48x40 image"
"$CLI" render "$TETRA" -q --region 5 7 -o "$DIR/x.png" 2> "$DIR/err"; rc=$?
expect "--region with too few numbers" 2 "--region expects pixel numbers"

# ---- --ortho: parallel rays; the sphere's silhouette does not shrink with
# distance.  Pitch 4/40 = 0.1: pixel 29 of 41 is x = 0.9 (a hit at
# t = z - sqrt(1 - 0.81)), pixel 31 is x = 1.1 (background).
for z in 5 50; do
  nff "ortho$z.nff" "v\nfrom 0 0 $z\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 41 41\nl 1 1 5\ns 0 0 0 1\n"
  t=$("$CLI" pick "$DIR/ortho$z.nff" 29 20 --ortho 4 | sed -n 's/.* t \([0-9.]*\) .*/\1/p')
  bg=$("$CLI" pick "$DIR/ortho$z.nff" 31 20 --ortho 4)
  if python3 -c "import sys; sys.exit(abs($t - ($z - 0.19 ** 0.5)) > 1e-4)" && [ "$bg" = "pixel 31 20: background" ]; then
    pass "--ortho from z=$z: hit at t=$t, x=1.1 is background"
  else fail "--ortho from z=$z: t='$t' bg='$bg'"; fi
done
"$CLI" render --scene default --ortho -1 -q -o "$DIR/x.png" 2> "$DIR/err"; rc=$?
expect "--ortho needs a positive height" 2 "--ortho expects a view height > 0"

# ---- -q: nothing on stderr; without it a quick render also says nothing
# (no progress for renders under a second, none of it on stdout ever).
"$CLI" render --scene default -W 32 -H 24 -q -o "$DIR/q.png" > "$DIR/out" 2> "$DIR/err"; rc=$?
if [ $rc -eq 0 ] && [ ! -s "$DIR/err" ] && [ ! -s "$DIR/out" ]; then pass "-q is silent"; else fail "-q: rc=$rc $(cat "$DIR/err")"; fi

# ---- on a terminal (script(1) gives the CLI one): one line redrawn with
# carriage returns, ending at 100% and a newline; nothing of it with -q.
if command -v script >/dev/null 2>&1; then
  script -qec "'$CLI' render '$BALLS' -W 300 -H 300 --spp 2 --threads 1 -o '$DIR/tty.png'" /dev/null > "$DIR/tty" 2>&1
  if [ "$(tr -cd '\r' < "$DIR/tty" | wc -c)" -ge 2 ] && tr '\r' '\n' < "$DIR/tty" | grep -q '^rendering 100%  [0-9:]* elapsed, 0:00 left'; then
    pass "terminal: progress redrawn in place up to 100%"
  else fail "terminal progress: $(od -c "$DIR/tty" | head -3)"; fi
  script -qec "'$CLI' render '$BALLS' -W 64 -H 64 -q --threads 1 -o '$DIR/tty.png'" /dev/null > "$DIR/tty" 2>&1
  [ ! -s "$DIR/tty" ] && pass "terminal: -q prints nothing" || fail "terminal -q: $(cat "$DIR/tty")"
else pass "terminal progress: skipped (no script(1))"; fi

# ---- a long render, interrupted.  Without -q and with stderr not a
# terminal, a progress line appears after a second: it carries elapsed and
# remaining time, and it also tells us the signal handler is in place, so
# one SIGINT is enough.  (balls1 at 2048x2048 with 8x8 samples runs for
# minutes on one thread.)
long_render() {  # $1 = output, $2 = what stderr must show first, rest = extra options; leaves $pid
  out=$1; shown=$2; shift 2
  : > "$DIR/err"   # the last render's lines must not count: the & below may truncate it late
  "$CLI" render "$BALLS" -W 2048 -H 2048 --spp 8 --threads 1 -o "$out" "$@" 2> "$DIR/err" &
  pid=$!
  i=0
  while [ $i -lt 600 ] && ! grep -qE "$shown" "$DIR/err"; do sleep 0.1; i=$((i + 1)); done
}
"$CLI" render "$BALLS" -W 16 -H 12 -q -o "$DIR/keep.ppm" && cp "$DIR/keep.ppm" "$DIR/orig.ppm"

long_render "$DIR/keep.ppm" "rendering"
if grep -qE '^whitted: rendering [0-9]+% \([0-9]+:[0-9]{2} elapsed, about [0-9:]+ left\)$' "$DIR/err"; then
  pass "progress line in a log: $(head -1 "$DIR/err")"
else fail "no progress line in 60 s: $(cat "$DIR/err")"; fi
kill -INT $pid; wait $pid; rc=$?
expect "Ctrl-C exits 130" 130 "^whitted: interrupted; $DIR/keep.ppm left unchanged$"
cmp -s "$DIR/keep.ppm" "$DIR/orig.ppm" && pass "Ctrl-C keeps the old file" || fail "Ctrl-C changed the old file"
[ ! -e "$DIR/keep.partial.ppm" ] && pass "no partial file without --partial" || fail "partial file written unasked"

# A progress line past 0 % means the first rows are done (on a loaded machine the
# first line, at 0 %, can come before any row is).
long_render "$DIR/keep.ppm" "rendering [1-9]" --partial
kill -INT $pid; wait $pid; rc=$?
expect "--partial: exit 130" 130 "wrote the pixels rendered so far to $DIR/keep.partial.ppm, $DIR/keep.ppm left unchanged"
cmp -s "$DIR/keep.ppm" "$DIR/orig.ppm" && pass "--partial keeps the old file" || fail "--partial changed the old file"
# A whole 2048x2048 P6 file; its first row is rendered (the sky is not
# black), its last row not yet (black: the render stopped early).
if [ "$(head -c 17 "$DIR/keep.partial.ppm" | tr '\n' ' ')" = "P6 2048 2048 255 " ] &&
   [ "$(wc -c < "$DIR/keep.partial.ppm")" -eq $((17 + 2048 * 2048 * 3)) ]; then
  first=$(tail -c +18 "$DIR/keep.partial.ppm" | head -c 6144 | od -An -tu1 | tr -s ' \n' '\n' | sort -n | tail -1)
  last=$(tail -c 6144 "$DIR/keep.partial.ppm" | od -An -tu1 | tr -s ' \n' '\n' | sort -n | tail -1)
  if [ "$first" -gt 0 ] && [ "$last" -eq 0 ]; then pass "partial image: first row rendered, last row black"
  else fail "partial image: first row max $first, last row max $last"; fi
else fail "partial image is not a whole 2048x2048 PPM"; fi

# -q: no progress line to wait for; the handler is in place once the
# tiny scene is loaded, well within the second.
"$CLI" render "$BALLS" -W 2048 -H 2048 --spp 8 --threads 1 -o "$DIR/keep.ppm" -q 2> "$DIR/err" &
pid=$!
sleep 1.5
kill -TERM $pid; wait $pid; rc=$?
expect "SIGTERM exits 143" 143 "interrupted; $DIR/keep.ppm left unchanged"
if grep -q rendering "$DIR/err"; then fail "-q printed progress"; else pass "-q: no progress lines"; fi

# ---- a shell loop over scenes stops at Ctrl-C (the exit code is what
# `|| break` sees); the second scene is never started.
cat > "$DIR/loop.sh" <<EOF
for n in 1 2; do
  "$CLI" render "$BALLS" -W 2048 -H 2048 --spp 8 --threads 1 -o "$DIR/loop\$n.ppm" 2>> "$DIR/loop.err" || exit \$?
done
EOF
sh "$DIR/loop.sh" &
lpid=$!
i=0
while [ $i -lt 200 ] && ! grep -q rendering "$DIR/loop.err" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
pkill -INT -P $lpid
wait $lpid; rc=$?
if [ $rc -eq 130 ] && [ "$(grep -c interrupted "$DIR/loop.err")" -eq 1 ] && [ ! -e "$DIR/loop2.ppm" ]; then
  pass "a shell loop stops at Ctrl-C"
else fail "shell loop: rc=$rc, $(cat "$DIR/loop.err")"; fi

# ---- a file of 1 MiB or more is read in pieces on --threads threads
# (tools/nff_pieces.c): the same image as on one thread, and the same
# first error, on its line (header 4 lines, then 4 lines a triangle).
awk 'BEGIN { print "v\nfrom 0.5 -0.9 0.9\nat 0.5 0.45 0\nup 0 0 1\nangle 40\nhither 0.001\nresolution 32 32";
  print "l 2 -2 4\nf 0.7 0.6 0.45 0.8 0.2 20 0 0";
  for (i = 0; i < 24000; i++) { x = (i % 155) / 155; y = int(i / 155) / 155;
    printf "p 3\n%.6f %.6f %.6f\n%.6f %.6f %.6f\n%.6f %.6f %.6f\n", x, y, 0.1 * sin(9 * x), x + 0.0064, y,
      0.1 * cos(7 * y), x, y + 0.0064, 0.05 } }' > "$DIR/big.nff"
sed 's/^0.032258 0.832258 0.028626$/0.032258 0.832258 0.02x/' "$DIR/big.nff" > "$DIR/bad.nff"
"$CLI" render "$DIR/big.nff" -q --threads 1 -o "$DIR/big1.pfm" 2> "$DIR/err"; r1=$?
"$CLI" render "$DIR/big.nff" -q --threads 2 -o "$DIR/big2.pfm" 2>> "$DIR/err"; r2=$?
if [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ "$(wc -c < "$DIR/big.nff")" -gt 1048576 ] && cmp -s "$DIR/big1.pfm" "$DIR/big2.pfm"; then
  pass "a large file read in pieces on 2 threads renders as on 1"
else fail "large file on 1 and 2 threads: rc $r1 $r2, $(cat "$DIR/err")"; fi
bad_line=$(grep -n -- ' 0.02x$' "$DIR/bad.nff" | cut -d: -f1)
"$CLI" render "$DIR/bad.nff" -q --threads 1 -o "$DIR/bad1.png" 2> "$DIR/err1"; r1=$?
"$CLI" render "$DIR/bad.nff" -q --threads 2 -o "$DIR/bad2.png" 2> "$DIR/err2"; r2=$?
if [ -n "$bad_line" ] && [ $r1 -eq 1 ] && [ $r2 -eq 1 ] && cmp -s "$DIR/err1" "$DIR/err2" &&
   grep -q "bad.nff:$((bad_line - 1)): 'p' expects 3 vertices, got 0" "$DIR/err2" && [ ! -e "$DIR/bad2.png" ]; then
  pass "a large file's late error is the same on 2 threads, with its line"
else fail "large bad file: rc $r1 $r2, line $bad_line: $(cat "$DIR/err1") / $(cat "$DIR/err2")"; fi

ls -a "$DIR" | grep -q '\.tmp' && fail "temporary left: $(ls -a "$DIR" | grep '\.tmp')" || pass "no temporaries left"
if [ $fails -ne 0 ]; then echo "cli_usage: $fails failed"; exit 1; fi
echo "cli_usage: all passed"
