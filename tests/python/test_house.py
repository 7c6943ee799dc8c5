# SPDX-License-Identifier: MIT
"""The house rules a change could break unnoticed: every source file names its license (an SPDX
line in its first two lines), and the engine reads no environment variable (its switches are
settings: Settings.diagnostics)."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SOURCE = re.compile(r"\.(cpp|h|hpp|py|pyi|sh|cmake|in)$|CMakeLists\.txt$|^\.ci/run$")


def _tracked() -> list[str]:
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    out = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    return [f for f in out.split() if (REPO / f).is_file()]


def test_every_source_file_carries_its_license_line():
    files = [f for f in _tracked() if SOURCE.search(f)]
    assert len(files) > 200
    missing = [f for f in files
               if "SPDX-License-Identifier: MIT" not in "".join((REPO / f).read_text().splitlines(True)[:2])]
    assert not missing, f"no SPDX line in the first two lines of: {missing}"


def test_the_engine_reads_no_environment_variable():
    engine = [f for f in _tracked() if f.startswith(("libdda/", "analysis/")) and f.endswith((".cpp", ".h"))]
    readers = [f for f in engine if re.search(r"\bgetenv\s*\(", (REPO / f).read_text())]
    assert not readers, readers
