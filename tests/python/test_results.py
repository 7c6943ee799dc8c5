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
