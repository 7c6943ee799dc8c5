#include "dda/specimen.h"

#include <cmath>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"

namespace dda {

Specimen paper_specimen(const SpecimenLayout& l) {
  if (!(l.diameter > 0)) throw InputError("specimen diameter must be positive");
  if (l.order < 3) throw InputError("specimen polygon order must be at least 3, got " + std::to_string(l.order));
  if (l.rows < 1) throw InputError("specimen needs at least one row");
  if (l.long_row < 2) throw InputError("specimen long_row must be at least 2");
  Specimen s;
  const double d = l.diameter, pitch = d * std::sqrt(3.0) / 2;
  for (int r = 0; r < l.rows; ++r) {
    const bool long_row = r % 2 == 0;
    const int count = long_row ? l.long_row : l.long_row - 1;
    const double x0 = long_row ? d / 2 : d;
    const double y = d / 2 + r * pitch;
    for (int c = 0; c < count; ++c)
      s.particles.push_back(regular_polygon(l.order, d / 2, Vec2(x0 + c * d, y), deg_to_rad(l.first_vertex_deg)));
  }
  s.width = l.long_row * d;
  s.height = d + (l.rows - 1) * pitch;
  return s;
}

SpecimenLayout layout_filling(double width, double height, double diameter, int order) {
  SpecimenLayout l;
  l.diameter = diameter;
  l.order = order;
  l.long_row = static_cast<int>(std::floor(width / diameter + 1e-9));
  l.rows = 1 + static_cast<int>(std::floor((height - diameter) / (diameter * std::sqrt(3.0) / 2) + 1e-9));
  return l;
}

}  // namespace dda
