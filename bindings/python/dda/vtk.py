# SPDX-License-Identifier: MIT
"""Export of saved frames to VTK for ParaView, through meshio (PyPI), plus ``.pvd`` time series.

Each frame becomes two XML unstructured-grid files (``.vtu``):

- ``particles_NNNNNN.vtu``: one polygon cell per particle, with cell data ``rotation_rad`` (rad,
  cumulative, CCW +), ``rotation_deg``, ``stress`` (3 components sigma_x, sigma_y, tau_xy, Pa,
  tension +), ``mean_stress`` (Pa, compression +), ``porosity`` (local porosity of the
  particle's clipped Voronoi / power cell, -; NaN where the analysis cannot make the cells)
  and ``particle`` (index);
- ``contacts_NNNNNN.vtu``: one line cell per contact, from the particle's centroid to the other
  particle's centroid (or to the contact point for a plate), with ``normal_force``,
  ``shear_force`` (N/m), ``state`` (0 open, 1 sliding, 2 locked) and ``a``, ``b``.

``particles.pvd`` and ``contacts.pvd`` list the files with the step number as time, so
ParaView opens the run as a time series. Points are written in 3-D with z = 0.

meshio writes the ``.vtu`` files; the ``.pvd`` collections (a few lines of XML that meshio
does not write) are written here directly.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable
from xml.sax.saxutils import quoteattr

import numpy as np

from .runs import FrameData, Run


def _meshio() -> Any:
    try:
        import meshio
    except ImportError as e:  # pragma: no cover - meshio is a dependency of the package
        raise ImportError("dda.vtk needs meshio (pip install meshio)") from e
    return meshio


def _points3(xy: np.ndarray) -> np.ndarray:
    return np.column_stack([xy, np.zeros(len(xy))])


def _porosity(frame: FrameData) -> np.ndarray:
    from . import analysis as an

    try:
        return np.asarray(an.voronoi_porosity(frame.snapshot()).porosity, dtype=float)
    except ValueError:  # e.g. a centroid outside the box after a blow-up: keep the export going
        return np.full(frame.particle_count, np.nan)


def particles_mesh(frame: FrameData, porosity: bool = True) -> Any:
    """meshio.Mesh of the particles of a frame: polygon cells (grouped by vertex count) with
    rotation_rad, rotation_deg, stress, mean_stress, porosity and particle as cell data."""
    meshio = _meshio()
    vb = frame.vertex_begin
    counts = np.diff(vb)
    n = frame.particle_count
    por = _porosity(frame) if porosity else np.full(n, np.nan)
    stress = frame.stress
    data = {
        "rotation_rad": frame.rotation_rad,
        "rotation_deg": np.degrees(frame.rotation_rad),
        "stress": stress,
        "mean_stress": -0.5 * (stress[:, 0] + stress[:, 1]),
        "porosity": por,
        "particle": np.arange(n, dtype=np.int32),
    }
    cells, cell_data = [], {k: [] for k in data}
    for k in np.unique(counts):  # one cell block per polygon order, particles in index order within it
        idx = np.nonzero(counts == k)[0]
        conn = vb[idx][:, None] + np.arange(k)[None, :]
        cells.append(meshio.CellBlock("polygon", conn.astype(np.int64)))
        for name, v in data.items():
            cell_data[name].append(np.asarray(v)[idx])
    return meshio.Mesh(_points3(frame.xy), cells, cell_data=cell_data)


def contacts_mesh(frame: FrameData) -> Any:
    """meshio.Mesh of the contacts of a frame: line cells, centroid of a to centroid of b (or
    to the contact point for a plate), with normal_force, shear_force, state, a and b."""
    meshio = _meshio()
    c = frame.contacts
    m = len(c["a"])
    cen = frame.centroid
    a, b = c["a"], c["b"]
    end = np.where((b >= 0)[:, None], cen[np.clip(b, 0, None)], c["point"]) if m else np.zeros((0, 2))
    pts = np.concatenate([cen[a], end]) if m else np.zeros((0, 2))
    conn = np.column_stack([np.arange(m), m + np.arange(m)]).astype(np.int64)
    cell_data = {
        "normal_force": [c["normal_force"]],
        "shear_force": [c["shear_force"]],
        "state": [c["state"].astype(np.int32)],
        "a": [a.astype(np.int32)],
        "b": [b.astype(np.int32)],
    }
    return meshio.Mesh(_points3(pts), [meshio.CellBlock("line", conn)], cell_data=cell_data)


def write_frame(frame: FrameData, folder: str | Path, porosity: bool = True) -> tuple[Path, Path]:
    """Writes particles_NNNNNN.vtu and contacts_NNNNNN.vtu of one frame into folder; returns
    both paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / f"particles_{frame.step:06d}.vtu"
    c = folder / f"contacts_{frame.step:06d}.vtu"
    particles_mesh(frame, porosity).write(p)
    contacts_mesh(frame).write(c)
    return p, c


def write_pvd(path: str | Path, entries: Iterable[tuple[float, str | Path]]) -> Path:
    """A ParaView collection (.pvd) of (time, file) pairs; give the files relative to the
    .pvd's folder (as ParaView resolves them). The time is what ParaView's time axis shows: the
    step number for the biaxial frames (``write_run``), or seconds."""
    path = Path(path)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, f in entries:
        lines.append(f'    <DataSet timestep="{float(t):.17g}" group="" part="0" file={quoteattr(Path(f).as_posix())}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    path.write_text("\n".join(lines))
    return path


def export_run(run: Run | str | Path, folder: str | Path | None = None, frames: Iterable[int] | None = None,
               porosity: bool = True) -> dict[str, Any]:
    """Writes every frame of a run (or the frame indices ``frames``) to ``folder`` (default
    RUN/vtk) plus particles.pvd and contacts.pvd (time = step number). Returns
    {"particles": [paths], "contacts": [paths], "particles_pvd": path, "contacts_pvd": path}."""
    if not isinstance(run, Run):
        run = Run(run)
    folder = Path(folder) if folder is not None else run.path / "vtk"
    folder.mkdir(parents=True, exist_ok=True)
    indices = list(range(len(run.frames))) if frames is None else list(frames)
    if not indices:
        raise ValueError(f"{run.path}: no frames to export")
    parts, conts, steps = [], [], []
    for i in indices:
        f = run.frame(i)
        p, c = write_frame(f, folder, porosity)
        parts.append(p)
        conts.append(c)
        steps.append(f.step)
    pp = write_pvd(folder / "particles.pvd", [(s, p.relative_to(folder)) for s, p in zip(steps, parts)])
    cp = write_pvd(folder / "contacts.pvd", [(s, c.relative_to(folder)) for s, c in zip(steps, conts)])
    return {"particles": parts, "contacts": conts, "particles_pvd": pp, "contacts_pvd": cp}


__all__ = ["contacts_mesh", "export_run", "particles_mesh", "write_frame", "write_pvd"]
