# SPDX-License-Identifier: MIT
"""The biaxial test from Python: specimen generators, protocol, BiaxialConfig, BiaxialTest with
per-step observers, the structured history, the World without copies, summarize, the run
folder writers, and every exception path the bindings add."""
from __future__ import annotations

import gc
import json
import math
import os
import signal
import threading
import time
import weakref

import numpy as np
import pytest

import dda

SHORT = [dda.ProtocolSegment.load_to_strain(0.002), dda.ProtocolSegment.unload_to_deviator(20e3),
         dda.ProtocolSegment.load_to_strain(0.004)]


def short_config(**kw) -> dda.BiaxialConfig:
    """The paper's specimen, 5e-5 strain per step, load to 0.2 %, unload to 20 kPa, reload to 0.4 %."""
    return dda.BiaxialConfig(strain_per_step=5e-5, protocol=SHORT, **kw)


@pytest.fixture(scope="module")
def finished():
    """A short run, finished, with the samples its observer saw."""
    test = dda.BiaxialTest(short_config())
    seen = []
    n = test.consolidate(seen.append)
    test.run_protocol(seen.append)
    return test, n, seen


# Specimen ------------------------------------------------------------------------------------

def test_paper_specimen_is_the_papers_layout():
    layout = dda.SpecimenLayout()
    assert (layout.diameter, layout.order, layout.rows, layout.long_row, layout.first_vertex_deg) == (0.02, 11, 11, 5, 90)
    assert layout.closed_lattice  # the default: the touching lattice, every bond closed by consolidation
    closed = dda.paper_specimen()
    assert len(closed) == 50 and 0.099 < closed.width < 0.1 and closed.height < 0.1932
    sp = dda.paper_specimen(dda.SpecimenLayout(closed_lattice=False))  # the circles' layout: the paper's box
    assert len(sp) == sp.count() == 50
    assert sp.width == pytest.approx(0.1)
    assert sp.height == pytest.approx(0.02 + 10 * 0.02 * math.sin(math.radians(60)))  # 0.19320508 m
    p = sp.particles
    assert all(v.shape == (11, 2) for v in p)
    first = p[0]
    centre = first.mean(axis=0)
    assert first[0, 0] == pytest.approx(centre[0]) and first[0, 1] > centre[1]  # first vertex straight up
    small = dda.paper_specimen(dda.SpecimenLayout(rows=3, long_row=4, order=6, diameter=0.01))
    assert len(small) == 4 + 3 + 4 and small.particles[0].shape == (6, 2)


def test_layout_filling_the_2mm_reading():
    layout = dda.layout_filling(0.100, 0.193, 0.002)
    assert (layout.long_row, layout.rows, layout.order) == (50, 111, 11)
    assert 56 * 50 + 55 * 49 == 5495  # rows alternate 50 / 49
    assert dda.layout_filling(0.1, 0.1, 0.01, order=7).order == 7


@pytest.mark.parametrize("args, match", [
    ((0.1, 0.1, 0.0), "diameter must be positive"),
    ((-0.1, 0.1, 0.01), "width must be positive"),
    ((0.1, math.inf, 0.01), "height must be positive and finite"),
    ((0.015, 0.1, 0.01), "does not hold a row of two particles"),
    ((0.1, 0.005, 0.01), "does not hold a row"),
])
def test_layout_filling_refuses_bad_boxes(args, match):
    with pytest.raises(ValueError, match=match):
        dda.layout_filling(*args)
    with pytest.raises(ValueError, match="order must be at least 3"):
        dda.layout_filling(0.1, 0.1, 0.01, order=2)


def test_paper_specimen_bad_layout_is_a_value_error():
    with pytest.raises(ValueError, match=r"layout.diameter = -1 \(m\): must be finite and in \[1e-05, 10\]"):
        dda.paper_specimen(dda.SpecimenLayout(diameter=-1))
    with pytest.raises(ValueError, match=r"layout.long_row = 1 \(-\): must be finite and in \[2, 1e\+05\]"):
        dda.paper_specimen(dda.SpecimenLayout(long_row=1))
    # Sizes that would allocate gigabytes before any check: refused by the table's bounds.
    with pytest.raises(ValueError, match=r"layout.order = 1e\+08 "):
        dda.paper_specimen(dda.SpecimenLayout(order=10**8))
    with pytest.raises(ValueError, match=r"layout.particles = 4e\+06 "):
        dda.paper_specimen(dda.SpecimenLayout(rows=2000, long_row=2000))
    with pytest.raises(TypeError, match="unexpected keyword argument 'size'"):
        dda.SpecimenLayout(size=3)


# Protocol ------------------------------------------------------------------------------------

def test_default_protocol_is_the_papers():
    p = dda.default_protocol()
    assert [s.kind for s in p] == [dda.ProtocolKind.Load, dda.ProtocolKind.Unload] * 2 + [dda.ProtocolKind.Load]
    assert [s.target for s in p] == [0.006, 20e3, 0.04, 20e3, 0.13]
    assert tuple(p) == dda.BiaxialConfig().protocol


def test_parse_and_load_protocol(tmp_path):
    text = '{"segments": [{"load_to_strain": 0.002}, {"unload_to_deviator": 20000}, {"load_to_strain": 0.004}]}'
    assert dda.parse_protocol(text) == SHORT
    f = tmp_path / "p.json"
    f.write_text(text)
    assert dda.load_protocol(str(f)) == SHORT
    assert dda.ProtocolSegment(dda.ProtocolKind.Unload, 5.0) == dda.ProtocolSegment.unload_to_deviator(5.0)
    assert "load_to_strain=0.002" in repr(SHORT[0])


@pytest.mark.parametrize("text, match", [
    ("not json", "not valid JSON"),
    ('{"steps": []}', 'array "segments"'),
    ('{"segments": []}', "no segments"),
    ('{"segments": [{"load_to_strain": 2}]}', r"segments\[0\].load_to_strain: expected a strain in \(0, 1\)"),
    ('{"segments": [{"load_to_strain": 0.01}, {"load_to_strain": 0.005}]}', r"segments\[1\].* not beyond"),
    ('{"segments": [{"push": 1}]}', r'segments\[0\]: unknown field "push"'),
    ('{"segments": [{"load_to_strain": "x"}]}', "expected a number"),
])
def test_parse_protocol_names_the_segment(text, match):
    with pytest.raises(ValueError, match=match):
        dda.parse_protocol(text)


def test_protocol_segment_and_config_protocol_errors(tmp_path):
    with pytest.raises(ValueError, match=r"load target is an axial strain in \(0, 1\)"):
        dda.ProtocolSegment.load_to_strain(1.5)
    with pytest.raises(ValueError, match="finite"):
        dda.ProtocolSegment.unload_to_deviator(math.nan)
    with pytest.raises(ValueError, match="cannot open"):
        dda.load_protocol(str(tmp_path / "missing.json"))
    c = dda.BiaxialConfig()
    with pytest.raises(ValueError, match="at least one segment"):
        c.protocol = []
    with pytest.raises(TypeError, match=r"protocol\[1\] is not a ProtocolSegment"):
        c.protocol = [SHORT[0], 0.5]
    with pytest.raises(TypeError, match="sequence of ProtocolSegment"):
        c.protocol = "load"
    assert isinstance(c.protocol, tuple)  # a copy: append cannot silently edit a temporary
    c.protocol = SHORT
    assert c.protocol == tuple(SHORT)


# Config --------------------------------------------------------------------------------------

def test_config_defaults_are_the_papers():
    c = dda.BiaxialConfig()
    assert c.particle.youngs_modulus == 1e9 and c.particle.poisson_ratio == 0.25
    assert c.particle_model == dda.BlockModel.Deformable
    assert (c.particle_friction_deg, c.plate_friction_deg) == (25, 2)
    assert c.sigma3 == c.consolidation_stress == 200e3
    assert c.strain_per_step == 2e-5
    assert (c.plate_thickness, c.plate_overhang) == (0.01, 0.5)
    assert (c.consolidation_tolerance, c.equilibrium_displacement, c.equilibrium_steps,
            c.consolidation_max_steps) == (0.01, 1e-6, 20, 20000)
    s = dda.BiaxialConfig.default_settings()
    assert s.mode == dda.AnalysisMode.Static and s.elastic == dda.ElasticModel.PlaneStrain
    assert (s.penalty_factor, s.penetration_target, s.max_displacement_ratio) == (100, 4e-4, 0.005)
    assert c.settings.penetration_target == s.penetration_target
    doc = dda.BiaxialConfig.sigma3.__doc__
    assert "(Pa)" in doc and "(deg)" in dda.BiaxialConfig.particle_friction_deg.__doc__


def test_config_nested_fields_edit_in_place_and_copy():
    import copy

    c = dda.BiaxialConfig(sigma3=100e3)
    c.layout.diameter = 0.01
    c.settings.penetration_target = 1e-4
    c.particle.youngs_modulus = 2e9
    assert (c.sigma3, c.layout.diameter, c.settings.penetration_target, c.particle.youngs_modulus) == (
        100e3, 0.01, 1e-4, 2e9)
    d = copy.deepcopy(c)
    d.layout.rows = 3
    assert c.layout.rows == 11
    with pytest.raises(TypeError, match="unexpected keyword argument 'sigma'"):
        dda.BiaxialConfig(sigma=1)


@pytest.mark.parametrize("field, value, match", [
    ("sigma3", -1.0, r"biaxial.sigma3 = -1 \(Pa\): must be finite and in \(0, 1e\+09\]"),
    ("sigma3", 1e300, r"biaxial.sigma3 = 1e\+300 \(Pa\)"),
    ("consolidation_stress", 0.0, r"biaxial.consolidation_stress = 0 \(Pa\)"),
    ("strain_per_step", 0.5, r"biaxial.strain_per_step = 0.5 \(-\): must be finite and in \(0, 0.01\)"),
    ("plate_thickness", 0.0, r"biaxial.plate_thickness = 0 \(m\)"),
    ("particle_friction_deg", 95.0, r"biaxial.particle_friction_deg = 95 \(deg\)"),
])
def test_bad_config_is_a_value_error(field, value, match):
    with pytest.raises(ValueError, match=match):
        dda.BiaxialTest(dda.BiaxialConfig(**{field: value}))


def test_unloading_below_minus_sigma3_is_refused():
    c = dda.BiaxialConfig(protocol=[SHORT[0], dda.ProtocolSegment.unload_to_deviator(-300e3)])
    with pytest.raises(ValueError, match="protocol segment 1: unloading to q = .* cannot pull"):
        dda.BiaxialTest(c)


def test_biaxial_scene_has_specimen_and_plates():
    scene = dda.biaxial_scene(dda.BiaxialConfig())
    assert len(scene.blocks) == 54
    assert [scene.blocks[50 + k].model for k in range(4)] == [dda.BlockModel.Fixed] + [dda.BlockModel.Rigid] * 3
    assert len(scene.point_loads) == 3  # top and side servos


# The test ------------------------------------------------------------------------------------

def test_consolidation_and_protocol_with_observer(finished):
    test, n, seen = finished
    h = test.history
    assert test.consolidated and n == int(np.sum(h["segment"] < 0))
    assert len(seen) == len(h) and all(isinstance(s, dda.BiaxialSample) for s in seen)
    assert [s.step for s in seen] == list(h["step"])
    assert [s.q_Pa for s in seen] == pytest.approx(list(h["q_Pa"]))
    cons = h[h["segment"] < 0][-1]
    assert cons["sigma1_Pa"] == pytest.approx(200e3, rel=0.01) and cons["sigma3_Pa"] == pytest.approx(200e3, rel=0.01)
    assert set(h["segment"]) == {-1, 0, 1, 2}
    shear = h[h["segment"] >= 0]
    assert shear["eps1"].max() >= 0.004 and shear["eps1"][-1] >= 0.004
    assert h[h["segment"] == 1]["q_Pa"][-1] <= 20e3  # unloaded to 20 kPa
    assert h[h["segment"] == 0]["eps1"][-1] >= 0.002
    assert test.initial_height == pytest.approx(cons["height_m"]) and test.initial_width == pytest.approx(cons["width_m"])
    assert test.width == pytest.approx(h[-1]["width_m"]) and test.height == pytest.approx(h[-1]["height_m"])
    assert test.sigma1 == pytest.approx(h[-1]["sigma1_Pa"]) and test.sigma3 == pytest.approx(h[-1]["sigma3_Pa"])
    assert test.warnings() == []
    assert (test.particles, test.bottom_plate, test.top_plate, test.left_plate, test.right_plate) == (50, 50, 51, 52, 53)


def test_history_is_a_structured_array_copy(finished):
    test, _, _ = finished
    h = test.history
    assert h.dtype == dda.BiaxialSample.dtype
    assert h.dtype.names[:5] == ("step", "segment", "sigma1_Pa", "sigma3_Pa", "q_Pa")
    assert h.flags.owndata or h.base is not None
    h["q_Pa"][:] = 0  # a copy: the test's history is untouched
    assert test.history["q_Pa"].max() > 0
    assert len(test.history) == test.world.step_count


def test_world_is_the_tests_own_without_copy():
    test = dda.BiaxialTest(short_config())
    w = test.world
    assert w is test.world  # the same Python object: a reference, not a copy
    v = w.vertices
    assert v.base is w and not v.flags.owndata and not v.flags.writeable
    before = np.array(v)
    test.consolidate()
    assert not np.array_equal(before, v)  # the view follows the test's steps
    assert w.step_count == len(test.history)
    ref = weakref.ref(test)
    del test
    gc.collect()
    assert ref() is not None  # the World keeps its test alive
    assert w.block_count == 54
    del w, v
    gc.collect()
    assert ref() is None


def test_observer_errors_propagate_and_stop():
    test = dda.BiaxialTest(short_config())

    def stop(sample):
        if sample.step == 5:
            raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        test.consolidate(stop)
    assert len(test.history) == 6  # the step that called it is recorded, nothing after
    with pytest.raises(TypeError, match="observer must be callable"):
        test.consolidate(42)


def _python_ticks_while(run) -> int:
    """How often this thread ran while `run` ran on another thread: a run that held the GIL
    throughout would leave it none (the worker starts the run right after `started`)."""
    started, done = threading.Event(), threading.Event()
    errors = []

    def work():
        started.set()
        try:
            run()
        except BaseException as e:  # noqa: B902 - handed to the test
            errors.append(e)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    worker.join()
    assert not errors, errors
    return ticks


@pytest.mark.parametrize("call", ["consolidate", "run_protocol", "world_step"])
def test_long_calls_release_the_gil(call):
    test = dda.BiaxialTest(short_config())
    if call != "consolidate":
        test.consolidate()
    runs = {"consolidate": lambda: test.consolidate(), "run_protocol": lambda: test.run_protocol(),
            "world_step": lambda: [test.world.step() for _ in range(200)]}
    # A call that holds the GIL leaves about 20 ticks (before and after it: sorted() of 3e6
    # floats, 1.4 s); these runs, 0.07-1 s long, left 576 (consolidate), 1,731 and 12,155.
    assert _python_ticks_while(runs[call]) > 100
    seen = []
    if call == "consolidate":  # an observer still runs, with the GIL, between the steps
        again = dda.BiaxialTest(short_config())
        assert _python_ticks_while(lambda: again.consolidate(lambda s: seen.append(s.step))) > 100
        assert seen == list(range(len(again.history)))


def test_progress_bars_of_consolidate_and_run_protocol(capsys):
    test = dda.BiaxialTest(short_config())
    seen = []
    steps = test.consolidate(lambda s: seen.append(s.step), progress=True)
    err = capsys.readouterr().err
    assert f"consolidate: {steps}step" in err.replace(" ", "") or f"{steps}step" in err.replace(" ", ""), err
    assert "sigma1_kPa" in err and len(seen) == steps
    test.run_protocol(progress=True)
    err = capsys.readouterr().err
    assert "protocol" in err and "q_kPa" in err and "eps1_pct" in err
    with pytest.raises(TypeError):
        test.consolidate(None, True)  # progress is keyword-only


def test_ctrl_c_stops_consolidation_between_steps_with_the_state_intact():
    full = dda.BiaxialTest(short_config()).consolidate()
    test = dda.BiaxialTest(short_config())

    def send_ctrl_c_once(sample):
        if sample.step == 2:  # from another thread, as a terminal's Ctrl-C comes while C++ runs
            threading.Timer(0.0, os.kill, (os.getpid(), signal.SIGINT)).start()

    with pytest.raises(KeyboardInterrupt):
        test.consolidate(send_ctrl_c_once)
    steps = len(test.history)
    assert 3 <= steps < full and test.world.step_count == steps
    assert test.history["step"][-1] == steps - 1 and not test.consolidated


def test_damped_dynamic_consolidation_then_static_protocol():
    c = short_config(consolidation_velocity_ratio=0.9)
    assert c.consolidation_velocity_ratio == 0.9
    test = dda.BiaxialTest(c)
    modes = []
    steps = test.consolidate(lambda s: modes.append(test.world.settings.mode))
    assert modes == [dda.AnalysisMode.Dynamic] * steps
    assert test.consolidated and test.world.settings.mode == dda.AnalysisMode.Static
    np.testing.assert_array_equal(test.world.velocities, 0)
    assert test.sigma1 == pytest.approx(200e3, rel=0.01)
    with pytest.raises(ValueError, match="consolidation_velocity_ratio"):
        dda.BiaxialTest(short_config(consolidation_velocity_ratio=2.0))


def test_particles_switched_to_rigid_and_back():
    test = dda.BiaxialTest(short_config())
    test.consolidate()
    n = test.particles
    test.prescribe_shear_step()
    deformable = test.world.step().unknowns
    test.set_particle_model(dda.BlockModel.Rigid)
    assert test.config.particle_model == dda.BlockModel.Rigid
    test.prescribe_shear_step()
    assert deformable - test.world.step().unknowns == 3 * n
    test.world.set_block_model(0, dda.BlockModel.Deformable)  # one grain deformable again
    test.prescribe_shear_step()
    assert deformable - test.world.step().unknowns == 3 * (n - 1)
    with pytest.raises(ValueError, match=f"block {test.bottom_plate}: .*fixed"):
        test.world.set_block_model(test.bottom_plate, dda.BlockModel.Rigid)
    with pytest.raises(ValueError, match="block 1: "):
        test.world.set_block_model(1, dda.BlockModel.Fixed)
    with pytest.raises(IndexError, match="does not exist"):
        test.world.set_block_model(n + 4, dda.BlockModel.Rigid)


def test_plate_density_sets_the_plates_material():
    assert dda.BiaxialConfig().plate_density == 26.5  # a hundredth of the grains' density
    assert dda.BiaxialTest(short_config()).world.scene.materials[1].density == 26.5
    assert dda.BiaxialTest(short_config(plate_density=0.0)).world.scene.materials[1].density == 2650  # the grains' 
    with pytest.raises(ValueError, match="plate_density"):
        dda.BiaxialTest(short_config(plate_density=-1.0))


def test_run_protocol_needs_consolidation():
    test = dda.BiaxialTest(short_config())
    with pytest.raises(ValueError, match="consolidate\\(\\) the specimen first"):
        test.run_protocol()


def test_consolidation_that_does_not_finish_is_a_solver_error():
    test = dda.BiaxialTest(short_config(consolidation_max_steps=5))
    with pytest.raises(dda.SolverError, match="consolidation did not reach equilibrium in 5 steps") as e:
        test.consolidate()
    assert e.value.step == 5


def test_protocol_whose_target_is_met_warns():
    c = short_config()
    c.protocol = [SHORT[0], dda.ProtocolSegment.load_to_strain(0.001)]  # already beyond 0.1 %
    c.protocol = [SHORT[0], dda.ProtocolSegment.unload_to_deviator(1e9)]  # q is already below 1 GPa
    test = dda.BiaxialTest(c)
    test.consolidate()
    test.run_protocol()
    assert len(test.warnings()) == 1 and "protocol segment 1" in test.warnings()[0]


# Summary -------------------------------------------------------------------------------------

def test_summarize_from_array_and_samples(finished):
    test, _, seen = finished
    s = dda.summarize(test.history, 200e3, 1e-4)
    assert isinstance(s, dda.BiaxialSummary)
    h = test.history
    shear = h[h["segment"] >= 0]
    k = int(np.argmax(shear["q_Pa"]))
    assert s.peak_q == pytest.approx(shear["q_Pa"][k]) and s.peak_eps1 == pytest.approx(shear["eps1"][k])
    assert s.phi_peak_deg == pytest.approx(math.degrees(math.asin(shear["q_Pa"][k] / (shear["sigma1_Pa"][k] + shear["sigma3_Pa"][k]))))
    assert s.steps == len(h) and s.elastic_axial_strain_to_peak == 1e-4
    assert len(s.loops) == 1
    loop = s.loops[0]
    assert loop.unload_start_strain >= 0.002 and loop.recovered_strain == pytest.approx(
        loop.unload_start_strain - loop.unload_end_strain)
    again = dda.summarize(seen, 200e3, 1e-4)
    assert again.peak_q == s.peak_q and again.largest_dilation == s.largest_dilation
    assert dda.mean_particle_axial_strain(test) > 0  # compressed grains
    # the bottom plate's share at the peak, and the warning when it is small (static mode's drag)
    assert s.bottom_over_top_at_peak == pytest.approx(shear["sigma1_bottom_Pa"][k] / shear["sigma1_Pa"][k])
    assert s.bottom_over_top_at_peak > dda.BOTTOM_OVER_TOP_WARNING and s.warnings == []
    dragged = h.copy()
    dragged["sigma1_bottom_Pa"] *= 0.3 / s.bottom_over_top_at_peak
    d = dda.summarize(dragged, 200e3)
    assert d.bottom_over_top_at_peak == pytest.approx(0.3)
    assert len(d.warnings) == 1 and "bottom plate carries 0.3 of the top plate's load" in d.warnings[0]
    unrecorded = h.copy()
    unrecorded["sigma1_bottom_Pa"] = np.nan  # a history from a checkpoint that predates the field
    u = dda.summarize(unrecorded, 200e3)
    assert math.isnan(u.bottom_over_top_at_peak) and u.warnings == []


def test_summarize_errors(finished):
    test, _, _ = finished
    with pytest.raises(ValueError, match="sigma3 must be positive"):
        dda.summarize(test.history, 0.0)
    with pytest.raises(ValueError, match="dtype BiaxialSample.dtype"):
        dda.summarize(np.zeros(3), 200e3)
    with pytest.raises(ValueError, match="1-D array"):
        dda.summarize(test.history.reshape(1, -1), 200e3)
    with pytest.raises(TypeError, match="structured array of BiaxialSample.dtype or a sequence"):
        dda.summarize(5, 200e3)
    with pytest.raises(TypeError):
        dda.summarize([1, 2], 200e3)  # history[0] is not a BiaxialSample


def test_a_live_history_and_a_saved_one_share_their_names():
    on_disk = dda.history_csv_header().strip().split(",")
    assert sorted(dda.BiaxialSample.dtype.names) == sorted(on_disk)
    sample = dda.BiaxialSample()
    assert all(hasattr(sample, name) for name in on_disk)
    assert dda.history_csv_row(dda.BiaxialSample(q_Pa=12.5, width_m=0.25)).split(",")[on_disk.index("q_Pa")] == "12.5"


def test_sample_fields_and_kwargs():
    s = dda.BiaxialSample(step=3, q_Pa=1.5, converged=False)
    assert (s.step, s.q_Pa, s.converged, s.segment) == (3, 1.5, False, -1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'x'"):
        dda.BiaxialSample(x=1)


# Run folder writers --------------------------------------------------------------------------

def test_csv_and_frame_writers(finished, tmp_path):
    test, _, seen = finished
    header = dda.history_csv_header()
    assert header.startswith("step,segment,sigma1_Pa,sigma3_Pa,q_Pa,eps1") and header.endswith("\n")
    row = dda.history_csv_row(seen[-1]).rstrip("\n").split(",")
    assert len(row) == len(header.strip().split(",")) and int(row[0]) == seen[-1].step
    frame = json.loads(dda.frame_json(test, seen[-1]))
    assert frame["step"] == seen[-1].step and len(frame["particles"]["vertex_begin"]) == 51
    assert set(frame["contacts"]) == {"a", "b", "state", "normal_force", "shear_force", "point", "normal"}
    path = tmp_path / "x.txt"
    dda.write_file_atomic(str(path), "hello")
    assert path.read_text() == "hello" and not (tmp_path / "x.txt.tmp").exists()
    with pytest.raises(ValueError, match="cannot write"):
        dda.write_file_atomic(str(tmp_path / "no" / "such" / "dir.txt"), "x")


# Random specimens ------------------------------------------------------------------------------

def test_random_specimen_and_config_specimen():
    spec = dda.RandomSpecimenSpec(count=30, width=0.1, d_min=0.008, d_max=0.012, seed=7)
    a, b = dda.random_specimen(spec), dda.random_specimen(spec)
    assert len(a) == 30 and a.width == pytest.approx(0.1)
    assert all(np.array_equal(p, q) for p, q in zip(a.particles, b.particles))  # deterministic for a seed
    xy = np.vstack(a.particles)
    assert xy[:, 0].min() >= 0 and xy[:, 0].max() <= a.width and xy[:, 1].min() >= 0 and xy[:, 1].max() <= a.height
    c = dda.BiaxialConfig()
    assert c.specimen is None and c.consolidation_stop_porosity == 0
    c.specimen = a
    assert len(c.specimen) == 30
    assert len(dda.biaxial_scene(c).blocks) == 34
    c.specimen = None
    assert c.specimen is None
    own = dda.Specimen([dda.regular_polygon(6, 0.01, (0.02, 0.02)), dda.regular_polygon(6, 0.01, (0.05, 0.02))],
                       0.07, 0.04)
    assert len(own) == 2 and own.width == 0.07
    with pytest.raises(ValueError, match=r"random_specimen.count = 0 \(-\): must be finite and in \[1, 1e\+06\]"):
        dda.random_specimen(dda.RandomSpecimenSpec(count=0))
    with pytest.raises(ValueError, match="width and height must be positive"):
        dda.Specimen([], 0.0, 1.0)
    with pytest.raises(ValueError, match="Specimen particle 0 has fewer than 3 vertices"):
        dda.Specimen([np.zeros((2, 2))], 1.0, 1.0)
    with pytest.raises(ValueError, match="target_porosity must be in"):
        dda.compact_specimen(a, dda.BiaxialConfig(), 1.5)


def test_compaction_to_equilibrium_stops_at_the_porosity_plateau():
    """Compacted with no target, 50 frictionless grains stop when the box porosity fell by less
    than COMPACTION_PLATEAU_POROSITY over COMPACTION_PLATEAU_STEPS steps; plateau_steps=0 runs on
    to the step limit (C++: RandomSpecimen.CompactionToEquilibriumEndsWhenThePorosityStopsFalling)."""
    loose = dda.random_specimen(dda.RandomSpecimenSpec(count=50, width=0.06, d_min=0.006, d_max=0.012))
    c = dda.BiaxialConfig(consolidation_max_steps=3000)
    seen = []
    res = dda.compact_specimen(loose, c, 0.0, observer=lambda s: seen.append(s.porosity))
    w = dda.COMPACTION_PLATEAU_STEPS
    assert res.stop_reason == "porosity plateau" and not res.reached_target
    assert w < res.steps == len(seen) < 3000
    assert seen[-1 - w] - seen[-1] < dda.COMPACTION_PLATEAU_POROSITY
    assert all(seen[k - w] - seen[k] >= dda.COMPACTION_PLATEAU_POROSITY for k in range(w, res.steps - 1))
    c.consolidation_max_steps = res.steps + 20
    assert dda.compact_specimen(loose, c, 0.0, plateau_steps=0).stop_reason == "step limit"
    with pytest.raises(ValueError, match="plateau_steps must be >= 0"):
        dda.compact_specimen(loose, c, 0.0, plateau_steps=-1)


def test_compaction_says_what_stopped_it():
    """The step limit is a normal end (stop_reason says so); a failure mid-way is a SolverError
    of the compaction, with its step and porosity (C++: RandomSpecimen.Compaction*)."""
    c = dda.BiaxialConfig(consolidation_max_steps=5)
    loose = dda.random_specimen(dda.RandomSpecimenSpec(count=20, width=0.04, d_min=0.006, d_max=0.012))
    seen = []
    res = dda.compact_specimen(loose, c, 0.2, observer=lambda s: seen.append(s.step))
    assert (res.steps, res.stop_reason, res.reached_target) == (5, "step limit", False)
    assert seen == [0, 1, 2, 3, 4]
    cells = res.cells  # cells of about 8 grain diameters over the compacted box
    assert cells.porosity.shape == (cells.ny, cells.nx) and cells.min() <= cells.max()
    whole = dda.cell_porosity(res.specimen, 10.0).porosity  # one cell: the box
    solid = sum(abs(dda.signed_area(p)) for p in res.specimen.particles)
    assert whole.shape == (1, 1) and whole[0, 0] == pytest.approx(1 - solid / (res.specimen.width * res.specimen.height))
    with pytest.raises(ValueError, match="cell size must be positive"):
        dda.cell_porosity(res.specimen, 0.0)
    assert dda.UNEVEN_COMPACTION == 0.15
    small = dda.RandomSpecimenSpec(count=40, width=0.1 * math.sqrt(40 / 5500), d_min=0.0015, d_max=0.0025)
    c = dda.BiaxialConfig(consolidation_max_steps=300)
    s = c.settings
    s.min_time_step = 2e-4  # these grains cannot take the pseudo time step for long
    c.settings = s
    with pytest.raises(dda.SolverError, match=r"compaction failed after \d+ of at most 300 steps \(box porosity"):
        dda.compact_specimen(dda.random_specimen(small), c, 0.2)


def test_soft_grains_keep_a_positive_porosity_and_the_run_warns(tmp_path):
    """Grains of E = 3e5 Pa under 200 kPa shrink to a quarter of their area without turning inside
    out. The porosity counts their current area (it went down to -1.26 when it counted the initial
    one), so history and summary agree, and the summary warns that the strains are not small."""
    import io
    import json

    import dda.biaxial as script

    c = dda.BiaxialConfig(strain_per_step=5e-5, protocol=[SHORT[0]])
    c.particle.youngs_modulus = 3e5
    summary = script.run_test(c, tmp_path / "run", frame_every=0, quiet=True, stream=io.StringIO())
    history = dda.load_run(tmp_path / "run").history
    assert history["porosity"].min() > 0
    assert summary["consolidated"]["porosity"] == pytest.approx(summary["consolidated"]["packing"]["box_porosity"],
                                                                 rel=1e-12)
    assert summary["largest_grain_area_change"] > 0.5
    assert any("beyond the small strains" in w for w in summary["warnings"])
    stiff = script.run_test(dda.BiaxialConfig(strain_per_step=5e-5, protocol=[SHORT[0]]), tmp_path / "stiff", frame_every=0, quiet=True, stream=io.StringIO())
    assert stiff["largest_grain_area_change"] < 0.01
    assert not any("small strains" in w for w in stiff["warnings"])
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["warnings"] == summary["warnings"]
