// SPDX-License-Identifier: MIT
#include "dda/analysis/force_balance.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dda::analysis {
namespace {

constexpr double half_pi = 0.5 * std::numbers::pi;
constexpr double deg = std::numbers::pi / 180.0;

void check_angles(double alpha_rad, double phi_rad, const char* who) {
  if (!(alpha_rad > 0 && alpha_rad < half_pi))
    throw std::invalid_argument(std::string(who) + ": packing angle alpha_rad must lie in (0, pi/2) rad, got " +
                                std::to_string(alpha_rad));
  if (!(phi_rad >= 0 && phi_rad < half_pi))
    throw std::invalid_argument(std::string(who) + ": friction angle phi_rad must lie in [0, pi/2) rad, got " +
                                std::to_string(phi_rad));
}

}  // namespace

double contact_force(double p1, double alpha_rad, double phi_rad, ForceBalanceMode mode) {
  check_angles(alpha_rad, phi_rad, "contact_force");
  if (!std::isfinite(p1)) throw std::invalid_argument("contact_force: P1 is not finite");
  const double t = std::tan(alpha_rad) * std::tan(phi_rad);
  if (mode == ForceBalanceMode::loading) return p1 / (2.0 * std::cos(alpha_rad) * (1.0 + t));
  if (!(alpha_rad + phi_rad < half_pi))
    throw std::invalid_argument("contact_force: unloading needs alpha_rad + phi_rad < pi/2");
  return p1 / (2.0 * std::cos(alpha_rad) * (1.0 - t));
}

double critical_load_ratio(double alpha_rad, double phi_rad, ForceBalanceMode mode) {
  check_angles(alpha_rad, phi_rad, "critical_load_ratio");
  const double inf = std::numeric_limits<double>::infinity();
  if (mode == ForceBalanceMode::loading) {
    if (alpha_rad <= phi_rad) return inf;  // self-locked
    return 1.0 / std::tan(alpha_rad - phi_rad);  // (L) P1/P3 = cot(alpha - phi)
  }
  if (alpha_rad + phi_rad >= half_pi) return inf;
  return std::tan(alpha_rad + phi_rad);  // (U) P3/P1 = tan(alpha + phi)
}

double loading_packing_angle_rad(double p1_over_p3, double phi_rad) {
  if (!(p1_over_p3 > 0)) throw std::invalid_argument("loading_packing_angle_rad: P1/P3 must be > 0");
  if (!(phi_rad >= 0 && phi_rad < half_pi))
    throw std::invalid_argument("loading_packing_angle_rad: phi_rad must lie in [0, pi/2)");
  return phi_rad + std::atan(1.0 / p1_over_p3);
}

std::vector<ForceBalanceRow> paper_force_balance_table() {
  using M = ForceBalanceMode;
  struct Case {
    const char* label;
    M mode;
    double alpha_deg;
    double paper;
    const char* form15;
    const char* form25;
  };
  const Case cases[] = {
      {"compact (triangular) onset, P1 = 3.732 P3", M::loading, 30, 3.732, "cot 15 deg = 2 + sqrt(3)", "cot 5 deg"},
      {"residual (square) state, P1 = 1.732 P3", M::loading, 45, 1.732, "cot 30 deg = sqrt(3)", "cot 20 deg"},
      {"alpha = 35 deg loading, P1 > 2.748 P3", M::loading, 35, 2.748, "cot 20 deg", "cot 10 deg"},
      {"alpha = 35 deg unloading, P3 > 1.192 P1", M::unloading, 35, 1.192, "tan 50 deg", "tan 60 deg = sqrt(3)"},
  };
  std::vector<ForceBalanceRow> rows;
  for (double phi_deg : {15.0, 25.0})
    for (const Case& c : cases) {
      ForceBalanceRow r{c.label, c.mode, c.alpha_deg * deg, phi_deg * deg, c.paper, 0.0,
                        phi_deg == 15.0 ? c.form15 : c.form25};
      r.value = critical_load_ratio(r.alpha_rad, r.phi_rad, r.mode);
      rows.push_back(r);
    }
  return rows;
}

}  // namespace dda::analysis
