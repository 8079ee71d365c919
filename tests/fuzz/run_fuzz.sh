#!/usr/bin/env bash
# CTest robustness.fuzz_scene and robustness.fuzz_scene_explore: configures and builds the small clang
# tree of tests/fuzz in BUILD_DIR (incrementally: a re-run with nothing changed costs seconds), then fuzzes
# the scene parser. Fails on a crash, a sanitizer report, an input slower than 5 s or above 2 GB; the
# crashing input is kept in tests/fuzz/findings/ (crash-*, timeout-*, oom-*) and printed as hex.
# Two modes:
#  - `runs N` (the default suite): a fixed seed, N inputs, from a fresh corpus of scenes/,
#    tests/bad_scenes/ and the committed findings. The same commit explores the same inputs on every
#    machine and at any load, so the default suite passes or fails for the code, never for luck (a run
#    that fuzzes for a time with a random seed failed CI once with a new finding no one had seen here).
#  - `seconds S` (label fuzz_explore, not in the default suite): a random seed for S seconds on a corpus
#    kept in BUILD_DIR/corpus that grows across runs; this is the search for new findings.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR runs|seconds COUNT [CLANG++]
set -euo pipefail
src=$(realpath "$1") build=$(realpath -m "$2") mode=$3 count=$4 cxx=${5:-}
case $mode in
  runs) limits=(-seed=20261214 -runs="$count") corpus=$build/corpus-fixed; rm -rf "$corpus" ;;
  seconds) limits=(-max_total_time="$count") corpus=$build/corpus ;;
  *) echo "run_fuzz: mode must be runs or seconds, not '$mode'" >&2; exit 2 ;;
esac
if [[ -z $cxx || $cxx == *NOTFOUND ]] || ! command -v "$cxx" >/dev/null; then
  echo "run_fuzz: clang++ not found: install clang-14 libclang-rt-14-dev (bash scripts/install-deps.sh)" >&2
  exit 1
fi
cc=${cxx/clang++/clang}
mkdir -p "$build"
cmake -S "$src/tests/fuzz" -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j 2 >"$build/build.log" 2>&1 || { tail -60 "$build/build.log"; exit 1; }
fuzzer=$build/rockdem_fuzz_scene

mkdir -p "$corpus"
findings=$src/tests/fuzz/findings
cp "$src"/scenes/*.toml "$src"/tests/bad_scenes/*.toml "$corpus/"
find "$findings" -maxdepth 1 -type f ! -name README.md -exec cp {} "$corpus/" \;
before=$(mktemp)
trap 'rm -f "$before"' EXIT
ls "$findings" >"$before"

export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
(cd "$build" && "$fuzzer" "${limits[@]}" -timeout=5 -rss_limit_mb=2048 -max_len=16384 \
   -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"fuzz-$mode.log" 2>&1) || status=$?
tail -25 "$build/fuzz-$mode.log"
if [[ $status -ne 0 ]]; then
  for f in $(ls "$findings" | grep -vxF -f "$before"); do
    echo "run_fuzz: new finding $findings/$f (reproduce: $fuzzer $findings/$f):"
    od -A d -c "$findings/$f" | head -40
  done
  echo "run_fuzz: the fuzzer failed (status $status)" >&2
  exit 1
fi
