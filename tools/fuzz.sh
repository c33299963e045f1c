#!/usr/bin/env bash
# Builds the `fuzz` preset (clang 14, libFuzzer, ASan + UBSan) and fuzzes every reader (tests/fuzz) for SECONDS
# each, FUZZ_JOBS targets at a time (default 2, one per core of a CI machine).
#   tools/fuzz.sh [SECONDS] [READER...]      SECONDS defaults to 60; READERs (obj, png, ...) default to all
# Each target starts from its seeds, fixtures/fuzz/<reader>/ (with regressions/), and keeps what it learns in
# build/fuzz/corpus/<reader>/, so a later run goes on from there; it uses fixtures/fuzz/<reader>.dict where the
# format has one, and the limits below. An input that crashes, leaks, exceeds the memory limit or the time limit
# is written to fixtures/fuzz/<reader>/regressions/, where ctest's fuzz.<reader>.replay replays it for ever after;
# the script then exits 1 naming it. Per target it prints executions, edges covered and findings.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: tools/fuzz.sh [SECONDS] [READER...]" >&2; exit 2; }
shift $(($# > 0 ? 1 : 0))
all_readers=(obj png jpeg exr merl brdf_table hdr_response bracket exhibit nashiji_coat recording)
readers=("${@:-${all_readers[@]}}")
jobs=${FUZZ_JOBS:-2}
rss_limit_mb=2048  # a reader may hold a large photo; past this, a file's claims are outrunning its bytes
timeout_s=10       # per input: the largest seed takes well under a second under ASan

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

logs=build/fuzz/logs
mkdir -p "$logs"
# The targets' own files go to a folder of this run, removed at the end whatever a crashed target left behind.
scratch=$(mktemp -d "${TMPDIR_FUZZ:-/dev/shm}/urushi-fuzz.XXXXXX" 2>/dev/null || mktemp -d)
trap 'rm -rf "$scratch"' EXIT

run_one() {
  local reader=$1 regressions="fixtures/fuzz/$1/regressions/" corpus="build/fuzz/corpus/$1"
  local dict=() before
  mkdir -p "$regressions" "$corpus"
  [ -f "fixtures/fuzz/$reader.dict" ] && dict=("-dict=fixtures/fuzz/$reader.dict")
  before=$(ls "$regressions")
  URUSHI_FUZZ_SCRATCH="$scratch" ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" \
    "build/fuzz/tests/fuzz/fuzz_$reader" "$corpus" "fixtures/fuzz/$reader" "${dict[@]}" \
    -max_total_time="$seconds" -rss_limit_mb="$rss_limit_mb" -timeout="$timeout_s" -print_final_stats=1 \
    -artifact_prefix="$regressions" >"$logs/$reader.log" 2>&1 || true
  comm -13 <(printf '%s\n' "$before") <(ls "$regressions") | sed "s|^|$regressions|" >"$logs/$reader.new"
}
export -f run_one
export seconds rss_limit_mb timeout_s scratch logs
printf '%s\n' "${readers[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}'

status=0
printf '%-14s %8s %12s %8s %8s  %s\n' reader seconds executions edges rss_mb findings
for reader in "${readers[@]}"; do
  log="$logs/$reader.log"
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || true)
  edges=$(grep -o ' cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  found=$(wc -l <"$logs/$reader.new")
  printf '%-14s %8s %12s %8s %8s  %s\n' "$reader" "$seconds" "${execs:-?}" "${edges:-?}" "${rss:-?}" "$found"
  if [ "$found" -gt 0 ] || [ -z "$execs" ]; then status=1; fi
done
for reader in "${readers[@]}"; do
  while read -r input; do
    kind=$(grep -a -m1 -o -E '^fuzz: .{0,60}|runtime error: .{0,60}|ERROR: [A-Za-z]+: [a-z-]+|Slowest unit: [0-9]+ s' \
      "$logs/$reader.log" || echo 'see the log')
    echo "fuzz.sh: $reader: new finding $input ($kind; log $logs/$reader.log)" >&2
  done <"$logs/$reader.new"
  grep -q 'stat::number_of_executed_units' "$logs/$reader.log" ||
    echo "fuzz.sh: $reader did not run: $logs/$reader.log" >&2
done
exit $status
