// SPDX-License-Identifier: MIT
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
  double v = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-5, 100e3 * k, v -= 1e-5);          // to 1 MPa, dilating
  for (int k = 1; k <= 3; ++k) x.add(0, e += 1e-5, 1e6 - 300e3 * k, v += 4e-4 * k);  // collapse: compacts 0.24 %
  for (int k = 1; k <= 20; ++k) x.add(0, e += 1e-5, 100e3 + 70e3 * k, v -= 1e-5);   // re-jams to 1.5 MPa
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_DOUBLE_EQ(s.first_peak.q, 1e6);
  EXPECT_EQ(s.first_peak.step, 10);
  EXPECT_DOUBLE_EQ(s.largest_peak.q, 1.5e6);
  EXPECT_EQ(s.collapses, 1);
  // Over the 10 samples to step 13: eps_v rose 2.4e-3 - 7e-5 against 3 x 1e-4 travelled.
  // At step 12 it had risen 1.2e-3 - 8e-5 (> 1e-3 and > 3e-4): the collapse starts there.
  EXPECT_EQ(s.first_collapse_step, 12);
  EXPECT_NEAR(s.first_collapse_eps1, 12e-5, 1e-15);
  EXPECT_NEAR(s.residual_over_first_peak, s.residual_q / 1e6, 1e-15);
}

TEST(BiaxialSummary, SofteningWithoutCompactionIsNoCollapse) {
  History x;
  double e = 0, v = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 1e-4, 100e3 * k, v += 5e-5);  // compresses at half the strain
  for (int k = 1; k <= 40; ++k) x.add(0, e += 1e-4, 1e6 - 20e3 * k, v -= 1e-4);  // softens to 20 %, dilating
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_EQ(s.collapses, 0);
  EXPECT_EQ(s.first_peak.step, 10);
  EXPECT_EQ(s.largest_peak.step, 10);
}

TEST(BiaxialSummary, ACollapseDuringAnUnloadingEndsTheFirstPeak) {
  // The lattice can give way while it is unloaded: q falls, and the specimen compacts by far more
  // than the strain it recovers; the reloading then carries more than the first loading did.
  History x;
  double e = 0, v = 0;
  for (int k = 1; k <= 10; ++k) x.add(0, e += 2e-5, 70e3 * k, v += 1e-5);
  for (int k = 1; k <= 10; ++k) x.add(1, e -= 2e-5, 700e3 - 68e3 * k, v += k > 7 ? 1e-3 : -1e-6);
  for (int k = 1; k <= 30; ++k) x.add(2, e += 2e-5, -100e3 + 50e3 * k, v -= 1e-5);
  const BiaxialSummary s = summarize(x.h, kSigma3);
  EXPECT_EQ(s.collapses, 1);
  EXPECT_DOUBLE_EQ(s.first_peak.q, 700e3);
  EXPECT_DOUBLE_EQ(s.largest_peak.q, 1.4e6);
  EXPECT_EQ(x.h[static_cast<size_t>(s.first_collapse_step)].segment, 1);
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
  ASSERT_EQ(summarize(x.h, kSigma3).collapses, 1);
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
  for (int k = 1; k <= 12; ++k) x.add(0, e += 1e-5, 100e3 * k);
  x.add(0, e += 1e-5, 50e3, 2e-3);   // a collapse: eps_v up 0.2 % in 1e-4 of strain
  x.add(0, e += 1e-5, 1.5e6, 2e-3);  // a new largest peak, no longer a first one
  PeakTracker t;
  std::vector<int> found;
  for (const BiaxialSample& s : x.h) found.push_back(t.add(s));
  EXPECT_EQ(found[0], PeakTracker::kNothing);  // consolidation
  EXPECT_EQ(found[1], PeakTracker::kLargestPeak | PeakTracker::kFirstPeak);
  EXPECT_EQ(found[12], PeakTracker::kLargestPeak | PeakTracker::kFirstPeak);
  EXPECT_EQ(found[13], PeakTracker::kCollapse);
  EXPECT_EQ(found[14], PeakTracker::kLargestPeak);  // still compacted fast over the window: no new collapse
  EXPECT_EQ(t.first_index(), 11);
  EXPECT_EQ(t.largest_index(), 13);
  EXPECT_EQ(t.collapses(), 1);
}
