#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench_scaling --scenes: the named small scenes run, each with its row in the table and its
# JSON record (a grid's with its rows' settlement), and an unknown name is refused naming it.
set -euo pipefail
bench=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=$("$bench" --scenes grid26,paper_box --steps 3 --warmup 1 --json "$work/s.json" 2> "$work/err")
for name in grid26 paper_box; do
  echo "$out" | grep -q "^$name " || { echo "FAIL: no table row for $name in:"; echo "$out"; exit 1; }
done
python3 - "$work/s.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
rows = {s["scene"]: s for s in j["sizes"]}
assert set(rows) == {"grid26", "paper_box"}, rows.keys()
assert rows["grid26"]["particles"] == 26 and rows["paper_box"]["particles"] == 54, rows
assert rows["grid26"]["steps"] == 3 and rows["grid26"]["step_seconds"] > 0
settle = rows["grid26"]["row_settlement_m"]
assert len(settle) == 5 and all(b > a > 0 for a, b in zip(settle, settle[1:])), settle
assert "row_settlement_m" not in rows["paper_box"]
print(f"[measured] grid26 rows settle {settle[0]:.3e} .. {settle[-1]:.3e} m after 4 steps")
PY
if "$bench" --scenes grid7 > /dev/null 2> "$work/err2"; then
  echo "FAIL: an unknown scene was accepted"; exit 1
fi
grep -q "got 'grid7'" "$work/err2" || { echo "FAIL: the error does not name the scene"; cat "$work/err2"; exit 1; }
echo "1 passed, 0 failed"
