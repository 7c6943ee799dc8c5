#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""libdda against ntdda (David Doolin's Berkeley DDA, github.com/doolin/ntdda) on the static grids
of square blocks, measured side by side: R x C deformable unit squares on a fixed base, the scenes
of libdda's scenes::square_grid (bench_scaling --scenes gridN).

    python3 scripts/peers_ntdda.py --ntdda /work/ntdda/build/ntdda_run \
        [--build build] [--grids 26,101,401,1601] [--rounds 3] [--steps 0] [--json peers_ntdda.json]

ntdda is not part of this repository: it is built outside it (/work/ntdda/PROVENANCE.txt says from
which commit of doolin/ntdda and with which patches). Its command-line driver, `ntdda_run GEO ANA
ROOT`, reads a DDAML geometry (joint lines, fixed points) and analysis file, cuts the blocks
(ddacut), runs ddanalysis and prints each block's centroid before and after.

For each grid and round the two codes run one after the other (libdda, then ntdda), each on one
thread. ntdda only runs whole analyses, so its time per step is a difference: a run of W + N steps
minus a run of W steps (W = the warm-up, 2 steps as bench_scaling's --warmup), over N; this takes out
reading, block cutting and the first steps' set-up, not the output files ntdda writes every step.
libdda's figures are bench_scaling's own (median step, its CPU time per step).

Units: times in milliseconds per step (wall: time.perf_counter; CPU: resource.getrusage
(RUSAGE_CHILDREN), user + system); lengths in metres; settlement = mean downward displacement of the
top row's centroids over the W + N steps (ntdda) or the warm-up and timed steps (libdda).
"""
from __future__ import annotations

import argparse
import json
import math
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# bench_scaling's named grids: name -> (side, its default timed steps) (examples/bench_scaling.cpp).
GRIDS = {26: ("grid26", 5, 400), 101: ("grid101", 10, 100), 145: ("grid145", 12, 60), 226: ("grid226", 15, 40),
         401: ("grid401", 20, 30), 1601: ("grid1601", 40, 10), 6401: ("grid6401", 80, 5)}
SIZE = 1.0  # m, square_grid's default block side
# The physics of scenes::square_grid and libdda's Settings defaults, as ntdda's DDAML takes them
# (docs/results/peers.md prints the mapping table of scripts/results_peers.py).
E, NU, RHO, G, PHI = 1e10, 0.25, 2600.0, 9.81, 30.0   # Pa, -, kg/m^3, m/s^2, deg
DT, G2, PFACTOR = 1e-2, 0.01, 100.0                  # s, max displacement ratio, pn = PFACTOR * E
S0, F0, G3, H1, H2 = 0.0, 2e-7, 4e-4, 3.0, 2.5       # open-close s0, f0, penetration g3, angle (deg), kn/ks


def geometry_xml(rows: int, cols: int, size: float = SIZE) -> str:
    """ntdda's DDAML geometry of square_grid(rows, cols, size): the joint lines that cut the base
    rectangle (-size, -size)-((cols+1) size, 0) and the rows x cols squares above it (each line
    overshoots its ends by 1e-3 size, as ntdda's examples do, so ddacut finds the crossings), and
    four fixed points inside the base (ntdda pins blocks by penalty springs at points)."""
    e = 1e-3 * size
    lines = []

    def seg(x1, y1, x2, y2):
        if x1 == x2:
            y1, y2 = y1 - e, y2 + e
        else:
            x1, x2 = x1 - e, x2 + e
        lines.append(f'      <Joint type="1"> {x1:.9g} {y1:.9g} {x2:.9g} {y2:.9g} </Joint>')

    left, right = -size, (cols + 1) * size
    seg(left, -size, right, -size)
    seg(left, -size, left, 0)
    seg(right, -size, right, 0)
    seg(left, 0, right, 0)
    for j in range(cols + 1):
        seg(j * size, 0, j * size, rows * size)
    for i in range(1, rows + 1):
        seg(0, i * size, cols * size, i * size)
    h = -0.5 * size
    fixed = [(left + 0.25 * size, h), (right - 0.25 * size, h), (0.5 * (left + right), -0.25 * size),
             (0.5 * (left + right), -0.75 * size)]
    pts = "\n".join(f"      <Point> {x:.9g} {y:.9g} </Point>" for x, y in fixed)
    return ('<?xml version="1.0" standalone="no"?>\n<Berkeley:DDA xmlns:Berkeley="http://www.tsoft.com/~bdoolin/dda">\n'
            "<Berkeley:Geometry>\n   <Berkeley:Edgenodedist distance=\"%g\"/>\n   <Jointlist>\n%s\n   </Jointlist>\n"
            "   <Fixedpointlist>\n%s\n   </Fixedpointlist>\n</Berkeley:Geometry>\n</Berkeley:DDA>\n"
            % (1e-3 * size, "\n".join(lines), pts))


def analysis_xml(steps: int, autotimestep: str = "no", autopenalty: str = "yes") -> str:
    """ntdda's DDAML analysis file: static analysis, `steps` steps of dt = 1e-2 s, the grid's
    material, 30 deg joints, penalty pn = 100 E (adaptive when autopenalty is "yes": ntdda then
    rescales pn every step, by at most 1/3 down, to hold the penetration near g3 w0, with w0 half
    the size of the whole model), the open-close constants of libdda."""
    return f'''<?xml version="1.0" standalone="no"?>
<Berkeley:DDA xmlns:Berkeley="http://www.tsoft.com/~bdoolin/dda">
<!-- Bogus comment to keep ddaml tree-stripping from seg faulting on bad child node. -->
<Analysis type="static">
  <Analysistype type="static"/>
  <Rotation type="exact"/>
  <Gravity flag="no"/>
  <Gravaccel value="{G}"/>
  <Autotimestep flag="{autotimestep}"/>
  <Autopenalty flag="{autopenalty}" pfactor="{PFACTOR:g}"/>
  <Planestrain flag="yes"/>
  <Numtimesteps timesteps="{steps}"/>
  <Maxtimestep maxtimestep="{DT:g}"/>
  <Opencloselimit maxopenclose="8"/>
  <Maxdisplacement maxdisplacement="{G2:g}"/>
  <Saveinterval step="1000000"/>
  <AConstants>
    <Openclose value="{S0:g}"/>
    <Opencriteria value="{F0:g}"/>
    <NormSpringPen value="{G3:g}"/>
    <AngleOverlap value="{H1:g}"/>
    <ShearNormRatio value="{H2:g}"/>
  </AConstants>
  <Blockmaterial type="1">
    <Unitmass> {RHO:g} </Unitmass>
    <Unitweight> {RHO * G:.10g} </Unitweight>
    <Youngsmod> {E:g} </Youngsmod>
    <Poissonratio> {NU:g} </Poissonratio>
    <Damping> 0 </Damping>
    <Istress> 0 0 0 </Istress>
    <Ivelocity> 0 0 0 </Ivelocity>
    <Istrain> 0 0 0 </Istrain>
  </Blockmaterial>
  <Jointproperties type="1">
    <Friction> {PHI:g} </Friction>
    <Cohesion> 0 </Cohesion>
    <Tensile> 0 </Tensile>
  </Jointproperties>
</Analysis>
</Berkeley:DDA>
'''


def timed(cmd: list[str], cwd: Path, timeout: float, completed_marker: str | None = None) -> tuple[float, float, str]:
    """Runs cmd; returns (wall s, CPU s of the child, user + system, its stdout). A non-zero exit
    is an error, unless its output holds `completed_marker` (a run that finished its work and then
    crashed on the way out): then the stdout gets a line `exit-status N`."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    text = done.stdout
    if done.returncode != 0:
        if completed_marker is None or completed_marker not in text + done.stderr:
            raise RuntimeError(f"{shlex.join(cmd)} failed ({done.returncode}): {done.stderr[-2000:]}")
        text += f"\nexit-status {done.returncode}\n"
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), text


def centroids(stdout: str, tag: str) -> list[tuple[float, float]]:
    """The `tag i x y` lines ntdda_run prints (tag: centroid0 before, centroid1 after)."""
    return [(float(p[2]), float(p[3])) for p in (l.split() for l in stdout.splitlines()) if p and p[0] == tag]


def top_row_settlement(stdout: str, rows: int, size: float = SIZE) -> float | None:
    """Mean drop (m) of the centroids of the blocks that started in the top row."""
    c0, c1 = centroids(stdout, "centroid0"), centroids(stdout, "centroid1")
    if not c0 or len(c0) != len(c1):
        return None
    top = [i for i, (_, y) in enumerate(c0) if abs(y - (rows - 0.5) * size) < 0.25 * size]
    return statistics.fmean(c0[i][1] - c1[i][1] for i in top) if top else None


def ntdda_round(exe: Path, rows: int, steps: int, warmup: int, autotimestep: str, autopenalty: str,
                timeout: float) -> dict:
    """One ntdda measurement: runs of warmup and warmup + steps steps in a scratch folder."""
    with tempfile.TemporaryDirectory(prefix="peers_ntdda_") as tmp:
        d = Path(tmp)
        (d / "grid.geo").write_text(geometry_xml(rows, rows))
        out = {}
        for n in (warmup, warmup + steps):
            (d / "grid.ana").write_text(analysis_xml(n, autotimestep, autopenalty))
            out[n] = timed([str(exe), "grid.geo", "grid.ana", "grid"], d, timeout, "analysis complete")
    (w0, c0, t0), (w1, c1, text) = out[warmup], out[warmup + steps]
    crashes = sorted({line.split()[1] for t in (t0, text) for line in t.splitlines() if line.startswith("exit-status")})
    return {"ms_per_step": 1e3 * (w1 - w0) / steps, "cpu_ms_per_step": 1e3 * (c1 - c0) / steps,
            "run_seconds": w1, "top_row_settlement_m": top_row_settlement(text, rows),
            "blocks": len(centroids(text, "centroid0")),
            "note": f"ntdda crashed after completing the analysis (exit status {', '.join(crashes)})" if crashes else ""}


def libdda_round(build: Path, scene: str, steps: int, warmup: int, threads: int, timeout: float) -> dict:
    """One bench_scaling run of the named grid; its median step and CPU time per step."""
    with tempfile.TemporaryDirectory(prefix="peers_libdda_") as tmp:
        js = Path(tmp) / "bench.json"
        cmd = [str(build / "examples" / "bench_scaling"), "--scenes", scene, "--steps", str(steps),
               "--warmup", str(warmup), "--threads", str(threads), "--json", str(js)]
        timed(cmd, ROOT, timeout)
        r = json.loads(js.read_text())["sizes"][0]
    rows = r.get("row_settlement_m") or []
    return {"ms_per_step": 1e3 * r["step_seconds"], "cpu_ms_per_step": 1e3 * r["step_cpu_seconds"],
            "blocks": r["particles"], "top_row_settlement_m": rows[-1] if rows else None,
            "unconverged_steps": r.get("unconverged_steps"), "note": r.get("note", "")}


def median(xs: list) -> float | None:
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    return statistics.median(xs) if xs else None


def ntdda_commit(exe: Path) -> str:
    """The doolin/ntdda commit recorded in PROVENANCE.txt next to the build ('unknown' if absent)."""
    for folder in (exe.resolve().parent, *exe.resolve().parents):
        prov = folder / "PROVENANCE.txt"
        if prov.exists():
            for line in prov.read_text().splitlines():
                if line.lower().startswith("commit:"):
                    return line.split(":", 1)[1].strip()
    return "unknown"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ntdda", type=Path, required=True, help="ntdda's command-line driver (ntdda_run)")
    p.add_argument("--build", type=Path, default=ROOT / "build", help="libdda build folder (default: build)")
    p.add_argument("--grids", default="26,101,401,1601", help="block counts: 26, 101, 145, 226, 401, 1601, 6401")
    p.add_argument("--rounds", type=int, default=3, help="alternating rounds per grid (median reported)")
    p.add_argument("--steps", type=int, default=0, help="timed steps (0: bench_scaling's own for each grid)")
    p.add_argument("--warmup", type=int, default=2, help="untimed steps before the timed ones")
    p.add_argument("--threads", type=int, default=1, help="libdda's Settings::threads (ntdda has one)")
    p.add_argument("--ntdda-autotimestep", choices=("no", "yes"), default="no",
                   help="ntdda's Autotimestep (no: dt fixed at 1e-2 s, libdda's cap)")
    p.add_argument("--ntdda-autopenalty", choices=("yes", "no"), default="no",
                   help="ntdda's Autopenalty (no: pn = 100 E, the closer physics; yes: ntdda's adaptive pn, "
                        "whose rule differs from libdda's adaptive_penalty and softens the contacts)")
    p.add_argument("--timeout", type=float, default=7200, help="seconds allowed to one run of either code")
    p.add_argument("--json", type=Path, default=Path("peers_ntdda.json"), help="output file")
    a = p.parse_args(argv)
    build = a.build if a.build.is_absolute() else (Path.cwd() / a.build)
    out = {"ntdda_commit": ntdda_commit(a.ntdda), "ntdda": str(a.ntdda.resolve()),
           "command": shlex.join([sys.executable, *sys.argv]) if argv is None else shlex.join(argv),
           "rounds": a.rounds, "warmup": a.warmup, "libdda_threads": a.threads,
           "ntdda_autotimestep": a.ntdda_autotimestep,
           "ntdda_autopenalty": a.ntdda_autopenalty, "grids": []}
    for n in (int(x) for x in a.grids.split(",") if x.strip()):
        if n not in GRIDS:
            p.error(f"--grids: {n} is not one of {sorted(GRIDS)}")
        scene, side, default_steps = GRIDS[n]
        steps = a.steps or default_steps
        lib, ntd = [], []
        for k in range(a.rounds):
            lib.append(libdda_round(build, scene, steps, a.warmup, a.threads, a.timeout))
            ntd.append(ntdda_round(a.ntdda, side, steps, a.warmup, a.ntdda_autotimestep,
                                   a.ntdda_autopenalty, a.timeout))
            print(f"peers: {scene} round {k + 1}/{a.rounds}: libdda {lib[-1]['ms_per_step']:.3g} ms/step, "
                  f"ntdda {ntd[-1]['ms_per_step']:.3g} ms/step", file=sys.stderr)
        g = {"grid": scene, "blocks": side * side + 1, "steps": steps,
             "libdda": {"ms_per_step": median([r["ms_per_step"] for r in lib]),
                        "cpu_ms_per_step": median([r["cpu_ms_per_step"] for r in lib]),
                        "ms_per_step_rounds": [r["ms_per_step"] for r in lib],
                        "top_row_settlement_m": lib[-1]["top_row_settlement_m"],
                        "unconverged_steps": lib[-1]["unconverged_steps"], "note": lib[-1]["note"]},
             "ntdda": {"ms_per_step": median([r["ms_per_step"] for r in ntd]),
                       "cpu_ms_per_step": median([r["cpu_ms_per_step"] for r in ntd]),
                       "ms_per_step_rounds": [r["ms_per_step"] for r in ntd],
                       "blocks_cut": ntd[-1]["blocks"],
                       "note": "; ".join(sorted({r["note"] for r in ntd if r["note"]})),
                       "top_row_settlement_m": ntd[-1]["top_row_settlement_m"],
                       "settlement_note": "from ntdda_run's centroid0/centroid1 lines (block centroids "
                                          "before the first and after the last step)"}}
        out["grids"].append(g)
    a.json.write_text(json.dumps(out, indent=2) + "\n")
    print(f"peers: wrote {a.json}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
