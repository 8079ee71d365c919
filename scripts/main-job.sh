#!/usr/bin/env bash
# README command 1: install what is missing, build Release, run the default scene, say where results are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
SCENE=${ROCKDEM_SCENE:-scenes/default.toml}
OUT=${ROCKDEM_OUT:-results/default}
if [[ -f "$SCENE" ]] && ./build/release/bin/rockdem --help 2>/dev/null | grep -q '^  run'; then
  ./build/release/bin/rockdem run "$SCENE" --out "$OUT"
  echo "main-job: results in $(pwd)/$OUT"
else
  # Until the compression experiment exists, the most complete run is the engine benchmark.
  mkdir -p "$OUT"
  ./build/release/bin/rockdem "${ROCKDEM_FALLBACK:-bench}" | tee "$OUT/bench.json"
  echo "main-job: results in $(pwd)/$OUT"
fi
