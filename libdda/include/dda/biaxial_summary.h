// SPDX-License-Identifier: MIT
// Figures of a finished biaxial run, computed from its macro history (the shear part,
// segment >= 0). Each quantity is defined once, here and in docs/biaxial_summary.md.
//
// A perfect lattice of identical grains first carries load as a lattice, then collapses: its
// rows give way, the specimen compacts by about 1 % within a few hundredths of a per cent of
// axial strain, and q falls to near zero; it then re-jams on a branch that round-off picks. So
// the summary keeps two peaks apart:
//   first peak:   the largest q before the first collapse, the lattice's own strength;
//   largest peak: the largest q of the whole shear history (after any re-jamming).
// A collapse is a sample at which the specimen has compacted fast over the last
// kCollapseWindow samples: with eps_v compression positive and |d eps1| the axial strain
// travelled (loading or unloading),
//   eps_v(k) - eps_v(k - W) > max(kCollapseCompaction, kCollapseRate * sum_{j in (k-W, k]} |d eps1_j|).
// A collapse lasts while that holds; the next one starts after it has stopped holding. A
// specimen without a collapse has one peak.
#pragma once
#include <vector>

#include "dda/biaxial.h"

namespace dda {

// Shear changes a packing's volume at most about as fast as its axial strain (elastic loading:
// eps_v / eps1 below 1; dilation is negative); the lattice's collapses compact it 16-48 times
// as fast (32 perturbed runs of the paper's circles layout), by 1-1.7 %. A compaction three times
// the strain travelled, and of at least 0.1 %, over 10 samples (0.02 % of axial strain at the
// paper's step) is a collapse, not shear.
constexpr int kCollapseWindow = 10;             // samples
constexpr double kCollapseRate = 3;             // (-) eps_v rise per unit of axial strain travelled
constexpr double kCollapseCompaction = 1e-3;    // (-) the smallest eps_v rise over the window
// An unloading is called elastic above sigma3 when q against eps1 over its steps with
// q > sigma3 is a straight line to this coefficient of determination R^2 (-).
constexpr double kElasticUnloadingR2 = 0.99;

struct BiaxialPeak {
  long step = -1;                 // world step of the sample (-1: no shear history)
  double q = 0;                   // deviator sigma1 - sigma3 (Pa)
  double eps1 = 0, eps_v = 0;     // axial and volume strain (-), compression positive
  double phi_deg = 0;             // mobilised friction angle, sin(phi) = q / (sigma1 + sigma3) (deg)
  // The bottom plate's sigma1 over the top plate's (-; NaN when the history lacks it).
  double bottom_over_top = 0;
  // Dilatancy onset against this peak: the loading sample with the largest volume strain
  // (most compressed, eps_v max) among the loading steps up to this peak; its q over this
  // peak's q (-) and its eps1 (-).
  double dilatancy_onset_fraction = 0, dilatancy_onset_eps1 = 0;
};

// An unloading segment and the reloading after it.
struct BiaxialLoop {
  double unload_start_strain = 0, unload_end_strain = 0;  // eps1 at the start / end of unloading
  double recovered_strain = 0;   // unload_start - unload_end (-)
  double area = 0;               // hysteresis area in the q-eps1 plane, unloading + reloading
                                 // back to the unload-start strain (Pa)
  // The unloading's steps with q > sigma3 (the paper: "nearly elastic while q > 200 kPa"):
  // their number, R^2 of a straight line q(eps1) through them (NaN below 3 steps), and the
  // mean share of the closed contacts that slide, sliding / (sliding + locked) (-), above and
  // below sigma3 (NaN without such steps).
  int steps_above_sigma3 = 0;
  double linearity_above_sigma3 = 0;
  double sliding_share_above_sigma3 = 0, sliding_share_below_sigma3 = 0;
  bool elastic_above_sigma3 = false;  // linearity_above_sigma3 >= kElasticUnloadingR2
};

struct BiaxialSummary {
  BiaxialPeak first_peak;          // before the first collapse (the whole history if none)
  BiaxialPeak largest_peak;        // of the whole shear history
  long first_collapse_step = -1;   // world step of the first collapse (-1: none)
  double first_collapse_eps1 = 0;  // (-; 0 when none)
  int collapses = 0;               // loading steps that start a collapse (a new one needs q to
                                   // have recovered to its segment's largest in between)
  // The largest peak's figures under their older names (the same values).
  double peak_q = 0, peak_eps1 = 0, sigma3 = 0;  // sigma3: the target (Pa)
  double phi_peak_deg = 0;
  double eps_v_at_peak = 0;
  double bottom_over_top_at_peak = 0;
  double dilatancy_onset_fraction = 0;  // largest_peak.dilatancy_onset_fraction
  double residual_q = 0;             // mean q over the last 2 % of axial strain of the last segment (Pa)
  double residual_over_peak = 0;     // residual_q / largest peak q
  double residual_over_first_peak = 0;  // residual_q / first peak q
  double phi_residual_deg = 0;       // asin of the mean q / (sigma1 + sigma3) over the same steps
  double largest_dilation = 0;       // smallest eps_v of the shear history (dilation < 0)
  double porosity_consolidated = 0, porosity_final = 0;
  double void_ratio_consolidated = 0, void_ratio_final = 0;
  double elastic_axial_strain_to_peak = 0;  // mean particle strain eps_y from stress, peak - start of shear
  // The side plates' servo over every shear step: the largest and the root-mean-square of
  // |sigma3 / target - 1| (-).
  double sigma3_largest_deviation = 0, sigma3_rms_deviation = 0;
  std::vector<BiaxialLoop> loops;
  long steps = 0, unconverged_steps = 0, cut_steps = 0;
  // The friction settling (Settings::friction_settle_limit): steps whose friction had not
  // settled within the limit, and the re-solves of all steps.
  long friction_unsettled_steps = 0, friction_solves = 0;
  std::vector<std::string> warnings;  // what the figures above should be read with (one line each)
};
// The paper's 50 grains: 0.97-0.99 at the peak; the d = 2 mm specimen in static mode 0.07-0.33
// (docs/d2mm.md).
constexpr double kBottomOverTopWarning = 0.8;

// Follows a shear history sample by sample (segment >= 0; others are ignored): the first and
// the largest peak and the collapses by the rule above, so that a run can keep the frames at
// both peaks as it goes. summarize() finds its peaks with it.
class PeakTracker {
 public:
  enum Found { kNothing = 0, kLargestPeak = 1, kFirstPeak = 2, kCollapse = 4 };
  // Takes the next sample; returns which of Found it is (a bit set): a new largest peak, a new
  // first peak (only before the first collapse), the start of a collapse.
  int add(const BiaxialSample& sample);
  long samples() const { return count_; }      // shear samples taken
  long largest_index() const { return largest_; }  // index among them (-1: none yet)
  long first_index() const { return first_; }
  const BiaxialSample& largest() const { return largest_sample_; }
  bool collapsed() const { return collapses_ > 0; }
  int collapses() const { return collapses_; }
  const BiaxialSample& first_collapse() const { return collapse_sample_; }

 private:
  long count_ = 0, largest_ = -1, first_ = -1;
  int collapses_ = 0;
  double last_eps1_ = 0, travel_ = 0, largest_q_ = 0, first_q_ = 0;
  bool in_collapse_ = false;
  // The last kCollapseWindow samples' eps_v and the axial strain travelled up to each (ring).
  double window_eps_v_[kCollapseWindow] = {}, window_travel_[kCollapseWindow] = {};
  BiaxialSample largest_sample_, collapse_sample_;
};

// history: the test's samples in order (consolidation, segment -1, then the shear); sigma3:
// the target lateral stress (Pa); elastic_axial_strain_to_peak: the mean particle axial strain
// at the peak minus that at the start of shear (-), filled in by the caller that still had
// the states (NaN: not defined, e.g. rigid grains).
BiaxialSummary summarize(const std::vector<BiaxialSample>& history, double sigma3,
                         double elastic_axial_strain_to_peak = 0);

}  // namespace dda
