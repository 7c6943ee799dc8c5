# SPDX-License-Identifier: MIT
"""
Analysing a run
===============

A run folder written as ``biaxial_sand`` writes one, read back, and what the particles did between
the first peak and the end: their rotations, the packing of their centre lines, the Voronoi
porosity, the local strain and whether it localises in a band (with its significance against a
homogeneous field, :doc:`../shear_band`).
"""
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import dda
import dda.analysis as an
import dda.plot
from dda.biaxial import run_test

config = dda.BiaxialConfig()
config.protocol = [dda.ProtocolSegment.load_to_strain(0.03)]  # to 3 %, past the first collapse
folder = Path(tempfile.mkdtemp()) / "run"
summary = run_test(config, folder, frame_every=100, quiet=True)  # history.csv, frames/, summary.json
run = dda.load_run(folder)
print(f"{len(run.history['step'])} steps, {len(run.frames)} frames; first peak phi "
      f"{run.summary['first_peak']['phi_deg']:.1f} deg at step {run.summary['first_peak']['step']}")

# %%
# The snapshots at the first peak and at the end.
before = run.snapshot(run.nearest_frame(run.summary["first_peak"]["step"]))
after = run.snapshot(len(run.frames) - 1)
turn_rad = an.rotation_increments_rad(before, after)
stats = an.rotation_statistics(turn_rad)
print(f"rotation since the first peak: mean {np.degrees(stats.mean_rad):+.2f} deg, "
      f"std {np.degrees(stats.std_dev_rad):.2f} deg")
for name, snap in (("first peak", before), ("end", after)):
    packing = an.summarize(an.packing_angles(snap))
    print(f"at the {name}: grains triangular {packing.fraction_triangular:.2f}, square {packing.fraction_square:.2f}, "
          f"neither {packing.fraction_other:.2f}")
cells = an.voronoi_porosity(after)
print(f"Voronoi porosity: {cells.global_porosity:.3f} over the cells, median {np.nanmedian(cells.porosity):.3f} of a cell")

# %%
# The local strain from the first peak to the end, and the band detector's verdict.
strain = an.local_strain(before, after)
field = an.band_indicator(strain, turn_rad)
result = an.detect_shear_bands(after.centroid, field)
band = result.bands[0] if result.bands else None
if band is not None:
    print(f"strongest strip: {np.degrees(an.inclination_to_minor_axis_rad(band.angle_rad)):.1f} deg to the horizontal, "
          f"{1e3 * band.thickness:.0f} mm thick; p = {result.p_value:.3f}, "
          f"{'a band' if result.significant else result.reason}")
fig = dda.plot.configuration(after, before, band=result if result.significant else None)
plt.show()
