#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# libdda against ntdda on the static grids of square blocks (docs/results/peers.md).
#
#     bash scripts/peers.sh /path/to/ntdda_run [BUILD]
#
# /path/to/ntdda_run: ntdda's command-line driver, built outside this repository from doolin/ntdda
# (its PROVENANCE.txt, in the driver's folder or one above it, gives the commit and the patches).
# BUILD: libdda's build folder with examples/bench_scaling (default: build).
#
# Runs scripts/peers_ntdda.py with its defaults (grids 26, 101, 401, 1601; 3 alternating rounds of
# each code, one thread each; bench_scaling's own step counts), writes RUNS/peers_ntdda.json
# (RUNS: $RUNS, default runs/peers), copies it to docs/results/data/peers_ntdda.json and rewrites
# the results pages from docs/results/data/ (python3 scripts/results.py). Times the machine: run it
# on an otherwise idle machine. Extra options for peers_ntdda.py can be given in $PEERS_ARGS.
set -euo pipefail
if [ $# -lt 1 ]; then
    sed -n '4,16p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
ntdda="$(realpath "$1")"
build="${2:-build}"
runs="${RUNS:-runs/peers}"
cd "$root"
mkdir -p "$runs" docs/results/data
# shellcheck disable=SC2086
python3 scripts/peers_ntdda.py --ntdda "$ntdda" --build "$build" --json "$runs/peers_ntdda.json" ${PEERS_ARGS:-}
cp "$runs/peers_ntdda.json" docs/results/data/peers_ntdda.json
python3 scripts/results.py
