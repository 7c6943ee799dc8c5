#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The speed-against-error page of scripts/results.py: for each scene of examples/speed_vs_error
(scripts/results.sh runs it into RUNS/speed_vs_error/), the Pareto front of error against wall
time with each front run's settings, and the figure examples/plot_speed_vs_error.py draws.
"""
from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

NAME = "speed_vs_error"
ROOT = Path(__file__).resolve().parent.parent
PLOT = ROOT / "examples" / "plot_speed_vs_error.py"


def _plot_module():
    spec = importlib.util.spec_from_file_location("plot_speed_vs_error", PLOT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def take(runs: Path, data: Path, figures: Path) -> bool:
    """Copies RUNS/speed_vs_error/*.csv into DATA/speed_vs_error/ and draws the overview figure
    into FIGURES/speed_vs_error.png. False when the run folder has no CSV."""
    src = runs / NAME
    csvs = sorted(src.glob("*.csv")) if src.is_dir() else []
    if not csvs:
        return False
    dst = data / NAME
    shutil.rmtree(dst, ignore_errors=True)
    dst.mkdir(parents=True)
    for c in csvs:
        shutil.copyfile(c, dst / c.name)
    subprocess.run([sys.executable, str(PLOT), str(src)], check=True, capture_output=True, text=True)
    shutil.copyfile(src / "speed_vs_error.png", figures / "speed_vs_error.png")
    return True


def page_lines(data: Path) -> list[str]:
    """The page's body from DATA/speed_vs_error/*.csv (no folder: no data yet)."""
    folder = data / NAME
    if not folder.is_dir():
        return [f"No data (`docs/results/data/{NAME}/` is missing: `bash scripts/results.sh` makes it).", ""]
    plot = _plot_module()
    lines = ["Every run of each scene's grid of knobs (time step, penalty, open-close limit, block model,",
             "rotation update, solver) is a point of error against wall time (median of the repeats, one",
             "thread); the Pareto front holds the runs no other run beats in both. Wall times are of the",
             "machine in the header.", "", "![error against wall time, Pareto fronts](../figures/speed_vs_error.png)", ""]
    for scene in plot.SCENES:
        path = folder / f"{scene}.csv"
        if not path.exists():
            continue
        notes, rows, errors = plot.read_scene(str(path))
        failed = sum(r["status"] != "ok" for r in rows)
        lines += [f"## {plot.TITLES.get(scene, scene)}", "", f"{len(rows)} runs, {failed} failed.", ""]
        lines += [f"- {n}" for n in notes if not n.startswith("level_difference")]
        lines.append("")
        for err in errors:
            pts = [(plot.fnum(r["wall_s"]), max(plot.fnum(r[err]), plot.FLOOR), i)
                   for i, r in enumerate(rows) if plot.usable(r, err)]
            front = plot.pareto(pts)
            floor = plot.level_floor(notes, err)
            lines += [f"Pareto front of `{err}` ({plot.ERROR_LABELS.get(err, err)})"
                      + (f"; the reference resolves errors above {floor:.2e}" if floor else "") + ":", "",
                      "| # | error | wall (ms) | steps | open-close iterations | settings (family) |",
                      "|---|---|---|---|---|---|"]
            for k, i in enumerate(front):
                r = rows[i]
                lines.append(f"| {k + 1} | {plot.fnum(r[err]):.3e} | {1e3 * plot.fnum(r['wall_s']):.2f} | {r['steps']} | "
                             f"{r['oc_iterations']} | {plot.settings(scene, r)} ({r['family']}) |")
            lines.append("")
    return lines
