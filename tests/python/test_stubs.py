# SPDX-License-Identifier: MIT
"""The package is typed: py.typed and _core.pyi ship with it, and the stubs name everything
the extension exposes (and nothing it does not)."""
from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

import dda
import dda._core as core

PKG = Path(dda.__file__).resolve().parent


def stub_tree(name: str) -> ast.Module:
    path = PKG / name
    assert path.is_file(), f"{name} is not installed with the package"
    return ast.parse(path.read_text())


def stub_classes(tree: ast.Module) -> dict[str, set[str]]:
    """Class name -> member names, including those of base classes defined in the stub."""
    direct: dict[str, tuple[set[str], list[str]]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    names.add(item.target.id)
            bases = [b.id for b in node.bases if isinstance(b, ast.Name)]
            direct[node.name] = (names, bases)

    def members(cls: str) -> set[str]:
        names, bases = direct[cls]
        out = set(names)
        for b in bases:
            if b in direct:
                out |= members(b)
        return out

    return {c: members(c) for c in direct}


def stub_top_level(tree: ast.Module) -> set[str]:
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def test_py_typed_marker_installed():
    assert (PKG / "py.typed").is_file()


def test_stub_names_match_the_module():
    tree = stub_tree("_core.pyi")
    runtime = {n for n in dir(core) if not n.startswith("_")} | {"__version__"}
    stubbed = stub_top_level(tree)
    assert runtime - stubbed == set(), "missing from _core.pyi"
    assert stubbed - runtime == set(), "in _core.pyi but not in the module"


@pytest.mark.parametrize("name", sorted(n for n in dir(core) if inspect.isclass(getattr(core, n)) and not n.startswith("_")))
def test_stub_members_match_each_class(name):
    cls = getattr(core, name)
    stubbed = stub_classes(stub_tree("_core.pyi"))
    assert name in stubbed
    if issubclass(cls, BaseException):
        runtime = {"step", "block", "contact"}
        assert runtime <= stubbed[name]
        return
    runtime = {n for n in dir(cls) if not n.startswith("_")}
    stub = {n for n in stubbed[name] if not n.startswith("_")}
    assert runtime - stub == set(), f"{name}: members missing from the stub"
    assert stub - runtime == set(), f"{name}: stub members not in the class"


def test_scenes_stub_matches():
    tree = stub_tree("scenes.pyi")
    funcs = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert funcs == set(dda.scenes.__all__)
    assert funcs == {n for n in dir(core.scenes) if not n.startswith("_")}
