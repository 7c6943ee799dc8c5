// Figures of a finished biaxial run, computed from its macro history (the shear part,
// segment >= 0). Each quantity is defined once, here and in docs/biaxial_summary.md.
//
// A perfect lattice of identical grains first carries load as a lattice, then collapses
// (q falls to a fraction of what it had reached while the top plate still loads) and
// re-jams on a branch that round-off picks. So the summary keeps two peaks apart:
//   first peak:   the largest q before the first collapse, the lattice's own strength;
//   largest peak: the largest q of the whole shear history (after any re-jamming).
// A collapse is a loading step at which q has fallen by more than kCollapseDrop times the
// largest q reached so far, below the largest q of the current loading segment:
//   max_{segment so far} q - q > kCollapseDrop * max_{shear so far} q.
// Unloading segments never count as a collapse. A specimen without a collapse has one peak.
#pragma once
#include <vector>

#include "dda/biaxial.h"

namespace dda {

// The fraction of the largest q so far that q must lose within one loading segment to count
// as a collapse (-). Softening after a sand's peak (residual / peak 0.4-0.9) loses less than
// half its peak over the whole test, so a collapse by this rule is a loss of the load-bearing
// structure, not softening; the lattice's collapses take q to 0-10 % of its peak.
constexpr double kCollapseDrop = 0.5;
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
  std::vector<std::string> warnings;  // what the figures above should be read with (one line each)
};
// The paper's 50 grains: 0.97-0.99 at the peak; the d = 2 mm specimen in static mode 0.07-0.33
// (README, "What the d = 2 mm top plate measures").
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
  int collapses_ = 0, segment_ = -1;
  double segment_max_ = 0, last_eps1_ = 0, largest_q_ = 0, first_q_ = 0;
  bool in_collapse_ = false;
  BiaxialSample largest_sample_, collapse_sample_;
};

// history: the test's samples in order (consolidation, segment -1, then the shear); sigma3:
// the target lateral stress (Pa); elastic_axial_strain_to_peak: the mean particle axial strain
// at the peak minus that at the start of shear (-), filled in by the caller that still had
// the states (NaN: not defined, e.g. rigid grains).
BiaxialSummary summarize(const std::vector<BiaxialSample>& history, double sigma3,
                         double elastic_axial_strain_to_peak = 0);

}  // namespace dda
