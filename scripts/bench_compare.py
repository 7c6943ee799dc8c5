#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Two builds of libdda side by side on bench_scaling's named scenes: the speed of a change.

    python3 scripts/bench_compare.py --before /path/to/old/build [--after build] \\
        [--scenes paper_box,grid26,grid101,grid1601,grid6401] [--loading-sizes 5500] [--rounds 3] \\
        [--json bench_compare.json]

Each round runs `examples/bench_scaling --scenes SCENES --json` of both builds one after the
other, in alternating order (before first in odd rounds, after first in even ones), so that the
machine's drift (up to 30 % from minute to minute) falls on both. Per scene it records each round's
median step (ms, wall), CPU per step (ms), open-close solves per step, the stage medians (ms) and
each build's state hash and row settlements (m, the grids), and the commit each build was made
from (its CMakeCache's source folder). The performance page
(scripts/results_performance.py) shows the medians over the rounds, their ratio, and the largest
change of a row's settlement between the builds (the same physics: below 1e-9 m). Each round also
times, per build, the loading steps of the biaxial specimens of --loading-sizes particles
(`bench_scaling --sizes N --load --steps 10`, recorded as scene "loadN") and one full default run
of examples/biaxial_sand (the paper's test; wall and CPU s; --no-paper-run leaves it out).
"""
from __future__ import annotations

import argparse
import csv
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENES = "paper_box,grid26,grid101,grid1601,grid6401"
LOADING_SIZES = "5500"
LOADING_STEPS = 10
STAGES = ["broad_phase", "contact_detect", "pattern", "assemble_block", "assemble_contact", "factorize", "solve",
          "open_close", "update"]


def commit_of(build: Path) -> str:
    """The commit of the source folder `build` was configured from, "+changes" when its libdda/ or
    examples/ differ from it (as scripts/results.sh marks its runs)."""
    for line in (build / "CMakeCache.txt").read_text().splitlines():
        if line.startswith("CMAKE_HOME_DIRECTORY:INTERNAL="):
            source = line.split("=", 1)[1]
            out = subprocess.run(["git", "-C", source, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
            changed = subprocess.run(["git", "-C", source, "diff", "--quiet", "HEAD", "--", "libdda", "examples"])
            return (out.stdout.strip() or "?") + ("+changes" if changed.returncode else "")
    return "?"


def bench(build: Path, args: list[str], threads: int) -> list[dict]:
    """The rows ("sizes") of one run of `build`'s examples/bench_scaling with `args` and --json."""
    exe = build / "examples" / "bench_scaling"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        cmd = [str(exe)] + args + ["--json", str(out)] + (["--threads", str(threads)] if threads else [])
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return json.loads(out.read_text())["sizes"]


def run(build: Path, scenes: str, threads: int) -> dict[str, dict]:
    """bench_scaling's results of one run of `build`, by scene name."""
    return {r["scene"]: r for r in bench(build, ["--scenes", scenes], threads)}


def run_loading(build: Path, size: int, threads: int) -> dict:
    """bench_scaling's result for LOADING_STEPS loading steps of the biaxial specimen of `size`
    particles (after its warm-up), named "load<size>" as a scene."""
    (row,) = bench(build, ["--sizes", str(size), "--load", "--steps", str(LOADING_STEPS)], threads)
    return row


def paper_run(build: Path) -> dict:
    """One full default run of examples/biaxial_sand (the paper's test, no frames), its run folder
    thrown away: wall and CPU seconds, and from the run folder its steps, open-close iterations
    and friction re-solves, and (where the build writes them) its stages' seconds."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([str(build / "examples" / "biaxial_sand"), "--frame-every", "0", "-o", str(folder)],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        summary = json.loads((folder / "summary.json").read_text())
        with open(folder / "history.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        return {"wall_s": wall, "cpu_s": (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime),
                "steps": len(rows), "open_close_iterations": sum(int(r["open_close_iterations"]) for r in rows),
                "friction_solves": summary.get("friction_solves"), "stage_s": summary.get("stage_seconds"),
                "state_hash": summary.get("state_hash")}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--before", type=Path, required=True, help="build folder of the code before the change")
    p.add_argument("--after", type=Path, default=Path("build"), help="build folder of the code after (default: build)")
    p.add_argument("--scenes", default=SCENES, help=f"bench_scaling's named scenes (default: {SCENES})")
    p.add_argument("--loading-sizes", default=LOADING_SIZES,
                   help=f"biaxial specimens (particles) whose {LOADING_STEPS} loading steps are timed too, as scenes "
                        f"loadN (default: {LOADING_SIZES}; empty: none)")
    p.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    p.add_argument("--threads", type=int, default=0, help="Settings::threads of both (0: the default)")
    p.add_argument("--no-paper-run", action="store_true",
                   help="leave out the full default run of biaxial_sand (timed once per build and round)")
    p.add_argument("--json", type=Path, default=Path("bench_compare.json"), help="output file")
    a = p.parse_args(argv)
    if a.rounds < 1:
        p.error("--rounds must be at least 1")
    try:
        loading = [int(x) for x in a.loading_sizes.split(",") if x.strip()]
    except ValueError:
        p.error(f"--loading-sizes {a.loading_sizes!r}: not a comma-separated list of particle counts")
    if any(n < 1 for n in loading):
        p.error(f"--loading-sizes {a.loading_sizes!r}: particle counts must be positive")
    builds = {"before": a.before, "after": a.after}
    for name, build in builds.items():
        if not (build / "examples" / "bench_scaling").exists():
            p.error(f"--{name} {build}: no examples/bench_scaling there (build it with -DDDA_BUILD_EXAMPLES=ON)")
    rounds: dict[str, list[dict]] = {"before": [], "after": []}
    paper: dict[str, dict] = {name: {"wall_s": [], "cpu_s": []} for name in builds}
    for r in range(a.rounds):
        order = ["before", "after"] if r % 2 == 0 else ["after", "before"]
        for name in order:
            rounds[name].append(run(builds[name], a.scenes, a.threads))
            for n in loading:
                rounds[name][-1][f"load{n}"] = run_loading(builds[name], n, a.threads)
            if not a.no_paper_run:
                one = paper_run(builds[name])
                for key in ("wall_s", "cpu_s", "stage_s"):  # (stage_s: None where the build writes none)
                    paper[name].setdefault(key, []).append(one.pop(key))
                paper[name].update(one)  # (the same in every round: the runs are deterministic)
            print(f"bench_compare: round {r + 1}/{a.rounds} {name} done", file=sys.stderr)
    scenes = []
    for scene in a.scenes.split(",") + [f"load{n}" for n in loading]:
        entry: dict = {"scene": scene, "blocks": int(rounds["after"][0][scene]["particles"])}
        for name in builds:
            runs = [rr[scene] for rr in rounds[name]]
            entry[name] = {
                "step_ms": [1e3 * x["step_seconds"] for x in runs],
                "cpu_ms": [1e3 * x["step_cpu_seconds"] for x in runs],
                "solves_per_step": runs[-1]["total_iterations"],
                "stages_ms": {s: statistics.median(1e3 * x[s] for x in runs) for s in STAGES},
                "state_hash": runs[-1]["state_hash"],
                "row_settlement_m": runs[-1].get("row_settlement_m"),
            }
        b, f = entry["before"]["row_settlement_m"], entry["after"]["row_settlement_m"]
        entry["largest_settlement_change_m"] = max(abs(x - y) for x, y in zip(b, f)) if b and f else None
        scenes.append(entry)
    data = {"command": " ".join(["python3", "scripts/bench_compare.py"] + (argv if argv is not None else sys.argv[1:])),
            "before_commit": commit_of(a.before), "after_commit": commit_of(a.after), "rounds": a.rounds,
            "scenes": scenes, "paper_run": None if a.no_paper_run else paper}
    a.json.write_text(json.dumps(data, indent=1) + "\n")
    for e in scenes:
        before, after = statistics.median(e["before"]["step_ms"]), statistics.median(e["after"]["step_ms"])
        ratio = statistics.median(x / y for x, y in zip(e["before"]["step_ms"], e["after"]["step_ms"]))
        print(f"{e['scene']:10s} before {before:9.3f} ms  after {after:9.3f} ms  x{ratio:.2f} (median of the rounds)")
    if not a.no_paper_run:
        before, after = (statistics.median(paper[n]["wall_s"]) for n in ("before", "after"))
        ratio = statistics.median(x / y for x, y in zip(paper["before"]["wall_s"], paper["after"]["wall_s"]))
        print(f"paper run  before {before:9.3f} s   after {after:9.3f} s   x{ratio:.2f} (median of the rounds)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
