#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds everything, and runs every test (C++ and Python).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${DDA_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDDA_BUILD_TESTS=ON -DDDA_BUILD_EXAMPLES=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
if [ -d tests/python ] && ls tests/python/test_*.py >/dev/null 2>&1; then
  python3 -m pip install -q . --no-build-isolation
  python3 -m pytest -q tests/python
  # The documentation site, warnings as errors; its tutorials run as it builds.
  bash scripts/docs.sh
  # The generated results pages are what their committed data give (no runs: the full
  # regeneration is bash scripts/results.sh).
  bash scripts/results.sh --quick
fi
# Checked builds: the C++ tests under ASan + UBSan, and a bounded fuzz job over the scene
# reader (DDA_QUICK=1 skips both, for a fast local loop; CI always runs them).
if [ "${DDA_QUICK:-0}" != 1 ]; then
  bash tests/sanitize.sh
  FUZZ_SECONDS=${FUZZ_SECONDS:-60} bash tests/fuzz/run.sh
fi
