// SPDX-License-Identifier: MIT
#include "dda/checkpoint.h"

#include <cmath>
#include <cstring>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "solver/linear_solve.h"
#include "dda/scene_io.h"
#include "fnv1a.h"

namespace dda {

std::uint64_t fnv1a64(std::string_view bytes) {
  Fnv1a64 f{14695981039346656037ull};  // FNV's 64-bit offset basis
  f.add(bytes.data(), bytes.size());
  return f.h;
}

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

void write_framed(std::ostream& out, const std::string& head, const std::string& payload) {
  std::string all = head;
  const std::uint64_t n = payload.size();
  all.append(reinterpret_cast<const char*>(&n), sizeof n);
  all += payload;
  const std::uint64_t sum = fnv1a64(all);
  BinaryWriter w(out);
  w.bytes(all.data(), all.size());
  w.u64(sum);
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
  if (n > remaining())
    fail("truncated: " + std::to_string(n) + " bytes wanted at byte " + std::to_string(pos_) + ", " +
         std::to_string(remaining()) + " left");
  if (n) std::memcpy(p, data_.data() + pos_, n);
  pos_ += n;
}
std::uint64_t BinaryReader::count(std::size_t item_bytes, const std::string& what) {
  const std::size_t at = pos_;
  const std::uint64_t n = u64();
  if (n > remaining() / std::max<std::size_t>(1, item_bytes))
    fail(what + " (at byte " + std::to_string(at) + ") claims " + std::to_string(n) + " items of " +
         std::to_string(item_bytes) + " bytes, more than the " + std::to_string(remaining()) + " bytes left");
  return n;
}
std::string BinaryReader::text() {
  const std::uint64_t n = count(1, "a text");
  std::string s(n, '\0');
  if (n) bytes(s.data(), n);
  return s;
}
BinaryReader BinaryReader::framed(std::size_t head_start, const std::string& what) {
  const std::uint64_t n = u64();
  if (remaining() < 8 || n > remaining() - 8)
    fail(what + ": the payload length " + std::to_string(n) + " does not fit the " + std::to_string(remaining()) +
         " bytes left (a truncated or corrupted file)");
  const std::size_t end = pos_ + n;
  const std::uint64_t want = fnv1a64(data_.substr(head_start, end - head_start));
  std::uint64_t stored;
  std::memcpy(&stored, data_.data() + end, sizeof stored);
  if (stored != want) fail(what + ": checksum mismatch (the file is corrupted)");
  BinaryReader payload(data_.substr(pos_, n));
  pos_ = end + 8;
  return payload;
}
void BinaryReader::fail(const std::string& what) { throw InputError("checkpoint: " + what); }

namespace {
// Version 2 adds the solver's memory (SolverMemory, linear_solve.h), version 3 its last full
// factorisation's pattern and matrix (for the state prediction), version 4 each block's initial
// area S0 (its mass is rho S0, assemble_block.cpp) and the run's set time step (World::
// set_time_step_value), version 5 the payload's length and a checksum (same fields as 4).
// Versions 1 to 4 still read: a run resumed from version 1 analyses afresh at its first step,
// one from 1 or 2 predicts nothing at its first step (the runs that wrote them did not
// predict), and one from 1 to 3 takes S0 from the scene's vertices, the blocks' shapes at the
// start of that run (the same S0 version 4 stores; the run that wrote it weighed its blocks by
// their current area, so it does not continue bit-identically), and its set time step from the
// scene's settings (a set_time_step() of that run is not known). Versions 1 to 4 carry no
// checksum: a flipped byte in one is caught only where a field check sees it.
const char kMagic[] = "libdda-checkpoint 5\n";
const char kMagicVersion4[] = "libdda-checkpoint 4\n";
const char kMagicVersion3[] = "libdda-checkpoint 3\n";
const char kMagicVersion2[] = "libdda-checkpoint 2\n";
const char kMagicVersion1[] = "libdda-checkpoint 1\n";

template <class V>
bool all_finite(const V& values) {
  for (const auto& x : values) {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(x)>>) {
      if (!std::isfinite(static_cast<double>(x))) return false;
    } else {
      if (!x.allFinite()) return false;
    }
  }
  return true;
}
}  // namespace

struct CheckpointAccess {
  static void save(const World& w, std::ostream& out) {
    std::ostringstream payload;
    BinaryWriter o(payload);
    o.text(scene_to_json(w.scene_));
    const WorldState& st = w.state_;
    const Blocks& b = st.blocks;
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
    o.pod_vector(b.rotation_rad);
    o.pod_vector(b.initial_centroid);
    o.pod_vector(b.contact_force);
    o.pod_vector(b.last_displacement);
    o.pod_vector(b.initial_area);
    o.u64(st.contacts.size());
    for (const Contact& c : st.contacts) {
      const std::int64_t ints[7] = {static_cast<int>(c.kind), c.a, c.va, c.b, c.vb, static_cast<int>(c.state), c.slip_sign};
      o.bytes(ints, sizeof ints);
      const double d[9] = {c.shear_elastic, c.gap, c.normal_force, c.shear_force, c.point.x(), c.point.y(),
                           c.normal.x(), c.normal.y(), c.length};
      o.bytes(d, sizeof d);
      o.u64(c.bonded ? 1 : 0);
    }
    o.pod_vector(st.load_points);
    o.pod_vector(st.anchor_points);
    o.pod_vector(st.anchor_targets);
    o.u64(static_cast<std::uint64_t>(st.step));
    for (double v : {st.time, st.dt, st.penalty, w.w0_, w.d0_, w.d9_, w.e_max_}) o.f64(v);
    o.f64(w.set_dt_);
    const SolverMemory m = solver_memory(*w.solver_);
    o.u64(m.analysed ? 1 : 0);
    o.u64(m.analysis_covers ? 1 : 0);
    o.pod_vector(m.pairs);
    o.pod_vector(m.factor_pairs);
    o.pod_vector(m.factor_values);
    write_framed(out, std::string(kMagic, sizeof kMagic - 1), payload.str());
  }

  static World load(BinaryReader& outer) {
    const std::size_t start = outer.position();
    char magic[sizeof kMagic - 1];
    outer.bytes(magic, sizeof magic);
    const std::string head(magic, sizeof magic);
    auto is = [&](const char* m) { return head == std::string(m, sizeof kMagic - 1); };
    int version = 0;
    if (is(kMagic)) version = 5;
    else if (is(kMagicVersion4)) version = 4;
    else if (is(kMagicVersion3)) version = 3;
    else if (is(kMagicVersion2)) version = 2;
    else if (is(kMagicVersion1)) version = 1;
    else outer.fail("not a libdda checkpoint (or another version)");
    if (version < 5) return load_fields(outer, version);
    BinaryReader in = outer.framed(start, "the World section");
    World w = load_fields(in, version);
    if (in.remaining() != 0)
      in.fail("the World section has " + std::to_string(in.remaining()) + " bytes after its last field");
    return w;
  }

  static World load_fields(BinaryReader& in, int version) {
    World w(scene_from_json(in.text()));  // the scene passes a new World's validation
    WorldState& st = w.state_;
    Blocks& b = st.blocks;
    const std::vector<int> built_vertex_begin = b.vertex_begin;
    auto same = [&](auto&& loaded, auto& target, const char* name) {
      if (loaded.size() != target.size())
        in.fail(std::string("section ") + name + " has " + std::to_string(loaded.size()) + " entries, the scene " +
                std::to_string(target.size()));
      target = std::move(loaded);
    };
    same(in.pod_vector<double>("xy"), b.xy, "xy");
    same(in.pod_vector<int>("vertex_begin"), b.vertex_begin, "vertex_begin");
    if (b.vertex_begin != built_vertex_begin) in.fail("section vertex_begin does not fit the scene's blocks");
    same(in.pod_vector<Vec2>("centroid"), b.centroid, "centroid");
    same(in.pod_vector<double>("area"), b.area, "area");
    same(in.pod_vector<double>("sxx"), b.sxx, "sxx");
    same(in.pod_vector<double>("syy"), b.syy, "syy");
    same(in.pod_vector<double>("sxy"), b.sxy, "sxy");
    same(in.pod_vector<std::uint8_t>("free_dofs"), b.free_dofs, "free_dofs");
    same(in.pod_vector<std::uint8_t>("prescribed"), b.prescribed, "prescribed");
    same(in.pod_vector<Vec6>("prescribed_rate"), b.prescribed_rate, "prescribed_rate");
    same(in.pod_vector<Vec3>("stress"), b.stress, "stress");
    same(in.pod_vector<Vec6>("velocity"), b.velocity, "velocity");
    same(in.pod_vector<double>("rotation"), b.rotation_rad, "rotation");
    same(in.pod_vector<Vec2>("initial_centroid"), b.initial_centroid, "initial_centroid");
    same(in.pod_vector<Vec2>("contact_force"), b.contact_force, "contact_force");
    same(in.pod_vector<Vec6>("last_displacement"), b.last_displacement, "last_displacement");
    if (version >= 4) {
      same(in.pod_vector<double>("initial_area"), b.initial_area, "initial_area");
      for (size_t i = 0; i < b.initial_area.size(); ++i)
        if (!(b.initial_area[i] > 0) || !std::isfinite(b.initial_area[i]))
          in.fail("block " + std::to_string(i) + " has a non-positive or non-finite initial area");
    }
    check_blocks(in, b);
    const std::uint64_t nc = in.count(7 * 8 + 9 * 8 + 8, "the contact count");
    st.contacts.resize(nc);
    for (size_t k = 0; k < nc; ++k) {
      Contact& c = st.contacts[k];
      std::int64_t ints[7];
      in.bytes(ints, sizeof ints);
      double d[9];
      in.bytes(d, sizeof d);
      const std::string where = "contact " + std::to_string(k) + ": ";
      if (ints[0] < 0 || ints[0] > static_cast<int>(ContactKind::VertexVertex)) in.fail(where + "unknown kind " + std::to_string(ints[0]));
      if (ints[5] < 0 || ints[5] > static_cast<int>(ContactState::Locked)) in.fail(where + "unknown state " + std::to_string(ints[5]));
      if (ints[6] < -1 || ints[6] > 1) in.fail(where + "slip sign " + std::to_string(ints[6]) + " is not -1, 0 or 1");
      const std::int64_t n = b.count();
      if (ints[1] < 0 || ints[3] < 0 || ints[1] >= n || ints[3] >= n || ints[1] == ints[3])
        in.fail(where + "blocks " + std::to_string(ints[1]) + " and " + std::to_string(ints[3]) + " (the scene has " +
                std::to_string(n) + ")");
      c.kind = static_cast<ContactKind>(ints[0]);
      c.a = static_cast<int>(ints[1]);
      c.b = static_cast<int>(ints[3]);
      if (ints[2] < 0 || ints[2] >= b.vertex_count(c.a) || ints[4] < 0 || ints[4] >= b.vertex_count(c.b))
        in.fail(where + "vertex " + std::to_string(ints[2]) + " of block " + std::to_string(c.a) + " or " +
                std::to_string(ints[4]) + " of block " + std::to_string(c.b) + " does not exist");
      c.va = static_cast<int>(ints[2]);
      c.vb = static_cast<int>(ints[4]);
      c.state = static_cast<ContactState>(ints[5]);
      c.slip_sign = static_cast<int>(ints[6]);
      for (double x : d)
        if (!std::isfinite(x)) in.fail(where + "a non-finite force, gap or geometry");
      c.shear_elastic = d[0];
      c.gap = d[1];
      c.normal_force = d[2];
      c.shear_force = d[3];
      c.point = Vec2(d[4], d[5]);
      c.normal = Vec2(d[6], d[7]);
      c.length = d[8];
      const std::uint64_t bonded = in.u64();
      if (bonded > 1) in.fail(where + "bonded flag " + std::to_string(bonded) + " is not 0 or 1");
      c.bonded = bonded != 0;
    }
    same(in.pod_vector<Vec2>("load_points"), st.load_points, "load_points");
    same(in.pod_vector<Vec2>("anchor_points"), st.anchor_points, "anchor_points");
    same(in.pod_vector<Vec2>("anchor_targets"), st.anchor_targets, "anchor_targets");
    if (!all_finite(st.load_points) || !all_finite(st.anchor_points) || !all_finite(st.anchor_targets))
      in.fail("a load point or anchor is not finite");
    const std::uint64_t step = in.u64();
    if (step > (std::uint64_t{1} << 40)) in.fail("step count " + std::to_string(step) + " out of range");
    st.step = static_cast<long>(step);
    st.time = in.f64();
    st.dt = in.f64();
    st.penalty = in.f64();
    w.w0_ = in.f64();
    w.d0_ = in.f64();
    w.d9_ = in.f64();
    w.e_max_ = in.f64();
    auto positive = [&](double v, const char* name) {
      if (!(v > 0) || !std::isfinite(v)) in.fail(std::string(name) + " is not positive and finite");
    };
    auto non_negative = [&](double v, const char* name) {
      if (!(v >= 0) || !std::isfinite(v)) in.fail(std::string(name) + " is not >= 0 and finite");
    };
    non_negative(st.time, "the time");
    positive(st.dt, "the time step");
    positive(st.penalty, "the penalty");
    positive(w.w0_, "w0 (half the model's size)");
    non_negative(w.d0_, "the search distance d0");
    non_negative(w.d9_, "the penetration limit");
    positive(w.e_max_, "the largest Young's modulus");
    if (version >= 4) {
      w.set_dt_ = in.f64();
      positive(w.set_dt_, "the set time step");
    }
    if (version >= 2) {
      SolverMemory m;
      const std::uint64_t analysed = in.u64(), covers = in.u64();
      if (analysed > 1 || covers > 1) in.fail("the solver's flags are not 0 or 1");
      m.analysed = analysed != 0;
      m.analysis_covers = covers != 0;
      m.pairs = in.pod_vector<long long>("the solver's pattern");
      if (version >= 3) {
        m.factor_pairs = in.pod_vector<long long>("the solver's factor pattern");
        m.factor_values = in.pod_vector<double>("the solver's factor matrix");
        if (!all_finite(m.factor_values)) in.fail("the solver's factor matrix is not finite");
      }
      restore_solver_memory(w, m, *w.solver_);
    }
    return w;
  }

  // The restored blocks: finite, their polygons of positive area, their stored area that of
  // their vertices (the update computes both from them), their dof masks over the 6 unknowns.
  static void check_blocks(BinaryReader& in, const Blocks& b) {
    if (!all_finite(b.xy) || !all_finite(b.centroid) || !all_finite(b.sxx) || !all_finite(b.syy) ||
        !all_finite(b.sxy) || !all_finite(b.prescribed_rate) || !all_finite(b.stress) || !all_finite(b.velocity) ||
        !all_finite(b.rotation_rad) || !all_finite(b.initial_centroid) || !all_finite(b.contact_force) ||
        !all_finite(b.last_displacement))
      in.fail("a block's geometry, stress, velocity or force is not finite");
    for (int i = 0; i < b.count(); ++i) {
      const std::string where = "block " + std::to_string(i) + ": ";
      if (b.free_dofs[i] >> 6 || b.prescribed[i] >> 6) in.fail(where + "a dof mask beyond the 6 unknowns");
      const double a = polygon_moments(b.vertices(i)).area;
      if (!(a > 0)) in.fail(where + "its vertices enclose no positive area (inverted)");
      if (!(std::abs(b.area[i] - a) <= 1e-9 * a)) in.fail(where + "its stored area is not its vertices' area");
    }
  }
};

void save_checkpoint(const World& world, std::ostream& out) { CheckpointAccess::save(world, out); }

World load_checkpoint(BinaryReader& in) { return CheckpointAccess::load(in); }

World load_checkpoint(std::istream& in) {
  const std::streampos start = in.tellg();
  const std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  BinaryReader r(all);
  World w = CheckpointAccess::load(r);
  if (start != std::streampos(-1)) {
    in.clear();
    in.seekg(start + static_cast<std::streamoff>(r.position()));
  }
  return w;
}

}  // namespace dda
