# SPDX-License-Identifier: MIT
"""Figures of a biaxial run (matplotlib), the kinds of the paper's Figures 2-4 and 6:

- ``configuration``: particles coloured by rotation, the contact-force network (line width
  proportional to the normal force) and an optional shear-band overlay (Figures 2-3);
- ``scene_configuration``: any scene (a World or a ``dda run`` frame): its fixed and prescribed
  blocks in grey, the others coloured by a chosen field, the contact forces as line widths;
- ``stress_strain``: deviator q and volume strain eps_v against axial strain eps1, two panels
  sharing eps1, compression positive as the paper, unloading-reloading loops marked (Figure 4);
- ``porosity_map``: the Voronoi / power cells clipped to the box, coloured by local porosity;
- ``packing_histograms``: centre-line orientations and the gaps between them after
  consolidation, at peak and at residual (Figure 6 kind);
- ``rotation_field`` and ``local_strain_field``: particle rotation and local strain over a
  strain window;
- ``shear_band_evolution``: band inclination and thickness against axial strain.

Every function takes an optional ``ax`` (draw into it) and ``out`` (save a PNG there) and
returns the Figure. Inputs are analysis ``Snapshot``s (``Run.snapshot(i)``,
``dda.analysis.snapshot_from_world(test)``) or ``FrameData``; histories are anything
``dda.history_columns`` accepts. Lengths are drawn in mm, strains in %, stresses in kPa,
angles in degrees.

The module selects matplotlib's Agg backend when no backend was chosen and no display is
present, so it works in scripts and tests.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import matplotlib

if "MPLBACKEND" not in os.environ and not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from . import analysis as an  # noqa: E402
from .runs import FrameData, bottom_plate_q, history_columns  # noqa: E402

MM = 1e3  # m -> mm
DPI = 150


# --- helpers ---------------------------------------------------------------------------------

def _snapshot(obj: Any) -> Any:
    if isinstance(obj, an.Snapshot):
        return obj
    if isinstance(obj, FrameData):
        return obj.snapshot()
    raise TypeError(f"expected a dda.analysis.Snapshot or dda.FrameData, got {type(obj).__name__}")


def _new_axes(ax: Any, figsize: tuple[float, float]) -> tuple[Figure, Any]:
    if ax is not None:
        return ax.figure, ax
    fig, ax = plt.subplots(figsize=figsize, layout="constrained")
    return fig, ax


def _finish(fig: Figure, out: str | Path | None) -> Figure:
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI)
    return fig


def _polygons_mm(s: Any) -> list[np.ndarray]:
    vb, xy = s.vertex_begin, s.xy
    return [xy[vb[i]:vb[i + 1]] * MM for i in range(s.particle_count)]


def _specimen_axes(ax: Any, s: Any, title: str | None) -> None:
    """Equal aspect, mm axes with labels, the plates drawn as grey bars along the box."""
    xmin, xmax, ymin, ymax = (v * MM for v in s.box)
    w, h = xmax - xmin, ymax - ymin
    t = 0.04 * max(w, h)
    for x, y, dx, dy in ((xmin - t, ymin - t, w + 2 * t, t), (xmin - t, ymax, w + 2 * t, t),
                         (xmin - t, ymin, t, h), (xmax, ymin, t, h)):
        ax.add_patch(Rectangle((x, y), dx, dy, facecolor="0.75", edgecolor="0.4", linewidth=0.5, zorder=0))
    ax.set_xlim(xmin - 1.5 * t, xmax + 1.5 * t)
    ax.set_ylim(ymin - 1.5 * t, ymax + 1.5 * t)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    if title:
        ax.set_title(title, fontsize=9)


def _clip_line(cx: float, cy: float, dx: float, dy: float, box: Sequence[float]) -> np.ndarray | None:
    """The part of the line (cx, cy) + t (dx, dy) inside the box (Liang-Barsky), (2, 2) or None."""
    xmin, xmax, ymin, ymax = box
    t0, t1 = -math.inf, math.inf
    for p, q in ((-dx, cx - xmin), (dx, xmax - cx), (-dy, cy - ymin), (dy, ymax - cy)):
        if p == 0:
            if q < 0:
                return None
            continue
        r = q / p
        if p < 0:
            t0 = max(t0, r)
        else:
            t1 = min(t1, r)
    if t0 > t1:
        return None
    return np.array([[cx + t0 * dx, cy + t0 * dy], [cx + t1 * dx, cy + t1 * dy]])


def _band_list(band: Any) -> list[Any]:
    if band is None:
        return []
    if isinstance(band, an.ShearBandResult):
        return list(band.bands)
    if isinstance(band, an.ShearBand):
        return [band]
    return list(band)


def draw_shear_bands(ax: Any, bands: Any, box: Sequence[float], color: str = "crimson",
                     legend: bool = True) -> list[Any]:
    """Draws each band's centre line (solid) and its thickness (dashed, +-t/2) clipped to the
    box (m), in mm; returns the Line2D objects. The label gives the inclination to the
    horizontal (deg) and the thickness (mm)."""
    lines = []
    for k, b in enumerate(_band_list(bands)):
        dx, dy = math.cos(b.angle_rad), math.sin(b.angle_rad)
        nx, ny = -dy, dx
        incl = math.degrees(an.inclination_to_minor_axis_rad(b.angle_rad))
        for off, style in ((0.0, "-"), (0.5, "--"), (-0.5, "--")):
            seg = _clip_line(b.cx + off * b.thickness * nx, b.cy + off * b.thickness * ny, dx, dy, box)
            if seg is None:
                continue
            label = (f"band {k + 1}: {incl:.1f} deg to horizontal, t = {b.thickness * MM:.0f} mm"
                     if off == 0.0 else None)
            (ln,) = ax.plot(seg[:, 0] * MM, seg[:, 1] * MM, style, color=color, linewidth=1.6 if off == 0 else 1.0,
                            label=label, zorder=5)
            lines.append(ln)
    if lines and legend:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=7, framealpha=0.85)
    return lines


def _force_segments(s: Any) -> tuple[np.ndarray, np.ndarray]:
    """Segments (K, 2, 2) in mm and their normal forces (N/m): centroid to centroid for each
    touching particle pair (forces of its closed contacts summed), centroid to contact point
    for each closed plate contact."""
    bv = an.branch_vectors(s)
    cen = s.centroid
    segs = [np.stack([cen[bv.a], cen[bv.b]], axis=1)] if len(bv) else []
    forces = [np.asarray(bv.normal_force)] if len(bv) else []
    c = s.contacts
    wall = an.closed(s) & (c["b"] < 0)
    if wall.any():
        segs.append(np.stack([cen[c["a"][wall]], c["point"][wall]], axis=1))
        forces.append(c["normal_force"][wall])
    if not segs:
        return np.zeros((0, 2, 2)), np.zeros(0)
    return np.concatenate(segs) * MM, np.concatenate(forces)


def _draw_force_network(ax: Any, s: Any, max_linewidth: float, in_metres: bool) -> Any:
    """The contact-force network of `s` on `ax` (lines in mm, or m), width proportional to the
    normal force (the largest = max_linewidth points); its legend handle, None if no force."""
    segs, f = _force_segments(s)
    if not len(f):
        return None
    fmax = float(f.max())
    lw = max_linewidth * f / fmax if fmax > 0 else np.full(len(f), 0.5)
    ax.add_collection(LineCollection(segs / MM if in_metres else segs, linewidths=np.maximum(lw, 0.15), colors="k",
                                     zorder=3))
    largest = f"{fmax:.3g} N/m" if in_metres else f"{fmax / 1e3:.3g} kN/m"
    return Line2D([], [], color="k", linewidth=2.0, label=f"normal force, width proportional (max {largest})")


# --- any scene --------------------------------------------------------------------------------

def _scene_parts(obj: Any) -> tuple[Any, list[np.ndarray]]:
    """(Snapshot, wall outlines in m) of a World or of a ``dda run`` frame."""
    from . import _core

    if isinstance(obj, _core.World):
        split = an._scene_split(obj)
        return an._scene_snapshot(split), split["wall_polygons"]
    if isinstance(obj, FrameData):
        return obj.snapshot(), list(obj.wall_polygons)
    raise TypeError(f"scene_configuration: expected a dda.World or a FrameData of dda run, got {type(obj).__name__}")


def scene_configuration(scene: Any, *, field: Any = None, field_label: str | None = None, forces: bool = True,
                        ax: Any = None, out: str | Path | None = None, title: str | None = None,
                        max_linewidth: float = 3.0, limits: tuple[float, float] | None = None,
                        cmap: str = "viridis") -> Figure:
    """Any scene as it is: a ``dda.World`` or a frame of a ``dda run`` folder (``Run.frame(i)``).
    Its fixed and prescribed blocks are drawn in grey, its other blocks coloured by ``field``
    ((N,) values, one per free block, in block order; default: the rotation in degrees), the
    contact forces as black lines whose width is proportional to the normal force (largest =
    ``max_linewidth`` points). ``limits`` fixes the colour scale, so that figures meant to be
    compared share it. Lengths in m."""
    s, walls = _scene_parts(scene)
    fig, ax = _new_axes(ax, (6.4, 4.8))
    values = np.degrees(np.asarray(s.rotation_rad)) if field is None else np.asarray(field, dtype=float)
    if values.shape != (s.particle_count,):
        raise ValueError(f"scene_configuration: field has shape {values.shape}, want ({s.particle_count},) "
                         "(one value per free block)")
    label = field_label or ("rotation (deg, CCW +)" if field is None else "field")
    vb, xy = s.vertex_begin, s.xy
    polys = PolyCollection([xy[vb[i]:vb[i + 1]] for i in range(s.particle_count)], array=values,
                           cmap="coolwarm" if field is None else cmap, edgecolors="0.25", linewidths=0.3, zorder=1)
    if limits is not None:
        polys.set_clim(*limits)
    elif field is None:  # rotations: symmetric about 0
        lim = max(1.0, float(np.abs(values).max()) if len(values) else 1.0)
        polys.set_clim(-lim, lim)
    ax.add_collection(polys)
    if walls:
        ax.add_collection(PolyCollection(walls, facecolors="0.75", edgecolors="0.4", linewidths=0.5, zorder=0))
    fig.colorbar(polys, ax=ax, shrink=0.7).set_label(label)
    handle = _draw_force_network(ax, s, max_linewidth, in_metres=True) if forces else None
    if handle is not None:
        ax.legend(handles=[handle], loc="upper right", fontsize=7, framealpha=0.85)
    every = np.concatenate([xy] + walls) if walls else xy
    lo, hi = every.min(axis=0), every.max(axis=0)
    pad = 0.03 * float(max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title, fontsize=9)
    return _finish(fig, out)


# --- configuration snapshots (Figures 2-3) -----------------------------------------------------

def configuration(snapshot: Any, reference: Any = None, *, forces: bool = True, band: Any = None,
                  ax: Any = None, out: str | Path | None = None, title: str | None = None,
                  max_linewidth: float = 4.0, rotation_limit_deg: float | None = None) -> Figure:
    """Particles coloured by rotation (deg, counter-clockwise positive; since ``reference``
    when given, else the cumulative rotation), the contact-force network as black lines whose
    width is proportional to the normal force (largest = ``max_linewidth`` points), and the
    shear band(s) of ``band`` (a ShearBandResult, ShearBand or list) as red lines."""
    s = _snapshot(snapshot)
    fig, ax = _new_axes(ax, (5.2, 7.6))
    rot_deg = np.degrees(an.rotation_increments_rad(_snapshot(reference), s) if reference is not None else s.rotation_rad)
    lim = rotation_limit_deg if rotation_limit_deg is not None else max(1.0, float(np.max(np.abs(rot_deg))) if len(rot_deg) else 1.0)
    polys = PolyCollection(_polygons_mm(s), array=rot_deg, cmap="coolwarm", edgecolors="0.25", linewidths=0.3)
    polys.set_clim(-lim, lim)
    ax.add_collection(polys)
    cb = fig.colorbar(polys, ax=ax, shrink=0.6)
    cb.set_label("rotation since reference (deg, CCW +)" if reference is not None else "rotation (deg, CCW +)")
    handles = []
    handle = _draw_force_network(ax, s, max_linewidth, in_metres=False) if forces else None
    if handle is not None:
        handles.append(handle)
    _specimen_axes(ax, s, title)
    if band is not None:
        handles += [ln for ln in draw_shear_bands(ax, band, s.box, legend=False) if not ln.get_label().startswith("_")]
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=7, framealpha=0.85)
    return _finish(fig, out)


def rotation_field(before: Any, after: Any, *, band: Any = None, ax: Any = None, out: str | Path | None = None,
                   title: str | None = None) -> Figure:
    """Particles at ``after`` coloured by their rotation increment over the window
    [before, after] (deg, CCW +); no force network."""
    return configuration(after, before, forces=False, band=band, ax=ax, out=out, title=title)


def local_strain_field(before: Any, after: Any, field: str = "deviatoric", *, band: Any = None, ax: Any = None,
                       out: str | Path | None = None, title: str | None = None,
                       options: Any = None) -> Figure:
    """Particles at ``after`` coloured by their local strain over [before, after] (%, from the
    best-fit displacement gradient over the Delaunay neighbours): ``field`` = "deviatoric"
    (eps_d = eps_1 - eps_2) with ticks along the most extensional principal direction, or
    "volumetric" (compression +). Particles whose strain is undetermined are grey."""
    if field not in ("deviatoric", "volumetric"):
        raise ValueError(f"local_strain_field: field must be 'deviatoric' or 'volumetric', got {field!r}")
    b, a = _snapshot(before), _snapshot(after)
    ls = an.local_strain(b, a, options if options is not None else an.LocalStrainOptions())
    fig, ax = _new_axes(ax, (5.2, 7.6))
    values = 100.0 * np.asarray(getattr(ls, field))
    valid = np.asarray(ls.valid) & np.isfinite(values)
    polys = _polygons_mm(a)
    if field == "deviatoric":
        cmap, vmin = "viridis", 0.0
        vmax = float(np.nanmax(values[valid])) if valid.any() else 1.0
    else:
        cmap = "PuOr_r"
        lim = float(np.nanmax(np.abs(values[valid]))) if valid.any() else 1.0
        vmin, vmax = -lim, lim
    good = PolyCollection([p for p, v in zip(polys, valid) if v], array=values[valid], cmap=cmap,
                          edgecolors="0.25", linewidths=0.3)
    good.set_clim(vmin, vmax if vmax > vmin else vmin + 1e-12)
    ax.add_collection(good)
    if (~valid).any():
        ax.add_collection(PolyCollection([p for p, v in zip(polys, valid) if not v], facecolors="0.8",
                                         edgecolors="0.25", linewidths=0.3))
    cb = fig.colorbar(good, ax=ax, shrink=0.6)
    cb.set_label("deviatoric strain eps_1 - eps_2 (%)" if field == "deviatoric"
                 else "volumetric strain (%), compression +")
    if field == "deviatoric" and valid.any():
        th_rad = np.asarray(ls.principal_direction_rad)[valid]
        c = a.centroid[valid] * MM
        scale = 0.35 * _typical_size_mm(a)
        d = np.stack([np.cos(th_rad), np.sin(th_rad)], axis=1) * scale
        ax.add_collection(LineCollection(np.stack([c - d, c + d], axis=1), colors="w", linewidths=0.8, zorder=4))
    _specimen_axes(ax, a, title)
    if band is not None:
        draw_shear_bands(ax, band, a.box)
    return _finish(fig, out)


def _typical_size_mm(s: Any) -> float:
    r = an.area_equivalent_radii(s)
    return float(np.median(r)) * MM if len(r) else 1.0


# --- stress-strain (Figure 4) -----------------------------------------------------------------

def _segments(seg: np.ndarray) -> list[tuple[int, int, int]]:
    """Runs of equal segment index: (segment, first row, last row + 1)."""
    out = []
    start = 0
    for k in range(1, len(seg) + 1):
        if k == len(seg) or seg[k] != seg[start]:
            out.append((int(seg[start]), start, k))
            start = k
    return out


def _finish_stress_strain(fig: Figure, axq: Any, axv: Any, title: str | None, out: str | Path | None) -> Figure:
    """Labels, zero line, legend and grid of a q / eps_v against eps1 figure; saves it to `out`."""
    axq.set_ylabel("deviator q = sigma1 - sigma3 (kPa)")
    axv.set_ylabel("volume strain eps_v (%), compression +")
    axv.set_xlabel("axial strain eps1 (%)")
    axv.axhline(0.0, color="0.6", linewidth=0.6)
    axq.legend(fontsize=8, loc="best")
    for ax in (axq, axv):
        ax.grid(True, linewidth=0.3)
    axq.set_title(title or "Deviator and volume strain against axial strain", fontsize=9)
    return _finish(fig, out)


def stress_strain(history: Any, *, out: str | Path | None = None, title: str | None = None) -> Figure:
    """Figure 4: deviator q (kPa, top) and volume strain eps_v (%, bottom, compression
    positive, dilation negative) against axial strain eps1 (%), shear part only. One line per
    protocol segment (loading blue, unloading orange); the start of each unloading (the
    loops, as dda.summarize counts them) circled and numbered; the peak marked. Where the
    history has the bottom plate's sigma1 (sigma1_bottom_Pa), its q is drawn dashed grey: the
    gap to the top plate's is the side plates' friction and the grains' inertia drag."""
    h = history_columns(history)
    seg = np.asarray(h["segment"])
    shear = seg >= 0
    if not shear.any():
        raise ValueError("stress_strain: the history has no shear part (segment >= 0)")
    # Start the curves at the consolidated state (eps1 = 0) when it is there.
    first = int(np.nonzero(shear)[0][0])
    rows = np.arange(max(0, first - 1), len(seg))
    e1 = 100.0 * np.asarray(h["eps1"])[rows]
    q = np.asarray(h["q_Pa"])[rows] / 1e3
    ev = 100.0 * np.asarray(h["eps_v"])[rows]
    sg = seg[rows].copy()
    if sg[0] < 0:
        sg[0] = sg[1] if len(sg) > 1 else 0
    fig, (axq, axv) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 7.0), layout="constrained")
    drawn = set()
    for k, a, b in _segments(sg):
        b_ext = min(b + 1, len(sg))  # join the segments
        unloading = len(e1[a:b_ext]) > 1 and e1[b_ext - 1] < e1[a]
        color = "tab:orange" if unloading else "tab:blue"
        kind = "unloading" if unloading else "loading / reloading"
        label = kind if kind not in drawn else None
        drawn.add(kind)
        axq.plot(e1[a:b_ext], q[a:b_ext], color=color, linewidth=1.2, label=label)
        axv.plot(e1[a:b_ext], ev[a:b_ext], color=color, linewidth=1.2, label=label)
    qb = bottom_plate_q(h)[rows] / 1e3
    if np.isfinite(qb).any():  # NaN where read from a checkpoint that predates the column
        axq.plot(e1, qb, "--", color="0.45", linewidth=0.9, label="q from the bottom plate")
    ip = int(np.argmax(np.where(sg >= 0, q, -np.inf)))
    axq.plot([e1[ip]], [q[ip]], "v", color="k", markersize=6, label=f"peak {q[ip]:.0f} kPa")
    axv.plot([e1[ip]], [ev[ip]], "v", color="k", markersize=6)
    loops = [a - 1 for _, a, b in _segments(sg) if a > 0 and e1[min(b, len(sg) - 1)] < e1[a - 1]]
    for n, k in enumerate(loops, start=1):  # the last sample before each unloading segment
        for ax, y in ((axq, q[k]), (axv, ev[k])):
            ax.plot([e1[k]], [y], "o", markerfacecolor="none", markeredgecolor="tab:red", markersize=7)
            ax.annotate(f"loop {n}", (e1[k], y), textcoords="offset points", xytext=(4, 6), fontsize=8,
                        color="tab:red")
    return _finish_stress_strain(fig, axq, axv, title, out)


def compare_stress_strain(histories: Mapping[str, Any], *, out: str | Path | None = None,
                          title: str | None = None) -> Figure:
    """Several runs on one figure: q from the top plate (solid) and, where recorded, from the
    bottom plate (dashed), and eps_v (%), against eps1 (%), shear part only, one colour per run.
    `histories` maps a label to anything ``history_columns`` takes (a ``Run``, a ``BiaxialTest``,
    its history, a dict of columns), e.g. {"deformable": load_run(A), "rigid": load_run(B)}."""
    if not histories:
        raise ValueError("compare_stress_strain: no histories given")
    fig, (axq, axv) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 7.0), layout="constrained")
    for n, (label, history) in enumerate(histories.items()):
        h = history_columns(history)
        shear = np.asarray(h["segment"]) >= 0
        if not shear.any():
            raise ValueError(f"compare_stress_strain: {label}: the history has no shear part (segment >= 0)")
        color = f"C{n % 10}"
        e1 = 100.0 * np.asarray(h["eps1"])[shear]
        q = np.asarray(h["q_Pa"])[shear] / 1e3
        axq.plot(e1, q, color=color, linewidth=1.1, label=f"{label} (peak {q.max():.0f} kPa)")
        qb = bottom_plate_q(h)[shear] / 1e3
        if np.isfinite(qb).any():
            axq.plot(e1, qb, "--", color=color, linewidth=0.8, label=f"{label}, bottom plate")
        axv.plot(e1, 100.0 * np.asarray(h["eps_v"])[shear], color=color, linewidth=1.1, label=label)
    return _finish_stress_strain(fig, axq, axv, title, out)


# --- porosity map -----------------------------------------------------------------------------

def porosity_map(snapshot: Any, *, options: Any = None, ax: Any = None, out: str | Path | None = None,
                 title: str | None = None, vmax: float | None = None) -> Figure:
    """The Voronoi (or power) cells of the particle centroids clipped to the box, coloured by
    the local porosity ``n_i = 1 - A_i / |V_i|``, the particles outlined on top. The title gives
    the global porosity of the box."""
    s = _snapshot(snapshot)
    vp = an.voronoi_porosity(s, options if options is not None else an.VoronoiOptions())
    fig, ax = _new_axes(ax, (5.2, 7.6))
    cb_ = np.asarray(vp.cell_begin)
    cells = [vp.cell_xy[cb_[i]:cb_[i + 1]] * MM for i in range(len(cb_) - 1) if cb_[i + 1] > cb_[i]]
    n = np.asarray(vp.porosity)[np.diff(cb_) > 0]
    coll = PolyCollection(cells, array=n, cmap="magma_r", edgecolors="w", linewidths=0.5)
    coll.set_clim(0.0, vmax if vmax is not None else max(0.05, float(np.nanmax(n)) if len(n) else 1.0))
    ax.add_collection(coll)
    ax.add_collection(PolyCollection(_polygons_mm(s), facecolors="none", edgecolors="k", linewidths=0.4))
    cb = fig.colorbar(coll, ax=ax, shrink=0.6)
    cb.set_label("local porosity n_i = 1 - A_i / |V_i| (-)")
    kind = "power" if vp.weighted else "Voronoi"
    _specimen_axes(ax, s, title or f"{kind} cells: porosity n = {vp.global_porosity:.3f} (e = {vp.global_void_ratio:.3f})")
    return _finish(fig, out)


# --- packing (Figure 6 kind) -------------------------------------------------------------------

def packing_histograms(states: Mapping[str, Any] | Iterable[tuple[str, Any]], *, bins: int = 36,
                       out: str | Path | None = None, title: str | None = None) -> Figure:
    """For each labelled state (e.g. {"after consolidation": s0, "at peak": s1, "at residual":
    s2}): top, a rose diagram of the centre-line orientations of the touching particle pairs
    (deg from the horizontal, each line drawn both ways; a triangular lattice with horizontal
    rows gives spokes at 0, 60 and 120 deg, the paper's 45 deg square at 45 and 135 deg);
    bottom, the histogram of the gaps between adjacent centre lines around each particle
    (deg, 0-360; 60 triangular, 90 square, 120 / 180 where a neighbour is missing, more at a
    plate, where the plate's side has no particle neighbour), with the shares
    of the particle classes. The states share the roses' radial scale and the histograms' count
    axis, so that they compare by eye."""
    items = list(states.items()) if isinstance(states, Mapping) else list(states)
    if not items:
        raise ValueError("packing_histograms: no states given")
    n = len(items)
    fig = plt.figure(figsize=(3.4 * n, 6.6), layout="constrained")
    roses, gap_axes = [], []
    for col, (label, snap) in enumerate(items):
        s = _snapshot(snap)
        bv = an.branch_vectors(s)
        hist = an.orientation_histogram(bv, bins)
        edges_rad = np.asarray(hist.edges_rad)
        width_rad = np.diff(edges_rad)
        ax = fig.add_subplot(2, n, col + 1, projection="polar")
        for shift in (0.0, math.pi):
            ax.bar(edges_rad[:-1] + shift, hist.counts, width=width_rad, align="edge", color="tab:blue", edgecolor="k",
                   linewidth=0.4)
        ax.set_xticks(np.radians([0, 45, 60, 90, 120, 135, 180, 225, 240, 270, 300, 315]))
        ax.tick_params(axis="x", labelsize=6)
        ax.tick_params(axis="y", labelsize=6)
        ax.set_xlabel("centre-line orientation (deg from horizontal);\nradius: touching pairs per "
                      f"{180 / bins:.0f} deg", fontsize=7)
        ax.set_title(f"{label}: {len(bv)} pairs", fontsize=9)
        roses.append((ax, float(np.max(hist.counts)) if len(hist.counts) else 0.0))
        pa = an.packing_angles(s)
        summ = an.summarize(pa)
        gaps_deg = np.degrees(np.asarray(pa.gaps_rad))
        ax = fig.add_subplot(2, n, n + col + 1)
        ax.hist(gaps_deg, bins=np.arange(-2.5, 365.0, 5.0), color="tab:green", edgecolor="k", linewidth=0.4)
        ax.axvline(60, color="0.3", linestyle=":", linewidth=0.8, label="60 deg triangular")
        ax.axvline(90, color="0.3", linestyle="--", linewidth=0.8, label="90 deg square")
        ax.set_xlim(0, 360)
        ax.set_xticks([0, 60, 90, 120, 180, 240, 300, 360])
        ax.tick_params(axis="x", labelsize=7)
        ax.set_xlabel("gap between adjacent centre lines (deg)", fontsize=8)
        ax.set_ylabel("gaps (count)", fontsize=8)
        ax.legend(fontsize=6, loc="upper right")
        ax.set_title(f"triangular {100 * summ.fraction_triangular:.0f} %, square {100 * summ.fraction_square:.0f} %, "
                     f"other {100 * summ.fraction_other:.0f} %", fontsize=8)
        gap_axes.append(ax)
    # One scale for the states, so that they compare: the roses' radius, the histograms' counts.
    rmax = max(1.0, max(r for _, r in roses))
    for ax, _ in roses:
        ax.set_rmax(1.05 * rmax)
    top = max(ax.get_ylim()[1] for ax in gap_axes)
    for ax in gap_axes:
        ax.set_ylim(0, top)
    if title:
        fig.suptitle(title, fontsize=10)
    return _finish(fig, out)


# --- shear band over strain windows -------------------------------------------------------------

def shear_band_evolution(eps1: Sequence[float], inclination_deg: Sequence[float], thickness_m: Sequence[float], *,
                         std_error_deg: Sequence[float] | None = None, theory_deg: Mapping[str, float] | None = None,
                         paper_deg: float | None = 52.0, significant: Sequence[bool] | None = None,
                         out: str | Path | None = None, title: str | None = None) -> Figure:
    """Band inclination to the horizontal (deg, top; error bars = the fit's standard error) and
    thickness (mm, bottom) against the axial strain at the middle of each window (%), with
    the classical predictions (``theory_deg``: label -> angle) and the paper's 52 deg. With
    ``significant`` (one bool per window), the windows without a significant band are drawn
    as hollow grey markers ("no localisation": the fitted candidate only)."""
    e = 100.0 * np.asarray(eps1, dtype=float)
    inc = np.asarray(inclination_deg, dtype=float)
    t = np.asarray(thickness_m, dtype=float) * MM
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0), layout="constrained")
    err = None if std_error_deg is None else np.nan_to_num(np.asarray(std_error_deg, dtype=float))
    sig = np.ones(len(e), dtype=bool) if significant is None else np.asarray(significant, dtype=bool)
    if significant is not None and (~sig).any():
        ax1.plot(e[~sig], inc[~sig], "o", color="0.6", markerfacecolor="none", markersize=4,
                 label="no localisation (candidate)")
        ax2.plot(e[~sig], t[~sig], "s", color="0.6", markerfacecolor="none", markersize=4)
    inc_s, t_s = np.where(sig, inc, np.nan), np.where(sig, t, np.nan)
    ax1.errorbar(e, inc_s, yerr=err, fmt="o-", color="tab:red", markersize=4, capsize=2,
                 label="significant band" if significant is not None else "detected band")
    styles = iter(["--", "-.", ":", (0, (5, 1))])
    for label, val in (theory_deg or {}).items():
        ax1.axhline(val, color="0.35", linestyle=next(styles, "--"), linewidth=0.9, label=f"{label}: {val:.1f} deg")
    if paper_deg is not None:
        ax1.axhline(paper_deg, color="tab:purple", linewidth=0.9, label=f"paper: {paper_deg:.0f} deg")
    ax1.set_ylabel("band inclination to horizontal (deg)")
    ax1.set_ylim(0, 90)
    ax1.legend(fontsize=7, loc="lower right")
    ax2.plot(e, t_s, "s-", color="tab:blue", markersize=4)
    ax2.set_ylabel("band thickness (mm)")
    ax2.set_xlabel("axial strain eps1 at the middle of the window (%)")
    ax2.set_ylim(bottom=0)
    for ax in (ax1, ax2):
        ax.grid(True, linewidth=0.3)
    ax1.set_title(title or "Shear band over strain windows", fontsize=9)
    return _finish(fig, out)


def close(fig: Figure) -> None:
    """Frees a figure (pyplot keeps every figure it made until closed)."""
    plt.close(fig)


__all__ = [
    "close",
    "configuration",
    "draw_shear_bands",
    "local_strain_field",
    "packing_histograms",
    "porosity_map",
    "rotation_field",
    "scene_configuration",
    "shear_band_evolution",
    "stress_strain",
]
