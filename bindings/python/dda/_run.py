# SPDX-License-Identifier: MIT
"""Running a World: ``dda.run`` (progress line, per-step callback), ``World.run``, the progress
bars of ``BiaxialTest.consolidate`` and ``BiaxialTest.run_protocol``, and ``dda.dof_mask``."""
from __future__ import annotations

import collections.abc
import sys
import time as _time
from typing import Callable, Optional, TextIO

from ._core import BiaxialSample, BiaxialTest, Dof, StepReport, World

#: A per-step callback: called as ``callback(world, report)`` after every step; returning
#: ``False`` (exactly) stops the run after that step.
Callback = Callable[[World, StepReport], Optional[bool]]


def dof_mask(*dofs: Dof | int) -> int:
    """Bit mask of the given unknowns, for ``BlockSpec.prescribed_dofs`` and
    ``World.set_prescribed``: ``dof_mask(Dof.U0, Dof.R0) == 0b101``."""
    mask = 0
    for d in dofs:
        k = int(d)
        if not 0 <= k < 6:
            raise ValueError(f"dof_mask: unknown index must be in 0..5, got {k}")
        mask |= 1 << k
    return mask


def _progress_line(world: World, done: int, steps: int, report: StepReport, elapsed: float) -> str:
    pct = 100.0 * done / steps if steps else 100.0
    rate = done / elapsed if elapsed > 0 else 0.0
    return (
        f"dda: step {done}/{steps} [{pct:5.1f}%]  t = {world.time:.6g} s  dt = {report.dt_s:.3g} s  "
        f"contacts {report.contacts} (sliding {report.sliding}, locked {report.locked})  "
        f"{rate:.1f} steps/s"
    )


def run(
    world: World,
    steps: int,
    progress: bool = True,
    callback: Callback | None = None,
    *,
    stream: TextIO | None = None,
    interval: float = 0.2,
) -> StepReport | None:
    """Advances ``world`` by ``steps`` steps; returns the StepReport of the last step
    taken (None when ``steps`` is 0).

    progress: print a one-line progress report on ``stream`` (default stderr), rewritten
        in place at most every ``interval`` seconds and finished with a newline.
    callback: ``callback(world, report)`` after every step; return ``False`` to stop early.
        The world's state views (``world.vertices`` etc.) show the state after that step.

    A SolverError propagates (the world stays at its last good state); the progress line
    is ended first.
    """
    if steps < 0:
        raise ValueError(f"run: the number of steps must be >= 0, got {steps}")
    out = stream if stream is not None else sys.stderr
    t0 = _time.perf_counter()
    last_print = -float("inf")
    printed_at = -1  # step whose line is on screen
    width = 0
    report: StepReport | None = None
    taken = 0  # steps completed

    def show() -> None:
        nonlocal width, printed_at
        assert report is not None
        line = _progress_line(world, taken, steps, report, _time.perf_counter() - t0)
        out.write("\r" + line.ljust(width))  # pad over a longer previous line
        out.flush()
        width = max(width, len(line))
        printed_at = taken

    def observe(w: World, r: StepReport) -> bool | None:
        nonlocal report, taken, last_print
        report, taken = r, taken + 1
        if callback is not None and callback(w, r) is False:
            return False
        if progress:
            now = _time.perf_counter()
            if now - last_print >= interval:
                show()
                last_print = now
        return None

    try:
        world_run(world, steps, observer=observe)
    finally:
        if progress and report is not None:
            if printed_at != taken:
                show()
            out.write("\n")
            out.flush()
    return report


#: An observer of World.run: called as ``observer(world, report)`` after every step; returning
#: ``False`` (exactly) stops the run after that step. World.run's, consolidate's and run_protocol's
#: signatures spell their observer's type out: they become methods of the extension's classes,
#: whose generated stubs (scripts/stubs.py) resolve names from dda._core and importable modules,
#: not from this module.
Observer = Callback


def world_run(
    world: World,
    steps: int | None = None,
    *,
    until: float | None = None,
    observer: collections.abc.Callable[[World, StepReport], bool | None] | None = None,
    progress: bool = False,
) -> StepReport | None:
    """``World.run``: steps the world until ``steps`` more steps are taken or its simulated time
    reaches ``until`` (s; give exactly one), calling ``observer(world, report)`` after each step
    (``False`` stops). Returns the last step's report (None if no step was taken).

    progress: a tqdm bar (steps, or simulated seconds with ``until``) on stderr.
    Ctrl-C stops the run between two steps: the world keeps the state of the last step that
    finished, and the KeyboardInterrupt goes on to the caller. A SolverError leaves the world at
    its last good state. In static mode the time is a pseudo-time (the steps' dt summed)."""
    if (steps is None) == (until is None):
        raise ValueError("World.run: give exactly one of steps (a count) and until (a simulated time, s)")
    if steps is not None and steps < 0:
        raise ValueError(f"World.run: steps must be >= 0, got {steps}")
    if until is not None and not until == until:  # NaN
        raise ValueError("World.run: until must be a number of seconds, got NaN")
    bar = None
    if progress:
        from tqdm import tqdm

        if steps is not None:
            bar = tqdm(total=steps, unit="step", desc="dda")
        else:
            bar = tqdm(total=max(0.0, until - world.time), unit="s", desc="dda", bar_format=(
                "{l_bar}{bar}| {n:.4g}/{total:.4g} s simulated [{elapsed}<{remaining}]"))
    report: StepReport | None = None
    taken = 0
    try:
        while (taken < steps) if steps is not None else (world.time < until - 1e-12 * abs(until)):
            before = world.time
            report = world.step()
            taken += 1
            if bar is not None:
                bar.update(1 if steps is not None else min(world.time, until) - min(before, until))
                bar.set_postfix(contacts=report.contacts, dt=f"{report.dt_s:.3g}", refresh=False)
            if observer is not None and observer(world, report) is False:
                break
    finally:
        if bar is not None:
            bar.close()
    return report


#: An observer of a biaxial test: called as ``observer(sample)`` with each step's BiaxialSample.
SampleObserver = Callable[[BiaxialSample], None]

_core_consolidate = BiaxialTest.consolidate
_core_run_protocol = BiaxialTest.run_protocol


def _with_bar(observer: SampleObserver | None, desc: str, postfix: Callable[[BiaxialSample], dict]):
    """(the observer to hand to the core, the tqdm bar or None): the bar advances one step per
    sample and shows postfix(sample), then calls the user's observer."""
    from tqdm import tqdm

    bar = tqdm(unit="step", desc=desc)

    def observe(sample: BiaxialSample) -> None:
        bar.update(1)
        bar.set_postfix(postfix(sample), refresh=False)
        if observer is not None:
            observer(sample)

    return observe, bar


def consolidate(test: BiaxialTest, observer: collections.abc.Callable[[BiaxialSample], None] | None = None, *,
                progress: bool = False) -> int:
    """``BiaxialTest.consolidate``: isotropic consolidation to config.consolidation_stress; returns
    the number of steps. observer(sample) after every step with its BiaxialSample.

    progress: a tqdm bar on stderr (steps; sigma1 and sigma3 in kPa, the box porosity).
    The run releases the GIL between the observer's calls, so other Python threads go on. Ctrl-C,
    or an exception raised in the observer, stops it between two steps with the test's state that
    of the last step finished, and propagates. SolverError if equilibrium is not reached within
    config.consolidation_max_steps."""
    if not progress:
        return _core_consolidate(test, observer)
    observe, bar = _with_bar(observer, "consolidate", lambda s: {
        "sigma1_kPa": f"{s.sigma1_Pa / 1e3:.1f}", "sigma3_kPa": f"{s.sigma3_Pa / 1e3:.1f}",
        "porosity": f"{s.porosity:.4f}"})
    try:
        return _core_consolidate(test, observe)
    finally:
        bar.close()


def run_protocol(test: BiaxialTest, observer: collections.abc.Callable[[BiaxialSample], None] | None = None, *,
                 progress: bool = False) -> None:
    """``BiaxialTest.run_protocol``: runs config.protocol from the consolidated state (ValueError if
    consolidate() was not called). observer(sample) after every step.

    progress: a tqdm bar on stderr (steps; the segment, eps1 in %, q in kPa). GIL, Ctrl-C and
    errors as in ``consolidate``; SolverError when a segment cannot reach its target."""
    if not progress:
        return _core_run_protocol(test, observer)
    observe, bar = _with_bar(observer, "protocol", lambda s: {
        "segment": s.segment, "eps1_pct": f"{100 * s.eps1:.3f}", "q_kPa": f"{s.q_Pa / 1e3:.1f}"})
    try:
        return _core_run_protocol(test, observe)
    finally:
        bar.close()
