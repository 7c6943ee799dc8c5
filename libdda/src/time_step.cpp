#include "dda/time_step.h"

#include <algorithm>
#include <cmath>

#include "dda/geometry.h"

namespace dda {

double max_displacement_ratio(const Blocks& b, const std::vector<Vec6>& d, double w0) {
  double largest = 0;
  for (int i = 0; i < b.count(); ++i) {
    if (b.model[i] == BlockModel::Fixed) continue;
    const Vec2 c = b.centroid[i];
    for (int k = 0; k < b.vertex_count(i); ++k) {
      const Vec2 x = b.vertex(i, k) - c;
      largest = std::max(largest, (displacement_matrix(x.x(), x.y()) * d[i]).squaredNorm());
    }
  }
  return std::sqrt(largest) / w0;
}

double next_time_step(const Settings& s, double dt, double ratio) {
  if (!s.adapt_time_step) return std::min(dt, s.max_time_step);
  const double g2 = s.max_displacement_ratio;
  double factor = 1.3;
  if (ratio > 0) factor = std::min(1.3, std::sqrt(g2 / ratio));
  return std::min(s.max_time_step, dt * factor);
}

}  // namespace dda
