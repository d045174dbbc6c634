#!/bin/sh
# cli_atomic.sh CLI SCENES -- the CLI never loses a good output file: it
# writes a temporary file next to the target and renames it on success, so
# a failed or interrupted render leaves the old file byte for byte and no
# temporary behind.  Run by `make test-cli` (mk/hardening.mk).
#   CLI     path of build/whitted
#   SCENES  the scenes directory (holds spd/sizes/balls1.nff)
set -u
CLI=${1:?usage: cli_atomic.sh CLI SCENES}
SCENES=${2:?usage: cli_atomic.sh CLI SCENES}
BALLS=$SCENES/spd/sizes/balls1.nff
DIR=$(mktemp -d "${TMPDIR:-/tmp}/whitted-cli.XXXXXX")
trap 'rm -rf "$DIR"' EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

# Only the files we expect are in $DIR: no *.tmp* left behind.
no_temporaries() {
  if ls -a "$DIR" | grep -q '\.tmp'; then fail "$1: temporary file left: $(ls -a "$DIR" | grep '\.tmp')"; else pass "$1: no temporary left"; fi
}

# 1. A render writes the file, for each format, and leaves no temporary.
for ext in png ppm pfm; do
  if "$CLI" render "$BALLS" -W 16 -H 12 -q --threads 1 -o "$DIR/good.$ext" && [ -s "$DIR/good.$ext" ]; then
    pass "render writes .$ext"
  else
    fail "render writes .$ext"
  fi
done
no_temporaries "after good renders"
# The PPM header says what was asked: the file is complete, not truncated.
if [ "$(head -c 2 "$DIR/good.ppm")" = "P6" ] && [ "$(wc -c < "$DIR/good.ppm")" -eq $((13 + 16 * 12 * 3)) ]; then
  pass "ppm is complete (header + 16*12*3 bytes)"
else
  fail "ppm is complete (got $(wc -c < "$DIR/good.ppm") bytes)"
fi

cp "$DIR/good.ppm" "$DIR/keep.ppm"
cp "$DIR/good.pfm" "$DIR/keep.pfm"
cp "$DIR/good.ppm" "$DIR/orig.ppm"
cp "$DIR/good.pfm" "$DIR/orig.pfm"

# 2. Input errors before rendering leave the old file.
printf 'p 2000000000\n' > "$DIR/absurd.nff"
printf 's 0 0 0 nan\n' > "$DIR/nan.nff"
for bad in "$DIR/absurd.nff" "$DIR/nan.nff" "$DIR/missing.nff"; do
  "$CLI" render "$bad" -W 16 -H 12 -q -o "$DIR/keep.ppm" 2> "$DIR/err.txt"
  rc=$?
  if [ $rc -eq 1 ] && cmp -s "$DIR/keep.ppm" "$DIR/orig.ppm" && [ "$(wc -l < "$DIR/err.txt")" -eq 1 ]; then
    pass "bad input $(basename "$bad"): exit 1, one-line message, old file kept"
  else
    fail "bad input $(basename "$bad"): rc=$rc, $(cat "$DIR/err.txt")"
  fi
done
"$CLI" render "$BALLS" --depth 65 -q -o "$DIR/keep.ppm" 2>/dev/null
rc=$?
if [ $rc -eq 2 ] && cmp -s "$DIR/keep.ppm" "$DIR/orig.ppm"; then pass "usage error: exit 2, old file kept"; else fail "usage error (rc=$rc)"; fi

# 3. A write that fails half-way (file size limit: fwrite gets EFBIG once
# SIGXFSZ is ignored) leaves the old file and removes the temporary.
( trap '' XFSZ; ulimit -f 8; exec "$CLI" render "$BALLS" -W 128 -H 128 -q --threads 1 -o "$DIR/keep.pfm" ) 2> "$DIR/err.txt"
rc=$?
if [ $rc -eq 1 ] && cmp -s "$DIR/keep.pfm" "$DIR/orig.pfm"; then
  pass "write failing half-way: exit 1, old file kept ($(cat "$DIR/err.txt"))"
else
  fail "write failing half-way: rc=$rc, $(cat "$DIR/err.txt")"
fi
no_temporaries "after a failed write"

# 4. A target that cannot be renamed onto (a directory) fails cleanly.
mkdir "$DIR/adir.ppm"
"$CLI" render "$BALLS" -W 8 -H 8 -q -o "$DIR/adir.ppm" 2>/dev/null
rc=$?
if [ $rc -eq 1 ] && [ -d "$DIR/adir.ppm" ]; then pass "rename onto a directory: exit 1"; else fail "rename onto a directory (rc=$rc)"; fi
rmdir "$DIR/adir.ppm"
no_temporaries "after a failed rename"

# 5. SIGINT during a long render: exit 130, old file kept, no temporary.  The
# render would take minutes (balls1 at 2048x2048, 8x8 samples per pixel).
# A background job of a non-interactive shell starts with SIGINT ignored
# until the CLI installs its handler (after loading), so SIGINT is sent
# again until the CLI says it stopped.
"$CLI" render "$BALLS" -W 2048 -H 2048 --spp 8 -q --threads 1 -o "$DIR/keep.ppm" 2> "$DIR/err.txt" &
pid=$!
sleep 1
i=0
while [ $i -lt 40 ] && ! grep -q interrupted "$DIR/err.txt"; do
  kill -INT $pid 2>/dev/null
  sleep 0.25
  i=$((i + 1))
done
wait $pid
rc=$?
if [ $rc -eq 130 ] && cmp -s "$DIR/keep.ppm" "$DIR/orig.ppm"; then
  pass "SIGINT: exit $rc, old file kept ($(tr -d '\n' < "$DIR/err.txt"))"
else
  fail "SIGINT: rc=$rc, $(cat "$DIR/err.txt")"
fi
no_temporaries "after SIGINT"

if [ $fails -ne 0 ]; then echo "cli_atomic: $fails failed"; exit 1; fi
echo "cli_atomic: all passed"
