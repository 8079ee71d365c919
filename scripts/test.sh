#!/usr/bin/env bash
# README command 2: install what is missing, build, run the default CTest suite; non-zero on failure.
# With ROCKDEM_CI_SANITIZE=1, then also the DEM's unit tests under ASan + UBSan (the `sanitize` preset,
# FEM off); any sanitizer report fails the run. Opt-in for now: under gcc 12 the sanitize build of
# tests/unit/test_engine_api.cpp (a counting global operator new) stops on -Werror=mismatched-new-delete,
# hence the -Wno-error below, and the stage's duration on 2 cores is not yet measured (docs/architecture.md,
# "Robustness").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset default
if [[ ${ROCKDEM_CI_SANITIZE:-0} == 1 ]]; then
  cmake --preset sanitize -DCMAKE_CXX_FLAGS=-Wno-error=mismatched-new-delete >/dev/null
  cmake --build --preset sanitize --target rockdem_unit_tests rockdem
  export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  export OMP_WAIT_POLICY=passive
  ctest --preset sanitize -L unit
fi
