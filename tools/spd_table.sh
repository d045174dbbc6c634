#!/bin/sh
# spd_table.sh -- renders every standard-size SPD scene in SPD mode on one
# thread and prints a markdown table of primitives, times and ray counts
# (the table in docs/spd.md).  The images are kept for looking at.
#
#   tools/spd_table.sh [scene_dir] > table.md
#   WHITTED=build-nff/whitted PNG_DIR=/tmp/spd REPEAT=3 tools/spd_table.sh
#
# Each scene runs REPEAT times (default 1); the table shows the smallest
# time of each kind (the least disturbed run) and fails if any count
# differs between runs.  Times depend on the machine and its load; the
# counts do not.
set -eu
dir=${1:-scenes/spd}
bin=${WHITTED:-build-nff/whitted}
png=${PNG_DIR:-/tmp/spd_table}
repeat=${REPEAT:-1}
scenes=${SCENES:-"balls gears mount rings teapot tetra tree"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$png"

printf '| scene | NFF objects | stored as | parse ms | build ms | trace ms | eye rays | eye hits | reflection | refraction | shadow | sphere tests | plane tests | triangle tests | polygon tests | cone tests | node visits |\n'
printf '|---|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n'
for s in $scenes; do
    # NFF's own primitive count: the s, c, p and pp entities of the file.
    objects=$(grep -cE '^(s|c|p|pp)([[:space:]]|$)' "$dir/$s.nff" || true)
    r=1
    while [ "$r" -le "$repeat" ]; do
        "$bin" render "$dir/$s.nff" --spd -q --stats -o "$png/$s.png" --threads 1 > "$tmp/$s.$r"
        r=$((r + 1))
    done
    # Lines look like "trace_ms 123.4 (1 threads)", "eye_rays 263169",
    # "preprocessing_ms 1.2 (parse 0.4, build 0.8)" and
    # "primitives 10 spheres, 0 planes, 2 triangles, 0 polygons, 0 cones, 3 lights".
    awk -v scene="$s" -v objects="$objects" '
        function keep_min(k, x) { if (!(k in best) || x + 0 < best[k] + 0) best[k] = x }
        FNR == 1 { run++ }
        $1 == "preprocessing_ms" { gsub(/[(,)]/, " "); keep_min("parse", $4); keep_min("build", $6); next }
        $1 == "trace_ms" { keep_min("trace", $2); next }
        $1 == "primitives" {
            gsub(/,/, "")
            stored = ""
            for (i = 2; i < NF; i += 2)
                if ($(i) != "0") stored = stored (stored == "" ? "" : ", ") $(i) " " $(i + 1)
            next
        }
        NF == 2 {
            if (run == 1) val[$1] = $2
            else if (val[$1] != $2) { printf "%s: %s differs between runs (%s, %s)\n", scene, $1, val[$1], $2 > "/dev/stderr"; bad = 1 }
        }
        END {
            if (bad) exit 1
            printf "| %s | %d | %s | %.2f | %.2f | %.0f | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                scene, objects, stored, best["parse"], best["build"], best["trace"],
                val["eye_rays"], val["eye_hits"], val["reflection_rays"], val["refraction_rays"], val["shadow_rays"],
                val["tests_sphere"], val["tests_plane"], val["tests_triangle"], val["tests_polygon"], val["tests_cone"],
                val["node_visits"]
        }' "$tmp/$s".*
done
