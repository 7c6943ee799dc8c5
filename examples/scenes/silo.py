# SPDX-License-Identifier: MIT
"""Grains in a silo: Janssen's wall-stress saturation. A vertical slot of width D = 0.1 m between
two fixed walls (friction phi_w = 25 deg, mu_w = tan phi_w) on a floor, filled with 300 random
grains (regular 5- to 8-gons of 10-16 mm at random orientations, grain friction 30 deg) that fall
and settle under gravity to H/D of about 4.5 (dynamic mode, velocities damped by 0.995 a step).
From t = 0.7 s the floor sinks at a steady 5 mm/s, a slow discharge: the grains slide down along
the walls, whose friction then acts upwards, as Janssen assumes. A slice at depth z below the
surface hands its weight to the walls through a friction mu sigma_h on each, sigma_h = K sigma_v,
so per unit thickness

    sigma_v(z) = rho_b g D / (2 K mu) (1 - exp(-2 K mu z / D)),   F_floor = D sigma_v(H):

the floor carries F_floor / W = (1 - exp(-x)) / x of the grains' weight W, x = 2 K mu H / D, and
the walls' normal stress saturates at rho_b g D / (2 mu) whatever K.

Measured, as means over samples from 0.9 s to the end of the run: W from the grains' areas, the
bulk density rho_b from the solid fraction mid-column, H = W / (rho_b g D), K = sum A sigma_xx /
sum A sigma_yy over the grains (by equilibrium, D times a wall's normal force over the integral
of sigma_v down the column) and the friction the walls mobilise, mu = T / N (their vertical over
their normal force). The check: the floor's share of W within 0.05 of Janssen's (1 - exp(-x)) / x
with the measured K and mu. Since W = F_floor + T in any case, it tests Janssen's exponential
profile of sigma_v; the friction's mobilisation is printed beside it: Janssen with mu_w, the
state as filled (the walls' contacts locked below their friction limit, the floor carrying most
of the weight) and the state at the end of the run (in the full run the column slides down as
one plug, every wall contact sliding, mu = mu_w).

    python3 examples/scenes/silo.py [--steps N] [--out DIR]   # run, draw, check
    python3 examples/scenes/silo.py --write                   # rewrite silo.json from build_scene()
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

import dda
from _example import scene_and_arguments

D, GRAINS, SEED = 0.1, 300, 1       # slot width (m), grain count, the specimen's seed
D_MIN, D_MAX = 0.010, 0.016         # grains' circumscribed diameters (m)
WALL_FRICTION, GRAIN_FRICTION = 25.0, 30.0  # deg
DENSITY, G = 2650.0, 9.81           # grain density (kg/m^3), m/s^2
SINK_START, SINK_RATE = 0.7, 5e-3   # when the floor starts to sink (s), its speed (m/s)
TRANSIENT = 0.2                     # s after SINK_START left out of the averages
SAMPLE_EVERY = 10                   # steps between samples of the averages
THICK = 0.02                        # walls' and floor's thickness (m)
FLOOR, LEFT, RIGHT, FIRST_GRAIN = 0, 1, 2, 3  # block indices
TOLERANCE = 0.05                    # of W: the check's bound on |F_floor - F_Janssen|


def _rectangle(x0: float, y0: float, x1: float, y1: float) -> list[tuple[float, float]]:
    """The counter-clockwise corners of [x0, x1] x [y0, y1] (m)."""
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def build_scene() -> dda.Scene:
    """Block 0 the floor (x from 0 to D, top at y = 0; prescribed, sinking from SINK_START),
    blocks 1 and 2 the left and right walls (fixed, reaching below the floor so that no gap opens
    as it sinks), blocks 3 on the grains: the library's random specimen, a loose packing of
    regular 5- to 8-gons at random orientations in a box of width D (circle coverage 0.54, the
    densest it makes, so the grains fall as little as they can). Joint groups: 0 the grains, 1 the
    walls, 2 the floor; the walls and the floor have no contacts with each other."""
    spec = dda.random_specimen(dda.RandomSpecimenSpec(count=GRAINS, width=D, d_min=D_MIN, d_max=D_MAX, order=0,
                                                      order_min=5, order_max=8, loose_coverage=0.54, seed=SEED))
    s = dda.Scene()
    s.materials = [dda.Material(name="grain", youngs_modulus=1e8, poisson_ratio=0.25, density=DENSITY)]
    top = spec.height + THICK
    # Steps of 1 ms in the schedule's ramps: the floor reaches its speed within a step.
    s.add_block(dda.BlockSpec(_rectangle(0.0, -THICK, D, 0.0), model=dda.BlockModel.Rigid, joint_group=2,
                              prescribed_dofs=0b111, prescribed_rate=(0.0, -SINK_RATE, 0.0, 0.0, 0.0, 0.0),
                              rate_schedule=dda.TimeTable([SINK_START, SINK_START + 1e-3], [0.0, 1.0])))
    s.add_block(dda.BlockSpec(_rectangle(-THICK, -3 * THICK, 0.0, top), model=dda.BlockModel.Fixed, joint_group=1))
    s.add_block(dda.BlockSpec(_rectangle(D, -3 * THICK, D + THICK, top), model=dda.BlockModel.Fixed, joint_group=1))
    for p in spec.particles:
        s.add_block(dda.BlockSpec(p))
    s.default_joint = dda.JointProperties(friction_deg=GRAIN_FRICTION)  # grain-grain and grain-floor
    off = dda.JointProperties(contact_enabled=False)
    s.joints = [dda.JointRule(0, 1, dda.JointProperties(friction_deg=WALL_FRICTION)),
                dda.JointRule(1, 1, off), dda.JointRule(1, 2, off), dda.JointRule(2, 2, off)]
    st = s.settings
    st.mode = dda.AnalysisMode.Dynamic
    st.gravity = (0.0, -G)
    st.time_step = st.max_time_step = 1e-3
    # The damping brings the column to rest by SINK_START; on the column sinking at 5 mm/s its
    # drag is 0.25 % of the weight at dt = 1 ms, which the floor and the walls then do not carry.
    st.velocity_ratio = 0.995
    s.run = dda.RunRequest(steps=7000, frame_every=500)
    return s


class Averages:
    """Sums of the sampled quantities over the sinking floor's steps after the transient."""

    def __init__(self) -> None:
        self.samples = 0
        self.floor = self.wall_shear = self.wall_normal = 0.0  # N/m
        self.sxx = self.syy = 0.0  # sum A sigma (Pa m^2), compression positive
        self.height = self.weight = self.rho_b = 0.0  # H (m), W (N/m), kg/m^3
        self.z_grains: list[np.ndarray] = []  # depth of each grain's centroid (m)
        self.grain_syy: list[np.ndarray] = []  # A sigma_yy of each grain (Pa m^2), compression positive
        self.z_wall: list[np.ndarray] = []  # depth of each closed wall contact (m)
        self.wall_n: list[np.ndarray] = []  # its normal force (N/m)


def _column(world: dda.World) -> tuple[float, float, float]:
    """(W (N/m), bulk density rho_b (kg/m^3), H = W / (rho_b g D) (m)) of the grains now, the
    solid fraction taken between 20 % and 70 % of the column's top, where the packing is away
    from the floor and the surface."""
    areas = np.asarray(world.areas[FIRST_GRAIN:])
    floor_top = float(world.block_vertices(FLOOR)[:, 1].max())
    y = np.asarray(world.centroids[FIRST_GRAIN:, 1]) - floor_top
    top = float(np.asarray(world.vertices[world.vertex_begin[FIRST_GRAIN]:, 1]).max()) - floor_top
    band = (y > 0.2 * top) & (y < 0.7 * top)
    solid = float(areas[band].sum()) / (D * 0.5 * top)
    weight = DENSITY * G * float(areas.sum())
    rho_b = solid * DENSITY
    return weight, rho_b, weight / (rho_b * G * D)


def _wall_forces(world: dda.World) -> tuple[float, float, float]:
    """(floor's load, the walls' vertical force on the grains (up +), their normal force) in N/m,
    both walls summed."""
    f = world.contact_forces  # on each block, from the grains
    return -float(f[FLOOR][1]), -float(f[LEFT][1] + f[RIGHT][1]), float(f[RIGHT][0] - f[LEFT][0])


def _stress_sums(world: dda.World) -> tuple[float, float]:
    """(sum A sigma_xx, sum A sigma_yy) over the grains (Pa m^2), compression positive."""
    a, s = np.asarray(world.areas[FIRST_GRAIN:]), np.asarray(world.stresses[FIRST_GRAIN:])
    return -float(np.sum(a * s[:, 0])), -float(np.sum(a * s[:, 1]))


def _sample(world: dda.World, acc: Averages) -> None:
    """Adds the world's present state to `acc`: forces, stress sums, and the depths (m, below the
    surface at H) of the grains and of the closed wall contacts for the profiles."""
    weight, rho_b, height = _column(world)
    floor, shear, normal = _wall_forces(world)
    sxx, syy = _stress_sums(world)
    acc.samples += 1
    acc.floor += floor
    acc.wall_shear += shear
    acc.wall_normal += normal
    acc.sxx += sxx
    acc.syy += syy
    acc.height += height
    acc.weight += weight
    acc.rho_b += rho_b
    floor_top = float(world.block_vertices(FLOOR)[:, 1].max())
    a, s = np.asarray(world.areas[FIRST_GRAIN:]), np.asarray(world.stresses[FIRST_GRAIN:])
    acc.z_grains.append(height - (np.asarray(world.centroids[FIRST_GRAIN:, 1]) - floor_top))
    acc.grain_syy.append(-a * s[:, 1])
    c = world.contact_arrays()
    on_wall = ((np.isin(c["a"], (LEFT, RIGHT)) | np.isin(c["b"], (LEFT, RIGHT)))
               & (c["state"] != int(dda.ContactState.Open)))
    acc.z_wall.append(height - (c["point"][on_wall, 1] - floor_top))
    acc.wall_n.append(c["normal_force"][on_wall])


def _state(world: dda.World) -> dict[str, float]:
    """The world's present state: time (s), the grains' largest speed (m/s), the floor's share of
    W, K, the walls' mobilised mu and Janssen's floor share with them and with mu_w."""
    floor, shear, normal = _wall_forces(world)
    weight, _, height = _column(world)
    sxx, syy = _stress_sums(world)
    k = sxx / syy if syy > 0 else math.nan
    mu = shear / normal if normal > 0 else math.nan
    return {"time_s": world.time, "speed": float(np.abs(world.velocities[FIRST_GRAIN:, :2]).max()),
            "floor_share": floor / weight, "K": k, "mu": mu, "janssen_floor_share": janssen_floor_share(k, mu, height),
            "janssen_floor_share_mu_w": janssen_floor_share(k, math.tan(math.radians(WALL_FRICTION)), height)}


def janssen_floor_share(k: float, mu: float, height: float) -> float:
    """Janssen's floor load over the weight, (1 - exp(-x)) / x with x = 2 K mu H / D: k the stress
    ratio K (-), mu the wall friction (-), height the fill height H (m)."""
    x = 2 * k * mu * height / D
    return (1 - math.exp(-x)) / x if x != 0 else 1.0


def _profiles(acc: Averages, bin_height: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(bin centres' depth (m), slice-mean sigma_v (Pa), wall normal stress (Pa, the two walls'
    mean)) in bins of `bin_height` (m) from the surface down, over the samples."""
    height = acc.height / acc.samples
    edges = np.arange(0.0, height + bin_height, bin_height)
    z = np.concatenate(acc.z_grains)
    sv = np.histogram(z, edges, weights=np.concatenate(acc.grain_syy))[0] / (D * bin_height * acc.samples)
    zw = np.concatenate(acc.z_wall)
    sh = np.histogram(zw, edges, weights=np.concatenate(acc.wall_n))[0] / (2 * bin_height * acc.samples)
    return 0.5 * (edges[1:] + edges[:-1]), sv, sh


def _figure(world: dda.World, acc: Averages, k: float, mu: float, rho_b: float, out: Path) -> Path:
    """Draws the silo as it ends (grains coloured by sigma_yy, the contact forces) beside the
    averaged profiles of sigma_v and of the walls' sigma_h against Janssen's with K (-), mu (-) and
    rho_b (kg/m^3); saves out/silo.png and returns its path."""
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 6.5), width_ratios=(1, 1.5), layout="constrained")
    syy = -np.asarray(world.stresses[FIRST_GRAIN:, 1]) / 1e3
    dda.plot.scene_configuration(world, ax=left, field=syy, field_label="sigma_yy (kPa, compression +)",
                                 title=f"t = {world.time:.2f} s, floor sinking {SINK_RATE * 1e3:g} mm/s")
    height = acc.height / acc.samples
    floor_top = float(world.block_vertices(FLOOR)[:, 1].max())
    left.set_ylim(floor_top - 3 * THICK, floor_top + height + 0.1)  # the column, not the empty walls above it
    z, sv, sh = _profiles(acc, 3 * D_MAX)
    zz = np.linspace(0.0, height, 200)
    sat = rho_b * G * D / (2 * mu)
    janssen = sat / k * (1 - np.exp(-2 * k * mu * zz / D))
    right.plot(sv / 1e3, z, "o", color="tab:blue", label="sigma_v, slice mean (grains' stresses)")
    right.plot(janssen / 1e3, zz, "-", color="tab:blue", label=f"Janssen sigma_v, K = {k:.2f}, mu = {mu:.2f}")
    right.plot(sh / 1e3, z, "s", color="tab:red", label="sigma_h on the walls (contacts)")
    right.plot(k * janssen / 1e3, zz, "-", color="tab:red", label="Janssen sigma_h = K sigma_v")
    right.axvline(sat / 1e3, color="tab:red", ls="--", lw=0.8, label="saturation rho_b g D / (2 mu)")
    right.plot(rho_b * G * zz / 1e3, zz, ":", color="0.4", label="no wall friction: rho_b g z")
    right.set_xlim(0, 1.3 * max(float(np.max(sv)), sat / k) / 1e3)
    right.set_ylim(height, 0)
    right.set_xlabel("stress (kPa)")
    right.set_ylabel("depth below the surface z (m)")
    right.set_title(f"mean over {acc.samples} samples of the sinking floor")
    right.legend(fontsize=8, loc="upper right")
    out.mkdir(parents=True, exist_ok=True)
    path = out / "silo.png"
    fig.savefig(path, dpi=120)
    dda.plot.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    parsed = scene_and_arguments("silo", __doc__, build_scene, argv)
    if parsed is None:  # --write
        return 0
    scene, a = parsed
    world = dda.World(scene)
    acc = Averages()
    filled: dict[str, float] = {}  # the state as filled

    def observe(w: dda.World, report: dda.StepReport) -> None:
        if w.time < SINK_START:  # the state as filled: the last step before the floor moves
            filled.update(_state(w))
        elif w.time >= SINK_START + TRANSIENT and w.step_count % SAMPLE_EVERY == 0:
            _sample(w, acc)

    dda.run(world, a.steps, progress=False, callback=observe)
    if acc.samples == 0:
        print(f"silo: the run ends at t = {world.time:.3f} s, before the averages start at "
              f"{SINK_START + TRANSIENT:g} s; more --steps")
        return 1
    weight, height = acc.weight / acc.samples, acc.height / acc.samples
    rho_b = acc.rho_b / acc.samples
    floor = acc.floor / acc.samples / weight
    k = acc.sxx / acc.syy
    mu = acc.wall_shear / acc.wall_normal
    mu_w = math.tan(math.radians(WALL_FRICTION))
    predicted = janssen_floor_share(k, mu, height)
    textbook = janssen_floor_share(k, mu_w, height)
    error = floor - predicted
    end = _state(world)
    path = _figure(world, acc, k, mu, rho_b, Path(a.out))
    print(f"silo: {GRAINS} grains, H/D = {height / D:.2f}; floor sinking from {SINK_START:g} s, mean over "
          f"{acc.samples} samples from {SINK_START + TRANSIENT:g} s to {world.time:.3f} s: K = {k:.3f}, walls "
          f"mobilise mu = {mu:.3f} (mu_w = {mu_w:.3f}); floor carries {floor:.3f} W, Janssen {predicted:.3f} W "
          f"with the measured K and mu ({error:+.3f} W), {textbook:.3f} W with mu_w")
    for name, st in (("as filled", filled), ("at the end", end)):
        print(f"silo: {name} (t = {st['time_s']:.3f} s, grains at up to {st['speed']:.4f} m/s): floor "
              f"{st['floor_share']:.3f} W, K {st['K']:.3f}, mu {st['mu']:.3f}; Janssen {st['janssen_floor_share']:.3f} W "
              f"with them, {st['janssen_floor_share_mu_w']:.3f} W with mu_w")
    print(f"silo: figure {path}")
    print(json.dumps({"floor_share": floor, "janssen_floor_share": predicted, "janssen_floor_share_mu_w": textbook,
                      "difference": error, "K": k, "mu_mobilised": mu, "mu_w": mu_w, "H_over_D": height / D,
                      "bulk_density": rho_b, "as_filled": filled, "end": end, "samples": acc.samples,
                      "time_s": world.time}))
    return 0 if abs(error) < TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
