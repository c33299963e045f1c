#!/usr/bin/env bash
# The house's C++ format (.clang-format), with Debian 12's clang-format 14 so that every machine agrees.
#   tools/format.sh            format every tracked .h and .cpp in place
#   tools/format.sh --check    change nothing; list the files that differ and exit 1 if any does (ctest: format)
set -euo pipefail
cd "$(dirname "$0")/.."
tool=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$tool" ] || { echo "format.sh: clang-format 14 is missing (tools/install-deps.sh installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.h' '*.cpp')
[ ${#files[@]} -gt 0 ] || { echo "format.sh: no C++ files found (not a git checkout?)" >&2; exit 2; }
case "${1:-}" in
  "") "$tool" -i "${files[@]}" ;;
  --check)
    bad=()
    for f in "${files[@]}"; do
      "$tool" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
    done
    if [ ${#bad[@]} -gt 0 ]; then
      printf 'format.sh: %s is not formatted (run tools/format.sh)\n' "${bad[@]}" >&2
      exit 1
    fi
    echo "format.sh: ${#files[@]} files formatted as .clang-format says" ;;
  *) echo "usage: tools/format.sh [--check]" >&2; exit 2 ;;
esac
