# SPDX-License-Identifier: MIT
"""Verification scenes with analytic answers: the same fixed inputs as the C++ tests,
examples and benchmarks (``dda::scenes`` in ``dda/verification_scenes.h``).

incline(slope_deg, friction_deg, mode=Dynamic, g=9.81, size=0.5, length=4.0, start=3.0)
    block 1 on a fixed plank (block 0) at slope_deg; analytic
    d(t) = g (sin a - cos a tan phi) t^2 / 2 when phi < a, else 0.
incline_displacement(world, slope_deg)
    down-slope displacement (m) of the incline block.
spinning_square(omega_rad_s, dt, exact_rotation), compressed_block(force, ...), stack(count, ...),
diamonds(force, size=1.0), granular_box(rows=10, columns=10),
square_grid(rows, columns, size=1.0)
    the benchmarks' static grids of deformable squares on a fixed base.
"""
from __future__ import annotations

from ._core import scenes as _scenes

incline = _scenes.incline
incline_displacement = _scenes.incline_displacement
spinning_square = _scenes.spinning_square
compressed_block = _scenes.compressed_block
stack = _scenes.stack
diamonds = _scenes.diamonds
granular_box = _scenes.granular_box
square_grid = _scenes.square_grid

__all__ = [
    "compressed_block",
    "diamonds",
    "granular_box",
    "incline",
    "incline_displacement",
    "spinning_square",
    "square_grid",
    "stack",
]
