// SPDX-License-Identifier: MIT
// Every setting in one table: its name, unit, valid range, default and a one-line doc. The
// scene reader, World's validation, the CLIs' --help and range checks and the Python bindings
// (dda.SETTINGS) all read it, so a range is stated once and checked the same way everywhere.
//
// The engine's table has two groups: "settings" (dda::Settings, the scene file's "settings"
// object; every field) and "diagnostics" (dda::SolverDiagnostics, Settings::diagnostics:
// "settings": {"diagnostics": {}}). The biaxial test's library adds its own table of the same
// entries (dda/biaxial_settings.h: its specimens' and loads' groups); the functions below take
// the table to search, the engine's by default.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dda/scene.h"

namespace dda {

enum class SettingType { Real, Integer, Boolean, Choice, Vector2 };

struct SettingInfo {
  std::string group;  // "settings" or "diagnostics" here; the biaxial table's groups there
  std::string name;   // the field's C++ name (the scene file's key)
  std::string unit;   // SI unit, "-" for a ratio; "times w0" names Shi's dimensionless limits
  SettingType type = SettingType::Real;
  // Valid range of a Real or Integer (of each component of a Vector2): [min, max], an end open
  // when min_open / max_open. Every range is finite, so inf and NaN are never valid.
  double min = 0, max = 0;
  bool min_open = false, max_open = false;
  double default_value = 0;  // Real, Integer, Boolean (0 / 1); Vector2: see default_text
  std::string default_text;  // the default as text (every type)
  std::vector<std::string> choices;  // Choice: the valid names
  std::string doc;                   // one line
  // Where the value lives in dda::Settings (group "settings"; null for the other groups).
  double Settings::*real = nullptr;
  int Settings::*integer = nullptr;
  bool Settings::*boolean = nullptr;
  // Where the value lives in dda::SolverDiagnostics (group "diagnostics"; null for the others).
  double SolverDiagnostics::*diagnostic_real = nullptr;
  int SolverDiagnostics::*diagnostic_integer = nullptr;
  bool SolverDiagnostics::*diagnostic_boolean = nullptr;
};

using SettingsTable = std::vector<SettingInfo>;

// The engine's table, in a fixed order (group "settings" first, in scene.h's order).
const SettingsTable& settings_table();
// The entry named `name` in `group` of `table`, or nullptr.
const SettingInfo* find_setting(std::string_view group, std::string_view name,
                                const SettingsTable& table = settings_table());
// An entry whose value lives in a struct of its own (read and checked by its caller), for the
// tables beside the engine's: range [lo, hi] (an end open when lo_open / hi_open), in `unit`.
SettingInfo make_setting(const char* group, const char* name, const char* unit, SettingType type, double lo, double hi,
                         bool lo_open, bool hi_open, double default_value, const char* doc);
// The valid range as text, e.g. "(0, 0.01]"; for a Choice the names joined by " | ".
std::string range_text(const SettingInfo& info);
// True when `value` is inside the entry's range (a Boolean or Choice: always true).
bool in_range(const SettingInfo& info, double value);
// The number a Real, Integer or Boolean entry of group "settings" or "diagnostics" holds in
// `settings` (a Boolean as 0 / 1); std::nullopt for an entry with no such field (a Choice, the
// Vector2 gravity, the other groups).
std::optional<double> setting_number(const SettingInfo& info, const Settings& settings);
// Stores `value` in that entry's field of `settings`: an Integer's value must be an integer, a
// Boolean's 0 or 1 (the caller checks the range). Throws std::logic_error for an entry without one.
void set_setting_number(const SettingInfo& info, Settings& settings, double value);
// A --help suffix: "[unit; valid range]" ("" for a name not in the table).
std::string help_suffix(std::string_view group, std::string_view name, const SettingsTable& table = settings_table());

// Throws InputError "GROUP.NAME = VALUE (UNIT): must be finite and in RANGE (DOC)" when
// `value` is out of the entry's range. `group` and `name` must be in `table`.
void check_setting(std::string_view group, std::string_view name, double value,
                   const SettingsTable& table = settings_table());
// Checks every field of `settings` against the table (and the rules that tie fields to the
// build: CHOLMOD available for linear_solver = cholmod). Throws InputError naming the field.
void validate_settings(const Settings& settings);

}  // namespace dda
