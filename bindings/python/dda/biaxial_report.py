# SPDX-License-Identifier: MIT
"""The report of a saved biaxial run, shared by ``python -m dda.biaxial`` and
``python -m dda.shear_zone``: the micro-mechanics of its three states (after consolidation, at
the peak, at residual), the peak's friction and dilatancy angles, the shear band, the figures
(each made on its own) and ``report.md``."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .runs import Run, load_run


def _deg(x: float) -> float:
    return math.degrees(x)


def micro_state(snap: Any, reference: Any) -> dict[str, float]:
    """The state report of examples/analyze_run for one snapshot."""
    from . import analysis as an

    pack = an.summarize(an.packing_angles(snap))
    fab = an.fabric_tensor(an.branch_vectors(snap))
    z = an.coordination(snap)
    vp = an.voronoi_porosity(snap)
    rs = an.rotation_statistics(an.rotation_increments_rad(reference, snap))
    return {
        "fraction_triangular": pack.fraction_triangular, "fraction_square": pack.fraction_square,
        "fraction_other": pack.fraction_other,
        "mean_gap_deg": _deg(pack.mean_median_gap_rad), "mean_axis_angle_deg": _deg(pack.mean_axis_half_angle_rad),
        "fabric_anisotropy": fab.anisotropy, "fabric_major_deg": _deg(fab.major_direction_rad),
        "coordination": z.z, "coordination_no_rattlers": z.z_no_rattlers, "rattlers": z.rattlers,
        "voronoi_porosity": vp.global_porosity, "void_ratio": vp.global_void_ratio,
        "mean_abs_rotation_deg": _deg(rs.mean_abs_rad),
        "max_abs_rotation_deg": _deg(max(abs(rs.min_rad), abs(rs.max_rad))),
    }


def peak_angles(run: Run) -> dict[str, Any]:
    """Friction angle at the peak and dilatancy angle from the eps_v-eps1 slope over the 1 % of
    axial strain after the peak (same segment; at least 3 samples, else psi = 0), as
    examples/analyze_run: {"peak_row", "phi_deg", "psi_deg", "dilatancy_slope"}."""
    from . import analysis as an

    h = run.history
    peak = run.peak_row()
    seg, e1, ev = h["segment"], h["eps1"], h["eps_v"]
    phi_rad = an.friction_angle_rad(float(h["sigma1_Pa"][peak]), float(h["sigma3_Pa"][peak]))
    sel = []  # the 1 % of axial strain after the peak, same segment
    for k in range(peak, len(e1)):
        if seg[k] != seg[peak] or e1[k] > e1[peak] + 0.01:
            break
        sel.append(k)
    dil = an.dilatancy_fit(e1[sel], ev[sel]) if len(sel) >= 3 else None
    return {"peak_row": peak, "phi_deg": _deg(phi_rad), "psi_deg": _deg(dil.angle_rad) if dil is not None else 0.0,
            "dilatancy_slope": dil.slope if dil is not None else float("nan")}


def analyse_run(run: Run) -> dict[str, Any]:
    """What examples/analyze_run computes: friction and dilatancy angles at the peak, the
    states after consolidation / at peak / at residual, the shear band over the post-peak
    window (peak frame to last frame, indicator = local deviatoric strain; the whole shear
    part when the peak is the last frame), its theories, and the paper's force balance as
    ``force_balance``: one dict per row of ``paper_force_balance_table()`` with label (str),
    alpha_deg and phi_deg (the packing and friction angles, deg), value (the critical load
    ratio, -), paper_value (the paper's number, -) and closed_form (str)."""
    from . import analysis as an

    first = run.shear_start()
    out: dict[str, Any] = {"first_shear_row": first}
    out.update(peak_angles(run))
    phi_rad, psi_rad = math.radians(out["phi_deg"]), math.radians(out["psi_deg"])
    if len(run.frames) < 2:
        raise ValueError(f"{run.path}: needs at least two frames")
    kf = run.key_frames()
    out["key_frames"] = {k: run.frames[i] for k, i in kf.items()}
    ref = run.snapshot(kf["consolidated"])
    out["states"] = {k: micro_state(run.snapshot(i), ref) for k, i in kf.items()}
    for k, i in kf.items():
        out["states"][k].update(step=run.frames[i], eps1=run.frame(i).eps1, q_Pa=run.frame(i).q)
    th = an.band_theory_angles(phi_rad, psi_rad)
    out["band_theory_deg"] = {"Mohr-Coulomb 45 + phi/2": _deg(th.mohr_coulomb_rad),
                              "Roscoe 45 + psi/2": _deg(th.roscoe_rad),
                              "Arthur 45 + (phi + psi)/4": _deg(th.arthur_rad)}
    out["band"] = None
    fp, fr = kf["peak"], kf["residual"]
    if fp == fr:  # the peak is the last frame: the window is the whole shear part
        fp = kf["consolidated"]
    out["window"] = (fp, fr)
    if fp != fr:
        before, after = run.snapshot(fp), run.snapshot(fr)
        ls = an.local_strain(before, after)
        field = an.band_indicator(ls, an.rotation_increments_rad(before, after), 0.0)
        result = an.detect_shear_bands(after.centroid, field)
        out["band_result"] = result
        if result.bands:
            b = result.bands[0]
            out["band"] = {"steps": (run.frames[fp], run.frames[fr]), "angle_deg": _deg(b.angle_rad),
                           "inclination_deg": _deg(an.inclination_to_minor_axis_rad(b.angle_rad)),
                           "std_error_deg": _deg(b.angle_std_error_rad), "thickness_m": b.thickness,
                           "elongation": b.elongation, "significant": result.significant,
                           "p_value": result.p_value, "reason": result.reason}
    out["force_balance"] = [{"label": r.label, "alpha_deg": _deg(r.alpha_rad), "phi_deg": _deg(r.phi_rad),
                             "value": r.value, "paper_value": r.paper_value, "closed_form": r.closed_form}
                            for r in an.paper_force_balance_table()]
    return out


def make_figures(run: Run, micro: dict[str, Any], folder: str | Path | None = None,
                 failures: list[tuple[str, str]] | None = None) -> list[tuple[str, str]]:
    """Writes the figures of a run into folder (default: the run folder); returns
    [(file name, caption)] in report order."""
    import matplotlib.pyplot as plt

    from . import analysis as an
    from . import plot

    folder = Path(folder) if folder is not None else run.path
    kf = run.key_frames()
    snaps = {k: run.snapshot(i) for k, i in kf.items()}
    frames = {k: run.frame(i) for k, i in kf.items()}
    band = micro.get("band_result")
    figs: list[tuple[str, str]] = []

    failed = failures if failures is not None else []

    def save(fig: Any, name: str, caption: str) -> None:
        fig.savefig(folder / name, dpi=plot.DPI)
        plt.close(fig)
        figs.append((name, caption))

    def attempt(name: str, make: Any) -> None:
        # Each figure on its own: one that cannot be made is named with its reason, the rest are made.
        try:
            make()
        except Exception as e:  # noqa: BLE001 - any failure of one figure must not lose the others
            plt.close("all")
            failed.append((name, f"{type(e).__name__}: {e}"))

    def at(k: str) -> str:
        f = frames[k]
        return f"step {f.step}, eps1 = {100 * f.eps1:.2f} %, q = {int(round(f.q / 1e3))} kPa"

    attempt("fig4_stress_strain.png", lambda: save(
        plot.stress_strain(run), "fig4_stress_strain.png",
        "Figure 4 kind: deviator q and volume strain eps_v (compression positive) against axial strain; "
        "unloading in orange, each loop's unloading start circled, the peak marked."))
    rot_lim = max(1.0, max(float(np.max(np.abs(np.degrees(an.rotation_increments_rad(snaps["consolidated"], s)))))
                           for s in snaps.values()))
    labels = {"consolidated": "after consolidation", "peak": "at the peak (nearest frame)", "residual": "at residual (last frame)"}
    for k, name, fig_kind in (("consolidated", "fig2_configuration_consolidated.png", "Figure 2"),
                              ("peak", "fig2_configuration_peak.png", "Figure 2"),
                              ("residual", "fig3_configuration_residual.png", "Figure 3")):
        attempt(name, lambda k=k, name=name, fig_kind=fig_kind: save(
            plot.configuration(snaps[k], snaps["consolidated"], band=band if k == "residual" else None,
                               rotation_limit_deg=rot_lim, title=f"{labels[k]}\n{at(k)}"),
            name, f"{fig_kind} kind: configuration {labels[k]} ({at(k)}), particles coloured by rotation since "
                  "consolidation, contact-force network (line width proportional to the normal force)"
                  + ("; the shear band detected over the window of the band analysis in red." if k == "residual"
                     else ".")))

    def porosity_maps() -> None:
        fig, axes = plt.subplots(1, 3, figsize=(13, 6.6), layout="constrained")
        vmax = max(float(np.nanmax(an.voronoi_porosity(s).porosity)) for s in snaps.values())
        for ax, k in zip(axes, ("consolidated", "peak", "residual")):
            plot.porosity_map(snaps[k], ax=ax, vmax=vmax,
                              title=f"{labels[k]}\nn = {micro['states'][k]['voronoi_porosity']:.3f}")
        save(fig, "fig_porosity_map.png", "Porosity maps: Voronoi cells of the centroids clipped to the plates, "
                                          "coloured by local porosity (one scale), after consolidation, at the peak "
                                          "and at residual.")
    attempt("fig_porosity_map.png", porosity_maps)
    attempt("fig6_packing.png", lambda: save(
        plot.packing_histograms({labels[k]: snaps[k] for k in ("consolidated", "peak", "residual")}),
        "fig6_packing.png", "Figure 6 kind: centre-line orientations of the touching pairs (rose diagrams, one "
                            "radial scale) and the gaps between adjacent centre lines (60 deg triangular, 90 deg "
                            "square)."))
    i, j = micro.get("window", (kf["peak"], kf["residual"]))
    if i != j:
        kind = "post-peak window" if i == kf["peak"] else "shear part (the peak is the last frame)"
        window = f"steps {run.frames[i]}-{run.frames[j]}"
        before, after = run.snapshot(i), run.snapshot(j)
        attempt("fig_rotation_field.png", lambda: save(
            plot.rotation_field(before, after, band=band, title=f"rotation over {window}"),
            "fig_rotation_field.png", f"Particle rotation over the {kind} ({window}), with the shear band."))

        def local_strain() -> None:
            fig, axes = plt.subplots(1, 2, figsize=(9.5, 7.2), layout="constrained")
            plot.local_strain_field(before, after, "deviatoric", band=band, ax=axes[0],
                                    title=f"deviatoric strain, {window}")
            plot.local_strain_field(before, after, "volumetric", band=band, ax=axes[1],
                                    title=f"volumetric strain, {window}")
            save(fig, "fig_local_strain.png", f"Local strain over the {kind} ({window}): deviatoric (white ticks "
                                              "along the most extensional direction) and volumetric (compression "
                                              "positive), with the shear band.")
        attempt("fig_local_strain.png", local_strain)
    else:
        failed.append(("fig_rotation_field.png, fig_local_strain.png",
                       "the run has no strain window after its peak (its peak frame is its last)"))
    return figs


def _fmt(x: Any, digits: int = 4) -> str:
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}g}"


def write_report(run: Run, micro: dict[str, Any], figures: Sequence[tuple[str, str]],
                 path: str | Path | None = None, failures: Sequence[tuple[str, str]] = ()) -> Path:
    """report.md: run facts, the table against the paper, the loops, the micro-mechanics of
    the three states, the shear band and its theories, the force balance and the figures."""
    path = Path(path) if path is not None else run.path / "report.md"
    s = run.summary or {}
    L = [f"# Biaxial test: {run.path.name}", ""]
    if s:
        L += [f"{s.get('particles', '?')} particles; {s.get('steps', len(run))} steps "
              f"({s.get('consolidation_steps', '?')} of consolidation, {s.get('steps_with_cuts', '?')} with step cuts, "
              f"{s.get('unconverged_steps', '?')} unconverged) in {s.get('wall_seconds', float('nan')):.1f} s; "
              f"{len(run.frames)} frames.", ""]
        pk, rs = s.get("peak", {}), s.get("residual", {})
        L += [f"Peak q {pk.get('q_Pa', float('nan')) / 1e3:.1f} kPa at eps1 = {100 * pk.get('eps1', float('nan')):.3f} %; "
              f"residual q {rs.get('q_Pa', float('nan')) / 1e3:.1f} kPa.", ""]
        L += ["## Against the paper", "", "| quantity | paper | this model |", "|---|---|---|"]
        L += [f"| {r['quantity']} | {_fmt(r['paper'])} | {_fmt(r['model'])} |" for r in s.get("vs_paper", [])]
        L.append("")
        if s.get("loops"):
            L += ["## Unloading-reloading loops", "", "| loop | unload from eps1 (%) | to eps1 (%) | recovered (%) | area (Pa) |",
                  "|---|---|---|---|---|"]
            L += [f"| {k} | {100 * l['unload_start_eps1']:.3f} | {100 * l['unload_end_eps1']:.3f} | "
                  f"{100 * l['recovered_strain']:.4f} | {l['area_Pa']:.1f} |" for k, l in enumerate(s["loops"], 1)]
            L.append("")
        if s.get("warnings"):
            L += ["Warnings:", ""] + [f"- {w}" for w in s["warnings"]] + [""]
    L += ["## Micro-mechanics (as examples/analyze_run)", "",
          f"Friction angle at the peak {micro['phi_deg']:.2f} deg; dilatancy angle over the 1 % after the peak "
          f"{micro['psi_deg']:.2f} deg (slope d eps_v / d eps1 = {_fmt(micro['dilatancy_slope'])}).", "",
          "| state | step | eps1 (%) | q (kPa) | triangular | square | other | mean gap (deg) | angle to axis (deg) "
          "| fabric a | z | Voronoi n | e | mean abs rotation (deg) |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for k, st in micro["states"].items():
        L.append(f"| {k} | {st['step']} | {100 * st['eps1']:.2f} | {int(round(st['q_Pa'] / 1e3))} | "
                 f"{100 * st['fraction_triangular']:.0f} % | {100 * st['fraction_square']:.0f} % | "
                 f"{100 * st['fraction_other']:.0f} % | {_fmt(st['mean_gap_deg'], 3)} | {_fmt(st['mean_axis_angle_deg'], 3)} | "
                 f"{st['fabric_anisotropy']:.3f} | {st['coordination']:.2f} | {st['voronoi_porosity']:.4f} | "
                 f"{st['void_ratio']:.4f} | {st['mean_abs_rotation_deg']:.2f} |")
    L.append("")
    b = micro.get("band")
    if b:
        L += [f"Shear band over steps {b['steps'][0]}-{b['steps'][1]}: {b['angle_deg']:.1f} deg from +x, inclination to "
              f"the horizontal {b['inclination_deg']:.1f} deg (standard error {_fmt(b['std_error_deg'], 2)} deg), "
              f"thickness {1e3 * b['thickness_m']:.1f} mm, elongation {b['elongation']:.2f}. Paper: one band at about 52 deg."]
    else:
        L.append("Shear band: none detected over the post-peak window.")
    L += ["", "Band theories: " + ", ".join(f"{k} = {v:.1f} deg" for k, v in micro["band_theory_deg"].items()) + ".", "",
          "The paper's single-particle force balance:", "",
          "| case | alpha (deg) | phi (deg) | value | paper | closed form |", "|---|---|---|---|---|---|"]
    L += [f"| {r['label']} | {r['alpha_deg']:.1f} | {r['phi_deg']:.1f} | {r['value']:.3f} | {r['paper_value']:.3f} | "
          f"{r['closed_form']} |" for r in micro["force_balance"]]
    L += ["", "## Figures", ""]
    for name, caption in figures:
        L += [f"![{name}]({name})", "", caption, ""]
    if failures:
        L += ["Figures not made:", ""] + [f"- {name}: {why}" for name, why in failures] + [""]
    path.write_text("\n".join(L))
    return path


def report_run(run: Run | str | Path, vtk: bool = False, folder: str | Path | None = None,
               failures: list[tuple[str, str]] | None = None) -> tuple[Path, list[tuple[str, str]]]:
    """Figures and report.md of a saved run (optionally the VTK export) into `folder` (default: the
    run folder; created); returns the report path and the figures. A figure that cannot be made
    is left out, named with its reason in `failures` and in report.md; the others are made."""
    if not isinstance(run, Run):
        run = load_run(run)
    out = Path(folder) if folder is not None else run.path
    out.mkdir(parents=True, exist_ok=True)
    failed = failures if failures is not None else []
    micro = analyse_run(run)
    figures = make_figures(run, micro, out, failed)
    if vtk:
        from . import vtk as vtk_export

        vtk_export.export_run(run, out / "vtk")
    return write_report(run, micro, figures, out / "report.md", failed), figures
