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

// Adds the spring stiffness * (r r^T) and load -stiffness * r0 * r of the scalar measure
// m(D) = r0 + r_a . D_a + r_b . D_b (`part`: its K entries, its F terms, or both).
void add_spring(SolverState& sys, const StepContext& ctx, const ContactKinematics& k, const Vec6& ra, const Vec6& rb,
                double r0, double stiffness, CouplingPart part) {
  add_outer_coupling(sys, ctx, sys.diagonal_slot[k.a], k.a, k.a, stiffness, ra, ra, part);
  add_outer_coupling(sys, ctx, sys.diagonal_slot[k.b], k.b, k.b, stiffness, rb, rb, part);
  add_outer_coupling(sys, ctx, k.pair_slot, k.a, k.b, stiffness, ra, rb, part);
  if (part == CouplingPart::MatrixOnly) return;
  add_load(sys, k.a, -stiffness * r0 * ra);
  add_load(sys, k.b, -stiffness * r0 * rb);
}

// Every contact term (springs by state, friction of sliding contacts), in contact order.
void add_contact_terms(const World& world, const StepContext& ctx, SolverState& sys, CouplingPart part) {
  const std::vector<Contact>& contacts = world.contacts();
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Contact& con = contacts[c];
    const ContactKinematics& k = ctx.kin[c];
    if (con.state == ContactState::Open) continue;
    if (k.pair_slot < 0) throw_outside_pattern(world, c, k, "is closed");  // World grows the pattern first
    add_spring(sys, ctx, k, k.normal_a, k.normal_b, k.gap0, ctx.penalty, part);
    if (con.state == ContactState::Locked) {
      add_spring(sys, ctx, k, k.tangent_a, k.tangent_b, k.shear0, ctx.shear_penalty, part);
    } else if (part != CouplingPart::MatrixOnly) {
      const double ff = con.slip_sign * (k.normal_force_prev * k.friction_tan + k.cohesion_force);
      add_load(sys, k.a, -ff * k.tangent_a);
      add_load(sys, k.b, -ff * k.tangent_b);
    }
  }
}

// Rewrites the K entries of one slot: its block terms, then the springs of the closed contacts
// that reach it, in contact order, so each entry gets the sums of a full assembly bit for bit.
void reassemble_slot(const World& world, const StepContext& ctx, SolverState& sys, int slot) {
  double* values = sys.K.valuePtr();
  for (int pos : sys.slot_entries[slot])
    if (pos >= 0) {
      values[pos] = sys.base_values[pos];
      sys.rewritten.push_back(pos);
    }
  const std::vector<Contact>& contacts = world.contacts();
  const int lo = sys.slots[slot].first;  // (plain ints: clang 14 does not capture structured bindings)
  const bool diagonal = lo == sys.slots[slot].second;
  const std::vector<int>& list = diagonal ? sys.block_contacts : sys.slot_contacts;
  const int begin = diagonal ? sys.block_contact_begin[lo] : sys.slot_contact_begin[slot];
  const int end = diagonal ? sys.block_contact_begin[lo + 1] : sys.slot_contact_begin[slot + 1];
  for (int q = begin; q < end; ++q) {
    const int c = list[q];
    const ContactState state = contacts[c].state;
    if (state == ContactState::Open) continue;
    const ContactKinematics& k = ctx.kin[c];
    auto spring = [&](const Vec6& ra, const Vec6& rb, double stiffness) {
      if (!diagonal) add_outer_coupling(sys, ctx, slot, k.a, k.b, stiffness, ra, rb, CouplingPart::MatrixOnly);
      else if (k.a == lo) add_outer_coupling(sys, ctx, slot, lo, lo, stiffness, ra, ra, CouplingPart::MatrixOnly);
      else add_outer_coupling(sys, ctx, slot, lo, lo, stiffness, rb, rb, CouplingPart::MatrixOnly);
    };
    spring(k.normal_a, k.normal_b, ctx.penalty);
    if (state == ContactState::Locked) spring(k.tangent_a, k.tangent_b, ctx.shear_penalty);
  }
}
}  // namespace

void assemble_contact(const World& world, StepContext& ctx, SolverState& sys) {
  const std::vector<Contact>& contacts = world.contacts();
  const size_t n = contacts.size();
  sys.rewritten.clear();
  if (sys.assembled_states.size() != n) {
    // Afresh: block terms, then every contact.
    std::copy(sys.base_values.begin(), sys.base_values.end(), sys.K.valuePtr());
    sys.F = sys.base_rhs;
    add_contact_terms(world, ctx, sys, CouplingPart::Both);
    sys.rewrote_all = true;
  } else {
    // Since the last assembly (same pattern, block terms, pn) only state changes moved K: the
    // slots of the contacts that changed are rewritten; F (friction follows each iterate's
    // normal force) is summed afresh.
    std::vector<int> dirty;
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
    for (int slot : dirty) reassemble_slot(world, ctx, sys, slot);
    sys.F = sys.base_rhs;
    add_contact_terms(world, ctx, sys, CouplingPart::RhsOnly);
    sys.rewrote_all = false;
  }
  sys.assembled_states.resize(n);
  for (size_t c = 0; c < n; ++c) sys.assembled_states[c] = contacts[c].state;
}

}  // namespace dda
