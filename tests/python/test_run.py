# SPDX-License-Identifier: MIT
"""End to end: ``python -m dda.biaxial`` (in process) runs a short test (5e-5 strain per step;
load to 0.2 %, unload to 20 kPa, reload to 0.4 %), writes the run folder, the figures and
report.md; ``dda.load_run`` reads it back; the figures' content is checked against the
history; the VTK export is re-read with meshio; ``python -m dda.shear_zone`` runs on it.
Plus every exception path of load_run and the scripts."""
from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

import dda  # noqa: E402
import dda.analysis as an  # noqa: E402
import dda.biaxial as script  # noqa: E402
import dda.plot as dplot  # noqa: E402
import dda.shear_zone as shear_zone  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
PROTOCOL = {"segments": [{"load_to_strain": 0.002}, {"unload_to_deviator": 20000}, {"load_to_strain": 0.004}]}
FIGURES = ["fig4_stress_strain.png", "fig2_configuration_consolidated.png", "fig2_configuration_peak.png",
           "fig3_configuration_residual.png", "fig_porosity_map.png", "fig6_packing.png", "fig_rotation_field.png",
           "fig_local_strain.png"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("biaxial")
    proto = root / "protocol.json"
    proto.write_text(json.dumps(PROTOCOL))
    out = root / "run"
    code = script.main(["--out", str(out), "--strain-per-step", "5e-5", "--protocol", str(proto),
                        "--frame-every", "40", "--quiet", "--vtk"])
    assert code == 0
    return out


@pytest.fixture(scope="module")
def run(run_dir):
    return dda.load_run(run_dir)


# The run folder ----------------------------------------------------------------------------

def test_run_folder_written(run_dir):
    for name in ["history.csv", "summary.json", "report.md", *FIGURES]:
        assert (run_dir / name).is_file(), name
    frames = sorted(p.name for p in (run_dir / "frames").iterdir())
    assert "frame_000000.json" in frames and "frame_000040.json" in frames
    assert not any(n.endswith(".tmp") for n in frames)


def test_frames_written_before_the_angles_carried_their_unit_still_read(run_dir, tmp_path):
    path = sorted((run_dir / "frames").glob("frame_*.json"))[-1]
    data = json.loads(path.read_text())
    data["particles"]["rotation"] = data["particles"].pop("rotation_rad")
    legacy = tmp_path / path.name
    legacy.write_text(json.dumps(data))
    np.testing.assert_array_equal(dda.read_frame(legacy).rotation_rad, dda.read_frame(path).rotation_rad)
    assert np.abs(dda.read_frame(path).rotation_rad).max() > 0


def test_load_run_reads_history_summary_frames(run):
    h = run.history
    assert list(h)[:6] == ["step", "segment", "sigma1_Pa", "sigma3_Pa", "q_Pa", "eps1"]
    assert h["step"].dtype == np.int64 and h["converged"].dtype == bool
    n = len(run)
    assert n == run.summary["steps"] and np.array_equal(h["step"], np.arange(n))
    assert set(h["segment"]) == {-1, 0, 1, 2}
    assert h["eps1"].max() >= 0.004
    # Frames: every 40 steps, after consolidation, at the peak and at the end.
    s = run.summary
    cons_step = s["consolidation_steps"] - 1
    peak_step = int(h["step"][run.peak_row()])
    assert {0, 40, cons_step, peak_step, n - 1} <= set(run.frames)
    assert run.frames == sorted(run.frames)
    f = run.frame(-1)
    assert isinstance(f, dda.FrameData) and f.step == n - 1 and run.frame(-1) is f  # read once, kept
    assert f.particle_count == 50 and f.xy.shape == (f.vertex_begin[-1], 2) and f.stress.shape == (50, 3)
    assert f.eps1 == pytest.approx(h["eps1"][-1], rel=1e-6) and f.q == pytest.approx(h["q_Pa"][-1], rel=1e-6)
    assert f.width == pytest.approx(h["width_m"][-1], rel=1e-6)
    assert len(f.polygons()) == 50 and f.polygons()[0].shape == (11, 2)
    snap = run.snapshot(-1)
    assert isinstance(snap, an.Snapshot) and snap.particle_count == 50
    assert snap.contact_count == len(f.contacts["a"])
    kf = run.key_frames()
    assert run.frames[kf["consolidated"]] == cons_step and run.frames[kf["peak"]] == peak_step
    assert kf["residual"] == len(run.frames) - 1
    assert "Run(" in repr(run) and "FrameData(" in repr(f)


def test_saved_history_matches_a_live_run(run):
    """The same config from Python gives the same history as the saved run (determinism)."""
    c = dda.BiaxialConfig(strain_per_step=5e-5, protocol=dda.parse_protocol(json.dumps(PROTOCOL)))
    t = dda.BiaxialTest(c)
    t.consolidate()
    t.run_protocol()
    h = t.history
    assert len(h) == len(run)
    np.testing.assert_allclose(run.history["q_Pa"], h["q_Pa"], rtol=1e-8, atol=1e-3)  # csv keeps 9 digits
    np.testing.assert_allclose(run.history["eps_v"], h["eps_v"], rtol=1e-8, atol=1e-12)


def test_summary_json_has_biaxial_sands_keys(run):
    s = run.summary
    assert set(s) == {"particles", "run_settings", "steps", "simulated_time_s", "set_time_step_s",
                      "consolidation_steps", "wall_seconds", "stage_seconds", "state_hash",
                      "steps_with_cuts", "unconverged_steps", "friction_unsettled_steps", "friction_solves",
                      "consolidated", "first_peak", "peak", "first_collapse",
                      "residual", "largest_dilation", "dilatancy_onset_fraction_of_peak",
                      "elastic_axial_strain_to_peak", "sigma3_servo", "largest_grain_area_change", "loops",
                      "warnings", "vs_paper"}
    summ = run.summarize(200e3)
    rows = dda.paper_comparison(summ)
    assert [r["quantity"] for r in s["vs_paper"]] == [q for q, _, _ in rows]
    assert [r["paper"] for r in s["vs_paper"]] == [46, 46, 0.466, 0.466, 0.19, 0.38, 0.5, 0.5, -0.02, -0.02, -0.12, 0.001]
    assert s["peak"]["q_Pa"] == pytest.approx(summ.peak_q, rel=1e-6)
    assert s["first_peak"]["q_Pa"] == pytest.approx(summ.first_peak.q_Pa, rel=1e-6)
    assert s["vs_paper"][1]["model"] == pytest.approx(summ.phi_peak_deg, rel=1e-6)
    assert s["consolidated"]["packing"]["lattice_bonds_closed"] == s["consolidated"]["packing"]["lattice_bonds"] == 119
    assert s["sigma3_servo"]["largest_deviation"] < 0.02
    assert len(s["loops"]) == len(summ.loops) == 1
    assert 0 < s["elastic_axial_strain_to_peak"] < 0.01
    assert s["run_settings"] == {"sigma3_Pa": 200e3, "consolidation_stress_Pa": 200e3, "strain_per_step": 5e-5,
                                 "particle_friction_deg": 25, "plate_friction_deg": 2, "plate_density_kg_m3": 26.5,
                                 "consolidation_velocity_ratio": 0, "loading_velocity_ratio": 0,
                                 "time_step_hold_iterations": 0, "prediction_iterations": 6,
                                 "threads": 2, "friction_settle_limit": 20,
                                 "friction_settle_tolerance": 1e-6, "blas": dda.blas_description(),
                                 "perturbation": {"position_m": 0, "rotation_rad": 0, "seed": 1},
                                 "layout": s["run_settings"]["layout"]}
    assert s["run_settings"]["layout"]["closed_lattice"] is True
    h = run.history
    assert s["friction_solves"] == int(h["friction_solves"].sum()) > 0  # the settling ran, and history.csv has it
    assert s["friction_unsettled_steps"] == int((~h["friction_settled"]).sum())


def test_report_has_the_table_and_figures(run_dir, run):
    text = (run_dir / "report.md").read_text()
    assert "| quantity | paper | this model |" in text
    for q, paper, _ in dda.paper_comparison(run.summarize(200e3)):
        assert f"| {q} | " in text
    for name in FIGURES:
        assert f"![{name}]({name})" in text
    assert "Band theories:" in text and "force balance" in text


def test_history_to_samples_roundtrip(run):
    a = dda.history_to_samples(run.history)
    assert a.dtype == dda.BiaxialSample.dtype
    np.testing.assert_array_equal(a["q_Pa"], run.history["q_Pa"])
    cols = dda.history_columns(a)
    np.testing.assert_array_equal(cols["q_Pa"], run.history["q_Pa"])
    with pytest.raises(ValueError, match="missing column"):
        dda.history_columns({"q": [1.0]})
    with pytest.raises(TypeError, match="expected a Run"):
        dda.history_columns(3)
    with pytest.raises(ValueError, match="structured array"):
        dda.history_columns(np.zeros(3))


# Exception paths of load_run ------------------------------------------------------------------

def test_load_run_errors(tmp_path, run_dir):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        dda.load_run(tmp_path / "nothing")
    with pytest.raises(FileNotFoundError, match="no history.csv"):
        dda.load_run(tmp_path)
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "history.csv").write_text("step,q_Pa\n0,1\n1\n")
    with pytest.raises(ValueError, match="row 3 has 1 cells"):
        dda.load_run(bad)
    (bad / "history.csv").write_text("step,q_Pa\n0,x\n")
    with pytest.raises(ValueError, match="row 2: not a number"):
        dda.load_run(bad)
    (bad / "history.csv").write_text("")
    with pytest.raises(ValueError, match="empty"):
        dda.load_run(bad)
    copy = tmp_path / "copy"
    shutil.copytree(run_dir, copy, ignore=shutil.ignore_patterns("vtk", "*.png"))
    r = dda.load_run(copy)
    with pytest.raises(IndexError, match="out of range"):
        r.frame(len(r.frames))
    (copy / "frames" / "frame_000000.json").write_text("{not json")
    with pytest.raises(ValueError, match="frame_000000.json: not valid JSON"):
        dda.load_run(copy).frame(0)
    (copy / "frames" / "frame_000000.json").write_text(json.dumps({"step": 0, "eps1": 0, "q": 0, "box": [0, 1, 0, 1],
                                                                    "contacts": {}}))
    with pytest.raises(ValueError, match='missing field "particles"'):
        dda.load_run(copy).frame(0)
    data = json.loads((copy / "frames" / "frame_000040.json").read_text())
    del data["contacts"]["normal"]
    (copy / "frames" / "frame_000040.json").write_text(json.dumps(data))
    with pytest.raises(ValueError, match='contacts: missing array "normal"'):
        dda.load_run(copy).frame(list(r.frames).index(40))
    noframes = tmp_path / "noframes"
    noframes.mkdir()
    shutil.copy(run_dir / "history.csv", noframes / "history.csv")
    r = dda.load_run(noframes)
    assert r.frames == [] and r.summary is None
    with pytest.raises(IndexError, match="no frames"):
        r.nearest_frame(0)
    assert script.main(["--from-run", str(noframes)]) == 1  # the analysis needs two frames


def test_script_error_exit_codes(tmp_path, capsys):
    assert script.main(["--out", str(tmp_path / "r"), "--protocol", str(tmp_path / "none.json"), "-q"]) == 1
    assert "cannot open" in capsys.readouterr().err
    assert script.main(["--out", str(tmp_path / "r"), "--sigma3", "-5", "-q"]) == 1
    assert "biaxial.sigma3 = -5 (Pa)" in capsys.readouterr().err
    assert script.main(["--from-run", str(tmp_path / "missing")]) == 1
    with pytest.raises(ValueError, match="frame_every must be >= 0"):
        script.run_test(dda.BiaxialConfig(), tmp_path / "r", frame_every=-1)
    with pytest.raises(SystemExit):
        script.build_parser().parse_args(["--order", "x"])


def test_script_defaults_are_biaxial_sands():
    args = script.build_parser().parse_args([])
    c = script.config_from_args(args)
    d = dda.BiaxialConfig()
    assert (args.diameter, args.order, args.rows, args.long_row, args.frame_every) == (0.02, 11, 11, 5, 250)
    assert (c.particle_friction_deg, c.plate_friction_deg, c.sigma3, c.strain_per_step) == (
        d.particle_friction_deg, d.plate_friction_deg, d.sigma3, d.strain_per_step)
    assert c.protocol == d.protocol and c.particle_model == dda.BlockModel.Deformable
    c2 = script.config_from_args(script.build_parser().parse_args(["--fill-paper-box-2mm", "--rigid"]))
    assert (c2.layout.long_row, c2.layout.rows, c2.particle_model) == (50, 111, dda.BlockModel.Rigid)
    assert (c.consolidation_velocity_ratio, c.plate_density) == (d.consolidation_velocity_ratio, d.plate_density)
    c3 = script.config_from_args(script.build_parser().parse_args(
        ["--consolidation-velocity-ratio", "0.9", "--plate-density", "26.5"]))
    assert (c3.consolidation_velocity_ratio, c3.plate_density) == (0.9, 26.5)
    assert (c.settings.mode, c.settings.time_step_hold_iterations) == (dda.AnalysisMode.Static, 0)
    c4 = script.config_from_args(script.build_parser().parse_args(
        ["--loading-velocity-ratio", "0.9", "--time-step-hold", "6"]))
    assert (c4.loading_velocity_ratio, c4.settings.time_step_hold_iterations) == (0.9, 6)
    t4 = dda.BiaxialTest(c4)  # the protocol in dynamic mode; the world consolidates in static mode first
    assert (t4.config.loading_velocity_ratio, t4.config.settings.mode) == (0.9, dda.AnalysisMode.Static)
    assert t4.world.settings.mode == dda.AnalysisMode.Static
    c4.loading_velocity_ratio = 1.5
    with pytest.raises(ValueError, match="loading_velocity_ratio"):
        dda.BiaxialTest(c4)


def _cpp_biaxial_sand() -> Path | None:
    exe = Path(os.environ.get("DDA_CPP_BUILD_DIR", REPO / "build")) / "examples" / "biaxial_sand"
    if not exe.is_file() or not os.access(exe, os.X_OK):
        return None
    # biaxial_sand's own sources (another example's edit relinks only that example)
    sources = [p for d in ("libdda/src", "libdda/src/solver", "libdda/include/dda") for p in (REPO / d).glob("*")
               if p.is_file() and p.suffix in (".cpp", ".h")] + [REPO / "examples" / "biaxial_sand.cpp"]
    if sources and max(p.stat().st_mtime for p in sources) > exe.stat().st_mtime:
        return None  # stale
    return exe


def _cpp_biaxial_sand_and_protocol(tmp_path, strain):
    """The fresh biaxial_sand (else the test is skipped) and a protocol file loading to `strain`."""
    exe = _cpp_biaxial_sand()
    if exe is None:
        pytest.skip("examples/biaxial_sand not built (or older than the sources)")
    proto = tmp_path / "p.json"
    proto.write_text(json.dumps({"segments": [{"load_to_strain": strain}]}))
    return exe, proto


def test_same_run_folder_as_the_cpp_example(run_dir, tmp_path):
    """history.csv and the frames written through the bindings are the C++ example's, byte for
    byte (but for the step_seconds column). Runs where biaxial_sand is built and fresh."""
    exe = _cpp_biaxial_sand()
    if exe is None:
        pytest.skip("examples/biaxial_sand not built (or older than the sources)")
    proto = tmp_path / "p.json"
    proto.write_text(json.dumps(PROTOCOL))
    subprocess.run([str(exe), "-o", str(tmp_path / "cpp"), "--strain-per-step", "5e-5", "--protocol", str(proto),
                    "--frame-every", "40", "-q"], check=True, capture_output=True, timeout=120)
    py = [line.rsplit(",", 1)[0] for line in (run_dir / "history.csv").read_text().splitlines()]
    cpp = [line.rsplit(",", 1)[0] for line in (tmp_path / "cpp" / "history.csv").read_text().splitlines()]
    assert py == cpp
    assert (run_dir / "frames" / "frame_000040.json").read_text() == (tmp_path / "cpp" / "frames" / "frame_000040.json").read_text()
    py_summary = json.loads((run_dir / "summary.json").read_text())
    cpp_summary = json.loads((tmp_path / "cpp" / "summary.json").read_text())
    assert py_summary["run_settings"] == cpp_summary["run_settings"]


def test_cpp_resume_with_rigid_grains(tmp_path):
    """biaxial_sand --resume --rigid continues a checkpoint's run with rigid grains: the history
    before the checkpoint is kept, the steps after it differ from the deformable run's, and the
    run's checkpoints rebuild the rigid model."""
    exe, proto = _cpp_biaxial_sand_and_protocol(tmp_path, 0.004)
    out = tmp_path / "run"
    common = ["-q", "--frame-every", "0"]
    subprocess.run([str(exe), "-o", str(out), "--strain-per-step", "5e-5", "--protocol", str(proto),
                    "--checkpoint-every", "50", *common], check=True, capture_output=True, timeout=120)
    straight = (out / "history.csv").read_text().splitlines()
    test, _ = dda.load_biaxial_checkpoint(str(out / "checkpoint.bin"))
    at = test.world.step_count  # the last checkpoint's step (within the loading)
    assert test.config.particle_model == dda.BlockModel.Deformable and at >= 100
    table = subprocess.run([str(exe), "-o", str(out), "--resume", "--rigid", "--checkpoint-every", "5", *common],
                           check=True, capture_output=True, text=True, timeout=120).stdout
    assert [line.split()[-1] for line in table.splitlines() if line.startswith("elastic strain")] == ["n/a"]
    resumed = (out / "history.csv").read_text().splitlines()
    cut = lambda rows: [r.rsplit(",", 1)[0] for r in rows]  # noqa: E731 (without step_seconds)
    assert cut(resumed[:at + 1]) == cut(straight[:at + 1])  # the header and the steps before it
    assert cut(resumed[at + 2:at + 12]) != cut(straight[at + 2:at + 12])
    back, _ = dda.load_biaxial_checkpoint(str(out / "checkpoint.bin"))
    assert back.config.particle_model == dda.BlockModel.Rigid and back.world.step_count > at
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == len(resumed) - 1
    assert summary["elastic_axial_strain_to_peak"] is None  # rigid grains: no elastic strain to read
    assert any(w.startswith(f"step {at}: particles deformable -> rigid from here on") for w in summary["warnings"])


def test_rigid_grains_have_no_elastic_strain(tmp_path, capsys):
    """python -m dda.biaxial --rigid: the grains' elastic strain is null in summary.json (their
    stress is zero, not a strain) and n/a in the table; the other figures are numbers."""
    proto = tmp_path / "p.json"
    proto.write_text(json.dumps({"segments": [{"load_to_strain": 0.001}]}))
    out = tmp_path / "rigid"
    assert script.main(["--out", str(out), "--rigid", "--strain-per-step", "5e-5", "--protocol", str(proto),
                        "--frame-every", "0", "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["elastic_axial_strain_to_peak"] is None
    rows = {r["quantity"]: r["model"] for r in summary["vs_paper"]}
    assert rows.pop("elastic strain, consolidation to largest peak") is None
    assert all(isinstance(v, float) for v in rows.values())
    printed = capsys.readouterr().out
    assert [line.split()[-1] for line in printed.splitlines() if line.startswith("elastic strain")] == ["n/a"]
    assert math.isnan(dda.load_run(out).summarize().elastic_axial_strain_to_peak)


def test_cpp_time_step_option(tmp_path):
    """biaxial_sand --time-step sets the first and largest dt (grains smaller than the paper's
    need a smaller one: docs/d2mm.md), and refuses a step that is not positive."""
    exe, proto = _cpp_biaxial_sand_and_protocol(tmp_path, 0.001)
    out = tmp_path / "run"
    subprocess.run([str(exe), "-o", str(out), "--time-step", "2e-4", "--protocol", str(proto), "--checkpoint-every", "20",
                    "-q", "--frame-every", "0"], check=True, capture_output=True, timeout=120)
    test, _ = dda.load_biaxial_checkpoint(str(out / "checkpoint.bin"))
    assert test.config.settings.max_time_step == 2e-4 and test.world.time_step <= 2e-4
    bad = subprocess.run([str(exe), "-o", str(tmp_path / "bad"), "--time-step", "0"], capture_output=True, text=True,
                         timeout=30)
    assert bad.returncode == 2 and "settings.time_step = 0 (s): must be finite and in [1e-09, 1000]" in bad.stderr


# Figures: content against the history ------------------------------------------------------------

def test_stress_strain_figure_content(run):
    fig = dplot.stress_strain(run)
    axq, axv = fig.axes
    assert axq.get_ylabel() == "deviator q = sigma1 - sigma3 (kPa)"
    assert axv.get_ylabel() == "volume strain eps_v (%), compression +"
    assert axv.get_xlabel() == "axial strain eps1 (%)"
    assert axq.get_shared_x_axes().joined(axq, axv)
    h = run.history
    shear = h["segment"] >= 0
    shear[np.argmax(shear) - 1] = True  # the curves start at the consolidated state
    segments = len(set(h["segment"][h["segment"] >= 0]))
    curves = [ln for ln in axq.get_lines() if ln.get_linestyle() == "-" and len(ln.get_xdata()) > 1]
    assert len(curves) == segments == 3
    x = np.concatenate([ln.get_xdata() for ln in curves])
    y = np.concatenate([ln.get_ydata() for ln in curves])
    assert x.max() == pytest.approx(100 * h["eps1"][shear].max())
    assert y.max() == pytest.approx(h["q_Pa"][shear].max() / 1e3)
    v = np.concatenate([ln.get_ydata() for ln in axv.get_lines() if ln.get_linestyle() == "-" and len(ln.get_xdata()) > 1])
    assert v.min() == pytest.approx(100 * h["eps_v"][shear].min()) and v.max() == pytest.approx(100 * h["eps_v"][shear].max())
    assert [t.get_text() for t in axq.texts] == ["loop 1"]
    (bottom,) = [ln for ln in axq.get_lines() if ln.get_linestyle() == "--"]  # the bottom plate's q
    rows = np.arange(np.argmax(shear), len(h["segment"]))
    assert np.allclose(bottom.get_ydata(), (h["sigma1_bottom_Pa"][rows] - h["sigma3_Pa"][rows]) / 1e3)
    assert np.all(bottom.get_ydata()[1:] < y.max() * 1.01)
    colors = {ln.get_color() for ln in curves}
    assert colors == {"tab:blue", "tab:orange"}
    plt.close(fig)
    with pytest.raises(ValueError, match="no shear part"):
        dplot.stress_strain({"segment": [-1, -1], "q_Pa": [0, 1], "eps1": [0, 0], "eps_v": [0, 0]})


def test_bottom_plate_q(run):
    h = run.history
    assert np.array_equal(dda.bottom_plate_q(run), h["sigma1_bottom_Pa"] - h["sigma3_Pa"])
    bare = dda.bottom_plate_q({"segment": [0, 0], "q_Pa": [1.0, 2.0], "eps1": [0, 0], "eps_v": [0, 0]})
    assert bare.shape == (2,) and np.isnan(bare).all()


def test_compare_stress_strain_draws_each_run(run, tmp_path):
    h = run.history
    half = {k: (v * 0.5 if k in ("q_Pa", "sigma1_bottom_Pa", "sigma3_Pa") else v) for k, v in h.items()}
    fig = dplot.compare_stress_strain({"run": run, "half": half}, out=tmp_path / "cmp.png")
    assert (tmp_path / "cmp.png").stat().st_size > 10_000
    axq, axv = fig.axes
    shear = h["segment"] >= 0
    solid = [ln for ln in axq.get_lines() if ln.get_linestyle() == "-"]
    dashed = [ln for ln in axq.get_lines() if ln.get_linestyle() == "--"]
    assert len(solid) == len(dashed) == 2 and len(axv.get_lines()) == 3  # (and the zero line)
    assert np.allclose(solid[0].get_ydata(), h["q_Pa"][shear] / 1e3)
    assert np.allclose(solid[1].get_ydata(), 0.5 * h["q_Pa"][shear] / 1e3)
    assert np.allclose(dashed[0].get_ydata(), (h["sigma1_bottom_Pa"][shear] - h["sigma3_Pa"][shear]) / 1e3)
    assert solid[0].get_color() == dashed[0].get_color() != solid[1].get_color()
    assert solid[0].get_label().startswith("run (peak ")
    plt.close(fig)
    with pytest.raises(ValueError, match="no histories"):
        dplot.compare_stress_strain({})
    with pytest.raises(ValueError, match="empty: the history has no shear part"):
        dplot.compare_stress_strain({"empty": {"segment": [-1], "q_Pa": [0], "eps1": [0], "eps_v": [0]}})


def test_plot_runs_prints_each_plates_peak(run_dir, run, tmp_path):
    example = Path(__file__).resolve().parents[2] / "examples" / "plot_runs.py"
    h = run.history
    from_step = int(h["step"][h["segment"] >= 0][10])
    out = subprocess.run([sys.executable, str(example), f"{run_dir}=all", f"{run_dir}=late", "--from-step",
                          str(from_step), "-o", str(tmp_path / "runs.png")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "runs.png").stat().st_size > 10_000
    lines = out.stdout.splitlines()
    keep = (h["segment"] >= 0) & (h["step"] >= from_step)
    k = int(np.argmax(h["q_Pa"][keep]))
    qb = h["sigma1_bottom_Pa"][keep] - h["sigma3_Pa"][keep]
    kb = int(np.argmax(qb))
    assert lines[0].startswith("all: ") and lines[1].startswith(f"late: {int(keep.sum())} steps")
    assert (f"top plate: peak q {h['q_Pa'][keep][k] / 1e3:.0f} kPa at eps1 {100 * h['eps1'][keep][k]:.2f} %"
            in lines[1])
    assert f"bottom plate: peak q {qb[kb] / 1e3:.0f} kPa" in lines[1]
    bad = subprocess.run([sys.executable, str(example), str(tmp_path / "none"), "-o", str(tmp_path / "x.png")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "does not exist" in bad.stderr
    late = subprocess.run([sys.executable, str(example), str(run_dir), "--from-step", "10000000", "-o",
                           str(tmp_path / "x.png")], capture_output=True, text=True)
    assert late.returncode == 2 and "no shear steps from step 10000000 on" in late.stderr


def test_configuration_figure_content(run, tmp_path):
    s0, s1 = run.snapshot(run.key_frames()["consolidated"]), run.snapshot(-1)
    ls = an.local_strain(s0, s1)
    band = an.detect_shear_bands(s1.centroid, an.band_indicator(ls))
    fig = dplot.configuration(s1, s0, band=band, out=tmp_path / "c.png", max_linewidth=4.0)
    assert (tmp_path / "c.png").stat().st_size > 10_000
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x (mm)" and ax.get_ylabel() == "y (mm)"
    polys = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(polys[0].get_paths()) == 50
    rot_deg = np.degrees(an.rotation_increments_rad(s0, s1))
    np.testing.assert_allclose(polys[0].get_array(), rot_deg)
    net = [c for c in ax.collections if isinstance(c, LineCollection)][0]
    bv = an.branch_vectors(s1)
    wall = an.closed(s1) & (s1.contacts["b"] < 0)
    assert len(net.get_segments()) == len(bv) + int(wall.sum())
    lw = np.asarray(net.get_linewidths())
    fmax = max(bv.normal_force.max(), s1.contacts["normal_force"][wall].max())
    assert lw.max() == pytest.approx(4.0)
    np.testing.assert_allclose(lw[: len(bv)], np.maximum(4.0 * bv.normal_force / fmax, 0.15))
    assert fig.axes[1].get_ylabel() == "rotation since reference (deg, CCW +)"  # the colour bar
    band_lines = [ln for ln in ax.get_lines() if ln.get_color() == "crimson"]
    assert len(band_lines) == 3 * len(band.bands)  # centre line and the two edges
    xmin, xmax, ymin, ymax = (1e3 * v for v in s1.box)
    for ln in band_lines:  # clipped to the box
        assert np.all(ln.get_xdata() >= xmin - 1e-6) and np.all(ln.get_xdata() <= xmax + 1e-6)
        assert np.all(ln.get_ydata() >= ymin - 1e-6) and np.all(ln.get_ydata() <= ymax + 1e-6)
    plt.close(fig)
    with pytest.raises(TypeError, match="expected a dda.analysis.Snapshot or dda.FrameData"):
        dplot.configuration(run.history)


def test_porosity_map_content(run):
    s = run.snapshot(-1)
    fig = dplot.porosity_map(run.frame(-1))
    ax = fig.axes[0]
    cells = ax.collections[0]
    vp = an.voronoi_porosity(s)
    assert len(cells.get_paths()) == 50
    np.testing.assert_allclose(cells.get_array(), vp.porosity)
    assert f"{vp.global_porosity:.3f}" in ax.get_title()
    assert fig.axes[1].get_ylabel() == "local porosity n_i = 1 - A_i / |V_i| (-)"
    assert ax.get_xlabel() == "x (mm)"
    plt.close(fig)


def test_packing_histograms_content(run):
    kf = run.key_frames()
    states = {"after consolidation": run.snapshot(kf["consolidated"]), "at residual": run.snapshot(-1)}
    fig = dplot.packing_histograms(states, bins=36)
    assert len(fig.axes) == 4
    rose, gaps = fig.axes[0], fig.axes[1]  # column by column: the rose, then the gaps
    assert rose.name == "polar" and gaps.name == "rectilinear" and fig.axes[2].name == "polar"
    bv = an.branch_vectors(states["after consolidation"])
    assert sum(p.get_height() for p in rose.patches) == pytest.approx(2 * len(bv))  # each line both ways
    pa = an.packing_angles(states["after consolidation"])
    assert sum(p.get_height() for p in gaps.patches) == len(pa.gaps_rad)
    assert gaps.get_xlabel() == "gap between adjacent centre lines (deg)" and gaps.get_ylabel() == "gaps (count)"
    assert "centre-line orientation (deg from horizontal)" in rose.get_xlabel()
    assert f"{len(bv)} pairs" in rose.get_title()
    plt.close(fig)
    with pytest.raises(ValueError, match="no states"):
        dplot.packing_histograms({})


def test_local_strain_and_rotation_fields(run):
    s0, s1 = run.snapshot(run.key_frames()["consolidated"]), run.snapshot(-1)
    fig = dplot.local_strain_field(s0, s1, "volumetric")
    ls = an.local_strain(s0, s1)
    np.testing.assert_allclose(fig.axes[0].collections[0].get_array(), 100 * ls.volumetric[ls.valid])
    assert fig.axes[1].get_ylabel() == "volumetric strain (%), compression +"
    plt.close(fig)
    fig = dplot.local_strain_field(s0, s1)
    assert fig.axes[1].get_ylabel() == "deviatoric strain eps_1 - eps_2 (%)"
    assert any(isinstance(c, LineCollection) for c in fig.axes[0].collections)  # principal directions
    plt.close(fig)
    fig = dplot.rotation_field(s0, s1)
    assert not any(isinstance(c, LineCollection) for c in fig.axes[0].collections)  # no force network
    plt.close(fig)
    with pytest.raises(ValueError, match="field must be 'deviatoric' or 'volumetric'"):
        dplot.local_strain_field(s0, s1, "shear")


# VTK ---------------------------------------------------------------------------------------------

def test_vtk_export_reads_back(run_dir, run):
    meshio = pytest.importorskip("meshio")
    vtk = run_dir / "vtk"
    pvd = (vtk / "particles.pvd").read_text()
    assert pvd.count("<DataSet ") == len(run.frames) and (vtk / "contacts.pvd").is_file()
    for i in (0, len(run.frames) - 1):
        f = run.frame(i)
        m = meshio.read(vtk / f"particles_{f.step:06d}.vtu")
        assert sum(len(b.data) for b in m.cells) == 50 and all(b.type == "polygon" for b in m.cells)
        assert m.cells[0].data.shape[1] == 11
        np.testing.assert_allclose(m.cell_data["rotation_rad"][0], f.rotation_rad)
        np.testing.assert_allclose(m.cell_data["stress"][0], f.stress)
        por = np.asarray(an.voronoi_porosity(f.snapshot()).porosity)
        np.testing.assert_allclose(m.cell_data["porosity"][0], por)
        np.testing.assert_allclose(m.points[:, :2], f.xy)
        c = meshio.read(vtk / f"contacts_{f.step:06d}.vtu")
        assert c.cells[0].type == "line" and len(c.cells[0].data) == len(f.contacts["a"])
        np.testing.assert_allclose(c.cell_data["normal_force"][0], f.contacts["normal_force"])
        np.testing.assert_array_equal(c.cell_data["state"][0], f.contacts["state"])


def test_vtk_export_errors(tmp_path, run_dir):
    import dda.vtk as dvtk

    shutil.copy(run_dir / "history.csv", tmp_path / "history.csv")
    with pytest.raises(ValueError, match="no frames to export"):
        dvtk.export_run(tmp_path)
    out = dvtk.export_run(run_dir, tmp_path / "v", frames=[0])
    assert len(out["particles"]) == 1 and out["particles_pvd"].is_file()


# shear_zone -------------------------------------------------------------------------------------

def test_shear_zone_script(run_dir, capsys):
    assert shear_zone.main([str(run_dir), "--window", "2"]) == 0
    out = run_dir / "shear_zone"
    for name in ("report.md", "bands.csv", "shear_band_evolution.png"):
        assert (out / name).is_file()
    rows = (out / "bands.csv").read_text().splitlines()
    run = dda.load_run(run_dir)
    start = run.key_frames()["consolidated"]
    assert len(rows) - 1 == len(range(start, len(run.frames) - 2, 2))
    assert rows[0].startswith("step_before,step_after,eps1_before")
    header = rows[0].split(",")
    for col in ("significant", "p_value", "statistic", "null_median", "null_q95", "null_q99", "reason"):
        assert col in header
    import csv
    table = list(csv.DictReader((out / "bands.csv").read_text().splitlines()))
    assert all(r["significant"] in ("0", "1") for r in table)
    assert all((r["significant"] == "1") == (r["reason"] == "") for r in table)
    n_sig = sum(r["significant"] == "1" for r in table)
    printed = capsys.readouterr().out
    assert f"{len(table)} windows, a significant band in {n_sig} (a candidate in" in printed
    text = (out / "report.md").read_text()
    assert "| steps | eps1 (%) |" in text and "![shear_band_evolution.png]" in text
    assert f"A significant band in {n_sig} of {len(table)} windows" in text
    assert "45 + phi/2" in text
    res = shear_zone.band_over_windows(run, 1)
    fig = dplot.shear_band_evolution([r["eps1_mid"] for r in res], [r["inclination_deg"] for r in res],
                                     [r["thickness_m"] for r in res], theory_deg={"45 + phi/2": 60.0})
    ax1, ax2 = fig.axes
    assert ax1.get_ylabel() == "band inclination to horizontal (deg)" and ax2.get_ylabel() == "band thickness (mm)"
    assert ax2.get_xlabel() == "axial strain eps1 at the middle of the window (%)"
    assert ax1.get_ylim() == (0, 90)
    plt.close(fig)


def test_shear_zone_errors(tmp_path, run_dir, capsys):
    assert shear_zone.main([str(tmp_path / "none")]) == 1
    assert "does not exist" in capsys.readouterr().err
    run = dda.load_run(run_dir)
    with pytest.raises(ValueError, match="window must be at least 1"):
        shear_zone.windows(run, 0)
    with pytest.raises(ValueError, match="no strain window"):
        shear_zone.windows(run, 1000)
    with pytest.raises(ValueError, match="threshold must be one of"):
        shear_zone.band_over_windows(run, 1, threshold="max")


def test_python_m_entry_points():
    env = dict(os.environ, MPLBACKEND="Agg")
    for mod in ("dda.biaxial", "dda.shear_zone"):
        r = subprocess.run([sys.executable, "-m", mod, "--help"], capture_output=True, text=True, env=env, timeout=60)
        assert r.returncode == 0 and "usage: python -m " + mod in r.stdout
    r = subprocess.run([sys.executable, "-m", "dda.biaxial", "--help"], capture_output=True, text=True, env=env, timeout=60)
    for opt in ("--diameter", "--order", "--rows", "--long-row", "--particle-friction", "--sigma3",
                "--strain-per-step", "--protocol", "--frame-every", "--fill-paper-box-2mm", "--rigid"):
        assert opt in r.stdout
