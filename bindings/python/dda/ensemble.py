# SPDX-License-Identifier: MIT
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
    perturbation = spec.pop("perturbation", None)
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
    if perturbation is not None:
        config.perturbation = dda.SpecimenPerturbation(**perturbation)
    import time

    t0 = time.perf_counter()
    test = dda.BiaxialTest(config)
    consolidation_steps = test.consolidate()
    test.run_protocol()
    h = test.history
    shear = h[h["segment"] >= 0]
    summary = dda.summarize(h, config.sigma3, float("nan"))
    return {
        "label": label,
        "summary_json": dda.summary_json(test, summary, consolidation_steps, time.perf_counter() - t0),
        "first_peak_q_Pa": summary.first_peak.q_Pa,
        "first_phi_deg": summary.first_peak.phi_deg,
        "particles": test.particles,
        "steps": int(len(h)),
        "peak_q_Pa": summary.peak_q,
        "phi_peak_deg": summary.phi_peak_deg,
        "residual_q_Pa": summary.residual_q,
        "largest_dilation": summary.largest_dilation,
        "porosity_consolidated": summary.porosity_consolidated,
        "state_hash": f"{test.world.state_hash():016x}",
        "eps1": np.asarray(shear["eps1"]),
        "q_Pa": np.asarray(shear["q_Pa"]),
        "eps_v": np.asarray(shear["eps_v"]),
    }


def run_ensemble(
    specs: Iterable[Mapping[str, Any]],
    address: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Runs every spec as a Dask task and gathers one table.

    - specs: dicts of BiaxialConfig field values (e.g. ``{"strain_per_step": 5e-5}``), optional
      "random" (RandomSpecimenSpec fields, e.g. ``{"count": 60, "seed": 3}``), "target_porosity",
      "protocol" (a list of ("load", strain) / ("unload", q in Pa)) and "label".
    - address: a dask.distributed scheduler address; None starts a LocalCluster.
    - n_workers: worker processes of the LocalCluster (default: the machine's cores).

    Returns a dict: "table" (column name -> numpy array, one row per spec, in spec order) and
    "curves" (per spec: eps1, q_Pa, eps_v arrays of the shear part, the history names).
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
    scalar = [k for k in results[0] if k not in ("eps1", "q_Pa", "eps_v", "summary_json")]
    table = {k: np.array([r[k] for r in results]) for k in scalar}
    curves = [{"eps1": r["eps1"], "q_Pa": r["q_Pa"], "eps_v": r["eps_v"]} for r in results]
    import json

    names = [r["label"] if r["label"] is not None else f"spec {k}" for k, r in enumerate(results)]
    ensemble = json.loads(dda.ensemble_json(names, [r["summary_json"] for r in results]))
    return {"table": table, "curves": curves, "ensemble": ensemble, "summaries": [r["summary_json"] for r in results]}


def perturbed_specs(count: int, size: float, first_seed: int = 1, diameter: float = 0.02,
                    **fields: Any) -> list[dict[str, Any]]:
    """The specs of an ensemble of one scene: `count` members, member k with the perturbation of
    `biaxial_sand --perturbation SIZE --perturbation-seed first_seed + k` (every grain moved by up
    to size m in x and y, turned by up to size / (diameter / 2) rad; diameter: the grains', m). fields: BiaxialConfig fields
    (and the other spec keys of run_ensemble) shared by every member."""
    if count < 1 or not size > 0:
        raise ValueError(f"perturbed_specs: need count >= 1 and size > 0 (m), got {count}, {size}")
    return [dict(fields, perturbation={"position": size, "rotation_rad": size / (diameter / 2), "seed": first_seed + k},
                 label=f"member_{k:03d}") for k in range(count)]


def write_ensemble_folder(result: Mapping[str, Any], folder: str) -> None:
    """Writes run_ensemble's result as biaxial_sand --ensemble does: FOLDER/ensemble.json,
    FOLDER/members.csv and FOLDER/members/NAME/summary.json (no histories or frames)."""
    from pathlib import Path

    out = Path(folder)
    names = list(result["ensemble"]["members"])
    for name, text in zip(names, result["summaries"]):
        (out / "members" / name).mkdir(parents=True, exist_ok=True)
        dda.write_file_atomic(str(out / "members" / name / "summary.json"), text)
    dda.write_file_atomic(str(out / "ensemble.json"), dda.ensemble_json(names, list(result["summaries"])))
    dda.write_file_atomic(str(out / "members.csv"), dda.ensemble_members_csv(names, list(result["summaries"])))


def _segment_mean(members: Sequence[Mapping[str, np.ndarray]], segment: int, points: int = 100):
    """The members' mean path through one protocol segment: eps1, q and eps_v of each member
    resampled at `points` equal fractions of the segment's steps, then averaged."""
    paths = []
    for h in members:
        sel = h["segment"] == segment
        if np.count_nonzero(sel) < 2:
            continue
        t = np.linspace(0.0, 1.0, np.count_nonzero(sel))
        u = np.linspace(0.0, 1.0, points)
        paths.append([np.interp(u, t, h[k][sel]) for k in ("eps1", "q_Pa", "eps_v")])
    if not paths:
        return None
    return np.mean(np.array(paths), axis=0)


def plot_ensemble_folder(folder: str, out: str | None = None, title: str | None = None):
    """Every member's q and eps_v against eps1 in grey, the ensemble's mean path on top (segment
    by segment, so the loops are kept) with the loops' unloading marked, and the members' first
    peaks as dots; from an ensemble folder of biaxial_sand --ensemble (``members/*/history.csv``)."""
    import matplotlib
    from pathlib import Path

    if out is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    members, firsts = [], []
    for run_dir in sorted((Path(folder) / "members").glob("member_*/")):
        if not (run_dir / "history.csv").exists():
            continue
        run = dda.load_run(run_dir)
        cols = run.history
        sel = cols["segment"] >= 0
        members.append({c: np.asarray(cols[c])[sel] for c in ("segment", "eps1", "q_Pa", "eps_v")})
        fp = (run.summary or {}).get("first_peak", {})
        if fp.get("eps1") is not None:
            firsts.append((fp["eps1"], fp["q_Pa"], fp["eps_v"]))
    if not members:
        raise ValueError(f"plot_ensemble_folder: no member histories under {folder}/members")
    fig, (aq, av) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 7.5))
    for h in members:
        aq.plot(100 * h["eps1"], h["q_Pa"] / 1e3, color="0.7", lw=0.6)
        av.plot(100 * h["eps1"], 100 * h["eps_v"], color="0.7", lw=0.6)
    segments = sorted({int(s) for h in members for s in np.unique(h["segment"])})
    for seg in segments:
        mean = _segment_mean(members, seg)
        if mean is None:
            continue
        unloading = mean[0][-1] < mean[0][0]
        style = dict(color="C3", lw=2.0, ls="--") if unloading else dict(color="C0", lw=2.0)
        label = None
        if seg == segments[0]:
            label = f"mean of {len(members)} members"
        elif unloading and not any(l.get_label() == "unloading (mean)" for l in aq.lines):
            label = "unloading (mean)"
        aq.plot(100 * mean[0], mean[1] / 1e3, label=label, **style)
        av.plot(100 * mean[0], 100 * mean[2], **style)
    if firsts:
        f = np.array(firsts)
        aq.plot(100 * f[:, 0], f[:, 1] / 1e3, "k.", ms=4, label="first peak of each member")
        av.plot(100 * f[:, 0], 100 * f[:, 2], "k.", ms=4)
    aq.set_ylabel("deviator q (kPa)")
    av.set_ylabel("volume strain eps_v (%), compression +")
    av.set_xlabel("axial strain eps1 (%)")
    aq.set_title(title or f"Ensemble of {len(members)} perturbed specimens")
    for ax in (aq, av):
        ax.grid(True, alpha=0.4)
    aq.legend(loc="best", fontsize=8)
    fig.tight_layout()
    if out is not None:
        fig.savefig(out, dpi=110)
    return fig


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
        qs.append(np.interp(eps, e[keep], c["q_Pa"][keep]))
        vs.append(np.interp(eps, e[keep], c["eps_v"][keep]))
        aq.plot(100 * c["eps1"], c["q_Pa"] / 1e3, color="0.75", lw=0.8)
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
