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
  if (!(c.sigma3 > 0)) throw InputError("sigma3 must be positive, got " + std::to_string(c.sigma3));
  if (!(c.consolidation_stress > 0)) throw InputError("consolidation_stress must be positive");
  if (!(c.strain_per_step > 0 && c.strain_per_step < 0.01))
    throw InputError("strain_per_step must be in (0, 0.01), got " + std::to_string(c.strain_per_step));
  if (!(c.plate_thickness > 0)) throw InputError("plate_thickness must be positive");
  if (!(c.plate_density >= 0 && std::isfinite(c.plate_density)))
    throw InputError("plate_density must be >= 0 (0 = the particles' density), got " + std::to_string(c.plate_density));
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
  s.porosity = 1 - particle_area_ / (s.width * s.height);
  s.contacts = r.contacts;
  s.open = r.open;
  s.sliding = r.sliding;
  s.locked = r.locked;
  s.open_close_iterations = r.open_close_iterations;
  s.attempts = r.attempts;
  s.converged = r.converged;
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

void BiaxialTest::set_solver_threads(int threads) {
  world_.set_solver_threads(threads);  // validates
  config_.settings.solver_threads = threads;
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

void BiaxialTest::save_checkpoint(std::ostream& out, const std::string& extra) const {
  dda::save_checkpoint(world_, out);
  std::ostringstream head, payload;
  BinaryWriter(head).text("libdda-biaxial 5");
  BinaryWriter w(payload);
  const BiaxialConfig& c = config_;
  for (double v : {c.sigma3, c.consolidation_stress, c.consolidation_tolerance, c.equilibrium_displacement,
                   c.consolidation_stop_porosity, c.strain_per_step, c.particle.youngs_modulus, c.particle.poisson_ratio,
                   h0_, w0_, particle_area_, last_ratio_, c.consolidation_velocity_ratio, c.settings.velocity_ratio})
    w.f64(v);
  // The config's mode (the world's may be the dynamic one of a consolidation under way), and
  // (version 3) the protocol's dynamic mode.
  w.u64(static_cast<std::uint64_t>(c.settings.mode));
  w.f64(c.loading_velocity_ratio);
  w.f64(c.perturbation.position);  // version 4: the specimen's perturbation, for the run's summary
  w.f64(c.perturbation.rotation);
  w.u64(c.perturbation.seed);
  w.u64(packing_ ? 1 : 0);  // version 4: the consolidated packing's figures
  if (packing_) {
    const PackingState& p = *packing_;
    for (int v : {p.grains, p.interior_grains, p.contacts, p.open, p.sliding, p.locked, p.grain_grain, p.gg_open,
                  p.gg_sliding, p.gg_locked, p.grain_plate, p.gp_open, p.gp_sliding, p.gp_locked, p.rattlers,
                  p.lattice_bonds, p.lattice_bonds_closed})
      w.u64(static_cast<std::uint64_t>(v));
    for (double v : {p.coordination_all, p.coordination_interior, p.plate_coordination, p.open_bond_gap_max,
                     p.box_porosity, p.lattice_porosity})
      w.f64(v);
  }
  for (long v : {static_cast<long>(particles_), static_cast<long>(c.equilibrium_steps), static_cast<long>(c.consolidation_max_steps),
                 static_cast<long>(consolidated_), static_cast<long>(segment_), segment_steps_, static_cast<long>(calm_)})
    w.u64(static_cast<std::uint64_t>(v));
  w.u64(c.protocol.size());
  for (const ProtocolSegment& p : c.protocol) {
    w.u64(p.kind == ProtocolSegment::Kind::Load ? 0 : 1);
    w.f64(p.target);
  }
  w.pod_vector(history_);
  w.u64(warnings_.size());
  for (const std::string& t : warnings_) w.text(t);
  w.text(extra);
  write_framed(out, head.str(), payload.str());
}

namespace {
// BiaxialSample as checkpoint versions 1 and 2 stored it (the same fields, without sigma1_bottom).
struct SampleV2 {
  long step;
  int segment;
  double sigma1, sigma3, q, eps1, eps3, eps_v, width, height, porosity;
  int contacts, open, sliding, locked, open_close_iterations, attempts;
  bool converged;
  double max_penetration, penalty, step_seconds;
};
static_assert(sizeof(SampleV2) + sizeof(double) == sizeof(BiaxialSample), "BiaxialSample is SampleV2 + sigma1_bottom");
BiaxialSample from_v2(const SampleV2& o) {
  BiaxialSample s;
  s.step = o.step;
  s.segment = o.segment;
  s.sigma1 = o.sigma1;
  s.sigma3 = o.sigma3;
  s.q = o.q;
  s.eps1 = o.eps1;
  s.eps3 = o.eps3;
  s.eps_v = o.eps_v;
  s.width = o.width;
  s.height = o.height;
  s.porosity = o.porosity;
  s.contacts = o.contacts;
  s.open = o.open;
  s.sliding = o.sliding;
  s.locked = o.locked;
  s.open_close_iterations = o.open_close_iterations;
  s.attempts = o.attempts;
  s.converged = o.converged;
  s.max_penetration = o.max_penetration;
  s.penalty = o.penalty;
  s.step_seconds = o.step_seconds;
  s.sigma1_bottom = std::numeric_limits<double>::quiet_NaN();  // not recorded then
  return s;
}
}  // namespace

BiaxialTest BiaxialTest::load_checkpoint(std::istream& in, std::string* extra) {
  // The whole rest of the stream in memory: every size is checked against the bytes there are.
  const std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  BinaryReader whole(all);
  try {
    BiaxialTest t = load_sections(whole, extra);
    if (whole.remaining() != 0)
      whole.fail(std::to_string(whole.remaining()) + " bytes after the biaxial section");
    return t;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a part that refused the data with another error type
    throw InputError(std::string("checkpoint: malformed: ") + e.what());
  }
}

BiaxialTest BiaxialTest::load_sections(BinaryReader& whole, std::string* extra) {
  World world = dda::load_checkpoint(whole);
  // Version 1 (before consolidation_velocity_ratio) reads with that ratio 0; versions 1 and 2
  // (before BiaxialSample::sigma1_bottom) read their history with sigma1_bottom NaN; version 5
  // frames the section with its length and a checksum (versions 1 to 4 have none, so a flipped
  // byte there is caught only where a field check below sees it). Format 4 and before were
  // written by an observer before consolidate() counted that step as calm, so one of them
  // written within the consolidation's last equilibrium_steps steps ends it a step late.
  const std::size_t head_start = whole.position();
  const std::string version = whole.text();
  const int format = version.size() == 16 && version.rfind("libdda-biaxial ", 0) == 0 ? version[15] - '0' : 0;
  if (format < 1 || format > 5)
    whole.fail("no biaxial section of a known version (a plain World checkpoint?)");
  std::optional<BinaryReader> framed;
  if (format >= 5) framed = whole.framed(head_start, "the biaxial section");
  BinaryReader& r = framed ? *framed : whole;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) r.fail("biaxial section: " + what);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  BiaxialConfig c;
  double* doubles[] = {&c.sigma3, &c.consolidation_stress, &c.consolidation_tolerance, &c.equilibrium_displacement,
                       &c.consolidation_stop_porosity, &c.strain_per_step, &c.particle.youngs_modulus, &c.particle.poisson_ratio};
  for (double* d : doubles) *d = r.f64();
  check(c.sigma3 > 0 && finite(c.sigma3), "sigma3 is not positive and finite");
  check(c.consolidation_stress > 0 && finite(c.consolidation_stress), "consolidation_stress is not positive and finite");
  check(c.consolidation_tolerance > 0 && c.consolidation_tolerance < 1, "consolidation_tolerance is not in (0, 1)");
  check(c.equilibrium_displacement > 0 && finite(c.equilibrium_displacement), "equilibrium_displacement is not positive and finite");
  check(c.consolidation_stop_porosity >= 0 && c.consolidation_stop_porosity < 1, "consolidation_stop_porosity is not in [0, 1)");
  check(c.strain_per_step > 0 && c.strain_per_step < 0.01, "strain_per_step is not in (0, 0.01)");
  check(c.particle.youngs_modulus > 0 && finite(c.particle.youngs_modulus), "the particles' Young's modulus is not positive and finite");
  check(c.particle.poisson_ratio > -1 && c.particle.poisson_ratio < 0.5, "the particles' Poisson's ratio is not in (-1, 0.5)");
  const double h0 = r.f64(), w0 = r.f64(), area = r.f64(), ratio = r.f64();
  check(h0 >= 0 && finite(h0) && w0 >= 0 && finite(w0), "the initial height or width is negative or not finite");
  check(area > 0 && finite(area), "the particles' area is not positive and finite");
  check(ratio >= 0 && finite(ratio), "the last displacement ratio is negative or not finite");
  double protocol_velocity_ratio = 1;
  std::optional<PackingState> packing;
  std::uint64_t stored_mode = 0;
  const bool v2 = format >= 2;
  if (v2) {
    c.consolidation_velocity_ratio = r.f64();
    protocol_velocity_ratio = r.f64();
    check(c.consolidation_velocity_ratio >= 0 && c.consolidation_velocity_ratio <= 1, "consolidation velocity ratio out of [0, 1]");
    check(protocol_velocity_ratio >= 0 && protocol_velocity_ratio <= 1, "the settings' velocity ratio out of [0, 1]");
    stored_mode = r.u64();
    check(stored_mode <= static_cast<std::uint64_t>(AnalysisMode::PureStatic), "unknown analysis mode " + std::to_string(stored_mode));
    if (format >= 3) c.loading_velocity_ratio = r.f64();
    check(c.loading_velocity_ratio >= 0 && c.loading_velocity_ratio <= 1, "loading velocity ratio out of [0, 1]");
    if (format >= 4) {
      c.perturbation.position = r.f64();
      c.perturbation.rotation = r.f64();
      c.perturbation.seed = r.u64();
      try {
        validate_perturbation(c.perturbation);
      } catch (const InputError& e) {
        r.fail(e.what());
      }
      const std::uint64_t has_packing = r.u64();
      check(has_packing <= 1, "the packing flag is not 0 or 1");
      if (has_packing) {
        PackingState p;
        for (int* v : {&p.grains, &p.interior_grains, &p.contacts, &p.open, &p.sliding, &p.locked, &p.grain_grain,
                       &p.gg_open, &p.gg_sliding, &p.gg_locked, &p.grain_plate, &p.gp_open, &p.gp_sliding, &p.gp_locked,
                       &p.rattlers, &p.lattice_bonds, &p.lattice_bonds_closed}) {
          const std::uint64_t x = r.u64();
          check(x <= (1u << 30), "consolidated packing: a count out of range");
          *v = static_cast<int>(x);
        }
        for (double* v : {&p.coordination_all, &p.coordination_interior, &p.plate_coordination, &p.open_bond_gap_max,
                          &p.box_porosity, &p.lattice_porosity})
          *v = r.f64();
        packing = p;
      }
    }
  }
  auto bounded = [&](std::uint64_t lo, std::uint64_t hi, const std::string& name) {
    const std::uint64_t x = r.u64();
    check(x >= lo && x <= hi, name + " " + std::to_string(x) + " out of [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  };
  constexpr std::uint64_t kIntMax = std::numeric_limits<int>::max();
  const long particles = static_cast<long>(bounded(0, kIntMax, "particle count"));
  c.equilibrium_steps = static_cast<int>(bounded(1, kIntMax, "equilibrium_steps"));
  c.consolidation_max_steps = static_cast<int>(bounded(0, kIntMax, "consolidation_max_steps"));
  const bool consolidated = bounded(0, 1, "the consolidated flag") != 0;
  const std::int64_t segment = static_cast<std::int64_t>(r.u64());
  const long segment_steps = static_cast<long>(bounded(0, std::uint64_t{1} << 40, "steps in the segment"));
  const int calm = static_cast<int>(bounded(0, static_cast<std::uint64_t>(c.equilibrium_steps), "calm steps"));
  const std::uint64_t np = r.count(16, "the protocol's length");
  check(np > 0, "the protocol has no segments");
  c.protocol.clear();
  for (std::uint64_t k = 0; k < np; ++k) {
    const std::uint64_t kind = r.u64();
    const double target = r.f64();
    const std::string where = "protocol segment " + std::to_string(k) + ": ";
    check(kind <= 1, where + "unknown kind " + std::to_string(kind));
    const bool load = kind == 0;
    if (load) check(target > 0 && target < 1, where + "load target strain not in (0, 1)");
    else check(finite(target) && target > -c.sigma3, where + "unload target not finite or below -sigma3");
    c.protocol.push_back({load ? ProtocolSegment::Kind::Load : ProtocolSegment::Kind::Unload, target});
  }
  check(segment >= -1 && segment <= static_cast<std::int64_t>(np), "segment " + std::to_string(segment) + " is not in the protocol");
  check(consolidated || segment == -1, "a protocol segment under way before consolidation ended");
  check(!consolidated || (h0 > 0 && w0 > 0), "consolidated with a non-positive initial height or width");
  c.settings = world.settings();
  if (world.scene().materials.size() > 1) c.plate_density = world.scene().materials[1].density;  // as built
  if (v2) {
    c.settings.mode = static_cast<AnalysisMode>(stored_mode);
    c.settings.velocity_ratio = protocol_velocity_ratio;
  }
  if (world.blocks().count() > 4) c.particle_model = world.blocks().model[0];  // as built, or as switched
  BiaxialTest t(c, std::move(world));
  if (particles < 1 || particles + 4 != t.world_.blocks().count()) r.fail("particle count does not fit the world");
  t.particles_ = static_cast<int>(particles);
  t.h0_ = h0;
  t.w0_ = w0;
  t.particle_area_ = area;
  t.last_ratio_ = ratio;
  t.consolidated_ = consolidated;
  t.segment_ = static_cast<int>(segment);
  t.segment_steps_ = segment_steps;
  t.calm_ = calm;
  t.packing_ = packing;
  if (format >= 3) {
    t.history_ = r.pod_vector<BiaxialSample>("the history");
  } else {
    for (const SampleV2& old : r.pod_vector<SampleV2>("the history")) t.history_.push_back(from_v2(old));
  }
  check(!consolidated || !t.history_.empty(), "consolidated with no history");
  check(t.history_.size() <= static_cast<size_t>(t.world_.step_count()), "more history rows than the world has steps");
  for (size_t k = 0; k < t.history_.size(); ++k) {
    const BiaxialSample& s = t.history_[k];
    check(s.step >= 0 && s.step < t.world_.step_count() && s.segment >= -1 && s.segment < static_cast<int>(np),
          "history row " + std::to_string(k) + ": step " + std::to_string(s.step) + " or segment " +
              std::to_string(s.segment) + " out of range");
  }
  const std::uint64_t nw = r.count(8, "the warning count");
  for (std::uint64_t k = 0; k < nw; ++k) t.warnings_.push_back(r.text());
  const std::string e = r.text();
  if (framed && r.remaining() != 0)
    r.fail("biaxial section: " + std::to_string(r.remaining()) + " bytes after its last field");
  if (extra) *extra = e;
  return t;
}

}  // namespace dda
