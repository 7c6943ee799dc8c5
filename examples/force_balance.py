# SPDX-License-Identifier: MIT
"""Force balance of a biaxial specimen under the consolidation servo or in loading
(dda.biaxial.force_balance).

    python3 examples/force_balance.py CHECKPOINT [--steps N] [--load]

CHECKPOINT is a biaxial checkpoint: biaxial_sand --checkpoint-every writes OUT/checkpoint.bin,
bench_scaling --cache DIR writes DIR/prepared_*.bin. Takes N more steps (default 1) with the
plates' servo loads at config.consolidation_stress, as BiaxialTest.consolidate does, or with
--load as a loading segment does (the top plate moved down strain_per_step * initial_height a
step, the side plates at sigma3), whatever the checkpoint's own stage (a diagnosis, not a
continuation of its run), and prints after each step what each plate puts on the grains and what
the grains' inertia term carries (N/m), with the share of the top plate's load that reaches the
bottom plate. A specimen still compacting, or loaded faster than static mode's inertia term lets
the load through, shows the top plate's load going into that term instead of to the bottom plate:
then sigma1 (the top plate's) reads that drag, not the specimen's stress.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

import dda
from dda.biaxial import force_balance


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("checkpoint", help="biaxial checkpoint file (BiaxialTest.save_checkpoint)")
    p.add_argument("--steps", type=int, default=1, help="steps to take and report (default 1)")
    p.add_argument("--load", action="store_true",
                   help="loading steps (top plate displacement-controlled) instead of the consolidation servo")
    args = p.parse_args(argv)
    if args.steps < 1:
        p.error(f"--steps must be at least 1, got {args.steps}")
    test, _ = dda.load_biaxial_checkpoint(args.checkpoint)
    world = test.world
    if args.load and test.initial_height <= 0:
        p.error("--load needs a consolidated specimen (the checkpoint's initial_height is 0)")
    # As consolidate(): the top plate is load-controlled, free in v0 only.
    world.set_prescribed(test.top_plate, 1 << int(dda.Dof.U0) | 1 << int(dda.Dof.R0), np.zeros(6))
    print(f"{test.particles} particles, step {world.step_count}, {'loading' if args.load else 'consolidation servo'}; "
          "forces on the grains in N/m (y up)")
    for _ in range(args.steps):
        if args.load:  # as BiaxialTest.run_protocol's loading segments
            test.prescribe_shear_step()
        else:
            test.set_servo_loads(test.config.consolidation_stress)
        report = world.step()
        b = force_balance(test, report)
        share = f"{-b['bottom'][1] / b['top'][1]:.3f}" if b["top"][1] != 0 else "-, no top load"
        print(f"step {report.step} (dt {b['dt_s']:.3e} s): top {b['top'][1]:.1f}, bottom {b['bottom'][1]:.1f}, "
              f"sides {b['left'][1] + b['right'][1]:.1f} (bottom / top {share}); plates {b['plates'][1]:.1f} = inertia {b['inertia'][1]:.1f} "
              f"+ residual {b['residual'][1]:.1f}; mean grain move {b['mean_grain_move_m'][1]:.3e} m; "
              f"sigma1 {test.sigma1 / 1e3:.1f} kPa, sigma3 {test.sigma3 / 1e3:.1f} kPa")
    return 0


if __name__ == "__main__":
    sys.exit(main())
