#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every example program answers --help with its options (exit 0), and refuses a bad argument with
# exit code 2 and a message naming it, before any work: incline_slide used to read "--help" or
# "1e300" as an angle and run, bench_scaling and speed_vs_error aborted on an uncaught exception,
# speed_vs_error ran no scene for an unknown name, layout_study took any jitter, analyze_run read
# "--json" as the run folder.
set -u
dir=$1
fail=0
for exe in "$dir"/*; do
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  name=$(basename "$exe")
  out=$(timeout 10 "$exe" --help 2>&1)
  rc=$?
  if [ $rc -ne 0 ] || ! grep -qi -- "$name\|usage" <<< "$out"; then
    echo "FAIL: $name --help exited $rc: $(head -2 <<< "$out")"; fail=1
  else
    echo "ok: $name --help"
  fi
done
refuse() {  # program word -- args...
  local exe=$1 word=$2; shift 3
  [ -x "$dir/$exe" ] || { echo "skip: $exe is not in this build"; return; }
  out=$(timeout 10 "$dir/$exe" "$@" 2>&1)
  rc=$?
  if [ $rc -ne 2 ] || ! grep -qF -- "$word" <<< "$out"; then
    echo "FAIL: $exe $* exited $rc (want 2, with '$word'): $out"; fail=1
  else
    echo "ok: $exe $* -> $(head -1 <<< "$out")"
  fi
}
refuse incline_slide "--slope" -- --slope 1e300
refuse incline_slide "--friction" -- --friction -5
refuse incline_slide "--duration" -- --duration nan
refuse incline_slide "--time-step" -- --time-step 0
refuse incline_slide "unrecognised option" -- --bogus
refuse bench_scaling "--sizes" -- --sizes -5
refuse bench_scaling "--sizes" -- --sizes 5x
refuse speed_vs_error "no scene 'nope'" -- --scenes nope
refuse speed_vs_error "cannot create the output folder" -- -o /proc/no/such --scenes incline
refuse layout_study "--jitter" -- --jitter 1e300
refuse analyze_run "--out DIR is required" -- RUN
refuse analyze_run "--out" -- RUN --out
refuse analyze_run "no RUN given" --
[ -x "$dir/incline_slide" ] || exit $fail
out=$(timeout 30 "$dir/incline_slide" --duration 0.2 --time-step 1e-3 2>&1) || { echo "FAIL: incline_slide run: $out"; fail=1; }
grep -q "^   0.200" <<< "$out" || { echo "FAIL: incline_slide printed no row at t = 0.2 s: $out"; fail=1; }
exit $fail
