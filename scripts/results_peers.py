#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peers page of scripts/results.py: libdda against ntdda (David Doolin's Berkeley DDA,
doolin/ntdda) on the static grids of square blocks, from scripts/peers_ntdda.py's JSON
(docs/results/data/peers_ntdda.json; `bash scripts/peers.sh /path/to/ntdda_run` makes it).

Times on the page are milliseconds of wall (and CPU) time per step; ratio = ntdda / libdda.
"""
from __future__ import annotations

NAME = "peers_ntdda"
COMMAND = "bash scripts/peers.sh /path/to/ntdda_run"

# libdda's setting (scenes::square_grid and Settings' defaults) -> the ntdda input that
# scripts/peers_ntdda.py writes -> what does not match.
MAPPING = [
    ("scene: base rectangle (-1, -1)-((C+1), 0) m, R x C unit squares on it",
     "DDAML geometry: joint lines cutting the same rectangles (ddacut)", "same blocks"),
    ("base block fixed (BlockModel::Fixed, no unknowns)",
     "4 fixed points in the base (`Fixedpointlist`)",
     "ntdda pins by penalty springs of 100 x the initial pn (= 1e4 E, libdda's fixed-point penalty); "
     "the base keeps 6 unknowns"),
    ("E = 1e10 Pa, nu = 0.25, plane strain", "`Youngsmod`, `Poissonratio`, `Planestrain flag=\"yes\"`", "same"),
    ("density 2600 kg/m^3, gravity (0, -9.81) m/s^2",
     "`Unitmass` 2600, `Unitweight` 25506 N/m^3 (body force), `Gravity flag=\"no\"`",
     "ntdda's gravity flag is a gravity turn-on procedure, not the body force; it is left off"),
    ("joint friction 30 deg, no cohesion or tension", "`Jointproperties` `Friction` 30, `Cohesion` 0, `Tensile` 0",
     "same"),
    ("static analysis (velocities zeroed each step)", "`Analysistype type=\"static\"`", "same scheme"),
    ("time step 1e-2 s, adaptive (cuts on overshoot, x1.3 growth)",
     "`Maxtimestep` 0.01, `Autotimestep flag=\"no\"` (default of peers_ntdda.py)",
     "ntdda's automatic step picks its own first step; a fixed step is used, so a step libdda would cut "
     "is not cut in ntdda"),
    ("max displacement ratio g2 = 0.01", "`Maxdisplacement` 0.01", "same"),
    ("penalty kn = 100 E, adaptive (bounded by penetration g3 = 4e-4)",
     "`Autopenalty flag=\"no\" pfactor=\"100\"` (default of peers_ntdda.py), `NormSpringPen` 4e-4",
     "kn = 100 E fixed in ntdda: its adaptive rule (`--ntdda-autopenalty yes`) may lower kn 3x per step "
     "toward a penetration g3 w0 with w0 half the size of the whole model, which lets the grid sink far "
     "more than libdda's does (compare the settlement columns of a run with it)"),
    ("shear stiffness ks = 0.4 kn", "`ShearNormRatio` 2.5 (kn / ks)", "same"),
    ("open-close s0 = 0, f0 = 2e-7", "`Openclose` 0, `Opencriteria` 2e-7", "same values"),
    ("open-close limit 8 iterations", "`Opencloselimit` 8", "ntdda hard-codes 8 in the loop as well"),
    ("angle tolerance 3 deg", "`AngleOverlap` 3", "same"),
    ("contact search d0 = 2.5 g2 w0", "derived by ntdda from g2 and its w0",
     "ntdda's w0 is half the larger side of the whole model; its penetration limit returns d0"),
    ("friction settling, max step cuts 12, exact rotation", "`Rotation type=\"exact\"`",
     "no friction settling or step-cut budget in ntdda"),
    ("2 threads by default", "bench_scaling `--threads 1`", "ntdda is sequential; both run on one thread"),
]


def _ms(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def _ratio(a: float | None, b: float | None) -> str:
    return "n/a" if a is None or b is None or b == 0 else f"{a / b:.3g}"


def mapping_lines() -> list[str]:
    lines = ["## The settings, matched", "", "| libdda | ntdda input | difference |", "|---|---|---|"]
    return lines + [f"| {a} | {b} | {c} |" for a, b, c in MAPPING] + [""]


def page_lines(data: dict | None) -> list[str]:
    """The page's body: the table of ms per step (None: the comparison has not been run)."""
    lines = ["libdda against ntdda, the public Berkeley DDA code by David Doolin (doolin/ntdda), on the static "
             "grids of `scenes::square_grid`: R x C deformable unit squares resting on a fixed base "
             "(`bench_scaling --scenes gridN`). ntdda is not part of this repository: it is built outside it "
             "from doolin/ntdda"]
    if data is None:
        lines[0] += " (see `scripts/peers_ntdda.py`)."
        return lines + ["", "The comparison has not been run yet "
                        f"(`docs/results/data/{NAME}.json` is missing). To run it:", "", "```sh", COMMAND, "```", "",
                        "(`scripts/peers.sh` runs `scripts/peers_ntdda.py`, copies its JSON into "
                        "`docs/results/data/` and rewrites the pages.)", ""] + mapping_lines()
    lines[0] += f" at commit {data.get('ntdda_commit', 'unknown')}."
    lines += ["", f"Each code ran {data.get('rounds', '?')} rounds, alternately, on one thread (libdda "
              f"`--threads {data.get('libdda_threads', 1)}`; ntdda Autotimestep {data.get('ntdda_autotimestep', '?')}, "
              f"Autopenalty {data.get('ntdda_autopenalty', '?')}); the figures are the medians over rounds. "
              "ntdda's time per step is the difference of a run of W + N steps and one of W steps over N "
              f"(W = {data.get('warmup', '?')}), so it includes the output files ntdda writes every step. "
              "Ratio = ntdda / libdda.", "",
              "This ntdda is rebuilt from the 2006 snapshot of the stored sources with the patches its "
              "PROVENANCE.txt lists; on the 101-block grid most of its time goes to its own matrix routines (`multnew`, "
              "then the `df*` stages, by `perf`), not to its output files. An ntdda measured earlier on the same "
              "grids (issue 29's figures: 0.13-0.18 ms a step at 26 blocks, 1.1-1.7 ms at 101) ran 5-10x faster "
              "than this build, from a source or build this comparison could not reproduce: read the ratios "
              "as against this build only.", "",
              "| grid | blocks | steps | ntdda ms/step | libdda ms/step | ratio | ntdda CPU ms/step | "
              "libdda CPU ms/step | CPU ratio | top row settlement ntdda / libdda (m) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for g in data.get("grids", []):
        n, d = g.get("ntdda", {}), g.get("libdda", {})
        sn, sd = n.get("top_row_settlement_m"), d.get("top_row_settlement_m")
        settle = f"{'n/a' if sn is None else f'{sn:.3g}'} / {'n/a' if sd is None else f'{sd:.3g}'}"
        lines.append(f"| {g['grid']} | {g['blocks']} | {g['steps']} | {_ms(n.get('ms_per_step'))} | "
                     f"{_ms(d.get('ms_per_step'))} | {_ratio(n.get('ms_per_step'), d.get('ms_per_step'))} | "
                     f"{_ms(n.get('cpu_ms_per_step'))} | {_ms(d.get('cpu_ms_per_step'))} | "
                     f"{_ratio(n.get('cpu_ms_per_step'), d.get('cpu_ms_per_step'))} | {settle} |")
    notes = [f"- {g['grid']}: ntdda: {g['ntdda']['settlement_note']}" for g in data.get("grids", [])
             if g.get("ntdda", {}).get("top_row_settlement_m") is None and g["ntdda"].get("settlement_note")]
    notes += [f"- {g['grid']}: {g['ntdda']['note']}" for g in data.get("grids", []) if g.get("ntdda", {}).get("note")]
    lines += [""] + (notes + [""] if notes else [])
    if data.get("command"):
        lines += [f"Command: `{data['command']}`", ""]
    return lines + mapping_lines()
