#!/bin/sh
# The feature table of docs/fidelity.md: the built-in exhibit drawn by the kiosk with issue 21's features added
# one at a time (cumulatively, from the paper's one pass to the high level), each against the full ray-traced
# truth, at the poses and lightings of run.sh, then in the built-in gallery's light.
#   tools/fidelity/features.sh [BUILD_DIR] [OUT_DIR] [SIZE] [SPP]
# Prints a Markdown table; every run's pictures and fidelity.json land in OUT_DIR/<case>/<variant>/.
set -eu
build=${1:-build/release}
out=${2:-build/fidelity-features}
size=${3:-1280x720}
spp=${4:-16}
urushi="$build/kiosk/urushi"
[ -x "$urushi" ] || { echo "features.sh: $urushi not built (cmake --build $build --target urushi)" >&2; exit 1; }
here=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out/exhibits"

# name | the exhibit's quality object (each row adds one feature to the one above)
variants='paper|{"level": "low"}
+ anisotropic 16x|{"level": "low", "anisotropy": 16}
+ 4x multisampling|{"level": "low", "anisotropy": 16, "samples": 4}
+ every light’s shadow|{"level": "low", "anisotropy": 16, "samples": 4, "shadows": true, "shadow_lights": "every", "shadow_map_size": 512, "shadow_min_share": 0.09}
+ coat transmittance|{"level": "low", "anisotropy": 16, "samples": 4, "shadows": true, "shadow_lights": "every", "shadow_map_size": 512, "shadow_min_share": 0.09, "coat_transmittance": true}
+ reflections (high)|{"level": "high"}
'
# name | pose, lights and room (light specifications written with '_' for their spaces)
cases='home|
turned|--yaw 60 --pitch 40
close|--distance 0.3
near-axis|--lights directional_0.05,0.08,1_intensity_3
grazing|--room-lights directional_1,0.14,0.1_intensity_3
behind|--room-lights directional_0,0.6,-1_intensity_3
lamp|--room-lights point_0.12,0.25,0.1_intensity_0.25_falloff_0,0,1
gallery, home|--environment gallery
gallery, grazing|--environment gallery --room-lights directional_1,0.14,0.1_intensity_3
'

echo "| case | kiosk | metal mean ΔE | metal p99 | metal >5 | lacquer mean ΔE | lacquer p99 | lacquer >5 |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
echo "$cases" | while IFS='|' read -r name pose; do
  [ -n "$name" ] || continue
  echo "$variants" | while IFS='|' read -r variant quality; do
    [ -n "$variant" ] || continue
    slug=$(echo "$variant" | tr -c 'a-zA-Z0-9\n' '-')
    exhibit="$out/exhibits/$slug.json"
    # The built-in exhibit's file with the variant's quality as its first key.
    sed "1a\\  \"quality\": $quality," "$here/exhibits/builtin.json" >"$exhibit"
    dir="$out/$(echo "$name" | tr -c 'a-zA-Z0-9\n-' '-')/$slug"
    args=$(echo "$pose" | tr '_' '\036')  # keep the specifications' spaces out of word splitting
    set -f
    # shellcheck disable=SC2086
    line=$(IFS=' '; set -- $args; for a in "$@"; do printf '%s\n' "$a"; done | tr '\036' ' ' |
           { set --; while IFS= read -r a; do set -- "$@" "$a"; done
             "$urushi" fidelity --exhibit "$exhibit" --size "$size" --spp "$spp" "$@" --out "$dir" 2>/dev/null; })
    set +f
    echo "$line" | awk -v c="$name" -v v="$variant" '{
      split($0, parts, " \\| ");
      for (k = 1; k <= 2; ++k) { n = split(parts[k], f, " "); for (i = 1; i <= n; ++i) { split(f[i], kv, "="); val[k, kv[1]] = kv[2] } }
      printf "| %s | %s | %.2f | %.1f | %s | %.2f | %.1f | %s |\n", c, v, val[1,"mean"], val[1,"p99"], val[1,"over5"], val[2,"mean"], val[2,"p99"], val[2,"over5"] }'
  done
done
