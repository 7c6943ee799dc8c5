# SPDX-License-Identifier: MIT
"""A semicircular masonry arch under its own weight: 15 rigid voussoirs on two fixed abutments,
friction 40 deg. At thickness t = 0.15 R it stands; at t = 0.09 R, below the least thickness at
which a thrust line fits inside it (about 0.11 R: Heyman's 0.1075 R for a continuous semicircle),
it is a mechanism and its keystone keeps falling. The check runs both and compares the keystone's
settlement over the last third of the run.

The scene sets Settings.close_to_open_tolerance (f0) to 1e-9: with the default 2e-7, a closed
contact opens only once its gap passes f0 w0 (0.24 um here), and until then its normal spring
pulls, so the joints hold tension and even a 0.03 R arch stands (docs/open_work.md).

    python3 examples/scenes/arch.py [--steps N] [--out DIR]   # run, draw, check
    python3 examples/scenes/arch.py --write                   # rewrite arch.json from build_scene()
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import dda
from _example import scene_and_arguments

R, N = 1.0, 15      # centreline radius (m), voussoirs
THICK, THIN = 0.15, 0.09  # t / R of the arch that stands and of the one that cannot
KEYSTONE = N // 2 + 2     # its block index (after the two abutments)


def _point(r: float, theta: float) -> tuple[float, float]:
    return (r * math.cos(theta), r * math.sin(theta))


def build_scene(thickness: float = THICK) -> dda.Scene:
    """The arch of thickness `thickness` R: blocks 0 and 1 the fixed abutments, 2 .. N + 1 the
    voussoirs, voussoir k spanning the angles pi k / N to pi (k + 1) / N."""
    t = thickness * R
    s = dda.Scene()
    s.materials = [dda.Material(name="stone", youngs_modulus=1e10, poisson_ratio=0.2, density=2400)]
    ri, ro = R - t / 2, R + t / 2
    for x0 in (ri - 0.2, -ro - 0.2):  # the right and the left abutment, 0.2 m beyond the feet
        s.add_block(dda.BlockSpec([(x0, -0.4), (x0 + t + 0.4, -0.4), (x0 + t + 0.4, 0.0), (x0, 0.0)],
                                  model=dda.BlockModel.Fixed))
    for k in range(N):
        a, b = math.pi * k / N, math.pi * (k + 1) / N
        s.add_block(dda.BlockSpec([_point(ri, a), _point(ro, a), _point(ro, b), _point(ri, b)], model=dda.BlockModel.Rigid))
    s.default_joint = dda.JointProperties(friction_deg=40.0)
    st = s.settings
    st.mode = dda.AnalysisMode.Static
    st.gravity = (0.0, -9.81)
    st.time_step = st.max_time_step = 1e-3
    st.close_to_open_tolerance = 1e-9
    s.run = dda.RunRequest(steps=300, frame_every=100)
    return s


def keystone_fall(scene: dda.Scene, steps: int) -> tuple[dda.World, float, float]:
    """Runs `steps` steps: (the world, the keystone's settlement at the end (m), its settlement
    over the last third of the steps (m))."""
    world = dda.World(scene)
    y0 = world.centroids[KEYSTONE][1]
    dda.run(world, steps - steps // 3, progress=False)
    y1 = world.centroids[KEYSTONE][1]
    dda.run(world, steps // 3, progress=False)
    y2 = world.centroids[KEYSTONE][1]
    return world, y0 - y2, y1 - y2


def main(argv: list[str] | None = None) -> int:
    parsed = scene_and_arguments("arch", __doc__, build_scene, argv)
    if parsed is None:  # --write
        return 0
    scene, a = parsed
    steps = a.steps
    thick, thick_total, thick_late = keystone_fall(scene, steps)
    thin, thin_total, thin_late = keystone_fall(build_scene(THIN), steps)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    for ax, world, t in ((axes[0], thick, THICK), (axes[1], thin, THIN)):
        dda.plot.scene_configuration(world, ax=ax, limits=(-2.0, 2.0), title=f"t/R = {t}: {world.step_count} steps")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "arch.png", dpi=120)
    dda.plot.close(fig)
    print(f"arch t/R {THICK}: keystone settled {thick_total * 1e6:.3f} um, {thick_late * 1e6:.3g} um in the last "
          f"{steps // 3} steps (stands)")
    print(f"arch t/R {THIN}: keystone settled {thin_total * 1e6:.3f} um, {thin_late * 1e6:.3g} um in the last "
          f"{steps // 3} steps (falls); figure {out / 'arch.png'}")
    print(json.dumps({"thick_late_settlement_m": thick_late, "thin_late_settlement_m": thin_late}))
    return 0 if abs(thick_late) < 1e-9 and thin_late > 1e-5 else 1


if __name__ == "__main__":
    sys.exit(main())
