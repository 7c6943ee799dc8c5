# SPDX-License-Identifier: MIT
"""State arrays are read-only numpy views of the World's memory: no copy, tied to the World's
lifetime, always showing the current state."""
from __future__ import annotations

import gc
import math
import weakref

import numpy as np
import pytest

import dda
from conftest import falling_square_scene

VIEWS = {
    # name: (dtype, shape from (N, V))
    "vertices": (np.float64, lambda n, v: (v, 2)),
    "vertex_begin": (np.int32, lambda n, v: (n + 1,)),
    "centroids": (np.float64, lambda n, v: (n, 2)),
    "initial_centroids": (np.float64, lambda n, v: (n, 2)),
    "stresses": (np.float64, lambda n, v: (n, 3)),
    "velocities": (np.float64, lambda n, v: (n, 6)),
    "displacements": (np.float64, lambda n, v: (n, 6)),
    "rotations_rad": (np.float64, lambda n, v: (n,)),
    "areas": (np.float64, lambda n, v: (n,)),
    "contact_forces": (np.float64, lambda n, v: (n, 2)),
}


@pytest.fixture
def world():
    w = dda.World(dda.scenes.granular_box(3, 3))
    w.run(2)
    return w


@pytest.mark.parametrize("name", sorted(VIEWS))
def test_view_is_zero_copy_and_read_only(world, name):
    arr = getattr(world, name)
    dtype, shape = VIEWS[name]
    assert isinstance(arr, np.ndarray)
    assert arr.dtype == dtype
    assert arr.shape == shape(world.block_count, world.vertex_count)
    assert not arr.flags.owndata
    assert not arr.flags.writeable
    assert arr.base is world  # the World owns the memory and is kept alive by the view
    again = getattr(world, name)
    assert again.ctypes.data == arr.ctypes.data  # the same memory each time, no copy
    assert np.shares_memory(arr, again)
    with pytest.raises(ValueError):
        arr[0] = 0
    with pytest.raises(ValueError):
        arr.setflags(write=True)  # numpy refuses: the array does not own its memory


def test_views_follow_the_state_without_refetching():
    world = dda.World(falling_square_scene())
    vertices, centroids, velocities, displacements = (
        world.vertices, world.centroids, world.velocities, world.displacements)
    before = [np.array(a) for a in (vertices, centroids, velocities)]
    world.step()
    world.step()
    for view, old in zip((vertices, centroids, velocities), before):
        assert not np.array_equal(view, old)  # the same array object now shows the new state
    np.testing.assert_array_equal(centroids, world.centroids)
    np.testing.assert_array_equal(vertices, world.vertices)
    assert velocities[1, 1] < 0  # falling
    assert displacements[1, 1] < 0
    assert centroids[1, 1] < before[1][1, 1]
    assert centroids[1, 1] == pytest.approx(dda.polygon_moments(world.block_vertices(1)).centroid[1])


def test_rotation_and_stress_views_follow_the_state():
    spin = dda.World(dda.scenes.spinning_square(2 * math.pi, 1e-3, True))
    rot = spin.rotations_rad
    spin.run(250)  # a quarter turn
    assert rot[0] == pytest.approx(math.pi / 2, rel=1e-3)
    assert spin.areas[0] == pytest.approx(1.0, rel=1e-9)  # exact rotation keeps the area

    press = dda.World(dda.scenes.compressed_block(1e5))
    stress = press.stresses
    assert stress[1, 1] == 0
    press.run(300)
    assert stress[1, 1] == pytest.approx(-1e5, rel=0.01)  # sigma_y = -P / L, compression negative


def test_block_vertices_is_a_slice_of_vertices(world):
    vb = world.vertex_begin
    assert vb[0] == 0 and vb[-1] == world.vertex_count
    assert np.all(np.diff(vb) >= 3)
    allv = world.vertices
    for i in range(world.block_count):
        bv = world.block_vertices(i)
        assert not bv.flags.owndata and not bv.flags.writeable
        assert bv.base is world
        np.testing.assert_array_equal(bv, allv[vb[i]:vb[i + 1]])
        assert np.shares_memory(bv, allv)
        assert world.areas[i] == pytest.approx(dda.polygon_moments(bv).area, rel=1e-12)


def test_view_keeps_world_alive():
    world = dda.World(falling_square_scene())
    world.run(3)
    ref = weakref.ref(world)
    view = world.vertices
    expected = np.array(view)
    del world
    gc.collect()
    assert ref() is not None  # alive through view.base
    np.testing.assert_array_equal(view, expected)
    assert isinstance(view.base, dda.World)
    del view
    gc.collect()
    assert ref() is None  # and freed with the last view
