# SPDX-License-Identifier: MIT
"""
An ensemble on Dask
===================

The paper's lattice bifurcates: a perturbation of 1e-7 m moves its largest peak by degrees, so
one run is an anecdote and the comparison is made from ensembles (:doc:`../ensembles`).
``dda.ensemble.run_ensemble`` runs one biaxial test per spec as Dask tasks, on a local cluster of
single-threaded worker processes or against a scheduler's address; each member equals a serial
run of its spec bit for bit. Here: four perturbed copies of the paper's test, loaded to 1 %.
The worker processes are spawned, so a script guards its work with ``if __name__ == "__main__"``.
"""
import matplotlib.pyplot as plt
import numpy as np

from dda.ensemble import perturbed_specs, run_ensemble


def main() -> None:
    specs = perturbed_specs(4, 1e-7)  # seeds 1..4: grains moved by up to 1e-7 m, turned by up to 1e-5 rad
    for s in specs:
        s["protocol"] = [("load", 0.01)]
    result = run_ensemble(specs, n_workers=2, progress=False)
    phi = result["table"]["first_phi_deg"]
    print(f"first peak phi over {len(phi)} members: {np.mean(phi):.2f} +- {np.std(phi, ddof=1):.2f} deg")
    fig, ax = plt.subplots(figsize=(5, 3))
    for c in result["curves"]:
        ax.plot(100 * c["eps1"], c["q_Pa"] / 1e3, color="0.5", lw=0.8)
    ax.set_xlabel("eps1 (%)")
    ax.set_ylabel("q (kPa)")
    ax.set_title("every member's q")
    plt.show()


if __name__ == "__main__":
    main()
