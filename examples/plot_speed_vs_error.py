#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots the output of examples/speed_vs_error: error against wall time (log-log) per scene,
one panel per error measure, runs coloured by knob family, the Pareto front (the runs that no
other run beats in both wall time and error) drawn as a step line and ringed, and prints the
front's settings as a table.

    python3 examples/plot_speed_vs_error.py [runs/speed_vs_error] [--show]

Writes <dir>/<scene>.png for every <scene>.csv found and <dir>/speed_vs_error.png (the first
error measure of every scene, one panel each). For the biaxial scenes a dashed line marks 10 x
the difference of the reference's two finest levels: errors below it are not resolved.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCENES = ["incline", "rocking", "biaxial", "biaxial_order"]
TITLES = {
    "incline": "incline (dynamic, t = 1 s)",
    "rocking": "Housner rocking block (to first impact)",
    "biaxial": "biaxial test, load to eps1 = 0.5 %",
    "biaxial_order": "biaxial: polygon order vs round-grain limit",
}
ERROR_LABELS = {
    "err_displacement": "|d - d_exact| / d_exact",
    "err_angle": "RMS(theta - theta_ref) / theta0",
    "err_impact_time": "|t_impact - t_ref| / t_ref",
    "err_q_l2": "L2(q - q_ref) / max|q_ref|",
    "err_ev_l2": "L2(eps_v - eps_v_ref) / max|eps_v_ref|",
    "err_phi_peak_deg": "|phi_peak - phi_ref| (deg)",
}
FLOOR = 1e-16  # errors of exactly zero are drawn here


def read_scene(path):
    notes, rows = [], []
    with open(path) as f:
        lines = []
        for line in f:
            if line.startswith("#"):
                notes.append(line[1:].strip())
            else:
                lines.append(line)
    for r in csv.DictReader(lines):
        rows.append(r)
    errors = [c for c in (rows[0].keys() if rows else []) if c.startswith("err_")]
    return notes, rows, errors


def fnum(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def settings(scene, r):
    """The knobs of a run, short."""
    parts = []
    if scene.startswith("biaxial"):
        parts.append("sps %s" % r["strain_per_step"])
        parts.append("n %s" % r["order"])
    else:
        parts.append("dt %s" % r["dt"])
    parts.append("g2 %s" % r["g2"])
    if r["adaptive_penalty"] == "1":
        parts.append("pn0 %sE adaptive g3 %s" % (r["penalty_factor"], r["penetration_target"]))
    else:
        parts.append("pn %sE fixed" % r["penalty_factor"])
    parts.append("oc %s" % r["oc_limit"])
    parts.append(r["model"])
    parts.append(r["rotation"] + " rotation")
    if r.get("solver", "auto") != "auto":  # older CSVs have no solver column
        parts.append(r["solver"])
    return ", ".join(parts)


def pareto(points):
    """Indices of the non-dominated points of [(time, error, index)], fastest first."""
    front, best = [], math.inf
    for t, e, i in sorted(points, key=lambda p: (p[0], p[1])):
        if e < best:
            front.append(i)
            best = e
    return front


def relative(err):
    return not err.endswith("_deg")


def usable(r, err):
    """A finished run with a finite error; a relative error of 100 % or more (no better than
    answering zero, e.g. a block that never moved) is drawn but not eligible for the front."""
    e = fnum(r[err])
    return (r["status"] == "ok" and math.isfinite(e) and math.isfinite(fnum(r["wall_s"]))
            and not (relative(err) and e >= 1.0))


def level_floor(notes, err):
    """10 x the difference of the reference's two finest levels, if the CSV gives it."""
    for n in notes:
        if n.startswith("level_difference"):
            for item in n.split()[1:]:
                k, v = item.split("=")
                if k == err:
                    return 10 * float(v)
    return None


def draw_panel(ax, scene, rows, err, colours, floor=None):
    pts = [(fnum(r["wall_s"]), max(fnum(r[err]), FLOOR), i) for i, r in enumerate(rows) if usable(r, err)]
    front = pareto(pts)
    fams = []
    for i, r in enumerate(rows):
        if r["family"] not in fams:
            fams.append(r["family"])
    for fam in fams:
        xs = [fnum(rows[i]["wall_s"]) for t, e, i in pts if rows[i]["family"] == fam]
        ys = [max(fnum(rows[i][err]), FLOOR) for t, e, i in pts if rows[i]["family"] == fam]
        if xs:
            ax.scatter(xs, ys, s=22, color=colours[fam], label=fam, alpha=0.85, zorder=2)
    useless = [r for r in rows if r["status"] == "ok" and relative(err) and fnum(r[err]) >= 1.0]
    if useless:
        ax.scatter([fnum(r["wall_s"]) for r in useless], [fnum(r[err]) for r in useless], marker="v", color="grey",
                   s=36, label="error >= 100 % (not on the front)", zorder=3)
    failed = [r for r in rows if r["status"] != "ok"]
    fx = [fnum(r["wall_s"]) for r in failed if math.isfinite(fnum(r[err]))]
    fy = [max(fnum(r[err]), FLOOR) for r in failed if math.isfinite(fnum(r[err]))]
    if fx:
        ax.scatter(fx, fy, marker="x", color="black", s=40, label="failed run", zorder=3)
    if front:
        fxs = [fnum(rows[i]["wall_s"]) for i in front]
        fys = [max(fnum(rows[i][err]), FLOOR) for i in front]
        ax.step(fxs, fys, where="post", color="black", lw=1.2, zorder=1, label="Pareto front")
        ax.scatter(fxs, fys, s=90, facecolors="none", edgecolors="black", lw=1.3, zorder=4)
        for k, (x, y) in enumerate(zip(fxs, fys)):
            ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    if floor:
        ax.axhline(floor, color="grey", ls="--", lw=1, zorder=0,
                   label="10 x reference level difference (smaller errors not resolved)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per run (s, median)")
    ax.set_ylabel(ERROR_LABELS.get(err, err))
    ax.grid(True, which="both", alpha=0.25)
    return front


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", nargs="?", default="runs/speed_vs_error")
    ap.add_argument("--show", action="store_true", help="also open the figures")
    a = ap.parse_args()
    found = [s for s in SCENES if os.path.exists(os.path.join(a.dir, s + ".csv"))]
    if not found:
        print("plot_speed_vs_error: no scene CSV in %s" % a.dir, file=sys.stderr)
        return 1
    cmap = plt.get_cmap("tab10")
    ncol = 2 if len(found) > 2 else len(found)
    nrow = (len(found) + ncol - 1) // ncol
    overview, oaxes_grid = plt.subplots(nrow, ncol, figsize=(6.2 * ncol, 4.6 * nrow), squeeze=False)
    oaxes = [[ax for row in oaxes_grid for ax in row]]
    for ax in oaxes[0][len(found):]:
        ax.set_visible(False)
    for si, scene in enumerate(found):
        notes, rows, errors = read_scene(os.path.join(a.dir, scene + ".csv"))
        fams = []
        for r in rows:
            if r["family"] not in fams:
                fams.append(r["family"])
        colours = {f: cmap(k % 10) for k, f in enumerate(fams)}
        fig, axes = plt.subplots(1, len(errors), figsize=(5.6 * len(errors), 4.6), squeeze=False)
        print("\n== %s: %d runs (%d failed) ==" % (scene, len(rows), sum(r["status"] != "ok" for r in rows)))
        for n in notes:
            print("  " + n)
        for ei, err in enumerate(errors):
            front = draw_panel(axes[0][ei], scene, rows, err, colours, level_floor(notes, err))
            axes[0][ei].set_title("%s\n%s" % (TITLES.get(scene, scene), err), fontsize=9)
            fl = level_floor(notes, err)
            print("\n  Pareto front, %s (%s)%s:" % (err, ERROR_LABELS.get(err, err),
                                                  ", reference resolves errors above %.2e" % fl if fl else ""))
            print("  %3s %12s %10s %7s %8s  %s" % ("#", "error", "wall_ms", "steps", "oc_its", "settings (family)"))
            for k, i in enumerate(front):
                r = rows[i]
                print("  %3d %12.3e %10.2f %7s %8s  %s (%s)" % (k + 1, fnum(r[err]), 1e3 * fnum(r["wall_s"]), r["steps"],
                                                                 r["oc_iterations"], settings(scene, r), r["family"]))
            if ei == 0:
                draw_panel(oaxes[0][si], scene, rows, err, colours, level_floor(notes, err))
                oaxes[0][si].set_title("%s\n%s" % (TITLES.get(scene, scene), err), fontsize=9)
                oaxes[0][si].text(0.02, 0.02, "legend: see %s.png" % scene, transform=oaxes[0][si].transAxes, fontsize=7,
                                  color="grey")
        for r in rows:
            if r["status"] != "ok":
                print("  failed: %s (%s): %s" % (settings(scene, r), r["family"], r["status"]))
            elif relative(errors[0]) and fnum(r[errors[0]]) >= 1.0:
                print("  error >= 100 %% (%s = %s), left off the front: %s (%s)" % (errors[0], r[errors[0]], settings(scene, r),
                                                                                r["family"]))
        handles, labels = [], []
        for ax in axes[0]:  # one legend for the figure, below the panels
            for h, l in zip(*ax.get_legend_handles_labels()):
                if l not in labels:
                    handles.append(h)
                    labels.append(l)
        fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), fontsize=8, frameon=False)
        fig.tight_layout(rect=(0, 0.16 if len(labels) > 5 else 0.09, 1, 1))
        out = os.path.join(a.dir, scene + ".png")
        fig.savefig(out, dpi=120)
        print("  wrote %s" % out)
    overview.tight_layout()
    out = os.path.join(a.dir, "speed_vs_error.png")
    overview.savefig(out, dpi=110)
    print("\nwrote %s" % out)
    if a.show:
        plt.show()
    return 0


if __name__ == "__main__":
    sys.exit(main())
