#!/usr/bin/env bash
# Installs the Debian 12 packages urushi builds with, and only those missing. Usable as root or through sudo.
#   tools/install-deps.sh            build + test dependencies
#   tools/install-deps.sh --mesa     also Mesa's OSMesa/llvmpipe, for the conformance and speed comparison
#   tools/install-deps.sh --embree   also Embree 3 (amd64 only), the peer bench_raytrace compares the BVH with
# clang 14 and libFuzzer are for the `fuzz` preset (tools/fuzz.sh, and tools/test.sh's smoke run of it).
set -euo pipefail

packages=(build-essential cmake ninja-build pkg-config
          libpng-dev libjpeg62-turbo-dev libopenexr-dev libimath-dev libglm-dev libhwy-dev nlohmann-json3-dev libglfw3-dev xvfb libcamera-dev
          libgtest-dev libgmock-dev libbenchmark-dev clang-format
          clang-14 libfuzzer-14-dev libclang-rt-14-dev)
for arg in "$@"; do
  case "$arg" in
    --mesa) packages+=(libosmesa6-dev libgl1-mesa-dri) ;;
    --embree) packages+=(libembree-dev) ;;
    *) echo "install-deps.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps.sh: installing ${missing[*]}"
$sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
