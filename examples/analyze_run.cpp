// Micro-mechanics of a saved biaxial run (a folder written by biaxial_sand):
//   analyze_run RUN_DIR [--json OUT]
// prints the macro angles, packing / fabric / coordination / Voronoi porosity / rotation after
// consolidation, at the peak and at residual, the shear band over the post-peak window, and
// the paper's force balance.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "dda/analysis/analysis.h"
#include "dda/run_output.h"

using namespace dda::analysis;
namespace po = boost::program_options;

namespace {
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
  const auto rot = rotation_increments(reference.snapshot, s);
  const RotationStatistics rs = rotation_statistics(rot);
  std::printf("\n%s (step %ld, eps1 = %.3f %%, q = %.1f kPa)\n", label, f.step, 100 * f.eps1, f.q / 1e3);
  std::printf("  packing: %.0f %% triangular, %.0f %% square, %.0f %% other (of %zu classified); mean gap between centre lines %.1f deg, mean angle to the loading axis %.1f deg\n",
              100 * pack.fraction_triangular, 100 * pack.fraction_square, 100 * pack.fraction_other,
              pack.triangular + pack.square + pack.other, deg(pack.mean_median_gap), deg(pack.mean_axis_half_angle));
  std::printf("  fabric: anisotropy %.3f, major direction %.1f deg; coordination z %.2f (%.2f without %zu rattlers)\n",
              fab.anisotropy, deg(fab.major_direction), z.z, z.z_no_rattlers, z.rattlers);
  std::printf("  Voronoi porosity %.4f (void ratio %.4f); rotation since consolidation: mean |theta| %.2f deg, max %.2f deg\n",
              vp.global_porosity, vp.global_void_ratio, deg(rs.mean_abs), deg(std::max(std::abs(rs.min), std::abs(rs.max))));
  return {{"step", f.step}, {"eps1", f.eps1}, {"q_Pa", f.q},
          {"fraction_triangular", pack.fraction_triangular}, {"fraction_square", pack.fraction_square},
          {"mean_gap_deg", deg(pack.mean_median_gap)}, {"mean_axis_angle_deg", deg(pack.mean_axis_half_angle)},
          {"fabric_anisotropy", fab.anisotropy}, {"coordination", z.z}, {"coordination_no_rattlers", z.z_no_rattlers},
          {"voronoi_porosity", vp.global_porosity}, {"void_ratio", vp.global_void_ratio},
          {"mean_abs_rotation_deg", deg(rs.mean_abs)}};
}
}  // namespace

int main(int argc, char** argv) {
  std::string run, json_out;
  po::options_description opt(
      "usage: analyze_run RUN_DIR [--json OUT]\n"
      "  the micro-mechanics of a run folder written by biaxial_sand (history.csv, frames/)");
  opt.add_options()("help,h", "show this help")("run", po::value(&run), "the run folder (RUN_DIR, positional)")(
      "json", po::value(&json_out), "write the figures as JSON to this file (default RUN_DIR/analysis.json)");
  po::positional_options_description positional;
  positional.add("run", 1);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(opt).positional(positional).run(), vm);
    if (vm.count("help")) {
      std::cout << opt << "\n";
      return 0;
    }
    po::notify(vm);
    if (run.empty()) throw po::error("no RUN_DIR given");
  } catch (const po::error& e) {
    std::fprintf(stderr, "analyze_run: %s\n%s", e.what(), (std::ostringstream() << opt << "\n").str().c_str());
    return 2;
  }
  if (json_out.empty()) json_out = run + "/analysis.json";
  try {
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
    const double phi = friction_angle(s1[peak], s3[peak]);
    // Dilatancy: eps_v-eps1 slope over the 1 % of axial strain after the peak (same segment).
    std::vector<double> fe1, fev;
    for (size_t k = peak; k < h.rows() && seg[k] == seg[peak] && e1[k] <= e1[peak] + 0.01; ++k) {
      fe1.push_back(e1[k]);
      fev.push_back(ev[k]);
    }
    const DilatancyFit dil = fev.size() >= 3 ? dilatancy_fit(fe1, fev) : DilatancyFit{};
    std::printf("run %s: %zu steps, shear from step %.0f\n", run.c_str(), h.rows(), step[first]);
    std::printf("peak q %.1f kPa at eps1 %.3f %%: friction angle %.2f deg; dilatancy angle after the peak %.2f deg (slope d eps_v/d eps1 = %.3f over %zu samples)\n",
                q[peak] / 1e3, 100 * e1[peak], deg(phi), deg(dil.angle), dil.slope, dil.samples);
    const RoweCheck rowe = rowe_check(s1[peak], s3[peak], dil.slope, 25 * 3.14159265358979323846 / 180);
    std::printf("Rowe: R = %.3f, D = %.3f, K = %.3f, phi_f = %.2f deg (inter-particle 25 deg: %s)\n", rowe.stress_ratio,
                rowe.dilatancy_ratio, rowe.k_ratio, deg(rowe.phi_f), rowe.above_phi_mu ? "at or above" : "below");

    std::vector<Frame> frames;
    for (const std::string& p : list_frames(run)) frames.push_back(read_frame(p));
    if (frames.size() < 2) throw std::invalid_argument(run + ": needs at least two frames");
    const size_t fc = nearest_frame(frames, static_cast<long>(step[first]) - 1);
    const size_t fp = nearest_frame(frames, static_cast<long>(step[peak]));
    const size_t fr = frames.size() - 1;
    nlohmann::json out;
    out["peak"] = {{"q_Pa", q[peak]}, {"eps1", e1[peak]}, {"phi_deg", deg(phi)}, {"psi_deg", deg(dil.angle)}};
    out["consolidated"] = state_report("After consolidation", frames[fc], frames[fc]);
    out["at_peak"] = state_report("At the peak (nearest frame)", frames[fp], frames[fc]);
    out["residual"] = state_report("At residual (last frame)", frames[fr], frames[fc]);

    // Shear band over the post-peak window: from the peak frame to the last frame.
    const LocalStrain ls = local_strain(frames[fp].snapshot, frames[fr].snapshot);
    const auto drot = rotation_increments(frames[fp].snapshot, frames[fr].snapshot);
    const auto field = band_indicator(ls, drot, 0.0);
    const ShearBandResult band = detect_shear_bands(frames[fr].snapshot.centroid, field);
    const BandTheory th = band_theory_angles(phi, dil.angle);
    if (!band.bands.empty()) {
      const ShearBand& b = band.bands[0];
      std::printf("\nshear band (steps %ld-%ld): %.1f deg from +x, inclination to the horizontal %.1f deg (std error %.1f deg), thickness %.1f mm, elongation %.2f\n",
                  frames[fp].step, frames[fr].step, deg(b.angle), deg(inclination_to_minor_axis(b.angle)),
                  deg(b.angle_std_error), 1e3 * b.thickness, b.elongation);
      std::printf("  significance: R2 %.3f against a shuffled field's 99 %% quantile %.3f, p %.3f: %s\n", band.statistic,
                  band.null_q99, band.p_value, band.significant ? "a band" : band.reason.c_str());
      out["shear_band"] = {{"angle_deg", deg(b.angle)}, {"inclination_deg", deg(inclination_to_minor_axis(b.angle))},
                           {"std_error_deg", deg(b.angle_std_error)}, {"thickness_m", b.thickness}, {"elongation", b.elongation},
                           {"significant", band.significant}, {"p_value", band.p_value}, {"reason", band.reason}};
    } else {
      std::printf("\nshear band: none detected over steps %ld-%ld\n", frames[fp].step, frames[fr].step);
    }
    std::printf("  theory: 45 + phi/2 = %.1f deg, 45 + psi/2 = %.1f deg, Arthur 45 + (phi + psi)/4 = %.1f deg; paper: 52 deg\n",
                deg(th.mohr_coulomb), deg(th.roscoe), deg(th.arthur));
    out["band_theory_deg"] = {{"mohr_coulomb", deg(th.mohr_coulomb)}, {"roscoe", deg(th.roscoe)}, {"arthur", deg(th.arthur)}};

    std::printf("\nthe paper's force balance (particle 3 of its Figure 6):\n");
    for (const ForceBalanceRow& r : paper_force_balance_table())
      std::printf("  %-48s alpha %4.1f deg phi %4.1f deg: %7.3f (paper %.3f; %s)\n", r.label, deg(r.alpha), deg(r.phi), r.value,
                  r.paper_value, r.closed_form);
    dda::write_file_atomic(json_out, out.dump(2) + "\n");  // a failed write is an error naming the file
    std::printf("\nwritten %s\n", json_out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "analyze_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
