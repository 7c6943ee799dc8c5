// SPDX-License-Identifier: MIT
#include "dda/settings_table.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "dda/errors.h"
#include "dda/tasks.h"
#include "solver/linear_solve.h"

// GCC 12 at -O3 reports -Wrestrict inside std::string's own copy for "literal" + string here, a
// known false positive of that release (GCC bug 105329); nothing in this file overlaps buffers.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

namespace dda {

namespace {

// The shortest text that reads back as `v` (1e+06, 0.1, 2147483647 in full).
std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

SettingInfo real(const char* name, const char* unit, double lo, double hi, bool lo_open, bool hi_open,
                 double Settings::*member, const char* doc) {
  SettingInfo i;
  i.group = "settings";
  i.name = name;
  i.unit = unit;
  i.type = SettingType::Real;
  i.min = lo, i.max = hi, i.min_open = lo_open, i.max_open = hi_open;
  i.real = member;
  i.default_value = Settings{}.*member;
  i.default_text = number_text(i.default_value);
  i.doc = doc;
  return i;
}
SettingInfo integer(const char* name, double lo, double hi, int Settings::*member, const char* doc) {
  SettingInfo i;
  i.group = "settings";
  i.name = name;
  i.unit = "-";
  i.type = SettingType::Integer;
  i.min = lo, i.max = hi;
  i.integer = member;
  i.default_value = Settings{}.*member;
  i.default_text = number_text(i.default_value);
  i.doc = doc;
  return i;
}
SettingInfo boolean(const char* name, bool Settings::*member, const char* doc) {
  SettingInfo i;
  i.group = "settings";
  i.name = name;
  i.unit = "-";
  i.type = SettingType::Boolean;
  i.min = 0, i.max = 1;
  i.boolean = member;
  i.default_value = Settings{}.*member;
  i.default_text = i.default_value ? "true" : "false";
  i.doc = doc;
  return i;
}
SettingInfo choice(const char* name, std::vector<std::string> choices, const char* default_text, const char* doc) {
  SettingInfo i;
  i.group = "settings";
  i.name = name;
  i.unit = "-";
  i.type = SettingType::Choice;
  i.choices = std::move(choices);
  i.default_text = default_text;
  i.doc = doc;
  return i;
}
// Entries of group "diagnostics" (Settings::diagnostics, SolverDiagnostics), each range [0, hi].
SettingInfo diagnostic(const char* name, double hi, double SolverDiagnostics::*member, const char* doc) {
  SettingInfo i = make_setting("diagnostics", name, "-", SettingType::Real, 0, hi, false, false, SolverDiagnostics{}.*member, doc);
  i.diagnostic_real = member;
  return i;
}
SettingInfo diagnostic(const char* name, double hi, int SolverDiagnostics::*member, const char* doc) {
  SettingInfo i = make_setting("diagnostics", name, "-", SettingType::Integer, 0, hi, false, false, SolverDiagnostics{}.*member, doc);
  i.diagnostic_integer = member;
  return i;
}
SettingInfo diagnostic(const char* name, bool SolverDiagnostics::*member, const char* doc) {
  SettingInfo i = make_setting("diagnostics", name, "-", SettingType::Boolean, 0, 1, false, false, SolverDiagnostics{}.*member, doc);
  i.default_text = i.default_value != 0 ? "true" : "false";
  i.diagnostic_boolean = member;
  return i;
}

std::vector<SettingInfo> build_table() {
  using S = Settings;
  const bool O = true, C = false;  // open / closed range ends
  std::vector<SettingInfo> t = {
      choice("mode", {"dynamic", "static", "pure_static"}, "static", "analysis mode"),
      real("velocity_ratio", "-", 0, 1, C, C, &S::velocity_ratio,
           "dynamic mode: fraction of the end-of-step velocity carried into the next step (1 = undamped)"),
      choice("elastic", {"plane_stress", "plane_strain"}, "plane_strain", "elastic model"),
      [] {
        SettingInfo g;
        g.group = "settings", g.name = "gravity", g.unit = "m/s^2", g.type = SettingType::Vector2;
        g.min = -1e4, g.max = 1e4, g.default_text = "[0, 0]";
        g.doc = "body acceleration, each component";
        return g;
      }(),
      real("time_step", "s", 1e-9, 1e3, C, C, &S::time_step, "initial dt; in static mode a pseudo-time"),
      real("max_time_step", "s", 1e-9, 1e3, C, C, &S::max_time_step, "g1: dt never exceeds this"),
      real("max_displacement_ratio", "times w0", 0, 1, O, C, &S::max_displacement_ratio,
           "g2: target largest vertex move per step"),
      boolean("adapt_time_step", &S::adapt_time_step, "grow dt (x1.3 at most) / shrink it to hold g2"),
      integer("time_step_hold_iterations", 0, 1e6, &S::time_step_hold_iterations,
              "N > 0: dt does not grow after a step needing more than N open-close iterations (0: off)"),
      integer("prediction_iterations", 0, 1000, &S::prediction_iterations,
              "CG iterations of the contact-state prediction (CHOLMOD path; 0: off)"),
      integer("threads", 1, kMaxThreads, &S::threads, "threads a step keeps busy, the calling one included (dda/tasks.h)"),
      real("penalty_factor", "times E_max", 0, 1e9, O, C, &S::penalty_factor, "pn = factor * E_max at the first step"),
      boolean("adaptive_penalty", &S::adaptive_penalty, "adapt pn after each step to hold penetration_target"),
      real("penetration_target", "times w0", 0, 0.01, O, C, &S::penetration_target,
           "g3: target largest penetration of the adaptive penalty"),
      real("shear_stiffness_ratio", "-", 0, 10, O, C, &S::shear_stiffness_ratio, "ks = ratio * pn"),
      real("fixed_point_penalty_factor", "times E_max", 0, 1e12, O, C, &S::fixed_point_penalty_factor,
           "anchored-point spring = factor * E_max"),
      real("search_distance", "m", 0, 1e6, C, C, &S::search_distance, "d0, contact search distance (0: 2.5 g2 w0)"),
      real("angle_tolerance_deg", "deg", 0, 45, C, O, &S::angle_tolerance_deg, "h1: vertex-vertex cone tolerance"),
      real("open_to_close_tolerance", "times w0", 0, 0.01, C, C, &S::open_to_close_tolerance,
           "s0: an open contact closes when gap < -s0 w0"),
      real("close_to_open_tolerance", "times w0", 0, 0.01, C, C, &S::close_to_open_tolerance,
           "f0: a closed contact opens when gap > f0 w0"),
      real("penetration_limit", "m", 0, 1e6, C, C, &S::penetration_limit,
           "d9, largest penetration accepted at the end of a step (0: max(0.3 d0, 3 g3 w0))"),
      real("min_penalty_factor", "times E_max", 0, 1e9, O, C, &S::min_penalty_factor,
           "the adaptive rule keeps pn >= factor * E_max"),
      real("max_penalty_growth", "-", 1, 1e6, C, C, &S::max_penalty_growth,
           "largest growth factor of pn in one step (1: pn never grows)"),
      integer("open_close_limit", 1, 1e4, &S::open_close_limit, "open-close iterations per attempt before a dt cut"),
      integer("open_close_wave_limit", 0, 1e6, &S::open_close_wave_limit,
              "most iterations while few contacts change (0: max(open_close_limit, ceil(sqrt(blocks))))"),
      real("friction_settle_tolerance", "-", 0, 1, O, C, &S::friction_settle_tolerance,
           "settled when no sliding contact's normal force moved more than this times the largest one"),
      integer("friction_settle_limit", 0, 1e4, &S::friction_settle_limit,
              "most re-solves with the last solve's friction per attempt (0: friction lags one iterate)"),
      real("step_cut_factor", "-", 0, 1, O, O, &S::step_cut_factor, "dt multiplier on a cut"),
      integer("max_step_cuts", 0, 100, &S::max_step_cuts, "attempts per step"),
      real("min_time_step", "s", 0, 1e3, C, C, &S::min_time_step, "dt is never cut below this (0: max_time_step / 100)"),
      boolean("fail_on_unconverged", &S::fail_on_unconverged, "a step unsettled at the smallest dt throws"),
      boolean("exact_rotation", &S::exact_rotation, "post-correct the rigid rotation so blocks keep their area"),
      choice("linear_solver", {"auto", "ldlt", "cholmod", "blocks"}, "auto", "factorisation of K D = F"),
      diagnostic("trace_solver", &SolverDiagnostics::trace_solver,
                 "print every analysis, factorisation, update and copy to stderr"),
      diagnostic("trace_open_close", &SolverDiagnostics::trace_open_close,
                 "print every open-close iteration's state changes to stderr"),
      [] {
        SettingInfo i = choice("fill_ordering", {"metis", "amd", "nesdis", "scalar"}, "metis",
                               "CHOLMOD path's fill-reducing ordering (other orderings: other last bits)");
        i.group = "diagnostics";
        return i;
      }(),
      diagnostic("supernodal_switch", 1e6, &SolverDiagnostics::supernodal_switch,
                 "CHOLMOD path: supernodal from this flops / nnz(L) up (0: the built-in 40)"),
      diagnostic("low_rank_updates", &SolverDiagnostics::low_rank_updates,
                 "CHOLMOD path: contact changes as low-rank updates where they pay"),
      diagnostic("update_max_rank", 1e6, &SolverDiagnostics::update_max_rank,
                 "CHOLMOD path: > 0, a fixed largest update rank (springs) in place of the rule (0: the rule)"),
      diagnostic("own_supernodal_factorization", &SolverDiagnostics::own_supernodal_factorization,
                 "CHOLMOD path: the engine's supernodal factorisation (false: cholmod_factorize; other last bits)"),
      diagnostic("factor_blas_threads", kMaxThreads, &SolverDiagnostics::factor_blas_threads,
                 "CHOLMOD path: > 0, BLAS threads under the numeric factorisations (other last bits; 0: one)"),
      diagnostic("fresh_factor_memory", &SolverDiagnostics::fresh_factor_memory,
                 "CHOLMOD path: fresh factor arrays and CHOLMOD's own copies (the same bits)"),
      diagnostic("analysis_ahead", &SolverDiagnostics::analysis_ahead,
                 "CHOLMOD path: analyse a new pattern on a second thread (false: at the factorisation; the same bits)"),
  };
  return t;
}

[[noreturn]] void out_of_range(const SettingInfo& i, const std::string& value) {
  throw InputError(i.group + "." + i.name + " = " + value + " (" + i.unit + "): must be finite and in " +
                   range_text(i) + (i.type == SettingType::Integer ? ", an integer" : "") + " (" + i.doc + ")");
}

}  // namespace

SettingInfo make_setting(const char* group, const char* name, const char* unit, SettingType type, double lo, double hi,
                         bool lo_open, bool hi_open, double default_value, const char* doc) {
  SettingInfo i;
  i.group = group;
  i.name = name;
  i.unit = unit;
  i.type = type;
  i.min = lo, i.max = hi, i.min_open = lo_open, i.max_open = hi_open;
  i.default_value = default_value;
  i.default_text = number_text(default_value);
  i.doc = doc;
  return i;
}

const std::vector<SettingInfo>& settings_table() {
  static const std::vector<SettingInfo> table = build_table();
  return table;
}

const SettingInfo* find_setting(std::string_view group, std::string_view name, const SettingsTable& table) {
  for (const SettingInfo& i : table)
    if (i.group == group && i.name == name) return &i;
  return nullptr;
}

std::string range_text(const SettingInfo& i) {
  if (i.type == SettingType::Boolean) return "true | false";
  if (i.type == SettingType::Choice) {
    std::string s;
    for (const std::string& c : i.choices) s += (s.empty() ? "" : " | ") + c;
    return s;
  }
  return (i.min_open ? "(" : "[") + number_text(i.min) + ", " + number_text(i.max) + (i.max_open ? ")" : "]");
}

bool in_range(const SettingInfo& i, double v) {
  if (i.type == SettingType::Boolean || i.type == SettingType::Choice) return true;
  if (!std::isfinite(v)) return false;
  if (i.type == SettingType::Integer && v != std::floor(v)) return false;
  if (i.min_open ? !(v > i.min) : !(v >= i.min)) return false;
  if (i.max_open ? !(v < i.max) : !(v <= i.max)) return false;
  return true;
}

std::string help_suffix(std::string_view group, std::string_view name, const SettingsTable& table) {
  const SettingInfo* i = find_setting(group, name, table);
  if (!i) return "";
  return " [" + i->unit + "; valid " + range_text(*i) + "]";
}

void check_setting(std::string_view group, std::string_view name, double value, const SettingsTable& table) {
  const SettingInfo* i = find_setting(group, name, table);
  if (!i) throw std::logic_error("check_setting: no setting " + std::string(group) + "." + std::string(name));
  if (!in_range(*i, value)) out_of_range(*i, number_text(value));
}

std::optional<double> setting_number(const SettingInfo& i, const Settings& s) {
  if (i.real) return s.*i.real;
  if (i.integer) return s.*i.integer;
  if (i.boolean) return s.*i.boolean ? 1.0 : 0.0;
  if (i.diagnostic_real) return s.diagnostics.*i.diagnostic_real;
  if (i.diagnostic_integer) return s.diagnostics.*i.diagnostic_integer;
  if (i.diagnostic_boolean) return s.diagnostics.*i.diagnostic_boolean ? 1.0 : 0.0;
  return std::nullopt;
}

void set_setting_number(const SettingInfo& i, Settings& s, double value) {
  if (i.real) s.*i.real = value;
  else if (i.integer) s.*i.integer = static_cast<int>(value);
  else if (i.boolean) s.*i.boolean = value != 0;
  else if (i.diagnostic_real) s.diagnostics.*i.diagnostic_real = value;
  else if (i.diagnostic_integer) s.diagnostics.*i.diagnostic_integer = static_cast<int>(value);
  else if (i.diagnostic_boolean) s.diagnostics.*i.diagnostic_boolean = value != 0;
  else throw std::logic_error("set_setting_number: " + i.group + "." + i.name + " holds no number");
}

void validate_settings(const Settings& s) {
  for (const SettingInfo& i : settings_table()) {
    if (i.group != "settings" && i.group != "diagnostics") continue;
    if (const std::optional<double> v = setting_number(i, s); v && !in_range(i, *v)) out_of_range(i, number_text(*v));
    if (i.type == SettingType::Vector2 && !(in_range(i, s.gravity.x()) && in_range(i, s.gravity.y())))
      out_of_range(i, "[" + number_text(s.gravity.x()) + ", " + number_text(s.gravity.y()) + "]");
  }
  if (s.linear_solver == LinearSolverKind::CholmodSupernodal && !cholmod_available())
    throw InputError("settings.linear_solver is cholmod, but this libdda was built without CHOLMOD (use auto or ldlt)");
}

}  // namespace dda
