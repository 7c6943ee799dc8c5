# SPDX-License-Identifier: MIT
"""Field-by-field repr and pickling for the bound value types (settings, configs, specimens,
scenes), so that they print what they hold and Dask or multiprocessing can ship them."""
from __future__ import annotations

from typing import Any

from . import _core


def fields(obj: Any) -> dict[str, Any]:
    """The public data attributes of a bound value (its keyword arguments), by name."""
    out = {}
    for name in dir(obj):
        if name.startswith("_"):
            continue
        value = getattr(obj, name)
        if not callable(value):
            out[name] = value
    return out


def _rebuild(cls: type, state: dict[str, Any]) -> Any:
    return cls(**state)


def _reduce_by_fields(self: Any) -> tuple[Any, ...]:
    return _rebuild, (type(self), fields(self))


def _repr_by_fields(self: Any) -> str:
    return f"{type(self).__name__}(" + ", ".join(f"{k}={v!r}" for k, v in fields(self).items()) + ")"


def _reduce_segment(self: Any) -> tuple[Any, ...]:
    return _core.ProtocolSegment, (self.kind, self.target)


def _reduce_specimen(self: Any) -> tuple[Any, ...]:
    return _core.Specimen, (list(self.particles), self.width, self.height)


def _reduce_scene(self: Any) -> tuple[Any, ...]:
    # The scene file's text: every number written to round trip exactly.
    return _core.scene_from_json, (_core.scene_to_json(self),)


def install() -> None:
    """Adds __reduce__ to the value types, and a field-by-field __repr__ to those the bindings
    give none (Settings, SolverDiagnostics, RandomSpecimenSpec, RunRequest)."""
    for cls in (_core.Settings, _core.SolverDiagnostics, _core.BiaxialConfig, _core.SpecimenLayout,
                _core.SpecimenPerturbation, _core.RandomSpecimenSpec, _core.Material, _core.RunRequest, _core.TimeTable):
        cls.__reduce__ = _reduce_by_fields
    for cls in (_core.Settings, _core.SolverDiagnostics, _core.RandomSpecimenSpec, _core.RunRequest):
        cls.__repr__ = _repr_by_fields
    _core.ProtocolSegment.__reduce__ = _reduce_segment
    _core.Specimen.__reduce__ = _reduce_specimen
    _core.Scene.__reduce__ = _reduce_scene
