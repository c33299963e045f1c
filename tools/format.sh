#!/usr/bin/env bash
# The house's C++ format (.clang-format), with Debian 12's clang-format 14 so that every machine agrees.
#   tools/format.sh            format every tracked .h and .cpp in place
#   tools/format.sh --check    change nothing; list the files that differ and exit 1 if any does (ctest: format)
set -euo pipefail
cd "$(dirname "$0")/.."
tool=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$tool" ] || { echo "format.sh: clang-format 14 is missing (tools/install-deps.sh installs it)" >&2; exit 2; }
# The files git tracks; outside a git checkout (a source tarball) there is nothing to check: exit 77, which ctest
# reports as skipped.
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { echo "format.sh: not a git checkout" >&2; exit 77; }
mapfile -t files < <(git ls-files '*.h' '*.cpp')
case "${1:-}" in
  "") "$tool" -i "${files[@]}" ;;
  --check)
    # One run over every file (a run per file costs a second per 15 files); its messages start "FILE:LINE:COL:".
    if ! report=$("$tool" --dry-run -Werror "${files[@]}" 2>&1); then
      printf '%s\n' "$report" | grep -o '^[^:]*\.\(h\|cpp\)' | sort -u |
        sed 's/$/ is not formatted (run tools\/format.sh)/; s/^/format.sh: /' >&2
      exit 1
    fi
    echo "format.sh: ${#files[@]} files formatted as .clang-format says" ;;
  *) echo "usage: tools/format.sh [--check]" >&2; exit 2 ;;
esac
