# SPDX-License-Identifier: MIT
"""dda.biaxial.force_balance: the grains' momentum balance over a step closes, and tells a
compacting specimen (top load carried by the inertia term) from a consolidated one."""
import subprocess
import sys
from pathlib import Path

import numpy as np

import dda
from dda.biaxial import force_balance

ROOT = Path(__file__).resolve().parents[2]


def servo_steps(test, steps):
    w = test.world
    w.set_prescribed(test.top_plate, 1 << int(dda.Dof.U0) | 1 << int(dda.Dof.R0), np.zeros(6))
    out = []
    for _ in range(steps):
        test.set_servo_loads(test.config.consolidation_stress)
        out.append(force_balance(test, w.step()))
    return out


def test_compacting_specimen_carries_the_top_load_in_its_inertia_term():
    test = dda.BiaxialTest(dda.BiaxialConfig())
    for b in servo_steps(test, 5):
        top = abs(b["top"][1])
        print(f"[measured] top {b['top'][1]:.1f}, bottom {b['bottom'][1]:.1f}, inertia {b['inertia'][1]:.1f}, "
              f"residual {b['residual'][1]:.2f} N/m")
        assert top > 1e3
        assert abs(b["residual"][1]) < 1e-2 * top  # the balance closes
        assert abs(b["residual"][0]) < 1e-2 * top
        assert b["inertia"][1] < -0.5 * top  # most of the top load goes into the inertia term ...
        assert abs(b["bottom"][1]) < 1e-2 * top  # ... none of it to the bottom plate yet


def test_consolidated_specimen_passes_the_load_to_the_bottom():
    test = dda.BiaxialTest(dda.BiaxialConfig())
    test.consolidate()
    (b,) = servo_steps(test, 1)
    top = abs(b["top"][1])
    print(f"[measured] consolidated: top {b['top'][1]:.1f}, bottom {b['bottom'][1]:.1f}, sides "
          f"{b['left'][1] + b['right'][1]:.1f}, inertia {b['inertia'][1]:.3f} N/m")
    assert abs(b["inertia"][1]) < 1e-3 * top
    assert abs(b["residual"][1]) < 1e-3 * top
    assert b["bottom"][1] > 0.5 * top  # the side plates' friction takes the rest


def test_example_prints_the_balance(tmp_path):
    test = dda.BiaxialTest(dda.BiaxialConfig())
    servo_steps(test, 3)
    path = tmp_path / "state.bin"
    dda.save_biaxial_checkpoint(test, str(path))
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "force_balance.py"), str(path), "--steps", "2"],
                         capture_output=True, text=True, check=True).stdout
    print(out)
    assert out.count("= inertia") == 2
    assert "step 3 " in out and "step 4 " in out


def test_loading_faster_than_the_inertia_term_lets_through(tmp_path):
    """--load: in the paper's consolidated specimen at the run's time step nearly all of the top
    plate's load reaches the bottom plate; at a time step 100x smaller (1e-5 s, that of the d = 2 mm
    run), the same plate travel per step goes largely into the grains' inertia term (static mode's
    drag 2 m d / dt^2): measured 0.7 % and 44 % of the top load."""
    test = dda.BiaxialTest(dda.BiaxialConfig())
    test.consolidate()
    path = tmp_path / "consolidated.bin"
    dda.save_biaxial_checkpoint(test, str(path))

    def bottom_share(dt=None):
        t, _ = dda.load_biaxial_checkpoint(str(path))
        w = t.world
        if dt is not None:
            w.set_time_step(dt)
        t.prescribe_shear_step()
        report = w.step()
        b = force_balance(t, report)
        assert abs(b["residual"][1]) < 1e-2 * abs(b["top"][1])
        assert t.sigma1_bottom == b["bottom"][1] / t.width  # BiaxialSample.sigma1_bottom_Pa's source
        assert t.sample(report).sigma1_bottom_Pa == t.sigma1_bottom
        return -b["bottom"][1] / b["top"][1], b["inertia"][1] / b["top"][1], b["dt_s"]

    run_share, run_inertia, run_dt = bottom_share()
    small_share, small_inertia, small_dt = bottom_share(run_dt / 100)
    print(f"[measured] dt {run_dt:.3e} s: bottom / top {run_share:.3f}, inertia / top {run_inertia:.3f}; "
          f"dt {small_dt:.3e} s: bottom / top {small_share:.3f}, inertia / top {small_inertia:.3f}")
    assert run_share > 0.8 and abs(run_inertia) < 0.1
    assert small_inertia > 0.3 and small_share < 0.6
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "force_balance.py"), str(path), "--steps", "2", "--load"],
                         capture_output=True, text=True, check=True).stdout
    print(out)
    assert "loading" in out and out.count("bottom / top") == 2


def test_balance_closes_in_dynamic_loading():
    """In dynamic mode at velocity_ratio r the stored velocity is r (2 d / dt - v0): the inertia
    term 2 m (v / r - d / dt) / dt closes the balance within 3 N/m of a 20 kN/m top load (the
    undivided v left 60-150 N/m)."""
    test = dda.BiaxialTest(dda.BiaxialConfig())
    test.consolidate()
    test.set_loading_velocity_ratio(0.5)
    w = test.world
    assert w.settings.mode == dda.AnalysisMode.Dynamic
    for _ in range(4):
        test.prescribe_shear_step()
        b = force_balance(test, w.step())
        top = abs(b["top"][1])
        print(f"[measured] dynamic r = 0.5: top {b['top'][1]:.1f}, bottom {b['bottom'][1]:.1f}, inertia "
              f"{b['inertia'][1]:.1f}, residual {b['residual'][1]:.2f} N/m")
        assert abs(b["residual"][1]) < 1e-3 * top  # the undivided v left 60-150 N/m of 20,500
