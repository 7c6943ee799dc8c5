# SPDX-License-Identifier: MIT
"""Scene files and checkpoints from Python: the same format and the same bits as C++."""
from __future__ import annotations

import json

import pytest

import dda


def test_scene_file_round_trip_is_exact(tmp_path):
    scene = dda.scenes.compressed_block(1.2345678901234567e5)
    path = tmp_path / "scene.json"
    dda.save_scene(scene, str(path))
    data = json.loads(path.read_text())
    assert data["format"] == "libdda-scene"
    assert data["version"] == dda.SCENE_FORMAT_VERSION
    assert len(data["blocks"]) == 3
    back = dda.load_scene(str(path))
    a, b = dda.World(scene), dda.World(back)
    a.run(10)
    b.run(10)
    assert a.state_hash() == b.state_hash()
    assert dda.scene_from_json(dda.scene_to_json(scene)).point_loads[0].force[1] == scene.point_loads[0].force[1]


def test_scene_file_refusal_names_the_field():
    text = '{"format": "libdda-scene", "version": 1, "blocks": [{"vertices": [[0, 0], [1, 0], [1, "x"]]}]}'
    with pytest.raises(ValueError, match=r"blocks\[0\]\.vertices\[2\]\[1\]"):
        dda.scene_from_json(text)
    with pytest.raises(ValueError, match="no such setting"):
        dda.scene_from_json('{"format": "libdda-scene", "version": 1, "blocks": [], "settings": {"dtt": 1}}')


def test_world_checkpoint_resumes_bit_identically(tmp_path):
    straight = dda.World(dda.scenes.granular_box(4, 4))
    straight.run(80)
    first = dda.World(dda.scenes.granular_box(4, 4))
    first.run(30)
    path = tmp_path / "world.ckpt"
    dda.save_checkpoint(first, str(path))
    resumed = dda.load_checkpoint(str(path))
    assert resumed.state_hash() == first.state_hash()
    resumed.run(50)
    assert resumed.step_count == 80
    assert resumed.state_hash() == straight.state_hash()
    path.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="checkpoint"):
        dda.load_checkpoint(str(path))


def test_biaxial_checkpoint_resumes_mid_protocol(tmp_path):
    def config():
        c = dda.BiaxialConfig()
        c.strain_per_step = 5e-5
        c.protocol = [dda.ProtocolSegment.load_to_strain(0.002), dda.ProtocolSegment.unload_to_deviator(20e3)]
        return c

    straight = dda.BiaxialTest(config())
    straight.consolidate()
    straight.run_protocol()

    first = dda.BiaxialTest(config())
    first.consolidate()
    path = tmp_path / "biaxial.ckpt"

    class Stop(Exception):
        pass

    def observe(s):
        if s.segment == 0 and s.eps1 >= 0.001:
            dda.save_biaxial_checkpoint(first, str(path), "note")
            raise Stop()

    with pytest.raises(Stop):
        first.run_protocol(observe)
    resumed, extra = dda.load_biaxial_checkpoint(str(path))
    assert extra == "note"
    resumed.run_protocol()
    assert resumed.world.state_hash() == straight.world.state_hash()
    assert len(resumed.history) == len(straight.history)
