// SPDX-License-Identifier: MIT
#include "dda/biaxial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/biaxial_settings.h"
#include "dda/settings_table.h"

namespace dda {

std::vector<ProtocolSegment> default_protocol() {
  using K = ProtocolSegment::Kind;
  return {{K::Load, 0.006}, {K::Unload, 20e3}, {K::Load, 0.04}, {K::Unload, 20e3}, {K::Load, 0.13}};
}

std::vector<ProtocolSegment> parse_protocol(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // also a number that overflows a double
    throw InputError(std::string("protocol: not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("segments") || !j["segments"].is_array())
    throw InputError("protocol: expected an object with an array \"segments\"");
  std::vector<ProtocolSegment> out;
  const auto& segs = j["segments"];
  for (size_t k = 0; k < segs.size(); ++k) {
    const auto& s = segs[k];
    const std::string where = "protocol.segments[" + std::to_string(k) + "]";
    if (!s.is_object() || s.size() != 1)
      throw InputError(where + ": expected one field, \"load_to_strain\" or \"unload_to_deviator\"");
    const auto it = s.begin();
    if (!it.value().is_number()) throw InputError(where + "." + it.key() + ": expected a number");
    const double v = it.value().get<double>();
    if (it.key() == "load_to_strain") {
      if (!(v > 0 && v < 1)) throw InputError(where + ".load_to_strain: expected a strain in (0, 1), got " + std::to_string(v));
      if (!out.empty() && out.back().kind == ProtocolSegment::Kind::Load && v <= out.back().target)
        throw InputError(where + ".load_to_strain: " + std::to_string(v) + " is not beyond the previous load target");
      out.push_back({ProtocolSegment::Kind::Load, v});
    } else if (it.key() == "unload_to_deviator") {
      if (!std::isfinite(v)) throw InputError(where + ".unload_to_deviator: must be finite");
      out.push_back({ProtocolSegment::Kind::Unload, v});
    } else {
      throw InputError(where + ": unknown field \"" + it.key() + "\" (expected load_to_strain or unload_to_deviator)");
    }
  }
  if (out.empty()) throw InputError("protocol: no segments");
  return out;
}

std::vector<ProtocolSegment> load_protocol(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("protocol: cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_protocol(ss.str());
}

Settings BiaxialConfig::default_settings() {
  Settings s;
  s.mode = AnalysisMode::Static;
  s.elastic = ElasticModel::PlaneStrain;
  s.time_step = s.max_time_step = 1e-3;
  s.max_displacement_ratio = 0.005;
  s.penalty_factor = 100;
  s.adaptive_penalty = true;
  s.penetration_target = 4e-4;
  s.shear_stiffness_ratio = 0.4;
  // A research run must not go on from a step whose open-close loop never settled: stop
  // with a SolverError (biaxial_sand then saves the last good state and exits non-zero).
  s.fail_on_unconverged = true;
  return s;
}

namespace {
// A velocity ratio of BiaxialConfig (-): in [0, 1], 0 meaning `zero_means`.
void check_velocity_ratio(const char* name, double ratio, const char* zero_means) {
  if (!(ratio >= 0 && ratio <= 1))
    throw InputError(std::string(name) + " must be in [0, 1] (0 = " + zero_means + "), got " + std::to_string(ratio));
}
constexpr const char* kLoadingRatioZero = "the protocol in settings.mode";
// Twice the largest distance of a vertex from the centroid (m).
double circumscribed_diameter(const std::vector<Vec2>& vertices) {
  const Vec2 c = polygon_moments(vertices).centroid;
  double r = 0;
  for (const Vec2& p : vertices) r = std::max(r, (p - c).norm());
  return 2 * r;
}
}  // namespace

Scene biaxial_scene(const BiaxialConfig& c, int* particle_count) {
  validate_biaxial_config(c);
  check_velocity_ratio("consolidation_velocity_ratio", c.consolidation_velocity_ratio, "consolidate in settings.mode");
  check_velocity_ratio("loading_velocity_ratio", c.loading_velocity_ratio, kLoadingRatioZero);
  for (size_t k = 0; k < c.protocol.size(); ++k)
    if (c.protocol[k].kind == ProtocolSegment::Kind::Unload && !(c.protocol[k].target > -c.sigma3))
      throw InputError("protocol segment " + std::to_string(k) + ": unloading to q = " +
                       std::to_string(c.protocol[k].target) + " Pa needs sigma1 < 0, which the top plate cannot pull");
  const Specimen sp = perturb_specimen(c.specimen ? *c.specimen : paper_specimen(c.layout), c.perturbation);
  if (c.perturbation.active())
    if (const SpecimenOverlap o = deepest_overlap(sp); o.depth > 0)
      throw InputError("perturbation: grains " + std::to_string(o.a) + " and " + std::to_string(o.b) + " overlap by " +
                       std::to_string(o.depth) + " m once moved; use a smaller perturbation (a closed lattice's grains start " +
                       "closure_clearance d apart)");
  Scene scene;
  scene.materials = {c.particle, Material{"plate", c.particle.youngs_modulus, c.particle.poisson_ratio,
                                          c.plate_density > 0 ? c.plate_density : c.particle.density}};
  for (const auto& v : sp.particles) {
    BlockSpec b{v};
    b.model = c.particle_model;
    scene.add_block(b);
  }
  const double W = sp.width, H = sp.height, t = c.plate_thickness;
  const double ox = c.plate_overhang * W, oy = c.plate_overhang * H;
  auto plate = [&](double x0, double y0, double x1, double y1, BlockModel model, std::uint8_t prescribed) {
    BlockSpec b{rectangle(x0, y0, x1, y1)};
    b.material = 1;
    b.joint_group = 1;
    b.model = model;
    b.prescribed_dofs = prescribed;
    return scene.add_block(b);
  };
  plate(-ox, -t, W + ox, 0, BlockModel::Fixed, 0);                                      // bottom
  const int top = plate(-ox, H, W + ox, H + t, BlockModel::Rigid, 1 << kU0 | 1 << kR0);  // top
  const int left = plate(-t, -oy, 0, H + oy, BlockModel::Rigid, 1 << kV0 | 1 << kR0);
  const int right = plate(W, -oy, W + t, H + oy, BlockModel::Rigid, 1 << kV0 | 1 << kR0);
  for (int p : {top, left, right}) {
    const PolygonMoments m = polygon_moments(scene.blocks[p].vertices);
    scene.point_loads.push_back(PointLoad{p, m.centroid, Vec2::Zero()});
  }
  scene.default_joint.friction_deg = c.particle_friction_deg;
  scene.joints.push_back(JointRule{0, 1, JointProperties{c.plate_friction_deg, 0, 0}});
  scene.joints.push_back(JointRule{1, 1, JointProperties{0, 0, 0, false}});
  scene.settings = c.settings;
  if (scene.settings.search_distance == 0) {
    // Shi's default d0 = 2.5 g2 w0 grows with the box, not with the grains: at d = 2 mm in the
    // paper's box it is 2.4 mm and reaches second neighbours (twice the contacts, three times
    // the factorisation's flops). Capped at half the smallest particle's circumscribed
    // diameter, still above the largest move a step allows (g2 w0); World::step checks that no
    // pair came within reach unseen anyway. The paper's specimen (d = 20 mm) keeps the default.
    double d_min = INFINITY;
    for (const auto& v : sp.particles) d_min = std::min(d_min, circumscribed_diameter(v));
    if (0.5 * d_min < shi_search_distance(scene)) scene.settings.search_distance = 0.5 * d_min;
  }
  if (particle_count) *particle_count = sp.count();
  return scene;
}

namespace {
Scene build(const BiaxialConfig& c, int& n) { return biaxial_scene(c, &n); }
}  // namespace

BiaxialTest::BiaxialTest(const BiaxialConfig& config)
    : config_(config), world_(build(config_, particles_)) {
  for (int i = 0; i < particles_; ++i) particle_area_ += world_.blocks().area[i];
}

namespace {
// The mode and velocity ratio the protocol runs in (BiaxialConfig::loading_velocity_ratio).
std::pair<AnalysisMode, double> protocol_mode(const BiaxialConfig& c) {
  if (c.loading_velocity_ratio > 0) return {AnalysisMode::Dynamic, c.loading_velocity_ratio};
  return {c.settings.mode, c.settings.velocity_ratio};
}
}  // namespace

namespace {
double extreme(const Blocks& b, int block, int axis, bool largest) {
  double v = largest ? -INFINITY : INFINITY;
  for (int k = 0; k < b.vertex_count(block); ++k) {
    const double x = b.vertex(block, k)[axis];
    v = largest ? std::max(v, x) : std::min(v, x);
  }
  return v;
}
}  // namespace

double BiaxialTest::width() const {
  const Blocks& b = world_.blocks();
  return extreme(b, right_plate(), 0, false) - extreme(b, left_plate(), 0, true);
}
double BiaxialTest::height() const {
  const Blocks& b = world_.blocks();
  return extreme(b, top_plate(), 1, false) - extreme(b, bottom_plate(), 1, true);
}
double BiaxialTest::sigma1() const { return world_.blocks().contact_force[top_plate()].y() / width(); }
double BiaxialTest::sigma3() const {
  const Blocks& b = world_.blocks();
  return 0.5 * (b.contact_force[right_plate()].x() - b.contact_force[left_plate()].x()) / height();
}

double BiaxialTest::sigma1_bottom() const {
  return -world_.blocks().contact_force[bottom_plate()].y() / width();  // the grains push it down
}

BiaxialSample BiaxialTest::sample(const StepReport& r) const {
  BiaxialSample s;
  s.step = r.step;
  s.sigma1 = sigma1();
  s.sigma1_bottom = sigma1_bottom();
  s.sigma3 = sigma3();
  s.q = s.sigma1 - s.sigma3;
  s.width = width();
  s.height = height();
  if (consolidated_) {
    s.eps1 = (h0_ - s.height) / h0_;
    s.eps3 = (w0_ - s.width) / w0_;
    s.eps_v = 1 - s.height * s.width / (h0_ * w0_);
  }
  // The grains' current area: a deformable grain's area follows its strain (its mass does not),
  // so the void between the plates is the box less what the grains cover now.
  double grains = 0;
  for (int i = 0; i < particles_; ++i) grains += world_.blocks().area[i];
  s.porosity = 1 - grains / (s.width * s.height);
  s.contacts = r.contacts;
  s.open = r.open;
  s.sliding = r.sliding;
  s.locked = r.locked;
  s.open_close_iterations = r.open_close_iterations;
  s.attempts = r.attempts;
  s.converged = r.converged;
  s.friction_solves = r.friction_solves;
  s.friction_settled = r.friction_settled;
  s.max_penetration = r.max_penetration;
  s.penalty = r.penalty;
  s.step_seconds = r.times.total();
  return s;
}

void BiaxialTest::set_servo_loads(double sigma_top) {
  const double h = height(), w = width();
  if (sigma_top > 0) world_.set_point_load(0, Vec2(0, -sigma_top * w));
  world_.set_point_load(1, Vec2(config_.sigma3 * h, 0));   // left plate pushed to +x
  world_.set_point_load(2, Vec2(-config_.sigma3 * h, 0));  // right plate pushed to -x
}

BiaxialSample BiaxialTest::advance(int segment) {
  const StepReport r = world_.step();
  stage_seconds_ += r.times;
  last_ratio_ = r.max_displacement_ratio;
  BiaxialSample s = sample(r);
  s.segment = segment;
  if (!std::isfinite(s.q)) throw SolverError("non-finite deviator at step " + std::to_string(r.step), r.step);
  history_.push_back(s);
  return s;
}

void BiaxialTest::prescribe_shear_step(bool load) {
  const double dz = config_.strain_per_step * h0_;  // plate travel per step (m)
  Vec6 rate = Vec6::Zero();
  rate[kV0] = (load ? -dz : dz) / world_.time_step();
  world_.set_prescribed(top_plate(), 1 << kU0 | 1 << kV0 | 1 << kR0, rate);
  set_servo_loads(0);
}

void BiaxialTest::note_loading_change(const std::string& what) {
  if (segment_ < 0) return;  // the protocol (the shear) has not started
  const long step = world_.step_count();
  warnings_.push_back("step " + std::to_string(step) + ": " + what +
                      " from here on; figures over the whole shear history (the summary's peak and residual) mix "
                      "the two loadings (examples/plot_runs.py --from-step " + std::to_string(step) + " reads the part after it)");
}

void BiaxialTest::set_loading_velocity_ratio(double ratio) {
  check_velocity_ratio("loading_velocity_ratio", ratio, kLoadingRatioZero);
  if (ratio != config_.loading_velocity_ratio) {
    std::ostringstream w;
    w << "loading velocity ratio " << config_.loading_velocity_ratio << " -> " << ratio;
    note_loading_change(w.str());
  }
  config_.loading_velocity_ratio = ratio;
  if (consolidated_) {
    const auto [mode, r] = protocol_mode(config_);
    world_.set_analysis_mode(mode, r);
  }
}

void BiaxialTest::set_time_step_hold(int iterations) {
  world_.set_time_step_hold(iterations);  // validates
  config_.settings.time_step_hold_iterations = iterations;
}

void BiaxialTest::set_threads(int threads) {
  world_.set_threads(threads);  // validates
  config_.settings.threads = threads;
}

void BiaxialTest::set_friction_settling(int limit, double tolerance) {
  world_.set_friction_settling(limit, tolerance);  // validates
  config_.settings.friction_settle_limit = limit;
  config_.settings.friction_settle_tolerance = tolerance;
}

void BiaxialTest::set_prediction_iterations(int iterations) {
  world_.set_prediction_iterations(iterations);  // validates
  config_.settings.prediction_iterations = iterations;
}

void BiaxialTest::set_particle_model(BlockModel model) {
  for (int i = 0; i < particles_; ++i) world_.set_block_model(i, model);  // validates
  if (model != config_.particle_model)
    note_loading_change(std::string("particles ") + to_string(config_.particle_model) + " -> " + to_string(model));
  config_.particle_model = model;
}

int BiaxialTest::consolidate(const Observer& observe) {
  const double target = config_.consolidation_stress;
  // The top plate is load-controlled during consolidation.
  world_.set_prescribed(top_plate(), 1 << kU0 | 1 << kR0, Vec6::Zero());
  const double ratio = config_.consolidation_velocity_ratio;
  if (ratio > 0) world_.set_analysis_mode(AnalysisMode::Dynamic, ratio);
  // The end is decided from what a checkpoint holds (the calm-step count and the last sample),
  // at the top of the loop: the count is brought up to date before the observer runs, so a
  // checkpoint it writes at any step, the last ones included, resumes to the same end.
  for (;;) {
    const int k = static_cast<int>(history_.size());
    if (k > 0) {
      const bool dense_enough =
          config_.consolidation_stop_porosity > 0 && history_.back().porosity <= config_.consolidation_stop_porosity;
      if (calm_ >= config_.equilibrium_steps || dense_enough) {
        consolidated_ = true;
        packing_ = packing_state(*this);
        packing_->neighbours.clear();
        packing_->on_plate.clear();
        // The protocol starts from rest, in its own mode.
        const auto [mode, r] = protocol_mode(config_);
        world_.set_analysis_mode(mode, r);
        world_.zero_velocities();
        h0_ = height();
        w0_ = width();
        return k;
      }
    }
    if (k >= config_.consolidation_max_steps) break;
    set_servo_loads(target);
    const BiaxialSample s = advance(-1);
    const bool stresses = std::abs(s.sigma1 / target - 1) < config_.consolidation_tolerance &&
                          std::abs(s.sigma3 / config_.sigma3 - 1) < config_.consolidation_tolerance;
    const bool still = last_ratio_ < config_.equilibrium_displacement;
    calm_ = stresses && still ? calm_ + 1 : 0;
    if (observe) observe(s);
  }
  if (history_.empty()) throw SolverError("consolidation: consolidation_max_steps is 0", world_.step_count());
  throw SolverError("consolidation did not reach equilibrium in " + std::to_string(config_.consolidation_max_steps) +
                        " steps (sigma1 " + std::to_string(history_.back().sigma1) + " Pa, sigma3 " +
                        std::to_string(history_.back().sigma3) + " Pa, target " + std::to_string(target) + " Pa)",
                    world_.step_count());
}

void BiaxialTest::run_protocol(const Observer& observe) {
  if (!consolidated_) throw InputError("run_protocol: consolidate() the specimen first");
  if (segment_ < 0) {
    segment_ = 0;
    segment_steps_ = 0;
  }
  for (size_t k = static_cast<size_t>(segment_); k < config_.protocol.size(); ++k) {
    const ProtocolSegment& seg = config_.protocol[k];
    const bool load = seg.kind == ProtocolSegment::Kind::Load;
    // A bound on the steps of a segment, so that an unreachable target stops with a message
    // (from the strain the segment has to travel; unloading is bounded by 20 % strain).
    const long limit = static_cast<long>(4 * (load ? seg.target : 0.2) / config_.strain_per_step) + 1000;
    for (const long& n = segment_steps_;;) {
      const BiaxialSample& last = history_.back();
      if (load ? last.eps1 >= seg.target : last.q <= seg.target) {
        if (n == 0) {
          std::ostringstream w;
          w << "protocol segment " << k << " (" << (load ? "load to eps1 = " : "unload to q = ") << seg.target
            << ") ended at once: eps1 = " << last.eps1 << ", q = " << last.q << " Pa at its start";
          warnings_.push_back(w.str());
        }
        break;
      }
      if (!load && last.sigma1 <= 0)
        throw SolverError("protocol segment " + std::to_string(k) + ": the top plate left the specimen before q reached " +
                              std::to_string(seg.target) + " Pa (q = " + std::to_string(last.q) + " Pa)",
                          world_.step_count());
      if (n > limit)
        throw SolverError("protocol segment " + std::to_string(k) + " did not reach its target in " + std::to_string(limit) +
                              " steps", world_.step_count());
      prescribe_shear_step(load);
      const BiaxialSample s = advance(static_cast<int>(k));
      ++segment_steps_;  // before the observer, so that a checkpoint it writes is exact
      if (observe) observe(s);
    }
    segment_ = static_cast<int>(k) + 1;
    segment_steps_ = 0;
  }
}

}  // namespace dda

namespace dda {

double mean_particle_axial_strain(const BiaxialTest& t) {
  const Material& m = t.config().particle;
  const double e = m.youngs_modulus, nu = m.poisson_ratio;
  double sum = 0;
  for (int i = 0; i < t.particles(); ++i) {
    const Vec3& sig = t.world().blocks().stress[i];
    // compression positive: minus the tensile-positive strain
    sum += -((1 - nu * nu) * sig[1] - nu * (1 + nu) * sig[0]) / e;
  }
  return sum / t.particles();
}

CompactionResult compact_specimen(const Specimen& loose, BiaxialConfig config, double target_porosity,
                                  double compaction_friction_deg, const std::function<void(const BiaxialSample&)>& observe,
                                  int plateau_steps) {
  if (!(target_porosity >= 0 && target_porosity < 1)) throw InputError("compact_specimen: target_porosity must be in [0, 1)");
  if (plateau_steps < 0) throw InputError("compact_specimen: plateau_steps must be >= 0 (0: no plateau stop), got " + std::to_string(plateau_steps));
  config.specimen = loose;
  config.particle_friction_deg = compaction_friction_deg;
  config.plate_friction_deg = compaction_friction_deg;
  config.consolidation_stop_porosity = target_porosity;
  config.consolidation_velocity_ratio = 0;  // this preparation's recipe: static, larger dt (below),
  config.plate_density = 0;                 // and plates of the grains' density (they start apart)
  config.protocol = {{ProtocolSegment::Kind::Load, 0.5}};
  // A larger pseudo time step weakens the static regulariser 2M/dt^2, so the plates close
  // the loose packing in hundreds of steps instead of thousands.
  config.settings.time_step = config.settings.max_time_step = 10 * config.settings.max_time_step;
  config.settings.fail_on_unconverged = false;  // frictionless grains jostle; only the end state matters
  BiaxialTest t(config);
  CompactionResult out;
  struct Plateau {};  // thrown by the observer below, caught here
  try {
    out.steps = t.consolidate([&](const BiaxialSample& s) {
      if (observe) observe(s);
      const std::vector<BiaxialSample>& h = t.history();  // every compaction step so far, s last
      const size_t n = h.size();
      if (plateau_steps > 0 && n > static_cast<size_t>(plateau_steps) &&
          h[n - 1 - plateau_steps].porosity - s.porosity < kCompactionPlateauPorosity)
        throw Plateau{};
    });
  } catch (const Plateau&) {
    out.steps = static_cast<int>(t.history().size());
    out.stop_reason = "porosity plateau";
  } catch (const SolverError& e) {
    // Frictionless grains keep jostling, so the strict equilibrium test may never pass:
    // the state at the step limit is the densest this preparation gives (reported below).
    // Any other failure leaves a state mid-way (a d = 1.5-2.5 mm specimen's first test step
    // diverged from one: docs/d2mm.md), so it goes to the caller, said to be the compaction's.
    const int done = static_cast<int>(t.history().size());
    if (done < config.consolidation_max_steps) {
      std::ostringstream m;
      m << "compact_specimen: the compaction failed after " << done << " of at most " << config.consolidation_max_steps
        << " steps (";
      if (done > 0) m << "box porosity " << t.history().back().porosity << ", ";
      m << "target " << target_porosity << "): " << e.what();
      throw SolverError(m.str(), e.step(), e.block(), e.contact());
    }
    out.steps = done;
    out.stop_reason = "step limit";
  }
  out.porosity = t.history().back().porosity;
  out.reached_target = out.porosity <= target_porosity;
  if (out.stop_reason.empty()) out.stop_reason = out.reached_target ? "target porosity" : "equilibrium";
  const Blocks& b = t.world().blocks();
  const double x0 = b.vertex(t.left_plate(), 1).x(), y0 = b.vertex(t.bottom_plate(), 2).y();
  for (int i = 0; i < t.particles(); ++i) {
    std::vector<Vec2> v = b.vertices(i);
    for (Vec2& p : v) p -= Vec2(x0, y0);
    out.specimen.particles.push_back(std::move(v));
  }
  out.specimen.width = t.width();
  out.specimen.height = t.height();
  double diameters = 0;
  for (const std::vector<Vec2>& p : out.specimen.particles) diameters += circumscribed_diameter(p);
  out.cells = cell_porosity(out.specimen, 8 * diameters / std::max<size_t>(1, out.specimen.particles.size()));
  return out;
}

BiaxialTest::BiaxialTest(const BiaxialConfig& config, World&& world)
    : config_(config), world_(std::move(world)) {}

}  // namespace dda
