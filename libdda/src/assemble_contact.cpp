#include "dda/assemble_contact.h"

#include <algorithm>
#include <string>

#include "dda/errors.h"

namespace dda {

namespace {
// Adds the spring stiffness * (r r^T) and load -stiffness * r0 * r of the scalar measure
// m(D) = r0 + r_a . D_a + r_b . D_b.
void add_spring(SolverState& sys, const StepContext& ctx, const ContactKinematics& k,
                const Vec6& ra, const Vec6& rb, double r0, double stiffness) {
  add_outer_coupling(sys, ctx, sys.diagonal_slot[k.a], k.a, k.a, stiffness, ra, ra);
  add_outer_coupling(sys, ctx, sys.diagonal_slot[k.b], k.b, k.b, stiffness, rb, rb);
  add_outer_coupling(sys, ctx, k.pair_slot, k.a, k.b, stiffness, ra, rb);
  add_load(sys, k.a, -stiffness * r0 * ra);
  add_load(sys, k.b, -stiffness * r0 * rb);
}
}  // namespace

void assemble_contact(const World& world, StepContext& ctx, SolverState& sys) {
  std::copy(sys.base_values.begin(), sys.base_values.end(), sys.K.valuePtr());
  sys.F = sys.base_rhs;
  const std::vector<Contact>& contacts = world.contacts();
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Contact& con = contacts[c];
    const ContactKinematics& k = ctx.kin[c];
    if (con.state == ContactState::Open) continue;
    if (k.pair_slot < 0)  // World grows the pattern before a closed contact is assembled
      throw SolverError("contact " + std::to_string(c) + " (blocks " + std::to_string(k.a) + ", " + std::to_string(k.b) +
                            ") is closed but its block pair is not in the matrix pattern (internal error)",
                        world.step_count());
    add_spring(sys, ctx, k, k.normal_a, k.normal_b, k.gap0, ctx.penalty);
    if (con.state == ContactState::Locked) {
      add_spring(sys, ctx, k, k.tangent_a, k.tangent_b, k.shear0, ctx.shear_penalty);
    } else {
      const double ff = con.slip_sign * (k.normal_force_prev * k.friction_tan + k.cohesion_force);
      add_load(sys, k.a, -ff * k.tangent_a);
      add_load(sys, k.b, -ff * k.tangent_b);
    }
  }
}

}  // namespace dda
