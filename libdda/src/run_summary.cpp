// SPDX-License-Identifier: MIT
// summary.json of a biaxial run: one writer for the C++ example and the Python package.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dda/solver.h"
#include "dda/run_output.h"

namespace dda {

namespace {

using nlohmann::json;

// |S/S0 - 1| of a grain above which the summary warns that the strains are not small (-).
constexpr double kLargeGrainAreaChange = 0.05;

// NaN (not defined for this run, e.g. the elastic strain of rigid grains) as null.
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json peak_json(const BiaxialPeak& p) {
  return {{"step", p.step},
          {"q_Pa", number(p.q)},
          {"eps1", number(p.eps1)},
          {"phi_deg", number(p.phi_deg)},
          {"eps_v", number(p.eps_v)},
          {"bottom_over_top", number(p.bottom_over_top)},
          {"dilatancy_onset_fraction", number(p.dilatancy_onset_fraction)},
          {"dilatancy_onset_eps1", number(p.dilatancy_onset_eps1)}};
}

}  // namespace

std::vector<PaperRow> paper_comparison(const BiaxialSummary& s) {
  return {
      {"first peak friction angle (deg)", 46, s.first_peak.phi_deg},
      {"largest peak friction angle (deg)", 46, s.largest_peak.phi_deg},
      {"residual / first peak strength", 0.466, s.residual_over_first_peak},
      {"residual / largest peak strength", 0.466, s.residual_over_peak},
      {"porosity after consolidation", 0.19, s.porosity_consolidated},
      {"porosity at residual", 0.38, s.porosity_final},
      {"dilatancy onset (fraction of first peak q)", 0.5, s.first_peak.dilatancy_onset_fraction},
      {"dilatancy onset (fraction of largest peak q)", 0.5, s.largest_peak.dilatancy_onset_fraction},
      {"volume strain at first peak", -0.02, s.first_peak.eps_v},
      {"volume strain at largest peak", -0.02, s.largest_peak.eps_v},
      {"largest dilation", -0.12, s.largest_dilation},
      {"elastic strain, consolidation to largest peak", 0.001, s.elastic_axial_strain_to_peak},
  };
}

std::string summary_json(const BiaxialTest& test, const BiaxialSummary& s, const RunRecord& record) {
  const BiaxialConfig& run = test.config();
  const Settings& settings = test.world().settings();
  json j;
  j["particles"] = test.particles();
  // What sets the run's path beyond the specimen.
  j["run_settings"] = {{"sigma3_Pa", run.sigma3},
                       {"consolidation_stress_Pa", run.consolidation_stress},
                       {"strain_per_step", run.strain_per_step},
                       {"particle_friction_deg", run.particle_friction_deg},
                       {"plate_friction_deg", run.plate_friction_deg},
                       {"plate_density_kg_m3", run.plate_density > 0 ? run.plate_density : run.particle.density},
                       {"consolidation_velocity_ratio", run.consolidation_velocity_ratio},
                       {"loading_velocity_ratio", run.loading_velocity_ratio},
                       {"time_step_hold_iterations", settings.time_step_hold_iterations},
                       {"prediction_iterations", settings.prediction_iterations},
                       {"threads", settings.threads},
                       {"friction_settle_limit", settings.friction_settle_limit},
                       {"friction_settle_tolerance", settings.friction_settle_tolerance},
                       {"blas", blas_description()},
                       {"perturbation", {{"position_m", run.perturbation.position},
                                         {"rotation_rad", run.perturbation.rotation_rad},
                                         {"seed", run.perturbation.seed}}}};
  j["steps"] = s.steps;
  // The time the steps covered and the dt set (s): with adapt_time_step off, steps cut when the
  // open-close loop did not settle run at a smaller dt until it has grown back.
  j["simulated_time_s"] = test.world().time();
  j["set_time_step_s"] = test.world().set_time_step_value();
  j["consolidation_steps"] = record.consolidation_steps;
  j["wall_seconds"] = record.wall_seconds;
  const StageTimes& t = test.stage_seconds();
  j["stage_seconds"] = {{"broad_phase", t.broad_phase}, {"contact_detect", t.contact_detect}, {"pattern", t.pattern},
                        {"assemble_block", t.assemble_block}, {"assemble_contact", t.assemble_contact},
                        {"factorize", t.factorize}, {"solve", t.solve}, {"open_close", t.open_close},
                        {"update", t.update}};
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(test.world().state_hash()));
  j["state_hash"] = hash;
  j["steps_with_cuts"] = s.cut_steps;
  j["unconverged_steps"] = s.unconverged_steps;
  j["friction_unsettled_steps"] = s.friction_unsettled_steps;
  j["friction_solves"] = s.friction_solves;
  BiaxialSample consolidated;
  for (const BiaxialSample& x : test.history())
    if (x.segment < 0) consolidated = x;
  j["consolidated"] = {{"sigma1_Pa", consolidated.sigma1}, {"sigma3_Pa", consolidated.sigma3},
                       {"porosity", s.porosity_consolidated}, {"void_ratio", s.void_ratio_consolidated},
                       {"width_m", consolidated.width}, {"height_m", consolidated.height}};
  if (const auto& p = test.consolidated_packing()) {
    j["consolidated"]["packing"] = {
        {"grains", p->grains}, {"interior_grains", p->interior_grains},
        {"contacts", p->contacts}, {"open", p->open}, {"sliding", p->sliding}, {"locked", p->locked},
        {"grain_grain", {{"open", p->gg_open}, {"sliding", p->gg_sliding}, {"locked", p->gg_locked}}},
        {"grain_plate", {{"open", p->gp_open}, {"sliding", p->gp_sliding}, {"locked", p->gp_locked}}},
        {"coordination_all", p->coordination_all}, {"coordination_interior", p->coordination_interior},
        {"plate_coordination", p->plate_coordination}, {"rattlers", p->rattlers},
        {"lattice_bonds", p->lattice_bonds}, {"lattice_bonds_closed", p->lattice_bonds_closed},
        {"open_bond_gap_max_m", number(p->open_bond_gap_max)},
        {"box_porosity", p->box_porosity}, {"lattice_porosity", number(p->lattice_porosity)}};
  } else {
    j["consolidated"]["packing"] = nullptr;  // a run resumed from a checkpoint that predates it
  }
  if (!run.specimen) {
    const SpecimenLayout l = resolved_layout(run.layout);
    const double spacing = l.spacing > 0 ? l.spacing : l.diameter;
    j["run_settings"]["layout"] = {{"closed_lattice", l.closed_lattice}, {"spacing_m", spacing},
                                   {"row_pitch_m", l.row_pitch > 0 ? l.row_pitch : spacing * std::sqrt(3.0) / 2}, {"diameter_m", l.diameter}, {"order", l.order},
                                   {"rows", l.rows}, {"long_row", l.long_row}};
  }
  j["first_peak"] = peak_json(s.first_peak);
  j["peak"] = peak_json(s.largest_peak);  // the largest peak
  j["first_collapse"] = {{"step", s.first_collapse_step}, {"eps1", s.first_collapse_step >= 0 ? json(s.first_collapse_eps1) : json(nullptr)},
                         {"collapses", s.collapses}};
  j["residual"] = {{"q_Pa", s.residual_q},           {"over_peak", s.residual_over_peak},
                   {"over_first_peak", s.residual_over_first_peak}, {"phi_deg", s.phi_residual_deg},
                   {"porosity", s.porosity_final},   {"void_ratio", s.void_ratio_final}};
  j["largest_dilation"] = s.largest_dilation;
  j["dilatancy_onset_fraction_of_peak"] = s.dilatancy_onset_fraction;
  j["elastic_axial_strain_to_peak"] = number(s.elastic_axial_strain_to_peak);
  j["sigma3_servo"] = {{"largest_deviation", s.sigma3_largest_deviation}, {"rms_deviation", s.sigma3_rms_deviation}};
  json loops = json::array();
  for (const BiaxialLoop& l : s.loops)
    loops.push_back({{"unload_start_eps1", l.unload_start_strain},
                     {"unload_end_eps1", l.unload_end_strain},
                     {"recovered_strain", l.recovered_strain},
                     {"area_Pa", l.area},
                     {"steps_above_sigma3", l.steps_above_sigma3},
                     {"linearity_above_sigma3", number(l.linearity_above_sigma3)},
                     {"sliding_share_above_sigma3", number(l.sliding_share_above_sigma3)},
                     {"sliding_share_below_sigma3", number(l.sliding_share_below_sigma3)},
                     {"elastic_above_sigma3", l.elastic_above_sigma3}});
  j["loops"] = loops;
  std::vector<std::string> warnings = test.warnings();
  warnings.insert(warnings.end(), s.warnings.begin(), s.warnings.end());
  // DDA's first-order displacement function models small strains: a grain whose area moved far
  // from its initial one (S/S0, a soft grain under the confining stress) makes every figure
  // above doubtful, and the run says so.
  const Blocks& b = test.world().blocks();
  double area_change = 0;
  int changed = -1;
  for (int i = 0; i < test.particles(); ++i)
    if (const double c = std::abs(b.area[i] / b.initial_area[i] - 1); c > area_change) area_change = c, changed = i;
  j["largest_grain_area_change"] = area_change;
  if (area_change > kLargeGrainAreaChange) {
    char w[320];
    std::snprintf(w, sizeof w,
                  "at the end grain %d's area is %.3g of its initial area (|S/S0 - 1| = %.3g > %.2g): beyond the small "
                  "strains DDA's linear displacement function models; stiffer grains (a higher Young's modulus) or a "
                  "lower stress", changed, b.area[changed] / b.initial_area[changed], area_change, kLargeGrainAreaChange);
    warnings.push_back(w);
  }
  j["warnings"] = warnings;
  json rows = json::array();
  for (const PaperRow& r : paper_comparison(s))
    rows.push_back({{"quantity", r.quantity}, {"paper", r.paper}, {"model", number(r.model)}});
  j["vs_paper"] = rows;
  return j.dump(2) + "\n";
}

}  // namespace dda
