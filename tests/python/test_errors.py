# SPDX-License-Identifier: MIT
"""Every error path reaches Python as an exception that says what is wrong:
bad input -> ValueError naming the block / parameter, out of range -> IndexError,
numerical failure -> dda.SolverError (a RuntimeError) carrying step, block and contact."""
from __future__ import annotations

import numpy as np
import pytest

import dda
from conftest import box, falling_square_scene


def test_bad_polygon_names_the_block():
    scene = falling_square_scene()
    scene.add_block(box(2, 0, 3, 1)[::-1])  # clockwise
    with pytest.raises(ValueError, match=r"block 2 .*counter-clockwise|block 2 .*clockwise"):
        dda.World(scene)

    scene = falling_square_scene()
    scene.add_block(np.array([[2, 0], [3, 1], [3, 0], [2, 1]], float))  # bow tie
    with pytest.raises(ValueError, match=r"block 2 is self-intersecting"):
        dda.World(scene)

    scene = falling_square_scene()
    b = scene.blocks[1]
    b.vertices = [[0, 0], [1, 0]]
    scene.blocks[1] = b
    with pytest.raises(ValueError, match=r"block 1 has 2 vertices"):
        dda.World(scene)


def test_vertex_array_shape_checked():
    with pytest.raises(ValueError, match=r"\(N, 2\) array, got shape \(3, 3\)"):
        dda.BlockSpec(np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"got shape \(6,\)"):
        dda.Scene().add_block(np.zeros(6))
    with pytest.raises(ValueError):
        dda.polygon_moments([[0, 0], [1, 0]])
    with pytest.raises(ValueError, match="at least 3"):
        dda.regular_polygon(2, 1.0)
    with pytest.raises(ValueError, match="circumradius"):
        dda.regular_polygon(5, -1.0)


def test_bad_poisson_ratio():
    scene = falling_square_scene()
    m = scene.materials[0]
    m.poisson_ratio = 0.5
    scene.materials[0] = m
    with pytest.raises(ValueError, match=r"material 0 \('default'\) poisson_ratio must be in \(-1, 0.5\), got 0.5"):
        dda.World(scene)


def edit_item(items, k: int, field: str, value) -> None:
    """Scene list items are copies: edit one and assign it back."""
    item = items[k]
    setattr(item, field, value)
    items[k] = item


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda s: edit_item(s.materials, 0, "youngs_modulus", -1.0), "youngs_modulus must be positive"),
        (lambda s: setattr(s.default_joint, "friction_deg", 95.0), "default_joint friction_deg must be in"),
        (lambda s: setattr(s.settings, "time_step", 0.0), r"settings.time_step = 0 \(s\): must be finite and in \[1e-09, 1000\]"),
        (lambda s: setattr(s.settings, "step_cut_factor", 1.5), "settings.step_cut_factor"),
        (lambda s: edit_item(s.blocks, 1, "material", 3), "block 1 refers to material 3"),
        (lambda s: s.point_loads.append(dda.PointLoad(7)), "point load 0 refers to block 7"),
        (lambda s: edit_item(s.blocks, 0, "prescribed_dofs", 1), "block 0 prescribes unknowns outside its fixed model"),
    ],
    ids=["youngs", "friction", "time_step", "step_cut", "material-index", "load-block", "prescribed-fixed"],
)
def test_bad_scene_names_the_parameter(edit, message):
    scene = falling_square_scene()
    edit(scene)
    with pytest.raises(ValueError, match=message):
        dda.World(scene)


def test_empty_scene():
    with pytest.raises(ValueError, match="no blocks"):
        dda.World(dda.Scene())


def test_out_of_range_is_index_error():
    world = dda.World(falling_square_scene())
    with pytest.raises(IndexError, match="point load 0 does not exist"):
        world.set_point_load(0, (0, -1))
    loaded = dda.World(dda.scenes.compressed_block(1e5))
    with pytest.raises(IndexError, match="point load 1 does not exist"):
        loaded.set_point_load(1, (0, -1))
    with pytest.raises(IndexError):
        loaded.set_point_load(-1, (0, -1))
    with pytest.raises(IndexError, match="block 5 does not exist"):
        world.set_prescribed(5, 1, np.zeros(6))
    with pytest.raises(IndexError):
        world.point_load_position(0)
    with pytest.raises(IndexError):
        world.anchor_position(0)
    with pytest.raises(IndexError):
        world.block_vertices(2)
    with pytest.raises(IndexError):
        world.joint(0, 9)


def test_bad_controls_are_value_errors():
    world = dda.World(dda.scenes.compressed_block(1e5))
    with pytest.raises(ValueError, match="force must be finite"):
        world.set_point_load(0, (np.nan, 0))
    with pytest.raises(ValueError, match=r"settings.time_step = -?[0-9.e+]+ \(s\): must be finite"):
        world.set_time_step(-1.0)
    with pytest.raises(ValueError, match="penalty must be positive"):
        world.set_penalty(0.0)
    with pytest.raises(ValueError, match="prescribed unknowns outside its model"):
        world.set_prescribed(2, dda.dof_mask(dda.Dof.EPS_X), np.zeros(6))  # rigid plate has no strain
    with pytest.raises(ValueError, match="6-bit mask"):
        world.set_prescribed(1, 64, np.zeros(6))
    with pytest.raises(ValueError, match="6-bit mask"):
        dda.BlockSpec(box(0, 0, 1, 1), prescribed_dofs=-1)


def test_singular_pure_static_system_is_solver_error():
    scene = dda.Scene()
    scene.add_block(box(0, 0, 1, 1))  # one free deformable block, nothing holds it
    scene.settings.mode = dda.AnalysisMode.PureStatic
    world = dda.World(scene)
    h0 = world.state_hash()
    with pytest.raises(dda.SolverError) as info:
        world.step()
    err = info.value
    assert isinstance(err, RuntimeError)
    assert type(err).__name__ == "SolverError" and type(err).__module__ == "dda"
    assert err.step == 0
    assert err.block == 0
    assert err.contact == -1
    assert "singular system" in str(err) and "block 0" in str(err)
    assert "pure static" in str(err)
    # The world is left at the last good state.
    assert world.step_count == 0 and world.state_hash() == h0


def test_solver_error_names_the_step_and_block_later_in_a_run():
    # Block 1 is a rigid block moved by prescribed motion on all its unknowns (pure static,
    # nothing to solve for); block 0 is a fixed base far away. Releasing r0 after 3 steps
    # leaves r0 unrestrained: step 3 fails and names block 1 and the unknown.
    scene = dda.Scene()
    scene.add_block(box(-5, -1, -4, 0), model=dda.BlockModel.Fixed)
    scene.add_block(box(0, 0, 1, 1), model=dda.BlockModel.Rigid, prescribed_dofs=0b111,
                    prescribed_rate=[0.1, 0, 0, 0, 0, 0])
    scene.settings.mode = dda.AnalysisMode.PureStatic
    world = dda.World(scene)
    world.run(3)
    world.set_prescribed(1, dda.dof_mask(dda.Dof.U0, dda.Dof.V0), np.zeros(6))
    h = world.state_hash()
    with pytest.raises(dda.SolverError) as info:
        dda.run(world, 10, progress=False)
    assert info.value.step == 3
    assert info.value.block == 1
    assert "block 1 is not restrained in r0" in str(info.value)
    assert world.step_count == 3 and world.state_hash() == h


def test_solver_error_class():
    assert issubclass(dda.SolverError, RuntimeError)
    e = dda.SolverError("by hand")
    assert (e.step, e.block, e.contact) == (-1, -1, -1)  # defaults when raised from Python
    with pytest.raises(RuntimeError):
        raise e


def test_a_refusal_quoting_bytes_that_are_not_utf8_keeps_its_message(tmp_path):
    """The scene reader quotes what it refuses; bytes that are not UTF-8 in that quote used to turn
    the ValueError into a UnicodeDecodeError that hid the message."""
    path = tmp_path / "bad.json"
    path.write_bytes(b'{"format": "libdda-scene", "version": 1, "blocks": [], "x\xf4y": 1}')
    with pytest.raises(ValueError) as refused:
        dda.load_scene(str(path))
    assert not isinstance(refused.value, UnicodeDecodeError)
    assert "scene file: not valid JSON" in str(refused.value) and "\\xf4" in str(refused.value)
