#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer (engine and biaxial;
# the CGAL analysis library is left out of this build for its compile time). Two long runs
# are left to the plain build: the kill-and-resume script (timing-based, its code paths are
# the checkpoint tests') and the 1,000-grain packing (minutes under ASan).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SANITIZE_BUILD_DIR:-$root/build-asan}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDDA_SANITIZE=ON \
  -DDDA_BUILD_ANALYSIS=OFF -DDDA_BUILD_TESTS=ON -DDDA_BUILD_EXAMPLES=ON > /dev/null
# Only what the tests run: the GoogleTest binaries, the examples the script tests call and the
# dda command line (analyze_run needs the analysis library, left out here). The installed
# package's consumer is left out: an instrumented libdda.a wants the sanitizers' runtimes, which
# the exported package does not carry.
# (step_allocation_test replaces the C allocator, which ASan's runtime owns: not built here.)
tests=$(cd "$root/tests/cpp" && ls *_test.cpp | sed 's/\.cpp$//' | grep -v '^analysis_' | grep -v '^step_allocation_test$')
# shellcheck disable=SC2086  # one target a word
cmake --build "$build" -j "$(nproc)" --target biaxial_sand bench_scaling incline_slide layout_study speed_vs_error dda_cli $tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -E "KillAndResume|DensePackingThousandGrains|InstalledPackageConsumer"
