// SPDX-License-Identifier: MIT
#include "dda/hard_case_scenes.h"
#include "dda/verification_scenes.h"

#include <cmath>

#include "dda/geometry.h"
#include "dda/world.h"

namespace dda::scenes {

std::vector<Vec2> irregular_hexagon() {
  std::vector<Vec2> v{{0.62, 0.02}, {0.33, 0.47}, {-0.21, 0.53}, {-0.57, 0.12}, {-0.38, -0.41}, {0.27, -0.46}};
  const PolygonMoments m = polygon_moments(v);
  for (Vec2& p : v) p -= m.centroid;
  return v;
}

Scene spinning_block(const std::vector<Vec2>& shape, BlockModel model, double omega, double dt,
                     bool exact_rotation) {
  Scene s;
  BlockSpec b{shape};
  b.model = model;
  b.initial_velocity[kR0] = omega;
  s.add_block(b);
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.time_step = s.settings.max_time_step = dt;
  s.settings.adapt_time_step = false;
  s.settings.exact_rotation = exact_rotation;
  return s;
}

Scene stiffness_contrast(double e_bottom, double e_top, double force, double nu, double size) {
  Scene s;
  s.materials = {Material{"lower", e_bottom, nu, 2000}, Material{"upper", e_top, nu, 2000}};
  BlockSpec bottom{rectangle(-size, -0.2 * size, 2 * size, 0)};
  bottom.model = BlockModel::Fixed;
  s.add_block(bottom);
  BlockSpec lower{rectangle(0, 0, size, size)};
  lower.material = 0;
  s.add_block(lower);
  BlockSpec upper{rectangle(0, size, size, 2 * size)};
  upper.material = 1;
  s.add_block(upper);
  BlockSpec top{rectangle(-size, 2 * size, 2 * size, 2.2 * size)};
  top.model = BlockModel::Rigid;
  top.prescribed_dofs = 1 << kU0 | 1 << kR0;  // a plate: moves only vertically
  s.add_block(top);
  s.point_loads.push_back(PointLoad{3, Vec2(0.5 * size, 2.1 * size), Vec2(0, -force)});
  s.default_joint.friction_deg = 0;
  s.settings.mode = AnalysisMode::Static;
  s.settings.elastic = ElasticModel::PlaneStrain;
  s.settings.adaptive_penalty = false;
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene tilted_square(double tilt_deg, AnalysisMode mode, double friction_deg, double size) {
  Scene s;
  s.materials[0] = Material{"block", 1e9, 0.25, 2000};
  BlockSpec floor{rectangle(-1.5 * size, -0.5 * size, 2.5 * size, 0)};
  floor.model = BlockModel::Fixed;
  s.add_block(floor);
  BlockSpec sq{rotated(rectangle(0, 0, size, size), deg_to_rad(tilt_deg))};
  sq.model = BlockModel::Rigid;
  s.add_block(sq);
  s.default_joint.friction_deg = friction_deg;
  s.settings.mode = mode;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = mode == AnalysisMode::Dynamic ? 1e-3 : 1e-2;
  return s;
}

Scene loaded_diamonds(double force, BlockModel model, AnalysisMode mode, double size) {
  Scene s;
  const double h = size / std::sqrt(2.0);  // half diagonal
  BlockSpec bottom{{{0, -2 * h}, {h, -h}, {0, 0}, {-h, -h}}};
  bottom.model = BlockModel::Fixed;
  s.add_block(bottom);
  BlockSpec top{{{0, 0}, {h, h}, {0, 2 * h}, {-h, h}}};
  top.model = model;
  s.add_block(top);
  s.point_loads.push_back(PointLoad{1, Vec2(0, h), Vec2(0, -force)});
  s.default_joint.friction_deg = 20;
  s.settings.mode = mode;
  s.settings.time_step = s.settings.max_time_step = mode == AnalysisMode::Dynamic ? 1e-3 : 1e-2;
  return s;
}

Scene slivers(int count, AnalysisMode mode, double length, double thickness, double lift,
              double friction_deg) {
  Scene s;
  s.materials[0] = Material{"sliver", 1e9, 0.25, 2000};
  BlockSpec floor{rectangle(-0.5 * length, -0.1 * length, 1.5 * length, 0)};
  floor.model = BlockModel::Fixed;
  s.add_block(floor);
  double l = length;
  for (int k = 0; k < count; ++k) {
    const double x0 = 0.5 * (length - l);
    s.add_block(BlockSpec{rectangle(x0, lift + k * thickness, x0 + l, lift + (k + 1) * thickness)});
    l *= 0.9;
  }
  s.default_joint.friction_deg = friction_deg;
  s.settings.mode = mode;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = mode == AnalysisMode::Dynamic ? 1e-3 : 1e-2;
  return s;
}

Scene dense_packing(int columns, int rows, double jitter_deg, double d, BlockModel model) {
  Scene s;
  s.materials[0] = Material{"grain", 1e9, 0.25, 2650};
  // An octagon turned by delta reaches R cos(pi/8 - |delta|) along the axes: this spacing keeps
  // every turned grain clear of its neighbours (gaps up to about 0.38 R delta_max).
  const double jitter = deg_to_rad(jitter_deg);
  const double spacing = d * std::cos(kPi / 8 - jitter);
  const double width = columns * spacing, height = rows * spacing;
  const double t = 2 * d;  // wall thickness
  auto wall = [&](double x0, double y0, double x1, double y1, BlockModel m) {
    BlockSpec b{rectangle(x0, y0, x1, y1)};
    b.model = m;
    b.joint_group = 1;
    return s.add_block(b);
  };
  wall(-t, -t, width + t, 0, BlockModel::Fixed);                 // 0 floor
  wall(-t, 0, 0, 1.3 * height, BlockModel::Fixed);               // 1 left
  wall(width, 0, width + t, 1.3 * height, BlockModel::Fixed);    // 2 right
  const int top = wall(0, height, width, height + t, BlockModel::Rigid);  // 3 top plate
  s.blocks[top].prescribed_dofs = 1 << kU0 | 1 << kR0;
  s.point_loads.push_back(PointLoad{top, Vec2(0.5 * width, height + 0.5 * t), Vec2::Zero()});
  unsigned state = 2463534242u;  // fixed LCG: the same angles on every machine
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0;
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const double turn = jitter * (2 * uniform() - 1);
      BlockSpec b{regular_polygon(8, d / 2, Vec2((c + 0.5) * spacing, (r + 0.5) * spacing), kPi / 2 + kPi / 8 + turn)};
      b.model = model;
      s.add_block(b);
    }
  }
  s.default_joint.friction_deg = 25;
  s.joints.push_back(JointRule{0, 1, JointProperties{5, 0, 0}});
  s.joints.push_back(JointRule{1, 1, JointProperties{0, 0, 0, false}});
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  s.settings.max_displacement_ratio = 0.005;
  return s;
}

Scene settling_stack(int count, double gap, double size) {
  Scene s;
  s.materials[0] = Material{"block", 1e9, 0.25, 2000};
  BlockSpec base{rectangle(-size, -0.5 * size, 2 * size, 0)};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  for (int k = 0; k < count; ++k) {
    const double y0 = k * size + (k + 1) * gap;
    BlockSpec b{rectangle(0, y0, size, y0 + size)};
    b.model = BlockModel::Rigid;
    s.add_block(b);
  }
  s.default_joint.friction_deg = 30;
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = 1e-2;
  return s;
}

Scene pushed_row(int count, double push, double gap) {
  Scene s;
  const double dt = 1e-3;
  for (int k = 0; k < count; ++k) {
    const double y0 = 0.1 * (k % 2), x0 = k * (1 + gap);
    BlockSpec b{rectangle(x0, y0, x0 + 1, y0 + 1)};
    b.model = BlockModel::Rigid;
    if (k == 0) {
      b.prescribed_dofs = 1 << kU0 | 1 << kV0 | 1 << kR0;
      b.prescribed_rate[kU0] = push / dt;
    }
    s.add_block(b);
  }
  s.settings.mode = AnalysisMode::Static;
  s.settings.time_step = s.settings.max_time_step = dt;
  s.settings.adapt_time_step = false;
  return s;
}

Scene drop_on_stack(int count, double drop_height, double size, double offset) {
  Scene s = stack(count, size);  // the verification stack, then a block above it, dynamic
  const double y0 = count * size + drop_height;
  BlockSpec falling{rectangle(offset, y0, offset + size, y0 + size)};
  falling.model = BlockModel::Rigid;
  s.add_block(falling);
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  return s;
}

Scene rocking_block(double b, double h, double tilt_rad, double dt) {
  Scene s;
  s.materials[0] = Material{"block", 1e9, 0.25, 2000};
  BlockSpec floor{rectangle(-4 * b, -0.2 * h, 2 * b, 0)};
  floor.model = BlockModel::Fixed;
  s.add_block(floor);
  BlockSpec block{rotated(rectangle(-2 * b, 0, 0, 2 * h), -tilt_rad)};
  block.model = BlockModel::Rigid;
  s.add_block(block);
  s.default_joint.friction_deg = 80;
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.gravity = Vec2(0, -9.81);
  s.settings.time_step = s.settings.max_time_step = dt;
  s.settings.adaptive_penalty = false;
  return s;
}

double rocking_angle_rad(const World& world) {
  const Vec2 v0 = world.blocks().vertex(1, 0), v1 = world.blocks().vertex(1, 1);
  return std::atan2(v0.y() - v1.y(), v1.x() - v0.x());
}

}  // namespace dda::scenes
