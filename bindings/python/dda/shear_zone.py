# SPDX-License-Identifier: MIT
"""``python -m dda.shear_zone RUN``: the shear band of a saved biaxial run over strain windows.

    python -m dda.shear_zone RUN [--window K] [--bands 1|2] [--rotation-weight W]
                                 [--threshold otsu|fraction|quantile] [--threshold-parameter P]
                                 [--permutations N] [--alpha A] [--max-thickness-fraction F]
                                 [--out DIR]

Each window is a pair of frames of the shear part, K frames apart (consecutive windows do not
overlap). Over a window the local strain of every particle (best-fit displacement gradient
over its Delaunay neighbours) and its rotation give the indicator f = eps_d + W |d theta -
median| (W per rad, d theta in rad); the band is detected as examples/analyze_run does (Otsu
threshold, Hough strip, slice line fit) on the window's final positions. For each window: the
band's inclination to the horizontal, its thickness, the angle's standard error, elongation
and contrast, and whether it is a band at all (docs/shear_band.md): the share R^2 of the
field's variance it explains against the same field shuffled among the particles N times
(permutation p-value, null quantiles), significant at p <= A and a thickness at most F of the
specimen's smaller side; otherwise the reason. Only the significant windows enter the
inclination statistics and the "clearest band" figures.

Writes into DIR (default RUN/shear_zone): ``bands.csv``, ``shear_band_evolution.png`` (angle
and thickness against axial strain, with 45 + phi/2, 45 + psi/2, Arthur's and the paper's
52 deg), ``window_strongest.png`` and ``window_strongest_strain.png`` (the window with the
clearest band: configuration and local strain with the band), and ``report.md``.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .runs import Run, load_run

RULES = {"otsu": "otsu", "fraction": "fraction_of_max", "quantile": "quantile"}


def windows(run: Run, window: int = 1) -> list[tuple[int, int]]:
    """Frame index pairs (before, after), `window` frames apart, over the shear part: from the
    frame nearest the end of consolidation to the last frame."""
    if window < 1:
        raise ValueError(f"window must be at least 1 frame, got {window}")
    start = run.key_frames()["consolidated"]
    idx = list(range(start, len(run.frames)))
    pairs = [(idx[k], idx[k + window]) for k in range(0, len(idx) - window, window)]
    if not pairs:
        raise ValueError(f"{run.path}: fewer than {window + 1} frames in the shear part: no strain window")
    return pairs


def band_over_windows(run: Run, window: int = 1, bands: int = 1, rotation_weight_per_rad: float = 0.0,
                      threshold: str = "otsu", threshold_parameter: float = 0.5, permutations: int = 199,
                      alpha: float = 0.01, max_thickness_fraction: float = 0.5) -> list[dict[str, Any]]:
    """One row per window: steps, eps1 at both ends and in the middle, q at the end, loading or
    unloading, the strongest candidate band (NaN when none is found) and its test: significant
    (bool), p_value, statistic (R^2), null_median / null_q95 / null_q99, reason ('' when
    significant). `permutations` shuffles per window (seeded, so the rows are reproducible),
    `alpha` the significance level, `max_thickness_fraction` of the specimen's smaller side. The
    indicator is eps_d + rotation_weight_per_rad |d theta - median(d theta)| (d theta in rad)."""
    from . import analysis as an

    if threshold not in RULES:
        raise ValueError(f"threshold must be one of {', '.join(RULES)}, got {threshold!r}")
    opts = an.ShearBandOptions(bands=bands, threshold_rule=getattr(an.ThresholdRule, RULES[threshold]),
                               threshold_parameter=threshold_parameter, permutations=permutations,
                               significance_level=alpha, max_thickness_fraction=max_thickness_fraction)
    rows = []
    for i, j in windows(run, window):
        fb, fa = run.frame(i), run.frame(j)
        before, after = fb.snapshot(), fa.snapshot()
        ls = an.local_strain(before, after)
        field = an.band_indicator(ls, an.rotation_increments_rad(before, after), rotation_weight_per_rad)
        row: dict[str, Any] = {"before": i, "after": j, "step_before": fb.step, "step_after": fa.step,
                               "eps1_before": fb.eps1, "eps1_after": fa.eps1, "eps1_mid": 0.5 * (fb.eps1 + fa.eps1),
                               "q_after_Pa": fa.q, "direction": "loading" if fa.eps1 >= fb.eps1 else "unloading",
                               "mean_deviatoric": float(np.nanmean(ls.deviatoric)) if np.isfinite(ls.deviatoric).any()
                               else float("nan")}
        res = an.detect_shear_bands(after.centroid, field, opts) if np.isfinite(field).any() else None
        row.update(significant=bool(res is not None and res.significant),
                   p_value=res.p_value if res is not None else float("nan"),
                   statistic=res.statistic if res is not None else float("nan"),
                   null_median=res.null_median if res is not None else float("nan"),
                   null_q95=res.null_q95 if res is not None else float("nan"),
                   null_q99=res.null_q99 if res is not None else float("nan"),
                   reason=res.reason if res is not None else "no localisation: no valid local strain")
        if res is not None and res.bands:
            b = res.bands[0]
            row.update(angle_deg=math.degrees(b.angle_rad),
                       inclination_deg=math.degrees(an.inclination_to_minor_axis_rad(b.angle_rad)),
                       std_error_deg=math.degrees(b.angle_std_error_rad), thickness_m=b.thickness,
                       elongation=b.elongation, contrast=b.contrast, members=len(b.members), bands_found=len(res.bands),
                       result=res)
        else:
            row.update(angle_deg=float("nan"), inclination_deg=float("nan"), std_error_deg=float("nan"),
                       thickness_m=float("nan"), elongation=float("nan"), contrast=float("nan"), members=0,
                       bands_found=0, result=res)
        rows.append(row)
    return rows


CSV_COLUMNS = ["step_before", "step_after", "eps1_before", "eps1_after", "eps1_mid", "q_after_Pa", "direction",
               "mean_deviatoric", "bands_found", "angle_deg", "inclination_deg", "std_error_deg", "thickness_m",
               "elongation", "contrast", "members", "significant", "p_value", "statistic", "null_median", "null_q95",
               "null_q99", "reason"]


def _cell(x: Any) -> str:
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, str):  # quoted when it holds a comma or a quote (RFC 4180)
        return '"' + x.replace('"', '""') + '"' if ("," in x or '"' in x) else x
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{x:.9g}"


def write_csv(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """bands.csv: one line per window, CSV_COLUMNS; significant as 1 / 0, reason quoted."""
    path = Path(path)
    lines = [",".join(CSV_COLUMNS)]
    for r in rows:
        lines.append(",".join(_cell(r[c]) for c in CSV_COLUMNS))
    path.write_text("\n".join(lines) + "\n")
    return path


def strongest(rows: Sequence[dict[str, Any]]) -> dict[str, Any] | None:
    """The loading window whose significant band is the clearest (largest contrast x
    elongation), else any window's; None when no window has a significant band."""
    sig = [r for r in rows if r["significant"] and math.isfinite(r["contrast"])]
    cand = [r for r in sig if r["direction"] == "loading"] or sig
    return max(cand, key=lambda r: r["contrast"] * r["elongation"]) if cand else None


def analyse(run: Run | str | Path, out: str | Path | None = None, window: int = 1, bands: int = 1,
            rotation_weight_per_rad: float = 0.0, threshold: str = "otsu", threshold_parameter: float = 0.5,
            permutations: int = 199, alpha: float = 0.01, max_thickness_fraction: float = 0.5) -> dict[str, Any]:
    """Runs the window analysis (arguments as band_over_windows) and writes bands.csv, the
    figures and report.md; returns {"rows", "report", "figures", "theory_deg", "phi_deg",
    "psi_deg"}."""
    import matplotlib.pyplot as plt

    from . import analysis as an
    from . import plot
    from .biaxial_report import peak_angles

    if not isinstance(run, Run):
        run = load_run(run)
    out = Path(out) if out is not None else run.path / "shear_zone"
    out.mkdir(parents=True, exist_ok=True)
    rows = band_over_windows(run, window, bands, rotation_weight_per_rad, threshold, threshold_parameter, permutations,
                             alpha, max_thickness_fraction)
    angles = peak_angles(run)
    th = an.band_theory_angles(math.radians(angles["phi_deg"]), math.radians(angles["psi_deg"]))
    theory = {"45 + phi/2": math.degrees(th.mohr_coulomb_rad), "45 + psi/2": math.degrees(th.roscoe_rad),
              "Arthur": math.degrees(th.arthur_rad)}
    write_csv(rows, out / "bands.csv")
    figures = []
    fig = plot.shear_band_evolution([r["eps1_mid"] for r in rows], [r["inclination_deg"] for r in rows],
                                    [r["thickness_m"] for r in rows], std_error_deg=[r["std_error_deg"] for r in rows],
                                    theory_deg=theory, significant=[r["significant"] for r in rows], title=f"Shear band over windows of {window} frame(s): {run.path.name}")
    fig.savefig(out / "shear_band_evolution.png", dpi=plot.DPI)
    plt.close(fig)
    figures.append(("shear_band_evolution.png", "Band inclination to the horizontal (error bars: standard error of "
                    "the fit) and thickness against the axial strain at the middle of each window; hollow grey: "
                    "windows without a significant band (the fitted candidate)."))
    best = strongest(rows)
    if best is not None:
        before, after = run.snapshot(best["before"]), run.snapshot(best["after"])
        w = f"steps {best['step_before']}-{best['step_after']}"
        fig = plot.configuration(after, before, band=best["result"], title=f"clearest band: window {w}")
        fig.savefig(out / "window_strongest.png", dpi=plot.DPI)
        plt.close(fig)
        fig = plot.local_strain_field(before, after, "deviatoric", band=best["result"], title=f"deviatoric strain, {w}")
        fig.savefig(out / "window_strongest_strain.png", dpi=plot.DPI)
        plt.close(fig)
        figures += [("window_strongest.png", f"The window with the clearest band ({w}): rotation over the window, "
                     "contact forces and the band."),
                    ("window_strongest_strain.png", f"Local deviatoric strain over {w}, with the band.")]
    L = [f"# Shear zone of {run.path.name}", "",
         f"{len(rows)} windows of {window} frame(s); indicator eps_d + {rotation_weight_per_rad:g} |d theta|, threshold "
         f"{threshold}; peak friction angle {angles['phi_deg']:.2f} deg, dilatancy angle after the peak "
         f"{angles['psi_deg']:.2f} deg.", "",
         f"Significance (docs/shear_band.md): R^2 of the band against {permutations} shuffles of the field among the "
         f"particles; a band at p <= {alpha:g} and a thickness at most {max_thickness_fraction:g} of the specimen's "
         "smaller side.", "",
         "Theories: " + ", ".join(f"{k} = {v:.1f} deg" for k, v in theory.items()) + "; paper: one band at about 52 deg.", ""]
    found = [r for r in rows if r["significant"]]
    candidates = sum(1 for r in rows if r["bands_found"])
    L += [f"A significant band in {len(found)} of {len(rows)} windows (a candidate strip was fitted in {candidates})."]
    if found:
        loading = [r["inclination_deg"] for r in found if r["direction"] == "loading"]
        inc = np.array(loading or [r["inclination_deg"] for r in found])
        L += [f"Inclination over the significant {'loading ' if loading else ''}windows: mean {inc.mean():.1f} deg, "
              f"median {np.median(inc):.1f} deg, range {inc.min():.1f}-{inc.max():.1f} deg."]
    L += ["", "| steps | eps1 (%) | q (kPa) | direction | inclination (deg) | std error (deg) | thickness (mm) | "
          "elongation | contrast | R^2 | null q99 | p | band |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        def f(x: float, fmt: str) -> str:
            return "-" if not math.isfinite(x) else format(x, fmt)
        L.append(f"| {r['step_before']}-{r['step_after']} | {100 * r['eps1_before']:.2f}-{100 * r['eps1_after']:.2f} | "
                 f"{r['q_after_Pa'] / 1e3:.0f} | {r['direction']} | {f(r['inclination_deg'], '.1f')} | "
                 f"{f(r['std_error_deg'], '.1f')} | {f(1e3 * r['thickness_m'], '.1f')} | {f(r['elongation'], '.2f')} | "
                 f"{f(r['contrast'], '.2f')} | {f(r['statistic'], '.3f')} | {f(r['null_q99'], '.3f')} | "
                 f"{f(r['p_value'], '.3f')} | {'yes' if r['significant'] else r['reason'] or 'no'} |")
    L += ["", "## Figures", ""]
    for name, caption in figures:
        L += [f"![{name}]({name})", "", caption, ""]
    report = out / "report.md"
    report.write_text("\n".join(L))
    return {"rows": rows, "report": report, "figures": figures, "theory_deg": theory, **angles}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m dda.shear_zone",
                                description="Shear band of a saved biaxial run over strain windows (pairs of frames).")
    p.add_argument("run", help="run folder (history.csv, frames/) written by biaxial_sand or python -m dda.biaxial")
    p.add_argument("--window", type=int, default=1, help="frames per window (default 1: consecutive frames)")
    p.add_argument("--bands", type=int, default=1, choices=(1, 2), help="1 band, or 2 for a conjugate pair")
    p.add_argument("--rotation-weight", type=float, default=0.0,
                   help="weight (per rad) of |rotation increment| (rad) in the indicator (default 0: strain only)")
    p.add_argument("--threshold", default="otsu", choices=sorted(RULES), help="threshold rule")
    p.add_argument("--threshold-parameter", type=float, default=0.5, help="for fraction / quantile")
    p.add_argument("--permutations", type=int, default=199,
                   help="shuffles of the field per window in the significance test (default 199; 0 skips it)")
    p.add_argument("--alpha", type=float, default=0.01, help="significance level (default 0.01)")
    p.add_argument("--max-thickness-fraction", type=float, default=0.5,
                   help="thickest band, as a fraction of the specimen's smaller side (default 0.5)")
    p.add_argument("--out", help="output folder (default RUN/shear_zone)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        res = analyse(args.run, args.out, args.window, args.bands, args.rotation_weight, args.threshold,
                      args.threshold_parameter, args.permutations, args.alpha, args.max_thickness_fraction)
    except (ValueError, OSError, IndexError) as e:
        sys.stderr.write(f"dda.shear_zone: {e}\n")
        return 1
    rows = res["rows"]
    for r in rows:
        verdict = (f"band, inclination {r['inclination_deg']:.1f} +- {r['std_error_deg']:.1f} deg, thickness "
                   f"{1e3 * r['thickness_m']:.1f} mm" if r["significant"] else r["reason"])
        print(f"steps {r['step_before']}-{r['step_after']} ({r['direction']}): R2 {r['statistic']:.3f} "
              f"(null q99 {r['null_q99']:.3f}), p {r['p_value']:.3f}: {verdict}")
    found = sum(1 for r in rows if r["significant"])
    candidates = sum(1 for r in rows if r["bands_found"])
    print(f"{len(rows)} windows, a significant band in {found} (a candidate in {candidates}); written {res['report']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
