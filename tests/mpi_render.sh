#!/bin/sh
# mpi_render.sh CLI MPI_CLI SCENES -- whitted-mpi against whitted: the same
# float image (PFM, byte for byte) and the same ray counts for 1, 2 and 3
# ranks of 1 and 2 threads; --frames against renders of files that hold
# each camera; failures on one rank reported once by rank 0, with a
# non-zero exit and the old output kept.  Run by `make test-mpi`.
set -u
CLI=${1:?usage: mpi_render.sh CLI MPI_CLI SCENES}
MPI=${2:?usage: mpi_render.sh CLI MPI_CLI SCENES}
SCENES=${3:?usage: mpi_render.sh CLI MPI_CLI SCENES}
DIR=$(mktemp -d "${TMPDIR:-/tmp}/whitted-mpi.XXXXXX")
trap 'rm -rf "$DIR"' EXIT
# Open MPI refuses root without these (CI runs as root); -q keeps its own
# banners out of our one-line errors; --oversubscribe
# lets 3 ranks share a 2-core machine.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
RUN="mpirun --oversubscribe -q"
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
counts() { grep -E '^(eye_rays|eye_hits|reflection_rays|refraction_rays|shadow_rays|max_stack) ' "$1"; }

# 1. Images and ray counts equal the single process's.
same_as_single() { # label, then the render arguments (no -o)
  label=$1; shift
  "$CLI" render "$@" -q --stats -o "$DIR/one.pfm" > "$DIR/one.txt" || { fail "$label: whitted failed"; return; }
  for np in 1 2 3; do
    for th in 1 2; do
      $RUN -np $np "$MPI" render "$@" -q --stats --threads $th -o "$DIR/m.pfm" > "$DIR/m.txt" 2> "$DIR/m.err"
      st=$?
      if [ $st -ne 0 ]; then fail "$label: $np ranks x $th threads: exit $st ($(head -c 300 "$DIR/m.err"))"; continue; fi
      if cmp -s "$DIR/one.pfm" "$DIR/m.pfm"; then pass "$label: $np ranks x $th threads: image bit-identical"
      else fail "$label: $np ranks x $th threads: image differs"; fi
      if counts "$DIR/one.txt" > "$DIR/c1" && counts "$DIR/m.txt" > "$DIR/c2" && [ -s "$DIR/c1" ] && cmp -s "$DIR/c1" "$DIR/c2"
      then pass "$label: $np ranks x $th threads: ray counts equal"
      else fail "$label: $np ranks x $th threads: ray counts differ"; diff "$DIR/c1" "$DIR/c2"; fi
    done
  done
}
same_as_single "gears --spd" "$SCENES/spd/sizes/gears2.nff" --spd -W 96 -H 80
same_as_single "balls spp 2" "$SCENES/spd/sizes/balls2.nff" -W 130 -H 70 --spp 2
same_as_single "built-in default, odd tile" --scene default -W 101 -H 77
# A tile side that does not divide the image, and a tile larger than it.
for t in 8 24 4096; do
  if $RUN -np 2 "$MPI" render --scene default -W 101 -H 77 -q --tile $t -o "$DIR/t.pfm" &&
     "$CLI" render --scene default -W 101 -H 77 -q -o "$DIR/t1.pfm" && cmp -s "$DIR/t.pfm" "$DIR/t1.pfm"
  then pass "--tile $t: image bit-identical"; else fail "--tile $t: image differs"; fi
done

# 2. --frames: frame i equals a render of the scene file whose `v` block
# holds camera i (a second way to the same camera), in both programs.
BASE=$SCENES/spd/sizes/balls1.nff
cat > "$DIR/path.txt" <<EOF
# from            at          up      fov
2.1 1.3 1.7       0 0 0       0 0 1   45
-2.0 1.5 1.2      0 0 0.1     0 0 1   40

1.0 -2.4 0.9      0 0 0       0 0 1   50
EOF
i=0
grep -vE '^(#|$)' "$DIR/path.txt" | while read -r fx fy fz ax ay az ux uy uz fov; do
  # The v block of the file replaced by this camera (hither 0.01 and the
  # resolution as balls1.nff has them).
  awk -v f="$fx $fy $fz" -v a="$ax $ay $az" -v u="$ux $uy $uz" -v fov="$fov" '
    /^v/ {inv=1; print; next}
    inv && /^from/ {print "from " f; next}
    inv && /^at/ {print "at " a; next}
    inv && /^up/ {print "up " u; next}
    inv && /^angle/ {print "angle " fov; next}
    inv && /^resolution/ {inv=0}
    {print}' "$BASE" > "$DIR/cam$i.nff"
  "$CLI" render "$DIR/cam$i.nff" -W 64 -H 48 -q -o "$DIR/ref$(printf %04d $i).pfm"
  i=$((i + 1))
done
if "$CLI" render "$BASE" -W 64 -H 48 -q --frames "$DIR/path.txt" -o "$DIR/one.pfm" &&
   $RUN -np 3 "$MPI" render "$BASE" -W 64 -H 48 -q --threads 1 --frames "$DIR/path.txt" -o "$DIR/mpi%03d.pfm"; then
  ok=1
  for i in 0 1 2; do
    n4=$(printf %04d $i); n3=$(printf %03d $i)
    cmp -s "$DIR/ref$n4.pfm" "$DIR/one$n4.pfm" || { ok=0; echo "  frame $i: whitted --frames differs from the file's camera"; }
    cmp -s "$DIR/ref$n4.pfm" "$DIR/mpi$n3.pfm" || { ok=0; echo "  frame $i: whitted-mpi --frames differs"; }
  done
  [ ! -e "$DIR/one0003.pfm" ] || { ok=0; echo "  a fourth frame was written"; }
  [ $ok = 1 ] && pass "--frames: 3 frames equal renders of the files' cameras (whitted and 3 ranks)" || fail "--frames"
else fail "--frames: exit non-zero"; fi
printf '1 2 3  0 0 0  0 0 1\n' > "$DIR/bad.txt"
msg=$("$CLI" render "$BASE" -q --frames "$DIR/bad.txt" -o "$DIR/x.png" 2>&1); st=$?
case "$msg" in *"bad.txt:1: expected 10 numbers"*) [ $st = 1 ] && pass "--frames: short line named ($msg)" || fail "--frames short line: exit $st";;
  *) fail "--frames short line: '$msg'";; esac

# 3. Failures: one line from rank 0, exit 1, the old output kept.
printf 'old' > "$DIR/keep.png"
printf 'v\nfrom 0 0 1\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0\nresolution 8 8\ns 0 0 0\n' > "$DIR/broken.nff"
msg=$($RUN -np 3 "$MPI" render "$DIR/broken.nff" -q -o "$DIR/keep.png" 2>&1); st=$?
lines=$(printf '%s\n' "$msg" | grep -c 'whitted')
case "$msg" in *"broken.nff:8:"*) [ $st -ne 0 ] && [ "$lines" = 1 ] && [ "$(cat "$DIR/keep.png")" = old ] &&
    pass "parse error: one line ($msg), exit $st, old file kept" || fail "parse error: exit $st, $lines lines";;
  *) fail "parse error message: '$msg'";; esac
# Rank 2 alone lacks the memory (MPMD launch: its own environment).
msg=$($RUN -np 2 "$MPI" render "$SCENES/spd/sizes/balls1.nff" -q -o "$DIR/keep.png" : \
      -np 1 env WHITTED_MEM_AVAILABLE=1000 "$MPI" render "$SCENES/spd/sizes/balls1.nff" -q -o "$DIR/keep.png" 2>&1); st=$?
case "$msg" in "whitted: rank 2: balls1.nff: the scene needs "*" bytes, this machine has 1000 available")
    [ $st -ne 0 ] && [ "$(cat "$DIR/keep.png")" = old ] && pass "rank 2 out of memory: reported by rank 0 before rendering, exit $st" ||
    fail "out of memory: exit $st";;
  *) fail "out of memory message: '$msg'";; esac
# A rank killed mid-render: the job ends non-zero, the old file is kept.
# The ranks carry this run's tag, so that only our own rank 2 is killed
# when other test runs share the machine.
TAG="mpi_render_$$_$(date +%s%N)"
WHITTED_TEST_TAG=$TAG $RUN -x WHITTED_TEST_TAG -np 3 "$MPI" render "$SCENES/spd/sizes/balls2.nff" --spp 4 -W 600 -H 600 --threads 1 -q -o "$DIR/keep.png" \
  > "$DIR/kill.out" 2>&1 &
job=$!
victim=
for _ in $(seq 1 100); do
  for p in $(pgrep -f "whitted-mpi render" 2>/dev/null); do
    env=$(tr '\0' '\n' < /proc/$p/environ 2>/dev/null)
    printf '%s\n' "$env" | grep -qx "WHITTED_TEST_TAG=$TAG" && printf '%s\n' "$env" | grep -qx 'OMPI_COMM_WORLD_RANK=2' && victim=$p
  done
  [ -n "$victim" ] && break
  sleep 0.1
done
sleep 0.5
[ -n "$victim" ] && kill -9 "$victim"
wait $job; st=$?
# Our ranks say one line; mpirun may add its own (under load Open MPI 4.1
# sometimes prints a warning about the killed process), so count only ours.
msg=$(grep -c '^whitted:' "$DIR/kill.out")
if [ -n "$victim" ] && [ $st -ne 0 ] && [ "$(cat "$DIR/keep.png")" = old ] && ! ls -a "$DIR" | grep -q '\.tmp' &&
   [ "$msg" = 1 ] && grep -q "^whitted: stopped by SIGTERM (a rank died, or the job was killed); .*keep.png left unchanged$" "$DIR/kill.out"
then pass "rank 2 killed: job exit $st, one line from rank 0 ($(cat "$DIR/kill.out")), old file kept, no temporary"
else fail "rank 2 killed: victim '$victim', exit $st, output: $(head -c 300 "$DIR/kill.out")"; fi

# Ctrl-C on mpirun: Open MPI's mpirun SIGTERMs every rank (its "Signal
# Propagation"), so rank 0 sees SIGTERM, says so in one line and keeps the
# old file; the job's status is mpirun's own, 1 (Open MPI 4.1 returns 1
# when it is interrupted, whatever the ranks exit with -- checked with
# ranks that exit 130 on SIGTERM), not the CLI's 130: a shell loop must
# test for non-zero, as docs/distributed.md says.
printf 'old' > "$DIR/keep.png"
$RUN -np 2 "$MPI" render "$SCENES/spd/sizes/balls2.nff" --spp 4 -W 1500 -H 1500 --threads 1 -q -o "$DIR/keep.png" \
  > "$DIR/int.out" 2>&1 &
job=$!
started=
for _ in $(seq 1 100); do
  [ "$(pgrep -P "$job" -f "whitted-mpi render" 2>/dev/null | wc -l)" -ge 2 ] && { started=1; break; }
  sleep 0.1
done
sleep 1
kill -INT "$job"
wait $job; st=$?
if [ -n "$started" ] && [ $st -ne 0 ] && [ "$(cat "$DIR/keep.png")" = old ] && ! ls -a "$DIR" | grep -q '\.tmp' &&
   [ "$(grep -c '^whitted:' "$DIR/int.out")" = 1 ] &&
   grep -q "^whitted: stopped by SIGTERM (a rank died, or the job was killed); .*keep.png left unchanged$" "$DIR/int.out"
then pass "SIGINT to mpirun: job exit $st (mpirun's own), one line from rank 0, old file kept, no temporary"
else fail "SIGINT to mpirun: started '$started', exit $st, output: $(head -c 300 "$DIR/int.out")"; fi

[ $fails = 0 ] && echo "mpi_render: all passed" || { echo "mpi_render: $fails failed"; exit 1; }
