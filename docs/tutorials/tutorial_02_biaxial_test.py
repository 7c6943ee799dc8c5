# SPDX-License-Identifier: MIT
"""
The paper's biaxial test
========================

The paper's specimen (50 eleven-sided grains of 20 mm in the closed lattice), consolidated to
200 kPa and loaded to 1 % axial strain at sigma3 = 200 kPa; the run's figures and its curve. The
full protocol (to 13 %, with two unloadings) is ``build/examples/biaxial_sand`` or
``python -m dda.biaxial``; a single run of this bifurcating lattice is an anecdote, and the
comparison with the paper is made from ensembles (:doc:`../ensembles`).
"""
import matplotlib.pyplot as plt

import dda
import dda.analysis

config = dda.BiaxialConfig()  # the paper's test
config.protocol = [dda.ProtocolSegment.load_to_strain(0.01)]  # a short protocol: load to 1 %
test = dda.BiaxialTest(config)
test.consolidate()  # isotropic, to 200 kPa
z = dda.analysis.coordination(dda.analysis.snapshot_from_world(test))
print(f"consolidated: mean coordination {z.z:.3f}, box porosity {test.history[-1]['porosity']:.4f}")
test.run_protocol()
summary = dda.summarize(test.history, config.sigma3)
first = summary.first_peak
print(f"first peak: q {first.q_Pa / 1e3:.0f} kPa at eps1 {100 * first.eps1:.3f} %, phi {first.phi_deg:.1f} deg; "
      f"{summary.collapses} collapses; sigma3 within {100 * summary.sigma3_largest_deviation:.2f} %")

# %%
# q and the volume strain against the axial strain (``test.history`` is a numpy structured
# array, one record a step; consolidation steps have segment -1).
h = test.history[test.history["segment"] >= 0]
fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(5, 5))
a.plot(100 * h["eps1"], h["q_Pa"] / 1e3)
a.axvline(100 * first.eps1, color="0.5", ls=":")
a.set_ylabel("q (kPa)")
b.plot(100 * h["eps1"], 100 * h["eps_v"])
b.set_xlabel("eps1 (%)")
b.set_ylabel("eps_v (%, compression +)")
plt.show()
