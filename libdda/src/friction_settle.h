// SPDX-License-Identifier: MIT
// The friction settling of World::step (Settings::friction_settle_limit). Once no contact
// changes state, the sliding contacts' friction f_c = s_c (tan(phi) N_c + c L_c) is the only
// part of the step that still moves: the solve made with the normal forces x (the previous
// iterate's) gives new ones g(x) = pn max(-gap(D(x)), 0). While the states hold, D is affine in
// x (only F depends on it), so g(x) = A x + b and the settled friction is the fixed point
// x = g(x). Plain iteration x <- g(x) converges as the spectral radius of A, which a chain of
// sliding contacts wedged against each other brings close to 1 (measured on the paper's run: a
// change of 0.9x per solve in such steps, 20 solves short of 1e-5). Anderson mixing over the
// past iterates (Walker and Ni, SIAM J. Numer. Anal. 49, 2011), which on an affine map is
// GMRES, settles those in a few solves and does what plain iteration does elsewhere.
#pragma once
#include <vector>

#include <Eigen/Dense>

#include "step_context.h"

namespace dda {

class FrictionSettling {
 public:
  // Starts afresh: the contacts that slide now are the unknowns (the states do not change
  // while it runs; a change ends it).
  void reset(const std::vector<Contact>& contacts);
  // After a solve and its open_close (no state changes): reads the normal forces the solve's
  // friction was made with (ContactKinematics::normal_force_used) and those it gave
  // (normal_force_prev), and writes the next ones to solve with into normal_force_prev
  // (never below 0: a contact whose force would go below opens, a state change).
  void next(std::vector<ContactKinematics>& kin);

 private:
  std::vector<int> sliding_;                  // contact indices
  Eigen::VectorXd last_g_, last_f_;           // g(x) and f = g(x) - x of the previous solve
  std::vector<Eigen::VectorXd> dg_, df_;      // their differences between solves, oldest first
};

}  // namespace dda
