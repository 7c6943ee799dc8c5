#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A biaxial run killed with SIGKILL at any moment leaves a folder that resumes, and the
# resumed run ends bit-identical to an uninterrupted one (same state hash, same history
# except the wall-time column). Usage: kill_resume.sh path/to/biaxial_sand
set -euo pipefail
exe=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/protocol.json" <<'JSON'
{"segments": [{"load_to_strain": 0.006}, {"unload_to_deviator": 20000}, {"load_to_strain": 0.03}]}
JSON
args=(--protocol "$work/protocol.json" --strain-per-step 5e-5 --frame-every 100 -q)
"$exe" -o "$work/straight" "${args[@]}" > /dev/null 2>&1
hash() { sed -n 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
strip() { cut -d, -f1-20 "$1/history.csv"; }  # drop step_seconds (wall time)
expected=$(hash "$work/straight")
kills=0
# Kill it several times, at different moments, resuming in between.
"$exe" -o "$work/killed" "${args[@]}" --checkpoint-every 13 > /dev/null 2>&1 &
pid=$!
# The run writes its first checkpoint before its first step; kill only after that.
for _ in $(seq 300); do [ -f "$work/killed/checkpoint.bin" ] && break; sleep 0.1; done
for delay in 0.7 0.45 0.9 0.3; do
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2>/dev/null || true
  [ -f "$work/killed/summary.json" ] && break
  "$exe" -o "$work/killed" --resume -q --checkpoint-every 13 > /dev/null 2>&1 &
  pid=$!
done
wait "$pid" 2>/dev/null || true
if [ ! -f "$work/killed/summary.json" ]; then
  "$exe" -o "$work/killed" --resume -q --checkpoint-every 13 > /dev/null
fi
got=$(hash "$work/killed")
echo "[measured] killed $kills times; state hash uninterrupted $expected, resumed $got"
[ "$kills" -ge 1 ] || { echo "FAIL: the run finished before it could be killed"; exit 1; }
[ "$got" = "$expected" ] || { echo "FAIL: resumed state differs"; exit 1; }
diff <(strip "$work/straight") <(strip "$work/killed") > /dev/null || { echo "FAIL: histories differ"; exit 1; }
echo "1 passed, 0 failed"
