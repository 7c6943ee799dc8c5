# SPDX-License-Identifier: MIT
"""
Your own scene from Python
==========================

Eleven-sided grains dropped into a fixed box under gravity, in dynamic mode: a scene built block
by block, run, and drawn.
"""
import matplotlib.pyplot as plt
import numpy as np

import dda

scene = dda.Scene()
scene.materials[0].density = 2650  # kg/m^3; E and nu keep their defaults (Pa, -)
# The box: a floor and two walls, fixed (left out of the system).
for xy in ([[-0.02, -0.02], [0.22, -0.02], [0.22, 0], [-0.02, 0]],
           [[-0.02, 0], [0, 0], [0, 0.3], [-0.02, 0.3]],
           [[0.2, 0], [0.22, 0], [0.22, 0.3], [0.2, 0.3]]):
    scene.add_block(np.array(xy), model=dda.BlockModel.Fixed)
# Grains: 11-gons of circumscribed radius 9 mm on a loose grid, each turned a little.
rng = np.random.default_rng(1)
for row in range(4):
    for col in range(8):
        centre = (0.02 + 0.022 * col + 0.008 * (row % 2), 0.03 + 0.03 * row)
        scene.add_block(dda.regular_polygon(11, 0.009, centre, rng.uniform(0, np.pi)))
scene.default_joint.friction_deg = 25
scene.settings.mode = dda.AnalysisMode.Dynamic
scene.settings.gravity = (0, -9.81)  # m/s^2
scene.settings.time_step = scene.settings.max_time_step = 1e-3  # s

world = dda.World(scene)  # ValueError naming the block or setting that is wrong
report = dda.run(world, 400)  # 400 steps; dt is cut where a step would move a vertex too far
print(f"{world.time:.3f} s simulated, {report.contacts} contacts "
      f"({report.sliding} sliding, {report.locked} locked), largest penetration {report.max_penetration_m:.2e} m")

# %%
# The grains at rest, drawn from the world's vertex arrays (read-only views, no copy).
fig, ax = plt.subplots(figsize=(4, 4))
for b in range(world.block_count):
    xy = world.block_vertices(b)
    ax.fill(xy[:, 0], xy[:, 1], color="0.6" if b < 3 else "tab:orange", ec="k", lw=0.5)
ax.set_aspect("equal")
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_title(f"32 grains after {world.time:.2f} s")
plt.show()
