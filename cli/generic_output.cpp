// SPDX-License-Identifier: MIT
#include "generic_output.h"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace dda::cli {

std::vector<int> reaction_blocks(const World& world) {
  const Blocks& b = world.blocks();
  std::vector<int> out;
  for (int i = 0; i < b.count(); ++i)
    if (b.model[i] == BlockModel::Fixed || b.prescribed[i] != 0) out.push_back(i);
  return out;
}

double kinetic_energy(const World& world) {
  const Blocks& b = world.blocks();
  const auto& materials = world.scene().materials;
  double e = 0;
  for (int i = 0; i < b.count(); ++i) {
    if (b.model[i] == BlockModel::Fixed) continue;
    const double rho = materials[b.material[i]].density;
    const Vec6& v = b.velocity[i];
    e += 0.5 * rho * b.initial_area[i] * (v[0] * v[0] + v[1] * v[1]) + 0.5 * rho * (b.sxx[i] + b.syy[i]) * v[2] * v[2];
  }
  return e;
}

std::vector<double> contact_moments(const World& world, const std::vector<int>& blocks) {
  const Blocks& b = world.blocks();
  std::vector<double> by_block(b.count(), 0.0);
  for (const Contact& c : world.contacts()) {
    if (c.state == ContactState::Open) continue;
    // The force on a, as the resultant contact_force sums it, and -f on b, both acting at a's
    // contact vertex where it is at the end of the step (c.point is where the step began: on a
    // block sliding 1.8 mm a step that shifts the lever by as much).
    const Vec2 f = contact_force_on_a(c);
    const Vec2 p = b.vertex(c.a, c.va);
    auto moment = [&](int i, const Vec2& force) {
      const Vec2 r = p - b.centroid[i];
      by_block[i] += r.x() * force.y() - r.y() * force.x();
    };
    moment(c.a, f);
    moment(c.b, -f);
  }
  std::vector<double> out;
  for (int k : blocks) out.push_back(by_block[k]);
  return out;
}

std::string history_header(const std::vector<int>& reactions) {
  std::string h =
      "step,time_s,dt_s,attempts,open_close_iterations,converged,friction_solves,friction_settled,contacts,open,"
      "sliding,locked,max_penetration_m,penalty,kinetic_energy_J_per_m";
  for (int k : reactions) {
    const std::string b = ",block" + std::to_string(k);
    h += b + "_fx_N_per_m" + b + "_fy_N_per_m" + b + "_moment_N";
  }
  return h + "\n";
}

std::string history_row(const World& world, const StepReport& r, const std::vector<int>& reactions) {
  char buf[512];
  // step: the steps completed, so that a row and frame_NNNNNN of the same number are one state.
  std::snprintf(buf, sizeof buf, "%ld,%.17g,%.17g,%d,%d,%d,%d,%d,%d,%d,%d,%d,%.9g,%.9g,%.9g", r.step + 1, r.time, r.dt,
                r.attempts, r.open_close_iterations, r.converged ? 1 : 0, r.friction_solves, r.friction_settled ? 1 : 0,
                r.contacts, r.open, r.sliding, r.locked, r.max_penetration, r.penalty, kinetic_energy(world));
  std::string row = buf;
  const std::vector<double> moments = contact_moments(world, reactions);
  for (size_t k = 0; k < reactions.size(); ++k) {
    const Vec2& f = world.blocks().contact_force[reactions[k]];
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", f.x(), f.y(), moments[k]);
    row += buf;
  }
  return row + "\n";
}

std::string frame_json(const World& world) {
  using nlohmann::json;
  const Blocks& b = world.blocks();
  std::vector<double> centroid, velocity, angular, stress, strain_rate;
  std::vector<int> model, prescribed;
  for (int i = 0; i < b.count(); ++i) {
    prescribed.push_back(b.prescribed[i]);
    centroid.insert(centroid.end(), {b.centroid[i].x(), b.centroid[i].y()});
    velocity.insert(velocity.end(), {b.velocity[i][0], b.velocity[i][1]});
    angular.push_back(b.velocity[i][2]);
    stress.insert(stress.end(), {b.stress[i][0], b.stress[i][1], b.stress[i][2]});
    strain_rate.insert(strain_rate.end(), {b.velocity[i][3], b.velocity[i][4], b.velocity[i][5]});
    model.push_back(static_cast<int>(b.model[i]));
  }
  std::vector<int> ca, cb, state;
  std::vector<double> fn, fs, point, normal;
  for (const Contact& c : world.contacts()) {
    ca.push_back(c.a);
    cb.push_back(c.b);
    state.push_back(static_cast<int>(c.state));
    fn.push_back(c.normal_force);
    fs.push_back(c.shear_force);
    point.insert(point.end(), {c.point.x(), c.point.y()});
    normal.insert(normal.end(), {c.normal.x(), c.normal.y()});
  }
  json j;
  j["step"] = world.step_count();
  j["time_s"] = world.time();
  j["blocks"] = {{"vertex_begin", b.vertex_begin}, {"xy", b.xy}, {"centroid", centroid}, {"velocity", velocity},
                 {"angular_velocity_rad_s", angular}, {"rotation_rad", b.rotation_rad}, {"stress", stress},
                 {"strain_rate", strain_rate}, {"model", model}, {"prescribed", prescribed},
                 {"material", b.material}};
  j["contacts"] = {{"a", ca}, {"b", cb}, {"state", state}, {"normal_force", fn}, {"shear_force", fs},
                   {"point", point}, {"normal", normal}};
  return j.dump();
}

std::string summary_json(const World& world, const RunTally& t) {
  using nlohmann::json;
  int open = 0, sliding = 0, locked = 0;
  for (const Contact& c : world.contacts()) {
    open += c.state == ContactState::Open;
    sliding += c.state == ContactState::Sliding;
    locked += c.state == ContactState::Locked;
  }
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(world.state_hash()));
  std::vector<std::string> warnings;
  if (t.unconverged_steps > 0)
    warnings.push_back(std::to_string(t.unconverged_steps) +
                       " steps were accepted with the open-close iteration unsettled at the smallest time step");
  if (t.friction_unsettled_steps > 0)
    warnings.push_back(std::to_string(t.friction_unsettled_steps) +
                       " steps ended with the sliding contacts' friction unsettled (Settings::friction_settle_limit)");
  json j;
  j["scene_file"] = t.scene_file;
  j["stop"] = t.stop;
  j["blocks"] = world.blocks().count();
  j["steps"] = t.steps;
  j["simulated_time_s"] = world.time();
  j["set_time_step_s"] = world.set_time_step_value();
  j["steps_with_cuts"] = t.steps_with_cuts;
  j["unconverged_steps"] = t.unconverged_steps;
  j["friction_unsettled_steps"] = t.friction_unsettled_steps;
  j["kinetic_energy_J_per_m"] = kinetic_energy(world);
  j["contacts"] = {{"open", open}, {"sliding", sliding}, {"locked", locked}};
  j["state_hash"] = hash;
  j["wall_seconds"] = t.wall_seconds;
  j["warnings"] = warnings;
  return j.dump(2) + "\n";
}

}  // namespace dda::cli
