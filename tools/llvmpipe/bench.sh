#!/usr/bin/env bash
# Builds urushi with the llvmpipe reference and times the makie bowl through both, alternating between them;
# prints a markdown table. Extra arguments go to urushi-bench-llvmpipe, e.g.
#   tools/llvmpipe/bench.sh --texture-size 2048
#   tools/llvmpipe/bench.sh --sizes 1920x1080 --filters trilinear --rounds 20
#   tools/llvmpipe/bench.sh --filters trilinear --threads 2 --lp-threads 2 --samples 1,4   # 4x multisampling
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/llvmpipe/build.sh >&2
build/llvmpipe/tools/llvmpipe/urushi-bench-llvmpipe "$@"
