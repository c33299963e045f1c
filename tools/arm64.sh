#!/usr/bin/env bash
# Cross-builds urushi for ARM64 with g++-aarch64-linux-gnu against Debian's arm64 libraries (multiarch) and runs
# the test suite under qemu-user-static: the proof that one source gives the same pictures, bit for bit, on x86-64
# and ARM64 kiosks. The golden tests compare each ARM64 target Highway dispatches to (NEON, SVE, SVE2; qemu
# emulates SVE) with the images made on x86-64. Installs what it lacks, as root or through sudo, like
# tools/install-deps.sh, and prints how long each step took.
#   tools/arm64.sh          install, cross-build, run the whole suite under qemu
#   tools/arm64.sh --ci     the same, but only the golden and bit-identity tests (arm64_ci below), for a CI
#                           whose time is short
#   tools/arm64.sh --no-install   skip the package step (a machine already set up)
# QEMU_CPU picks the emulated processor, e.g. QEMU_CPU=max,sve-default-vector-length=16 for 128-bit SVE2
# (Highway's SVE2_128) or =32 for 256-bit SVE (SVE_256); qemu's default has 512-bit SVE2.
# Extra arguments after -- go to ctest (e.g. tools/arm64.sh -- -R golden).
set -euo pipefail
cd "$(dirname "$0")/.."

# The tests whose pictures or hashes must be the same bits on every processor: the llvmpipe goldens and the
# determinism checks draw each scene on every target available (NEON, SVE, SVE2 under qemu), and no object may
# hold a fused multiply-add.
arm64_ci='Golden|Determinism|BitForBit|BitIdentical|SameBits|Identical|no_fused_multiply_add'
install=1 select=() ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --ci) select=(-R "$arm64_ci") ;;
    --all) select=() ;;
    --no-install) install=0 ;;
    --) shift; ctest_args=("$@"); break ;;
    *) echo "arm64.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

step_start=$SECONDS
step_done() {
  local s=$((SECONDS - step_start))
  printf 'arm64.sh: %s took %d min %02d s\n' "$1" $((s / 60)) $((s % 60))
  step_start=$SECONDS
}

if [ $install = 1 ]; then
  tools/install-deps.sh
  # The native glm and nlohmann-json headers serve both architectures; everything that links is taken as :arm64.
  # libopenexr-dev is not Multi-Arch: same in Debian 12: its :arm64 package would remove the native one, and
  # the native build with it. Only OpenEXR's :arm64 runtime is installed; its headers and CMake files come
  # unpacked into build/arm64-deps (below).
  packages=(g++-aarch64-linux-gnu qemu-user-static
            libpng-dev:arm64 libjpeg62-turbo-dev:arm64 libopenexr-3-1-30:arm64 zlib1g-dev:arm64
            libimath-dev:arm64 libhwy-dev:arm64
            libglfw3-dev:arm64 libgl1-mesa-dri:arm64 libcamera-dev:arm64
            libgtest-dev:arm64 libgmock-dev:arm64)
  missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
  done
  if [ ${#missing[@]} -gt 0 ]; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then
      command -v sudo >/dev/null || { echo "arm64.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
      sudo="sudo"
    fi
    echo "arm64.sh: installing ${missing[*]}"
    dpkg --print-foreign-architectures | grep -qx arm64 || $sudo dpkg --add-architecture arm64
    # apt may upgrade native packages too, so that both architectures hold the same version of each library.
    apt=(env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600)
    $sudo "${apt[@]}" update -qq
    $sudo "${apt[@]}" install -y -qq --no-install-recommends "${missing[@]}"
  fi
  step_done install
fi

# libopenexr-dev:arm64 unpacked beside the build, its library links pointed at the :arm64 runtime's files; the
# arm64 preset's OpenEXR_DIR names it.
exr=build/arm64-deps/openexr
if [ ! -f $exr/usr/lib/aarch64-linux-gnu/cmake/OpenEXR/OpenEXRConfig.cmake ]; then
  mkdir -p build/arm64-deps
  deb=$(ls /var/cache/apt/archives/libopenexr-dev_*_arm64.deb 2>/dev/null | tail -n 1)
  if [ -z "$deb" ]; then
    (cd build/arm64-deps && apt-get download libopenexr-dev:arm64)
    deb=$(ls build/arm64-deps/libopenexr-dev_*_arm64.deb | tail -n 1)
  fi
  dpkg-deb -x "$deb" $exr
  ln -sf /usr/lib/aarch64-linux-gnu/lib{Iex,IlmThread,OpenEXR,OpenEXRCore,OpenEXRUtil}-3_1.so.* \
    $exr/usr/lib/aarch64-linux-gnu/
fi

cmake --preset arm64 >/dev/null
cmake --build --preset arm64
step_done build

# Tests that start a program through `sh` run it through qemu themselves (tests/CMakeLists.txt), so no binfmt
# handler is needed. Highway's target is the best qemu's CPU offers unless URUSHI_SIMD caps it.
status=0
ctest --preset arm64 -j "$(nproc)" "${select[@]}" "${ctest_args[@]}" || status=$?
step_done "tests under qemu"
exit $status
