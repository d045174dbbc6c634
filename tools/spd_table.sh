#!/bin/sh
# spd_table.sh -- renders every standard-size SPD scene in SPD mode on one
# thread and prints a markdown table of primitives, times and ray counts
# (the table in docs/spd.md).  The images are kept for looking at.
#
#   tools/spd_table.sh [scene_dir] > table.md
#   WHITTED=build-nff/whitted PNG_DIR=/tmp/spd tools/spd_table.sh
#
# Times depend on the machine and its load; the counts do not.
set -eu
dir=${1:-../shared/scenes/spd}
bin=${WHITTED:-build-nff/whitted}
png=${PNG_DIR:-/tmp/spd_table}
scenes=${SCENES:-"balls gears mount rings teapot tetra tree"}
mkdir -p "$png"

printf '| scene | primitives | parse ms | build ms | trace ms | eye rays | eye hits | reflection | refraction | shadow | sphere tests | plane tests | triangle tests | polygon tests | cone tests | node visits |\n'
printf '|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n'
for s in $scenes; do
    out=$("$bin" render "$dir/$s.nff" --spd -q --stats -o "$png/$s.png" --threads 1)
    # "primitives 10 spheres, 0 planes, 2 triangles, 0 polygons, 0 cones, 3 lights"
    printf '%s\n' "$out" | awk -v scene="$s" '
        function v(k) { return val[k] }
        $1 == "preprocessing_ms" { gsub(/[(,)]/, " "); parse = $4; build = $6 }
        $1 == "trace_ms" { trace = $2 }
        $1 == "primitives" {
            gsub(/,/, "")
            prims = ""
            for (i = 2; i < NF; i += 2)
                if ($(i) != "0" && $(i + 1) != "lights") prims = prims (prims == "" ? "" : ", ") $(i) " " $(i + 1)
            total = $2 + $4 + $6 + $8 + $10
            lights = $12
        }
        NF == 2 { val[$1] = $2 }
        END {
            printf "| %s | %d (%s; %d lights) | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                scene, total, prims, lights, parse, build, trace,
                v("eye_rays"), v("eye_hits"), v("reflection_rays"), v("refraction_rays"), v("shadow_rays"),
                v("tests_sphere"), v("tests_plane"), v("tests_triangle"), v("tests_polygon"), v("tests_cone"),
                v("node_visits")
        }'
done
