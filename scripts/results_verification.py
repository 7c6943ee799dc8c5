#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The verification page of scripts/results.py: every figure the analytic and hard-case tests
measure (their `[measured]` lines), test by test, with whether the test passed.

    python3 scripts/results_verification.py --build build --out RUNS/verification.txt

runs the test programs of the build (about 45 s) and keeps their output; scripts/results.py --runs
RUNS takes it into docs/results/data/verification.txt and writes docs/results/verification.md.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

NAME = "verification"
# The test programs whose measured figures the page shows: (binary, what it checks).
PROGRAMS = [
    ("verification_test", "analytic scenes: inclines, compression, rotation, stacks, friction"),
    ("hard_cases_test", "the hard cases of NUMERICS.md: rotation, stiffness contrast, near-parallel edges, "
                        "slivers, dense packing, large time steps, penalty range, impact"),
    ("time_step_test", "the time-step control: cuts, a fixed step's return"),
    ("update_test", "the update: inverted blocks"),
    ("contact_detect_test", "contact detection"),
    ("determinism_test", "determinism"),
    ("checkpoint_test", "checkpoints and bit-identical resume"),
    ("biaxial_test", "the biaxial test: consolidation, the consolidated packing, the servo over the full protocol"),
]
_RUN = re.compile(r"^\[ RUN      \] (\S+)")
_END = re.compile(r"^\[  (     OK|FAILED ) \] (\S+)")


def collect(build: Path, out: Path) -> None:
    """Runs each program of PROGRAMS from `build`/tests/cpp and writes their outputs, each after a
    `### program` line, to `out`."""
    parts = []
    for program, _ in PROGRAMS:
        exe = build / "tests" / "cpp" / program
        if not exe.exists():
            raise SystemExit(f"results_verification: {exe} is not built (bash scripts/test.sh builds it)")
        r = subprocess.run([str(exe)], capture_output=True, text=True, timeout=900)
        parts.append(f"### {program}\n{r.stdout}")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("".join(parts))


def parse(text: str) -> dict[str, list[dict]]:
    """program -> its tests in order, each {"name", "passed", "measured": [lines]}."""
    programs: dict[str, list[dict]] = {}
    current: list[dict] | None = None
    test: dict | None = None
    for line in text.splitlines():
        if line.startswith("### "):
            current = programs.setdefault(line[4:].strip(), [])
            continue
        if current is None:
            continue
        if m := _RUN.match(line):
            test = {"name": m.group(1), "passed": None, "measured": []}
            current.append(test)
        elif line.startswith("[measured] ") and test is not None:
            test["measured"].append(line[len("[measured] "):])
        elif (m := _END.match(line)) and test is not None and m.group(2) == test["name"]:
            test["passed"] = m.group(1).strip() == "OK"
    return programs


def page_lines(text: str | None) -> list[str]:
    """The page's body from the kept output (None: no data yet)."""
    if text is None:
        return [f"No data (`docs/results/data/{NAME}.txt` is missing: `bash scripts/results.sh` makes it).", ""]
    programs = parse(text)
    tests = [t for ts in programs.values() for t in ts]
    failed = [t["name"] for t in tests if t["passed"] is not True]
    lines = [f"{len(tests)} tests of {len(programs)} programs, {sum(1 for t in tests if t['measured'])} of them with "
             f"measured figures; {'all passed' if not failed else 'not passed: ' + ', '.join(failed)}.",
             "What each scene is and its analytic answer: [verification](../verification.md). Wall times in a",
             "line are of the machine in the header.", ""]
    about = dict(PROGRAMS)
    for program, ts in programs.items():
        lines += [f"## `{program}`", "", f"{about.get(program, '')[:1].upper()}{about.get(program, '')[1:]} "
                  f"(`tests/cpp/{program.removesuffix('_test')}_test.cpp`).", ""]
        for t in ts:
            if not t["measured"]:
                continue
            status = "passed" if t["passed"] else "**not passed**"
            lines.append(f"- `{t['name']}` ({status}):")
            lines += [f"  - `{m}`" for m in t["measured"]]
        lines.append("")
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", type=Path, default=Path("build"), help="the build folder (default build)")
    p.add_argument("--out", type=Path, required=True, help="file to write the tests' output to")
    a = p.parse_args(argv)
    collect(a.build, a.out)
    print(f"results_verification: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
