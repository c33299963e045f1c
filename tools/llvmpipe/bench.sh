#!/usr/bin/env bash
# Builds urushi with the llvmpipe reference and times the makie bowl through both, alternating between them;
# prints a markdown table. Extra arguments go to urushi-bench-llvmpipe, e.g.
#   tools/llvmpipe/bench.sh --texture-size 2048
#   tools/llvmpipe/bench.sh --sizes 1920x1080 --filters trilinear --rounds 20
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/llvmpipe/build.sh >&2
build/llvmpipe/tools/llvmpipe/urushi-bench-llvmpipe "$@"
