// SPDX-License-Identifier: MIT
// The biaxial test's entries of the settings table (dda/settings_table.h): its specimens' and
// loads' inputs, each with a unit, a valid range, a default and a doc, checked in one place.
//
// Three groups: "random_specimen" (dda::RandomSpecimenSpec, the random polydisperse specimen's
// inputs), "layout" (dda::SpecimenLayout's sizes: the lattice specimen) and "biaxial"
// (dda::BiaxialConfig's loads, plates and limits).
#pragma once
#include "dda/settings_table.h"

namespace dda {

struct RandomSpecimenSpec;
struct SpecimenLayout;
struct BiaxialConfig;

// The table of the three groups, in a fixed order.
const SettingsTable& biaxial_settings_table();
// Checks count, width, d_min, d_max, loose_coverage, order, attempts of a random specimen
// against the table, and d_min <= d_max < width. Throws InputError naming the field.
void validate_random_specimen(const RandomSpecimenSpec& spec);
// Checks a lattice specimen's diameter, order, rows, long_row and their product against the
// table (group "layout"). Throws InputError naming the field.
void validate_layout_sizes(const SpecimenLayout& layout);
// Checks the biaxial test's loads, plates, frictions and step limit against the table (group
// "biaxial"). Throws InputError naming the field.
void validate_biaxial_config(const BiaxialConfig& config);

}  // namespace dda
