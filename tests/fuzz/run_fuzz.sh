#!/usr/bin/env bash
# Runs the scene fuzzer for a bounded time on a fresh corpus seeded from scenes/ and tests/bad_scenes/.
# libFuzzer exits non-zero on a crash, a sanitizer report, a slow input (-timeout) or excess memory.
# Usage: run_fuzz.sh FUZZER SOURCE_DIR SECONDS
set -euo pipefail
fuzzer=$1 src=$2 seconds=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus"
cp "$src"/scenes/*.toml "$src"/tests/bad_scenes/*.toml "$work/corpus/"
cd "$work"
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
"$fuzzer" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
  corpus 2>&1 | tail -20
