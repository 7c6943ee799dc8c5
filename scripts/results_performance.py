#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The performance page of scripts/results.py: the step's cost against the particle count, stage
by stage, from examples/bench_scaling's JSON (scripts/results.sh runs it into
RUNS/bench_scaling.json), the engine's supernodal kernel against cholmod_factorize from
examples/bench_supernodal's output (RUNS/bench_supernodal.txt), and the paper's run's wall time
from the default ensemble's members.
"""
from __future__ import annotations

import json
from pathlib import Path

NAME = "bench_scaling"
SUPERNODAL = "bench_supernodal"
# Stages of a step as bench_scaling reports them: (its key, the label on the page).
STAGES = [("factorize", "factorise"), ("solve", "solve"), ("assemble_contact", "contact assembly"),
          ("pattern", "matrix pattern"), ("assemble_block", "block assembly"), ("contact_detect", "detection"),
          ("broad_phase", "broad phase"),
          ("update", "update"), ("open_close", "open-close")]


def _ms(x: float) -> str:
    return f"{1e3 * x:.3g}"


def supernodal_lines(text: str | None) -> list[str]:
    """The section on the engine's own supernodal factorisation: bench_supernodal's table as it
    printed it (None: no data)."""
    lines = ["## The engine's supernodal factorisation against CHOLMOD's", "",
             "The engine factorises supernodal systems with a kernel of its own (`libdda/src/solver/"
             "supernodal_factor.h`) over CHOLMOD's analysis. It stays only while it is at least 2x faster than "
             "`cholmod_factorize` at the best BLAS setting this machine allows, on the loading steps of the "
             "consolidated 5,495-grain d = 2 mm specimen, measured side by side in one run "
             "(`examples/bench_supernodal`, its contenders in turn from the same restored state):", ""]
    if text is None:
        return lines + [f"No data (`docs/results/data/{SUPERNODAL}.txt` is missing: "
                        "`bash scripts/results.sh --only bench_supernodal` makes it).", ""]
    return lines + ["```text", *text.rstrip("\n").splitlines(), "```", ""]


def page_lines(bench: dict | None, closed: dict | None, supernodal: str | None = None) -> list[str]:
    """The page's body from bench_scaling's JSON, the default ensemble's summary and
    bench_supernodal's output (None: no data)."""
    lines: list[str] = []
    if bench is None:
        lines += [f"No benchmark data (`docs/results/data/{NAME}.json` is missing: `bash scripts/results.sh` makes it).",
                  ""]
    else:
        lines += [f"`bench_scaling`: {bench['phase']} steps of the biaxial scene, solver {bench['solver']}, "
                  f"BLAS {bench['blas']}, contact search {bench['search']}. Median wall time of a step and of each "
                  "stage in it (ms); the machine is in the header, and its speed drifts by up to 30 % from minute "
                  "to minute, so compare figures of one run only.", "",
                  "| grains | unknowns | closed contacts | step (ms) | " + " | ".join(label for _, label in STAGES)
                  + " | open-close iterations | peak RSS (MB) |",
                  "|---" * (6 + len(STAGES)) + "|"]
        for s in bench["sizes"]:
            if not s["steps"]:  # a size that could not be prepared: its reason instead of figures
                lines.append(f"| {s['particles']:,} | | | {s['note']} |" + " |" * (len(STAGES) + 2))
                continue
            cells = [f"{s['particles']:,}", f"{s['unknowns']:,}", f"{int(s['closed']):,}", _ms(s["step_seconds"])]
            # a stage the benchmark's data predates (its time was counted in another stage): n/a
            cells += [_ms(s[key]) if key in s else "n/a" for key, _ in STAGES]
            cells += [f"{s['open_close_iterations']:.3g}", f"{s['peak_rss_mb']:.0f}"]
            lines.append("| " + " | ".join(cells) + " |")
        if any(key not in s for s in bench["sizes"] if s["steps"] for key, _ in STAGES):
            lines += ["", "n/a: the data predate that stage's own timer (the matrix pattern's time is then in the "
                          "block assembly's)."]
        lines += ["", f"Step cost grows as N^{bench['growth_exponent']:.2f} (log-log least squares over the sizes from "
                      "500 grains up).", ""]
    lines += supernodal_lines(supernodal)
    if closed is not None:
        w = closed.get("statistics", {}).get("wall_seconds")
        if w is not None:
            n = len(closed["members"])
            lines += ["## The paper's run", "",
                      f"The full default protocol of `biaxial_sand` (50 grains), over the {n} members of the default "
                      f"ensemble ([the comparison](paper_comparison.md)), run two at a time: wall time "
                      f"{w['mean']:.1f} +- {w['std']:.1f} s a member (from {w['min']:.1f} to {w['max']:.1f} s).", ""]
    return lines


def load(data: Path) -> tuple[dict | None, dict | None, str | None]:
    bench = data / f"{NAME}.json"
    closed = data / "ensemble_closed.json"
    supernodal = data / f"{SUPERNODAL}.txt"
    return (json.loads(bench.read_text()) if bench.exists() else None,
            json.loads(closed.read_text()) if closed.exists() else None,
            supernodal.read_text() if supernodal.exists() else None)
