# SPDX-License-Identifier: MIT
"""World.run for user scenes: a step count or a simulated time, an observer that may stop it, a
tqdm progress bar, and Ctrl-C between two steps leaving the state of the last finished step."""
from __future__ import annotations

import pytest

import dda


def _world():
    return dda.World(dda.scenes.incline(30.0, 20.0))


def test_steps_or_until_and_the_observer_stops_it():
    w = _world()
    last = w.run(40)
    assert w.step_count == 40 and last.step == 39
    w.run(until=0.1)
    assert w.time >= 0.1 - 1e-12 and w.step_count == 100
    seen = []
    w.run(steps=50, observer=lambda world, report: seen.append(report.step) or world.step_count < 105)
    assert w.step_count == 105 and seen == list(range(100, 105))
    assert w.run(0) is None
    for bad in ({}, {"steps": 3, "until": 1.0}, {"steps": -1}):
        with pytest.raises(ValueError, match="World.run"):
            w.run(**bad)


def test_a_progress_bar_when_asked(capsys):
    w = _world()
    w.run(20, progress=True)
    assert "20/20" in capsys.readouterr().err
    w.run(until=0.05, progress=True)
    err = capsys.readouterr().err
    assert "s simulated" in err and "TqdmWarning" not in err


def test_ctrl_c_stops_between_steps_with_the_state_intact():
    def interrupt(world, report):
        if world.step_count == 7:
            raise KeyboardInterrupt

    w = _world()
    with pytest.raises(KeyboardInterrupt):
        w.run(100, observer=interrupt, progress=True)
    straight = _world()
    straight.run(7)
    assert w.step_count == 7 and w.state_hash() == straight.state_hash()
    w.run(3)  # and it goes on from there
    straight.run(3)
    assert w.state_hash() == straight.state_hash()
