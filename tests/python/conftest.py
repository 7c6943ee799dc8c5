# SPDX-License-Identifier: MIT
"""Shared scenes for the Python tests of the `dda` package (installed by
`python3 -m pip install . --no-build-isolation`)."""
from __future__ import annotations

import numpy as np
import pytest

import dda


def box(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """Counter-clockwise rectangle as a (4, 2) array."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def falling_square_scene(gap: float = 1e-3, mode: dda.AnalysisMode = dda.AnalysisMode.Dynamic) -> dda.Scene:
    """A fixed base (block 0) and a 0.2 m square (block 1) `gap` above it, gravity 9.81."""
    scene = dda.Scene()
    scene.add_block(box(-1.0, -0.2, 1.0, 0.0), model=dda.BlockModel.Fixed)
    scene.add_block(box(-0.1, gap, 0.1, gap + 0.2))
    scene.default_joint.friction_deg = 30
    scene.settings.mode = mode
    scene.settings.gravity = (0.0, -9.81)
    return scene


@pytest.fixture
def falling_world() -> dda.World:
    return dda.World(falling_square_scene())
