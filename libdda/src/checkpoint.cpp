#include "dda/checkpoint.h"

#include <cmath>
#include <istream>
#include <ostream>

#include "dda/errors.h"
#include "dda/linear_solve.h"
#include "dda/scene_io.h"

namespace dda {

void BinaryWriter::u64(std::uint64_t v) { bytes(&v, sizeof v); }
void BinaryWriter::f64(double v) { bytes(&v, sizeof v); }
void BinaryWriter::bytes(const void* p, std::size_t n) {
  out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
  if (!out_) throw InputError("checkpoint: write failed");
}
void BinaryWriter::text(const std::string& s) {
  u64(s.size());
  bytes(s.data(), s.size());
}

std::uint64_t BinaryReader::u64() {
  std::uint64_t v;
  bytes(&v, sizeof v);
  return v;
}
double BinaryReader::f64() {
  double v;
  bytes(&v, sizeof v);
  return v;
}
void BinaryReader::bytes(void* p, std::size_t n) {
  in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n) fail("truncated");
}
std::string BinaryReader::text() {
  const std::uint64_t n = u64();
  if (n > (std::uint64_t{1} << 32)) fail("text too long");
  std::string s(n, '\0');
  if (n) bytes(s.data(), n);
  return s;
}
void BinaryReader::fail(const std::string& what) { throw InputError("checkpoint: " + what); }

namespace {
// Version 2 adds the solver's memory (SolverMemory, linear_solve.h), version 3 its last full
// factorisation's pattern and matrix (for the state prediction), version 4 each block's initial
// area S0 (its mass is rho S0, assemble_block.cpp) and the run's set time step (World::
// set_time_step_value). Versions 1 to 3 still read: a run resumed from version 1 analyses
// afresh at its first step, one from 1 or 2 predicts nothing at its first step (the runs that
// wrote them did not predict), and one from 1 to 3 takes S0 from the scene's vertices, the
// blocks' shapes at the start of that run (the same S0 version 4 stores; the run that wrote it
// weighed its blocks by their current area, so it does not continue bit-identically), and its
// set time step from the scene's settings (a set_time_step() of that run is not known).
const char kMagic[] = "libdda-checkpoint 4\n";
const char kMagicVersion3[] = "libdda-checkpoint 3\n";
const char kMagicVersion2[] = "libdda-checkpoint 2\n";
const char kMagicVersion1[] = "libdda-checkpoint 1\n";
}

struct CheckpointAccess {
  static void save(const World& w, BinaryWriter& o) {
    o.bytes(kMagic, sizeof kMagic - 1);
    o.text(scene_to_json(w.scene_));
    const Blocks& b = w.blocks_;
    o.pod_vector(b.xy);
    o.pod_vector(b.vertex_begin);
    o.pod_vector(b.centroid);
    o.pod_vector(b.area);
    o.pod_vector(b.sxx);
    o.pod_vector(b.syy);
    o.pod_vector(b.sxy);
    o.pod_vector(b.free_dofs);
    o.pod_vector(b.prescribed);
    o.pod_vector(b.prescribed_rate);
    o.pod_vector(b.stress);
    o.pod_vector(b.velocity);
    o.pod_vector(b.rotation);
    o.pod_vector(b.initial_centroid);
    o.pod_vector(b.contact_force);
    o.pod_vector(b.last_displacement);
    o.pod_vector(b.initial_area);
    o.u64(w.contacts_.size());
    for (const Contact& c : w.contacts_) {
      const std::int64_t ints[7] = {static_cast<int>(c.kind), c.a, c.va, c.b, c.vb, static_cast<int>(c.state), c.slip_sign};
      o.bytes(ints, sizeof ints);
      const double d[9] = {c.shear_elastic, c.gap, c.normal_force, c.shear_force, c.point.x(), c.point.y(),
                           c.normal.x(), c.normal.y(), c.length};
      o.bytes(d, sizeof d);
      o.u64(c.bonded ? 1 : 0);
    }
    o.pod_vector(w.load_points_);
    o.pod_vector(w.anchor_points_);
    o.pod_vector(w.anchor_targets_);
    o.u64(static_cast<std::uint64_t>(w.step_));
    for (double v : {w.time_, w.dt_, w.penalty_, w.w0_, w.d0_, w.d9_, w.e_max_}) o.f64(v);
    o.f64(w.set_dt_);
    const SolverMemory m = solver_memory(*w.solver_);
    o.u64(m.analysed ? 1 : 0);
    o.u64(m.analysis_covers ? 1 : 0);
    o.pod_vector(m.pairs);
    o.pod_vector(m.factor_pairs);
    o.pod_vector(m.factor_values);
  }

  static World load(BinaryReader& in) {
    char magic[sizeof kMagic - 1];
    in.bytes(magic, sizeof magic);
    const std::string head(magic, sizeof magic);
    const bool version1 = head == std::string(kMagicVersion1, sizeof kMagicVersion1 - 1);
    const bool version2 = head == std::string(kMagicVersion2, sizeof kMagicVersion2 - 1);
    const bool version3 = head == std::string(kMagicVersion3, sizeof kMagicVersion3 - 1);
    if (!version1 && !version2 && !version3 && head != std::string(kMagic, sizeof kMagic - 1))
      in.fail("not a libdda checkpoint (or another version)");
    World w(scene_from_json(in.text()));
    Blocks& b = w.blocks_;
    auto same = [&](auto&& loaded, auto& target, const char* name) {
      if (loaded.size() != target.size()) in.fail(std::string("section ") + name + " does not fit the scene");
      target = std::move(loaded);
    };
    same(in.pod_vector<double>(), b.xy, "xy");
    same(in.pod_vector<int>(), b.vertex_begin, "vertex_begin");
    same(in.pod_vector<Vec2>(), b.centroid, "centroid");
    same(in.pod_vector<double>(), b.area, "area");
    same(in.pod_vector<double>(), b.sxx, "sxx");
    same(in.pod_vector<double>(), b.syy, "syy");
    same(in.pod_vector<double>(), b.sxy, "sxy");
    same(in.pod_vector<std::uint8_t>(), b.free_dofs, "free_dofs");
    same(in.pod_vector<std::uint8_t>(), b.prescribed, "prescribed");
    same(in.pod_vector<Vec6>(), b.prescribed_rate, "prescribed_rate");
    same(in.pod_vector<Vec3>(), b.stress, "stress");
    same(in.pod_vector<Vec6>(), b.velocity, "velocity");
    same(in.pod_vector<double>(), b.rotation, "rotation");
    same(in.pod_vector<Vec2>(), b.initial_centroid, "initial_centroid");
    same(in.pod_vector<Vec2>(), b.contact_force, "contact_force");
    same(in.pod_vector<Vec6>(), b.last_displacement, "last_displacement");
    if (!version1 && !version2 && !version3) {
      same(in.pod_vector<double>(), b.initial_area, "initial_area");
      for (size_t i = 0; i < b.initial_area.size(); ++i)
        if (!(b.initial_area[i] > 0) || !std::isfinite(b.initial_area[i]))
          in.fail("block " + std::to_string(i) + " has a non-positive or non-finite initial area");
    }
    const std::uint64_t nc = in.u64();
    if (nc > (std::uint64_t{1} << 28)) in.fail("too many contacts");
    w.contacts_.resize(nc);
    for (Contact& c : w.contacts_) {
      std::int64_t ints[7];
      in.bytes(ints, sizeof ints);
      double d[9];
      in.bytes(d, sizeof d);
      c.kind = static_cast<ContactKind>(ints[0]);
      c.a = static_cast<int>(ints[1]);
      c.va = static_cast<int>(ints[2]);
      c.b = static_cast<int>(ints[3]);
      c.vb = static_cast<int>(ints[4]);
      c.state = static_cast<ContactState>(ints[5]);
      c.slip_sign = static_cast<int>(ints[6]);
      if (c.a < 0 || c.b < 0 || c.a >= b.count() || c.b >= b.count()) in.fail("contact refers to a block that does not exist");
      c.shear_elastic = d[0];
      c.gap = d[1];
      c.normal_force = d[2];
      c.shear_force = d[3];
      c.point = Vec2(d[4], d[5]);
      c.normal = Vec2(d[6], d[7]);
      c.length = d[8];
      c.bonded = in.u64() != 0;
    }
    same(in.pod_vector<Vec2>(), w.load_points_, "load_points");
    same(in.pod_vector<Vec2>(), w.anchor_points_, "anchor_points");
    same(in.pod_vector<Vec2>(), w.anchor_targets_, "anchor_targets");
    w.step_ = static_cast<long>(in.u64());
    w.time_ = in.f64();
    w.dt_ = in.f64();
    w.penalty_ = in.f64();
    w.w0_ = in.f64();
    w.d0_ = in.f64();
    w.d9_ = in.f64();
    w.e_max_ = in.f64();
    if (!version1 && !version2 && !version3) {
      w.set_dt_ = in.f64();
      if (!(w.set_dt_ > 0) || !std::isfinite(w.set_dt_)) in.fail("the set time step is not positive and finite");
    }
    if (!version1) {
      SolverMemory m;
      m.analysed = in.u64() != 0;
      m.analysis_covers = in.u64() != 0;
      m.pairs = in.pod_vector<long long>();
      if (!version2) {
        m.factor_pairs = in.pod_vector<long long>();
        m.factor_values = in.pod_vector<double>();
      }
      restore_solver_memory(w, m, *w.solver_);
    }
    return w;
  }
};

void save_checkpoint(const World& world, std::ostream& out) {
  BinaryWriter w(out);
  CheckpointAccess::save(world, w);
}

World load_checkpoint(std::istream& in) {
  BinaryReader r(in);
  return CheckpointAccess::load(r);
}

}  // namespace dda
