# SPDX-License-Identifier: MIT
"""ParaView files of a run of any scene (the run folder of ``dda run``): the code ``dda run
--vtk`` writes them with (cli/vtk_output.h), for a run made without ``--vtk``.

Each frame ``frames/frame_NNNNNN.json`` becomes three XML unstructured-grid files (``.vtu``):

- ``blocks_NNNNNN.vtu``: the deformable and rigid blocks without a prescribed motion, one polygon
  cell each, with cell data ``velocity`` (3-vector, m/s, z = 0), ``angular_velocity_rad_s``,
  ``rotation_rad`` (cumulative, CCW +), ``stress`` (a 3 x 3 tensor as VTK's nine components,
  row by row, Pa, tension +; zz, xz and yz are 0), ``mean_stress`` (Pa, compression +),
  ``block`` (index in the scene), ``model`` (0 deformable, 1 rigid) and ``material``;
- ``fixed_NNNNNN.vtu``: the fixed blocks and those with a prescribed motion, the same fields;
- ``contacts_NNNNNN.vtu``: one vertex cell per contact at its contact point, with ``force``
  (3-vector, N/m: the force on block a, normal_force along the normal plus shear_force along
  the tangent), ``normal`` (3-vector, from b toward a), ``normal_force``, ``shear_force``
  (N/m), ``state`` (0 open, 1 sliding, 2 locked), ``a`` and ``b``.

``blocks.pvd``, ``fixed.pvd`` and ``contacts.pvd`` list them with the simulated time, so ParaView
opens the run as a time series. Points are in 3-D with z = 0.

    python -m dda.scene_vtk RUN [--out DIR]      # default DIR: RUN/vtk
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from . import _core

FIXED_MODEL = 2  # the frames' model code of a fixed block


def export_scene_run(run: str | Path, folder: str | Path | None = None) -> dict[str, Any]:
    """Writes every frame of the run folder `run` (written by ``dda run``) to `folder` (default
    RUN/vtk), with blocks.pvd, fixed.pvd and contacts.pvd. The fixed set is the scene's fixed
    blocks and those with a prescribed motion. Returns {"blocks": [paths], "fixed": [paths],
    "contacts": [paths], "pvd": [three paths]}; ValueError when RUN has no frame of dda run."""
    run = Path(run)
    out = Path(folder) if folder is not None else run / "vtk"
    steps = _core.export_scene_vtk(str(run), str(out))
    files = {name: [out / f"{name}_{step:06d}.vtu" for step in steps] for name in ("blocks", "fixed", "contacts")}
    return {**files, "pvd": [out / f"{name}.pvd" for name in ("blocks", "fixed", "contacts")]}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m dda.scene_vtk", description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="a run folder written by dda run")
    p.add_argument("--out", help="folder for the .vtu and .pvd files (default RUN/vtk)")
    a = p.parse_args(argv)
    try:
        written = export_scene_run(a.run, a.out)
    except (ValueError, OSError) as e:
        print(f"dda.scene_vtk: {e}", file=sys.stderr)
        return 2
    print(f"dda.scene_vtk: wrote {len(written['blocks'])} frames, {', '.join(str(p) for p in written['pvd'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())


__all__ = ["export_scene_run"]
