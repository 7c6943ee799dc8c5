# SPDX-License-Identifier: MIT
"""examples/plot_cell_porosity.py: the cell map it prints and draws from a frame is
dda.cell_porosity of the frame's specimen (cells of N mean circumscribed diameters)."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

import dda

ROOT = Path(__file__).resolve().parents[2]


def test_frame_cells_are_those_of_the_specimen(tmp_path):
    loose = dda.random_specimen(dda.RandomSpecimenSpec(count=20, width=0.04, d_min=0.006, d_max=0.012))
    res = dda.compact_specimen(loose, dda.BiaxialConfig(), 0.24)
    c = dda.BiaxialConfig()
    c.specimen = res.specimen
    test = dda.BiaxialTest(c)
    frame = tmp_path / "frame_000000.json"

    class Stop(Exception):
        pass

    def first(sample):  # the frame of the first consolidation step, as biaxial_sand writes it
        frame.write_text(dda.frame_json(test, sample))
        raise Stop

    try:
        test.consolidate(first)
    except Stop:
        pass
    out = tmp_path / "cells.png"
    run = subprocess.run([sys.executable, str(ROOT / "examples" / "plot_cell_porosity.py"), str(frame), "-o", str(out),
                          "--cell-diameters", "1.5"], capture_output=True, text=True, check=True)
    print(run.stdout)
    # The reference, from the live test rather than the file: grains and the plates' inner faces.
    w = test.world
    x0 = w.block_vertices(test.left_plate)[:, 0].max()
    x1 = w.block_vertices(test.right_plate)[:, 0].min()
    y0 = w.block_vertices(test.bottom_plate)[:, 1].max()
    y1 = w.block_vertices(test.top_plate)[:, 1].min()
    grains = [w.block_vertices(i) - (x0, y0) for i in range(test.particles)]
    spec = dda.Specimen(grains, x1 - x0, y1 - y0)
    d = np.mean([2 * np.max(np.linalg.norm(g - g.mean(axis=0), axis=1)) for g in grains])
    cells = dda.cell_porosity(spec, 1.5 * d)
    assert cells.nx * cells.ny >= 4  # (cells this small read below 0 where a big grain centres: its whole area counts)
    step = json.loads(frame.read_text())["step"]
    assert f"step {step}, 20 grains" in run.stdout
    assert f"cells {cells.nx} x {cells.ny}" in run.stdout
    assert f"porosity {cells.min():.3f}-{cells.max():.3f}" in run.stdout
    rows = [line.split() for line in run.stdout.splitlines() if line.startswith("  ")]
    assert rows == [[f"{v:.2f}" for v in row] for row in cells.porosity[::-1]]  # top row first
    assert out.stat().st_size > 10_000
    bad = subprocess.run([sys.executable, str(ROOT / "examples" / "plot_cell_porosity.py"), str(frame), "--cell-diameters", "0"],
                         capture_output=True, text=True)
    assert bad.returncode != 0 and "--cell-diameters must be positive" in bad.stderr
