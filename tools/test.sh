#!/usr/bin/env bash
# Builds urushi and runs every test (the README's test command; .ci/run calls exactly this).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j "$(nproc)"
# The fuzz targets' smoke run (tools/fuzz.sh, clang's libFuzzer): every reader for a few seconds, two at a time; an
# input that crashes one is kept in fixtures/fuzz/<reader>/regressions/ and fails the script.
tools/fuzz.sh "${URUSHI_FUZZ_SMOKE_SECONDS:-5}"
# ARM64: cross-built, and the golden and bit-identity tests under qemu-user (tools/arm64.sh installs what it
# needs; without --ci it runs the whole suite, too long under emulation for CI's budget).
tools/arm64.sh --ci
