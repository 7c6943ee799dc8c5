// summarize() and PeakTracker on hand-made histories whose figures are known: the first and
// the largest peak, collapses, the dilatancy onset against each peak, the loops' elastic
// test and the servo's deviation.
#include <gtest/gtest.h>

#include <cmath>

#include "dda/biaxial_summary.h"

using namespace dda;

namespace {

constexpr double kSigma3 = 200e3;

// A history builder: consolidation sample, then shear samples with the given segment.
struct History {
  std::vector<BiaxialSample> h;
  History() {
    BiaxialSample c;
    c.step = 0;
    c.segment = -1;
    c.sigma1 = c.sigma3 = kSigma3;
    c.porosity = 0.2;
    h.push_back(c);
  }
  void add(int segment, double eps1, double q, double eps_v = 0, double sigma3 = kSigma3, int sliding = 0, int locked = 10) {
    BiaxialSample s;
    s.step = static_cast<long>(h.size());
    s.segment = segment;
    s.eps1 = eps1;
    s.q = q;
    s.sigma3 = sigma3;
    s.sigma1 = sigma3 + q;
    s.sigma1_bottom = s.sigma1;
    s.eps_v = eps_v;
    s.sliding = sliding;
    s.locked = locked;
    s.porosity = 0.25;
    h.push_back(s);
  }
};

}  // namespace

TEST(BiaxialSummary, WithoutACollapseTheFirstPeakIsTheLargest) {
  History x;
  for (int k = 1; k <= 100; ++k) x.add(0, 1e-4 * k, 1e6 * std::sin(k * 0.02));  // rises, then softens by 9 %
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_EQ(s.collapses, 0);
  EXPECT_EQ(s.first_collapse_step, -1);
  EXPECT_EQ(s.first_peak.step, s.largest_peak.step);
  EXPECT_EQ(s.largest_peak.step, 79);  // sin(0.02 k) is largest at k = 79 (1.58 rad)
  EXPECT_DOUBLE_EQ(s.peak_q, s.largest_peak.q);
  EXPECT_NEAR(s.largest_peak.phi_deg, std::asin(s.peak_q / (2 * kSigma3 + s.peak_q)) * 180 / M_PI, 1e-12);
}

TEST(BiaxialSummary, ACollapseSeparatesTheFirstPeakFromTheLargest) {
  History x;
  double e = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-4, 100e3 * k);        // to 1 MPa
  for (int k = 1; k <= 3; ++k) x.add(0, e += 1e-4, 1e6 - 300e3 * k);   // collapse to 100 kPa
  for (int k = 1; k <= 20; ++k) x.add(0, e += 1e-4, 100e3 + 70e3 * k); // re-jams to 1.5 MPa
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_DOUBLE_EQ(s.first_peak.q, 1e6);
  EXPECT_EQ(s.first_peak.step, 10);
  EXPECT_DOUBLE_EQ(s.largest_peak.q, 1.5e6);
  EXPECT_EQ(s.collapses, 1);
  // 1 MPa - 400 kPa = 600 kPa > 0.5 x 1 MPa at the second falling step.
  EXPECT_EQ(s.first_collapse_step, 12);
  EXPECT_NEAR(s.first_collapse_eps1, 12e-4, 1e-15);
  EXPECT_NEAR(s.residual_over_first_peak, s.residual_q / 1e6, 1e-15);
}

TEST(BiaxialSummary, UnloadingAndReloadingAreNoCollapse) {
  History x;
  double e = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-4, 100e3 * k);
  for (int k = 1; k <= 10; ++k) x.add(1, e -= 2e-5, 1e6 - 98e3 * k);  // unload to 20 kPa
  for (int k = 1; k <= 15; ++k) x.add(2, e += 1e-4, 20e3 + 70e3 * k);  // reload past the old peak
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_EQ(s.collapses, 0);
  EXPECT_EQ(s.first_peak.step, s.largest_peak.step);
  ASSERT_EQ(s.loops.size(), 1u);
  // A straight unloading: R^2 = 1 over its steps with q > sigma3, so elastic there.
  EXPECT_NEAR(s.loops[0].linearity_above_sigma3, 1.0, 1e-12);
  EXPECT_TRUE(s.loops[0].elastic_above_sigma3);
  EXPECT_EQ(s.loops[0].steps_above_sigma3, 9);  // the start (1 MPa) and q = 902 ... 216 kPa
}

TEST(BiaxialSummary, ABentUnloadingIsNotElastic) {
  History x;
  double e = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-4, 100e3 * k);
  // q falls fast, then the strain runs back at almost constant q: sliding, not elastic.
  const double q[] = {600e3, 400e3, 390e3, 380e3, 370e3, 360e3, 350e3, 10e3};
  for (double v : q) x.add(1, e -= 1e-4, v, 0, kSigma3, 8, 2);
  const BiaxialSummary s = summarize(x.h, kSigma3);
  ASSERT_EQ(s.loops.size(), 1u);
  EXPECT_LT(s.loops[0].linearity_above_sigma3, kElasticUnloadingR2);
  EXPECT_FALSE(s.loops[0].elastic_above_sigma3);
  EXPECT_NEAR(s.loops[0].sliding_share_below_sigma3, 0.8, 1e-15);
}

TEST(BiaxialSummary, DilatancyOnsetIsMeasuredAgainstEachPeak) {
  History x;
  double e = 0;
  // Compresses to eps_v = 0.5 % at q = 400 kPa, dilates up to the first peak (1 MPa), collapses
  // with a compaction to 1.5 % at q = 100 kPa, then dilates again to the largest peak (2 MPa).
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-4, 100e3 * k, k <= 4 ? 1.25e-3 * k : 5e-3 - 1e-3 * (k - 4));
  x.add(0, e += 1e-4, 500e3, 1e-2);
  x.add(0, e += 1e-4, 100e3, 1.5e-2);
  for (int k = 1; k <= 19; ++k) x.add(0, e += 1e-4, 100e3 + 100e3 * k, 1.5e-2 - 1e-3 * k);
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_DOUBLE_EQ(s.first_peak.q, 1e6);
  EXPECT_NEAR(s.first_peak.dilatancy_onset_fraction, 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(s.largest_peak.q, 2e6);
  EXPECT_NEAR(s.largest_peak.dilatancy_onset_fraction, 100e3 / 2e6, 1e-15);
  EXPECT_DOUBLE_EQ(s.dilatancy_onset_fraction, s.largest_peak.dilatancy_onset_fraction);
}

TEST(BiaxialSummary, Sigma3DeviationOverTheShearSteps) {
  History x;
  const double sigma3[] = {200e3, 202e3, 199e3, 197e3, 200e3};
  for (int k = 0; k < 5; ++k) x.add(0, 1e-4 * (k + 1), 1e5 * (k + 1), 0, sigma3[k]);
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_NEAR(s.sigma3_largest_deviation, 0.015, 1e-15);
  EXPECT_NEAR(s.sigma3_rms_deviation, std::sqrt((0.01 * 0.01 + 0.005 * 0.005 + 0.015 * 0.015) / 5), 1e-15);
}

TEST(BiaxialSummary, PeakTrackerFlagsWhatEachSampleIs) {
  History x;
  double e = 0;
  for (int k = 1; k <= 4; ++k) x.add(0, e += 1e-4, 100e3 * k);
  x.add(0, e += 1e-4, 50e3);   // a collapse: 400 - 50 > 0.5 x 400 kPa
  x.add(0, e += 1e-4, 500e3);  // a new largest peak, no longer a first one
  PeakTracker t;
  std::vector<int> found;
  for (const BiaxialSample& s : x.h) found.push_back(t.add(s));
  EXPECT_EQ(found[0], PeakTracker::kNothing);  // consolidation
  EXPECT_EQ(found[1], PeakTracker::kLargestPeak | PeakTracker::kFirstPeak);
  EXPECT_EQ(found[4], PeakTracker::kLargestPeak | PeakTracker::kFirstPeak);
  EXPECT_EQ(found[5], PeakTracker::kCollapse);
  EXPECT_EQ(found[6], PeakTracker::kLargestPeak);
  EXPECT_EQ(t.first_index(), 3);
  EXPECT_EQ(t.largest_index(), 5);
}
