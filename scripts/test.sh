#!/usr/bin/env bash
# README command 2: install what is missing, build, run the default CTest suite; non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset default
