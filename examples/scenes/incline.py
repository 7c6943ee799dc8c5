# SPDX-License-Identifier: MIT
"""A block sliding down a 30 deg incline with friction 20 deg (dynamic mode): it slides
s(t) = g (sin a - cos a tan phi) t^2 / 2, 0.9064 m in 1 s. The check compares the slide with
that answer (within 1e-4 relative at the scene's dt = 1e-3 s).

    python3 examples/scenes/incline.py [--steps N] [--out DIR]   # run, draw, check
    python3 examples/scenes/incline.py --write                   # rewrite incline.json from build_scene()
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import dda
from _example import scene_and_arguments

SLOPE, FRICTION, G = 30.0, 20.0, 9.81  # deg, deg, m/s^2


def build_scene() -> dda.Scene:
    """The library's incline (block 0 the fixed plank, block 1 the 0.5 m block), 1,000 steps of 1 ms."""
    s = dda.scenes.incline(SLOPE, FRICTION)
    s.run = dda.RunRequest(steps=1000, frame_every=250)
    return s


def main(argv: list[str] | None = None) -> int:
    parsed = scene_and_arguments("incline", __doc__, build_scene, argv)
    if parsed is None:  # --write
        return 0
    scene, a = parsed
    world = dda.World(scene)
    dda.run(world, a.steps, progress=False)
    t = world.time
    slid = dda.scenes.incline_displacement(world, SLOPE)
    alpha, phi = math.radians(SLOPE), math.radians(FRICTION)
    exact = 0.5 * G * (math.sin(alpha) - math.cos(alpha) * math.tan(phi)) * t * t
    error = slid / exact - 1
    out = Path(a.out)
    fig = dda.plot.scene_configuration(world,
                                       title=f"incline {SLOPE:g} deg, friction {FRICTION:g} deg, t = {t:.3f} s",
                                       out=out / "incline.png")
    dda.plot.close(fig)
    print(f"incline: slid {slid:.6f} m in {t:.4f} s, analytic {exact:.6f} m, relative error {error:+.2e}; "
          f"figure {out / 'incline.png'}")
    print(json.dumps({"slid_m": slid, "analytic_m": exact, "relative_error": error}))
    return 0 if abs(error) < 1e-4 else 1


if __name__ == "__main__":
    sys.exit(main())
