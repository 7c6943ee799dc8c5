# SPDX-License-Identifier: MIT
"""The biaxial report never loses outputs: each figure is made on its own (one that fails is
named in report.md and on stderr, the others are written), --from-run RUN --out DIR writes into
DIR and leaves the run folder as it was, and the packing roses of the three states share one
radial scale."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import dda
from dda import biaxial, plot

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    work = tmp_path_factory.mktemp("report")
    exe = Path(os.environ.get("DDA_CPP_BUILD_DIR", REPO / "build")) / "cli" / "dda"
    if not exe.is_file():
        pytest.skip("cli/dda not built")
    (work / "short.json").write_text('{"segments": [{"load_to_strain": 0.004}]}')
    subprocess.run([exe, "biaxial", "--out", work / "run", "--rows", "3", "--long-row", "4", "--protocol",
                    work / "short.json", "--strain-per-step", "1e-4", "--frame-every", "10", "-q"], check=True,
                   capture_output=True, timeout=300)
    return work / "run"


def test_from_run_with_out_writes_there_and_not_into_the_run(short_run, tmp_path):
    before = sorted(p.name for p in short_run.iterdir())
    r = subprocess.run([sys.executable, "-m", "dda.biaxial", "--from-run", str(short_run), "--out", str(tmp_path / "rep")],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in short_run.iterdir()) == before
    made = sorted(p.name for p in (tmp_path / "rep").iterdir())
    assert "report.md" in made and "fig4_stress_strain.png" in made and "fig6_packing.png" in made


def test_a_figure_that_fails_is_named_and_the_others_are_written(short_run, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("no rotations to draw")

    monkeypatch.setattr(plot, "rotation_field", broken)
    failed: list[tuple[str, str]] = []
    report, figures = biaxial.report_run(short_run, folder=tmp_path, failures=failed)
    assert failed == [("fig_rotation_field.png", "RuntimeError: no rotations to draw")]
    names = [n for n, _ in figures]
    assert "fig_rotation_field.png" not in names and "fig_local_strain.png" in names and len(names) == 7
    for n in names:
        assert (tmp_path / n).is_file()
    text = report.read_text()
    assert "Figures not made:" in text and "fig_rotation_field.png: RuntimeError: no rotations to draw" in text


def test_the_packing_roses_share_their_radial_scale(short_run):
    run = dda.load_run(short_run)
    kf = run.key_frames()
    fig = plot.packing_histograms({k: run.snapshot(i) for k, i in kf.items()})
    roses = [ax for ax in fig.axes if ax.name == "polar"]
    assert len(roses) == 3 and len({round(ax.get_rmax(), 9) for ax in roses}) == 1
    bars = [ax for ax in fig.axes if ax.name != "polar" and ax.get_label() != "<colorbar>"]
    assert len({ax.get_ylim() for ax in bars}) == 1
    plot.close(fig)
