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

void validate_random_specimen(const RandomSpecimenSpec& r) {
  check_setting("random_specimen", "count", r.count, biaxial_settings_table());
  check_setting("random_specimen", "width", r.width, biaxial_settings_table());
  check_setting("random_specimen", "d_min", r.d_min, biaxial_settings_table());
  check_setting("random_specimen", "d_max", r.d_max, biaxial_settings_table());
  check_setting("random_specimen", "loose_coverage", r.loose_coverage, biaxial_settings_table());
  check_setting("random_specimen", "order", r.order, biaxial_settings_table());
  if (r.order == 0) {
    check_setting("random_specimen", "order_min", r.order_min, biaxial_settings_table());
    check_setting("random_specimen", "order_max", r.order_max, biaxial_settings_table());
  } else if (r.order < 3) {
    throw InputError("random_specimen.order = " + std::to_string(r.order) + ": a polygon needs at least 3 vertices");
  }
  check_setting("random_specimen", "attempts_per_particle", r.attempts_per_particle, biaxial_settings_table());
}

void validate_layout_sizes(const SpecimenLayout& l) {
  check_setting("layout", "diameter", l.diameter, biaxial_settings_table());
  check_setting("layout", "order", l.order, biaxial_settings_table());
  check_setting("layout", "rows", l.rows, biaxial_settings_table());
  check_setting("layout", "long_row", l.long_row, biaxial_settings_table());
  check_setting("layout", "particles", static_cast<double>(l.rows) * l.long_row, biaxial_settings_table());  // before any grain is made
}

void validate_biaxial_config(const BiaxialConfig& c) {
  check_setting("biaxial", "sigma3", c.sigma3, biaxial_settings_table());
  check_setting("biaxial", "consolidation_stress", c.consolidation_stress, biaxial_settings_table());
  check_setting("biaxial", "strain_per_step", c.strain_per_step, biaxial_settings_table());
  check_setting("biaxial", "plate_thickness", c.plate_thickness, biaxial_settings_table());
  check_setting("biaxial", "plate_density", c.plate_density, biaxial_settings_table());
  check_setting("biaxial", "particle_friction_deg", c.particle_friction_deg, biaxial_settings_table());
  check_setting("biaxial", "plate_friction_deg", c.plate_friction_deg, biaxial_settings_table());
  check_setting("biaxial", "consolidation_max_steps", c.consolidation_max_steps, biaxial_settings_table());
}

}  // namespace dda
