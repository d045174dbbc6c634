#!/bin/sh
# mpi_scaling.sh [SIZE] [SCENE...] -- whitted-mpi scaling on this machine:
# the threaded single process against 1, 2 and 3 ranks of 1 thread, each
# run REPEAT times (median of the trace times), with rank 0's tile and
# message counts.  Prints a markdown table (docs/distributed.md).
set -eu
SIZE=${1:-2048}; shift 2>/dev/null || true
REPEAT=${REPEAT:-3}
B=${B:-build}
[ $# -gt 0 ] || set -- scenes/spd/balls.nff scenes/spd/gears.nff
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
OUT=$(mktemp -d); trap 'rm -rf "$OUT"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
trace_ms() { awk '/^trace_ms/ {print $2}' "$1"; }
echo "| scene | ${SIZE}x${SIZE} | trace ms (median of $REPEAT) | speed-up vs 1 rank | efficiency per rank | tiles by rank 0 | bytes per tile | rank 0 assembling ms |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
for scene in "$@"; do
  name=$(basename "$scene" .nff)
  for i in $(seq $REPEAT); do "$B/whitted" render "$scene" -W $SIZE -H $SIZE -q --stats -o $OUT/a.pfm > $OUT/s$i.txt; trace_ms $OUT/s$i.txt; done | median > $OUT/single
  echo "| $name | whitted, $(nproc) threads | $(cat $OUT/single) | | | | | |"
  for np in 1 2 3; do
    for i in $(seq $REPEAT); do
      mpirun -q --oversubscribe -np $np "$B/whitted-mpi" render "$scene" -W $SIZE -H $SIZE -q --stats --threads 1 -o $OUT/m.pfm > $OUT/m$np-$i.txt
      cmp -s $OUT/a.pfm $OUT/m.pfm || { echo "image differs at $np ranks" >&2; exit 1; }
      trace_ms $OUT/m$np-$i.txt
    done | median > $OUT/t$np
    f=$OUT/m$np-1.txt
    t1=$(cat $OUT/t1); tn=$(cat $OUT/t$np)
    echo "| $name | $np ranks x 1 thread | $tn | $(echo "$t1 $tn" | awk '{printf "%.2f", $1/$2}') | $(echo "$t1 $tn $np" | awk '{printf "%.2f", $1/$2/$3}') | $(awk '/^mpi_tiles/ {print $9 " of " $2}' $f | tr -d ")") | $(awk '/^mpi_bytes_received/ {print $2 ? substr($3,2) : "-"}' $f) | $(awk '/^mpi_assemble_ms/ {print $2}' $f) |"
  done
done
