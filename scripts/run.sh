#!/usr/bin/env bash
# Installs what is missing, builds, and runs the paper's biaxial test (default scene).
# Writes runs/biaxial_sand/ (history.csv, frames/, summary.json); extra arguments go to
# examples/biaxial_sand (see --help).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${DDA_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDDA_BUILD_TESTS=OFF -DDDA_BUILD_EXAMPLES=ON
cmake --build "$build" -j "$(nproc)"
"$build/examples/biaxial_sand" --out runs/biaxial_sand "$@"
