// SPDX-License-Identifier: MIT
// BiaxialTest's checkpoints: the World's section (checkpoint.h), then the biaxial section with
// the config fields the test reads while running, its protocol position, history, warnings and
// consolidated packing, framed by its length and a checksum (format 6; formats 1-5 still read).
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"

namespace dda {

void BiaxialTest::save_checkpoint(std::ostream& out, const std::string& extra) const {
  dda::save_checkpoint(world_, out);
  std::ostringstream head, payload;
  BinaryWriter(head).text("libdda-biaxial 6");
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
  w.f64(c.perturbation.rotation_rad);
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
// ... and as versions 3 to 5 stored it (with sigma1_bottom, without the friction settling's fields).
struct SampleV5 : SampleV2 {
  double sigma1_bottom;
};
static_assert(sizeof(SampleV2) + sizeof(double) == sizeof(SampleV5), "SampleV5 is SampleV2 + sigma1_bottom");
static_assert(sizeof(SampleV5) + 2 * sizeof(int) == sizeof(BiaxialSample),
              "BiaxialSample is SampleV5 + friction_solves + friction_settled (padded)");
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
  return s;  // friction_solves 0, friction_settled true: those runs made no settling solves
}
BiaxialSample from_v5(const SampleV5& o) {
  BiaxialSample s = from_v2(o);
  s.sigma1_bottom = o.sigma1_bottom;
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
  // (before BiaxialSample::sigma1_bottom) read their history with sigma1_bottom NaN, versions 1 to 5
  // with no friction-settling solves (settled, as those runs did not settle); version 5
  // frames the section with its length and a checksum (versions 1 to 4 have none, so a flipped
  // byte there is caught only where a field check below sees it). Format 4 and before were
  // written by an observer before consolidate() counted that step as calm, so one of them
  // written within the consolidation's last equilibrium_steps steps ends it a step late.
  const std::size_t head_start = whole.position();
  const std::string version = whole.text();
  const int format = version.size() == 16 && version.rfind("libdda-biaxial ", 0) == 0 ? version[15] - '0' : 0;
  if (format < 1 || format > 6)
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
      c.perturbation.rotation_rad = r.f64();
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
  if (format >= 6) {
    t.history_ = r.pod_vector<BiaxialSample>("the history");
  } else if (format >= 3) {
    for (const SampleV5& old : r.pod_vector<SampleV5>("the history")) t.history_.push_back(from_v5(old));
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
