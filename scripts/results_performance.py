#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The performance page of scripts/results.py: the step's cost against the particle count, stage
by stage, from examples/bench_scaling's JSON (scripts/results.sh runs it into
RUNS/bench_scaling.json) and of the named small scenes (bench_scaling --scenes small, into
RUNS/bench_small.json), the engine's supernodal kernel against cholmod_factorize from
examples/bench_supernodal's output (RUNS/bench_supernodal.txt), two builds side by side
(scripts/bench_compare.py, into RUNS/bench_compare.json), and the paper's run's wall time from the
default ensemble's members.
"""
from __future__ import annotations

import json
import statistics
from pathlib import Path

NAME = "bench_scaling"
SUPERNODAL = "bench_supernodal"
SMALL = "bench_small"
COMPARE = "bench_compare"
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


def stage_table(sizes: list[dict], lead: list[str], lead_cells) -> list[str]:
    """bench_scaling's records as a table: the leading columns `lead` (lead_cells(record) gives
    their cells), then unknowns, closed contacts, the step and every stage (median ms), the
    open-close iterations and the peak RSS."""
    lines = ["| " + " | ".join(lead) + " | unknowns | closed contacts | step (ms) | "
             + " | ".join(label for _, label in STAGES) + " | open-close iterations | peak RSS (MB) |",
             "|---" * (len(lead) + 5 + len(STAGES)) + "|"]
    for s in sizes:
        if not s["steps"]:  # a size that could not be prepared: its reason instead of figures
            lines.append("| " + " | ".join(lead_cells(s)) + f" | | | {s['note']} |" + " |" * (len(STAGES) + 2))
            continue
        cells = lead_cells(s) + [f"{s['unknowns']:,}", f"{int(s['closed']):,}", _ms(s["step_seconds"])]
        # a stage the benchmark's data predates (its time was counted in another stage): n/a
        cells += [_ms(s[key]) if key in s else "n/a" for key, _ in STAGES]
        cells += [f"{s['open_close_iterations']:.3g}", f"{s['peak_rss_mb']:.0f}"]
        lines.append("| " + " | ".join(cells) + " |")
    if any(key not in s for s in sizes if s["steps"] for key, _ in STAGES):
        lines += ["", "n/a: the data predate that stage's own timer (the matrix pattern's time is then in the "
                      "block assembly's)."]
    return lines


def small_lines(small: dict | None) -> list[str]:
    """The section on the small and mid-size scenes (bench_scaling --scenes small; None: no data)."""
    lines = ["## Small and mid-size scenes", ""]
    if small is None:
        return lines + [f"No data (`docs/results/data/{SMALL}.json` is missing: `bash scripts/results.sh --only "
                        "bench_small` makes it).", ""]
    lines += ["`bench_scaling --scenes small`: the static grids of deformable squares on a fixed base (26 to 6,401 "
              "blocks, `dda.scenes.square_grid`) and the paper's 50 eleven-gons in the 4-plate box (dynamic, dt "
              f"1e-4 s), solver {small['solver']}, BLAS {small['blas']}. Median wall time of a step and of each stage "
              "(ms) over each scene's timed steps, after 2 warm-up steps.", ""]
    lines += stage_table(small["sizes"], ["scene", "blocks", "timed steps"],
                         lambda s: [f"`{s['scene']}`", f"{s['particles']:,}", f"{s['steps']}"])
    grids = [s for s in small["sizes"] if s.get("row_settlement_m")]
    if grids:
        lines += ["", "The grids' top row settles (m, after the warm-up and timed steps; the same figure from two "
                      "builds says they computed the same physics): "
                  + ", ".join(f"`{s['scene']}` {s['row_settlement_m'][-1]:.9e}" for s in grids) + "."]
    return lines + [""]


def paper_profile_lines(paper: dict) -> list[str]:
    """The paper's run of each build: steps, open-close iterations and friction re-solves, and where
    its time went (the stages' seconds of summary.json, where the build writes them)."""
    runs = [(name, paper[name]) for name in ("before", "after") if "steps" in paper[name]]
    if not runs:
        return []
    lines = ["", "| the paper's run | steps | open-close iterations a step | friction re-solves a step | state hash |",
             "|---|---|---|---|---|"]
    for name, r in runs:
        lines.append(f"| {name} | {r['steps']:,} | {r['open_close_iterations'] / r['steps']:.2f} | "
                     f"{r['friction_solves'] / r['steps']:.2f} | `{r['state_hash']}` |")
    staged = [(name, r) for name, r in runs if r.get("stage_s") and all(r["stage_s"])]
    if staged:
        missing = sorted(set(name for name, _ in runs) - set(name for name, _ in staged), reverse=True)
        lines += ["", "Where the paper's run spends its time (each stage's wall time summed over the run's steps, "
                      "median over the rounds, s, and its share of their sum; the rest of the run's wall time is "
                      "outside the step: the servo, the history, the run folder"
                  + (f"; the {' and '.join(missing)} build writes no stage times" if missing else "") + "):", "",
                  "| build | " + " | ".join(label for _, label in STAGES) + " | sum |", "|---|" + "---|" * (len(STAGES) + 1)]
        for name, r in staged:
            st = {key: statistics.median(one[key] for one in r["stage_s"]) for key, _ in STAGES}
            total = sum(st[key] for key, _ in STAGES)
            lines.append(f"| {name} | " + " | ".join(f"{st[key]:.2f} ({100 * st[key] / total:.0f} %)" for key, _ in STAGES)
                         + f" | {total:.2f} |")
    return lines


def compare_lines(compare: dict | None) -> list[str]:
    """The section on two builds side by side (scripts/bench_compare.py; None: no data)."""
    lines = ["## Before and after: the small-scene work", ""]
    if compare is None:
        return lines + [f"No data (`docs/results/data/{COMPARE}.json` is missing: `BEFORE=/path/to/old/build bash "
                        "scripts/results.sh --only bench_compare` makes it).", ""]
    med = statistics.median
    lines += [f"`{compare['command']}`: commit {compare['before_commit']} (before) against {compare['after_commit']} "
              f"(after), {compare['rounds']} rounds, each running both builds one after the other in alternating "
              "order. Median over the rounds of each run's median step (ms, wall); the speed-up is the median of the "
              "rounds' before / after ratios, with their range (the machine's speed drifts between rounds); CPU is "
              "the process CPU time of a "
              "step; solves = open-close solves per step; the settlement change is the largest difference of a "
              "grid row's settlement between the builds (m). `loadN`: loading steps of the biaxial specimen of N "
              "particles after its warm-up (`bench_scaling --sizes N --load`), the large-scene path.", "",
              "| scene | blocks | before (ms) | after (ms) | speed-up | CPU before | CPU after | solves before | "
              "solves after | settlement change (m) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    def speedup(before: list[float], after: list[float]) -> str:
        """The median of the rounds' ratios (each round's two runs are side by side), and their range."""
        ratios = [x / y for x, y in zip(before, after)]
        return f"{med(ratios):.2f}x ({min(ratios):.2f}-{max(ratios):.2f})"

    for e in compare["scenes"]:
        b, a = e["before"], e["after"]
        change = e.get("largest_settlement_change_m")
        lines.append(f"| `{e['scene']}` | {e['blocks']:,} | {med(b['step_ms']):.3g} | {med(a['step_ms']):.3g} | "
                     f"{speedup(b['step_ms'], a['step_ms'])} | {med(b['cpu_ms']):.3g} | {med(a['cpu_ms']):.3g} | "
                     f"{b['solves_per_step']:.2f} | {a['solves_per_step']:.2f} | "
                     f"{'-' if change is None else f'{change:.1e}'} |")
    paper = compare.get("paper_run")
    if paper:
        b, a = med(paper["before"]["wall_s"]), med(paper["after"]["wall_s"])
        lines += ["", f"The paper's full default run (`biaxial_sand`, no frames), once per build and round: "
                      f"{b:.2f} s before, {a:.2f} s after (speed-up {speedup(paper['before']['wall_s'], paper['after']['wall_s'])}; "
                      f"CPU {med(paper['before']['cpu_s']):.2f} s and {med(paper['after']['cpu_s']):.2f} s)."]
        lines += paper_profile_lines(paper)
    lines += ["", "Where the time of a step goes now (after; stage medians, ms):", "",
              "| scene | " + " | ".join(label for _, label in STAGES) + " |",
              "|---|" + "---|" * len(STAGES)]
    for e in compare["scenes"]:
        st = e["after"]["stages_ms"]
        lines.append(f"| `{e['scene']}` | " + " | ".join(f"{st[key]:.3g}" for key, _ in STAGES) + " |")
    return lines + [""]


def page_lines(bench: dict | None, closed: dict | None, supernodal: str | None = None,
               small: dict | None = None, compare: dict | None = None) -> list[str]:
    """The page's body from bench_scaling's JSON (the biaxial sizes, and the named small scenes),
    the default ensemble's summary and bench_supernodal's output (None: no data)."""
    lines: list[str] = []
    if bench is None:
        lines += [f"No benchmark data (`docs/results/data/{NAME}.json` is missing: `bash scripts/results.sh` makes it).",
                  ""]
    else:
        lines += [f"`bench_scaling`: {bench['phase']} steps of the biaxial scene, solver {bench['solver']}, "
                  f"BLAS {bench['blas']}, contact search {bench['search']}. Median wall time of a step and of each "
                  "stage in it (ms); the machine is in the header, and its speed drifts by up to 30 % from minute "
                  "to minute, so compare figures of one run only.", ""]
        lines += stage_table(bench["sizes"], ["grains"], lambda s: [f"{s['particles']:,}"])
        lines += ["", f"Step cost grows as N^{bench['growth_exponent']:.2f} (log-log least squares over the sizes from "
                      "500 grains up).", ""]
    lines += small_lines(small)
    lines += compare_lines(compare)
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


def load(data: Path) -> tuple[dict | None, dict | None, str | None, dict | None, dict | None]:
    """The page's inputs in docs/results/data/ (None: missing): bench_scaling's JSON, the default
    ensemble's summary, bench_supernodal's output, bench_scaling --scenes small's JSON and
    bench_compare.py's."""
    bench = data / f"{NAME}.json"
    closed = data / "ensemble_closed.json"
    supernodal = data / f"{SUPERNODAL}.txt"
    small = data / f"{SMALL}.json"
    compare = data / f"{COMPARE}.json"
    return (json.loads(bench.read_text()) if bench.exists() else None,
            json.loads(closed.read_text()) if closed.exists() else None,
            supernodal.read_text() if supernodal.exists() else None,
            json.loads(small.read_text()) if small.exists() else None,
            json.loads(compare.read_text()) if compare.exists() else None)
