// SPDX-License-Identifier: MIT
#include "update.h"

#include <algorithm>
#include <cmath>

#include "assemble_block.h"
#include "dda/geometry.h"

namespace dda {

Vec2 move_point(const Vec2& x, const Vec2& c, const Vec6& d, bool exact_rotation) {
  const Vec2 X = x - c;
  if (!exact_rotation) return x + displacement_matrix(X.x(), X.y()) * d;
  // Strain first, then the exact rotation.
  const Vec2 s(X.x() + d[kEpsX] * X.x() + d[kGammaXY] / 2 * X.y(),
               X.y() + d[kGammaXY] / 2 * X.x() + d[kEpsY] * X.y());
  const double cr = std::cos(d[kR0]), sr = std::sin(d[kR0]);
  return c + Vec2(d[kU0], d[kV0]) + Vec2(cr * s.x() - sr * s.y(), sr * s.x() + cr * s.y());
}

double block_map_determinant(const Vec6& d, bool exact_rotation) {
  const double strain = (1 + d[kEpsX]) * (1 + d[kEpsY]) - d[kGammaXY] * d[kGammaXY] / 4;
  return exact_rotation ? strain : strain + d[kR0] * d[kR0];
}

int first_inverted_block(const World& world, const StepContext& ctx, double* det) {
  const Blocks& b = world.blocks();
  const bool exact = world.settings().exact_rotation;
  for (int i = 0; i < b.count(); ++i) {
    if (b.model[i] != BlockModel::Deformable) continue;
    const double j = block_map_determinant(ctx.d[i], exact);
    if (!(j > 0) || !std::isfinite(j)) {
      if (det) *det = j;
      return i;
    }
  }
  return -1;
}

double max_penetration(const World& world, const StepContext& ctx) {
  double worst = 0;
  const std::vector<Contact>& contacts = world.contacts();
  for (size_t c = 0; c < contacts.size(); ++c)
    if (contacts[c].state != ContactState::Open) worst = std::max(worst, -ctx.kin[c].gap);
  return worst;
}

double update(const Scene& scene, double w0, double max_youngs_modulus, WorldState& state, StepContext& ctx) {
  Blocks& b = state.blocks;
  const Settings& s = scene.settings;
  const bool exact = s.exact_rotation;
  const double dt = ctx.dt;
  // Load points and anchors first: they need the block centroids of the start of the step.
  for (size_t l = 0; l < scene.point_loads.size(); ++l) {
    const int i = scene.point_loads[l].block;
    Vec2& p = state.load_points[l];
    p = move_point(p, b.centroid[i], ctx.d[i], exact);
  }
  for (size_t a = 0; a < scene.anchored_points.size(); ++a) {
    const int i = scene.anchored_points[a].block;
    Vec2& p = state.anchor_points[a];
    p = move_point(p, b.centroid[i], ctx.d[i], exact);
    state.anchor_targets[a] += scene.anchored_points[a].step_motion(state.time, dt);  // as assembled
  }
  for (int i = 0; i < b.count(); ++i) {
    const Vec6& d = ctx.d[i];
    b.last_displacement[i] = d;
    if (b.model[i] == BlockModel::Fixed) continue;
    const Vec2 c = b.centroid[i];
    for (int k = b.vertex_begin[i]; k < b.vertex_begin[i + 1]; ++k) {
      const Vec2 x = move_point(Vec2(b.xy[2 * k], b.xy[2 * k + 1]), c, d, exact);
      b.xy[2 * k] = x.x();
      b.xy[2 * k + 1] = x.y();
    }
    const PolygonMoments m = polygon_moments(&b.xy[2 * b.vertex_begin[i]], b.vertex_count(i));
    b.area[i] = m.area;
    b.centroid[i] = m.centroid;
    b.sxx[i] = m.sxx;
    b.syy[i] = m.syy;
    b.sxy[i] = m.sxy;
    b.rotation_rad[i] += d[kR0];
    if (b.model[i] == BlockModel::Deformable) {
      const Material& mat = scene.materials[b.material[i]];
      Vec3 sig = b.stress[i] + elastic_matrix(mat.youngs_modulus, mat.poisson_ratio, s.elastic) *
                                   d.segment<3>(3);
      if (exact && d[kR0] != 0) {
        const double cr = std::cos(d[kR0]), sr = std::sin(d[kR0]);
        Eigen::Matrix2d R, S;
        R << cr, -sr, sr, cr;
        S << sig[0], sig[2], sig[2], sig[1];
        S = R * S * R.transpose();
        sig = Vec3(S(0, 0), S(1, 1), S(0, 1));
      }
      b.stress[i] = sig;
    }
    if (s.mode == AnalysisMode::Dynamic) b.velocity[i] = s.velocity_ratio * (2 * d / dt - b.velocity[i]);
    else b.velocity[i].setZero();
  }
  // Contact memory and resultant contact forces.
  std::fill(b.contact_force.begin(), b.contact_force.end(), Vec2::Zero());
  std::vector<Contact>& contacts = state.contacts;
  double pm = 0;
  bool any_closed = false;
  for (size_t c = 0; c < contacts.size(); ++c) {
    Contact& con = contacts[c];
    const ContactKinematics& k = ctx.kin[c];
    con.gap = k.gap;
    if (con.state == ContactState::Open) {
      con.normal_force = con.shear_force = con.shear_elastic = 0;
      con.bonded = false;
      continue;
    }
    any_closed = true;
    pm = std::max(pm, -k.gap);
    con.normal_force = ctx.penalty * std::max(-k.gap, 0.0);
    if (con.state == ContactState::Locked) {
      con.shear_elastic = k.shear;
      con.shear_force = -ctx.shear_penalty * k.shear;  // the spring resists the shear
    } else {
      con.bonded = false;
      con.shear_force = -con.slip_sign * (con.normal_force * k.friction_tan + k.cohesion_force);
      con.shear_elastic = -con.shear_force / ctx.shear_penalty;  // the spring sits at the limit
    }
    const Vec2 f = contact_force_on_a(con);  // on block a
    b.contact_force[con.a] += f;
    b.contact_force[con.b] -= f;
  }
  double pn = ctx.penalty;
  if (s.adaptive_penalty && any_closed) {
    pn *= std::min(s.max_penalty_growth, std::max(pm / w0 / s.penetration_target, 1.0 / 3.0));
    pn = std::max(pn, s.min_penalty_factor * max_youngs_modulus);
  }
  return pn;
}

}  // namespace dda
