# SPDX-License-Identifier: MIT
"""The d = 2 mm reading of scripts/results.py: the ensemble of 5,495-grain specimens
(`scripts/results.sh --only d2mm`, or a full run with D2MM=1), its members one by one with their
wall times, and the shear band each shows between its largest peak and its last frame against the paper's 52 deg.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Callable

NAME = "ensemble_d2mm"
PAPER_BAND_DEG = 52.0  # the paper's shear zone at residual, to the horizontal (its Fig. 3 (c))
BOTTOM_WINDOW = 50  # steps of the running mean of the bottom plate's q (docs/d2mm.md)


def bottom_plate_peak(history: dict, window: int = BOTTOM_WINDOW) -> dict[str, Any]:
    """The largest `window`-step mean of q measured at the bottom plate (sigma1_bottom - sigma3)
    over the shear steps, its eps1 and phi = asin(q / (q + 2 sigma3)). In dynamic loading the
    top plate's q has one-step spikes that the bottom plate does not see; this is the specimen's
    strength without them."""
    import numpy as np

    shear = np.asarray(history["segment"]) >= 0
    q = np.asarray(history["sigma1_bottom_Pa"])[shear] - np.asarray(history["sigma3_Pa"])[shear]
    s3 = np.asarray(history["sigma3_Pa"])[shear]
    e1 = np.asarray(history["eps1"])[shear]
    if len(q) < window or not np.all(np.isfinite(q)):
        return {"bottom_peak_q_Pa": None, "bottom_peak_eps1": None, "bottom_peak_phi_deg": None}
    kernel = np.ones(window) / window
    qm, sm = np.convolve(q, kernel, "valid"), np.convolve(s3, kernel, "valid")
    k = int(np.argmax(qm))
    return {"bottom_peak_q_Pa": float(qm[k]), "bottom_peak_eps1": float(e1[k + window // 2]),
            "bottom_peak_phi_deg": math.degrees(math.asin(qm[k] / (qm[k] + 2 * sm[k])))}


def bands_of(folder: Path) -> list[dict[str, Any]]:
    """Per member of the ensemble folder: its summary figures, and the two strongest bands of the
    local strain from the frame at its largest peak to its last frame (dda.shear_zone's test:
    significant, p, R^2; inclination to the horizontal, thickness)."""
    import dda
    from dda import analysis as an
    from dda.shear_zone import band_over_windows

    out = []
    for member in sorted((folder / "members").glob("member_*/")):
        if not (member / "summary.json").exists():
            continue
        run = dda.load_run(member)
        s = run.summary
        row: dict[str, Any] = {
            "member": member.name, "wall_seconds": s["wall_seconds"], "steps": s["steps"],
            "first_peak_phi_deg": s["first_peak"]["phi_deg"], "largest_peak_phi_deg": s["peak"]["phi_deg"],
            "residual_over_peak": s["residual"]["over_peak"], "residual_porosity": s["residual"]["porosity"],
            "largest_dilation": s["largest_dilation"], "sigma3_largest_deviation": s["sigma3_servo"]["largest_deviation"],
            "warnings": len(s["warnings"]), "bands": []}
        row.update(bottom_plate_peak(run.history))
        peak = run.nearest_frame(s["peak"]["step"])
        windows = [w for w in band_over_windows(run, window=1, bands=2) if w["before"] == peak]
        if windows:
            w = windows[-1]
            res = w["result"]
            row.update(window_steps=[w["step_before"], w["step_after"]], significant=w["significant"],
                       p_value=w["p_value"], statistic=w["statistic"], reason=w["reason"])
            for b in (res.bands if res is not None else []):
                row["bands"].append({"inclination_deg": math.degrees(an.inclination_to_minor_axis_rad(b.angle_rad)),
                                     "std_error_deg": math.degrees(b.angle_std_error_rad), "thickness_m": b.thickness,
                                     "explained_variance": b.explained_variance})
        out.append(row)
    return out


def _cell(x: Any, digits: int = 3) -> str:
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{digits}g}"


def page_lines(ens: dict | None, members: list[dict[str, Any]] | None,
               paper_rows: Callable[[dict], list[str]]) -> list[str]:
    """The page's body: the ensemble against the paper, then each member with its band."""
    if ens is None:
        return [f"No data (`docs/results/data/{NAME}.json` is missing: `bash scripts/results.sh --only d2mm` runs it).", ""]
    n, failed = len(ens["members"]), len(ens["failed"])
    lines = [f"{n} members" + (f", {failed} failed" if failed else "") + ".", ""] + paper_rows(ens) + [""]
    if not members:
        return lines
    lines += ["Each member (wall time on the machine in the header, the members run two at a time) and the",
              "strongest two bands of its local strain from the frame at its largest peak to its last frame",
              f"(`dda.shear_zone`'s test, `docs/shear_band.md`), against the paper's band at {PAPER_BAND_DEG:g} deg to the",
              "horizontal that divides its specimen into two wedges:", "",
              "| member | wall time | steps | first / largest peak phi (deg), top plate | bottom plate's peak, "
              f"{BOTTOM_WINDOW}-step mean: q, eps1, phi | warnings | residual / peak | porosity at residual "
              "| largest dilation | sigma3 largest deviation | band? (p) | band 1: inclination, thickness | "
              "band 2: inclination, thickness |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in members:
        bands = m["bands"] + [None, None]
        cells = []
        for b in bands[:2]:
            cells.append("n/a" if b is None else
                         f"{b['inclination_deg']:.1f} +- {b['std_error_deg']:.1f} deg, {1e3 * b['thickness_m']:.0f} mm")
        verdict = "n/a" if "significant" not in m else f"{'yes' if m['significant'] else 'no'} ({_cell(m['p_value'], 2)})"
        bottom = ("n/a" if m.get("bottom_peak_q_Pa") is None else
                  f"{m['bottom_peak_q_Pa'] / 1e3:.0f} kPa, {100 * m['bottom_peak_eps1']:.2f} %, {m['bottom_peak_phi_deg']:.1f} deg")
        lines.append(f"| {m['member']} | {m['wall_seconds'] / 60:.0f} min | {m['steps']} | "
                     f"{_cell(m['first_peak_phi_deg'])} / {_cell(m['largest_peak_phi_deg'])} | {bottom} | {m.get('warnings', 0)} | "
                     f"{_cell(m['residual_over_peak'])} | {_cell(m['residual_porosity'])} | {_cell(m['largest_dilation'])} | "
                     f"{_cell(100 * m['sigma3_largest_deviation'], 2)} % | {verdict} | {cells[0]} | {cells[1]} |")
    phis = [m["bottom_peak_phi_deg"] for m in members if m.get("bottom_peak_phi_deg") is not None]
    if phis:
        mean = sum(phis) / len(phis)
        sd = (sum((x - mean) ** 2 for x in phis) / max(len(phis) - 1, 1)) ** 0.5
        lines += ["", f"The bottom plate's peak phi over the {len(phis)} members: {mean:.1f} +- {sd:.1f} deg (the top plate's "
                      "summary peak can be a one-step spike of the dynamic loading, which the summary's warning flags)."]
    incl = [b["inclination_deg"] for m in members if m.get("significant") for b in m["bands"][:1]]
    if incl:
        mean = sum(incl) / len(incl)
        lines += ["", f"The first band's inclination over the {len(incl)} members with a significant band: "
                      f"{mean:.1f} deg (range {min(incl):.1f}-{max(incl):.1f}); the paper's {PAPER_BAND_DEG:g} deg."]
    return lines + [""]


def take(runs: Path, data: Path) -> bool:
    """Copies RUNS/ensemble_d2mm's table and its members' bands into docs/results/data/ (False
    when that folder has no ensemble: the data already there is kept)."""
    folder = runs / NAME
    if not (folder / "ensemble.json").exists():
        return False
    (data / f"{NAME}.json").write_text((folder / "ensemble.json").read_text())
    (data / f"{NAME}_members.json").write_text(json.dumps(bands_of(folder), indent=1) + "\n")
    return True
