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
        assert table["peak_q"][k] == serial["peak_q"]
        np.testing.assert_array_equal(result["curves"][k]["q"], serial["q"])
    assert table["peak_q"][0] > 0 and table["peak_q"][1] > 0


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
