#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench_scaling --from-checkpoint times steps from a biaxial_sand run's checkpoint: the row is
# the run's specimen (50 particles of d = 10 mm), --history writes a row per timed step, and a
# missing file is an error that names it.
# Usage: bench_from_checkpoint.sh path/to/biaxial_sand path/to/bench_scaling
set -euo pipefail
sand=$1
bench=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo '{"segments": [{"load_to_strain": 0.002}]}' > "$work/protocol.json"
"$sand" -o "$work/run" --diameter 0.01 --protocol "$work/protocol.json" --strain-per-step 5e-5 --checkpoint-every 20 -q > /dev/null 2>&1
[ -f "$work/run/checkpoint.bin" ] || { echo "FAIL: the run wrote no checkpoint"; exit 1; }
out=$("$bench" --load --from-checkpoint "$work/run/checkpoint.bin" --steps 2 --time-step-hold 6 --history "$work/h.csv" 2> "$work/err")
grep -q "state from $work/run/checkpoint.bin" "$work/err" || { echo "FAIL: no 'state from' line"; cat "$work/err"; exit 1; }
grep -q "(d = 10 mm" "$work/err" || { echo "FAIL: the particle diameter is not the checkpoint's 10 mm"; cat "$work/err"; exit 1; }
head -1 "$work/h.csv" | grep -q "^particles,step,wall_s,.*,q_Pa,sigma3_Pa,eps1,sigma1_bottom_Pa,friction_solves,friction_settled$" || { echo "FAIL: history header"; cat "$work/h.csv"; exit 1; }
[ "$(awk -F, 'NR > 1 && $1 == 50 && $10 > 0' "$work/h.csv" | wc -l)" = 2 ] || { echo "FAIL: not 2 history rows of 50 particles with q > 0"; cat "$work/h.csv"; exit 1; }
row=$(echo "$out" | awk '$1 == "biaxial" && $2 == 50 && $6 == 2')
[ -n "$row" ] || { echo "FAIL: no row of 50 particles and 2 steps in:"; echo "$out"; exit 1; }
echo "[measured] $row"
# The history plots (examples/plot_bench_history.py; skipped where python3 has no matplotlib).
plot="$(cd "$(dirname "$0")/../.." && pwd)/examples/plot_bench_history.py"
if python3 -c "import matplotlib" 2> /dev/null; then
  summary=$(python3 "$plot" "$work/h.csv=hold 6" -o "$work/h.png")
  echo "$summary" | grep -q "^hold 6: 2 steps, .* cut, CPU s per step mean" || { echo "FAIL: plot summary"; echo "$summary"; exit 1; }
  [ -s "$work/h.png" ] || { echo "FAIL: no figure"; exit 1; }
fi
if "$bench" --from-checkpoint "$work/none.bin" > /dev/null 2> "$work/err2"; then
  echo "FAIL: a missing checkpoint was accepted"; exit 1
fi
grep -q "cannot read $work/none.bin" "$work/err2" || { echo "FAIL: the error does not name the file"; cat "$work/err2"; exit 1; }
echo "1 passed, 0 failed"
