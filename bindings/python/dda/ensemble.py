"""Ensembles of biaxial tests run in parallel through Dask.

``run_ensemble(specs)`` runs one biaxial test per spec (a dict of BiaxialConfig fields, plus
the optional keys ``random`` -- RandomSpecimenSpec fields -- and ``target_porosity``) on a
Dask cluster and gathers the results into one table. With ``address=None`` it starts a
``distributed.LocalCluster`` on this machine (one single-threaded worker process per core);
``address="tcp://host:8786"`` sends the same work to an existing ``dask.distributed``
scheduler, e.g. a real cluster, whose workers have the ``dda`` package installed.

Each task builds its World on the worker (nothing but the small spec and the result cross
the network), so results are bit-identical to a serial run of the same spec.
"""
from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import numpy as np

import dda


def _run_one(spec: Mapping[str, Any]) -> dict[str, Any]:
    """Runs one spec on a worker; returns its summary figures and curves (numpy arrays)."""
    spec = dict(spec)
    random = spec.pop("random", None)
    target_porosity = spec.pop("target_porosity", 0.2)
    label = spec.pop("label", None)
    protocol = spec.pop("protocol", None)
    config = dda.BiaxialConfig(**spec)
    if protocol is not None:
        config.protocol = [
            dda.ProtocolSegment.load_to_strain(v) if kind == "load" else dda.ProtocolSegment.unload_to_deviator(v)
            for kind, v in protocol
        ]
    if random is not None:
        loose = dda.random_specimen(dda.RandomSpecimenSpec(**random))
        config.specimen = dda.compact_specimen(loose, config, target_porosity).specimen
    test = dda.BiaxialTest(config)
    test.consolidate()
    test.run_protocol()
    h = test.history
    shear = h[h["segment"] >= 0]
    summary = dda.summarize(h, config.sigma3)
    return {
        "label": label,
        "particles": test.particles,
        "steps": int(len(h)),
        "peak_q": summary.peak_q,
        "phi_peak_deg": summary.phi_peak_deg,
        "residual_q": summary.residual_q,
        "largest_dilation": summary.largest_dilation,
        "porosity_consolidated": summary.porosity_consolidated,
        "state_hash": f"{test.world.state_hash():016x}",
        "eps1": np.asarray(shear["eps1"]),
        "q": np.asarray(shear["q"]),
        "eps_v": np.asarray(shear["eps_v"]),
    }


def run_ensemble(
    specs: Iterable[Mapping[str, Any]],
    address: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Runs every spec as a Dask task and gathers one table.

    specs: dicts of BiaxialConfig field values (e.g. {"strain_per_step": 5e-5}), optional
        "random" (RandomSpecimenSpec fields, e.g. {"count": 60, "seed": 3}), "target_porosity",
        "protocol" (a list of ("load", strain) / ("unload", q in Pa)) and "label".
    address: a dask.distributed scheduler address; None starts a LocalCluster.
    n_workers: worker processes of the LocalCluster (default: the machine's cores).
    Returns a dict: "table" (column name -> numpy array, one row per spec, in spec order) and
    "curves" (per spec: eps1, q, eps_v arrays of the shear part).
    """
    from dask.distributed import Client, LocalCluster, as_completed

    specs = [dict(s) for s in specs]
    if not specs:
        raise ValueError("run_ensemble: no specs")
    cluster = None
    if address is None:
        import os

        cluster = LocalCluster(n_workers=n_workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = [client.submit(_run_one, s, pure=False, key=f"dda-spec-{k}") for k, s in enumerate(specs)]
        index = {f.key: k for k, f in enumerate(futures)}
        results: list[dict[str, Any] | None] = [None] * len(specs)
        for done, future in enumerate(as_completed(futures), 1):
            results[index[future.key]] = future.result()  # re-raises a worker's error here
            if progress:
                import sys

                print(f"\rensemble: {done}/{len(specs)} done", end="", file=sys.stderr, flush=True)
        if progress:
            import sys

            print(file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    scalar = [k for k in results[0] if k not in ("eps1", "q", "eps_v")]
    table = {k: np.array([r[k] for r in results]) for k in scalar}
    curves = [{"eps1": r["eps1"], "q": r["q"], "eps_v": r["eps_v"]} for r in results]
    return {"table": table, "curves": curves}


def plot_spread(result: Mapping[str, Any], out: str | None = None, grid: Sequence[float] | None = None):
    """Stress-strain spread of an ensemble: every curve, and the mean +- one standard deviation
    of q and eps_v on a common eps1 grid (loading branches only, eps1 increasing)."""
    import matplotlib

    if out is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    curves = result["curves"]
    top = min(float(np.max(c["eps1"])) for c in curves)
    eps = np.asarray(grid) if grid is not None else np.linspace(0.0, top, 200)
    fig, (aq, av) = plt.subplots(2, 1, sharex=True, figsize=(7, 7))
    qs, vs = [], []
    for c in curves:
        e = np.maximum.accumulate(c["eps1"])  # the envelope in strain: unloading folds onto it
        keep = np.r_[True, np.diff(e) > 0]
        qs.append(np.interp(eps, e[keep], c["q"][keep]))
        vs.append(np.interp(eps, e[keep], c["eps_v"][keep]))
        aq.plot(100 * c["eps1"], c["q"] / 1e3, color="0.75", lw=0.8)
        av.plot(100 * c["eps1"], 100 * c["eps_v"], color="0.75", lw=0.8)
    qs, vs = np.array(qs), np.array(vs)
    for ax, data, scale in ((aq, qs / 1e3, 1.0), (av, 100 * vs, 1.0)):
        m, s = data.mean(axis=0), data.std(axis=0)
        ax.plot(100 * eps, m * scale, color="C0", lw=2, label=f"mean of {len(curves)}")
        ax.fill_between(100 * eps, (m - s) * scale, (m + s) * scale, color="C0", alpha=0.25, label="+- 1 std")
        ax.grid(True, alpha=0.4)
        ax.legend(loc="best")
    aq.set_ylabel("deviator q (kPa)")
    av.set_ylabel("volume strain eps_v (%), compression +")
    av.set_xlabel("axial strain eps1 (%)")
    aq.set_title("Ensemble spread of the stress-strain curves")
    fig.tight_layout()
    if out is not None:
        fig.savefig(out, dpi=110)
    return fig
