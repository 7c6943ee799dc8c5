// SPDX-License-Identifier: MIT
#include "friction_settle.h"

#include <algorithm>

namespace dda {

namespace {
// Past differences kept by the mixing: the unknowns' directions it extrapolates over. More
// gives GMRES's convergence on more of A's spectrum at m solves of n values each.
constexpr size_t kDepth = 8;
}  // namespace

void FrictionSettling::reset(const std::vector<Contact>& contacts) {
  sliding_.clear();
  for (size_t c = 0; c < contacts.size(); ++c)
    if (contacts[c].state == ContactState::Sliding) sliding_.push_back(static_cast<int>(c));
  last_g_.resize(0);
  last_f_.resize(0);
  dg_.clear();
  df_.clear();
}

void FrictionSettling::next(std::vector<ContactKinematics>& kin) {
  const Eigen::Index n = static_cast<Eigen::Index>(sliding_.size());
  Eigen::VectorXd g(n), f(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ContactKinematics& k = kin[sliding_[i]];
    g[i] = k.normal_force_prev;
    f[i] = k.normal_force_prev - k.normal_force_used;
  }
  if (last_g_.size() == n) {
    dg_.push_back(g - last_g_);
    df_.push_back(f - last_f_);
    if (dg_.size() > kDepth) {
      dg_.erase(dg_.begin());
      df_.erase(df_.begin());
    }
  }
  last_g_ = g;
  last_f_ = f;
  Eigen::VectorXd x = g;  // plain iteration: x <- g(x)
  if (!df_.empty()) {
    // gamma = argmin |f - dF gamma|, x = g - dG gamma (Anderson type II). A rank-revealing QR:
    // differences that have become dependent drop out instead of amplifying round-off.
    const Eigen::Index m = static_cast<Eigen::Index>(df_.size());
    Eigen::MatrixXd dF(n, m), dG(n, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      dF.col(j) = df_[static_cast<size_t>(j)];
      dG.col(j) = dg_[static_cast<size_t>(j)];
    }
    const Eigen::VectorXd gamma = dF.colPivHouseholderQr().solve(f);
    if (gamma.allFinite()) x -= dG * gamma;
  }
  for (Eigen::Index i = 0; i < n; ++i) kin[sliding_[i]].normal_force_prev = std::max(x[i], 0.0);
}

}  // namespace dda
