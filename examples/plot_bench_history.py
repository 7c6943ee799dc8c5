# SPDX-License-Identifier: MIT
"""Plot bench_scaling --history files against each other: q, dt and CPU time per step, by axial
strain (loading) or by step.

    python3 examples/plot_bench_history.py A.csv[=LABEL] B.csv[=LABEL] ... -o FIGURE.png

Each file is one run of `bench_scaling --history FILE` (one row per timed step; with --load the
specimen's q and eps1, and the bottom plate's sigma1, drawn dashed). Prints, per file, the steps, cut steps, mean and median CPU seconds per
step, CPU seconds per 1 % of axial strain, and the mean q.
"""
from __future__ import annotations

import argparse
import csv
import statistics
import sys
from pathlib import Path


def read(path: Path) -> dict[str, list[float]]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    need = {"step", "cpu_s", "attempts", "dt_s", "q_Pa", "eps1"}
    missing = need - set(rows[0])
    if missing:
        raise ValueError(f"{path}: not a bench_scaling --history file (missing {', '.join(sorted(missing))})")
    if any(v in (None, "") for v in rows[-1].values()):  # a run still writing its file
        print(f"{path}: last row incomplete, left out")
        rows = rows[:-1]
    try:
        return {k: [float(r[k]) for r in rows] for k in rows[0]}
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: a row that is not numbers ({e})") from None


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("files", nargs="+", help="history CSV files, each optionally FILE=LABEL")
    p.add_argument("-o", "--out", required=True, help="figure to write (PNG)")
    args = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = []
    for spec in args.files:
        name, _, label = spec.partition("=")
        h = read(Path(name))
        if len(set(h["particles"])) > 1:
            p.error(f"{name}: rows of several sizes; give bench_scaling one --sizes value per history file")
        runs.append((label or Path(name).stem, h))
    strain = all(max(h["eps1"]) > 0 for _, h in runs)  # by strain when every file has it (--load)
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    bottom = False
    for label, h in runs:
        x = [100 * e for e in h["eps1"]] if strain else h["step"]
        (line,) = ax[0].plot(x, [q / 1e3 for q in h["q_Pa"]], label=label)
        if "sigma1_bottom_Pa" in h:  # the bottom plate's q: short of the top's by the inertia drag
            bottom = True
            ax[0].plot(x, [(s1 - s3) / 1e3 for s1, s3 in zip(h["sigma1_bottom_Pa"], h["sigma3_Pa"])], "--",
                       color=line.get_color(), label=f"{label}, bottom plate")
        ax[1].plot(x, [1e6 * t for t in h["dt_s"]])
        ax[2].plot(x, h["cpu_s"])
        # eps1 of a row is after its step: rows 2..N took the strain from row 1's to row N's
        span = 100 * (h["eps1"][-1] - h["eps1"][0])
        per_strain = f"{sum(h['cpu_s'][1:]) / span:.0f} CPU s per 1 % eps1" if span > 0 else "no strain"
        print(f"{label}: {len(h['step'])} steps, {sum(a > 1 for a in h['attempts'])} cut, CPU s per step mean "
              f"{statistics.mean(h['cpu_s']):.3f} median {statistics.median(h['cpu_s']):.3f}, {per_strain}, "
              f"mean q {statistics.mean(h['q_Pa']) / 1e3:.0f} kPa")
    ax[0].set_ylabel("q (kPa): top plate" + (", dashed bottom" if bottom else ""))
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel("dt (us)")
    ax[2].set_ylabel("CPU s per step")
    ax[2].set_xlabel("axial strain eps1 (%)" if strain else "step")
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
