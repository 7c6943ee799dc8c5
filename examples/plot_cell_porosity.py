# SPDX-License-Identifier: MIT
"""Is the packing even? The grains of a biaxial frame and the box porosity in cells.

    python3 examples/plot_cell_porosity.py RUN/frames/frame_000000.json -o fig.png [--cell-diameters 8]

FRAME is a frame of biaxial_sand or `python -m dda.biaxial` (frame_*.json in the run folder;
the first is the specimen as the test starts, after a random specimen's compaction). The cells
are about `--cell-diameters` mean grain diameters (circumscribed) across, as
CompactionResult::cells; each grain's area counts in the cell of its centroid
(dda.cell_porosity). Prints the range and the rows of the map, top row first.
"""
import argparse
import json
import sys

import numpy as np

import dda


def frame_specimen(frame):
    """The frame's grains as a dda.Specimen whose box's lower-left inner corner is the origin."""
    x0, x1, y0, y1 = frame["box"]
    p = frame["particles"]
    xy = np.asarray(p["xy"], dtype=float).reshape(-1, 2) - (x0, y0)
    begin = p["vertex_begin"]
    grains = [xy[begin[i]:begin[i + 1]] for i in range(len(begin) - 1)]
    return dda.Specimen(grains, x1 - x0, y1 - y0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("frame", help="frame_*.json of a run")
    ap.add_argument("-o", "--out", default="cell_porosity.png", help="figure to write (PNG)")
    ap.add_argument("--cell-diameters", type=float, default=8.0,
                    help="cell size in mean circumscribed grain diameters (default 8)")
    a = ap.parse_args(argv)
    if not a.cell_diameters > 0:
        sys.exit(f"plot_cell_porosity: --cell-diameters must be positive, got {a.cell_diameters}")
    with open(a.frame) as f:
        frame = json.load(f)
    spec = frame_specimen(frame)
    diameters = [2 * np.max(np.linalg.norm(g - g.mean(axis=0), axis=1)) for g in spec.particles]
    cell = a.cell_diameters * float(np.mean(diameters))
    cells = dda.cell_porosity(spec, cell)
    por = cells.porosity  # (ny, nx), row 0 at the bottom
    print(f"{a.frame}: step {frame['step']}, {spec.count()} grains, box {spec.width:.4f} x {spec.height:.4f} m, "
          f"cells {cells.nx} x {cells.ny} of {1e3 * spec.width / cells.nx:.1f} x {1e3 * spec.height / cells.ny:.1f} mm: "
          f"porosity {cells.min():.3f}-{cells.max():.3f}"
          + (f" (uneven: more than {dda.UNEVEN_COMPACTION} apart)" if cells.max() - cells.min() > dda.UNEVEN_COMPACTION else ""))
    for row in por[::-1]:
        print("  " + " ".join(f"{v:.2f}" for v in row))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    aspect = spec.height / spec.width
    fig, axes = plt.subplots(1, 2, figsize=(8, min(3.1 * aspect + 0.9, 14)), constrained_layout=True)
    ax = axes[0]
    ax.add_collection(PolyCollection([g * 1e3 for g in spec.particles], facecolor="0.6", edgecolor="0.25", linewidth=0.2))
    ax.set_title(f"{spec.count()} grains, step {frame['step']}")
    ax = axes[1]
    im = ax.imshow(por, origin="lower", extent=(0, spec.width * 1e3, 0, spec.height * 1e3), cmap="viridis",
                   vmin=min(0.1, cells.min()), vmax=max(0.4, cells.max()))
    for j in range(cells.ny):
        for i in range(cells.nx):
            ax.text((i + 0.5) * spec.width * 1e3 / cells.nx, (j + 0.5) * spec.height * 1e3 / cells.ny, f"{por[j, i]:.2f}",
                    ha="center", va="center", fontsize=6, color="w")
    ax.set_title(f"porosity in cells of {a.cell_diameters:g} mean diameters")
    fig.colorbar(im, ax=ax, label="porosity (-)", shrink=0.6)
    for ax in axes:
        ax.set_xlim(0, spec.width * 1e3)
        ax.set_ylim(0, spec.height * 1e3)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
    axes[0].set_ylabel("y (mm)")
    fig.savefig(a.out, dpi=150)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
