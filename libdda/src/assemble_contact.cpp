// SPDX-License-Identifier: MIT
#include "assemble_contact.h"

#include <algorithm>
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

// Every contact term (its springs, friction of sliding contacts), in contact order.
void add_contact_terms(const World& world, const StepContext& ctx, SolverState& sys, CouplingPart part) {
  const std::vector<Contact>& contacts = world.contacts();
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Contact& con = contacts[c];
    const ContactKinematics& k = ctx.kin[c];
    // (World grows the pattern before a contact outside it closes)
    if (ctx.springs[c].count > 0 && k.pair_slot < 0) throw_outside_pattern(world, c, k, "is closed");
    for (const ContactSpring& s : ctx.springs[c]) add_spring(sys, ctx, k.pair_slot, s, part);
    if (con.state == ContactState::Sliding && part != CouplingPart::MatrixOnly) {
      const double ff = con.slip_sign * (k.normal_force_prev * k.friction_tan + k.cohesion_force);
      add_load(sys, k.a, -ff * k.tangent_a);
      add_load(sys, k.b, -ff * k.tangent_b);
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
    // Afresh: block terms, then every contact.
    std::copy(sys.base_values.begin(), sys.base_values.end(), sys.K.valuePtr());
    sys.F = sys.base_rhs;
    add_contact_terms(world, ctx, sys, CouplingPart::Both);
    sys.rewrote_all = true;
    sys.k_matches_factor = false;
  } else {
    // Since the last assembly (same pattern, block terms, pn) only state changes moved K: the
    // slots of the contacts that changed are rewritten; F (friction follows each iterate's
    // normal force) is summed afresh.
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
    sys.F = sys.base_rhs;
    add_contact_terms(world, ctx, sys, CouplingPart::RhsOnly);
    sys.rewrote_all = false;
  }
  sys.assembled_states.resize(n);
  for (size_t c = 0; c < n; ++c) sys.assembled_states[c] = contacts[c].state;
}

}  // namespace dda
