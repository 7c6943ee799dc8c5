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


def _target_sources(target: str) -> list[Path]:
    """The sources listed in libdda/CMakeLists.txt's add_library(TARGET STATIC ...)."""
    cmake = (REPO / "libdda" / "CMakeLists.txt").read_text()
    listed = re.search(rf"add_library\({target} STATIC\s+([^)]*)\)", cmake)
    assert listed, f"no add_library({target} STATIC ...) in libdda/CMakeLists.txt"
    return [REPO / "libdda" / s for s in listed.group(1).split()]


def test_the_engine_never_includes_the_biaxial_test_or_the_scenes():
    beside = {Path(s).stem for t in ("dda_biaxial", "dda_scenes") for s in _target_sources(t)}
    assert {"biaxial", "specimen", "run_folder", "verification_scenes"} <= beside
    engine = _target_sources("dda")
    assert len(engine) > 30 and not beside & {s.stem for s in engine}
    # the engine's sources, and every header they include, name none of the headers beside it
    include = re.compile(r'#include "(?:dda/)?([a-z_0-9/]+)\.h"')
    seen, todo, offenders = set(), list(engine), []
    while todo:
        f = todo.pop()
        for name in include.findall(f.read_text()):
            if Path(name).name in beside:
                offenders.append(f"{f.relative_to(REPO)} includes {name}.h")
            for header in (REPO / "libdda" / "include" / "dda" / f"{name}.h", f.parent / f"{name}.h",
                           REPO / "libdda" / "src" / f"{name}.h"):
                if header.exists() and header not in seen:
                    seen.add(header)
                    todo.append(header)
    assert not offenders, offenders


def _cmake_list(cmake: Path, variable: str) -> set[str]:
    listed = re.search(rf"set\({variable}\s+([^)]*)\)", cmake.read_text())
    assert listed, f"no set({variable} ...) in {cmake.relative_to(REPO)}"
    return set(listed.group(1).split())


def test_every_source_file_is_listed_in_its_build():
    """Sources are listed, not globbed: a file left out of the lists would silently not build or run."""
    tests = {p.stem for p in (REPO / "tests" / "cpp").glob("*_test.cpp")}
    assert tests == _cmake_list(REPO / "tests" / "cpp" / "CMakeLists.txt", "DDA_TESTS")
    examples = {p.stem for p in (REPO / "examples").glob("*.cpp")}
    assert examples == _cmake_list(REPO / "examples" / "CMakeLists.txt", "DDA_EXAMPLES")
    engine = {p for t in ("dda", "dda_biaxial", "dda_scenes") for p in _target_sources(t)}
    on_disk = set((REPO / "libdda" / "src").rglob("*.cpp"))
    assert on_disk == engine, sorted(str(p.relative_to(REPO)) for p in on_disk ^ engine)


def test_the_public_headers_include_only_public_headers():
    """The installed headers (libdda/include/dda/) reach no private one of libdda/src/: a user's
    #include would fail on it."""
    public = REPO / "libdda" / "include" / "dda"
    bad = [f"{h.name}: {name}" for h in public.glob("*.h")
           for name in re.findall(r'#include "([^"]+)"', h.read_text())
           if not (name.startswith("dda/") and (public.parent / name).exists())]
    assert not bad, bad
    assert not (public / "step_context.h").exists() and (public / "solver.h").exists()
