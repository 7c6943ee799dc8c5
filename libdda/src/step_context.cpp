// SPDX-License-Identifier: MIT
#include "step_context.h"

namespace dda {

void begin_step(StepContext& ctx) {
  ctx.dt = ctx.penalty = ctx.shear_penalty = 0;
  ctx.pairs.clear();
  ctx.kin.clear();
  ctx.springs.clear();
  ctx.start_state.clear();
  ctx.start_slip.clear();
  ctx.flips.clear();
  ctx.sliding_normal_change = ctx.largest_normal_force = 0;
  ctx.in_pattern.clear();
  ctx.block_k.clear();
  ctx.block_f.clear();
  ctx.prescribed_d.clear();
  ctx.d.clear();
  std::vector<StepCut> cuts = std::move(ctx.report.cuts);
  cuts.clear();
  ctx.report = StepReport{};
  ctx.report.cuts = std::move(cuts);
}

}  // namespace dda
