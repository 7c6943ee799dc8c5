// SPDX-License-Identifier: MIT
// `dda analyze RUN --out DIR` (and examples/analyze_run, the same code): the micro-mechanics of
// a run folder, written into DIR (never into the run folder unless DIR is in it).
//  - A biaxial run (`dda biaxial`): the macro angles; packing, fabric, coordination, Voronoi
//    porosity and rotation after consolidation, at the peak and at residual; the shear band over
//    the post-peak window; the paper's force balance. DIR/analysis.json.
//  - Any scene's run (`dda run`): for every frame, the coordination, fabric, Voronoi porosity
//    (cells clipped to the particles' convex hull) and the rotations since the first frame
//    (DIR/frames.csv), and the local strain from the first frame to the last. DIR/analysis.json.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "commands.h"
#include "dda/analysis/analysis.h"
#include "dda/run_output.h"
#include "options.h"

namespace po = boost::program_options;

namespace dda::cli {

namespace {
using namespace dda::analysis;
double deg(double rad) { return rad * 180.0 / 3.14159265358979323846; }

// The frame whose step is closest to `step`.
size_t nearest_frame(const std::vector<Frame>& frames, long step) {
  size_t best = 0;
  for (size_t k = 0; k < frames.size(); ++k)
    if (std::labs(frames[k].step - step) < std::labs(frames[best].step - step)) best = k;
  return best;
}

nlohmann::json state_report(const char* label, const Frame& f, const Frame& reference) {
  const Snapshot& s = f.snapshot;
  const PackingSummary pack = summarize(packing_angles(s));
  const auto branches = branch_vectors(s);
  const FabricTensor fab = fabric_tensor(branches);
  const Coordination z = coordination(s);
  const VoronoiPorosity vp = voronoi_porosity(s);
  const RotationStatistics rs = rotation_statistics(rotation_increments_rad(reference.snapshot, s));
  std::printf("\n%s (step %ld, eps1 = %.3f %%, q = %.1f kPa)\n", label, f.step, 100 * f.eps1, f.q / 1e3);
  std::printf("  packing: %.0f %% triangular, %.0f %% square, %.0f %% other (of %zu classified); mean gap between centre lines %.1f deg, mean angle to the loading axis %.1f deg\n",
              100 * pack.fraction_triangular, 100 * pack.fraction_square, 100 * pack.fraction_other,
              pack.triangular + pack.square + pack.other, deg(pack.mean_median_gap_rad), deg(pack.mean_axis_half_angle_rad));
  std::printf("  fabric: anisotropy %.3f, major direction %.1f deg; coordination z %.2f (%.2f without %zu rattlers)\n",
              fab.anisotropy, deg(fab.major_direction_rad), z.z, z.z_no_rattlers, z.rattlers);
  std::printf("  Voronoi porosity %.4f (void ratio %.4f); rotation since consolidation: mean |theta| %.2f deg, max %.2f deg\n",
              vp.global_porosity, vp.global_void_ratio, deg(rs.mean_abs_rad), deg(std::max(std::abs(rs.min_rad), std::abs(rs.max_rad))));
  return {{"step", f.step}, {"eps1", f.eps1}, {"q_Pa", f.q},
          {"fraction_triangular", pack.fraction_triangular}, {"fraction_square", pack.fraction_square},
          {"mean_gap_deg", deg(pack.mean_median_gap_rad)}, {"mean_axis_angle_deg", deg(pack.mean_axis_half_angle_rad)},
          {"fabric_anisotropy", fab.anisotropy}, {"coordination", z.z}, {"coordination_no_rattlers", z.z_no_rattlers},
          {"voronoi_porosity", vp.global_porosity}, {"void_ratio", vp.global_void_ratio},
          {"mean_abs_rotation_deg", deg(rs.mean_abs_rad)}};
}

// The report of any scene's run: every frame's packing figures against the first frame.
nlohmann::json scene_report(const std::vector<Frame>& frames, const std::filesystem::path& dir) {
  const Frame& first = frames.front();
  std::string csv = "step,time_s,particles,walls,contacts_closed,coordination,coordination_no_rattlers,rattlers,"
                    "fabric_anisotropy,fabric_major_direction_deg,voronoi_porosity,hull_area_m2,mean_abs_rotation_deg,"
                    "max_abs_rotation_deg\n";
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%8s %12s %9s %8s %9s %10s %12s\n", "step", "time (s)", "particles", "z", "fabric a", "porosity",
              "mean |dtheta|");
  for (const Frame& f : frames) {
    const Snapshot& s = f.snapshot;
    if (s.particle_count() != first.snapshot.particle_count())
      throw std::invalid_argument("frame at step " + std::to_string(f.step) + " has " + std::to_string(s.particle_count()) +
                                  " particles, the first " + std::to_string(first.snapshot.particle_count()));
    const Coordination z = coordination(s);
    const FabricTensor fab = fabric_tensor(branch_vectors(s));
    VoronoiOptions hull;
    hull.domain = convex_hull_domain(s);
    const VoronoiPorosity vp = voronoi_porosity(s, hull);
    const RotationStatistics rs = rotation_statistics(rotation_increments_rad(first.snapshot, s));
    size_t closed = 0;
    for (const analysis::Contact& c : s.contacts) closed += c.state != 0 && c.normal_force > 0;
    char line[512];
    std::snprintf(line, sizeof line, "%ld,%.17g,%zu,%d,%zu,%.9g,%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", f.step, f.time,
                  s.particle_count(), s.wall_count, closed, z.z, z.z_no_rattlers, z.rattlers, fab.anisotropy,
                  deg(fab.major_direction_rad), vp.global_porosity, vp.box_area, deg(rs.mean_abs_rad),
                  deg(std::max(std::abs(rs.min_rad), std::abs(rs.max_rad))));
    csv += line;
    std::printf("%8ld %12.6g %9zu %8.3f %9.3f %10.4f %9.3f deg\n", f.step, f.time, s.particle_count(), z.z, fab.anisotropy,
                vp.global_porosity, deg(rs.mean_abs_rad));
    rows.push_back({{"step", f.step}, {"time_s", f.time}, {"coordination", z.z}, {"fabric_anisotropy", fab.anisotropy},
                    {"voronoi_porosity", vp.global_porosity}, {"mean_abs_rotation_deg", deg(rs.mean_abs_rad)}});
  }
  dda::write_file_atomic((dir / "frames.csv").string(), csv);
  nlohmann::json out;
  out["kind"] = "scene";
  out["particles"] = first.snapshot.particle_count();
  out["walls"] = first.snapshot.wall_count;
  out["wall_blocks"] = first.wall_block;
  out["frames"] = rows;
  if (frames.size() >= 2) {
    const LocalStrain ls = local_strain(first.snapshot, frames.back().snapshot);
    double largest = 0, mean = 0;
    size_t valid = 0;
    for (size_t i = 0; i < ls.valid.size(); ++i)
      if (ls.valid[i]) largest = std::max(largest, ls.deviatoric[i]), mean += ls.deviatoric[i], ++valid;
    if (valid > 0) mean /= static_cast<double>(valid);
    std::printf("local strain, step %ld to %ld: deviatoric eps_1 - eps_2 mean %.4g, largest %.4g (%zu of %zu particles)\n",
                first.step, frames.back().step, mean, largest, valid, ls.valid.size());
    out["local_strain"] = {{"from_step", first.step}, {"to_step", frames.back().step}, {"mean_deviatoric", mean},
                           {"largest_deviatoric", largest}, {"particles", valid}};
  }
  return out;
}

// The report of a biaxial run.
nlohmann::json biaxial_report(const std::string& run, const std::vector<Frame>& frames) {
  const History h = read_history(run + "/history.csv");
  const auto& seg = h.column("segment");
  const auto& q = h.column("q_Pa");
  const auto& s1 = h.column("sigma1_Pa");
  const auto& s3 = h.column("sigma3_Pa");
  const auto& e1 = h.column("eps1");
  const auto& ev = h.column("eps_v");
  const auto& step = h.column("step");
  size_t first = 0;
  while (first < h.rows() && seg[first] < 0) ++first;
  if (first == h.rows()) throw std::invalid_argument(run + ": the history has no shear part");
  size_t peak = first;
  for (size_t k = first; k < h.rows(); ++k) if (q[k] > q[peak]) peak = k;
  const double phi_rad = friction_angle_rad(s1[peak], s3[peak]);
  // Dilatancy: eps_v-eps1 slope over the 1 % of axial strain after the peak (same segment).
  std::vector<double> fe1, fev;
  for (size_t k = peak; k < h.rows() && seg[k] == seg[peak] && e1[k] <= e1[peak] + 0.01; ++k) {
    fe1.push_back(e1[k]);
    fev.push_back(ev[k]);
  }
  const DilatancyFit dil = fev.size() >= 3 ? dilatancy_fit(fe1, fev) : DilatancyFit{};
  std::printf("run %s: %zu steps, shear from step %.0f\n", run.c_str(), h.rows(), step[first]);
  std::printf("peak q %.1f kPa at eps1 %.3f %%: friction angle %.2f deg; dilatancy angle after the peak %.2f deg (slope d eps_v/d eps1 = %.3f over %zu samples)\n",
              q[peak] / 1e3, 100 * e1[peak], deg(phi_rad), deg(dil.angle_rad), dil.slope, dil.samples);
  const RoweCheck rowe = rowe_check(s1[peak], s3[peak], dil.slope, 25 * 3.14159265358979323846 / 180);
  std::printf("Rowe: R = %.3f, D = %.3f, K = %.3f, phi_f = %.2f deg (inter-particle 25 deg: %s)\n", rowe.stress_ratio,
              rowe.dilatancy_ratio, rowe.k_ratio, deg(rowe.phi_f_rad), rowe.above_phi_mu ? "at or above" : "below");

  if (frames.size() < 2) throw std::invalid_argument(run + ": needs at least two frames");
  const size_t fc = nearest_frame(frames, static_cast<long>(step[first]) - 1);
  const size_t fp = nearest_frame(frames, static_cast<long>(step[peak]));
  const size_t fr = frames.size() - 1;
  nlohmann::json out;
  out["kind"] = "biaxial";
  out["peak"] = {{"q_Pa", q[peak]}, {"eps1", e1[peak]}, {"phi_deg", deg(phi_rad)}, {"psi_deg", deg(dil.angle_rad)}};
  out["consolidated"] = state_report("After consolidation", frames[fc], frames[fc]);
  out["at_peak"] = state_report("At the peak (nearest frame)", frames[fp], frames[fc]);
  out["residual"] = state_report("At residual (last frame)", frames[fr], frames[fc]);

  // Shear band over the post-peak window: from the peak frame to the last frame.
  const LocalStrain ls = local_strain(frames[fp].snapshot, frames[fr].snapshot);
  const auto drot_rad = rotation_increments_rad(frames[fp].snapshot, frames[fr].snapshot);
  const auto field = band_indicator(ls, drot_rad, 0.0);
  const ShearBandResult band = detect_shear_bands(frames[fr].snapshot.centroid, field);
  const BandTheory th = band_theory_angles(phi_rad, dil.angle_rad);
  if (!band.bands.empty()) {
    const ShearBand& b = band.bands[0];
    std::printf("\nshear band (steps %ld-%ld): %.1f deg from +x, inclination to the horizontal %.1f deg (std error %.1f deg), thickness %.1f mm, elongation %.2f\n",
                frames[fp].step, frames[fr].step, deg(b.angle_rad), deg(inclination_to_minor_axis_rad(b.angle_rad)),
                deg(b.angle_std_error_rad), 1e3 * b.thickness, b.elongation);
    std::printf("  significance: R2 %.3f against a shuffled field's 99 %% quantile %.3f, p %.3f: %s\n", band.statistic,
                band.null_q99, band.p_value, band.significant ? "a band" : band.reason.c_str());
    out["shear_band"] = {{"angle_deg", deg(b.angle_rad)}, {"inclination_deg", deg(inclination_to_minor_axis_rad(b.angle_rad))},
                         {"std_error_deg", deg(b.angle_std_error_rad)}, {"thickness_m", b.thickness}, {"elongation", b.elongation},
                         {"significant", band.significant}, {"p_value", band.p_value}, {"reason", band.reason}};
  } else {
    std::printf("\nshear band: none detected over steps %ld-%ld\n", frames[fp].step, frames[fr].step);
  }
  std::printf("  theory: 45 + phi/2 = %.1f deg, 45 + psi/2 = %.1f deg, Arthur 45 + (phi + psi)/4 = %.1f deg; paper: 52 deg\n",
              deg(th.mohr_coulomb_rad), deg(th.roscoe_rad), deg(th.arthur_rad));
  out["band_theory_deg"] = {{"mohr_coulomb", deg(th.mohr_coulomb_rad)}, {"roscoe", deg(th.roscoe_rad)}, {"arthur", deg(th.arthur_rad)}};

  std::printf("\nthe paper's force balance (particle 3 of its Figure 6):\n");
  for (const ForceBalanceRow& r : paper_force_balance_table())
    std::printf("  %-48s alpha %4.1f deg phi %4.1f deg: %7.3f (paper %.3f; %s)\n", r.label, deg(r.alpha_rad), deg(r.phi_rad), r.value,
                r.paper_value, r.closed_form);
  return out;
}
}  // namespace

using analysis::Frame;

int analyze_command(const std::vector<std::string>& args, const Program& program) {
  namespace fs = std::filesystem;
  const std::string me = program.name;
  std::string run, out_dir;
  po::options_description opt("usage: " + me + " RUN --out DIR\n"
                              "  the micro-mechanics of a run folder (dda biaxial's or dda run's), written into DIR");
  opt.add_options()("help,h", "show this help")("run", po::value(&run), "the run folder (RUN, positional)")(
      "out,o", po::value(&out_dir), "the folder to write analysis.json (and, for a scene's run, frames.csv) into; "
      "created if missing. Required: the run folder is never written unless DIR is in it");
  po::positional_options_description positional;
  positional.add("run", 1);
  try {
    po::variables_map vm;
    if (!parse_options(args, opt, positional, vm)) return 0;
    if (run.empty()) throw po::error("no RUN given");
    if (out_dir.empty()) throw po::error("--out DIR is required (the folder the results go into)");
  } catch (const po::error& e) {
    std::fprintf(stderr, "%s: %s\n%s", me.c_str(), e.what(), (std::ostringstream() << opt << "\n").str().c_str());
    return 2;
  }
  try {
    std::vector<Frame> frames;
    for (const std::string& p : analysis::list_frames(run)) frames.push_back(analysis::read_frame(p));
    if (frames.empty()) throw std::invalid_argument(run + ": no frames in frames/");
    fs::create_directories(out_dir);
    const nlohmann::json out = frames.front().biaxial ? biaxial_report(run, frames) : scene_report(frames, out_dir);
    const std::string json_out = (fs::path(out_dir) / "analysis.json").string();
    dda::write_file_atomic(json_out, out.dump(2) + "\n");  // a failed write is an error naming the file
    std::printf("\nwritten %s\n", json_out.c_str());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", me.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", me.c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace dda::cli
