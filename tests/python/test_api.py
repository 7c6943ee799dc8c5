# SPDX-License-Identifier: MIT
"""The Python API follows the C++ one: scenes from numpy arrays, World.step / run, reports,
contacts, controls, geometry helpers, verification scene factories, dda.run."""
from __future__ import annotations

import copy
import io
import math
import re
from pathlib import Path

import numpy as np
import pytest

import dda
from conftest import box, falling_square_scene


def test_scene_from_numpy_arrays_and_step():
    scene = dda.Scene()
    base = scene.add_block(dda.BlockSpec(box(-1.0, -0.2, 2.0, 0.0), model=dda.BlockModel.Fixed))
    grain = scene.add_block(dda.regular_polygon(11, 0.1, (0.5, 0.2)))
    assert (base, grain) == (0, 1)
    assert len(scene.blocks) == 2
    np.testing.assert_array_equal(scene.blocks[0].vertices, box(-1.0, -0.2, 2.0, 0.0))
    scene.settings.mode = dda.AnalysisMode.Dynamic
    scene.settings.gravity = (0.0, -9.81)
    world = dda.World(scene)
    assert world.block_count == 2
    assert world.vertex_count == 4 + 11
    assert world.step_count == 0 and world.time == 0.0
    y0 = world.centroids[1, 1]
    report = world.step()
    assert isinstance(report, dda.StepReport)
    assert report.step == 0
    assert report.dt_s > 0 and report.time_s == pytest.approx(report.dt_s)
    assert report.converged
    assert report.attempts >= 1 and isinstance(report.cuts, list)
    assert report.unknowns == 6  # one deformable block; the fixed base is out of the matrix
    assert isinstance(report.times, dda.StageTimes)
    assert report.times.total() == pytest.approx(sum(report.times.as_dict().values()))
    assert world.step_count == 1 and world.time == pytest.approx(report.time_s)
    last = world.run(9)
    assert last.step == 9 and world.step_count == 10
    # Free fall under gravity for 0.01 s (no contact yet): dy = -g t^2 / 2 (Newmark, exact to O(dt)).
    t = world.time
    assert world.centroids[1, 1] - y0 == pytest.approx(-0.5 * 9.81 * t * t, rel=0.15)
    assert world.centroids[1, 1] < y0


def test_block_comes_to_rest_on_base_with_contacts(falling_world):
    world = falling_world
    world.run(300)
    contacts = world.contacts()
    assert contacts, "the square should touch the base"
    closed = [c for c in contacts if c.state != dda.ContactState.Open]
    assert len(closed) >= 2
    for c in closed:
        assert isinstance(c, dda.Contact)
        assert c.kind in (dda.ContactKind.VertexEdge, dda.ContactKind.VertexVertex)
        assert {c.a, c.b} == {0, 1}
        assert c.normal_force > 0
        assert np.linalg.norm(c.normal) == pytest.approx(1.0)
        assert c.point.shape == (2,)
    # Static equilibrium: the contact forces carry the weight rho g A (N/m).
    weight = 2650 * 9.81 * 0.04
    assert world.contact_forces[1, 1] == pytest.approx(weight, rel=0.02)
    assert sum(c.normal_force for c in closed) == pytest.approx(weight, rel=0.02)
    # The square rests on the base: its bottom within the penetration bound of y = 0.
    bottom = world.block_vertices(1)[:, 1].min()
    assert abs(bottom) < world.penetration_limit


def test_contact_arrays_match_contacts(falling_world):
    world = falling_world
    world.run(100)
    contacts = world.contacts()
    arrays = world.contact_arrays()
    m = len(contacts)
    assert m > 0
    expected = {
        "a": np.int32, "va": np.int32, "b": np.int32, "vb": np.int32, "kind": np.uint8,
        "state": np.uint8, "slip_sign": np.int8, "bonded": np.bool_, "normal_force": np.float64,
        "shear_force": np.float64, "gap": np.float64, "shear_elastic": np.float64,
        "length": np.float64, "point": np.float64, "normal": np.float64,
    }
    assert set(arrays) == set(expected)
    for name, dtype in expected.items():
        assert arrays[name].dtype == dtype, name
        assert arrays[name].shape == ((m, 2) if name in ("point", "normal") else (m,)), name
    for k, c in enumerate(contacts):
        assert arrays["a"][k] == c.a and arrays["b"][k] == c.b
        assert arrays["va"][k] == c.va and arrays["vb"][k] == c.vb
        assert arrays["kind"][k] == int(c.kind)
        assert arrays["state"][k] == int(c.state)
        assert arrays["normal_force"][k] == c.normal_force
        assert arrays["gap"][k] == c.gap
        np.testing.assert_array_equal(arrays["point"][k], c.point)
        np.testing.assert_array_equal(arrays["normal"][k], c.normal)


def test_enum_values_follow_cpp():
    assert [int(s) for s in (dda.ContactState.Open, dda.ContactState.Sliding, dda.ContactState.Locked)] == [0, 1, 2]
    assert [int(k) for k in (dda.ContactKind.VertexEdge, dda.ContactKind.VertexVertex)] == [0, 1]
    assert [int(d) for d in (dda.Dof.U0, dda.Dof.V0, dda.Dof.R0, dda.Dof.EPS_X, dda.Dof.EPS_Y, dda.Dof.GAMMA_XY)] == list(range(6))
    assert dda.dof_mask(dda.Dof.U0, dda.Dof.R0) == 0b101
    with pytest.raises(ValueError):
        dda.dof_mask(6)
    assert {m.name for m in (dda.BlockModel.Deformable, dda.BlockModel.Rigid, dda.BlockModel.Fixed)} == {
        "Deformable", "Rigid", "Fixed"}
    assert dda.AnalysisMode.PureStatic != dda.AnalysisMode.Static
    assert {c.name for c in dda.StepCut.__members__.values()} == {"OpenCloseLimit", "DisplacementRatio", "Penetration", "Inversion"}
    assert set(dda.ElasticModel.__members__) == {"PlaneStress", "PlaneStrain"}


def test_scene_lists_hand_out_copies_and_accept_lists():
    scene = dda.Scene()
    assert len(scene.materials) == 1  # the C++ default: one Material()
    scene.add_block(box(0, 0, 1, 1))
    b = scene.blocks[0]
    b.model = dda.BlockModel.Rigid
    b.prescribed_dofs = dda.dof_mask(dda.Dof.U0)
    b.prescribed_rate = [1.0, 0, 0, 0, 0, 0]
    assert scene.blocks[0].model == dda.BlockModel.Deformable  # a copy: assign it back
    scene.blocks[0] = b
    assert scene.blocks[0].model == dda.BlockModel.Rigid
    assert scene.blocks[0].prescribed_dofs == 1
    assert scene.blocks[0].prescribed_rate[0] == 1.0
    scene.materials = [dda.Material(youngs_modulus=2e9), dda.Material("soft", 1e6, 0.3, 1000)]
    assert [m.name for m in scene.materials] == ["default", "soft"]
    assert scene.add_material(dda.Material("third")) == 2
    m = scene.materials[1]
    m.density = 1500
    scene.materials[1] = m
    assert scene.materials[1].density == 1500
    scene.joints = (dda.JointRule(0, 1, dda.JointProperties(friction_deg=2)),)
    assert scene.joints[0].joint.friction_deg == 2
    rule = scene.joints[0]
    rule.joint.friction_deg = 5
    scene.joints[0] = rule
    assert scene.joints[0].joint.friction_deg == 5
    assert scene.add_joint_rule(dda.JointRule(1, 1)) == 1
    assert scene.add_point_load(dda.PointLoad(0, (0.5, 0.5), (0, -1))) == 0
    assert scene.add_anchored_point(dda.AnchoredPoint(0, (0, 0))) == 0
    scene.default_joint.friction_deg = 25
    assert scene.default_joint.friction_deg == 25
    scene.settings.max_time_step = 2e-3
    assert scene.settings.max_time_step == 2e-3
    clone = copy.deepcopy(scene)
    b = clone.blocks[0]
    b.model = dda.BlockModel.Fixed
    clone.blocks[0] = b
    clone.settings.max_time_step = 1.0
    assert scene.blocks[0].model == dda.BlockModel.Rigid and scene.settings.max_time_step == 2e-3
    world = dda.World(scene)
    assert world.scene.point_loads[0].force.tolist() == [0, -1]
    assert world.settings.max_time_step == 2e-3
    assert world.joint(0, 0).friction_deg == 25


def test_vectors_are_read_only_copies():
    s = dda.Settings(mode=dda.AnalysisMode.Dynamic, gravity=(0, -9.81), time_step=5e-4)
    assert s.mode == dda.AnalysisMode.Dynamic and s.time_step == 5e-4
    np.testing.assert_array_equal(s.gravity, [0, -9.81])
    with pytest.raises(ValueError):  # a silent edit of a temporary would be worse
        s.gravity[1] = 0
    s.gravity = np.array([1.0, 2.0])
    np.testing.assert_array_equal(s.gravity, [1, 2])
    with pytest.raises(TypeError, match="unexpected keyword argument 'gravty'"):
        dda.Settings(gravty=(0, -1))
    spec = dda.BlockSpec(box(0, 0, 1, 1), initial_stress=(1e3, 2e3, 0), joint_group=2)
    assert spec.joint_group == 2
    np.testing.assert_array_equal(spec.initial_stress, [1e3, 2e3, 0])
    with pytest.raises(ValueError):
        spec.vertices[0, 0] = 5.0


def test_settings_fields_documented_with_units():
    doc = {name: getattr(dda.Settings, name).__doc__ or "" for name in dir(dda.Settings) if not name.startswith("_")}
    assert len(doc) >= 24
    for name, text in doc.items():
        assert text.strip(), f"Settings.{name} has no docstring"
    for name, unit in [("time_step", "(s)"), ("max_time_step", "(s)"), ("gravity", "m/s^2"),
                       ("search_distance", "(m)"), ("penetration_limit", "(m)"),
                       ("angle_tolerance_deg", "(deg)"), ("min_time_step", "(s)")]:
        assert unit in doc[name], (name, doc[name])
    assert "(Pa)" in dda.Material.youngs_modulus.__doc__
    assert "kg/m^3" in dda.Material.density.__doc__


def test_geometry_helpers():
    sq = box(0, 0, 1, 1)
    m = dda.polygon_moments(sq)
    assert m.area == pytest.approx(1.0)
    np.testing.assert_allclose(m.centroid, [0.5, 0.5])
    assert m.sxx == pytest.approx(1 / 12) and m.syy == pytest.approx(1 / 12) and m.sxy == pytest.approx(0, abs=1e-15)
    assert dda.signed_area(sq[::-1]) == pytest.approx(-1.0)
    assert dda.validate_polygon(sq) == ""
    assert "self-intersecting" in dda.validate_polygon(np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float))
    p = dda.regular_polygon(11, 0.01, center=(1.0, 2.0))
    assert p.shape == (11, 2)
    np.testing.assert_allclose(p[0], [1.0, 2.01])  # first vertex straight up
    n = 11
    assert dda.polygon_moments(p).area == pytest.approx(0.5 * n * 0.01**2 * math.sin(2 * math.pi / n))
    assert dda.signed_area(p) > 0
    q = dda.regular_polygon(4, 1.0, (0, 0), 0.0)
    np.testing.assert_allclose(q[0], [1, 0], atol=1e-15)


@pytest.mark.parametrize(
    "factory",
    [
        lambda: dda.scenes.incline(30, 20, dda.AnalysisMode.Dynamic),
        lambda: dda.scenes.incline(30, 35),
        lambda: dda.scenes.spinning_square(2 * math.pi, 1e-3, True),
        lambda: dda.scenes.compressed_block(1e5),
        lambda: dda.scenes.stack(3),
        lambda: dda.scenes.diamonds(1e4),
        lambda: dda.scenes.granular_box(3, 3),
    ],
    ids=["incline", "incline-static-default-args", "spinning_square", "compressed_block", "stack",
         "diamonds", "granular_box"],
)
def test_verification_scene_factories(factory):
    scene = factory()
    assert isinstance(scene, dda.Scene) and len(scene.blocks) >= 1
    world = dda.World(scene)
    world.run(3)
    assert world.step_count == 3
    assert np.isfinite(world.vertices).all()


def test_controls_point_load_prescribed_time_step():
    world = dda.World(dda.scenes.compressed_block(1e5))
    world.set_point_load(0, (0.0, -2e5))
    np.testing.assert_array_equal(world.scene.point_loads[0].force, [0, -2e5])
    assert world.point_load_position(0).shape == (2,)
    world.set_time_step(world.settings.max_time_step / 2)
    assert world.time_step == pytest.approx(world.settings.max_time_step / 2)
    world.set_time_step(10.0)  # capped at max_time_step
    assert world.time_step == world.settings.max_time_step
    world.set_penalty(2 * world.penalty)

    # A free rigid block prescribed at u0 = 1 m/s moves exactly rate * dt per step.
    scene = dda.Scene()
    scene.add_block(box(0, 0, 1, 1), model=dda.BlockModel.Rigid)
    scene.settings.mode = dda.AnalysisMode.Dynamic
    scene.settings.adapt_time_step = False
    w = dda.World(scene)
    w.set_prescribed(0, dda.dof_mask(dda.Dof.U0), [1.0, 0, 0, 0, 0, 0])
    x0 = w.centroids[0, 0]
    r = w.step()
    assert w.centroids[0, 0] - x0 == pytest.approx(r.dt_s, rel=1e-12)
    assert isinstance(w.step_cuts_log(), list)
    assert w.block_models == [dda.BlockModel.Rigid]


def test_velocity_ratio_damps_dynamic_mode_and_set_analysis_mode():
    # A free block in dynamic mode keeps beta^n of its velocity after n steps (no force acts).
    scene = dda.scenes.spinning_square(0.0, 1e-3, True)
    b = scene.blocks[0]
    b.initial_velocity = [0.5, 0, 0, 0, 0, 0]
    scene.blocks[0] = b
    scene.settings.velocity_ratio = 0.8
    assert scene.settings.velocity_ratio == 0.8
    w = dda.World(scene)
    x0 = w.centroids[0, 0]
    w.run(10)
    assert w.velocities[0, 0] == pytest.approx(0.5 * 0.8**10, rel=1e-12)
    assert w.centroids[0, 0] - x0 == pytest.approx(0.5 * 1e-3 * (1 - 0.8**10) / 0.2, rel=1e-12)
    w.set_analysis_mode(dda.AnalysisMode.Static)
    assert w.settings.mode == dda.AnalysisMode.Static
    np.testing.assert_array_equal(w.velocities, 0)
    with pytest.raises(ValueError, match="velocity_ratio"):
        w.set_analysis_mode(dda.AnalysisMode.Dynamic, 1.5)
    bad = dda.scenes.spinning_square(0.0, 1e-3, True)
    bad.settings.velocity_ratio = -0.5
    with pytest.raises(ValueError, match=r"settings.velocity_ratio.*\[0, 1\]"):
        dda.World(bad)


def test_world_properties(falling_world):
    w = falling_world
    assert w.w0 == pytest.approx(1.0)  # half the largest extent (2 m base)
    assert w.search_distance == pytest.approx(2.5 * 0.01 * w.w0)  # Shi's default d0 = 2.5 g2 w0
    assert w.penetration_limit > 0
    assert w.penalty == pytest.approx(100 * 1e9)  # penalty_factor * E_max at the first step
    assert w.max_youngs_modulus == 1e9
    assert w.time_step == pytest.approx(1e-3)
    assert isinstance(w.state_hash(), int) and 0 <= w.state_hash() < 2**64
    assert "World(" in repr(w) and "StepReport(" in repr(w.step())


def test_run_helper_progress_and_callback(falling_world):
    seen = []

    def callback(world, report):
        seen.append((report.step, world.step_count, world.centroids[1, 1]))

    stream = io.StringIO()
    last = dda.run(falling_world, 5, callback=callback, stream=stream)
    assert last.step == 4
    assert [s[0] for s in seen] == [0, 1, 2, 3, 4]
    assert [s[1] for s in seen] == [1, 2, 3, 4, 5]
    assert seen[-1][2] < seen[0][2]  # the view read in the callback shows the state after that step
    out = stream.getvalue()
    assert "step 5/5" in out and "100.0%" in out and out.endswith("\n")

    quiet = io.StringIO()
    stopped = dda.run(falling_world, 100, progress=False, callback=lambda w, r: r.step < 7, stream=quiet)
    assert quiet.getvalue() == ""
    assert stopped.step == 7 and falling_world.step_count == 8  # 5 + 3: stopped after step 7
    assert dda.run(falling_world, 0, progress=False) is None
    with pytest.raises(ValueError):
        dda.run(falling_world, -1)
    with pytest.raises(ValueError):
        falling_world.run(-1)


def test_run_progress_goes_to_stderr_by_default(falling_world, capsys):
    dda.run(falling_world, 3)
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "dda: step 3/3" in captured.err


def test_package_reexports_core():
    public = {n for n in dir(dda._core) if not n.startswith("_")}
    assert public <= set(dda.__all__), public - set(dda.__all__)
    for name in public:
        assert getattr(dda, name) is getattr(dda._core, name) or name in ("scenes", "analysis")
    assert set(dda.scenes.__all__) == {n for n in dir(dda._core.scenes) if not n.startswith("_")}
    cmake = (Path(__file__).resolve().parents[2] / "CMakeLists.txt").read_text()
    assert dda.__version__ == re.search(r"project\(libdda VERSION ([0-9.]+)", cmake).group(1)  # written once


def test_linear_solver_and_wave_limit_settings():
    """Settings.linear_solver picks the factorisation (scene files keep it); the open-close
    wave limit resolves to max(open_close_limit, ceil(sqrt(blocks))) by default."""
    scene = dda.scenes.granular_box(10, 10)  # 103 blocks
    assert scene.settings.linear_solver == dda.LinearSolverKind.Auto
    world = dda.World(scene)
    assert world.open_close_wave_limit == 11
    world.step()
    assert world.active_solver == dda.LinearSolverKind.BlockCholesky  # 600 unknowns: below 1,000
    forced = dda.scenes.granular_box(10, 10)
    forced.settings.linear_solver = dda.LinearSolverKind.EigenLdlt
    forced.settings.open_close_wave_limit = 30
    text = dda.scene_to_json(forced)
    assert '"linear_solver": "ldlt"' in text
    back = dda.scene_from_json(text)
    assert back.settings.linear_solver == dda.LinearSolverKind.EigenLdlt
    assert dda.World(back).open_close_wave_limit == 30
    bad = text.replace('"linear_solver": "ldlt"', '"linear_solver": "superlu"')
    with pytest.raises(ValueError, match="settings.linear_solver"):
        dda.scene_from_json(bad)


def test_time_step_hold_setting():
    """Settings.time_step_hold_iterations (0: off) is kept in scene files, can be set between
    steps, and holds dt after a step past the count or a cut, where [N]'s rule grows it."""
    scene = dda.scenes.granular_box(10, 10)
    assert scene.settings.time_step_hold_iterations == 0
    scene.settings.time_step = scene.settings.max_time_step / 100  # room to grow
    scene.settings.time_step_hold_iterations = 1
    back = dda.scene_from_json(dda.scene_to_json(scene))
    assert back.settings.time_step_hold_iterations == 1

    def hard_steps_followed_by_growth(hold):
        # the paper's specimen consolidating: steps of 1-8 open-close iterations, dt growing
        test = dda.BiaxialTest(dda.BiaxialConfig())
        test.set_time_step_hold(hold)
        hard = grown = 0
        for _ in range(150):
            test.set_servo_loads(test.config.consolidation_stress)
            r = test.world.step()
            if r.open_close_iterations > 2 or r.attempts > 1:
                hard += 1
                grown += test.world.time_step > r.dt_s
        return hard, grown

    hard_off, grown_off = hard_steps_followed_by_growth(0)
    hard_on, grown_on = hard_steps_followed_by_growth(2)
    print(f"[measured] hold off: {grown_off} of {hard_off} hard steps followed by growth; hold 2: {grown_on} of {hard_on}")
    assert grown_off > 0 and hard_on > 0 and grown_on == 0
    world = dda.World(back)
    world.set_time_step_hold(0)
    assert world.settings.time_step_hold_iterations == 0
    with pytest.raises(ValueError, match="time_step_hold_iterations"):
        world.set_time_step_hold(-1)


def test_prediction_iterations_setting():
    """Settings.prediction_iterations (default 6; 0: off) is kept in scene files, can be set
    between steps, and on the CHOLMOD path predicts a jammed packing's states from the last
    factor (the paper's 50 grains with CHOLMOD forced, consolidated, then sheared)."""
    scene = dda.scenes.granular_box(10, 10)
    assert scene.settings.prediction_iterations == 6
    scene.settings.prediction_iterations = 3
    back = dda.scene_from_json(dda.scene_to_json(scene))
    assert back.settings.prediction_iterations == 3

    def predicted_changes(iterations):
        config = dda.BiaxialConfig()
        config.settings.linear_solver = dda.LinearSolverKind.CholmodSupernodal
        test = dda.BiaxialTest(config)
        test.set_prediction_iterations(iterations)
        assert test.config.settings.prediction_iterations == iterations
        assert test.world.settings.prediction_iterations == iterations
        test.consolidate()
        total = 0
        for _ in range(30):
            test.prescribe_shear_step()
            total += test.world.step().predicted_changes
        return total

    on, off = predicted_changes(6), predicted_changes(0)
    print(f"[measured] 30 loading steps of the paper's grains on CHOLMOD: {on} state changes predicted (0 off)")
    assert on > 0 and off == 0
    world = dda.World(back)
    world.set_prediction_iterations(0)
    assert world.settings.prediction_iterations == 0
    with pytest.raises(ValueError, match="prediction_iterations"):
        world.set_prediction_iterations(-1)


def test_threads_setting(tmp_path):
    """Settings.threads (default 2) is kept in scene files, can be set between steps
    and on a BiaxialTest, and a bad count is refused naming it; the former name
    solver_threads still reads, alone; dda.blas_description names the BLAS whose thread count the engine sets.
    (That the bits do not depend on it is checked in C++: tests/cpp/tasks_test.cpp and
    LinearSolve.SupernodalFactorsBitsDoNotDependOnThreads.)"""
    print(f"[measured] BLAS: {dda.blas_description()}")
    assert dda.blas_description()
    scene = dda.scenes.granular_box(10, 10)
    assert scene.settings.threads == 2
    scene.settings.threads = 3
    back = dda.scene_from_json(dda.scene_to_json(scene))
    assert back.settings.threads == 3
    assert '"threads": 3' in dda.scene_to_json(scene)
    old_name = dda.scene_to_json(scene).replace('"threads"', '"solver_threads"')
    assert dda.scene_from_json(old_name).settings.threads == 3
    both = old_name.replace('"solver_threads": 3', '"solver_threads": 3, "threads": 3')
    with pytest.raises(ValueError, match="solver_threads is its former name"):
        dda.scene_from_json(both)
    world = dda.World(back)
    world.step()
    world.set_threads(1)
    assert world.settings.threads == 1
    with pytest.raises(ValueError, match="settings.threads"):
        world.set_threads(0)
    assert world.settings.threads == 1
    test = dda.BiaxialTest(dda.BiaxialConfig())
    test.set_threads(3)
    assert test.config.settings.threads == 3
    assert test.world.settings.threads == 3
    path = tmp_path / "threads.bin"
    dda.save_biaxial_checkpoint(test, str(path))
    resumed, _ = dda.load_biaxial_checkpoint(str(path))
    assert resumed.world.settings.threads == 3  # a resumed run keeps the count, hence the bits
