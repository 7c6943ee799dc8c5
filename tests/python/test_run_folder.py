# SPDX-License-Identifier: MIT
"""dda.biaxial.run_test's run folder belongs to one run: a folder holding a previous run's files is
refused unless overwrite=True (which removes exactly those), a folder locked by another run is
refused, and history.csv is on disk row by row while the test runs. (The C++ example's rules:
tests/cpp/run_folder.sh.)"""
from __future__ import annotations

import io
import json

import pytest

import dda
import dda._core as core
import dda.biaxial as script


def short_config() -> dda.BiaxialConfig:
    c = dda.BiaxialConfig()
    c.strain_per_step = 5e-5
    c.protocol = dda.parse_protocol(json.dumps({"segments": [{"load_to_strain": 0.001}]}))
    return c


def test_a_used_folder_is_refused_and_overwrite_clears_it(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text('{"previous": true}\n')
    (out / "notes.txt").write_text("mine\n")
    with pytest.raises(ValueError, match=r"previous run's files \(summary.json\).*overwrite=True"):
        script.run_test(short_config(), out, frame_every=0, quiet=True, stream=io.StringIO())
    assert (out / "summary.json").read_text() == '{"previous": true}\n'  # refused: nothing touched
    assert not (out / "history.csv").exists()
    log = io.StringIO()
    summary = script.run_test(short_config(), out, frame_every=0, quiet=True, stream=log, overwrite=True)
    assert "removed" in log.getvalue() and "summary.json" in log.getvalue()
    assert "previous" not in json.loads((out / "summary.json").read_text())
    assert summary["run_settings"] == json.loads((out / "summary.json").read_text())["run_settings"]
    assert (out / "notes.txt").read_text() == "mine\n"  # not a run's file
    rows = (out / "history.csv").read_text().splitlines()
    assert rows[0] == dda.history_csv_header().strip() and len(rows) > 10


def test_a_locked_folder_is_refused(tmp_path):
    out = tmp_path / "run"
    lock = core.RunFolderLock(str(out))
    with pytest.raises(ValueError, match="in use by another run"):
        script.run_test(short_config(), out, frame_every=0, quiet=True, stream=io.StringIO())
    del lock
    script.run_test(short_config(), out, frame_every=0, quiet=True, stream=io.StringIO())


def test_the_history_is_on_disk_while_the_test_runs(tmp_path):
    out = tmp_path / "run"
    seen = []

    class Stop(Exception):
        pass

    # run_test's observer writes each row before the next step; read the file from a later step.
    original = core.HistoryWriter.append

    def spy(self, sample):
        original(self, sample)
        seen.append(len((out / "history.csv").read_text().splitlines()) - 1)
        if len(seen) == 30:
            raise Stop()

    core.HistoryWriter.append = spy
    try:
        with pytest.raises(Stop):
            script.run_test(short_config(), out, frame_every=0, quiet=True, stream=io.StringIO())
    finally:
        core.HistoryWriter.append = original
    assert seen == list(range(1, 31))
    assert len((out / "history.csv").read_text().splitlines()) == 31  # header + the 30 rows done
    assert not (out / "summary.json").exists()


def test_the_run_folder_page_documents_every_column_and_frame_field(tmp_path):
    """docs/user_guide/run_folder.md names every history.csv column and every frame field that a
    run writes, so the format page cannot fall behind the writer."""
    from pathlib import Path

    page = (Path(__file__).resolve().parents[2] / "docs" / "user_guide" / "run_folder.md").read_text()
    out = tmp_path / "run"
    script.run_test(short_config(), out, frame_every=10, quiet=True, stream=io.StringIO())
    missing = [c for c in dda.history_csv_header().strip().split(",") if f"`{c}`" not in page]
    frame = json.loads(sorted((out / "frames").glob("frame_*.json"))[0].read_text())
    for key, value in frame.items():
        names = [f"{key}.{k}" for k in value] if isinstance(value, dict) else [key]
        missing += [n for n in names if f"`{n}`" not in page]
    assert not missing, f"not in docs/user_guide/run_folder.md: {missing}"
