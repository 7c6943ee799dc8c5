#!/usr/bin/env bash
# Every example program answers --help with its options (exit 0), and incline_slide refuses an
# argument outside its range with exit code 2 and a message naming it (it used to read "--help"
# or "1e300" as an angle and run).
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
refuse() {  # word -- args...
  local word=$1; shift 2
  out=$(timeout 10 "$dir/incline_slide" "$@" 2>&1)
  rc=$?
  if [ $rc -ne 2 ] || ! grep -qF -- "$word" <<< "$out"; then
    echo "FAIL: incline_slide $* exited $rc: $out"; fail=1
  else
    echo "ok: incline_slide $* -> $out"
  fi
}
refuse "--slope" -- --slope 1e300
refuse "--friction" -- --friction -5
refuse "--duration" -- --duration nan
refuse "--time-step" -- --time-step 0
refuse "unrecognised option" -- --bogus
out=$(timeout 30 "$dir/incline_slide" --duration 0.2 --time-step 1e-3 2>&1) || { echo "FAIL: incline_slide run: $out"; fail=1; }
grep -q "^   0.200" <<< "$out" || { echo "FAIL: incline_slide printed no row at t = 0.2 s: $out"; fail=1; }
exit $fail
