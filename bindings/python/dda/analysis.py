# SPDX-License-Identifier: MIT
"""Micro-mechanics analysis of DDA snapshots: the C++ library ``dda::analysis``
(``analysis/include/dda/analysis/*.h``) through ``dda._core.analysis``, plus helpers that
build a ``Snapshot`` from a live biaxial test or a saved frame.

Every function reads a ``Snapshot`` (or plain arrays) and returns numpy arrays or small
result objects whose array attributes are read-only views of the result's own memory.
Angles in radians, their names (and those of the functions that return one) ending in ``_rad``;
SI units (m, N per metre of thickness, Pa).

    >>> import dda
    >>> run = dda.load_run("runs/biaxial_sand")
    >>> s0, s1 = run.snapshot(0), run.snapshot(-1)
    >>> dda.analysis.voronoi_porosity(s1).global_porosity
    >>> strain = dda.analysis.local_strain(s0, s1)
    >>> band = dda.analysis.detect_shear_bands(s1.centroid, strain.deviatoric).bands[0]
    >>> math.degrees(dda.analysis.inclination_to_minor_axis_rad(band.angle_rad))

Built only when the extension was built with DDA_BUILD_ANALYSIS=ON (pyproject.toml does).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import _core

try:
    _an = _core.analysis
except AttributeError as e:  # pragma: no cover - a build without the analysis library
    raise ImportError("dda.analysis: the extension was built without the analysis library "
                      "(DDA_BUILD_ANALYSIS=OFF)") from e

Adjacency = _an.Adjacency
BandTheory = _an.BandTheory
BranchVectors = _an.BranchVectors
CellWeighting = _an.CellWeighting
Coordination = _an.Coordination
CoordinationOptions = _an.CoordinationOptions
DilatancyFit = _an.DilatancyFit
FabricTensor = _an.FabricTensor
ForceBalanceMode = _an.ForceBalanceMode
ForceBalanceRow = _an.ForceBalanceRow
Frame = _an.Frame
LocalStrain = _an.LocalStrain
LocalStrainOptions = _an.LocalStrainOptions
OrientationHistogram = _an.OrientationHistogram
PackingAngleOptions = _an.PackingAngleOptions
PackingAngles = _an.PackingAngles
PackingClass = _an.PackingClass
PackingSummary = _an.PackingSummary
PeakFriction = _an.PeakFriction
RotationStatistics = _an.RotationStatistics
RoweCheck = _an.RoweCheck
ShearBand = _an.ShearBand
ShearBandOptions = _an.ShearBandOptions
ShearBandResult = _an.ShearBandResult
Snapshot = _an.Snapshot
ThresholdRule = _an.ThresholdRule
VoronoiOptions = _an.VoronoiOptions
VoronoiPorosity = _an.VoronoiPorosity
area_equivalent_radii = _an.area_equivalent_radii
band_indicator = _an.band_indicator
band_theory_angles = _an.band_theory_angles
branch_vectors = _an.branch_vectors
contact_force = _an.contact_force
coordination = _an.coordination
critical_load_ratio = _an.critical_load_ratio
delaunay_neighbours = _an.delaunay_neighbours
detect_shear_bands = _an.detect_shear_bands
dilatancy_angle_from_slope_rad = _an.dilatancy_angle_from_slope_rad
dilatancy_fit = _an.dilatancy_fit
fabric_tensor = _an.fabric_tensor
friction_angle_from_deviator_rad = _an.friction_angle_from_deviator_rad
friction_angle_rad = _an.friction_angle_rad
inclination_to_minor_axis_rad = _an.inclination_to_minor_axis_rad
list_frames = _an.list_frames
loading_packing_angle_rad = _an.loading_packing_angle_rad
local_strain = _an.local_strain
orientation_histogram = _an.orientation_histogram
packing_angles = _an.packing_angles
paper_force_balance_table = _an.paper_force_balance_table
particle_area = _an.particle_area
particle_areas = _an.particle_areas
peak_friction_angle = _an.peak_friction_angle
percentile = _an.percentile
porosity_from_void_ratio = _an.porosity_from_void_ratio
power_neighbours = _an.power_neighbours
read_frame = _an.read_frame
read_history = _an.read_history
regular_polygon_snapshot = _an.regular_polygon_snapshot
rotation_increments_rad = _an.rotation_increments_rad
rotation_statistics = _an.rotation_statistics
rowe_check = _an.rowe_check
rowe_stress_ratio = _an.rowe_stress_ratio
summarize = _an.summarize
validate = _an.validate
void_ratio_from_porosity = _an.void_ratio_from_porosity
voronoi_porosity = _an.voronoi_porosity
convex_hull_domain = _an.convex_hull_domain
wall_bottom: int = _an.wall_bottom
wall_top: int = _an.wall_top
wall_left: int = _an.wall_left
wall_right: int = _an.wall_right


def _plate_box(world: Any, test: Any) -> tuple[float, float, float, float]:
    """The plates' inner faces (m), as frame_json writes them."""
    left = world.block_vertices(test.left_plate)
    right = world.block_vertices(test.right_plate)
    bottom = world.block_vertices(test.bottom_plate)
    top = world.block_vertices(test.top_plate)
    return (float(left[:, 0].max()), float(right[:, 0].min()), float(bottom[:, 1].max()), float(top[:, 1].min()))


def _scene_split(w: Any) -> dict[str, Any]:
    """A World's blocks split into particles and walls (dda.runs.split_scene), with the
    particles' centroids and rotations: what its Snapshot and its drawing need."""
    from .runs import split_scene

    models, masks = w.block_models, w.prescribed_masks
    wall = np.array([m == _core.BlockModel.Fixed or k != 0 for m, k in zip(models, masks)], dtype=bool)
    if wall.all():
        raise ValueError("snapshot_from_world: every block is fixed or prescribed; no particle to analyse")
    split = split_scene(np.asarray(w.vertex_begin), np.asarray(w.vertices), wall, w.contact_arrays())
    free = split["particle_blocks"]
    split["centroid"], split["rotation_rad"] = np.asarray(w.centroids)[free], np.asarray(w.rotations_rad)[free]
    return split


def _scene_snapshot(split: dict[str, Any]) -> Snapshot:
    """The Snapshot of a World split by _scene_split: its free blocks as the particles, its fixed
    and prescribed blocks as the walls -1, -2, ... in block order, the particles' bounding box as
    the box (as ``dda analyze`` reads a ``dda run`` frame)."""
    xy = split["xy"]
    box = (float(xy[:, 0].min()), float(xy[:, 0].max()), float(xy[:, 1].min()), float(xy[:, 1].max()))
    return Snapshot(xy, split["vertex_begin"], split["centroid"], split["rotation_rad"], box, split["contacts"],
                    wall_count=len(split["wall_blocks"]))


def snapshot_from_world(test: Any) -> Snapshot:
    """The Snapshot of a live ``BiaxialTest`` or of any ``World`` now, a copy that does not
    follow later steps.

    A ``BiaxialTest``: its particles (vertices, centroids, cumulative rotations), contacts
    (plates coded -1 bottom, -2 top, -3 left, -4 right, the particle always first with the
    normal pointing from b to a, as in a saved frame) and the plates' inner faces as the box.

    A ``World`` of any scene: its free blocks are the particles, its fixed blocks and those with
    a prescribed motion the walls -1, -2, ... (in block order; ``wall_count`` of them), the box
    the particles' bounding box. Voronoi porosity over the particles' own outline:
    ``voronoi_porosity(s, VoronoiOptions(domain=convex_hull_domain(s)))``."""
    if isinstance(test, _core.World):
        return _scene_snapshot(_scene_split(test))
    if not isinstance(test, _core.BiaxialTest):
        raise TypeError(f"snapshot_from_world: expected a BiaxialTest or a World, got {type(test).__name__}")
    w = test.world
    n = test.particles
    vb = np.array(w.vertex_begin[: n + 1])
    xy = np.array(w.vertices[: vb[-1]])
    c = w.contact_arrays()
    a, b = c["a"].astype(np.int64), c["b"].astype(np.int64)
    normal, shear = c["normal"].copy(), c["shear_force"]
    swap = a >= n  # a plate first: store the particle first and flip the normal
    a[swap], b[swap] = b[swap], a[swap].copy()
    normal[swap] *= -1.0

    def code(k: np.ndarray) -> np.ndarray:
        return np.where(k < n, k, -(k - n + 1))

    contacts = {
        "a": code(a).astype(np.int32),
        "b": code(b).astype(np.int32),
        "state": c["state"].astype(np.int32),
        "normal_force": c["normal_force"],
        "shear_force": shear,
        "point": c["point"],
        "normal": normal,
    }
    return Snapshot(xy, vb, np.array(w.centroids[:n]), np.array(w.rotations_rad[:n]), _plate_box(w, test), contacts)


def snapshot_from_frame(frame: Any) -> Snapshot:
    """The Snapshot of a saved frame: a ``dda.FrameData`` (``Run.frame(i)``), a frame file path,
    or the parsed JSON dict of one."""
    from .runs import FrameData, read_frame as _read

    if isinstance(frame, FrameData):
        return frame.snapshot()
    if isinstance(frame, dict):
        return FrameData(frame).snapshot()
    return _read(frame).snapshot()


def closed(snapshot: Snapshot) -> np.ndarray:
    """(M,) bool: the contacts that transmit force (state != 0 and normal_force > 0)."""
    c = snapshot.contacts
    return (c["state"] != 0) & (c["normal_force"] > 0)


__all__ = sorted(n for n in dir() if not n.startswith("_") and n not in {"annotations", "np", "Any"})
