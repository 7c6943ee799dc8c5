#!/usr/bin/env bash
# Regenerates every results page and figure: runs the paper's ensembles of both layouts, the
# layout study, the verification tests (the build's tests/cpp) and bench_scaling into RUNS (default
# runs/results), then scripts/results.py writes docs/results/, docs/figures/ensemble_*.png and
# the README's table from them.
#   bash scripts/results.sh            # the full runs (about 25 minutes on 2 cores)
#   bash scripts/results.sh --quick    # no runs: the pages from docs/results/data/, checked
# MEMBERS=N sets the two main ensembles' size (default 32), CAUSE_MEMBERS the others' (default 8).
# D2MM=1 also runs the d = 2 mm ensemble (D2MM_MEMBERS, default 4; about 1.5 hours more); without
# it the d = 2 mm page keeps the data it has.
#   bash scripts/results.sh --d2mm     # only the d = 2 mm ensemble, into RUNS (pages at the next full run)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--quick" ]; then
  exec python3 scripts/results.py --check
fi
only_d2mm=0
[ "${1:-}" = "--d2mm" ] && only_d2mm=1
build=${DDA_BUILD_DIR:-build}
runs=${RUNS:-runs/results}
members=${MEMBERS:-32}
exe="$build/examples/biaxial_sand"
[ -x "$exe" ] || { echo "results: $exe is not built (bash scripts/test.sh builds it)" >&2; exit 2; }
mkdir -p "$runs"
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- libdda examples || echo "+changes")
machine="$(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
prov="$runs/provenance.json"
[ "$only_d2mm" = 1 ] && prov="$runs/provenance_d2mm.json"
echo "{" > "$prov"
record() {  # name, command...
  local name=$1; shift
  local t0=$SECONDS
  "$@"
  printf '  "%s": {"command": "%s", "commit": "%s", "machine": "%s", "date": "%s", "wall_seconds": %s},\n' \
    "$name" "${*/#$build\//}" "$commit" "$machine" "$(date -u +%Y-%m-%d)" "$((SECONDS - t0))" >> "$prov"
}
finish() {  # closes the provenance record
  sed -i '$ s/,$//' "$prov"
  echo "}" >> "$prov"
}
d2mm() {
  rm -rf "$runs/ensemble_d2mm"
  record ensemble_d2mm "$exe" --fill-paper-box-2mm --rigid --time-step 1e-4 --consolidation-velocity-ratio 0.9 \
    --loading-velocity-ratio 0.99 --time-step-hold 6 --perturbation 1e-8 --ensemble "${D2MM_MEMBERS:-4}" --jobs 2 \
    --frame-every 0 -o "$runs/ensemble_d2mm"
}
if [ "$only_d2mm" = 1 ]; then
  d2mm
  finish
  exit 0
fi
rm -rf "$runs/ensemble_closed" "$runs/ensemble_circles"
record ensemble_closed "$exe" --ensemble "$members" --perturbation 1e-7 --frame-every 0 -o "$runs/ensemble_closed"
record ensemble_circles "$exe" --ensemble "$members" --perturbation 1e-7 --frame-every 0 --circles-layout -o "$runs/ensemble_circles"
causes_members=${CAUSE_MEMBERS:-8}
for cause in "cause_plate_friction_0:--plate-friction 0" "cause_particle_friction_15:--particle-friction 15" \
             "cause_wide_box:--long-row 7" "cause_order_32:--order 32"; do
  name=${cause%%:*}
  rm -rf "$runs/$name"
  # shellcheck disable=SC2086  # the option and its value are two words
  record "$name" "$exe" --ensemble "$causes_members" --perturbation 1e-7 --frame-every 0 ${cause#*:} -o "$runs/$name"
done
[ "${D2MM:-0}" = 1 ] && d2mm
record layout_study bash -c "$build/examples/layout_study > $runs/layout_study.txt"
record verification python3 scripts/results_verification.py --build "$build" --out "$runs/verification.txt"
# The benchmark last, alone on the machine as far as this script goes.
record bench_scaling "$build/examples/bench_scaling" --json "$runs/bench_scaling.json"
finish
python3 scripts/results.py --runs "$runs"
