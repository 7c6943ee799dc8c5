#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the documentation site into build/docs/html with warnings as errors: the pages of docs/,
# the tutorials (run as they build), the Python API from the installed package's docstrings and
# the C++ API from the public headers (Doxygen, Breathe), the command-line page from the built
# programs' --help. Needs the build (DDA_BUILD_DIR, default build/) and `python3 -m pip install .`
# first (scripts/test.sh does both).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${DDA_DOCS_BUILD:-build/docs}
export DDA_DOCS_BUILD=$out MPLBACKEND=Agg
python3 -m sphinx -E -W --keep-going -q -b html docs "$out/html"
echo "docs: $out/html/index.html"
