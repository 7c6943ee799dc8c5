#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The dda command line: every library scene written and run into a run folder; the incline's
# slide against its analytic answer; a resume bit-identical to the uninterrupted run; a killed
# run keeps its history; bad arguments, bad scenes, a used or locked folder and a foreign
# checkpoint refused with exit code 2; a numerical failure exits 3 with the last good state;
# `dda biaxial` and its ensemble; `dda analyze` of a scene's run and of a biaxial run.
set -u
dda=$(realpath "$1")
page=${2:+$(realpath "$2")}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
expect() {  # rc words... -- command...
  local want=$1; shift
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  "$@" > out.txt 2>&1
  local rc=$?
  if [ $rc -ne "$want" ]; then bad "$* exited $rc (want $want): $(head -3 out.txt)"; return; fi
  for w in "${words[@]}"; do grep -qF -- "$w" out.txt || { bad "$*: '$w' not in: $(head -3 out.txt)"; return; }; done
  ok "$* -> $rc $(head -1 out.txt)"
}

expect 2 "usage: dda" -- "$dda"
expect 2 "no subcommand 'bogus'" -- "$dda" bogus
expect 0 "--steps" "--time" "--resume" -- "$dda" run --help
expect 0 "incline" "granular_box" -- "$dda" scene --help
expect 2 "no scene 'nope'" -- "$dda" scene nope --out x.json

for name in incline stack compressed_block diamonds granular_box biaxial; do
  expect 0 "wrote" -- "$dda" scene "$name" --out "$name.json"
  expect 0 "20 steps" -- "$dda" run "$name.json" --out "run_$name" --steps 20 -q
  rows=$(($(wc -l < "run_$name/history.csv") - 1))
  [ "$rows" -eq 20 ] || bad "$name: history.csv has $rows rows, want 20"
  [ -f "run_$name/summary.json" ] && [ -f "run_$name/frames/frame_000000.json" ] && [ -f "run_$name/frames/frame_000020.json" ] \
    || bad "$name: summary.json or a frame missing"
done

# The incline's block slides g (sin a - cos a tan phi) t^2 / 2 = 0.906407 m in 1 s.
expect 0 "1000 steps" -- "$dda" run incline.json --out slide --steps 1000 --checkpoint-every 400 -q
python3 - slide <<'PY' || fail=1
import json, math, sys
first = json.load(open(f"{sys.argv[1]}/frames/frame_000000.json"))
last = json.load(open(f"{sys.argv[1]}/frames/frame_001000.json"))
c0, c1 = first["blocks"]["centroid"][2:4], last["blocks"]["centroid"][2:4]
d = math.hypot(c1[0] - c0[0], c1[1] - c0[1])
err = d / 0.906407 - 1
print(f"incline: slid {d:.6f} m in {last['time_s']:.4f} s, relative error {err:+.2e}")
assert abs(err) < 1e-4, err
assert len(last["blocks"]["velocity"]) == 4 and len(last["blocks"]["stress"]) == 6 and last["contacts"]["state"]
import csv
rows = {int(r["step"]): r for r in csv.DictReader(open(f"{sys.argv[1]}/history.csv"))}
assert min(rows) == 1 and float(rows[1000]["time_s"]) == last["time_s"], "a row and the frame of its number differ"
# The block slides without turning, so the plank's reaction acts on a line through the block's
# centroid: its moment about the plank's centroid is (c_block - c_plank) x (fx, fy).
fx, fy, m = (float(rows[1000][f"block0_{k}"]) for k in ("fx_N_per_m", "fy_N_per_m", "moment_N"))
cp = last["blocks"]["centroid"][0:2]
expected = (c1[0] - cp[0]) * fy - (c1[1] - cp[1]) * fx
print(f"incline: plank's moment {m:.9g} N, through the block's centroid {expected:.9g} N ({m / expected - 1:+.1e})")
assert abs(m - expected) < 1e-6 * math.hypot(c1[0] - cp[0], c1[1] - cp[1]) * math.hypot(fx, fy), (m, expected)
assert abs(m) > 1e-2 * abs(expected) > 0
PY

# --vtk: ParaView files as the run goes; a resumed run's series goes on from its checkpoint.
expect 0 "30 steps" -- "$dda" run incline.json --out vtk_run --steps 30 --frame-every 10 --checkpoint-every 20 --vtk -q
expect 0 "40 steps" -- "$dda" run --out vtk_run --steps 40 --frame-every 10 --resume --vtk -q
n=$(grep -c "<DataSet" vtk_run/vtk/blocks.pvd)
[ "$n" -eq 5 ] && grep -q 'file="contacts_000040.vtu"' vtk_run/vtk/contacts.pvd && [ -f vtk_run/vtk/fixed_000030.vtu ] \
  && ok "--vtk: a resumed series lists steps 0-40 ($n entries)" || bad "--vtk: blocks.pvd lists $n entries, want 5"
expect 0 "removed vtk_run/vtk/" -- "$dda" run incline.json --out vtk_run --steps 5 -q --overwrite
[ ! -e vtk_run/vtk ] && ok "--overwrite removed the earlier run's vtk/" || bad "--overwrite left the earlier run's vtk/"

# A scene file that holds its run: the stop and the outputs, so dda run needs no other argument;
# the command line still overrides them; bad requests are refused by path.
python3 - <<'PY'
import json
s = json.load(open("incline.json"))
s["run"] = {"steps": 30, "frame_every": 10, "vtk": True}
json.dump(s, open("whole_run.json", "w"))
s["run"] = {"steps": 30, "time": 1.0}
json.dump(s, open("both_stops.json", "w"))
s["run"] = {"steps": 30, "frames": 3}
json.dump(s, open("unknown_request.json", "w"))
PY
expect 0 "30 steps" -- "$dda" run whole_run.json --out whole -q
ls whole/frames | tr '\n' ' ' | grep -q "frame_000000.json frame_000010.json frame_000020.json frame_000030.json" \
  && [ -f whole/vtk/blocks_000030.vtu ] && [ "$(($(wc -l < whole/history.csv) - 1))" -eq 30 ] \
  && ok "the scene file's run: 30 steps, frames every 10, VTK" || bad "the scene file's run was not followed: $(ls whole/frames)"
expect 0 "12 steps" -- "$dda" run whole_run.json --out whole_cli --steps 12 --frame-every 0 -q
[ "$(ls whole_cli/frames | wc -l)" -eq 2 ] || bad "--steps/--frame-every did not override the scene file's run"
expect 2 "run = {" "one of steps and time, not both" -- "$dda" run both_stops.json --out r4 -q
expect 2 "run.frames" "no such field" -- "$dda" run unknown_request.json --out r5 -q

# A resume from a checkpoint mid-run ends at the uninterrupted run's state, row for row.
expect 0 "600 steps" -- "$dda" run incline.json --out resumed --steps 600 --checkpoint-every 300 -q
expect 0 "1000 steps" -- "$dda" run --out resumed --steps 1000 --resume -q
h1=$(python3 -c "import json; print(json.load(open('slide/summary.json'))['state_hash'])")
h2=$(python3 -c "import json; print(json.load(open('resumed/summary.json'))['state_hash'])")
[ -n "$h1" ] && [ "$h1" = "$h2" ] && ok "resume: hash $h2 as uninterrupted" || bad "resume: hash $h2, uninterrupted $h1"
cmp -s <(cut -d, -f1-17 slide/history.csv) <(cut -d, -f1-17 resumed/history.csv) || bad "resume: history differs"
# A resumed run that does not finish leaves no summary of the earlier end behind.
"$dda" run --out resumed --steps 100000000 --resume -q > /dev/null 2>&1 &
pid=$!
sleep 1
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
[ ! -f resumed/summary.json ] && ok "a killed resume left no stale summary" || bad "a killed resume left the earlier summary.json"

# docs/user_guide/run_folder.md names every history column and frame field a run writes.
if [ -n "$page" ]; then
  python3 - slide "$page" <<'PY' || fail=1
import json, sys
page = open(sys.argv[2]).read()
header = open(f"{sys.argv[1]}/history.csv").readline().strip().split(",")
names = [c for c in header if not c.startswith("block")] + ["blockK_fx_N_per_m", "blockK_fy_N_per_m", "blockK_moment_N"]
frame = json.load(open(f"{sys.argv[1]}/frames/frame_000000.json"))
for key, value in frame.items():
    names += [f"{key}.{k}" for k in value] if isinstance(value, dict) else [key]
summary = json.load(open(f"{sys.argv[1]}/summary.json"))
names += [f"summary.{k}" for k in summary]
missing = [n for n in names if f"`{n}`" not in page]
print("run folder page: missing " + ", ".join(missing) if missing else "run folder page: every column and field named")
assert not missing
PY
fi

# dda biaxial is biaxial_sand: a short test, and an ensemble whose members are `dda biaxial` again
# (member_000 is the single run of the same perturbation seed).
cat > short.json <<'JSON'
{"segments": [{"load_to_strain": 0.002}]}
JSON
small=(--rows 3 --long-row 4 --protocol short.json --strain-per-step 2e-4 --frame-every 0 --perturbation 1e-7 -q)
expect 0 "--ensemble" "--random" "--target-porosity" "--resume" -- "$dda" biaxial --help
expect 0 "peak q" -- "$dda" biaxial --out biax "${small[@]}"
expect 0 "ensemble of 2 members (0 failed)" -- "$dda" biaxial --out biax_ensemble --ensemble 2 --jobs 2 "${small[@]}"
h1=$(python3 -c "import json; print(json.load(open('biax/summary.json'))['state_hash'])")
h2=$(python3 -c "import json; print(json.load(open('biax_ensemble/members/member_000/summary.json'))['state_hash'])")
h3=$(python3 -c "import json; print(json.load(open('biax_ensemble/members/member_001/summary.json'))['state_hash'])")
[ -n "$h1" ] && [ "$h1" = "$h2" ] && [ "$h2" != "$h3" ] && ok "dda biaxial ensemble: member_000 $h2 as the single run, member_001 $h3" \
  || bad "dda biaxial ensemble: single $h1, member_000 $h2, member_001 $h3"
expect 2 "dda biaxial: layout.rows" -- "$dda" biaxial --out r --rows 0

# dda analyze: any run folder into another folder, never into the run folder.
if "$dda" --help | grep -q "^  analyze"; then
  expect 0 "local strain, step 0 to 20" "written ana_box/analysis.json" -- "$dda" analyze run_granular_box --out ana_box
  python3 - <<'PY' || fail=1
import csv, json
rows = list(csv.DictReader(open("ana_box/frames.csv")))
report = json.load(open("ana_box/analysis.json"))
assert [int(r["step"]) for r in rows] == [0, 20], rows
assert report["kind"] == "scene" and report["particles"] == 100 and report["walls"] == 3, report
assert 0 < float(rows[0]["voronoi_porosity"]) < 1 and float(rows[0]["hull_area_m2"]) > 0
print("dda analyze: scene run, porosity in the hull", rows[-1]["voronoi_porosity"], ", walls", report["wall_blocks"])
PY
  [ ! -e run_granular_box/analysis.json ] && [ ! -e run_granular_box/frames.csv ] || bad "dda analyze wrote into the run folder"
  expect 0 "friction angle" "After consolidation" -- "$dda" analyze biax --out ana_biax
  python3 -c "import json; assert json.load(open('ana_biax/analysis.json'))['kind'] == 'biaxial'" || bad "biaxial analysis.json"
  expect 2 "--out DIR is required" -- "$dda" analyze run_granular_box
  expect 2 "no frames/ folder" -- "$dda" analyze nowhere --out x
fi

# Refusals.
expect 2 "--out RUN is required" -- "$dda" run incline.json --steps 5
expect 2 "exactly one of --steps" -- "$dda" run incline.json --out r --steps 5 --time 1
expect 2 "exactly one of --steps" "scene file's \"run\"" -- "$dda" run incline.json --out r
expect 2 "cannot open scene file" -- "$dda" run missing.json --out r --steps 5
expect 2 "holds a previous run's files" -- "$dda" run incline.json --out slide --steps 5 -q
expect 0 "removed" -- "$dda" run incline.json --out slide --steps 5 -q --overwrite
python3 - <<'PY'
import json
s = json.load(open("stack.json"))
s["blocks"][2]["vertices"] = s["blocks"][1]["vertices"]  # two blocks in one place
json.dump(s, open("overlap.json", "w"))
PY
expect 2 "overlap at the start" -- "$dda" run overlap.json --out r2 --steps 5 -q
cp resumed/checkpoint.bin run_stack/checkpoint.bin
expect 2 "not the checkpoint of the scene" -- "$dda" run --out run_stack --steps 30 --resume -q

# A numerical failure: a free block in pure static mode has nothing to hold it.
python3 - <<'PY'
import json
s = json.load(open("incline.json"))
s["blocks"] = s["blocks"][1:]  # the block without its plank
s["settings"]["mode"] = "pure_static"
json.dump(s, open("free.json", "w"))
PY
expect 3 "numerical failure" "singular system" -- "$dda" run free.json --out r3 --steps 5 -q
[ -f r3/checkpoint_failed.bin ] && [ ! -f r3/summary.json ] || bad "failure: no checkpoint_failed.bin, or a summary"

# A killed run keeps the rows it finished.
"$dda" run granular_box.json --out killed --steps 100000 -q > /dev/null 2>&1 &
pid=$!
sleep 1.5
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
rows=$(($(wc -l < killed/history.csv) - 1))
[ "$rows" -gt 0 ] && ok "killed run kept $rows rows" || bad "killed run kept no rows"
exit $fail
