#!/usr/bin/env bash
# Builds urushi and runs the kiosk on its built-in exhibit (the README's main command): full screen where there
# is a display (the operator's chord, ctrl+alt+shift+q, ends it), otherwise 300 frames written to out/kiosk/.
# Extra arguments go to urushi-kiosk (e.g. an exhibit file, --windowed, --headless --frames N).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target urushi-kiosk urushi
mkdir -p out
build/release/kiosk/urushi-kiosk --out out/kiosk "$@"
