#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A run folder belongs to one run (biaxial_sand): a rerun into a used folder is refused and
# --overwrite clears exactly the previous run's files; a second run into a folder in use is
# refused; a run killed without checkpoints keeps a history.csv with the rows it finished; a
# checkpoint from another run folder is refused on --resume; an ensemble folder follows the same
# rules. Usage: run_folder.sh path/to/biaxial_sand
set -euo pipefail
exe=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
echo '{"segments": [{"load_to_strain": 0.002}]}' > short.json
echo '{"segments": [{"load_to_strain": 0.05}]}' > long.json
echo '{"segments": [{"load_to_strain": 0.003}]}' > medium.json
short=(--protocol short.json --strain-per-step 5e-5 -q)
fail() { echo "FAIL: $*"; exit 1; }
passed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }

# 1. A rerun into a used folder is refused, naming the files; --overwrite removes them and says so.
"$exe" -o used "${short[@]}" > /dev/null 2>&1
echo keep > used/notes.txt
if "$exe" -o used "${short[@]}" > out.txt 2> err.txt; then fail "a rerun into a used folder ran"; fi
grep -q "previous run's files" err.txt && grep -q "summary.json" err.txt && grep -q -- "--overwrite" err.txt ||
  fail "the refusal does not name the files and --overwrite: $(cat err.txt)"
first_id=$(cat used/run_id)
"$exe" -o used "${short[@]}" --overwrite > /dev/null 2> err.txt || fail "--overwrite did not run: $(cat err.txt)"
grep -q "removed used/summary.json" err.txt || fail "--overwrite does not say what it removed: $(cat err.txt)"
[ -f used/notes.txt ] || fail "--overwrite removed a file that is no run's"
[ "$(cat used/run_id)" != "$first_id" ] || fail "the rerun kept the previous run id"
ok "rerun refused, --overwrite clears"

# 2. Two runs into one folder at once: the second is refused while the first holds the lock.
"$exe" -o busy --protocol long.json --strain-per-step 1e-5 -q > /dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -f busy/run_id ] && break; sleep 0.05; done
[ -f busy/run_id ] || fail "the first run did not start"
if "$exe" -o busy "${short[@]}" > /dev/null 2> err.txt; then fail "a second run into a folder in use ran"; fi
grep -q "in use by another run" err.txt || fail "the second run's refusal: $(cat err.txt)"
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
ok "a second concurrent run is refused"

# 3. A run killed by SIGKILL mid-shear with no checkpoints keeps the rows it finished.
# The rows before the kill do not depend on the protocol's last target: the straight run to compare
# with stops earlier.
"$exe" -o straight --protocol medium.json --strain-per-step 1e-5 -q > /dev/null 2>&1
"$exe" -o killed --protocol long.json --strain-per-step 1e-5 -q > /dev/null 2>&1 &
pid=$!
# wait for shear rows (segment column >= 0), then kill
for _ in $(seq 300); do
  [ -f killed/history.csv ] && [ "$(awk -F, 'NR > 1 && $2 >= 0' killed/history.csv | wc -l)" -ge 20 ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null || fail "the run ended before it could be killed"
[ -f killed/history.csv ] || fail "the killed run left no history.csv"
wait "$pid" 2>/dev/null || true
[ ! -f killed/summary.json ] || fail "the killed run finished"
rows=$(($(wc -l < killed/history.csv) - 1))
shear=$(awk -F, 'NR > 1 && $2 >= 0' killed/history.csv | wc -l)
[ "$shear" -ge 20 ] || fail "the killed run's history.csv has $shear shear rows"
# every row kept is the straight run's (but for the wall-time column); the last may be cut mid-write
head -n "$rows" killed/history.csv | cut -d, -f1-21 > a.csv
head -n "$rows" straight/history.csv | cut -d, -f1-21 > b.csv
diff <(head -n -1 a.csv) <(head -n -1 b.csv) > /dev/null || fail "the killed run's rows differ from the straight run's"
echo "[measured] killed mid-shear: history.csv kept $rows rows ($shear in shear)"
ok "a killed run keeps its history"

# 4. A checkpoint from another run folder is refused on --resume.
"$exe" -o mine --protocol long.json --strain-per-step 5e-5 --checkpoint-every 20 -q > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ -f mine/checkpoint.bin ] && break; sleep 0.05; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
"$exe" -o theirs "${short[@]}" --checkpoint-every 20 > /dev/null 2>&1
cp theirs/checkpoint.bin mine/checkpoint.bin
if "$exe" -o mine --resume -q > /dev/null 2> err.txt; then fail "another folder's checkpoint was resumed"; fi
grep -q "not this folder's run" err.txt || fail "the refusal: $(cat err.txt)"
mkdir empty && cp theirs/checkpoint.bin empty/
if "$exe" -o empty --resume -q > /dev/null 2> err.txt; then fail "a checkpoint in a folder of no run was resumed"; fi
grep -q "not this folder's run" err.txt || fail "the refusal: $(cat err.txt)"
"$exe" -o theirs --resume -q > /dev/null 2> err.txt || fail "its own folder's checkpoint was refused: $(cat err.txt)"
ok "a foreign checkpoint is refused, its own resumes"

# 5. The ensemble's folder: refused when used, cleared with --overwrite, members run.
ens=(--ensemble 2 --jobs 2 --perturbation 1e-7 "${short[@]}")
"$exe" -o ens "${ens[@]}" > /dev/null 2>&1 || fail "the ensemble did not run"
[ -f ens/members/member_001/summary.json ] || fail "no member summary"
if "$exe" -o ens "${ens[@]}" > /dev/null 2> err.txt; then fail "a rerun into a used ensemble folder ran"; fi
grep -q "ensemble.json" err.txt || fail "the refusal does not name ensemble.json: $(cat err.txt)"
"$exe" -o ens "${ens[@]}" --overwrite > /dev/null 2>&1 || fail "the ensemble with --overwrite did not run"
[ -f ens/ensemble.json ] && [ -f ens/members/member_000/summary.json ] || fail "the overwritten ensemble is incomplete"
ok "the ensemble folder is refused when used, cleared with --overwrite"

echo "$passed passed, 0 failed"
