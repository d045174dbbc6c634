#!/bin/sh
# check_layers.sh OBJ... -- calls between the core's objects go down the
# layers only (docs/architecture.md).  From nm: the file that defines each
# global symbol, the files that use it, so the file-to-file edges; any
# edge the table below does not allow fails, and so does a core file that
# has no layer.  `make check-layers` runs it on the core objects; so does
# `make test`.
set -eu

# ---- which layer each core file (object name without .o) is in.  block:
# built of other kinds (the leaf blocks of four, a mesh's triangles).  A
# kind's file is src/<name>.c of its row in src/kind_table.h, in the kind
# layer unless the cases below place it elsewhere (mesh.c is the API's).
here=$(dirname "$0")
kinds=" $(sed -n 's/^ *K([A-Z0-9_]*, *\([a-z0-9_]*\),.*/\1/p' "$here/../src/kind_table.h" | tr '\n' ' ')"
[ "$kinds" != " " ] || { echo "check_layers.sh: no kind rows in src/kind_table.h" >&2; exit 2; }
layer_of() {
    case "$1" in
    util | decimal) echo util ;;
    planar) echo planar ;;
    star) echo kind ;;      # the polygon row's stars
    triangle4 | sphere4 | mesh_geom) echo block ;;
    kind | hit | sah_build | sah_build_avx2 | bvh_build | refit | bvh_traverse | bvh_traverse_avx2 | bvh_dispatch | frustum) echo accel ;;
    mesh_build | mesh_traverse | mesh_traverse_avx2 | group_build | group_traverse | group_traverse_avx2) echo accel ;;
    shade | light | optics | offset | rng | camera | texture) echo shade ;;
    scene | recentre | mesh | instance | group | update | render | layers | query | settings | status) echo api ;;
    nff | nff_bound | nff_piece | builtin) echo load ;;
    *) case "$kinds" in *" $1 "*) echo kind ;; *) echo none ;; esac ;;
    esac
}

# ---- the allowed edges: layer of the caller, layer of the callee, symbol.
# Kinds do not call each other; loaders call the public rt_* API only.
allowed() {
    case "$1:$2" in
    planar:util) return 0 ;;
    kind:planar | kind:util) return 0 ;;
    block:kind | block:planar | block:util) return 0 ;;
    accel:accel | accel:block | accel:kind | accel:planar | accel:util) return 0 ;;
    shade:shade | shade:accel | shade:util) return 0 ;;
    api:api | api:shade | api:accel | api:block | api:kind | api:planar | api:util) return 0 ;;
    load:util) return 0 ;;
    load:api) case "$3" in rt_*) return 0 ;; esac ;;
    # a public call that lives in a lower layer's file (rt_camera_ray in camera.c)
    load:shade) case "$3" in rt_*) return 0 ;; esac ;;
    esac
    return 1
}

[ $# -gt 0 ] || { echo "check_layers.sh: no objects given" >&2; exit 2; }
tmp=${TMPDIR:-/tmp}/check_layers.$$
trap 'rm -f "$tmp".*' EXIT
: > "$tmp.def"
: > "$tmp.use"
bad=0
for o in "$@"; do
    f=$(basename "$o" .o)
    if [ "$(layer_of "$f")" = none ]; then
        echo "check-layers: src/$f.c has no layer: add it to tools/check_layers.sh (and docs/architecture.md)"
        bad=1
    fi
    nm --defined-only "$o" | awk -v f="$f" '$2 ~ /^[TDBRCGSV]$/ {print $3, f}' >> "$tmp.def"
    nm --undefined-only "$o" | awk -v f="$f" '{print $NF, f}' >> "$tmp.use"
done
sort -o "$tmp.def" "$tmp.def"
sort -o "$tmp.use" "$tmp.use"
# symbol user definer, for symbols defined in another core object
join "$tmp.use" "$tmp.def" | awk '$2 != $3' > "$tmp.edges"
n=0
while read -r sym from to; do
    n=$((n + 1))
    lf=$(layer_of "$from")
    lt=$(layer_of "$to")
    if ! allowed "$lf" "$lt" "$sym"; then
        echo "check-layers: $from.o ($lf) calls $sym of $to.o ($lt): not an allowed edge"
        bad=1
    fi
done < "$tmp.edges"
[ $bad = 0 ] || exit 1
echo "check-layers: $n uses across $# objects, all down the layers"
