# SPDX-License-Identifier: MIT
"""A rock slope of jointed blocks: three 1 m blocks resting in a row on a bedding plane that
dips 35 deg out of the slope, separated by smooth cross joints, the toe block's bedding joint
rougher than the two above it (25 deg). Which blocks slide? By limit equilibrium the row moves as one when its driving weight
beats the friction of all three joints, 3 tan a > tan phi_toe + 2 tan phi: with a toe of 55 deg
it holds (1.93 against 1.72, in units of W cos a), with 40 deg the whole row slides at
a = g (sin a - cos a (tan phi_toe + 2 tan phi) / 3), the upper blocks pushing the toe.

    python3 examples/scenes/slope.py [--steps N] [--out DIR]   # run both toes, draw, check
    python3 examples/scenes/slope.py --write                   # rewrite slope.json from build_scene()
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import dda
from _example import scene_and_arguments

DIP, PHI, G = 35.0, 25.0, 9.81  # bedding dip (deg), upper joints' friction (deg), m/s^2
HOLDING_TOE, SLIDING_TOE = 55.0, 40.0  # the toe's bedding friction (deg): the row holds / slides


def _rotate(x: float, y: float) -> tuple[float, float]:
    """Bedding frame (x down the dip, y out of the plane) to the world's (gravity along -y)."""
    a = math.radians(DIP)
    return (x * math.cos(a) + y * math.sin(a), -x * math.sin(a) + y * math.cos(a))


def build_scene(toe_friction_deg: float = SLIDING_TOE) -> dda.Scene:
    """Block 0 the fixed rock below the bedding plane (joint group 0); blocks 1, 2, 3 the row, from
    the top down (groups 1, 1, 2): block 3 is the toe."""
    s = dda.Scene()
    s.materials = [dda.Material(name="rock", youngs_modulus=1e10, poisson_ratio=0.25, density=2600)]
    s.add_block(dda.BlockSpec([_rotate(x, y) for x, y in ((-1, -1), (6, -1), (6, 0), (-1, 0))], model=dda.BlockModel.Fixed))
    for k in range(3):
        s.add_block(dda.BlockSpec([_rotate(x, y) for x, y in ((k, 0), (k + 1, 0), (k + 1, 1), (k, 1))],
                                  model=dda.BlockModel.Rigid, joint_group=2 if k == 2 else 1))
    # Smooth joints between the blocks: each block's bedding joint then carries its own W cos a, as
    # limit equilibrium takes it. Rough ones (30 deg) let the upper blocks lean on the toe, whose
    # rougher joint then carries more of the row's weight: the row slides 0.320 m in 1 s, not 0.441.
    s.default_joint = dda.JointProperties(friction_deg=0.0)
    s.joints = [dda.JointRule(0, 1, dda.JointProperties(friction_deg=PHI)),
                dda.JointRule(0, 2, dda.JointProperties(friction_deg=toe_friction_deg))]
    st = s.settings
    st.mode = dda.AnalysisMode.Dynamic
    st.gravity = (0.0, -9.81)
    st.time_step = st.max_time_step = 1e-3
    st.adaptive_penalty = False
    s.run = dda.RunRequest(steps=1000, frame_every=250)
    return s


def slides(world: dda.World) -> list[float]:
    """Each row block's displacement down the dip (m)."""
    a = math.radians(DIP)
    down = (math.cos(a), -math.sin(a))
    c, c0 = world.centroids, world.initial_centroids
    return [float((c[i][0] - c0[i][0]) * down[0] + (c[i][1] - c0[i][1]) * down[1]) for i in (1, 2, 3)]


def predicted_acceleration(toe: float) -> float:
    """The row's acceleration down the dip (m/s^2) by limit equilibrium; 0 if it holds."""
    a = math.radians(DIP)
    resist = math.cos(a) * (math.tan(math.radians(toe)) + 2 * math.tan(math.radians(PHI))) / 3
    return max(0.0, G * (math.sin(a) - resist))


def main(argv: list[str] | None = None) -> int:
    parsed = scene_and_arguments("slope", __doc__, build_scene, argv)
    if parsed is None:  # --write
        return 0
    scene, a = parsed
    steps = a.steps
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    result, ok = {}, True
    for ax, toe, sc in ((axes[0], HOLDING_TOE, build_scene(HOLDING_TOE)), (axes[1], SLIDING_TOE, scene)):
        world = dda.World(sc)
        dda.run(world, steps, progress=False)
        d = slides(world)
        t = world.time
        expected = 0.5 * predicted_acceleration(toe) * t * t
        moving = [x > 1e-4 for x in d]
        if expected > 0:
            error = d[2] / expected - 1
            ok &= all(moving) and abs(error) < 1e-3
            verdict = f"slides {d[2]:.5f} m in {t:.3f} s, limit equilibrium {expected:.5f} m ({error:+.2e})"
        else:
            error = math.nan
            ok &= not any(moving)
            verdict = f"holds: largest movement {max(abs(x) for x in d) * 1e6:.3f} um in {t:.3f} s"
        print(f"slope, toe friction {toe:g} deg: blocks {['slides' if m else 'stays' for m in moving]}; {verdict}")
        result[f"toe_{toe:g}"] = {"displacement_m": d, "predicted_m": expected, "relative_error": error}
        field = [x * 1e3 for x in d]
        dda.plot.scene_configuration(world, ax=ax, field=field, field_label="slide down the dip (mm)",
                                     limits=(0.0, max(1.0, 1e3 * 0.5 * predicted_acceleration(SLIDING_TOE) * t * t)),
                                     title=f"toe friction {toe:g} deg, upper joints {PHI:g} deg, dip {DIP:g} deg")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "slope.png", dpi=120)
    dda.plot.close(fig)
    print(json.dumps(result))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
