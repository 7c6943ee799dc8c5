"""ParaView files of a run of any scene (the run folder of ``dda run``), through meshio.

Each frame ``frames/frame_NNNNNN.json`` becomes three XML unstructured-grid files (``.vtu``):

- ``blocks_NNNNNN.vtu``: the deformable and rigid blocks without a prescribed motion, one polygon
  cell each, with cell data ``velocity`` (3-vector, m/s, z = 0), ``angular_velocity`` (rad/s),
  ``rotation`` (rad, cumulative, CCW +), ``stress`` (a 3 x 3 tensor as VTK's nine components,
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
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .vtk import _meshio, _points3, write_pvd

FIXED_MODEL = 2  # the frames' model code of a fixed block


def _tensor(stress: np.ndarray) -> np.ndarray:
    """(N, 3) sigma_x, sigma_y, tau_xy -> (N, 9): each row a 3 x 3 tensor, row by row, as VTK
    stores a tensor (nine components; ParaView shows it as a tensor)."""
    t = np.zeros((len(stress), 3, 3))
    t[:, 0, 0], t[:, 1, 1] = stress[:, 0], stress[:, 1]
    t[:, 0, 1] = t[:, 1, 0] = stress[:, 2]
    return t.reshape(-1, 9)


def _vec3(xy: np.ndarray) -> np.ndarray:
    return np.column_stack([xy, np.zeros(len(xy))])


def blocks_mesh(frame: dict[str, Any], which: np.ndarray) -> Any:
    """meshio.Mesh of the blocks of a frame (a dict read from frame_NNNNNN.json) whose indices
    are `which`: polygon cells grouped by vertex count, the fields of the module's docstring."""
    meshio = _meshio()
    b = frame["blocks"]
    vb = np.asarray(b["vertex_begin"], dtype=np.int64)
    xy = np.asarray(b["xy"], dtype=float).reshape(-1, 2)
    stress = np.asarray(b["stress"], dtype=float).reshape(-1, 3)
    data = {
        "velocity": _vec3(np.asarray(b["velocity"], dtype=float).reshape(-1, 2)),
        "angular_velocity": np.asarray(b["angular_velocity"], dtype=float),
        "rotation": np.asarray(b["rotation"], dtype=float),
        "stress": _tensor(stress),
        "mean_stress": -0.5 * (stress[:, 0] + stress[:, 1]),
        "block": np.arange(len(vb) - 1, dtype=np.int32),
        "model": np.asarray(b["model"], dtype=np.int32),
        "material": np.asarray(b["material"], dtype=np.int32),
    }
    counts = np.diff(vb)
    cells, cell_data = [], {k: [] for k in data}
    for k in np.unique(counts[which]) if len(which) else []:
        idx = which[counts[which] == k]
        conn = vb[idx][:, None] + np.arange(k)[None, :]
        cells.append(meshio.CellBlock("polygon", conn))
        for name, v in data.items():
            cell_data[name].append(v[idx])
    return meshio.Mesh(_points3(xy), cells, cell_data=cell_data if cells else {})


def contacts_mesh(frame: dict[str, Any]) -> Any:
    """meshio.Mesh of a frame's contacts: a vertex cell at each contact point with the force on
    block a, its normal and the contact's forces, state and blocks."""
    meshio = _meshio()
    c = frame["contacts"]
    m = len(c["a"])
    point = np.asarray(c["point"], dtype=float).reshape(-1, 2)
    normal = np.asarray(c["normal"], dtype=float).reshape(-1, 2)
    fn = np.asarray(c["normal_force"], dtype=float)
    fs = np.asarray(c["shear_force"], dtype=float)
    tangent = np.column_stack([-normal[:, 1], normal[:, 0]]) if m else np.zeros((0, 2))
    cell_data = {
        "force": [_vec3(fn[:, None] * normal + fs[:, None] * tangent)],
        "normal": [_vec3(normal)],
        "normal_force": [fn],
        "shear_force": [fs],
        "state": [np.asarray(c["state"], dtype=np.int32)],
        "a": [np.asarray(c["a"], dtype=np.int32)],
        "b": [np.asarray(c["b"], dtype=np.int32)],
    }
    cells = [meshio.CellBlock("vertex", np.arange(m, dtype=np.int64)[:, None])]
    return meshio.Mesh(_points3(point), cells, cell_data=cell_data)


def export_scene_run(run: str | Path, folder: str | Path | None = None) -> dict[str, Any]:
    """Writes every frame of the run folder `run` (written by ``dda run``) to `folder` (default
    RUN/vtk), with blocks.pvd, fixed.pvd and contacts.pvd. The fixed set is the scene's fixed
    blocks and those with a prescribed motion (read from RUN/scene.json). Returns
    {"blocks": [paths], "fixed": [paths], "contacts": [paths], "pvd": [three paths]}."""
    run = Path(run)
    frames = sorted((run / "frames").glob("frame_*.json"))
    if not frames:
        raise ValueError(f"{run}: no frames/frame_*.json to export (is it a dda run folder?)")
    scene = json.loads((run / "scene.json").read_text())
    prescribed = np.array([bool(b.get("prescribed")) for b in scene["blocks"]])
    folder = Path(folder) if folder is not None else run / "vtk"
    folder.mkdir(parents=True, exist_ok=True)
    out: dict[str, list] = {"blocks": [], "fixed": [], "contacts": []}
    times = []
    for path in frames:
        frame = json.loads(path.read_text())
        if "blocks" not in frame:
            raise ValueError(f"{path}: not a frame of dda run (no 'blocks'; a biaxial run: dda.vtk.export_run)")
        model = np.asarray(frame["blocks"]["model"])
        fixed = (model == FIXED_MODEL) | prescribed[: len(model)]
        step = int(frame["step"])
        for name, mesh in (("blocks", blocks_mesh(frame, np.nonzero(~fixed)[0])),
                           ("fixed", blocks_mesh(frame, np.nonzero(fixed)[0])), ("contacts", contacts_mesh(frame))):
            p = folder / f"{name}_{step:06d}.vtu"
            mesh.write(p)
            out[name].append(p)
        times.append(float(frame["time_s"]))
    pvd = [write_pvd(folder / f"{name}.pvd", [(t, p.relative_to(folder)) for t, p in zip(times, out[name])])
           for name in ("blocks", "fixed", "contacts")]
    return {**out, "pvd": pvd}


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


__all__ = ["blocks_mesh", "contacts_mesh", "export_scene_run"]
