#!/usr/bin/env bash
# Runs each libFuzzer target of a fuzz build for a bounded time over its committed seeds and
# prints its executions. A crash (or leak, or sanitizer report) fails with the input's path.
#   tests/fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET]     e.g. tests/fuzz/run.sh build/fuzz 20
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:?usage: tests/fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET]}"
seconds="${2:-20}"
case "$seconds" in ''|*[!0-9]*) echo "fuzz: SECONDS_PER_TARGET: expected a whole number, got '$seconds'" >&2; exit 2 ;; esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for target in task_config sweep_file identified_dynamics urdf trajectory dds_state dds_config weights checkpoint recording; do
  bin="$build/bin/fuzz_$target"
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin: not built (cmake --preset fuzz && cmake --build --preset fuzz)" >&2
    status=1
    continue
  fi
  # New inputs go to a scratch copy: the committed corpus stays the small, reviewed one.
  mkdir -p "$work/$target" "$work/artifacts" "$work/tmp"
  log="$work/$target.log"
  # TMPDIR: the targets' scratch files go with $work.
  if TMPDIR="$work/tmp" LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp" "$bin" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/$target-" "$work/$target" "tests/fuzz/corpus/$target" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    corpus=$(find "$work/$target" -type f | wc -l)
    echo "fuzz: $target: ${runs:-?} executions in ${seconds} s, no crash ($corpus new corpus inputs)"
  else
    status=1
    echo "fuzz: $target: FAILED; the tail of its log:" >&2
    tail -40 "$log" >&2
    for a in "$work/artifacts/$target-"*; do
      [ -e "$a" ] || continue
      mkdir -p build/fuzz-crashes
      cp "$a" build/fuzz-crashes/
      echo "fuzz: $target: crashing input kept as build/fuzz-crashes/$(basename "$a")" >&2
    done
  fi
done
exit "$status"
