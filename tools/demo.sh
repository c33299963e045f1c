#!/usr/bin/env bash
# Builds urushi and renders the built-in exhibit (the README's main command).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target urushi
mkdir -p out
build/release/kiosk/urushi demo --out out/demo.png "$@"
