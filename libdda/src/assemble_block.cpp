// SPDX-License-Identifier: MIT
#include "assemble_block.h"

#include "dda/geometry.h"

namespace dda {

Mat3 elastic_matrix(double e, double nu, ElasticModel model) {
  Mat3 c = Mat3::Zero();
  if (model == ElasticModel::PlaneStress) {
    const double f = e / (1 - nu * nu);
    c << f, f * nu, 0, f * nu, f, 0, 0, 0, f * (1 - nu) / 2;
  } else {
    const double f = e / ((1 + nu) * (1 - 2 * nu));
    c << f * (1 - nu), f * nu, 0, f * nu, f * (1 - nu), 0, 0, 0, f * (1 - 2 * nu) / 2;
  }
  return c;
}

Mat6 mass_matrix(double s, double sxx, double syy, double sxy) {
  Mat6 m = Mat6::Zero();
  m(0, 0) = m(1, 1) = s;
  m(2, 2) = sxx + syy;
  m(2, 3) = -sxy;
  m(2, 4) = sxy;
  m(2, 5) = (sxx - syy) / 2;
  m(3, 3) = sxx;
  m(3, 5) = sxy / 2;
  m(4, 4) = syy;
  m(4, 5) = sxy / 2;
  m(5, 5) = (sxx + syy) / 4;
  return m.selfadjointView<Eigen::Upper>();
}

void assemble_block(const World& world, StepContext& ctx) {
  const Blocks& b = world.blocks();
  const Scene& scene = world.scene();
  const Settings& s = scene.settings;
  const int n = b.count();
  const double dt = ctx.dt;
  ctx.block_k.assign(n, Mat6::Zero());
  ctx.block_f.assign(n, Vec6::Zero());
  ctx.prescribed_d.assign(n, Vec6::Zero());
  const bool inertia = s.mode != AnalysisMode::PureStatic;
  const bool dynamic = s.mode == AnalysisMode::Dynamic;
  const bool gravity = s.gravity.squaredNorm() > 0;

  // Schedules: a rate's step distance is its mean over the step, a load its value at the end.
  const double t0 = world.time(), t1 = t0 + dt;
  for (int i = 0; i < n; ++i) {
    if (b.model[i] == BlockModel::Fixed) continue;
    if (b.prescribed[i] != 0) {
      const double factor = scene.blocks[i].rate_schedule.mean(t0, t1);
      for (int k = 0; k < 6; ++k)
        if (b.prescribed[i] >> k & 1) ctx.prescribed_d[i][k] = b.prescribed_rate[i][k] * factor * dt;
    }
    const Material& mat = scene.materials[b.material[i]];
    Mat6& K = ctx.block_k[i];
    Vec6& F = ctx.block_f[i];
    const double S = b.area[i];
    if (b.model[i] == BlockModel::Deformable) {
      K.block<3, 3>(3, 3) += S * elastic_matrix(mat.youngs_modulus, mat.poisson_ratio, s.elastic);
      F.segment<3>(3) -= S * b.stress[i];
    }
    // Mass is conserved: a block of density rho (the material's, at the start) and initial
    // area S0 has mass m = rho S0 however it strains. Shi's mass matrix ([S88] Eq. 2.57)
    // M = rho integral(T^T T) dA over the current shape, with rho the material density, as his
    // code takes it, would make the mass rho S follow the strained area. Shi's strain is
    // uniform within a block, so the material's current density is uniform too, rho S0 / S
    // (S / S0 is the Jacobian of the block's map), and the consistent mass matrix is Eq. 2.57
    // with that density: M = rho (S0 / S) integral(T^T T) dA. All terms scale alike: the
    // rotational and strain terms (Sxx, Syy, Sxy) are the current shape's moments of the same
    // conserved mass, i.e. the block's true rotational inertia about its current centroid.
    // The body force rho S0 g is the weight of that mass.
    const double density = mat.density * b.initial_area[i] / S;
    if (inertia) {
      const Mat6 M = density * mass_matrix(S, b.sxx[i], b.syy[i], b.sxy[i]);
      K += (2 / (dt * dt)) * M;
      if (dynamic) F += (2 / dt) * M * b.velocity[i];
    }
    if (gravity) F.head<2>() += mat.density * b.initial_area[i] * s.gravity;
  }
  for (size_t l = 0; l < scene.point_loads.size(); ++l) {
    const PointLoad& pl = scene.point_loads[l];
    if (b.model[pl.block] == BlockModel::Fixed) continue;
    const Vec2 x = world.point_load_position(static_cast<int>(l)) - b.centroid[pl.block];
    ctx.block_f[pl.block] += displacement_matrix(x.x(), x.y()).transpose() * (pl.force * pl.schedule.at(t1));
  }
  const double pf = s.fixed_point_penalty_factor * world.max_youngs_modulus();
  for (size_t a = 0; a < scene.anchored_points.size(); ++a) {
    const AnchoredPoint& ap = scene.anchored_points[a];
    if (b.model[ap.block] == BlockModel::Fixed) continue;
    const Vec2 p = world.anchor_position(static_cast<int>(a));
    const Vec2 x = p - b.centroid[ap.block];
    const Mat26 T = displacement_matrix(x.x(), x.y());
    const Vec2 target = world.anchor_target(static_cast<int>(a)) + ap.step_motion(t0, dt);
    ctx.block_k[ap.block] += pf * T.transpose() * T;
    ctx.block_f[ap.block] += pf * T.transpose() * (target - p);
  }
}

}  // namespace dda
