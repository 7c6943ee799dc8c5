// SPDX-License-Identifier: MIT
#include "assemble_contact.h"

#include <algorithm>
#include <array>
#include <string>

#include "dda/errors.h"

namespace dda {

namespace {
[[noreturn]] void throw_outside_pattern(const World& world, size_t c, const ContactKinematics& k, const char* what) {
  throw SolverError("contact " + std::to_string(c) + " (blocks " + std::to_string(k.a) + ", " + std::to_string(k.b) + ") " +
                        what + " but its block pair is not in the matrix pattern (internal error)",
                    world.step_count());
}

// Adds the spring's K entries stiffness * (r r^T) and its load -stiffness * r0 * r (`part`:
// its K entries, its F terms, or both).
void add_spring(SolverState& sys, const StepContext& ctx, int pair_slot, const ContactSpring& s, CouplingPart part) {
  add_outer_coupling(sys, ctx, sys.diagonal_slot[s.a], s.a, s.a, s.stiffness, s.ra, s.ra, part);
  add_outer_coupling(sys, ctx, sys.diagonal_slot[s.b], s.b, s.b, s.stiffness, s.rb, s.rb, part);
  add_outer_coupling(sys, ctx, pair_slot, s.a, s.b, s.stiffness, s.ra, s.rb, part);
  if (part == CouplingPart::MatrixOnly) return;
  add_load(sys, s.a, -s.stiffness * s.r0 * s.ra);
  add_load(sys, s.b, -s.stiffness * s.r0 * s.rb);
}

// The friction force of a sliding contact on component `component` of F's terms (0-5: block
// a's, 6-11: block b's): -slip_sign (N_prev tan(phi) + c L_c) t.
double friction_term(const Contact& con, const ContactKinematics& k, int component) {
  const double ff = con.slip_sign * (k.normal_force_prev * k.friction_tan + k.cohesion_force);
  return -ff * (component < 6 ? k.tangent_a[component] : k.tangent_b[component - 6]);
}

// Adds contact c's terms of `part` in the order of a full assembly: its springs' (each one's
// couplings, then its loads), then its friction when sliding. While sys.recording_rhs, F's terms
// are appended to sys.rhs_terms_next too (a friction term as its contact and component, to be
// evaluated at each sum).
void add_contact(const World& world, const StepContext& ctx, SolverState& sys, size_t c, CouplingPart part) {
  const Contact& con = world.contacts()[c];
  const ContactKinematics& k = ctx.kin[c];
  // (World grows the pattern before a contact outside it closes)
  if (ctx.springs[c].count > 0 && k.pair_slot < 0) throw_outside_pattern(world, c, k, "is closed");
  for (const ContactSpring& s : ctx.springs[c]) add_spring(sys, ctx, k.pair_slot, s, part);
  if (part == CouplingPart::MatrixOnly || con.state != ContactState::Sliding) return;
  for (int side = 0; side < 2; ++side) {
    const std::array<int, 6>& dof = sys.dof_index[side == 0 ? k.a : k.b];
    for (int a = 0; a < 6; ++a) {
      if (dof[a] < 0) continue;
      sys.F[dof[a]] += friction_term(con, k, 6 * side + a);
      if (sys.recording_rhs) sys.rhs_terms_next.push_back({dof[a], static_cast<int>(12 * c) + 6 * side + a, 0.0});
    }
  }
}

// The record of F's contact terms: anew for every contact when `all` (F is summed on the way),
// else for the contacts that changed state since the last assembly (the others' terms are kept as
// they were; F is to be summed from the record).
void update_rhs_record(const World& world, const StepContext& ctx, SolverState& sys, bool all) {
  const std::vector<Contact>& contacts = world.contacts();
  const size_t n = contacts.size();
  if (all) sys.F = sys.base_rhs;
  sys.rhs_terms_next.clear();
  sys.rhs_term_begin_next.resize(n + 1);
  for (size_t c = 0; c < n; ++c) {
    sys.rhs_term_begin_next[c] = static_cast<int>(sys.rhs_terms_next.size());
    if (all || contacts[c].state != sys.assembled_states[c]) {
      sys.recording_rhs = true;
      add_contact(world, ctx, sys, c, CouplingPart::RhsOnly);
      sys.recording_rhs = false;
    } else {
      sys.rhs_terms_next.insert(sys.rhs_terms_next.end(), sys.rhs_terms.begin() + sys.rhs_term_begin[c],
                                sys.rhs_terms.begin() + sys.rhs_term_begin[c + 1]);
    }
  }
  sys.rhs_term_begin_next[n] = static_cast<int>(sys.rhs_terms_next.size());
  std::swap(sys.rhs_terms, sys.rhs_terms_next);
  std::swap(sys.rhs_term_begin, sys.rhs_term_begin_next);
}

// F = base_rhs plus the recorded terms, each friction term at its contact's current normal force
// and slip sign: the sums of adding each contact's terms in contact order.
void sum_contact_rhs(const World& world, const StepContext& ctx, SolverState& sys) {
  const std::vector<Contact>& contacts = world.contacts();
  sys.F = sys.base_rhs;
  double* f = sys.F.data();
  for (const SolverState::RhsTerm& t : sys.rhs_terms) {
    if (t.friction < 0) {
      f[t.index] += t.value;
    } else {
      const int c = t.friction / 12;
      f[t.index] += friction_term(contacts[c], ctx.kin[c], t.friction % 12);
    }
  }
}

// Rewrites the K entries of one slot: its block terms, then the springs of the contacts that
// reach it, in contact order, so each entry gets the sums of a full assembly bit for bit.
void reassemble_slot(const StepContext& ctx, SolverState& sys, int slot) {
  double* values = sys.K.valuePtr();
  for (int pos : sys.slot_entries[slot])
    if (pos >= 0) {
      values[pos] = sys.base_values[pos];
      sys.rewritten.push_back(pos);
    }
  const int lo = sys.slots[slot].first;  // (plain ints: clang 14 does not capture structured bindings)
  const bool diagonal = lo == sys.slots[slot].second;
  const std::vector<int>& list = diagonal ? sys.block_contacts : sys.slot_contacts;
  const int begin = diagonal ? sys.block_contact_begin[lo] : sys.slot_contact_begin[slot];
  const int end = diagonal ? sys.block_contact_begin[lo + 1] : sys.slot_contact_begin[slot + 1];
  for (int q = begin; q < end; ++q)
    for (const ContactSpring& s : ctx.springs[list[q]]) {
      if (!diagonal) add_outer_coupling(sys, ctx, slot, s.a, s.b, s.stiffness, s.ra, s.rb, CouplingPart::MatrixOnly);
      else if (s.a == lo) add_outer_coupling(sys, ctx, slot, lo, lo, s.stiffness, s.ra, s.ra, CouplingPart::MatrixOnly);
      else add_outer_coupling(sys, ctx, slot, lo, lo, s.stiffness, s.rb, s.rb, CouplingPart::MatrixOnly);
    }
}
}  // namespace

ContactSprings contact_springs(const ContactKinematics& kin, ContactState state, double pn, double ks) {
  ContactSprings out;
  if (state == ContactState::Open) return out;
  out.spring[out.count++] = {kin.a, kin.b, kin.normal_a, kin.normal_b, kin.gap0, pn};
  if (state == ContactState::Locked) out.spring[out.count++] = {kin.a, kin.b, kin.tangent_a, kin.tangent_b, kin.shear0, ks};
  return out;
}

void assemble_contact(const World& world, StepContext& ctx, SolverState& sys) {
  const std::vector<Contact>& contacts = world.contacts();
  const size_t n = contacts.size();
  // A contact's springs follow from its state and its kinematics and pn, ks, which stay as they
  // are while K keeps its contact terms (assembled_states): only a changed contact's are redone.
  const bool afresh = sys.assembled_states.size() != n;
  ctx.springs.resize(n);
  for (size_t c = 0; c < n; ++c)
    if (afresh || contacts[c].state != sys.assembled_states[c])
      ctx.springs[c] = contact_springs(ctx.kin[c], contacts[c].state, ctx.penalty, ctx.shear_penalty);
  sys.rewritten.clear();
  if (afresh) {
    // Afresh: block terms, then every contact, in one pass. F's terms are recorded only when a
    // second assembly of the same terms needs them (a step with a single solve never does).
    std::copy(sys.base_values.begin(), sys.base_values.end(), sys.K.valuePtr());
    sys.F = sys.base_rhs;
    for (size_t c = 0; c < n; ++c) add_contact(world, ctx, sys, c, CouplingPart::Both);
    sys.rhs_term_begin.clear();
    sys.rewrote_all = true;
    sys.k_matches_factor = false;
  } else {
    // Since the last assembly (same pattern, block terms, pn) only state changes moved K: the
    // slots of the contacts that changed are rewritten.
    std::vector<int>& dirty = sys.dirty_slots;
    dirty.clear();
    for (size_t c = 0; c < n; ++c) {
      if (contacts[c].state == sys.assembled_states[c]) continue;
      const ContactKinematics& k = ctx.kin[c];
      if (k.pair_slot < 0) throw_outside_pattern(world, c, k, "changed state");
      dirty.push_back(sys.diagonal_slot[k.a]);
      dirty.push_back(sys.diagonal_slot[k.b]);
      dirty.push_back(k.pair_slot);
    }
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
    for (int slot : dirty) reassemble_slot(ctx, sys, slot);
    if (sys.k_matches_factor) sys.slots_since_factor.insert(sys.slots_since_factor.end(), dirty.begin(), dirty.end());
    sys.rewrote_all = false;
    // F: friction follows each iterate's normal force, so it is summed at every assembly, from a
    // record of the terms that is redone only for the contacts that changed state.
    const bool recorded = sys.rhs_term_begin.size() == n + 1;
    if (!recorded || !dirty.empty()) update_rhs_record(world, ctx, sys, !recorded);
    if (recorded) sum_contact_rhs(world, ctx, sys);
  }
  sys.assembled_states.resize(n);
  for (size_t c = 0; c < n; ++c) sys.assembled_states[c] = contacts[c].state;
}

}  // namespace dda
