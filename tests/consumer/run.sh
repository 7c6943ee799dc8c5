#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The installed package works for a user's project: `cmake --install` of the build tree BUILD
# into a fresh prefix, then tests/consumer configured with find_package(dda) against that
# prefix only, built, and run (the incline's analytic slide).
#   bash tests/consumer/run.sh BUILD
set -euo pipefail
build=$(cd "${1:?usage: run.sh BUILD}" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
[ -f "$work/prefix/include/dda/world.h" ] && [ -f "$work/prefix/lib/cmake/dda/ddaConfig.cmake" ] \
  || { echo "consumer: the install lacks the headers or the package files"; exit 1; }
cmake -S "$here" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/slide"
