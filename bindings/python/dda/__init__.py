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

The extension module is ``dda._core``; everything public in it is re-exported here.
"""
from __future__ import annotations

from . import _core
from ._core import (
    AnalysisMode,
    AnchoredPoint,
    AnchoredPointList,
    BlockModel,
    BlockSpec,
    BlockSpecList,
    Contact,
    ContactKind,
    ContactState,
    Dof,
    ElasticModel,
    JointProperties,
    JointRule,
    JointRuleList,
    Material,
    MaterialList,
    PointLoad,
    PointLoadList,
    PolygonMoments,
    Scene,
    Settings,
    SolverError,
    StageTimes,
    StepCut,
    StepReport,
    World,
    polygon_moments,
    regular_polygon,
    signed_area,
    validate_polygon,
)
from . import scenes
from ._run import dof_mask, run

__version__: str = _core.__version__

__all__ = [
    "AnalysisMode",
    "AnchoredPoint",
    "AnchoredPointList",
    "BlockModel",
    "BlockSpec",
    "BlockSpecList",
    "Contact",
    "ContactKind",
    "ContactState",
    "Dof",
    "ElasticModel",
    "JointProperties",
    "JointRule",
    "JointRuleList",
    "Material",
    "MaterialList",
    "PointLoad",
    "PointLoadList",
    "PolygonMoments",
    "Scene",
    "Settings",
    "SolverError",
    "StageTimes",
    "StepCut",
    "StepReport",
    "World",
    "dof_mask",
    "polygon_moments",
    "regular_polygon",
    "run",
    "scenes",
    "signed_area",
    "validate_polygon",
]
