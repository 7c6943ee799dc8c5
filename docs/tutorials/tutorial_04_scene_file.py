# SPDX-License-Identifier: MIT
"""
A scene file from scratch
=========================

A scene file is JSON (``"format": "libdda-scene"`` and its ``"version"``). Fields left out take
their defaults; every
setting is checked against its unit and range (:doc:`../user_guide/settings`), and a bad value is
refused with its name. Here: a 1 m block on a 30 deg slope, friction 20 deg, written by hand,
loaded, run for 1 s and compared with the analytic slide s = g (sin a - cos a tan phi) t^2 / 2.
"""
import json
import math
import tempfile
from pathlib import Path

import dda

a = math.radians(30)
rotate = lambda x, y: [x * math.cos(a) - y * math.sin(a), x * math.sin(a) + y * math.cos(a)]  # noqa: E731
text = json.dumps({
    "format": "libdda-scene", "version": dda.SCENE_FORMAT_VERSION,
    "materials": [{"name": "rock", "youngs_modulus": 1e9, "poisson_ratio": 0.25, "density": 2000}],
    "blocks": [
        {"model": "fixed", "vertices": [rotate(0, -0.5), rotate(6, -0.5), rotate(6, 0), rotate(0, 0)]},
        {"model": "rigid", "vertices": [rotate(4, 0), rotate(5, 0), rotate(5, 1), rotate(4, 1)]},
    ],
    "default_joint": {"friction_deg": 20},
    "settings": {"mode": "dynamic", "gravity": [0, -9.81], "time_step": 1e-3, "max_time_step": 1e-3,
                 "adaptive_penalty": False},
}, indent=1)
path = Path(tempfile.mkdtemp()) / "incline.json"
path.write_text(text)

scene = dda.load_scene(str(path))
world = dda.World(scene)
dda.run(world, 1000)
moved = world.centroids[1] - world.initial_centroids[1]
s = -(moved[0] * math.cos(a) + moved[1] * math.sin(a))  # down the slope
exact = 0.5 * 9.81 * (math.sin(a) - math.cos(a) * math.tan(math.radians(20))) * world.time ** 2
print(f"slid {s:.6f} m in {world.time:.3f} s; analytic {exact:.6f} m (relative error {s / exact - 1:+.1e})")

# %%
# A value out of range is refused with the field's name:
bad = json.loads(text)
bad["settings"]["max_displacement_ratio"] = 2
try:
    dda.scene_from_json(json.dumps(bad))
except ValueError as e:
    print(e)
