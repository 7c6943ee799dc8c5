# SPDX-License-Identifier: MIT
"""Compare biaxial run folders: q (top plate solid, bottom plate dashed) and eps_v against eps1
on one figure, and per run the peak q by each plate, its friction angle and the mean q over the
last 2 % of axial strain.

    python3 examples/plot_runs.py RUN[=LABEL] RUN[=LABEL] ... [--from-step N] -o FIGURE.png

Each RUN is a folder of `biaxial_sand` or `python -m dda.biaxial` (its history.csv; a run still
going is read up to its last checkpoint). `--from-step N` keeps the steps from N on, e.g. the
part of a run resumed from a checkpoint in another loading mode (the figures then start at that
step's eps1, and the peaks are of that part alone).
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np

import dda
import dda.plot as dplot


def part(run: dda.Run, from_step: int) -> dict[str, np.ndarray]:
    """The history columns of the shear steps from `from_step` on."""
    h = run.history
    keep = (np.asarray(h["segment"]) >= 0) & (np.asarray(h["step"]) >= from_step)
    if not keep.any():
        raise ValueError(f"{run.path}: no shear steps from step {from_step} on")
    return {k: np.asarray(v)[keep] for k, v in h.items()}


def figures(h: dict[str, np.ndarray]) -> dict[str, float]:
    """Peak q of the top plate and of the bottom plate (Pa), eps1 and phi at each, and the mean q
    of each over the last 2 % of axial strain."""
    q, e1, s3 = h["q_Pa"], h["eps1"], h["sigma3_Pa"]
    qb = dda.bottom_plate_q(h)
    out: dict[str, float] = {}
    for name, x in (("top", q), ("bottom", qb)):
        if not np.isfinite(x).any():
            continue
        k = int(np.nanargmax(x))
        out[f"{name}_peak_q"] = float(x[k])
        out[f"{name}_peak_eps1"] = float(e1[k])
        out[f"{name}_phi_deg"] = math.degrees(math.asin(x[k] / (x[k] + 2 * s3[k])))
        tail = e1 >= e1[-1] - 0.02
        out[f"{name}_last_2pct_q"] = float(np.nanmean(x[tail]))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="RUN[=LABEL]: a run folder and its label in the legend")
    p.add_argument("--from-step", type=int, default=0, help="keep the steps from this one on (default: all)")
    p.add_argument("--title", default=None)
    p.add_argument("-o", "--out", required=True, help="figure to write (PNG)")
    args = p.parse_args(argv)
    histories = {}
    for spec in args.runs:
        path, _, label = spec.partition("=")
        try:
            run = dda.load_run(path)
            h = part(run, args.from_step)
        except (OSError, ValueError) as e:
            print(f"plot_runs: {e}", file=sys.stderr)
            return 2
        label = label or path
        histories[label] = h
        f = figures(h)
        line = f"{label}: {len(h['step'])} steps (eps1 {100 * h['eps1'][0]:.2f}-{100 * h['eps1'][-1]:.2f} %)"
        for name in ("top", "bottom"):
            if f"{name}_peak_q" in f:
                line += (f"; {name} plate: peak q {f[f'{name}_peak_q'] / 1e3:.0f} kPa at eps1 "
                         f"{100 * f[f'{name}_peak_eps1']:.2f} % (phi {f[f'{name}_phi_deg']:.1f} deg), "
                         f"last 2 % {f[f'{name}_last_2pct_q'] / 1e3:.0f} kPa")
        print(line)
    dplot.compare_stress_strain(histories, out=args.out, title=args.title)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
