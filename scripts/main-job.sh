#!/usr/bin/env bash
# README command 1: install what is missing, build Release, run the default scene (seed-001 uniaxial
# compression test), and say where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
SCENE=${ROCKDEM_SCENE:-scenes/default.toml}
OUT=${ROCKDEM_OUT:-results/default}
./build/release/bin/rockdem run "$SCENE" --out "$OUT"
echo "main-job: results (run.h5, run.xdmf, summary.json, figures) in $(pwd)/$OUT"
