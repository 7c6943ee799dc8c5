// SPDX-License-Identifier: MIT
#include "dda/biaxial_summary.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dda/geometry.h"

namespace dda {

namespace {

using Shear = std::vector<const BiaxialSample*>;

bool loading(const Shear& shear, size_t k) { return k > 0 && shear[k]->eps1 > shear[k - 1]->eps1; }  // as PeakTracker

// The peak sample's figures and its dilatancy onset: the most compressed loading sample
// (largest eps_v) at or before it.
BiaxialPeak peak_of(const Shear& shear, size_t at) {
  const BiaxialSample& p = *shear[at];
  BiaxialPeak k;
  k.step = p.step;
  k.q = p.q;
  k.eps1 = p.eps1;
  k.eps_v = p.eps_v;
  k.phi_deg = rad_to_deg(std::asin(p.q / (p.sigma1 + p.sigma3)));
  k.bottom_over_top = p.sigma1_bottom / p.sigma1;
  size_t most = 0;
  for (size_t j = 1; j <= at; ++j)
    if (loading(shear, j) && shear[j]->eps_v > shear[most]->eps_v) most = j;
  k.dilatancy_onset_fraction = p.q > 0 ? shear[most]->q / p.q : 0;
  k.dilatancy_onset_eps1 = shear[most]->eps1;
  return k;
}

// R^2 of the least-squares line y(x) through the points (NaN below 3 points or for constant y).
double linearity(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 3) return NAN;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0 && syy > 0)) return NAN;
  return sxy * sxy / (sxx * syy);
}

double sliding_share(const BiaxialSample& s) {
  const int closed = s.sliding + s.locked;
  return closed > 0 ? static_cast<double>(s.sliding) / closed : 0;
}

// Loops: each unloading segment and the reloading that follows it.
std::vector<BiaxialLoop> loops_of(const Shear& shear, double sigma3) {
  std::vector<BiaxialLoop> loops;
  int seg = -1;
  for (size_t k = 1; k < shear.size(); ++k) {
    if (shear[k]->segment == seg) continue;
    seg = shear[k]->segment;
    if (!(shear[k]->eps1 < shear[k - 1]->eps1)) continue;  // a loading segment
    BiaxialLoop loop;
    loop.unload_start_strain = shear[k - 1]->eps1;
    size_t j = k;
    while (j < shear.size() && shear[j]->segment == seg) ++j;
    loop.unload_end_strain = shear[j - 1]->eps1;
    loop.recovered_strain = loop.unload_start_strain - loop.unload_end_strain;
    // Area: trapezoid integral of q d(eps1) around the loop until back at the start strain.
    double area = 0;
    for (size_t m = k; m < shear.size(); ++m) {
      area += 0.5 * (shear[m]->q + shear[m - 1]->q) * (shear[m]->eps1 - shear[m - 1]->eps1);
      if (m > j && shear[m]->eps1 >= loop.unload_start_strain) break;
    }
    loop.area = -area;  // unloading (d eps < 0) at higher q than reloading gives a negative sum
    std::vector<double> x, y;
    double above = 0, below = 0;
    int n_below = 0;
    for (size_t m = k - 1; m < j; ++m) {  // from the unloading's start state
      if (shear[m]->q > sigma3) {
        x.push_back(shear[m]->eps1);
        y.push_back(shear[m]->q);
        above += sliding_share(*shear[m]);
      } else {
        below += sliding_share(*shear[m]);
        ++n_below;
      }
    }
    loop.steps_above_sigma3 = static_cast<int>(x.size());
    loop.linearity_above_sigma3 = linearity(x, y);
    loop.sliding_share_above_sigma3 = x.empty() ? NAN : above / x.size();
    loop.sliding_share_below_sigma3 = n_below ? below / n_below : NAN;
    loop.elastic_above_sigma3 = loop.linearity_above_sigma3 >= kElasticUnloadingR2;
    loops.push_back(loop);
  }
  return loops;
}

}  // namespace

int PeakTracker::add(const BiaxialSample& x) {
  if (x.segment < 0) return kNothing;
  int found = kNothing;
  if (count_ > 0) travel_ += std::abs(x.eps1 - last_eps1_);
  if (largest_ < 0 || x.q > largest_q_) {
    largest_ = count_;
    largest_q_ = x.q;
    largest_sample_ = x;
    found |= kLargestPeak;
  }
  // The compaction over the window (the header's rule), against the sample W before this one.
  const int slot = static_cast<int>(count_ % kCollapseWindow);
  if (count_ >= kCollapseWindow) {
    const double compaction = x.eps_v - window_eps_v_[slot], travelled = travel_ - window_travel_[slot];
    const bool fast = compaction > std::max(kCollapseCompaction, kCollapseRate * travelled);
    if (fast && !in_collapse_) {
      if (collapses_++ == 0) collapse_sample_ = x;
      found |= kCollapse;
    }
    in_collapse_ = fast;
  }
  window_eps_v_[slot] = x.eps_v;
  window_travel_[slot] = travel_;
  if (collapses_ == 0 && (first_ < 0 || x.q > first_q_)) {
    first_ = count_;
    first_q_ = x.q;
    found |= kFirstPeak;
  }
  last_eps1_ = x.eps1;
  ++count_;
  return found;
}

BiaxialSummary summarize(const std::vector<BiaxialSample>& h, double sigma3, double elastic) {
  BiaxialSummary s;
  s.sigma3 = sigma3;
  s.elastic_axial_strain_to_peak = elastic;
  Shear shear;
  for (const BiaxialSample& x : h) {
    if (x.segment >= 0) shear.push_back(&x);
    if (!x.converged) ++s.unconverged_steps;
    if (!x.friction_settled) ++s.friction_unsettled_steps;
    s.friction_solves += x.friction_solves;
    if (x.attempts > 1) ++s.cut_steps;
  }
  s.steps = static_cast<long>(h.size());
  if (shear.empty()) return s;

  PeakTracker peaks;
  for (const BiaxialSample* x : shear) peaks.add(*x);
  const size_t largest = static_cast<size_t>(peaks.largest_index()), first = static_cast<size_t>(peaks.first_index());
  s.collapses = peaks.collapses();
  if (peaks.collapsed()) {
    s.first_collapse_step = peaks.first_collapse().step;
    s.first_collapse_eps1 = peaks.first_collapse().eps1;
  }
  s.largest_peak = peak_of(shear, largest);
  s.first_peak = peak_of(shear, first);
  s.peak_q = s.largest_peak.q;
  s.peak_eps1 = s.largest_peak.eps1;
  s.phi_peak_deg = s.largest_peak.phi_deg;
  s.eps_v_at_peak = s.largest_peak.eps_v;
  s.bottom_over_top_at_peak = s.largest_peak.bottom_over_top;
  s.dilatancy_onset_fraction = s.largest_peak.dilatancy_onset_fraction;
  if (s.bottom_over_top_at_peak < kBottomOverTopWarning) {
    std::ostringstream w;
    w.precision(3);
    w << "at the peak the bottom plate carries " << s.bottom_over_top_at_peak
      << " of the top plate's load: the rest is the grains' inertia term (static mode's drag 2 m d / dt^2, or "
         "momentum), so the peak q is not the specimen's quasi-static strength; load in dynamic mode "
         "(loading_velocity_ratio) or with a smaller strain_per_step";
    s.warnings.push_back(w.str());
  }

  double lo = INFINITY, dev2 = 0;
  for (const BiaxialSample* x : shear) {
    lo = std::min(lo, x->eps_v);
    const double dev = std::abs(x->sigma3 / sigma3 - 1);
    s.sigma3_largest_deviation = std::max(s.sigma3_largest_deviation, dev);
    dev2 += dev * dev;
  }
  s.largest_dilation = lo;
  s.sigma3_rms_deviation = std::sqrt(dev2 / shear.size());

  const double end = shear.back()->eps1;
  double sum = 0, sum_phi = 0;
  int n = 0;
  for (const BiaxialSample* x : shear)
    if (x->eps1 >= end - 0.02 && x->segment == shear.back()->segment) {
      sum += x->q;
      sum_phi += x->q / (x->sigma1 + x->sigma3);
      ++n;
    }
  s.residual_q = n ? sum / n : 0;
  s.phi_residual_deg = n ? rad_to_deg(std::asin(sum_phi / n)) : 0;
  s.residual_over_peak = s.peak_q > 0 ? s.residual_q / s.peak_q : 0;
  s.residual_over_first_peak = s.first_peak.q > 0 ? s.residual_q / s.first_peak.q : 0;

  const BiaxialSample& cons = *(shear.front() - 1 >= &h.front() ? shear.front() - 1 : shear.front());
  s.porosity_consolidated = cons.porosity;
  s.porosity_final = shear.back()->porosity;
  s.void_ratio_consolidated = s.porosity_consolidated / (1 - s.porosity_consolidated);
  s.void_ratio_final = s.porosity_final / (1 - s.porosity_final);
  s.loops = loops_of(shear, sigma3);
  return s;
}

}  // namespace dda
