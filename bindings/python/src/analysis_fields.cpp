// SPDX-License-Identifier: MIT
// dda._core.analysis, second part: local strain, shear bands, macro angles, the paper's force
// balance and the run folder reader (dda/analysis/*.h). Called by init_analysis.
#include <numbers>

#include "analysis_arrays.h"

using namespace dda_py;
using namespace dda_py::analysis_arrays;

namespace dda_py {

void init_analysis_fields(py::module_& m) {
  // Local strain --------------------------------------------------------------------------
  py::class_<an::LocalStrainOptions>(m, "LocalStrainOptions", "LocalStrainOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::LocalStrainOptions{}, kw, "LocalStrainOptions"); }))
      .def_readwrite("max_neighbour_distance", &an::LocalStrainOptions::max_neighbour_distance,
                     "ignore Delaunay neighbours farther than this (m); 0 = no limit");
  py::class_<an::LocalStrain>(m, "LocalStrain",
                              "Best-fit displacement gradient per particle over its Delaunay neighbours; tensor\n"
                              "strains extension positive, eps_v compression positive.")
      .def_property_readonly(
          "gradient",
          [](const py::object& s) {
            const auto& g = self_as<an::LocalStrain>(s).gradient;
            return view<double>(s, g.data(), {static_cast<py::ssize_t>(g.size() / 4), 2, 2}, {4 * kD, 2 * kD, kD});
          },
          "(N, 2, 2) L = du/dx: [[L_xx, L_xy], [L_yx, L_yy]]")
      .def_property_readonly("eps_xx", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_xx); }, "(N,)")
      .def_property_readonly("eps_yy", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_yy); }, "(N,)")
      .def_property_readonly("eps_xy", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_xy); }, "(N,)")
      .def_property_readonly(
          "volumetric", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).volumetric); },
          "(N,) eps_v = -(eps_xx + eps_yy), compression positive")
      .def_property_readonly(
          "deviatoric", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).deviatoric); },
          "(N,) eps_d = eps_1 - eps_2 >= 0")
      .def_property_readonly(
          "spin_rad", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).spin_rad); },
          "(N,) omega (rad, CCW +)")
      .def_property_readonly(
          "principal_direction_rad",
          [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).principal_direction_rad); },
          "(N,) direction of the most extensional principal strain in [0, pi) (rad)")
      .def_property_readonly(
          "neighbour_count", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).neighbour_count); },
          "(N,) neighbours used")
      .def_property_readonly(
          "valid", [](const py::object& s) { return bool_view(s, self_as<an::LocalStrain>(s).valid); },
          "(N,) bool: L was determined (else the fields are NaN)");
  m.def(
      "local_strain",
      [](const ArrayLike& before, const ArrayLike& after, const an::LocalStrainOptions& o) {
        if (py::isinstance<an::Snapshot>(before) && py::isinstance<an::Snapshot>(after))
          return an::local_strain(before.cast<const an::Snapshot&>(), after.cast<const an::Snapshot&>(), o);
        if (py::isinstance<an::Snapshot>(before) || py::isinstance<an::Snapshot>(after))
          throw py::type_error("local_strain: pass two Snapshots or two (N, 2) position arrays");
        return an::local_strain(flat_points(before, "before"), flat_points(after, "after"), o);
      },
      py::arg("before"), py::arg("after"), py::arg_v("options", an::LocalStrainOptions{}, "LocalStrainOptions()"),
      "LocalStrain between two Snapshots (their centroids) or two (N, 2) position arrays (m), matched\n"
      "by index; neighbours from the Delaunay triangulation of `before`.");

  // Shear band ----------------------------------------------------------------------------
  m.def(
      "band_indicator",
      [](const an::LocalStrain& s, const OptionalArrayLike& rot, double w) {
        const std::vector<double> r =
            rot.is_none() ? std::vector<double>{} : vector_1d<double>(rot, "rotation_increments_rad");
        return copy1(an::band_indicator(s, r, w));
      },
      py::arg("strain"), py::arg("rotation_increments_rad") = py::none(), py::arg("rotation_weight_per_rad") = 0.0,
      "(N,) f_i = eps_d_i + w |d theta_i - median(d theta)| (NaN where invalid): d theta the (N,)\n"
      "rotation_increments_rad (rad; None: strain only), w = rotation_weight_per_rad (per rad).");
  py::enum_<an::ThresholdRule>(m, "ThresholdRule")
      .value("otsu", an::ThresholdRule::otsu, "Otsu's two-class split (parameter ignored)")
      .value("fraction_of_max", an::ThresholdRule::fraction_of_max, "f > parameter * max f")
      .value("quantile", an::ThresholdRule::quantile, "f > quantile(parameter)");
  py::class_<an::ShearBandOptions>(m, "ShearBandOptions", "ShearBandOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::ShearBandOptions{}, kw, "ShearBandOptions"); }))
      .def_readwrite("bands", &an::ShearBandOptions::bands, "1, or 2 for a conjugate pair")
      .def_readwrite("threshold_rule", &an::ShearBandOptions::threshold_rule, "ThresholdRule. Default otsu")
      .def_readwrite("threshold_parameter", &an::ShearBandOptions::threshold_parameter, "Default 0.5")
      .def_readwrite("angle_step_rad", &an::ShearBandOptions::angle_step_rad,
                     "Hough angle step (rad), in (0, 10 deg]. Default 0.5 deg = 0.008727 rad")
      .def_readwrite("window_width", &an::ShearBandOptions::window_width,
                     "strip and slice width W (m); 0 = 3 x median nearest-neighbour distance")
      .def_readwrite("min_separation_rad", &an::ShearBandOptions::min_separation_rad,
                     "smallest angle between conjugate bands (rad), in (0, pi/2). Default 20 deg = 0.3491 rad")
      .def_readwrite("permutations", &an::ShearBandOptions::permutations,
                     "shuffles of the field in the significance test; 0 skips it. Default 199")
      .def_readwrite("significance_level", &an::ShearBandOptions::significance_level,
                     "a band is significant at p <= this. Default 0.01")
      .def_readwrite("seed", &an::ShearBandOptions::seed, "seed of the shuffles (mt19937_64). Default 1")
      .def_readwrite("max_thickness_fraction", &an::ShearBandOptions::max_thickness_fraction,
                     "largest thickness / smaller side of the particles' bounding box still called a band. "
                     "Default 0.5");
  py::class_<an::ShearBand>(m, "ShearBand", "One detected band; angles from +x in [0, pi) (rad).")
      .def_readonly("angle_rad", &an::ShearBand::angle_rad, "centre-line direction (rad)")
      .def_readonly("cx", &an::ShearBand::cx, "a point of the centre line (m)")
      .def_readonly("cy", &an::ShearBand::cy, "(m)")
      .def_readonly("thickness", &an::ShearBand::thickness, "sqrt(12) * weighted std of the offsets (m)")
      .def_readonly("length", &an::ShearBand::length, "extent along the band (m)")
      .def_readonly("angle_std_error_rad", &an::ShearBand::angle_std_error_rad, "(rad); NaN if not estimated")
      .def_readonly("elongation", &an::ShearBand::elongation, "1 - l2/l1 in [0, 1]")
      .def_readonly("contrast", &an::ShearBand::contrast, "mean f of members / of non-selected")
      .def_readonly("weight_share", &an::ShearBand::weight_share, "members' share of the selected weight")
      .def_readonly("slices_used", &an::ShearBand::slices_used, "slices in the line fit (0: PCA fallback)")
      .def_readonly("explained_variance", &an::ShearBand::explained_variance,
                    "R^2 of inside |r| <= thickness/2 vs outside, in [0, 1]")
      .def_readonly("p_value", &an::ShearBand::p_value, "permutation p-value; NaN if not tested")
      .def_readonly("significant", &an::ShearBand::significant,
                    "p <= significance_level and thickness within max_thickness_fraction")
      .def_property_readonly(
          "members", [](const py::object& s) { return vec1(s, self_as<an::ShearBand>(s).members); },
          "particle indices (int32)")
      .def("__repr__", [](const an::ShearBand& b) {
        std::ostringstream o;
        o << "ShearBand(angle_rad=" << b.angle_rad << ", cx=" << b.cx << ", cy=" << b.cy << ", thickness=" << b.thickness
          << ", members=" << b.members.size() << ", p_value=" << b.p_value
          << ", significant=" << (b.significant ? "True" : "False") << ")";
        return o.str();
      });
  py::class_<an::ShearBandResult>(m, "ShearBandResult", "Threshold, selected particles and the bands found.")
      .def_readonly("threshold", &an::ShearBandResult::threshold)
      .def_property_readonly(
          "selected", [](const py::object& s) { return bool_view(s, self_as<an::ShearBandResult>(s).selected); },
          "(N,) bool: f_i > threshold")
      .def_readonly("bands", &an::ShearBandResult::bands,
                    "list of candidate ShearBand, strongest first (may be empty); a band if .significant")
      .def_readonly("significant", &an::ShearBandResult::significant, "at least one band is significant")
      .def_readonly("statistic", &an::ShearBandResult::statistic, "R^2 of bands[0] (NaN if none)")
      .def_readonly("p_value", &an::ShearBandResult::p_value, "p-value of bands[0] (NaN if none or not tested)")
      .def_readonly("null_median", &an::ShearBandResult::null_median, "median of the null R^2 (NaN if not tested)")
      .def_readonly("null_q95", &an::ShearBandResult::null_q95, "0.95 quantile of the null R^2")
      .def_readonly("null_q99", &an::ShearBandResult::null_q99, "0.99 quantile of the null R^2")
      .def_readonly("permutations", &an::ShearBandResult::permutations, "shuffles run")
      .def_readonly("specimen_size", &an::ShearBandResult::specimen_size,
                    "smaller side of the particles' bounding box (m)")
      .def_readonly("reason", &an::ShearBandResult::reason, "why there is no localisation; '' if significant");
  m.def(
      "detect_shear_bands",
      [](const ArrayLike& xy, const ArrayLike& field, const an::ShearBandOptions& o) {
        const std::vector<double> p = flat_points(xy, "xy");
        const std::vector<double> f = vector_1d<double>(field, "field");
        py::gil_scoped_release release;  // the permutation test runs (permutations + 1) detections
        return an::detect_shear_bands(p, f, o);
      },
      py::arg("xy"), py::arg("field"), py::arg_v("options", an::ShearBandOptions{}, "ShearBandOptions()"),
      "Candidate bands from (N, 2) positions (m) and an (N,) indicator field, each tested against\n"
      "the field shuffled among the particles (docs/shear_band.md); ValueError for mismatched sizes\n"
      "or options out of range.");
  py::class_<an::BandTheory>(m, "BandTheory", "Classical band inclinations to the minor principal direction (rad).")
      .def_readonly("mohr_coulomb_rad", &an::BandTheory::mohr_coulomb_rad, "pi/4 + phi/2 (rad; 45 deg + phi/2)")
      .def_readonly("roscoe_rad", &an::BandTheory::roscoe_rad, "pi/4 + psi/2 (rad; 45 deg + psi/2)")
      .def_readonly("arthur_rad", &an::BandTheory::arthur_rad, "pi/4 + (phi + psi)/4 (rad; 45 deg + (phi + psi)/4)");
  m.def("band_theory_angles", &an::band_theory_angles, py::arg("phi_rad"), py::arg("psi_rad"),
        "BandTheory from the friction and dilatancy angles phi_rad, psi_rad (rad).");
  m.def("inclination_to_minor_axis_rad", &an::inclination_to_minor_axis_rad, py::arg("theta_rad"),
        "min(theta, pi - theta) (rad) of a band angle theta_rad (rad): its acute inclination to the horizontal.");

  // Macro ---------------------------------------------------------------------------------
  m.def("friction_angle_rad", &an::friction_angle_rad, py::arg("sigma1"), py::arg("sigma3"),
        "Mobilised friction angle phi (rad): sin phi = (sigma1 - sigma3) / (sigma1 + sigma3); stresses in Pa,\n"
        "compression +.");
  m.def("friction_angle_from_deviator_rad", &an::friction_angle_from_deviator_rad, py::arg("q"), py::arg("sigma3"),
        "Mobilised friction angle phi (rad): sin phi = q / (q + 2 sigma3); q, sigma3 in Pa.");
  py::class_<an::PeakFriction>(m, "PeakFriction")
      .def_readonly("angle_rad", &an::PeakFriction::angle_rad, "(rad)")
      .def_readonly("index", &an::PeakFriction::index, "sample of the peak");
  m.def(
      "peak_friction_angle",
      [](const ArrayLike& q, const ArrayLike& s3) {
        return an::peak_friction_angle(vector_1d<double>(q, "q"), vector_1d<double>(s3, "sigma3"));
      },
      py::arg("q"), py::arg("sigma3"), "Largest mobilised friction angle over (K,) q and sigma3 (Pa).");
  m.def("dilatancy_angle_from_slope_rad", &an::dilatancy_angle_from_slope_rad, py::arg("slope"),
        "Dilatancy angle psi (rad): sin psi = -k / (2 - k), k = d eps_v / d eps1 (plane strain); ValueError if\n"
        "k >= 1.");
  py::class_<an::DilatancyFit>(m, "DilatancyFit", "Least-squares slope of eps_v against eps1 and psi.")
      .def_readonly("slope", &an::DilatancyFit::slope, "k = d eps_v / d eps1")
      .def_readonly("intercept", &an::DilatancyFit::intercept)
      .def_readonly("slope_std_error", &an::DilatancyFit::slope_std_error)
      .def_readonly("angle_rad", &an::DilatancyFit::angle_rad, "psi (rad)")
      .def_readonly("samples", &an::DilatancyFit::samples);
  m.def(
      "dilatancy_fit",
      [](const ArrayLike& e1, const ArrayLike& ev) {
        return an::dilatancy_fit(vector_1d<double>(e1, "eps1"), vector_1d<double>(ev, "eps_v"));
      },
      py::arg("eps1"), py::arg("eps_v"), "DilatancyFit over (K,) samples (K >= 3).");
  py::class_<an::RoweCheck>(m, "RoweCheck", "Rowe's stress-dilatancy relation in plane strain.")
      .def_readonly("stress_ratio", &an::RoweCheck::stress_ratio, "R = sigma1 / sigma3")
      .def_readonly("dilatancy_ratio", &an::RoweCheck::dilatancy_ratio, "D = 1 - k")
      .def_readonly("k_ratio", &an::RoweCheck::k_ratio, "K = R / D")
      .def_readonly("phi_mobilised_rad", &an::RoweCheck::phi_mobilised_rad, "(rad)")
      .def_readonly("psi_rad", &an::RoweCheck::psi_rad, "(rad)")
      .def_readonly("phi_f_rad", &an::RoweCheck::phi_f_rad, "Rowe's friction angle (rad)")
      .def_readonly("above_phi_mu", &an::RoweCheck::above_phi_mu, "phi_f >= phi_mu");
  m.def("rowe_check", &an::rowe_check, py::arg("sigma1"), py::arg("sigma3"), py::arg("slope"), py::arg("phi_mu_rad"),
        "RoweCheck (stresses in Pa, phi_mu_rad in rad).");
  m.def("rowe_stress_ratio", &an::rowe_stress_ratio, py::arg("phi_f_rad"), py::arg("slope"),
        "R = tan^2(pi/4 + phi_f/2) (1 - k), phi_f_rad in rad.");

  // Force balance -------------------------------------------------------------------------
  py::enum_<an::ForceBalanceMode>(m, "ForceBalanceMode")
      .value("loading", an::ForceBalanceMode::loading)
      .value("unloading", an::ForceBalanceMode::unloading);
  m.def("contact_force", &an::contact_force, py::arg("p1"), py::arg("alpha_rad"), py::arg("phi_rad"), py::arg("mode"),
        "Contact force between particles 1 and 3 at the onset of slip (N/m) under the load p1 (N/m) on\n"
        "particle 1; alpha_rad, phi_rad in rad.");
  m.def("critical_load_ratio", &an::critical_load_ratio, py::arg("alpha_rad"), py::arg("phi_rad"), py::arg("mode"),
        "loading: P1/P3 = cot(alpha - phi); unloading: P3/P1 = tan(alpha + phi) (-, +inf when locked);\n"
        "alpha_rad, phi_rad in rad.");
  m.def("loading_packing_angle_rad", &an::loading_packing_angle_rad, py::arg("p1_over_p3"), py::arg("phi_rad"),
        "alpha = phi + atan(P3/P1) (rad), phi_rad in rad.");
  py::class_<an::ForceBalanceRow>(m, "ForceBalanceRow", "One row of the comparison with the paper.")
      .def_property_readonly("label", [](const an::ForceBalanceRow& r) { return std::string(r.label); })
      .def_readonly("mode", &an::ForceBalanceRow::mode)
      .def_readonly("alpha_rad", &an::ForceBalanceRow::alpha_rad, "(rad)")
      .def_readonly("phi_rad", &an::ForceBalanceRow::phi_rad, "(rad)")
      .def_readonly("paper_value", &an::ForceBalanceRow::paper_value, "the paper's number (-)")
      .def_readonly("value", &an::ForceBalanceRow::value, "critical_load_ratio(alpha_rad, phi_rad, mode) (-)")
      .def_property_readonly("closed_form", [](const an::ForceBalanceRow& r) { return std::string(r.closed_form); });
  m.def("paper_force_balance_table", &an::paper_force_balance_table,
        "The paper's four numbers with phi = 15 deg, then the same states with phi = 25 deg.");

  // Run reader ----------------------------------------------------------------------------
  py::class_<an::Frame>(m, "Frame", "One saved frame (frames/frame_NNNNNN.json).")
      .def_readonly("step", &an::Frame::step)
      .def_readonly("eps1", &an::Frame::eps1, "(-)")
      .def_readonly("q", &an::Frame::q, "(Pa)")
      .def_readonly("sigma1", &an::Frame::sigma1, "(Pa)")
      .def_readonly("sigma3", &an::Frame::sigma3, "(Pa)")
      .def_readonly("snapshot", &an::Frame::snapshot, "the Snapshot (owned by the frame)")
      .def_property_readonly(
          "stress",
          [](const py::object& s) {
            const auto& v = self_as<an::Frame>(s).stress;
            return view<double>(s, v.data(), {static_cast<py::ssize_t>(v.size() / 3), 3}, {3 * kD, kD});
          },
          "(N, 3) sigma_x, sigma_y, tau_xy (Pa, tension +)");
  m.def("read_frame", &an::read_frame, py::arg("path"), "Reads a frame file; ValueError naming the field that is wrong.");
  m.def("list_frames", &an::list_frames, py::arg("run_dir"), "Paths of a run's frames in step order.");
  m.def(
      "read_history",
      [](const std::string& path) {
        const an::History h = an::read_history(path);
        py::dict d;
        for (size_t k = 0; k < h.names.size(); ++k) d[py::str(h.names[k])] = copy1(h.columns[k]);
        return d;
      },
      py::arg("path"), "history.csv as a dict of float arrays by column name (the C++ reader).");
}

}  // namespace dda_py
