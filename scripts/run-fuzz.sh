#!/usr/bin/env bash
# Runs every libFuzzer target of a `make fuzz` build for a bounded time, each on a working
# copy of its corpus (tests/fuzz/<target>/ seeds it; the source tree is not written), and
# prints executions and crashes per target. Exit 1 when any target crashed.
#   scripts/run-fuzz.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]   (default: every target built)
set -uo pipefail
build=$1
seconds=$2
shift 2
src=$(cd "$(dirname "$0")/.." && pwd)
status=0
printf '%-16s %12s %8s %s\n' target executions crashes artifacts
if [ $# -gt 0 ]; then
  exes=()
  for target in "$@"; do exes+=("$build/tests/fuzz/fuzz_$target"); done
else
  exes=("$build"/tests/fuzz/fuzz_*)
fi
for exe in "${exes[@]}"; do
  target=${exe##*/fuzz_}
  if [ ! -x "$exe" ]; then
    printf '%-16s not built\n' "$target"
    status=1
    continue
  fi
  corpus=$build/fuzz-corpus/$target
  artifacts=$build/fuzz-artifacts/$target
  mkdir -p "$corpus" "$artifacts"
  cp -n "$src/tests/fuzz/$target"/* "$corpus"/ 2>/dev/null
  log=$build/fuzz-$target.log
  # Artifacts of earlier runs stay; only what this run writes counts.
  started=$build/fuzz-$target.started
  touch "$started"
  # -fork=0, one process: crashes stop the target; the artifact holds the input.
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} "$exe" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  crashes=$(find "$artifacts" -type f -newer "$started" | wc -l)
  printf '%-16s %12s %8s %s\n' "$target" "${execs:-?}" "$crashes" "$artifacts"
  if [ $rc -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    grep -m3 -E 'ERROR|SUMMARY|fuzz:' "$log" | sed 's/^/    /'
  fi
done
exit $status
