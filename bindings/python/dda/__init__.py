# SPDX-License-Identifier: MIT
"""libdda: 2-D Discontinuous Deformation Analysis (Shi & Goodman) from Python.

SI units throughout (m, s, kg, Pa, N per metre of thickness); angles in degrees where a
name ends in ``_deg``.

    >>> import numpy as np, dda
    >>> scene = dda.Scene()
    >>> base = scene.add_block(np.array([[-1, -0.2], [2, -0.2], [2, 0], [-1, 0]]),
    ...                        model=dda.BlockModel.Fixed)
    >>> grain = scene.add_block(dda.regular_polygon(11, 0.1, (0.5, 0.1)))
    >>> scene.settings.gravity = (0, -9.81)
    >>> world = dda.World(scene)        # ValueError names the bad block / parameter
    >>> report = world.step()           # dda.SolverError on numerical failure
    >>> world.centroids                 # read-only view of the engine's memory, no copy

The biaxial test of the paper (``BiaxialConfig``, ``BiaxialTest``, ``summarize``, the run
folder writers) is bound from ``dda/biaxial.h``; ``dda.load_run(path)`` reads a saved run.
Submodules: ``dda.analysis`` (micro-mechanics), ``dda.plot`` (matplotlib figures),
``dda.vtk`` (ParaView export through meshio), and the scripts ``python -m dda.biaxial``
and ``python -m dda.shear_zone RUN``.

The extension module is ``dda._core``; everything public in it is re-exported here.
"""
from __future__ import annotations

from . import _core
from ._core import (
    AnalysisMode,
    RunRequest,
    TimeTable,
    AnchoredPoint,
    AnchoredPointList,
    BiaxialConfig,
    BiaxialLoop,
    BiaxialPeak,
    BiaxialSample,
    COLLAPSE_COMPACTION,
    COLLAPSE_RATE,
    COLLAPSE_WINDOW,
    ELASTIC_UNLOADING_R2,
    PeakTracker,
    SpecimenPerturbation,
    BOTTOM_OVER_TOP_WARNING,
    UNEVEN_COMPACTION,
    COMPACTION_PLATEAU_STEPS,
    COMPACTION_PLATEAU_POROSITY,
    BiaxialSummary,
    BiaxialTest,
    BlockModel,
    BlockSpec,
    CellPorosity,
    CompactionResult,
    BlockSpecList,
    Contact,
    ContactKind,
    ContactState,
    Dof,
    ElasticModel,
    JointProperties,
    JointRule,
    JointRuleList,
    FillOrdering,
    LinearSolverKind,
    Material,
    MaterialList,
    PointLoad,
    PointLoadList,
    PolygonMoments,
    ProtocolKind,
    ProtocolSegment,
    RandomSpecimenSpec,
    Scene,
    Settings,
    SolverDiagnostics,
    SolverError,
    Specimen,
    SpecimenLayout,
    StageTimes,
    StepCut,
    StepReport,
    World,
    biaxial_scene,
    blas_description,
    cell_porosity,
    compact_specimen,
    default_protocol,
    frame_json,
    history_csv_header,
    history_csv_row,
    layout_filling,
    load_protocol,
    mean_particle_axial_strain,
    paper_specimen,
    parse_protocol,
    polygon_moments,
    random_specimen,
    regular_polygon,
    signed_area,
    summarize,
    summary_json,
    paper_comparison,
    HistoryWriter,
    RunFolderLock,
    prepare_fresh_run_folder,
    resolved_layout,
    ensemble_json,
    ensemble_members_csv,
    validate_polygon,
    write_file_atomic,
    SCENE_FORMAT_VERSION,
    SETTINGS,
    cli_main,
    export_scene_vtk,
    load_biaxial_checkpoint,
    load_checkpoint,
    load_scene,
    save_biaxial_checkpoint,
    save_checkpoint,
    save_scene,
    scene_from_json,
    scene_to_json,
)
from . import _fields, scenes
from ._run import consolidate as _consolidate, dof_mask, run, run_protocol as _run_protocol, world_run as _world_run
from .runs import FrameData, Run, bottom_plate_q, history_columns, history_to_samples, load_run, read_frame

_LAZY = ("analysis", "plot", "vtk")


def __getattr__(name: str):  # dda.plot / dda.vtk / dda.analysis without importing them first
    if name in _LAZY:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'dda' has no attribute {name!r}")

__version__: str = _core.__version__

_fields.install()  # value types print their fields and pickle (Dask ships them)
World.run = _world_run  # World.run(steps=... | until=..., observer=..., progress=...)
BiaxialTest.consolidate = _consolidate  # (observer=None, *, progress=False): a tqdm bar when asked
BiaxialTest.run_protocol = _run_protocol

__all__ = [
    "RunRequest",
    "TimeTable",
    "SCENE_FORMAT_VERSION",
    "SETTINGS",
    "cli_main",
    "export_scene_vtk",
    "load_biaxial_checkpoint",
    "load_checkpoint",
    "load_scene",
    "save_biaxial_checkpoint",
    "save_checkpoint",
    "save_scene",
    "scene_from_json",
    "scene_to_json",
    "AnalysisMode",
    "analysis",
    "AnchoredPoint",
    "AnchoredPointList",
    "BiaxialConfig",
    "BiaxialLoop",
    "BiaxialSample",
    "BOTTOM_OVER_TOP_WARNING",
    "UNEVEN_COMPACTION",
    "COMPACTION_PLATEAU_STEPS",
    "COMPACTION_PLATEAU_POROSITY",
    "BiaxialSummary",
    "BiaxialTest",
    "BlockModel",
    "BlockSpec",
    "BlockSpecList",
    "CellPorosity",
    "CompactionResult",
    "Contact",
    "ContactKind",
    "ContactState",
    "Dof",
    "ElasticModel",
    "FrameData",
    "JointProperties",
    "JointRule",
    "JointRuleList",
    "FillOrdering",
    "LinearSolverKind",
    "Material",
    "MaterialList",
    "PointLoad",
    "PointLoadList",
    "PolygonMoments",
    "ProtocolKind",
    "ProtocolSegment",
    "RandomSpecimenSpec",
    "Run",
    "Scene",
    "Settings",
    "SolverDiagnostics",
    "SolverError",
    "Specimen",
    "SpecimenLayout",
    "StageTimes",
    "StepCut",
    "StepReport",
    "World",
    "biaxial_scene",
    "blas_description",
    "cell_porosity",
    "compact_specimen",
    "default_protocol",
    "dof_mask",
    "frame_json",
    "bottom_plate_q",
    "history_columns",
    "history_csv_header",
    "history_csv_row",
    "history_to_samples",
    "layout_filling",
    "load_protocol",
    "load_run",
    "mean_particle_axial_strain",
    "paper_specimen",
    "parse_protocol",
    "polygon_moments",
    "random_specimen",
    "read_frame",
    "regular_polygon",
    "run",
    "scenes",
    "signed_area",
    "summarize",
    "summary_json",
    "HistoryWriter",
    "RunFolderLock",
    "prepare_fresh_run_folder",
    "resolved_layout",
    "paper_comparison",
    "ensemble_json",
    "ensemble_members_csv",
    "BiaxialPeak",
    "COLLAPSE_COMPACTION",
    "COLLAPSE_RATE",
    "COLLAPSE_WINDOW",
    "ELASTIC_UNLOADING_R2",
    "PeakTracker",
    "SpecimenPerturbation",
    "validate_polygon",
    "write_file_atomic",
]
