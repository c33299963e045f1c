#!/usr/bin/env bash
# Configures and builds build/llvmpipe: a Release build with URUSHI_WITH_LLVMPIPE=ON (tests and benchmarks off),
# after installing Mesa's OSMesa/llvmpipe if it is missing. Used by conformance.sh and bench.sh; prints nothing
# but errors and the build's own progress. Works on a fresh Debian 12 machine (tools/install-deps.sh --mesa).
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/install-deps.sh --mesa
cmake -S . -B build/llvmpipe -G Ninja -DCMAKE_BUILD_TYPE=Release -DURUSHI_WITH_LLVMPIPE=ON \
      -DURUSHI_BUILD_TESTS=OFF -DURUSHI_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build/llvmpipe --target urushi-conformance urushi-bench-llvmpipe
