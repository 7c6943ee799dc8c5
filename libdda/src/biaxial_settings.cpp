// SPDX-License-Identifier: MIT
#include "dda/biaxial_settings.h"

#include <string>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/specimen.h"

namespace dda {

namespace {
SettingsTable build_table() {
  const bool O = true, C = false;  // open / closed range ends
  const RandomSpecimenSpec r;
  const SpecimenLayout l;
  const BiaxialConfig b;
  return {
      make_setting("random_specimen", "count", "-", SettingType::Integer, 1, 1e6, C, C, r.count, "number of particles"),
      make_setting("random_specimen", "width", "m", SettingType::Real, 0, 1e3, O, C, r.width, "width of the loose packing's box"),
      make_setting("random_specimen", "d_min", "m", SettingType::Real, 1e-6, 10, C, C, r.d_min, "smallest circumscribed diameter"),
      make_setting("random_specimen", "d_max", "m", SettingType::Real, 1e-6, 10, C, C, r.d_max, "largest circumscribed diameter"),
      make_setting("random_specimen", "loose_coverage", "-", SettingType::Real, 0, 0.55, O, O, r.loose_coverage,
               "circle area / box area of the loose packing (RSA jams near 0.547)"),
      make_setting("random_specimen", "order", "-", SettingType::Integer, 0, 1000, C, C, r.order,
               "vertices per particle (0: random in [order_min, order_max])"),
      make_setting("random_specimen", "order_min", "-", SettingType::Integer, 3, 1000, C, C, r.order_min, "fewest vertices (order 0)"),
      make_setting("random_specimen", "order_max", "-", SettingType::Integer, 3, 1000, C, C, r.order_max, "most vertices (order 0)"),
      make_setting("random_specimen", "attempts_per_particle", "-", SettingType::Integer, 1, 1e7, C, C, r.attempts_per_particle,
               "placement attempts per particle"),
      make_setting("layout", "diameter", "m", SettingType::Real, 1e-5, 10, C, C, l.diameter, "circumscribed diameter d of a grain"),
      make_setting("layout", "order", "-", SettingType::Integer, 3, 1000, C, C, l.order, "polygon order n (vertices per grain)"),
      make_setting("layout", "rows", "-", SettingType::Integer, 1, 1e5, C, C, l.rows, "rows of grains"),
      make_setting("layout", "long_row", "-", SettingType::Integer, 2, 1e5, C, C, l.long_row,
            "grains in the bottom row and every even row"),
      make_setting("layout", "particles", "-", SettingType::Integer, 1, 1e6, C, C, l.rows * l.long_row,
            "grains in all (rows x long_row at most)"),
      make_setting("biaxial", "sigma3", "Pa", SettingType::Real, 0, 1e9, O, C, b.sigma3, "lateral stress held by the side plates"),
      make_setting("biaxial", "consolidation_stress", "Pa", SettingType::Real, 0, 1e9, O, C, b.consolidation_stress,
            "sigma1 = sigma3 at the end of consolidation"),
      make_setting("biaxial", "strain_per_step", "-", SettingType::Real, 0, 0.01, O, O, b.strain_per_step,
            "axial strain increment per step of the top plate"),
      make_setting("biaxial", "plate_thickness", "m", SettingType::Real, 0, 10, O, C, b.plate_thickness, "the plates' thickness"),
      make_setting("biaxial", "plate_density", "kg/m^3", SettingType::Real, 0, 1e5, C, C, b.plate_density,
            "the plates' density (0: the grains')"),
      make_setting("biaxial", "particle_friction_deg", "deg", SettingType::Real, 0, 89, C, C, b.particle_friction_deg,
            "friction angle of the grain-grain contacts"),
      make_setting("biaxial", "plate_friction_deg", "deg", SettingType::Real, 0, 89, C, C, b.plate_friction_deg,
            "friction angle of the grain-plate contacts"),
      make_setting("biaxial", "consolidation_max_steps", "-", SettingType::Integer, 0, 1e8, C, C, b.consolidation_max_steps,
            "consolidation refuses to go on past this many steps"),
  };
}
}  // namespace

const SettingsTable& biaxial_settings_table() {
  static const SettingsTable table = build_table();
  return table;
}

namespace {
// An entry of this table checked (check_setting).
void check(const char* group, const char* name, double value) {
  check_setting(group, name, value, biaxial_settings_table());
}
}  // namespace

void validate_random_specimen(const RandomSpecimenSpec& r) {
  check("random_specimen", "count", r.count);
  check("random_specimen", "width", r.width);
  check("random_specimen", "d_min", r.d_min);
  check("random_specimen", "d_max", r.d_max);
  check("random_specimen", "loose_coverage", r.loose_coverage);
  check("random_specimen", "order", r.order);
  if (r.order == 0) {
    check("random_specimen", "order_min", r.order_min);
    check("random_specimen", "order_max", r.order_max);
  } else if (r.order < 3) {
    throw InputError("random_specimen.order = " + std::to_string(r.order) + ": a polygon needs at least 3 vertices");
  }
  check("random_specimen", "attempts_per_particle", r.attempts_per_particle);
}

void validate_layout_sizes(const SpecimenLayout& l) {
  check("layout", "diameter", l.diameter);
  check("layout", "order", l.order);
  check("layout", "rows", l.rows);
  check("layout", "long_row", l.long_row);
  check("layout", "particles", static_cast<double>(l.rows) * l.long_row);  // before any grain is made
}

void validate_biaxial_config(const BiaxialConfig& c) {
  check("biaxial", "sigma3", c.sigma3);
  check("biaxial", "consolidation_stress", c.consolidation_stress);
  check("biaxial", "strain_per_step", c.strain_per_step);
  check("biaxial", "plate_thickness", c.plate_thickness);
  check("biaxial", "plate_density", c.plate_density);
  check("biaxial", "particle_friction_deg", c.particle_friction_deg);
  check("biaxial", "plate_friction_deg", c.plate_friction_deg);
  check("biaxial", "consolidation_max_steps", c.consolidation_max_steps);
}

}  // namespace dda
