# SPDX-License-Identifier: MIT
"""The bindings never expose memory they do not own (issue 25, "Python"): no sequence of calls
in the public API may crash the interpreter or give inconsistent results. Scene list items
are copies (a reference into the C++ vector dangled once add_block grew it); World's numpy
views keep their World alive and always show its current state."""
from __future__ import annotations

import gc

import numpy as np
from hypothesis import HealthCheck, settings, strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

import dda
from conftest import box, falling_square_scene


def test_a_kept_item_survives_the_list_growing():
    # Before: scene.blocks[0] was a reference into the vector; 200 add_block calls reallocated
    # it, and reading or editing the kept item touched freed memory (garbage or a segfault).
    scene = dda.Scene()
    scene.add_block(box(0, 0, 1, 1))
    kept = scene.blocks[0]
    for k in range(200):
        scene.add_block(box(2 + k, 0, 3 + k, 1))
    assert kept.vertices.tolist() == box(0, 0, 1, 1).tolist()
    kept.model = dda.BlockModel.Rigid  # edits the copy only
    assert scene.blocks[0].model == dda.BlockModel.Deformable
    scene.blocks[0] = kept
    assert scene.blocks[0].model == dda.BlockModel.Rigid
    rules = scene.joints
    scene.add_joint_rule(dda.JointRule(0, 1, dda.JointProperties(friction_deg=3)))
    joint = scene.joints[0].joint
    for k in range(100):
        scene.add_joint_rule(dda.JointRule(k, k))
    assert joint.friction_deg == 3 and len(rules) == 101
    del scene
    gc.collect()
    assert kept.vertices.shape == (4, 2) and rules[0].joint.friction_deg == 3


def test_views_outlive_their_world_and_show_its_state():
    world = dda.World(falling_square_scene())
    views = [world.vertices, world.centroids, world.stresses, world.velocities, world.areas,
             world.block_vertices(1), world.vertex_begin, world.contact_forces]
    for _ in range(3):
        world.step()
    assert np.array_equal(views[0], world.vertices) and np.array_equal(views[1], world.centroids)
    snapshot = [np.array(v) for v in views]
    for v in views:
        assert v.base is world and not v.flags.writeable
    del world
    gc.collect()
    for v, s in zip(views, snapshot):
        assert np.array_equal(v, s)  # the World lives on in the views' base


class SceneAndWorld(RuleBasedStateMachine):
    """Random sequences of the public calls on Scene, its lists, World and its views."""

    def __init__(self) -> None:
        super().__init__()
        self.scene = falling_square_scene()
        self.expected_models = [dda.BlockModel.Fixed, dda.BlockModel.Deformable]
        self.kept: list[tuple[dda.BlockSpec, list[list[float]]]] = []
        self.world: dda.World | None = None
        self.views: list[tuple[np.ndarray, str]] = []

    @rule(x=st.floats(-5, 5), y=st.floats(0.5, 5), size=st.floats(0.05, 0.3))
    def add_block(self, x: float, y: float, size: float) -> None:
        index = self.scene.add_block(box(x, y, x + size, y + size))
        assert index == len(self.expected_models)
        self.expected_models.append(dda.BlockModel.Deformable)

    @rule(data=st.data())
    def keep_item(self, data: st.DataObject) -> None:
        k = data.draw(st.integers(-len(self.scene.blocks), len(self.scene.blocks) - 1))
        item = self.scene.blocks[k]
        self.kept.append((item, item.vertices.tolist()))

    @rule(data=st.data(), model=st.sampled_from([dda.BlockModel.Rigid, dda.BlockModel.Deformable]))
    def edit_and_assign_back(self, data: st.DataObject, model: dda.BlockModel) -> None:
        k = data.draw(st.integers(1, len(self.scene.blocks) - 1))
        b = self.scene.blocks[k]
        b.model = model
        assert self.scene.blocks[k].model == self.expected_models[k]  # not yet
        self.scene.blocks[k] = b
        self.expected_models[k] = model

    @rule()
    def iterate(self) -> None:
        assert [b.model for b in self.scene.blocks] == self.expected_models

    @precondition(lambda self: len(self.scene.blocks) > 2)
    @rule()
    def pop_last(self) -> None:
        popped = self.scene.blocks.pop()
        assert popped.model == self.expected_models.pop()

    @rule()
    def build_world(self) -> None:
        try:
            self.world = dda.World(self.scene)
        except ValueError:
            self.world = None  # e.g. overlapping blocks: refused, not a crash

    @precondition(lambda self: self.world is not None)
    @rule(name=st.sampled_from(["vertices", "centroids", "stresses", "velocities", "areas", "rotations_rad"]))
    def take_view(self, name: str) -> None:
        self.views.append((getattr(self.world, name), name))

    @precondition(lambda self: self.world is not None)
    @rule(steps=st.integers(1, 3))
    def step(self, steps: int) -> None:
        try:
            for _ in range(steps):
                self.world.step()
        except RuntimeError:
            pass  # a SolverError leaves the world at its last good state

    @precondition(lambda self: self.world is not None)
    @rule()
    def delete_world(self) -> None:
        self.world = None
        gc.collect()

    @invariant()
    def kept_items_and_views_are_intact(self) -> None:
        for item, vertices in self.kept:
            assert item.vertices.tolist() == vertices
        for view, name in self.views:
            owner = view.base
            assert isinstance(owner, dda.World)
            assert np.array_equal(view, getattr(owner, name))
            assert np.isfinite(view).all()


SceneAndWorld.TestCase.settings = settings(max_examples=40, stateful_step_count=25, deadline=None,
                                           suppress_health_check=[HealthCheck.too_slow])
TestSceneAndWorld = SceneAndWorld.TestCase


def test_settings_table_is_exposed_and_enforced():
    names = {(s["group"], s["name"]) for s in dda.SETTINGS}
    assert ("settings", "penetration_target") in names and ("random_specimen", "width") in names
    row = next(s for s in dda.SETTINGS if s["name"] == "penetration_target")
    assert row["unit"] == "times w0" and row["range"] == "(0, 0.01]"
    scene = falling_square_scene()
    scene.settings.penetration_target = 1e300
    import pytest

    with pytest.raises(ValueError, match=r"settings.penetration_target = 1e\+300"):
        dda.World(scene)
