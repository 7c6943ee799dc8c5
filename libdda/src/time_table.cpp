// SPDX-License-Identifier: MIT
// Scheduled loads and motions: a piecewise-linear factor of time (dda/scene.h, TimeTable).
#include <cmath>
#include <string>

#include "dda/scene.h"

namespace dda {

namespace {
// The integral of the factor from the first time to t (s): the area under the pieces, with the
// first factor held before the first time.
double integral(const TimeTable& f, double t) {
  const auto& x = f.time;
  const auto& y = f.factor;
  if (t <= x[0]) return (t - x[0]) * y[0];
  double sum = 0;
  for (size_t k = 0; k + 1 < x.size(); ++k) {
    if (t <= x[k + 1]) {
      const double u = t - x[k];
      return sum + u * (y[k] + 0.5 * u * (y[k + 1] - y[k]) / (x[k + 1] - x[k]));
    }
    sum += 0.5 * (x[k + 1] - x[k]) * (y[k] + y[k + 1]);
  }
  return sum + (t - x.back()) * y.back();
}
}  // namespace

double TimeTable::at(double t) const {
  if (time.empty()) return 1.0;
  if (t <= time.front()) return factor.front();
  for (size_t k = 0; k + 1 < time.size(); ++k)
    if (t <= time[k + 1]) return factor[k] + (factor[k + 1] - factor[k]) * (t - time[k]) / (time[k + 1] - time[k]);
  return factor.back();
}

double TimeTable::mean(double t0, double t1) const {
  if (time.empty()) return 1.0;
  if (!(t1 > t0)) return at(t0);
  return (integral(*this, t1) - integral(*this, t0)) / (t1 - t0);
}

std::string time_table_problem(const TimeTable& f) {
  if (f.time.size() != f.factor.size())
    return "has " + std::to_string(f.time.size()) + " times but " + std::to_string(f.factor.size()) + " factors";
  for (size_t k = 0; k < f.time.size(); ++k) {
    if (!std::isfinite(f.time[k]) || !std::isfinite(f.factor[k]))
      return "point " + std::to_string(k) + " is not finite";
    if (k > 0 && !(f.time[k] > f.time[k - 1]))
      return "point " + std::to_string(k) + ": time " + std::to_string(f.time[k]) + " s does not follow " +
             std::to_string(f.time[k - 1]) + " s (times must increase)";
  }
  return "";
}

}  // namespace dda
