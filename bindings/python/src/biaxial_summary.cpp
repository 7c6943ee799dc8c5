// SPDX-License-Identifier: MIT
// dda._core: the figures of a finished biaxial run (dda/biaxial_summary.h: BiaxialPeak,
// BiaxialLoop, BiaxialSummary, PeakTracker, summarize), the run folder (dda/run_output.h,
// dda/run_folder.h) and ensembles (dda/ensemble_summary.h). Called by init_biaxial.
#include <cmath>
#include <sstream>

#include "bindings.h"
#include "dda/biaxial.h"
#include "dda/ensemble_summary.h"
#include "dda/run_folder.h"
#include "dda/run_output.h"

using namespace dda;

namespace {

std::vector<BiaxialSample> to_history(const py::handle& obj) {
  if (py::isinstance<py::array>(obj)) {
    py::array a = py::reinterpret_borrow<py::array>(obj);
    if (!a.dtype().equal(py::dtype::of<BiaxialSample>()))
      throw py::value_error("history: a numpy array must have dtype BiaxialSample.dtype (as BiaxialTest.history); "
                            "dda.history_to_samples converts a dict of columns");
    if (a.ndim() != 1) throw py::value_error("history: expected a 1-D array of samples");
    auto c = py::array_t<BiaxialSample, py::array::c_style | py::array::forcecast>::ensure(a);
    return std::vector<BiaxialSample>(c.data(), c.data() + c.size());
  }
  if (py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj))
    throw py::type_error("history must be a structured array of BiaxialSample.dtype or a sequence of BiaxialSample");
  std::vector<BiaxialSample> out;
  size_t k = 0;
  for (auto item : obj) {
    if (!py::isinstance<BiaxialSample>(item))
      throw py::type_error("history[" + std::to_string(k) + "] is not a BiaxialSample");
    out.push_back(item.cast<BiaxialSample>());
    ++k;
  }
  return out;
}

}  // namespace

namespace dda_py {

void init_biaxial_summary(py::module_& m) {
  // Summary -------------------------------------------------------------------------------
  py::class_<BiaxialPeak>(m, "BiaxialPeak", "A peak of the deviator in the shear history (dda/biaxial_summary.h).")
      .def_readonly("step", &BiaxialPeak::step, "world step of the sample (-1: no shear history)")
      .def_readonly("q_Pa", &BiaxialPeak::q, "deviator sigma1 - sigma3 (Pa)")
      .def_readonly("eps1", &BiaxialPeak::eps1, "axial strain (-)")
      .def_readonly("eps_v", &BiaxialPeak::eps_v, "volume strain (-), compression positive")
      .def_readonly("phi_deg", &BiaxialPeak::phi_deg, "sin(phi) = q / (sigma1 + sigma3) (deg)")
      .def_readonly("bottom_over_top", &BiaxialPeak::bottom_over_top, "bottom plate's sigma1 / the top's (-)")
      .def_readonly("dilatancy_onset_fraction", &BiaxialPeak::dilatancy_onset_fraction,
                    "q at the most compressed loading sample up to this peak / this peak's q (-)")
      .def_readonly("dilatancy_onset_eps1", &BiaxialPeak::dilatancy_onset_eps1, "eps1 there (-)")
      .def("__repr__", [](const BiaxialPeak& p) {
        std::ostringstream o;
        o << "BiaxialPeak(step=" << p.step << ", q_Pa=" << p.q << ", eps1=" << p.eps1 << ", phi_deg=" << p.phi_deg << ")";
        return o.str();
      });
  py::class_<BiaxialLoop>(m, "BiaxialLoop", "An unloading-reloading loop of a finished run.")
      .def_readonly("steps_above_sigma3", &BiaxialLoop::steps_above_sigma3, "unloading steps with q > sigma3")
      .def_readonly("linearity_above_sigma3", &BiaxialLoop::linearity_above_sigma3,
                    "R^2 of a straight line q(eps1) through them (-; NaN below 3)")
      .def_readonly("sliding_share_above_sigma3", &BiaxialLoop::sliding_share_above_sigma3,
                    "mean sliding / closed contacts over them (-)")
      .def_readonly("sliding_share_below_sigma3", &BiaxialLoop::sliding_share_below_sigma3,
                    "the same over the unloading steps with q <= sigma3 (-)")
      .def_readonly("elastic_above_sigma3", &BiaxialLoop::elastic_above_sigma3,
                    "linearity_above_sigma3 >= ELASTIC_UNLOADING_R2")
      .def_readonly("unload_start_strain", &BiaxialLoop::unload_start_strain, "eps1 at the start of unloading (-)")
      .def_readonly("unload_end_strain", &BiaxialLoop::unload_end_strain, "eps1 at the end of unloading (-)")
      .def_readonly("recovered_strain", &BiaxialLoop::recovered_strain, "unload_start - unload_end (-)")
      .def_readonly("area", &BiaxialLoop::area,
                    "hysteresis area in the q-eps1 plane, unloading + reloading back to the start strain (Pa)")
      .def("__repr__", [](const BiaxialLoop& l) {
        std::ostringstream o;
        o << "BiaxialLoop(unload_start_strain=" << l.unload_start_strain << ", unload_end_strain=" << l.unload_end_strain
          << ", area=" << l.area << ")";
        return o.str();
      });

  m.attr("BOTTOM_OVER_TOP_WARNING") = kBottomOverTopWarning;
  m.attr("COLLAPSE_WINDOW") = kCollapseWindow;
  m.attr("COLLAPSE_RATE") = kCollapseRate;
  m.attr("COLLAPSE_COMPACTION") = kCollapseCompaction;
  m.attr("ELASTIC_UNLOADING_R2") = kElasticUnloadingR2;
  py::class_<BiaxialSummary>(m, "BiaxialSummary", "Figures of a finished run (shear part only, segment >= 0).")
      .def_readonly("first_peak", &BiaxialSummary::first_peak, "BiaxialPeak before the first collapse")
      .def_readonly("largest_peak", &BiaxialSummary::largest_peak, "BiaxialPeak of the whole shear history")
      .def_readonly("first_collapse_step", &BiaxialSummary::first_collapse_step, "(-1: none)")
      .def_readonly("first_collapse_eps1", &BiaxialSummary::first_collapse_eps1, "(-)")
      .def_readonly("collapses", &BiaxialSummary::collapses, "loading steps that start a collapse")
      .def_readonly("residual_over_first_peak", &BiaxialSummary::residual_over_first_peak, "residual_q / first peak q (-)")
      .def_readonly("sigma3_largest_deviation", &BiaxialSummary::sigma3_largest_deviation,
                    "largest |sigma3 / target - 1| over the shear steps (-)")
      .def_readonly("sigma3_rms_deviation", &BiaxialSummary::sigma3_rms_deviation, "its root mean square (-)")
      .def_readonly("peak_q", &BiaxialSummary::peak_q, "the largest peak's deviator (Pa)")
      .def_readonly("peak_eps1", &BiaxialSummary::peak_eps1, "axial strain at the peak (-)")
      .def_readonly("sigma3", &BiaxialSummary::sigma3, "confining stress (Pa)")
      .def_readonly("phi_peak_deg", &BiaxialSummary::phi_peak_deg, "sin(phi) = q / (sigma1 + sigma3) at the peak (deg)")
      .def_readonly("residual_q", &BiaxialSummary::residual_q, "mean q over the last 2 % of axial strain (Pa)")
      .def_readonly("residual_over_peak", &BiaxialSummary::residual_over_peak, "residual_q / peak_q (-)")
      .def_readonly("phi_residual_deg", &BiaxialSummary::phi_residual_deg, "residual friction angle (deg)")
      .def_readonly("eps_v_at_peak", &BiaxialSummary::eps_v_at_peak, "volume strain at the peak (-), dilation < 0")
      .def_readonly("bottom_over_top_at_peak", &BiaxialSummary::bottom_over_top_at_peak,
                    "the bottom plate's sigma1 / the top plate's at the peak (-; NaN if not recorded); below\n"
                    "BOTTOM_OVER_TOP_WARNING (0.8) the top plate's load is largely the grains' inertia term")
      .def_readonly("warnings", &BiaxialSummary::warnings, "what the figures should be read with (one line each)")
      .def_readonly("largest_dilation", &BiaxialSummary::largest_dilation, "smallest eps_v of the shear part (-)")
      .def_readonly("dilatancy_onset_fraction", &BiaxialSummary::dilatancy_onset_fraction,
                    "largest_peak.dilatancy_onset_fraction (-)")
      .def_readonly("porosity_consolidated", &BiaxialSummary::porosity_consolidated, "box porosity (-)")
      .def_readonly("porosity_final", &BiaxialSummary::porosity_final, "box porosity at the end (-)")
      .def_readonly("void_ratio_consolidated", &BiaxialSummary::void_ratio_consolidated, "e = n / (1 - n) (-)")
      .def_readonly("void_ratio_final", &BiaxialSummary::void_ratio_final, "(-)")
      .def_readonly("elastic_axial_strain_to_peak", &BiaxialSummary::elastic_axial_strain_to_peak,
                    "mean particle elastic axial strain, peak minus start of shear (-)")
      .def_readonly("loops", &BiaxialSummary::loops, "list of BiaxialLoop")
      .def_readonly("steps", &BiaxialSummary::steps, "steps in the history")
      .def_readonly("unconverged_steps", &BiaxialSummary::unconverged_steps, "steps whose open-close did not settle")
      .def_readonly("friction_unsettled_steps", &BiaxialSummary::friction_unsettled_steps,
                    "steps whose friction had not settled within Settings.friction_settle_limit")
      .def_readonly("friction_solves", &BiaxialSummary::friction_solves, "re-solves of the friction settling, all steps")
      .def_readonly("cut_steps", &BiaxialSummary::cut_steps, "steps that needed a time-step cut")
      .def("__repr__", [](const BiaxialSummary& s) {
        std::ostringstream o;
        o << "BiaxialSummary(peak_q=" << s.peak_q << ", peak_eps1=" << s.peak_eps1 << ", phi_peak_deg=" << s.phi_peak_deg
          << ", residual_q=" << s.residual_q << ", loops=" << s.loops.size() << ", steps=" << s.steps << ")";
        return o.str();
      });

  py::class_<PeakTracker> tracker(m, "PeakTracker",
                                  "Follows a shear history sample by sample: the first peak (before the first collapse),\n"
                                  "the largest peak and the collapses (dda/biaxial_summary.h). PeakTracker().");
  tracker.def(py::init<>())
      .def("add", &PeakTracker::add, py::arg("sample"),
           "Takes the next BiaxialSample; returns a bit set of LARGEST_PEAK, FIRST_PEAK, COLLAPSE")
      .def_property_readonly("collapsed", &PeakTracker::collapsed)
      .def_property_readonly("collapses", &PeakTracker::collapses);
  tracker.attr("LARGEST_PEAK") = static_cast<int>(PeakTracker::kLargestPeak);
  tracker.attr("FIRST_PEAK") = static_cast<int>(PeakTracker::kFirstPeak);
  tracker.attr("COLLAPSE") = static_cast<int>(PeakTracker::kCollapse);

  m.def(
      "summarize",
      [](const ArrayLike& history, double sigma3, double elastic) {
        if (!(sigma3 > 0) || !std::isfinite(sigma3))
          throw py::value_error("summarize: sigma3 must be positive and finite, got " + std::to_string(sigma3));
        return summarize(to_history(history), sigma3, elastic);
      },
      py::arg("history"), py::arg("sigma3"), py::arg("elastic_axial_strain_to_peak") = 0.0,
      "BiaxialSummary of a history: BiaxialTest.history (structured array), a sequence of\n"
      "BiaxialSample, or dda.history_to_samples(columns) of a saved run. sigma3 (Pa).\n"
      "elastic_axial_strain_to_peak (-): mean_particle_axial_strain at the peak minus at the\n"
      "start of shear, from the live test.");
  m.def("mean_particle_axial_strain", &mean_particle_axial_strain, py::arg("test"),
        "Mean elastic axial strain of the particles (-), compression positive, from their stresses:\n"
        "eps_y = ((1 - nu^2) sigma_y - nu (1 + nu) sigma_x) / E (plane strain).");

  // Run folder ----------------------------------------------------------------------------
  m.def("write_file_atomic", &write_file_atomic, py::arg("path"), py::arg("text"),
        "Writes text to path through a temporary file and a rename (never half a file).");
  m.def(
      "prepare_fresh_run_folder",
      [](const std::string& dir, bool overwrite) { return prepare_fresh_run_folder(dir, overwrite, "overwrite=True"); },
      py::arg("dir"), py::arg("overwrite") = false,
      "Readies dir (created if missing) for a fresh run: ValueError naming a previous run's files there\n"
      "(summary.json, history.csv, frames/, checkpoint*.bin, run_id, an ensemble's members/) unless\n"
      "overwrite, which removes exactly those; returns the names removed.");
  py::class_<RunFolderLock>(m, "RunFolderLock",
                            "An exclusive lock (flock) on DIR/.lock while the object lives: ValueError naming the\n"
                            "folder when another run holds it.")
      .def(py::init<const std::string&>(), py::arg("dir"));
  py::class_<HistoryWriter>(m, "HistoryWriter",
                            "history.csv written row by row: the header at once, then each append() straight to the\n"
                            "file, so a killed run keeps the rows it finished.")
      .def(py::init([](const std::string& path) { return std::make_unique<HistoryWriter>(path, std::vector<BiaxialSample>{}); }),
           py::arg("path"))
      .def("append", &HistoryWriter::append, py::arg("sample"), "Writes one row (BiaxialSample) to the file.");
  m.def("history_csv_header", &history_csv_header, "The header line of history.csv (with the newline).");
  m.def("history_csv_row", &history_csv_row, py::arg("sample"), "One row of history.csv (with the newline).");
  m.def(
      "summary_json",
      [](const BiaxialTest& test, const BiaxialSummary& summary, int consolidation_steps, double wall_seconds) {
        return summary_json(test, summary, RunRecord{consolidation_steps, wall_seconds});
      },
      py::arg("test"), py::arg("summary"), py::arg("consolidation_steps"), py::arg("wall_seconds"),
      "The text of summary.json of a finished run (the C++ example writes the same; fields in\n"
      "docs/biaxial_summary.md). wall_seconds (s).");
  m.def(
      "paper_comparison",
      [](const BiaxialSummary& s) {
        py::list rows;
        for (const PaperRow& r : paper_comparison(s)) rows.append(py::make_tuple(r.quantity, r.paper, r.model));
        return rows;
      },
      py::arg("summary"), "The table against the paper: a list of (quantity, paper value, model value).");
  m.def("ensemble_json", [](const std::vector<std::string>& names, const std::vector<std::string>& summaries,
                            const std::vector<std::pair<std::string, std::string>>& failed) {
        std::vector<FailedMember> f;
        for (const auto& [name, reason] : failed) f.push_back({name, reason});
        return ensemble_json(names, summaries, f);
      },
      py::arg("names"), py::arg("summaries"), py::arg("failed") = std::vector<std::pair<std::string, std::string>>{},
      "The text of ensemble.json from the members' summary.json texts (dda/ensemble_summary.h):\n"
      "every numeric figure's mean, std, min, max, 95 % interval of the members and of the mean, and\n"
      "the table against the paper. failed: (name, reason) of members without a summary.");
  m.def("ensemble_members_csv", &ensemble_members_csv, py::arg("names"), py::arg("summaries"),
        "members.csv: one row per member, one column per numeric figure of its summary.json.");
  m.def("frame_json", &frame_json, py::arg("test"), py::arg("sample"),
        "The current state of the test as the JSON text of frames/frame_NNNNNN.json (dda/run_output.h).");
}

}  // namespace dda_py
