#!/usr/bin/env bash
# Builds urushi with the llvmpipe reference and compares every conformance scene, picture by picture, writing
# the pictures, their differences and report.md into build/llvmpipe/conformance/. Exits non-zero when a goal
# fails. Extra arguments go to urushi-conformance, e.g.
#   tools/llvmpipe/conformance.sh --scene makie-bowl
#   tools/llvmpipe/conformance.sh --update-goldens fixtures/raster/llvmpipe   # refresh the golden images
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/llvmpipe/build.sh
build/llvmpipe/tools/llvmpipe/urushi-conformance --out build/llvmpipe/conformance "$@"
