#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# biaxial_sand refuses out-of-range settings with a message naming the setting and its valid
# range, and exit code 2 (a usage error), before any work; these inputs used to crash it
# (a float-to-int overflow in the random specimen's grid) or run with a meaningless value.
set -u
exe=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
check() {  # expected-words... -- args...
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  "$exe" -q -o "$out/run" "$@" > "$out/log" 2>&1
  local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL: biaxial_sand $* exited $rc (want 2)"; tail -3 "$out/log"; fail=1; return; fi
  for w in "${words[@]}"; do
    grep -qF -- "$w" "$out/log" || { echo "FAIL: biaxial_sand $*: '$w' not in: $(cat "$out/log")"; fail=1; }
  done
  echo "ok: biaxial_sand $* -> exit 2: $(head -1 "$out/log")"
}
for w in 1e300 inf 1e11 -1 nan; do
  check random_specimen.width "(0, 1000]" -- --random 20 --random-width "$w"
done
check random_specimen.d_max -- --random 20 --d-max 1e300
check random_specimen.count -- --random 100000000
check settings.penetration_target "(0, 0.01]" -- --penetration-target 1e300
check settings.penalty_factor -- --penalty-factor 0
check settings.time_step -- --time-step inf
check settings.max_displacement_ratio -- --max-displacement-ratio 1e300
check settings.threads -- --threads 0
# The lattice's sizes and the test's loads (they hung for minutes allocating gigabytes, or failed
# later with an unrelated message).
check layout.order "[3, 1000]" -- --order 100000000
check layout.order "2147483647" -- --order 2147483647
check layout.rows -- --rows 100000000
check layout.long_row -- --long-row 100000000
check layout.particles -- --rows 2000 --long-row 2000
check layout.diameter -- --diameter 1e300
check biaxial.sigma3 -- --sigma3 1e300
check biaxial.strain_per_step -- --strain-per-step 1e300
check settings.time_step -- --time-step 1e-300
check "--frame-every" -- --frame-every -1
check "--checkpoint-every" -- --checkpoint-every -5
check "--fill-paper-box-2mm sets the diameter" -- --fill-paper-box-2mm --diameter 1e-5
"$exe" --help | grep -qF "valid (0, 0.01]" || { echo "FAIL: --help does not print the ranges"; fail=1; }
exit $fail
