// SPDX-License-Identifier: MIT
#include "dda/verification_scenes.h"

#include <cmath>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/world.h"

namespace dda::scenes {

Scene incline(double slope_deg, double friction_deg, AnalysisMode mode, double g, double size,
              double length, double start) {
  Scene s;
  s.materials[0] = Material{"rock", 1e9, 0.25, 2000};
  const double a = deg_to_rad(slope_deg);
  BlockSpec plank{rotated(rectangle(0, -0.5, length, 0), a)};
  plank.model = BlockModel::Fixed;
  s.add_block(plank);
  BlockSpec block{rotated(rectangle(start, 0, start + size, size), a)};
  block.model = BlockModel::Rigid;
  s.add_block(block);
  s.default_joint.friction_deg = friction_deg;
  s.settings.mode = mode;
  s.settings.gravity = Vec2(0, -g);
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  s.settings.adaptive_penalty = false;
  return s;
}

Scene level_incline(double slope_deg, double friction_deg, double gap, double size, double g, double length,
                    double start) {
  Scene s;
  s.materials[0] = Material{"rock", 1e9, 0.25, 2000};
  BlockSpec plank{rectangle(0, -0.5, length, 0)};
  plank.model = BlockModel::Fixed;
  s.add_block(plank);
  BlockSpec block{rectangle(start, gap, start + size, gap + size)};
  block.model = BlockModel::Rigid;
  s.add_block(block);
  s.default_joint.friction_deg = friction_deg;
  const double a = deg_to_rad(slope_deg);
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.gravity = Vec2(g * std::sin(a), -g * std::cos(a));
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  s.settings.adaptive_penalty = false;
  return s;
}

double incline_displacement(const World& world, double slope_deg) {
  const double a = deg_to_rad(slope_deg);
  const Vec2 d = world.blocks().centroid[1] - world.blocks().initial_centroid[1];
  return -(d.x() * std::cos(a) + d.y() * std::sin(a));
}

Scene spinning_square(double omega, double dt, bool exact_rotation) {
  Scene s;
  BlockSpec b{rectangle(-0.5, -0.5, 0.5, 0.5)};
  b.model = BlockModel::Rigid;
  b.initial_velocity[kR0] = omega;
  s.add_block(b);
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.time_step = s.settings.max_time_step = dt;
  s.settings.adapt_time_step = false;
  s.settings.exact_rotation = exact_rotation;
  return s;
}

Scene compressed_block(double force, double e, double nu, double size) {
  Scene s;
  s.materials[0] = Material{"specimen", e, nu, 2000};
  BlockSpec bottom{rectangle(-size, -0.2 * size, 2 * size, 0)};
  bottom.model = BlockModel::Fixed;
  s.add_block(bottom);
  s.add_block(BlockSpec{rectangle(0, 0, size, size)});
  BlockSpec top{rectangle(-size, size, 2 * size, 1.2 * size)};
  top.model = BlockModel::Rigid;
  top.prescribed_dofs = 1 << kU0 | 1 << kR0;  // a plate: moves only vertically
  s.add_block(top);
  s.point_loads.push_back(PointLoad{2, Vec2(0.5 * size, 1.1 * size), Vec2(0, -force)});
  s.default_joint.friction_deg = 0;
  s.settings.mode = AnalysisMode::Static;
  s.settings.elastic = ElasticModel::PlaneStrain;
  s.settings.adaptive_penalty = false;
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene stack(int count, double size, double g, double density) {
  Scene s;
  s.materials[0] = Material{"block", 1e9, 0.25, density};
  BlockSpec base{rectangle(-size, -0.5 * size, 2 * size, 0)};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  for (int k = 0; k < count; ++k) {
    BlockSpec b{rectangle(0, k * size, size, (k + 1) * size)};
    b.model = BlockModel::Rigid;
    s.add_block(b);
  }
  s.default_joint.friction_deg = 30;
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -g);
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene diamonds(double force, double size) {
  Scene s;
  const double h = size / std::sqrt(2.0);  // half diagonal
  BlockSpec bottom{{{0, -2 * h}, {h, -h}, {0, 0}, {-h, -h}}};
  bottom.model = BlockModel::Fixed;
  s.add_block(bottom);
  BlockSpec top{{{0, 0}, {h, h}, {0, 2 * h}, {-h, h}}};
  top.model = BlockModel::Rigid;
  s.add_block(top);
  s.point_loads.push_back(PointLoad{1, Vec2(0, h), Vec2(0, -force)});
  s.default_joint.friction_deg = 20;
  s.settings.mode = AnalysisMode::Static;
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene square_grid(int rows, int columns, double size) {
  if (rows < 1 || columns < 1 || !(size > 0) || !std::isfinite(size))
    throw InputError("square_grid: rows and columns >= 1 and a finite size > 0 (m), got " + std::to_string(rows) +
                     " x " + std::to_string(columns) + ", size " + std::to_string(size));
  Scene s;
  s.materials[0] = Material{"rock", 1e10, 0.25, 2600};
  BlockSpec base{rectangle(-size, -size, (columns + 1) * size, 0)};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) s.add_block(BlockSpec{rectangle(c * size, r * size, (c + 1) * size, (r + 1) * size)});
  s.default_joint.friction_deg = 30;
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene granular_box(int rows, int columns) {
  Scene s;
  s.materials[0] = Material{"grain", 1e8, 0.25, 2650};
  const double d = 0.02, gap = 0.004;
  const double width = columns * (d + gap) + gap;
  BlockSpec floor{rectangle(-0.02, -0.02, width + 0.02, 0)};
  floor.model = BlockModel::Fixed;
  floor.joint_group = 1;
  s.add_block(floor);
  BlockSpec left{rectangle(-0.02, 0, 0, rows * (d + gap) + 0.05)};
  left.model = BlockModel::Fixed;
  left.joint_group = 1;
  s.add_block(left);
  BlockSpec right{rectangle(width, 0, width + 0.02, rows * (d + gap) + 0.05)};
  right.model = BlockModel::Fixed;
  right.joint_group = 1;
  s.add_block(right);
  unsigned state = 12345u;  // fixed LCG: same jitter on every machine
  auto jitter = [&]() {
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / 16777216.0 - 0.5) * gap * 0.5;
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const Vec2 center(gap + d / 2 + c * (d + gap) + jitter(), gap + d / 2 + r * (d + gap) + jitter());
      BlockSpec b{regular_polygon(11, d / 2, center, kPi / 2 + 0.1 * jitter() / gap)};
      s.add_block(b);
    }
  }
  s.default_joint.friction_deg = 25;
  s.joints.push_back(JointRule{0, 1, JointProperties{5, 0, 0}});
  s.joints.push_back(JointRule{1, 1, JointProperties{0, 0, 0, false}});
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  return s;
}

}  // namespace dda::scenes
