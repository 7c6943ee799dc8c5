#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates every results page and figure: runs the paper's ensembles of both layouts and their
# cause ensembles, the layout study, the verification tests (the build's tests/cpp),
# speed_vs_error, bench_scaling (the biaxial sizes and the small scenes) and bench_supernodal into RUNS (default runs/results), then scripts/results.py
# writes docs/results/, docs/figures/ and the README's table from them.
#   bash scripts/results.sh              # every step but the d = 2 mm ensemble (about 30 minutes on 2 cores)
#   bash scripts/results.sh --quick      # no runs: checks the pages against docs/results/data/
#   bash scripts/results.sh --only STEP  # one step into RUNS, recorded in RUNS/provenance_STEP.json,
#                                        # and the pages rewritten (the other steps' data kept)
# Steps: ensemble_closed ensemble_circles causes layout_study verification speed_vs_error
# bench_scaling bench_small bench_supernodal, d2mm (the d = 2 mm ensemble, about 1.5 hours;
# in a full run only with D2MM=1, otherwise its page keeps the data it has), and bench_compare
# (BEFORE=/path/to/an/older/build: both builds side by side on the small scenes and the paper's run,
# scripts/bench_compare.py; in a full run only with BEFORE set), and peers (NTDDA=/path/to/ntdda_run:
# libdda against ntdda, scripts/peers_ntdda.py; in a full run only with NTDDA set).
# COMPARE_ROUNDS sets bench_compare's rounds (default 5). MEMBERS=N sets the two main ensembles' size (default 32), CAUSE_MEMBERS the cause ensembles'
# (default 8), D2MM_MEMBERS the d = 2 mm one's (default 4).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--quick" ]; then
  exec python3 scripts/results.py --check
fi
only=
if [ "${1:-}" = "--only" ]; then
  only=${2:?"results: --only needs a step name"}
fi
build=${DDA_BUILD_DIR:-build}
runs=${RUNS:-runs/results}
members=${MEMBERS:-32}
exe="$build/examples/biaxial_sand"
[ -x "$exe" ] || { echo "results: $exe is not built (bash scripts/test.sh builds it)" >&2; exit 2; }
mkdir -p "$runs"
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- libdda examples || echo "+changes")
machine="$(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
prov="$runs/provenance${only:+_$only}.json"
echo "{" > "$prov"
record() {  # name, command...
  local name=$1; shift
  local t0=$SECONDS
  "$@"
  printf '  "%s": {"command": "%s", "commit": "%s", "machine": "%s", "date": "%s", "wall_seconds": %s},\n' \
    "$name" "${*/#$build\//}" "$commit" "$machine" "$(date -u +%Y-%m-%d)" "$((SECONDS - t0))" >> "$prov"
}

ensemble_closed() {
  rm -rf "$runs/ensemble_closed"
  record ensemble_closed "$exe" --ensemble "$members" --perturbation 1e-7 --frame-every 0 -o "$runs/ensemble_closed"
}
ensemble_circles() {
  rm -rf "$runs/ensemble_circles"
  record ensemble_circles "$exe" --ensemble "$members" --perturbation 1e-7 --frame-every 0 --circles-layout \
    -o "$runs/ensemble_circles"
}
causes() {  # each candidate cause of a difference from the paper, changed alone
  local cause name
  for cause in "cause_plate_friction_0:--plate-friction 0" "cause_particle_friction_15:--particle-friction 15" \
               "cause_wide_box:--long-row 7" "cause_order_32:--order 32"; do
    name=${cause%%:*}
    rm -rf "${runs:?}/$name"
    # shellcheck disable=SC2086  # the option and its value are two words
    record "$name" "$exe" --ensemble "${CAUSE_MEMBERS:-8}" --perturbation 1e-7 --frame-every 0 ${cause#*:} -o "$runs/$name"
  done
}
d2mm() {
  rm -rf "$runs/ensemble_d2mm"
  record ensemble_d2mm "$exe" --fill-paper-box-2mm --rigid --time-step 1e-4 --consolidation-velocity-ratio 0.9 \
    --loading-velocity-ratio 0.99 --time-step-hold 6 --perturbation 1e-8 --ensemble "${D2MM_MEMBERS:-4}" --jobs 2 \
    --frame-every 0 -o "$runs/ensemble_d2mm"
}
layout_study() {
  record layout_study bash -c "$build/examples/layout_study > $runs/layout_study.txt"
}
verification() {
  record verification python3 scripts/results_verification.py --build "$build" --out "$runs/verification.txt"
}
speed_vs_error() {
  rm -rf "$runs/speed_vs_error"
  record speed_vs_error "$build/examples/speed_vs_error" -o "$runs/speed_vs_error"
}
bench_scaling() {
  record bench_scaling "$build/examples/bench_scaling" --json "$runs/bench_scaling.json"
}
bench_small() {  # the static grids and the paper's 4-plate box (bench_scaling --scenes small)
  record bench_small "$build/examples/bench_scaling" --scenes small --json "$runs/bench_small.json"
}
bench_compare() {  # the build before a change against this one (scripts/bench_compare.py)
  [ -x "${BEFORE:-}/examples/bench_scaling" ] || { echo "results: bench_compare needs BEFORE=/path/to/the/old/build" >&2; exit 2; }
  record bench_compare python3 scripts/bench_compare.py --before "$BEFORE" --after "$build" --rounds "${COMPARE_ROUNDS:-5}" --json "$runs/bench_compare.json"
}
peers() {  # libdda against ntdda (NTDDA=/path/to/ntdda_run, built outside the repository: scripts/peers.sh)
  [ -x "${NTDDA:-}" ] || { echo "results: peers needs NTDDA=/path/to/ntdda_run" >&2; exit 2; }
  record peers_ntdda python3 scripts/peers_ntdda.py --ntdda "$NTDDA" --build "$build" --json "$runs/peers_ntdda.json"
}
bench_supernodal() {  # the engine's supernodal kernel against cholmod_factorize (consolidates once into the cache)
  record bench_supernodal bash -c "$build/examples/bench_supernodal --cache $runs/bench_cache --rounds 5 --steps 4 > $runs/bench_supernodal.txt"
}

steps="ensemble_closed ensemble_circles causes layout_study verification speed_vs_error bench_scaling bench_small bench_supernodal"
[ "${D2MM:-0}" = 1 ] && steps="$steps d2mm"
[ -n "${BEFORE:-}" ] && steps="$steps bench_compare"
[ -n "${NTDDA:-}" ] && steps="$steps peers"
if [ -n "$only" ]; then
  case " $steps d2mm bench_compare peers " in
    *" $only "*) steps=$only ;;
    *) echo "results: no step '$only' (steps: $steps d2mm bench_compare)" >&2; exit 2 ;;
  esac
fi
for step in $steps; do "$step"; done  # the timed benchmarks come last, after the ensembles
sed -i '$ s/,$//' "$prov"
echo "}" >> "$prov"
python3 scripts/results.py --runs "$runs"
exit 0
