# SPDX-License-Identifier: MIT
"""The package is typed: py.typed and the stubs ship with it, and the stubs of the extension
(dda/_core/*.pyi) are what pybind11-stubgen makes of the installed module today, so that they
cannot drift from the bindings."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import dda

PKG = Path(dda.__file__).resolve().parent
REPO = Path(__file__).resolve().parents[2]
CHECKED_IN = REPO / "bindings" / "python" / "dda" / "_core"
SCRIPT = REPO / "scripts" / "stubs.py"


def stub_tree(name: str) -> ast.Module:
    path = PKG / name
    assert path.is_file(), f"{name} is not installed with the package"
    return ast.parse(path.read_text())


def test_py_typed_marker_installed():
    assert (PKG / "py.typed").is_file()


def test_the_extension_stubs_are_installed_and_parse():
    for name in ("__init__.pyi", "scenes.pyi", "analysis.pyi"):
        stub_tree(f"_core/{name}")


def test_the_checked_in_stubs_are_the_generated_ones(tmp_path):
    run = subprocess.run([sys.executable, str(SCRIPT), "--output-dir", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, f"scripts/stubs.py failed:\n{run.stdout}{run.stderr}"
    generated = {p.relative_to(tmp_path).as_posix(): p.read_text() for p in tmp_path.rglob("*.pyi")}
    checked_in = {p.relative_to(CHECKED_IN).as_posix(): p.read_text() for p in CHECKED_IN.rglob("*.pyi")}
    assert set(generated) == set(checked_in), "the stub files differ: run python3 scripts/stubs.py"
    stale = sorted(name for name in generated if generated[name] != checked_in[name])
    assert not stale, f"bindings/python/dda/_core/{stale} differ from the bindings: run python3 scripts/stubs.py"


def test_scenes_stub_matches():
    tree = stub_tree("scenes.pyi")
    funcs = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert funcs == set(dda.scenes.__all__)
    assert funcs == {n for n in dir(dda._core.scenes) if not n.startswith("_")}
