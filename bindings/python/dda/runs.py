# SPDX-License-Identifier: MIT
"""Saved runs: ``dda.load_run(path)`` reads a run folder (the format of ``dda/run_output.h``,
written by ``examples/biaxial_sand`` and ``python -m dda.biaxial``) in pure Python:

    history.csv                 one row per step -> Run.history, a dict of numpy arrays
    summary.json                figures of the run -> Run.summary (dict; None when absent)
    frames/frame_NNNNNN.json    periodic snapshots -> Run.frames (step numbers), Run.frame(i)

Frames are read when first asked for (and kept). ``Run.frame(i)`` gives a ``FrameData`` with
numpy arrays; ``Run.snapshot(i)`` the analysis ``Snapshot`` of it.

History columns keep the file's names, units in the name, and ``BiaxialTest.history`` and
``BiaxialSample`` use the same names: step, segment, sigma1_Pa,
sigma3_Pa, q_Pa, eps1, eps3, eps_v, width_m, height_m, porosity, contacts, open, sliding,
locked, open_close_iterations, attempts, converged, max_penetration_m, penalty,
sigma1_bottom_Pa (the bottom plate's sigma1; absent from runs written before it), friction_solves
and friction_settled (the friction settling, Settings.friction_settle_limit; absent from runs written
before it), step_seconds.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import _core

_INT_COLUMNS = {"step", "segment", "contacts", "open", "sliding", "locked", "open_close_iterations", "attempts",
                "friction_solves"}
_FRAME_NAME = re.compile(r"^frame_(\d+)\.json$")


def history_columns(history: Any) -> dict[str, np.ndarray]:
    """The history as a dict of arrays by column name (q_Pa, eps1, ...: history.csv's names, which
    are also ``BiaxialSample``'s and ``BiaxialTest.history``'s), from a ``Run``, a ``BiaxialTest``,
    ``BiaxialTest.history`` (structured array) or a dict of columns."""
    if isinstance(history, Run):
        return history.history
    if isinstance(history, _core.BiaxialTest):
        history = history.history
    if isinstance(history, np.ndarray):
        if history.dtype.names is None:
            raise ValueError("history: expected a structured array (BiaxialTest.history)")
        return {n: np.asarray(history[n]) for n in history.dtype.names}
    if isinstance(history, Mapping):
        out = {k: np.asarray(v) for k, v in history.items()}
        missing = [c for c in ("segment", "q_Pa", "eps1", "eps_v") if c not in out]
        if missing:
            raise ValueError(f"history: missing column(s) {', '.join(missing)}")
        return out
    raise TypeError(f"history: expected a Run, BiaxialTest, structured array or dict, got {type(history).__name__}")


def bottom_plate_q(history: Any) -> np.ndarray:
    """q read at the bottom plate, sigma1_bottom - sigma3 (Pa), one value per row of the history
    (anything ``history_columns`` takes); NaN where the bottom plate's sigma1 was not recorded (all
    NaN when the history has no such column). Short of the top plate's q by the side plates'
    friction and the grains' inertia term."""
    h = history_columns(history)
    if "sigma1_bottom_Pa" not in h:
        return np.full(len(h["q_Pa"]), np.nan)
    return np.asarray(h["sigma1_bottom_Pa"], dtype=float) - np.asarray(h["sigma3_Pa"], dtype=float)


def history_to_samples(history: Any) -> np.ndarray:
    """The history as a structured array of ``BiaxialSample.dtype`` (as ``BiaxialTest.history``),
    e.g. for ``dda.summarize`` on a saved run. Columns absent from the input are zero, but
    sigma1_bottom_Pa, which is NaN (not recorded), and friction_settled, which is True (no settling
    was asked of those runs)."""
    cols = history_columns(history)
    n = len(next(iter(cols.values()))) if cols else 0
    out = np.zeros(n, dtype=_core.BiaxialSample.dtype)
    out["sigma1_bottom_Pa"] = np.nan
    out["friction_settled"] = True
    for name in out.dtype.names:
        if name in cols:
            if len(cols[name]) != n:
                raise ValueError(f"history: column {name} has {len(cols[name])} rows, expected {n}")
            out[name] = cols[name]
    return out


def read_history(path: str | Path) -> dict[str, np.ndarray]:
    """history.csv as a dict of numpy arrays by column name; integer columns as int64 and
    ``converged`` and ``friction_settled`` as bool. FileNotFoundError / ValueError naming the file and row."""
    path = Path(path)
    with path.open() as f:
        header = f.readline().strip()
        if not header:
            raise ValueError(f"{path}: empty (no header line)")
        names = header.split(",")
        rows = []
        for lineno, line in enumerate(f, start=2):
            line = line.strip()
            if not line:
                continue
            cells = line.split(",")
            if len(cells) != len(names):
                raise ValueError(f"{path}: row {lineno} has {len(cells)} cells, the header {len(names)}")
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                raise ValueError(f"{path}: row {lineno}: not a number") from None
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    out: dict[str, np.ndarray] = {}
    for k, name in enumerate(names):
        col = data[:, k]
        if name in _INT_COLUMNS:
            out[name] = col.astype(np.int64)
        elif name in ("converged", "friction_settled"):
            out[name] = col != 0
        else:
            out[name] = col.copy()
    return out


def _array(obj: Mapping[str, Any], key: str, where: str, dtype: Any = float) -> np.ndarray:
    if key not in obj or not isinstance(obj[key], list):
        raise ValueError(f"{where}: missing array \"{key}\"")
    try:
        return np.asarray(obj[key], dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: array \"{key}\" is not numeric") from None


def split_scene(vertex_begin: np.ndarray, xy: np.ndarray, wall: np.ndarray,
                contacts: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """Any scene's blocks as an analysis reads them, from its block arrays (vertex_begin (N+1,),
    xy (V, 2) m, wall (N,) bool: fixed or prescribed) and its contacts (a, b block indices;
    state, normal_force, shear_force, point, normal): the free blocks become the particles, the
    walls are coded -1, -2, ... in block order, a contact with a wall first is stored particle
    first with its normal flipped (from b to a), and contacts between two walls are left out.
    Returns particle_blocks, wall_blocks, wall_polygons (their outlines, m), the particles' xy and
    vertex_begin (int32), and the coded contacts. ``dda run`` frames (FrameData) and live Worlds
    (dda.analysis.snapshot_from_world) both go through it, as C++ read_frame does."""
    vb = np.asarray(vertex_begin, dtype=np.int64)
    free, walls = np.flatnonzero(~wall), np.flatnonzero(wall)
    code = np.empty(len(wall), dtype=np.int64)
    code[free] = np.arange(len(free))
    code[walls] = -np.arange(1, len(walls) + 1)
    a, b = code[np.asarray(contacts["a"], dtype=np.int64)], code[np.asarray(contacts["b"], dtype=np.int64)]
    keep = (a >= 0) | (b >= 0)  # a contact between two walls is no particle's
    normal = np.asarray(contacts["normal"], dtype=float).reshape(-1, 2).copy()
    swap = a < 0  # a wall first: the particle first, the normal flipped (from b to a)
    a[swap], b[swap] = b[swap], a[swap].copy()
    normal[swap] *= -1.0
    coded = {"a": a[keep].astype(np.int32), "b": b[keep].astype(np.int32),
             "state": np.asarray(contacts["state"]).astype(np.int32)[keep],
             "normal_force": np.asarray(contacts["normal_force"], dtype=float)[keep],
             "shear_force": np.asarray(contacts["shear_force"], dtype=float)[keep],
             "point": np.asarray(contacts["point"], dtype=float).reshape(-1, 2)[keep], "normal": normal[keep]}
    return {"particle_blocks": free, "wall_blocks": walls,
            "wall_polygons": [xy[vb[i]:vb[i + 1]] for i in walls],
            "xy": np.concatenate([xy[vb[i]:vb[i + 1]] for i in free]),
            "vertex_begin": np.concatenate([[0], np.cumsum(vb[free + 1] - vb[free])]).astype(np.int32),
            "contacts": coded}


def _rotation_key(blocks: Mapping[str, Any]) -> str:
    """The rotations' key: rotation_rad, or rotation in frames written before the angles carried
    their unit in the name."""
    return "rotation" if "rotation_rad" not in blocks and "rotation" in blocks else "rotation_rad"


class FrameData:
    """One frame of a run as numpy arrays (SI units; rotations in rad).

    step, eps1, q (Pa), sigma1, sigma3 (Pa); box (4,) = xmin, xmax, ymin, ymax of the plates'
    inner faces (m), width and height their distances (m); vertex_begin (N+1,) int32; xy (V, 2)
    (m); centroid (N, 2) (m); rotation_rad (N,) cumulative (rad); stress (N, 3) sigma_x, sigma_y, tau_xy (Pa, tension +); contacts: dict
    of a, b (particle; plates -1 bottom, -2 top, -3 left, -4 right), state (0 open, 1 sliding,
    2 locked), normal_force, shear_force (N/m), point (M, 2) (m), normal (M, 2) (unit vectors).
    wall_polygons: the walls' (fixed and prescribed blocks') vertex arrays (m), of a scene frame.

    A frame of any other scene (``dda run``: "blocks" instead of "particles") reads as
    ``dda analyze`` reads it: its free blocks are the particles, its fixed and prescribed
    blocks the walls -1, -2, ... (``wall_blocks`` their block indices, ``particle_blocks`` the
    particles'), the box the particles' bounding box; ``biaxial`` is False, ``time_s`` set, and
    eps1, q, sigma1, sigma3 are NaN.
    """

    def __init__(self, data: Mapping[str, Any], path: str | Path = "<frame>") -> None:
        where = str(path)
        self.path = Path(path)
        self.biaxial = "blocks" not in data
        self.wall_count = 4
        self.time_s = math.nan
        self.particle_blocks = self.wall_blocks = np.zeros(0, dtype=np.int64)
        self.wall_polygons: list[np.ndarray] = []
        self._snapshot: Any = None
        if not self.biaxial:
            self._read_scene_frame(data, where)
            return
        for key in ("step", "eps1", "q", "box", "particles", "contacts"):
            if key not in data:
                raise ValueError(f"{where}: missing field \"{key}\"")
        self.step = int(data["step"])
        self.eps1 = float(data["eps1"])
        self.q = float(data["q"])
        self.sigma1 = float(data.get("sigma1", 0.0))
        self.sigma3 = float(data.get("sigma3", 0.0))
        self.box = np.asarray(data["box"], dtype=float)
        if self.box.shape != (4,):
            raise ValueError(f"{where}: \"box\" must have 4 numbers")
        p, c = data["particles"], data["contacts"]
        if not isinstance(p, Mapping) or not isinstance(c, Mapping):
            raise ValueError(f"{where}: \"particles\" and \"contacts\" must be objects")
        wp, wc = f"{where}: particles", f"{where}: contacts"
        self.vertex_begin = _array(p, "vertex_begin", wp, np.int32)
        self.xy = _array(p, "xy", wp).reshape(-1, 2)
        self.centroid = _array(p, "centroid", wp).reshape(-1, 2)
        self.rotation_rad = _array(p, _rotation_key(p), wp)
        self.stress = _array(p, "stress", wp).reshape(-1, 3)
        n = len(self.vertex_begin) - 1
        if n < 0 or len(self.centroid) != n or len(self.rotation_rad) != n or len(self.stress) != n:
            raise ValueError(f"{wp}: arrays of different lengths ({n} particles by vertex_begin)")
        self.contacts = {
            "a": _array(c, "a", wc, np.int32),
            "b": _array(c, "b", wc, np.int32),
            "state": _array(c, "state", wc, np.int32),
            "normal_force": _array(c, "normal_force", wc),
            "shear_force": _array(c, "shear_force", wc),
            "point": _array(c, "point", wc).reshape(-1, 2),
            "normal": _array(c, "normal", wc).reshape(-1, 2),
        }
        m = len(self.contacts["a"])
        if any(len(v) != m for v in self.contacts.values()):
            raise ValueError(f"{wc}: arrays of different lengths")

    def _read_scene_frame(self, data: Mapping[str, Any], where: str) -> None:
        for key in ("step", "time_s", "blocks", "contacts"):
            if key not in data:
                raise ValueError(f"{where}: missing field \"{key}\"")
        self.step, self.time_s = int(data["step"]), float(data["time_s"])
        self.eps1 = self.q = self.sigma1 = self.sigma3 = math.nan
        p, c = data["blocks"], data["contacts"]
        if not isinstance(p, Mapping) or not isinstance(c, Mapping):
            raise ValueError(f"{where}: \"blocks\" and \"contacts\" must be objects")
        wp, wc = f"{where}: blocks", f"{where}: contacts"
        vb = _array(p, "vertex_begin", wp, np.int64)
        model = _array(p, "model", wp, np.int64)
        n = len(model)
        prescribed = _array(p, "prescribed", wp, np.int64) if "prescribed" in p else np.zeros(n, dtype=np.int64)
        xy, centroid = _array(p, "xy", wp).reshape(-1, 2), _array(p, "centroid", wp).reshape(-1, 2)
        rotation, stress = _array(p, _rotation_key(p), wp), _array(p, "stress", wp).reshape(-1, 3)
        if (len(vb) != n + 1 or len(centroid) != n or len(rotation) != n or len(stress) != n or len(prescribed) != n
                or vb[0] != 0 or vb[-1] != len(xy) or (np.diff(vb) < 0).any()):
            raise ValueError(f"{wp}: arrays of lengths that do not fit {n} blocks")
        a, b = _array(c, "a", wc, np.int64), _array(c, "b", wc, np.int64)
        if len(a) != len(b) or ((a < 0) | (a >= n) | (b < 0) | (b >= n)).any():
            raise ValueError(f"{wc}: a and b must name blocks in [0, {n}), as many of each")
        contacts = {"a": a, "b": b}
        for key, dtype, shape in (("state", np.int32, (-1,)), ("normal_force", float, (-1,)),
                                  ("shear_force", float, (-1,)), ("point", float, (-1, 2)), ("normal", float, (-1, 2))):
            contacts[key] = _array(c, key, wc, dtype).reshape(shape)
            if len(contacts[key]) != len(a):
                raise ValueError(f"{wc}: arrays of different lengths")
        wall = (model == 2) | (prescribed != 0)
        if wall.all():
            raise ValueError(f"{wp}: no free block (every block is fixed or prescribed)")
        split = split_scene(vb, xy, wall, contacts)
        self.particle_blocks, self.wall_blocks = split["particle_blocks"], split["wall_blocks"]
        self.wall_polygons, self.wall_count = split["wall_polygons"], len(self.wall_blocks)
        self.xy, self.vertex_begin, self.contacts = split["xy"], split["vertex_begin"], split["contacts"]
        free = self.particle_blocks
        self.centroid, self.rotation_rad, self.stress = centroid[free], rotation[free], stress[free]
        self.box = np.array([self.xy[:, 0].min(), self.xy[:, 0].max(), self.xy[:, 1].min(), self.xy[:, 1].max()])

    @property
    def particle_count(self) -> int:
        return len(self.vertex_begin) - 1

    @property
    def width(self) -> float:
        """box[1] - box[0] (m)."""
        return float(self.box[1] - self.box[0])

    @property
    def height(self) -> float:
        """box[3] - box[2] (m)."""
        return float(self.box[3] - self.box[2])

    def polygons(self) -> list[np.ndarray]:
        """The particles as a list of (V_i, 2) vertex arrays (views of xy)."""
        vb = self.vertex_begin
        return [self.xy[vb[i]:vb[i + 1]] for i in range(self.particle_count)]

    def snapshot(self) -> Any:
        """The analysis Snapshot of this frame (built once; validated: ValueError if not valid)."""
        if self._snapshot is None:
            from .analysis import Snapshot

            self._snapshot = Snapshot(self.xy, self.vertex_begin, self.centroid, self.rotation_rad, self.box,
                                      self.contacts, wall_count=self.wall_count)
        return self._snapshot

    def __repr__(self) -> str:
        return (f"FrameData(step={self.step}, eps1={self.eps1:.5g}, q={self.q:.6g}, "
                f"<{self.particle_count} particles, {len(self.contacts['a'])} contacts>)")


def read_frame(path: str | Path) -> FrameData:
    """Reads one frame file; ValueError naming the file and the field that is wrong."""
    path = Path(path)
    try:
        with path.open() as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON: {e}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object")
    return FrameData(data, path)


class Run:
    """A saved run folder: ``history`` (dict of numpy arrays), ``summary`` (dict or None),
    ``frames`` (step numbers, ascending), ``frame(i)`` / ``snapshot(i)`` by index into frames."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.is_dir():
            raise FileNotFoundError(f"run folder {self.path} does not exist")
        hist = self.path / "history.csv"
        if not hist.is_file():
            raise FileNotFoundError(f"{self.path}: no history.csv (not a run folder)")
        self.history: dict[str, np.ndarray] = read_history(hist)
        summary = self.path / "summary.json"
        self.summary: dict[str, Any] | None = json.loads(summary.read_text()) if summary.is_file() else None
        self._frame_paths: list[Path] = []
        frames_dir = self.path / "frames"
        if frames_dir.is_dir():
            found = []
            for p in frames_dir.iterdir():
                m = _FRAME_NAME.match(p.name)
                if m:
                    found.append((int(m.group(1)), p))
            found.sort()
            self._frame_paths = [p for _, p in found]
            self.frames: list[int] = [s for s, _ in found]
        else:
            self.frames = []
        self._cache: dict[int, FrameData] = {}

    def __len__(self) -> int:
        return len(self.history.get("step", ()))

    def _index(self, i: int) -> int:
        n = len(self.frames)
        if not -n <= i < n:
            raise IndexError(f"frame index {i} out of range: the run has {n} frames")
        return i % n

    def frame(self, i: int) -> FrameData:
        """The i-th frame (index into ``frames``; negative counts from the end), read once."""
        k = self._index(i)
        if k not in self._cache:
            self._cache[k] = read_frame(self._frame_paths[k])
        return self._cache[k]

    def snapshot(self, i: int) -> Any:
        """The analysis Snapshot of the i-th frame."""
        return self.frame(i).snapshot()

    def nearest_frame(self, step: int) -> int:
        """Index of the frame whose step is closest to ``step`` (the first of a tie)."""
        if not self.frames:
            raise IndexError(f"{self.path}: the run has no frames")
        d = [abs(s - step) for s in self.frames]
        return int(np.argmin(d))

    def shear_start(self) -> int:
        """Row of the first shear sample (segment >= 0); ValueError if there is none."""
        seg = self.history["segment"]
        rows = np.nonzero(seg >= 0)[0]
        if len(rows) == 0:
            raise ValueError(f"{self.path}: the history has no shear part")
        return int(rows[0])

    def peak_row(self) -> int:
        """Row of the largest q of the shear part."""
        first = self.shear_start()
        q = self.history["q_Pa"]
        return first + int(np.argmax(q[first:]))

    def key_frames(self) -> dict[str, int]:
        """Frame indices after consolidation, at the peak and at residual, chosen as
        examples/analyze_run does: the frames nearest the last consolidation step and the peak
        step, and the last frame."""
        step = self.history["step"]
        first = self.shear_start()
        return {
            "consolidated": self.nearest_frame(int(step[first]) - 1),
            "peak": self.nearest_frame(int(step[self.peak_row()])),
            "residual": len(self.frames) - 1 if self.frames else self.nearest_frame(0),
        }

    def samples(self) -> np.ndarray:
        """The history as a structured array of BiaxialSample.dtype."""
        return history_to_samples(self.history)

    def summarize(self, sigma3: float | None = None) -> Any:
        """dda.summarize of the history (BiaxialSummary); sigma3 (Pa) defaults to the mean
        lateral stress of the shear part. The elastic strain to peak comes from summary.json."""
        if sigma3 is None:
            first = self.shear_start()
            sigma3 = float(np.mean(self.history["sigma3_Pa"][first:]))
        elastic = 0.0
        if self.summary and "elastic_axial_strain_to_peak" in self.summary:
            value = self.summary["elastic_axial_strain_to_peak"]  # null: rigid grains
            elastic = math.nan if value is None else float(value)
        return _core.summarize(self.samples(), sigma3, elastic)

    def __repr__(self) -> str:
        return f"Run('{self.path}', <{len(self)} steps, {len(self.frames)} frames>)"


def load_run(path: str | Path) -> Run:
    """Reads a run folder (history.csv, summary.json, frames/ lazily). FileNotFoundError when
    the folder or its history.csv is missing."""
    return Run(path)

