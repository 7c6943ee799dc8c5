# SPDX-License-Identifier: MIT
"""A small ensemble on a local Dask cluster: results gathered in spec order, each equal
bit for bit to the same spec run serially, errors re-raised, the spread plot drawn."""
from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("dask.distributed")

from dda.ensemble import _run_one, plot_spread, run_ensemble  # noqa: E402

SPECS = [
    {"strain_per_step": 1e-4, "protocol": [("load", 0.002)], "label": "paper layout"},
    {"strain_per_step": 1e-4, "protocol": [("load", 0.002)], "particle_friction_deg": 15.0, "label": "phi 15"},
]


@pytest.fixture(scope="module")
def result():
    return run_ensemble(SPECS, n_workers=2, progress=False)


def test_table_in_spec_order_and_equal_to_serial_runs(result):
    table = result["table"]
    assert list(table["label"]) == ["paper layout", "phi 15"]
    assert np.all(table["particles"] == 50)
    for k, spec in enumerate(SPECS):
        serial = _run_one(spec)
        assert table["state_hash"][k] == serial["state_hash"]
        assert table["peak_q_Pa"][k] == serial["peak_q_Pa"]
        np.testing.assert_array_equal(result["curves"][k]["q_Pa"], serial["q_Pa"])
    assert table["peak_q_Pa"][0] > 0 and table["peak_q_Pa"][1] > 0


def test_spread_plot(result, tmp_path):
    fig = plot_spread(result, out=str(tmp_path / "spread.png"))
    aq, av = fig.axes
    assert "q" in aq.get_ylabel() and "eps_v" in av.get_ylabel() and "eps1" in av.get_xlabel()
    assert len(aq.lines) == len(SPECS) + 1  # every curve and the mean
    assert (tmp_path / "spread.png").stat().st_size > 1000


def test_worker_error_reaches_the_caller():
    with pytest.raises(TypeError, match="no_such_field"):
        run_ensemble([{"no_such_field": 1}], n_workers=1, progress=False)
    with pytest.raises(ValueError, match="no specs"):
        run_ensemble([], progress=False)


# Perturbed ensembles -----------------------------------------------------------------------------

def test_perturbed_members_differ_and_match_biaxial_sand(tmp_path):
    """perturbed_specs gives each member its own seeded perturbation (recorded in its summary);
    the same member from the C++ example's --perturbation is the same run, bit for bit."""
    import json
    import subprocess

    from dda.ensemble import perturbed_specs, write_ensemble_folder

    specs = perturbed_specs(3, 1e-7, strain_per_step=1e-4, protocol=[("load", 0.002)])
    assert [s["perturbation"]["seed"] for s in specs] == [1, 2, 3]
    res = run_ensemble(specs, n_workers=2, progress=False)
    hashes = list(res["table"]["state_hash"])
    assert len(set(hashes)) == 3  # three different specimens
    members = [json.loads(t) for t in res["summaries"]]
    assert [m["run_settings"]["perturbation"]["seed"] for m in members] == [1, 2, 3]
    assert members[0]["run_settings"]["perturbation"]["position_m"] == 1e-7
    ens = res["ensemble"]
    assert ens["members"] == ["member_000", "member_001", "member_002"]
    phi = ens["statistics"]["peak.phi_deg"]
    assert phi["members"] == 3 and phi["min"] <= phi["mean"] <= phi["max"]
    assert [r["quantity"] for r in ens["vs_paper"]][0] == "first peak friction angle (deg)"
    write_ensemble_folder(res, str(tmp_path / "ens"))
    assert (tmp_path / "ens" / "members" / "member_001" / "summary.json").exists()
    assert (tmp_path / "ens" / "members.csv").read_text().count("\n") == 4
    from test_run import _cpp_biaxial_sand

    exe = _cpp_biaxial_sand()
    if exe is None:
        pytest.skip("examples/biaxial_sand not built (or older than the sources)")
    proto = tmp_path / "p.json"
    proto.write_text(json.dumps({"segments": [{"load_to_strain": 0.002}]}))
    subprocess.run([str(exe), "-o", str(tmp_path / "cpp"), "--strain-per-step", "1e-4", "--protocol", str(proto),
                    "--perturbation", "1e-7", "--perturbation-seed", "2", "-q", "--frame-every", "0"],
                   check=True, capture_output=True, timeout=120)
    cpp = json.loads((tmp_path / "cpp" / "summary.json").read_text())
    assert cpp["state_hash"] == hashes[1]


def test_cpp_ensemble_folder_and_its_figure(tmp_path):
    """biaxial_sand --ensemble N --perturbation SIZE writes each member's run folder, members.csv
    and ensemble.json with the table against the paper; plot_ensemble_folder draws it."""
    import json
    import subprocess

    from dda.ensemble import plot_ensemble_folder
    from test_run import _cpp_biaxial_sand

    exe = _cpp_biaxial_sand()
    if exe is None:
        pytest.skip("examples/biaxial_sand not built (or older than the sources)")
    proto = tmp_path / "p.json"
    proto.write_text(json.dumps({"segments": [{"load_to_strain": 0.003}, {"unload_to_deviator": 20000},
                                              {"load_to_strain": 0.005}]}))
    out = tmp_path / "ens"
    done = subprocess.run([str(exe), "-o", str(out), "--ensemble", "3", "--jobs", "2", "--perturbation", "1e-7",
                           "--strain-per-step", "1e-4", "--protocol", str(proto), "--frame-every", "0"],
                          check=True, capture_output=True, text=True, timeout=300)
    assert "ensemble of 3 members (0 failed)" in done.stdout
    ens = json.loads((out / "ensemble.json").read_text())
    assert ens["members"] == ["member_000", "member_001", "member_002"] and ens["failed"] == []
    rows = {r["quantity"]: r for r in ens["vs_paper"]}
    row = rows["first peak friction angle (deg)"]
    assert row["members"] == 3 and row["interval_95"][0] <= row["mean"] <= row["interval_95"][1]
    assert isinstance(row["paper_inside_interval"], bool)
    seeds = [json.loads((out / "members" / m / "summary.json").read_text())["run_settings"]["perturbation"]["seed"]
             for m in ens["members"]]
    assert seeds == [1, 2, 3]
    fig = plot_ensemble_folder(str(out), out=str(tmp_path / "ensemble.png"))
    assert (tmp_path / "ensemble.png").stat().st_size > 1000
    assert any(l.get_label() == "unloading (mean)" for l in fig.axes[0].lines)
    bad = subprocess.run([str(exe), "-o", str(tmp_path / "bad"), "--ensemble", "2"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--perturbation" in bad.stderr
