// SPDX-License-Identifier: MIT
#include "dda/world.h"

#include "solver/pattern_selection.h"
#include "stage_timer.h"
#include "step_cuts.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <utility>

#include "assemble_block.h"
#include "assemble_contact.h"
#include "broad_phase.h"
#include "contact_detect.h"
#include "dda/errors.h"
#include "dda/geometry.h"
#include "solver/linear_solve.h"
#include "open_close.h"
#include "dda/settings_table.h"
#include "time_step.h"
#include "update.h"

namespace dda {

std::vector<Vec2> Blocks::vertices(int i) const {
  std::vector<Vec2> v;
  for (int k = 0; k < vertex_count(i); ++k) v.push_back(vertex(i, k));
  return v;
}

const char* to_string(StepCut c) {
  switch (c) {
    case StepCut::OpenCloseLimit: return "open-close limit";
    case StepCut::DisplacementRatio: return "displacement ratio";
    case StepCut::Penetration: return "penetration";
    case StepCut::Inversion: return "block inverted";
  }
  return "?";
}

namespace {

[[noreturn]] void refuse(const std::string& what) { throw InputError(what); }

void check_positive(double v, const std::string& name) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream m;
    m << name << " must be positive and finite, got " << v;
    refuse(m.str());
  }
}

}  // namespace

double scene_half_extent(const Scene& scene) {
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const BlockSpec& b : scene.blocks)
    for (const Vec2& v : b.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  return 0.5 * (hi - lo).maxCoeff();
}

double shi_search_distance(const Scene& scene) {
  return 2.5 * scene.settings.max_displacement_ratio * scene_half_extent(scene);
}

World::World(const Scene& scene) : scene_(scene) {
  const Scene& sc = scene_;
  validate_settings(sc.settings);
  if (sc.blocks.empty()) refuse("scene has no blocks");
  if (sc.materials.empty()) refuse("scene has no materials");
  for (size_t m = 0; m < sc.materials.size(); ++m) {
    const Material& mat = sc.materials[m];
    const std::string name = "material " + std::to_string(m) + " ('" + mat.name + "')";
    check_positive(mat.youngs_modulus, name + " youngs_modulus");
    check_positive(mat.density, name + " density");
    if (!(mat.poisson_ratio > -1 && mat.poisson_ratio < 0.5)) {
      std::ostringstream msg;
      msg << name << " poisson_ratio must be in (-1, 0.5), got " << mat.poisson_ratio;
      refuse(msg.str());
    }
    e_max_ = std::max(e_max_, mat.youngs_modulus);
  }
  // Joint table over the groups the blocks use, compacted to slots 0..k-1 so that its size
  // follows the scene (a group id of 2^31 - 1 costs nothing); rules between groups no block has
  // are checked and otherwise ignored. Dense k x k up to kDenseJointSlots slots, sparse beyond.
  std::vector<int> ids;
  for (size_t i = 0; i < sc.blocks.size(); ++i) {
    if (sc.blocks[i].joint_group < 0) refuse("block " + std::to_string(i) + " has a negative joint_group");
    ids.push_back(sc.blocks[i].joint_group);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  groups_ = static_cast<int>(ids.size());
  auto slot_of = [&](int group) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), group);
    return it != ids.end() && *it == group ? static_cast<int>(it - ids.begin()) : -1;
  };
  for (const BlockSpec& spec : sc.blocks) group_slot_.push_back(slot_of(spec.joint_group));
  auto check_joint = [&](const JointProperties& j, const std::string& name) {
    if (!(j.friction_deg >= 0 && j.friction_deg < 90)) {
      std::ostringstream msg;
      msg << name << " friction_deg must be in [0, 90), got " << j.friction_deg;
      refuse(msg.str());
    }
    if (!(j.cohesion >= 0) || !std::isfinite(j.cohesion)) refuse(name + " cohesion must be >= 0");
    if (!(j.tensile_strength >= 0) || !std::isfinite(j.tensile_strength))
      refuse(name + " tensile_strength must be >= 0");
  };
  check_joint(sc.default_joint, "default_joint");
  joint_props_.push_back(sc.default_joint);
  const bool dense = groups_ <= kDenseJointSlots;
  if (dense) joint_table_.assign(static_cast<size_t>(groups_) * groups_, 0);
  for (size_t r = 0; r < sc.joints.size(); ++r) {
    const JointRule& rule = sc.joints[r];
    if (rule.group_a < 0 || rule.group_b < 0) refuse("joint rule " + std::to_string(r) + " has a negative group");
    check_joint(rule.joint, "joint rule " + std::to_string(r));
    const int sa = slot_of(rule.group_a), sb = slot_of(rule.group_b);
    if (sa < 0 || sb < 0) continue;
    joint_props_.push_back(rule.joint);
    const int idx = static_cast<int>(joint_props_.size()) - 1;
    if (dense) {
      joint_table_[static_cast<size_t>(sa) * groups_ + sb] = idx;
      joint_table_[static_cast<size_t>(sb) * groups_ + sa] = idx;
    } else {
      sparse_joints_.emplace_back(joint_key(std::min(sa, sb), std::max(sa, sb)), idx);
    }
  }
  // A later rule for the same pair wins, as in the dense table.
  std::stable_sort(sparse_joints_.begin(), sparse_joints_.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  // Blocks.
  Blocks& b = state_.blocks;
  const int n = static_cast<int>(sc.blocks.size());
  b.vertex_begin.push_back(0);
  for (int i = 0; i < n; ++i) {
    const BlockSpec& spec = sc.blocks[i];
    const std::string name = "block " + std::to_string(i);
    const std::string problem = validate_polygon(spec.vertices);
    if (!problem.empty()) refuse(name + " " + problem);
    if (spec.material < 0 || spec.material >= static_cast<int>(sc.materials.size()))
      refuse(name + " refers to material " + std::to_string(spec.material) + ", which does not exist");
    const std::uint8_t model_mask = model_dof_mask(spec.model);
    if (spec.prescribed_dofs & ~model_mask)
      refuse(name + " prescribes unknowns outside its " + to_string(spec.model) + " model");
    if (!spec.prescribed_rate.allFinite() || !spec.initial_velocity.allFinite() || !spec.initial_stress.allFinite())
      refuse(name + " has a non-finite prescribed rate, initial velocity or initial stress");
    if (const std::string why = time_table_problem(spec.rate_schedule); !why.empty())
      refuse(name + " rate_schedule " + why);
    for (const Vec2& v : spec.vertices) {
      b.xy.push_back(v.x());
      b.xy.push_back(v.y());
    }
    b.vertex_begin.push_back(static_cast<int>(b.xy.size() / 2));
    const PolygonMoments m = polygon_moments(spec.vertices);
    b.centroid.push_back(m.centroid);
    b.initial_centroid.push_back(m.centroid);
    b.area.push_back(m.area);
    b.initial_area.push_back(m.area);
    b.sxx.push_back(m.sxx);
    b.syy.push_back(m.syy);
    b.sxy.push_back(m.sxy);
    b.model.push_back(spec.model);
    b.prescribed.push_back(spec.prescribed_dofs);
    b.free_dofs.push_back(model_mask & ~spec.prescribed_dofs);
    b.prescribed_rate.push_back(spec.prescribed_rate);
    b.material.push_back(spec.material);
    b.joint_group.push_back(spec.joint_group);
    b.stress.push_back(spec.model == BlockModel::Deformable ? spec.initial_stress : Vec3::Zero());
    Vec6 v0 = Vec6::Zero();
    for (int k = 0; k < 6; ++k) if (model_mask >> k & 1) v0[k] = spec.initial_velocity[k];
    b.velocity.push_back(sc.settings.mode == AnalysisMode::Dynamic ? v0 : Vec6::Zero());
    b.rotation_rad.push_back(0);
    b.contact_force.push_back(Vec2::Zero());
    b.last_displacement.push_back(Vec6::Zero());
  }
  for (size_t l = 0; l < sc.point_loads.size(); ++l) {
    const PointLoad& pl = sc.point_loads[l];
    if (pl.block < 0 || pl.block >= n)
      refuse("point load " + std::to_string(l) + " refers to block " + std::to_string(pl.block) + ", which does not exist");
    if (!pl.point.allFinite() || !pl.force.allFinite())
      refuse("point load " + std::to_string(l) + " has a non-finite point or force");
    if (const std::string why = time_table_problem(pl.schedule); !why.empty())
      refuse("point load " + std::to_string(l) + " schedule " + why);
    state_.load_points.push_back(pl.point);
  }
  for (size_t a = 0; a < sc.anchored_points.size(); ++a) {
    const AnchoredPoint& ap = sc.anchored_points[a];
    if (ap.block < 0 || ap.block >= n)
      refuse("anchored point " + std::to_string(a) + " refers to block " + std::to_string(ap.block) + ", which does not exist");
    if (!ap.point.allFinite() || !ap.velocity.allFinite())
      refuse("anchored point " + std::to_string(a) + " has a non-finite point or velocity");
    if (const std::string why = time_table_problem(ap.schedule); !why.empty())
      refuse("anchored point " + std::to_string(a) + " schedule " + why);
    state_.anchor_points.push_back(ap.point);
    state_.anchor_targets.push_back(ap.point);
  }
  const Settings& s = sc.settings;
  w0_ = scene_half_extent(sc);
  d0_ = s.search_distance > 0 ? s.search_distance : shi_search_distance(sc);
  d9_ = s.penetration_limit > 0 ? s.penetration_limit
                                : std::max(0.3 * d0_, 3 * s.penetration_target * w0_);
  state_.dt = set_dt_ = std::min(s.time_step, s.max_time_step);
  state_.penalty = s.penalty_factor * e_max_;
  refuse_initial_overlaps();
  open_close_wave_limit_ =
      std::max(s.open_close_limit, s.open_close_wave_limit > 0
                                       ? s.open_close_wave_limit
                                       : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  own_tasks_ = std::make_unique<ThreadPool>(s.threads);
  tasks_ = own_tasks_.get();
  solver_ = new SolverState(s.linear_solver, s.diagnostics);
  step_ = std::make_unique<StepContext>();
}

World::~World() { delete solver_; }
World::World(World&& o) noexcept { *this = std::move(o); }
World& World::operator=(World&& o) noexcept {
  if (this == &o) return *this;
  delete solver_;
  scene_ = std::move(o.scene_);
  state_ = std::move(o.state_);
  joint_table_ = std::move(o.joint_table_);
  group_slot_ = std::move(o.group_slot_);
  sparse_joints_ = std::move(o.sparse_joints_);
  joint_props_ = std::move(o.joint_props_);
  groups_ = o.groups_;
  cut_log_ = std::move(o.cut_log_);
  solver_ = o.solver_;
  o.solver_ = nullptr;
  step_ = std::move(o.step_);
  own_tasks_ = std::move(o.own_tasks_);
  tasks_ = o.tasks_;
  o.tasks_ = nullptr;
  set_dt_ = o.set_dt_;
  w0_ = o.w0_;
  d0_ = o.d0_;
  d9_ = o.d9_;
  e_max_ = o.e_max_;
  open_close_wave_limit_ = o.open_close_wave_limit_;
  return *this;
}

const JointProperties& World::joint(int a, int b) const {
  const int sa = group_slot_[a], sb = group_slot_[b];
  if (!sparse_joints_.empty() || joint_table_.empty()) {
    const std::uint64_t key = joint_key(std::min(sa, sb), std::max(sa, sb));
    auto it = std::upper_bound(sparse_joints_.begin(), sparse_joints_.end(), key,
                               [](std::uint64_t k, const auto& e) { return k < e.first; });
    if (it == sparse_joints_.begin() || std::prev(it)->first != key) return joint_props_[0];
    return joint_props_[std::prev(it)->second];
  }
  return joint_props_[joint_table_[static_cast<size_t>(sa) * groups_ + sb]];
}

void World::set_point_load(int load, Vec2 force) {
  if (load < 0 || load >= static_cast<int>(scene_.point_loads.size()))
    throw std::out_of_range("point load " + std::to_string(load) + " does not exist");
  if (!force.allFinite()) refuse("point load " + std::to_string(load) + ": force must be finite");
  scene_.point_loads[load].force = force;
}

void World::set_prescribed(int block, std::uint8_t mask, const Vec6& rate) {
  Blocks& b = state_.blocks;
  if (block < 0 || block >= b.count())
    throw std::out_of_range("block " + std::to_string(block) + " does not exist");
  const std::uint8_t model_mask = model_dof_mask(b.model[block]);
  if (mask & ~model_mask) refuse("block " + std::to_string(block) + ": prescribed unknowns outside its model");
  if (!rate.allFinite()) refuse("block " + std::to_string(block) + ": prescribed rate must be finite");
  b.prescribed[block] = mask;
  b.prescribed_rate[block] = rate;
  b.free_dofs[block] = model_mask & ~mask;
}

void World::set_block_model(int block, BlockModel model) {
  Blocks& b = state_.blocks;
  if (block < 0 || block >= b.count())
    throw std::out_of_range("block " + std::to_string(block) + " does not exist");
  const std::string name = "block " + std::to_string(block);
  if (b.model[block] == BlockModel::Fixed || model == BlockModel::Fixed)
    refuse(name + ": set_block_model switches between deformable and rigid; a block is fixed or not from its scene");
  if (b.model[block] == model) return;
  const std::uint8_t model_mask = model_dof_mask(model);
  if (b.prescribed[block] & ~model_mask)
    refuse(name + ": prescribed unknowns outside the " + std::string(to_string(model)) + " model");
  if (model == BlockModel::Rigid) {
    b.velocity[block].tail<3>().setZero();
    b.last_displacement[block].tail<3>().setZero();
  }
  b.model[block] = model;
  b.free_dofs[block] = model_mask & ~b.prescribed[block];
  scene_.blocks[block].model = model;  // so that a checkpoint rebuilds the same unknowns
  // The unknowns' numbering changes: no factor, analysis or pattern of the old one is kept.
  delete solver_;
  solver_ = nullptr;
  solver_ = new SolverState(scene_.settings.linear_solver, scene_.settings.diagnostics);
}

void World::set_time_step(double dt) {
  check_setting("settings", "time_step", dt);
  state_.dt = set_dt_ = std::min(dt, scene_.settings.max_time_step);
}

void World::set_analysis_mode(AnalysisMode mode, double velocity_ratio) {
  Settings s = scene_.settings;
  s.mode = mode;
  s.velocity_ratio = velocity_ratio;
  validate_settings(s);
  if (mode != AnalysisMode::Dynamic) zero_velocities();
  scene_.settings = s;
}

void World::zero_velocities() {
  for (Vec6& v : state_.blocks.velocity) v.setZero();
}

namespace {
// One setting changed between steps: `settings` keeps its old value when the new one is refused.
template <class T>
void set_validated(Settings& settings, T Settings::*field, T value) {
  Settings s = settings;
  s.*field = value;
  validate_settings(s);
  settings = s;
}
}  // namespace

void World::set_time_step_hold(int iterations) {
  set_validated(scene_.settings, &Settings::time_step_hold_iterations, iterations);
}

void World::set_prediction_iterations(int iterations) {
  set_validated(scene_.settings, &Settings::prediction_iterations, iterations);
}

void World::set_friction_settling(int limit, double tolerance) {
  Settings s = scene_.settings;
  s.friction_settle_limit = limit;
  s.friction_settle_tolerance = tolerance;
  validate_settings(s);
  scene_.settings = s;
}

void World::set_threads(int threads) {
  set_validated(scene_.settings, &Settings::threads, threads);
  own_tasks_->set_threads(threads);
}

void World::set_task_system(TaskSystem* system) {
  finish_solver_tasks(*solver_);
  tasks_ = system ? system : own_tasks_.get();
}

void World::set_diagnostics(const SolverDiagnostics& diagnostics) {
  Settings s = scene_.settings;
  s.diagnostics = diagnostics;
  validate_settings(s);
  const SolverMemory memory = solver_memory(*solver_);
  auto fresh = std::make_unique<SolverState>(s.linear_solver, s.diagnostics);
  const Settings old = scene_.settings;
  scene_.settings = s;  // (the restore reads the world's settings)
  try {
    restore_solver_memory(*this, memory, *fresh);
  } catch (...) {
    scene_.settings = old;
    throw;
  }
  delete solver_;
  solver_ = fresh.release();
}

void World::set_penalty(double pn) {
  check_positive(pn, "penalty");
  state_.penalty = pn;
}

namespace {
// The report's contact census, after the update.
void count_contact_states(const std::vector<Contact>& contacts, StepReport& report) {
  report.contacts = static_cast<int>(contacts.size());
  for (const Contact& c : contacts) {
    if (c.state == ContactState::Open) ++report.open;
    else if (c.state == ContactState::Sliding) ++report.sliding;
    else ++report.locked;
  }
}
}  // namespace

// The step pipeline: each stage is a function of its own file, timed under its own name, and is
// handed the parts of state_ it writes.
StepReport World::step() {
  StepContext& ctx = *step_;
  begin_step(ctx);
  StageTimes& times = ctx.report.times;
  ctx.report.step = state_.step;
  timed(times.broad_phase, [&] { broad_phase(*this, ctx); });
  timed(times.contact_detect, [&] { contact_detect(*this, state_.contacts, ctx); });
  timed(times.pattern, [&] { select_system_pattern(*this, ctx, *solver_); });
  ctx.report.unknowns = solver_->unknowns;
  // Block terms, the open-close loop and the checks, redone with cuts until accepted (step_cuts.h).
  const AcceptedAttempt accepted = solve_with_cuts(*this, state_.contacts, ctx, *solver_);
  const double next_penalty = timed(times.update, [&] { return update(scene_, w0_, e_max_, state_, ctx); });

  ctx.report.dt = accepted.dt;
  ctx.report.penalty = accepted.penalty;
  ctx.report.max_penetration = accepted.penetration;
  ctx.report.max_displacement_ratio = accepted.displacement_ratio;
  count_contact_states(state_.contacts, ctx.report);
  state_.time += accepted.dt;
  ctx.report.time = state_.time;
  ++state_.step;
  state_.dt = next_time_step(scene_.settings, accepted.dt, accepted.displacement_ratio,
                             ctx.report.open_close_iterations, ctx.report.attempts, set_dt_);
  state_.penalty = next_penalty;
  if (!ctx.report.cuts.empty() || !ctx.report.converged) cut_log_.push_back(ctx.report);
  return ctx.report;
}

StepReport World::run(int n) {
  StepReport last;
  for (int k = 0; k < n; ++k) last = step();
  return last;
}

}  // namespace dda
