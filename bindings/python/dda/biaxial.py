# SPDX-License-Identifier: MIT
"""``python -m dda.biaxial``: the paper's plane-strain biaxial test of a DDA sand model, run
through the bindings with the defaults of ``examples/biaxial_sand`` (the same options, the
same run folder), then the figures and ``report.md``.

    python -m dda.biaxial [--out DIR] [--diameter D] [--order N] [--rows R] [--long-row L]
                          [--fill-paper-box-2mm] [--youngs-modulus E] [--poisson NU]
                          [--particle-friction DEG] [--plate-friction DEG] [--sigma3 PA]
                          [--consolidation PA] [--strain-per-step X] [--penetration-target G3]
                          [--penalty-factor F] [--max-displacement-ratio G2] [--rigid]
                          [--protocol FILE] [--frame-every N] [--quiet]
                          [--vtk] [--no-figures] [--from-run RUN]

The run folder (``dda/run_output.h``): ``history.csv`` and ``frames/frame_NNNNNN.json`` are
written by the C++ writers (``dda.history_csv_row``, ``dda.frame_json``), ``summary.json`` with
the keys of biaxial_sand. Frames: every ``--frame-every`` steps, after consolidation, at the
peak q, and at the end. Then, from the saved folder (so a C++ run gives the same, with
``--from-run``): the figures (PNG) and ``report.md`` with them and the table against the paper.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Sequence, TextIO

import numpy as np

from . import _core
from .biaxial_report import report_run

DEFAULT_OUT = "runs/biaxial_sand_py"

def build_parser() -> argparse.ArgumentParser:
    c = _core.BiaxialConfig()  # the defaults come from the C++ config, so they cannot drift
    p = argparse.ArgumentParser(
        prog="python -m dda.biaxial",
        description="DDA biaxial test of a sand model (paper defaults), through the Python bindings: "
                    "run folder, figures and report.md.")
    a = p.add_argument
    a("--out", "-o", default=DEFAULT_OUT, help=f"run folder to write (default {DEFAULT_OUT})")
    a("--overwrite", action="store_true",
      help="remove a previous run's files from the folder first (without it such a folder is refused)")
    a("--diameter", type=float, default=c.layout.diameter, help="particle circumscribed diameter d (m)")
    a("--order", type=int, default=c.layout.order, help="polygon order (vertices per particle)")
    a("--rows", type=int, default=c.layout.rows, help="rows of particles")
    a("--long-row", type=int, default=c.layout.long_row,
      help="particles in the bottom row (next rows alternate with one fewer)")
    a("--circles-layout", action="store_true",
      help="the layout at spacing d and pitch d sin 60 (the polygons do not touch) instead of the default "
           "closed lattice")
    a("--fill-paper-box-2mm", action="store_true",
      help="the d = 2 mm reading: fill the paper's 0.100 x 0.193 m box (about 5,500 particles)")
    a("--youngs-modulus", type=float, default=c.particle.youngs_modulus, help="particle E (Pa)")
    a("--poisson", type=float, default=c.particle.poisson_ratio, help="particle Poisson's ratio")
    a("--particle-friction", type=float, default=c.particle_friction_deg, help="inter-particle friction angle (deg)")
    a("--plate-friction", type=float, default=c.plate_friction_deg, help="particle-plate friction angle (deg)")
    a("--sigma3", type=float, default=c.sigma3, help="lateral stress (Pa)")
    a("--consolidation", type=float, default=c.consolidation_stress, help="isotropic consolidation stress (Pa)")
    a("--consolidation-velocity-ratio", type=float, default=c.consolidation_velocity_ratio,
      help="0: consolidate in static mode (the paper); in (0, 1]: a damped dynamic consolidation "
           "carrying this fraction of the velocity between steps")
    a("--plate-density", type=float, default=c.plate_density,
      help="plate density (kg/m^3; 0: the particles'); heavier plates let sigma3 drift in static mode")
    a("--strain-per-step", type=float, default=c.strain_per_step, help="axial strain increment per step")
    a("--loading-velocity-ratio", type=float, default=c.loading_velocity_ratio,
      help="0: the protocol in static mode (the paper), whose inertia term is a drag on every grain; "
           "in (0, 1]: in dynamic mode carrying this fraction of the velocity between steps")
    a("--time-step-hold", type=int, default=c.settings.time_step_hold_iterations,
      help="Settings.time_step_hold_iterations: N > 0 holds dt after a step that needed more than N "
           "open-close iterations or was cut; 0: off")
    a("--prediction-iterations", type=int, default=c.settings.prediction_iterations,
      help="Settings.prediction_iterations: conjugate-gradient iterations of the state prediction before "
           "each step's factorisation (CHOLMOD path, 1,000 unknowns and up); 0: off")
    a("--friction-settle-limit", type=int, default=c.settings.friction_settle_limit,
      help="Settings.friction_settle_limit: once no contact changes state, up to this many re-solves "
           "(same factor) with the last solve's friction, until it settles; 0: the friction lags one iterate")
    a("--friction-settle-tolerance", type=float, default=c.settings.friction_settle_tolerance,
      help="Settings.friction_settle_tolerance: settled when no sliding contact's normal force changed by "
           "more than this times the largest normal force")
    a("--threads", type=int, default=c.settings.threads,
      help="Settings.threads: threads a step keeps busy, the calling one included (the supernodal factorisation of dense packings of "
           "thousands of grains; 1 to 64); the results do not depend on it")
    a("--penetration-target", type=float, default=c.settings.penetration_target,
      help="g3 of the adaptive penalty (times w0)")
    a("--penalty-factor", type=float, default=c.settings.penalty_factor, help="initial penalty / E_max")
    a("--max-displacement-ratio", type=float, default=c.settings.max_displacement_ratio,
      help="g2 (times w0): target largest vertex move per step")
    a("--rigid", action="store_true", help="rigid particles (3 unknowns) instead of deformable (6)")
    a("--protocol", help='protocol JSON file: {"segments": [{"load_to_strain": 0.006}, '
                         '{"unload_to_deviator": 20000}, ...]}')
    a("--perturbation", type=float, default=0.0,
      help="move every grain by up to this much (m, in [0, 1e-3]; uniform in x and y) and turn it by up to "
           "this / (d / 2) (rad), seeded by --perturbation-seed: one member of an ensemble")
    a("--perturbation-seed", type=int, default=1, help="seed of --perturbation")
    a("--frame-every", type=int, default=250, help="write a frame every N steps (0: only the key frames)")
    a("--quiet", "-q", action="store_true", help="no progress line")
    a("--vtk", action="store_true", help="also export the frames to VTK (RUN/vtk, ParaView .pvd)")
    a("--no-figures", action="store_true", help="no figures and no report.md")
    a("--from-run", metavar="RUN", help="do not run: make the figures and report.md of an existing run folder, "
      "into --out DIR when given (the run folder is then left as it was), else into RUN; a figure that cannot "
      "be made is named with its reason and the others are made")
    return p


def perturbation(size: float, seed: int, diameter: float) -> _core.SpecimenPerturbation:
    """The perturbation of `biaxial_sand --perturbation SIZE --perturbation-seed SEED`: every grain
    moved by up to size (m) in x and y and turned by up to size / (diameter / 2) (rad), the
    grains' circumscribed diameter (m)."""
    return _core.SpecimenPerturbation(position=size, rotation_rad=size / (diameter / 2), seed=seed)


def config_from_args(args: argparse.Namespace) -> _core.BiaxialConfig:
    c = _core.BiaxialConfig()
    c.layout.diameter = args.diameter
    c.layout.order = args.order
    c.layout.rows = args.rows
    c.layout.long_row = args.long_row
    if args.fill_paper_box_2mm:
        c.layout = _core.layout_filling(0.100, 0.193, 0.002, args.order)
    c.layout.closed_lattice = not args.circles_layout
    c.particle.youngs_modulus = args.youngs_modulus
    c.particle.poisson_ratio = args.poisson
    c.particle_friction_deg = args.particle_friction
    c.plate_friction_deg = args.plate_friction
    c.sigma3 = args.sigma3
    c.consolidation_stress = args.consolidation
    c.strain_per_step = args.strain_per_step
    c.consolidation_velocity_ratio = args.consolidation_velocity_ratio
    c.plate_density = args.plate_density
    c.perturbation = perturbation(args.perturbation, args.perturbation_seed, c.layout.diameter)
    c.settings.penetration_target = args.penetration_target
    c.settings.penalty_factor = args.penalty_factor
    c.settings.max_displacement_ratio = args.max_displacement_ratio
    c.settings.time_step_hold_iterations = args.time_step_hold
    c.settings.prediction_iterations = args.prediction_iterations
    c.settings.threads = args.threads
    c.settings.friction_settle_limit = args.friction_settle_limit
    c.settings.friction_settle_tolerance = args.friction_settle_tolerance
    c.loading_velocity_ratio = args.loading_velocity_ratio
    if args.rigid:
        c.particle_model = _core.BlockModel.Rigid
    if args.protocol:
        c.protocol = _core.load_protocol(args.protocol)
    return c


def run_test(config: _core.BiaxialConfig, out: str | Path, frame_every: int = 250, quiet: bool = False,
             stream: TextIO | None = None, overwrite: bool = False) -> dict[str, Any]:
    """Runs the test and writes the run folder (history.csv row by row, frames/, summary.json) as
    examples/biaxial_sand does, plus the frame at the peak q. Returns the summary dict.

    The folder is locked while the test runs (ValueError if another run holds it); one holding a
    previous run's files is refused (ValueError naming them) unless ``overwrite``, which removes
    exactly those files first."""
    if frame_every < 0:
        raise ValueError(f"frame_every must be >= 0, got {frame_every}")
    err = stream if stream is not None else sys.stderr
    out = Path(out)
    lock = _core.RunFolderLock(str(out))  # noqa: F841 (held until run_test returns)
    for name in _core.prepare_fresh_run_folder(str(out), overwrite):
        err.write(f"dda.biaxial: overwrite: removed {out / name}\n")
    (out / "frames").mkdir(parents=True, exist_ok=True)
    test = _core.BiaxialTest(config)
    lay = config.layout
    err.write(f"dda.biaxial: {test.particles} particles ({lay.order}-gons, d = {lay.diameter:g} m), writing {out}\n")
    t0 = time.perf_counter()
    history = _core.HistoryWriter(str(out / "history.csv"))  # a killed run keeps its rows
    final_strain = config.protocol[-1].target
    state = {"last_print": -math.inf, "peak_q": -math.inf, "elastic_at_peak": 0.0}
    # the frames at the first and the largest peak (dda.PeakTracker), written at the end
    peaks, peak_frames = _core.PeakTracker(), {}
    def write_frame(s: Any, text: str | None = None) -> None:
        _core.write_file_atomic(str(out / "frames" / f"frame_{s.step:06d}.json"),
                                text if text is not None else _core.frame_json(test, s))

    def observe(s: Any) -> None:
        history.append(s)
        if frame_every > 0 and s.step % frame_every == 0:
            write_frame(s)
        if s.segment >= 0 and s.q_Pa > state["peak_q"]:
            state["peak_q"] = s.q_Pa
            state["elastic_at_peak"] = _core.mean_particle_axial_strain(test)
        found = peaks.add(s)
        for kind in (_core.PeakTracker.FIRST_PEAK, _core.PeakTracker.LARGEST_PEAK):
            if found & kind:
                peak_frames[kind] = (s.step, _core.frame_json(test, s))
        elapsed = time.perf_counter() - t0
        if not quiet and elapsed - state["last_print"] > 2:
            state["last_print"] = elapsed
            done = max(1e-9, s.eps1)
            left = 0.0 if s.segment < 0 else elapsed * max(0.0, final_strain - done) / done
            err.write(f"\r  step {s.step:7d}  {'consolidating' if s.segment < 0 else 'shearing     '}  "
                      f"eps1 {100 * s.eps1:6.3f} %  q {s.q_Pa / 1e3:9.1f} kPa  {elapsed:6.1f} s elapsed, "
                      f"about {left:5.0f} s left   ")
            err.flush()

    consolidation_steps = test.consolidate(observe)
    consolidated = test.history[-1]
    last = _core.BiaxialSample(**{k: consolidated[k].item() for k in consolidated.dtype.names})
    write_frame(last)
    elastic_at_start = _core.mean_particle_axial_strain(test)
    test.run_protocol(observe)
    h = test.history
    end = _core.BiaxialSample(**{k: h[-1][k].item() for k in h.dtype.names})
    write_frame(end)
    for step, text in peak_frames.values():
        _core.write_file_atomic(str(out / "frames" / f"frame_{step:06d}.json"), text)
    wall = time.perf_counter() - t0
    if not quiet:
        err.write("\n")
    # Rigid grains have no elastic strain to read (their stress is zero): null in summary.json.
    rigid = test.config.particle_model == _core.BlockModel.Rigid
    s = _core.summarize(h, config.sigma3, math.nan if rigid else state["elastic_at_peak"] - elastic_at_start)
    j: dict[str, Any] = json.loads(_core.summary_json(test, s, consolidation_steps, wall))
    for w in j["warnings"]:
        err.write(f"dda.biaxial: warning: {w}\n")
    _core.write_file_atomic(str(out / "summary.json"), json.dumps(j, indent=2) + "\n")
    return j


def print_table(summary: dict[str, Any], stream: TextIO | None = None) -> None:
    """The table against the paper and the run's figures, as biaxial_sand prints them."""
    o = stream if stream is not None else sys.stdout
    o.write(f"{'quantity':<48} {'paper':>12} {'this model':>12}\n")
    for row in summary["vs_paper"]:
        model = "n/a" if row["model"] is None else f"{row['model']:12.4g}"
        o.write(f"{row['quantity']:<48} {row['paper']:>12.4g} {model:>12}\n")
    p = summary.get("consolidated", {}).get("packing")
    if p:
        o.write(f"consolidated: {p['contacts']} contacts ({p['open']} open, {p['sliding']} sliding, {p['locked']} locked), "
                f"coordination {p['coordination_all']:.3f} (interior {p['coordination_interior']:.3f}), lattice bonds "
                f"closed {p['lattice_bonds_closed']} of {p['lattice_bonds']}, box porosity {p['box_porosity']:.4f}\n")
    fp, fc = summary.get("first_peak"), summary.get("first_collapse", {})
    if fp and fc.get("step", -1) >= 0:
        o.write(f"first peak q {fp['q_Pa'] / 1e3:.1f} kPa at eps1 {100 * fp['eps1']:.3f} %, first collapse at eps1 "
                f"{100 * fc['eps1']:.3f} % ({fc['collapses']} collapses)\n")
    if "sigma3_servo" in summary:
        sv = summary["sigma3_servo"]
        o.write(f"sigma3 servo: largest deviation {100 * sv['largest_deviation']:.2f} %, rms "
                f"{100 * sv['rms_deviation']:.3f} % over the shear steps\n")
    pk, rs = summary["peak"], summary["residual"]
    o.write(f"peak q {pk['q_Pa'] / 1e3:.1f} kPa at eps1 {100 * pk['eps1']:.3f} %; residual q {rs['q_Pa'] / 1e3:.1f} kPa; "
            f"{summary['steps']} steps ({summary['steps_with_cuts']} with step cuts, "
            f"{summary['unconverged_steps']} unconverged) covering {summary.get('simulated_time_s', float('nan')):.6g} s "
            f"in {summary['wall_seconds']:.1f} s\n")
    for k, l in enumerate(summary["loops"], start=1):
        o.write(f"loop {k}: unload from eps1 {100 * l['unload_start_eps1']:.3f} %, recovered "
                f"{100 * l['recovered_strain']:.4f} %, area {l['area_Pa']:.1f} Pa\n")


# --- micro-mechanics, figures and report of a saved run ------------------------------------------

def force_balance(test: _core.BiaxialTest, report: _core.StepReport) -> dict[str, Any]:
    """The grains' force balance over the step just taken (``report = test.world.step()``), in N
    per metre of plane-strain depth: the force each plate's contacts put on the grains (minus
    its ``contact_forces`` row), their sum ``plates`` (x, y), and ``inertia``, the sum over the
    grains of the translational part of the inertia term that the step's equation holds: in
    static mode 2 m d / dt^2 (the velocities are reset every step, so it is a drag of 2 m / dt
    on the grains' motion), in dynamic mode 2 m (v / r - d / dt) / dt with v the velocity after
    the step and r its velocity_ratio (v = r (2 d / dt - v0); with r = 0, 2 m d / dt^2), none in
    pure static mode. ``residual`` = ``plates`` - ``inertia`` is left by contact
    forces that lag the solve (friction from the previous iteration's normal force). A
    consolidated specimen has ``inertia`` near zero; one that is still compacting carries part
    of the top plate's load in it instead of passing it to the bottom plate. Also ``dt_s``, the
    step's time step (s), and ``mean_grain_move_m``, the grains' mean displacement in it (m)."""
    world = test.world
    mode = world.settings.mode
    grains = slice(0, test.particles)
    plates = {"bottom": test.bottom_plate, "top": test.top_plate, "left": test.left_plate, "right": test.right_plate}
    forces = np.asarray(world.contact_forces)
    on_grains = {name: -forces[i] for name, i in plates.items()}
    total = sum(on_grains.values())
    mass = test.config.particle.density * np.asarray(world.areas)[grains]
    d = np.asarray(world.displacements)[grains, :2]
    dt = report.dt_s
    if mode == _core.AnalysisMode.Static:
        inertia = (2 / dt**2 * mass[:, None] * d).sum(axis=0)
    elif mode == _core.AnalysisMode.Dynamic:
        r = world.settings.velocity_ratio
        if r > 0:  # v = r (2 d / dt - v0): the term 2 m (d / dt - v0) / dt is 2 m (v / r - d / dt) / dt
            v = np.asarray(world.velocities)[grains, :2] / r
            inertia = (2 / dt * mass[:, None] * (v - d / dt)).sum(axis=0)
        else:  # no velocity carried: v0 = 0
            inertia = (2 / dt**2 * mass[:, None] * d).sum(axis=0)
    else:
        inertia = np.zeros(2)
    out: dict[str, Any] = {name: tuple(float(c) for c in f) for name, f in on_grains.items()}
    out["plates"] = (float(total[0]), float(total[1]))
    out["inertia"] = (float(inertia[0]), float(inertia[1]))
    out["residual"] = (float(total[0] - inertia[0]), float(total[1] - inertia[1]))
    out["dt_s"] = dt
    out["mean_grain_move_m"] = (float(d[:, 0].mean()), float(d[:, 1].mean()))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.from_run:
            failed: list[tuple[str, str]] = []
            # --out given: the figures go there, not into the run folder.
            folder = args.out if args.out != DEFAULT_OUT else None
            report, figures = report_run(args.from_run, vtk=args.vtk, folder=folder, failures=failed)
            for name, why in failed:
                sys.stderr.write(f"dda.biaxial: {name} not made: {why}\n")
            print(f"written {report} and {len(figures)} figures")
            return 0
        summary = run_test(config_from_args(args), args.out, args.frame_every, args.quiet, overwrite=args.overwrite)
        print_table(summary)
        if not args.no_figures:
            failed = []
            report, figures = report_run(args.out, vtk=args.vtk, failures=failed)
            for name, why in failed:
                sys.stderr.write(f"dda.biaxial: {name} not made: {why}\n")
            print(f"written {report} and {len(figures)} figures")
        elif args.vtk:
            from . import vtk as vtk_export

            vtk_export.export_run(args.out)
    except _core.SolverError as e:
        sys.stderr.write(f"\ndda.biaxial: numerical failure at step {e.step}: {e}\n")
        return 3
    except (ValueError, OSError, TypeError) as e:
        sys.stderr.write(f"\ndda.biaxial: {e}\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
