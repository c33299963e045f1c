#!/bin/sh
# The measurements of docs/fidelity.md: the built-in exhibit rendered by the kiosk (the paper's one pass, the low
# quality level) and by the ray tracer at the poses and lightings below, first against the full truth, then with
# the tracer given the kiosk's approximations one at a time (cumulatively), so that what each costs can be read off.
#   tools/fidelity/run.sh [BUILD_DIR] [OUT_DIR] [SIZE] [SPP]
# Prints a Markdown table; every case's pictures and fidelity.json land in OUT_DIR/<case>/<variant>/.
set -eu
build=${1:-build/release}
out=${2:-build/fidelity}
size=${3:-1280x720}
spp=${4:-16}
urushi="$build/kiosk/urushi"
[ -x "$urushi" ] || { echo "run.sh: $urushi not built (cmake --build $build --target urushi)" >&2; exit 1; }

# name | pose and lights
cases='home|
turned|--yaw 60 --pitch 40
close|--distance 0.3
near-axis|--lights directional_0.05,0.08,1_intensity_3
grazing|--room-lights directional_1,0.14,0.1_intensity_3
behind|--room-lights directional_0,0.6,-1_intensity_3
lamp|--room-lights point_0.12,0.25,0.1_intensity_0.25_falloff_0,0,1
'

variants='truth|
no-shadows|--no-shadows
no-coat-T|--no-shadows --no-coat-transmission
distant-lights|--no-shadows --no-coat-transmission --distant-lights
kiosk-model|--kiosk-model
kiosk-model, kiosk 4x4 supersampled|--kiosk-model --kiosk-supersample 4
'

echo "| case | tracer given | metal mean ΔE | metal p99 | metal >5 | lacquer mean ΔE | lacquer p99 | lacquer >5 |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
echo "$cases" | while IFS='|' read -r name pose; do
  [ -n "$name" ] || continue
  echo "$variants" | while IFS='|' read -r variant flags; do
    [ -n "$variant" ] || continue
    dir="$out/$name/$(echo "$variant" | tr -c 'a-zA-Z0-9\n-' '-')"
    # Light specifications carry spaces; the table above writes them with '_'.
    set -- $pose
    line=$(if [ $# -ge 2 ] && { [ "$1" = "--lights" ] || [ "$1" = "--room-lights" ]; }; then
             "$urushi" fidelity --quality low --size "$size" --spp "$spp" $flags "$1" "$(echo "$2" | tr '_' ' ')" --out "$dir" 2>/dev/null
           else
             "$urushi" fidelity --quality low --size "$size" --spp "$spp" $flags $pose --out "$dir" 2>/dev/null
           fi)
    echo "$line" | awk -v c="$name" -v v="$variant" '{
      split($0, parts, " \\| ");
      for (k = 1; k <= 2; ++k) { n = split(parts[k], f, " "); for (i = 1; i <= n; ++i) { split(f[i], kv, "="); val[k, kv[1]] = kv[2] } }
      printf "| %s | %s | %.2f | %.1f | %s | %.2f | %.1f | %s |\n", c, v, val[1,"mean"], val[1,"p99"], val[1,"over5"], val[2,"mean"], val[2,"p99"], val[2,"over5"] }'
  done
done
