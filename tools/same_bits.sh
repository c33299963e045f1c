#!/usr/bin/env bash
# Renders every scene and exhibit with two builds of urushi and compares the files byte for byte: the proof that a
# change which should move no pixel moved none. Each case runs at 1, 2 and 3 threads, so a result that depends on
# how work is split shows up as well.
#   tools/same_bits.sh [--targets "SCALAR SSE4 AVX2 AVX3"] [--threads "1 2 3"] [--emulator CMD] OLD_BUILD NEW_BUILD
#                      [OUT_DIR]
#   e.g. tools/same_bits.sh /tmp/old/build/release build/release
# OLD_BUILD and NEW_BUILD are build folders (kiosk/urushi and kiosk/urushi-kiosk inside). With --targets, every
# case runs once per instruction set named, the new build capped at it (URUSHI_SIMD, core/base/simd_targets.h),
# against the old build as it dispatches. With --emulator, the new build's programs run through CMD: an ARM64
# build against an x86-64 one, e.g. --targets "NEON SVE SVE2" --emulator "qemu-aarch64-static -L /"
# build/release build/arm64 (tools/arm64.sh); --threads "2" then saves two thirds of the emulated runs. Prints
# one line per case and a closing "N passed, N failed" line; exits non-zero if any output differs or fails.
set -uo pipefail
cd "$(dirname "$0")/.."
targets=best threads="1 2 3" emulator=()
while [ $# -gt 0 ]; do
  case "$1" in
    --targets) targets=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --emulator) read -r -a emulator <<<"$2"; shift 2 ;;
    *) break ;;
  esac
done
usage="usage: tools/same_bits.sh [--targets LIST] [--threads LIST] [--emulator CMD] OLD_BUILD NEW_BUILD [OUT_DIR]"
[ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
old=$1 new=$2 out=${3:-$(mktemp -d)}
for b in "$old" "$new"; do
  for p in urushi urushi-kiosk; do
    [ -x "$b/kiosk/$p" ] || { echo "same_bits.sh: $b/kiosk/$p is not an executable" >&2; exit 2; }
  done
done
mkdir -p "$out/old" "$out/new"

passed=0 failed=0
# case NAME PROGRAM ARGS...: ARGS may hold @OUT@, the output path (a file, or a folder for the kiosk).
case_() {
  local name=$target_name$1 program=$2
  shift 2
  local ok=1
  for side in old new; do
    local build=$old
    [ $side = new ] && build=$new
    local target="$out/$side/$name"
    rm -rf "$target"
    local args=()
    for a in "$@"; do args+=("${a//@OUT@/$target}"); done
    local cap=() run=()
    [ $side = new ] && [ "$simd" != best ] && cap=(env URUSHI_SIMD="$simd")
    [ $side = new ] && run=("${emulator[@]}")
    if ! "${cap[@]}" "${run[@]}" "$build/kiosk/$program" "${args[@]}" >"$out/$side/$name.log" 2>&1; then
      echo "FAIL $name: the $side build failed ($(tail -n 1 "$out/$side/$name.log"))"
      ok=0
    fi
  done
  if [ $ok = 1 ]; then
    if diff -r -q "$out/old/$name" "$out/new/$name" >/dev/null; then
      echo "same $name"
    else
      echo "DIFF $name"
      ok=0
    fi
  fi
  if [ $ok = 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
}

for simd in $targets; do
target_name=""
[ "$simd" != best ] && target_name="$simd-"
for t in $threads; do
  # The makie pass (paper §4.3): every built-in mesh, each filter, lit and unlit, and an odd size.
  for mesh in bowl box tray sphere quad; do
    case_ "render-$mesh-t$t.png" urushi render --mesh "$mesh" --size 640x360 --threads $t --out @OUT@
  done
  for filter in nearest bilinear trilinear; do
    case_ "render-bowl-$filter-light-t$t.png" urushi render --mesh bowl --filter $filter --light --yaw 30 \
      --pitch 15 --size 333x211 --threads $t --out @OUT@
  done
  case_ "render-natsume-cull-t$t.png" urushi render --mesh exhibits/assets/natsume.obj --cull --light \
    --size 512x512 --threads $t --out @OUT@
  # Sphere maps (§3.2, §3.3): the reference and the fast path, a preset and the analytic lobe, 1 and 10 lights.
  case_ "spheremap-reference-t$t.exr" urushi spheremap --threads $t --out @OUT@
  case_ "spheremap-fast-t$t.exr" urushi spheremap --fast --spread 10 --threads $t --out @OUT@
  case_ "spheremap-fast-512-t$t.exr" urushi spheremap --fast --size 512 --brdf gold-metallic-paint2 \
    --lights "directional 0.4,0.5,0.8 intensity 3" --threads $t --out @OUT@
  # The kiosk's frames: the built-in exhibit and every exhibit file.
  case_ "kiosk-default-t$t" urushi-kiosk --headless --frames 4 --size 640x360 --threads $t --out @OUT@
  for e in exhibits/*.json; do
    n=$(basename "$e" .json)
    case_ "kiosk-$n-t$t" urushi-kiosk "$e" --headless --frames 3 --size 480x270 --threads $t --out @OUT@
  done
  # The tracers (§4.1, §5, §6): the makie tracer, nashiji flat and curved, stereo.
  case_ "trace-builtin-t$t.exr" urushi trace --exhibit builtin --size 320x180 --spp 4 --threads $t --out @OUT@
  case_ "nashiji-lid-t$t.exr" urushi nashiji --size 320x240 --spp 2 --threads $t --out @OUT@
  case_ "nashiji-natsume-t$t.exr" urushi nashiji --piece natsume --size 320x240 --spp 2 --threads $t --out @OUT@
  case_ "nashiji-cup-t$t.exr" urushi nashiji --exhibit exhibits/nashiji_cup.json --size 320x240 --spp 1 \
    --threads $t --out @OUT@
  case_ "nashiji-stereo-t$t.png" urushi nashiji --stereo anaglyph --size 320x240 --spp 1 --threads $t --out @OUT@
done
# Once: files that do not depend on threads.
case_ "gold2.table" urushi brdf tabulate --brdf gold-metallic-paint2 --budget 60 --out @OUT@
case_ "kiosk-nashiji" urushi-kiosk --nashiji --headless --frames 2 --size 320x240 --out @OUT@
done

echo "outputs in $out"
echo "$passed passed, $failed failed"
[ $failed = 0 ]
