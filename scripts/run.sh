#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds, and runs the paper's biaxial test (default scene): one run
# into runs/biaxial_sand/ (history.csv, frames/, summary.json), then the comparison with the
# paper, an ensemble of ENSEMBLE perturbed runs (default 32, about 7 minutes on 2 cores) into
# runs/biaxial_sand_ensemble/ (ensemble.json, members.csv, members/). A single run of the
# lattice is one branch of a bifurcation; the ensemble's table is the comparison
# (docs/ensembles.md). Extra arguments go to examples/biaxial_sand (see --help); with them the
# ensemble runs only when ENSEMBLE is set.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${DDA_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDDA_BUILD_TESTS=OFF -DDDA_BUILD_EXAMPLES=ON
cmake --build "$build" -j "$(nproc)"
# --overwrite: this script's folders are its own, so a rerun replaces the previous run's files.
"$build/examples/biaxial_sand" --out runs/biaxial_sand --overwrite "$@"
members=${ENSEMBLE:-$([ $# -eq 0 ] && echo 32 || echo 0)}
if [ "$members" -gt 0 ]; then
  echo "run: the ensemble of $members perturbed runs (the comparison with the paper) into runs/biaxial_sand_ensemble"
  "$build/examples/biaxial_sand" --out runs/biaxial_sand_ensemble --overwrite --ensemble "$members" \
    --perturbation 1e-7 --frame-every 0 "$@"
fi
