# SPDX-License-Identifier: MIT
"""Verification against analytic answers, and determinism: the same scene gives the same
state hash twice from Python, and the same hash as the C++ determinism test."""
from __future__ import annotations

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import dda

REPO = Path(__file__).resolve().parents[2]


def run_until(world: dda.World, t_end: float) -> None:
    while world.time < t_end - 1e-9:
        world.step()


def test_incline_sliding_matches_analytic():
    slope, phi = 30.0, 20.0
    world = dda.World(dda.scenes.incline(slope, phi, dda.AnalysisMode.Dynamic))
    run_until(world, 1.0)
    a, p = math.radians(slope), math.radians(phi)
    t = world.time
    exact = 0.5 * 9.81 * (math.sin(a) - math.cos(a) * math.tan(p)) * t * t  # 0.9064 m at t = 1 s
    d = dda.scenes.incline_displacement(world, slope)
    assert d == pytest.approx(exact, rel=0.01)
    assert world.contacts() and all(c.state == dda.ContactState.Sliding for c in world.contacts())
    # The same displacement from the centroid view: along the slope, down-slope positive.
    moved = world.centroids[1] - world.initial_centroids[1]
    assert float(moved @ np.array([-math.cos(a), -math.sin(a)])) == pytest.approx(d, rel=1e-9)


def test_incline_below_friction_angle_stays():
    world = dda.World(dda.scenes.incline(30.0, 35.0, dda.AnalysisMode.Dynamic))
    largest = 0.0
    c = world.centroids  # a view: follows the state
    c0 = np.array(world.initial_centroids[1])
    while world.time < 1.0 - 1e-9:
        world.step()
        largest = max(largest, float(np.linalg.norm(c[1] - c0)))
    assert largest < 1e-6
    assert all(c.state == dda.ContactState.Locked for c in world.contacts())


def granular_hash(steps: int, **edit) -> int:
    scene = dda.scenes.granular_box(10, 10)
    for k, v in edit.items():
        setattr(scene.settings, k, v)
    world = dda.World(scene)
    world.run(steps)
    return world.state_hash()


def test_same_scene_same_hash():
    h0 = dda.World(dda.scenes.granular_box(10, 10)).state_hash()
    a = granular_hash(50)
    b = granular_hash(50)
    assert a == b
    assert a != h0  # the grains moved
    assert granular_hash(50, gravity=(0.0, -9.0)) != a  # the hash sees a change of input
    assert granular_hash(49) != a


def _cpp_determinism_binary() -> Path | None:
    build = Path(os.environ.get("DDA_CPP_BUILD_DIR", REPO / "build"))
    exe = build / "tests" / "cpp" / "determinism_test"
    if not exe.is_file() or not os.access(exe, os.X_OK):
        return None
    sources = [p for d in ("libdda/src", "libdda/src/solver", "libdda/include/dda") for p in (REPO / d).glob("*") if p.is_file()]
    if sources and max(p.stat().st_mtime for p in sources) > exe.stat().st_mtime:
        return None  # stale: built from older engine sources
    return exe


def test_hash_equals_cpp_determinism_test():
    """The C++ test prints the hash of granular_box(10, 10) after 200 steps; Python must give the
    same 64 bits. Runs only where the C++ tests are built (scripts/test.sh builds them first)."""
    exe = _cpp_determinism_binary()
    if exe is None:
        pytest.skip("C++ determinism_test not built (or older than the engine sources)")
    out = subprocess.run([str(exe), "--gtest_filter=Determinism.SameSceneSameHash"],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    match = re.search(r"granular_box 100 particles: hash ([0-9a-f]{16})", out)
    assert match, out
    assert f"{granular_hash(200):016x}" == match.group(1)
