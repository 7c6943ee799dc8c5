// SPDX-License-Identifier: MIT
#include "open_close.h"

#include <algorithm>
#include <cmath>

namespace dda {

int open_close(const Settings& s, double w0, std::vector<Contact>& contacts, StepContext& ctx) {
  const double close_tol = s.open_to_close_tolerance * w0;
  const double open_tol = s.close_to_open_tolerance * w0;
  // Shear moves below 1e-15 w0 are round-off, not slip (contacts carrying no load would
  // otherwise decide stick or slip on 1e-20 m noise). The Coulomb test itself compares forces
  // with a relative margin of 1e-9: an absolute displacement margin would grow with ks and
  // hold frictionless contacts at high penalty (found by the hard-case suite).
  const double shear_tol = 1e-15 * w0;
  int changes = 0;
  ctx.sliding_normal_change = ctx.largest_normal_force = 0;
  for (size_t c = 0; c < contacts.size(); ++c) {
    Contact& con = contacts[c];
    ContactKinematics& k = ctx.kin[c];
    const Vec6& da = ctx.d[k.a];
    const Vec6& db = ctx.d[k.b];
    const double gap = k.gap0 + k.normal_a.dot(da) + k.normal_b.dot(db);
    const double shear_increment = k.tangent_a.dot(da) + k.tangent_b.dot(db);
    const double shear = k.shear0 + shear_increment;
    k.gap = gap;
    k.shear = shear;
    const ContactState before = con.state;
    const int slip_before = con.slip_sign;
    const double normal = ctx.penalty * std::max(-gap, 0.0);
    const double strength = normal * k.friction_tan + k.cohesion_force;
    auto lock_or_slide = [&]() {
      if (ctx.shear_penalty * (std::abs(shear) - shear_tol) <= strength * (1 + 1e-9)) {
        con.state = ContactState::Locked;
        con.slip_sign = 0;
      } else {
        con.state = ContactState::Sliding;
        con.slip_sign = shear >= 0 ? 1 : -1;
      }
    };
    if (con.state == ContactState::Open) {
      // Shi's rule for a closing contact: lock if |shear| < tan(phi) |gap|, else slide. The
      // trial penetration was found with no spring, so pn times it is no estimate of the
      // normal force: a sliding contact starts with no friction, which the next iteration
      // sizes from the spring's force.
      if (gap < -close_tol) {
        if (std::abs(shear) <= k.friction_tan * std::abs(gap) + shear_tol) {
          con.state = ContactState::Locked;
          con.slip_sign = 0;
        } else {
          con.state = ContactState::Sliding;
          con.slip_sign = shear >= 0 ? 1 : -1;
        }
        k.normal_force_prev = 0;
        ++changes;
        continue;
      }
    } else if (gap > open_tol + k.tensile_force / ctx.penalty) {
      con.state = ContactState::Open;
      con.slip_sign = 0;
    } else if (con.state == ContactState::Locked) {
      lock_or_slide();
    } else if (shear_increment * con.slip_sign < -shear_tol) {
      // Slip reversed: the contact sticks, unless it has no strength to stick with (no normal
      // force, no cohesion), when it slides on in the direction of its shear.
      if (strength > 0) {
        con.state = ContactState::Locked;
        con.slip_sign = 0;
      } else {
        lock_or_slide();
      }
    }
    if (con.state != ContactState::Open) ctx.largest_normal_force = std::max(ctx.largest_normal_force, normal);
    if (before == ContactState::Sliding && con.state == before && con.slip_sign == slip_before)
      ctx.sliding_normal_change = std::max(ctx.sliding_normal_change, std::abs(normal - k.normal_force_prev));
    k.normal_force_used = k.normal_force_prev;
    k.normal_force_prev = normal;
    if (con.state != before || con.slip_sign != slip_before) {
      // A contact that keeps flipping sits on the Coulomb limit (stick <-> slip) or at zero
      // gap (open <-> closed): after two flips it is held in the safe state, sliding (force
      // bounded by friction) or closed, and no longer counts as a change.
      if (++ctx.flips[c] > 2) {
        if (before != ContactState::Open && con.state != ContactState::Open) {
          con.state = ContactState::Sliding;
          con.slip_sign = shear >= 0 ? 1 : -1;
          if (before == ContactState::Sliding) con.slip_sign = slip_before;
        } else if (before != ContactState::Open) {
          con.state = before;
          con.slip_sign = slip_before;
        }
        if (con.state == before && con.slip_sign == slip_before) continue;
      }
      ++changes;
    }
  }
  return changes;
}

void restore_start_states(std::vector<Contact>& contacts, StepContext& ctx) {
  for (size_t c = 0; c < contacts.size(); ++c) {
    contacts[c].state = ctx.start_state[c];
    contacts[c].slip_sign = ctx.start_slip[c];
    // contact memory is only written when a step is accepted, so normal_force is the start value
    ctx.kin[c].normal_force_prev = ctx.start_state[c] == ContactState::Open ? 0.0 : contacts[c].normal_force;
  }
  ctx.flips.assign(contacts.size(), 0);
}

}  // namespace dda
