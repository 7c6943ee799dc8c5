# SPDX-License-Identifier: MIT
"""The value types print their fields, take them as keyword arguments (a BiaxialConfig also its
layout's, as its repr shows them) and pickle, so Dask and multiprocessing can ship them: a
pickled scene steps to the same state hash as the original."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

import dda
from dda import _fields


def _same_fields(a, b):
    fa, fb = _fields.fields(a), _fields.fields(b)
    assert fa.keys() == fb.keys()
    for k in fa:
        va, vb = fa[k], fb[k]
        if isinstance(va, np.ndarray):
            np.testing.assert_array_equal(va, vb)
        elif hasattr(va, "__reduce__") and type(va).__module__ == "dda._core" and not isinstance(va, (int, float)):
            if isinstance(va, tuple):
                assert [repr(x) for x in va] == [repr(x) for x in vb], k
            elif hasattr(type(va), "__members__"):  # an enum
                assert va == vb, k
            else:
                assert repr(va) == repr(vb), k
        else:
            assert va == vb, k


def test_biaxial_config_takes_its_layout_fields_by_name():
    c = dda.BiaxialConfig(rows=5, diameter=0.01, sigma3=1e5)
    assert (c.layout.rows, c.layout.diameter, c.sigma3) == (5, 0.01, 1e5)
    assert "rows=5" in repr(c) and "diameter=0.01" in repr(c)
    with pytest.raises(TypeError, match="not both"):
        dda.BiaxialConfig(layout=dda.SpecimenLayout(), rows=5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'rowz'"):
        dda.BiaxialConfig(rowz=5)


def test_settings_and_specs_print_their_fields():
    s = dda.Settings(time_step=1e-3)
    assert repr(s).startswith("Settings(") and "time_step=0.001" in repr(s) and "penetration_target=" in repr(s)
    r = repr(dda.RandomSpecimenSpec(count=40))
    assert r.startswith("RandomSpecimenSpec(") and "count=40" in r


@pytest.mark.parametrize("make", [
    lambda: dda.Settings(time_step=2e-3, penetration_target=1e-4),
    lambda: dda.SpecimenLayout(rows=4),
    lambda: dda.SpecimenPerturbation(position=1e-7, seed=3),
    lambda: dda.RandomSpecimenSpec(count=40, seed=7),
    lambda: dda.Material(youngs_modulus=2e9),
    lambda: dda.SolverDiagnostics(fill_ordering=dda.FillOrdering.BlockAmd, update_max_rank=5),
])
def test_values_pickle_field_for_field(make):
    a = make()
    _same_fields(a, pickle.loads(pickle.dumps(a)))


def test_a_biaxial_config_pickles_with_its_settings_protocol_and_specimen():
    c = dda.BiaxialConfig(rows=5)
    c.settings.penetration_target = 3e-4
    c.particle_model = dda.BlockModel.Rigid
    back = pickle.loads(pickle.dumps(c))
    assert back.layout.rows == 5 and back.settings.penetration_target == 3e-4
    assert back.particle_model == dda.BlockModel.Rigid
    assert [repr(x) for x in back.protocol] == [repr(x) for x in c.protocol]
    # A config that carries a specimen: the same grains back.
    spec = dda.random_specimen(dda.RandomSpecimenSpec(count=12, seed=4))
    c.specimen = spec
    s2 = pickle.loads(pickle.dumps(c)).specimen
    assert s2.count() == spec.count() == 12 and (s2.width, s2.height) == (spec.width, spec.height)
    for p, q in zip(s2.particles, spec.particles):
        np.testing.assert_array_equal(p, q)


def test_a_pickled_scene_steps_to_the_same_state():
    scene = dda.scenes.incline(30.0, 20.0)
    back = pickle.loads(pickle.dumps(scene))
    w1, w2 = dda.World(scene), dda.World(back)
    dda.run(w1, 20)
    dda.run(w2, 20)
    assert w1.state_hash() == w2.state_hash()


def test_the_diagnosis_switches_travel_with_the_settings_and_print_only_when_set(capfd):
    scene = dda.scenes.stack(3)
    scene.settings.diagnostics.trace_open_close = True
    assert pickle.loads(pickle.dumps(scene.settings)).diagnostics == scene.settings.diagnostics
    back = dda.scene_from_json(dda.scene_to_json(scene))
    assert back.settings.diagnostics.trace_open_close and not back.settings.diagnostics.trace_solver
    dda.World(back).step()
    assert "step 0 attempt" in capfd.readouterr().err
    dda.World(dda.scenes.stack(3)).step()
    assert capfd.readouterr().err == ""
    with pytest.raises(TypeError, match="unexpected keyword argument 'trace'"):
        dda.SolverDiagnostics(trace=True)
