# SPDX-License-Identifier: MIT
"""The results pages are generated: docs/results/*.md and the README's table are what
scripts/results.py makes from docs/results/data/, so a hand edit or stale data fails here."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_results_pages_are_what_their_data_gives():
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "results.py"), "--check"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_every_ensemble_of_the_comparison_has_its_data():
    data = ROOT / "docs" / "results" / "data"
    for name in ("ensemble_closed", "ensemble_circles", "mechanism", "provenance"):
        assert (data / f"{name}.json").is_file(), f"docs/results/data/{name}.json is missing: bash scripts/results.sh"


def test_bench_compare_of_a_build_against_itself_sees_the_same_physics(tmp_path):
    """scripts/bench_compare.py on one build as both sides: the same hashes and settlements, and
    the performance page's section renders its table from the JSON."""
    import json
    import os

    build = Path(os.environ.get("DDA_CPP_BUILD_DIR", ROOT / "build"))
    if not (build / "examples" / "bench_scaling").is_file():
        import pytest

        pytest.skip("examples/bench_scaling not built")
    out = tmp_path / "compare.json"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "bench_compare.py"), "--before", str(build), "--after",
                    str(build), "--scenes", "grid26", "--loading-sizes", "", "--rounds", "2", "--no-paper-run", "--json",
                    str(out)],
                   check=True, capture_output=True, text=True, timeout=300)
    data = json.loads(out.read_text())
    (scene,) = data["scenes"]
    assert scene["scene"] == "grid26" and scene["blocks"] == 26
    assert len(scene["before"]["step_ms"]) == len(scene["after"]["step_ms"]) == 2
    assert scene["before"]["state_hash"] == scene["after"]["state_hash"]
    assert scene["largest_settlement_change_m"] == 0.0
    assert data["paper_run"] is None
    sys.path.insert(0, str(ROOT / "scripts"))
    import results_performance

    lines = results_performance.compare_lines(data)
    row = next(line for line in lines if line.startswith("| `grid26`"))
    assert "| 26 |" in row and "0.0e+00" in row


def test_the_paper_runs_profile_shows_each_builds_iterations_and_stage_shares():
    """The paper's run in the before/after section: iterations and re-solves a step per build, and
    the stage table for a build whose summary.json has stage_seconds (an older build's has none)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import results_performance

    stages = {key: 0.0 for key, _ in results_performance.STAGES}
    stages.update(factorize=3.0, solve=1.0)
    paper = {"before": {"wall_s": [2.0], "cpu_s": [2.0], "steps": 100, "open_close_iterations": 400,
                        "friction_solves": 700, "stage_s": [None], "state_hash": "ab"},
             "after": {"wall_s": [1.0], "cpu_s": [1.0], "steps": 100, "open_close_iterations": 400,
                       "friction_solves": 700, "stage_s": [stages, stages], "state_hash": "ab"}}
    lines = results_performance.paper_profile_lines(paper)
    assert "| before | 100 | 4.00 | 7.00 | `ab` |" in lines
    (row,) = [line for line in lines if line.startswith("| after | 3.00")]
    assert "3.00 (75 %)" in row and "1.00 (25 %)" in row and row.endswith("| 4.00 |")


def test_take_runs_keeps_the_data_of_the_ensembles_a_single_step_did_not_run(tmp_path, monkeypatch):
    """results.py --runs after `results.sh --only bench_compare` on a fresh clone: RUNS holds that
    step's output alone; the ensembles' committed data and their mechanism are kept, the step's
    data and provenance taken in. With neither a run nor data an ensemble's pages cannot be made."""
    import json

    import pytest

    sys.path.insert(0, str(ROOT / "scripts"))
    import results

    data, runs = tmp_path / "data", tmp_path / "runs"
    data.mkdir()
    runs.mkdir()
    names = [name for name, _ in results.ENSEMBLES]
    for name in names:
        (data / f"{name}.json").write_text(json.dumps({"kept": name}))
    (data / "mechanism.json").write_text(json.dumps({name: {"kept": name} for name in names}))
    (runs / "bench_compare.json").write_text(json.dumps({"new": 1}))
    (runs / "provenance_bench_compare.json").write_text(json.dumps({"bench_compare": {"commit": "abc1234"}}))
    monkeypatch.setattr(results, "DATA", data)
    monkeypatch.setattr(results, "FIGURES", tmp_path / "figures")
    results.take_runs(runs)
    assert json.loads((data / "bench_compare.json").read_text()) == {"new": 1}
    for name in names:
        assert json.loads((data / f"{name}.json").read_text()) == {"kept": name}
    assert json.loads((data / "mechanism.json").read_text()) == {name: {"kept": name} for name in names}
    assert json.loads((data / "provenance.json").read_text())["bench_compare"] == {"commit": "abc1234"}
    (data / f"{names[0]}.json").unlink()
    with pytest.raises(SystemExit, match="ensemble.json is missing"):
        results.take_runs(runs)
