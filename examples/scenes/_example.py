# SPDX-License-Identifier: MIT
"""The command line every example scene shares: --steps, --out, and --write (rewrite the scene
file from the script's build_scene())."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, Callable

import dda

HERE = Path(__file__).resolve().parent


def scene_and_arguments(name: str, doc: str, build_scene: Callable[[], Any],
                        argv: list[str] | None) -> tuple[Any, argparse.Namespace] | None:
    """Parses the example's arguments. With --write, rewrites NAME.json from build_scene() and
    returns None; else returns (the scene read from NAME.json, the arguments) with args.steps
    defaulting to the scene file's run.steps."""
    p = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    p.add_argument("--steps", type=int, help="steps to run (default: the scene file's run.steps)")
    p.add_argument("--out", default=f"runs/example_{name}", help="folder for the figure")
    p.add_argument("--write", action="store_true", help=f"rewrite {name}.json from build_scene() and stop")
    a = p.parse_args(argv)
    path = HERE / f"{name}.json"
    if a.write:
        dda.save_scene(build_scene(), str(path))
        print(f"wrote {path}")
        return None
    scene = dda.load_scene(str(path))
    a.steps = a.steps or scene.run.steps
    return scene, a
