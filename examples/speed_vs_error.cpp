// SPDX-License-Identifier: MIT
// Speed against error (issue 6; ../shared/NUMERICS.md section 5): runs scenes over grids of
// knobs and writes, per run, the knobs, the error against a reference, the wall time (median
// of --repeats runs), steps, open-close iterations, step cuts and the time of every pipeline
// stage, one CSV per scene (<out>/<scene>.csv), and prints a table.
//
// Scenes and references:
//  incline  block sliding on a 30 deg incline (friction 20 deg, dynamic, t = 1 s): the analytic
//           d = g (sin a - cos a tan phi) t^2 / 2; error = |d - d_exact| / d_exact.
//  rocking  Housner's rigid block (half-width b = 0.1 m, half-height h = 0.3 m) released at
//           theta0 = alpha / 2 on its corner (dynamic): the reference is the rocking equation
//           theta'' = -p^2 sin(alpha - theta), p^2 = 3 g / (4 R), integrated with SUNDIALS CVODE
//           (Adams, rtol 1e-12) up to the first impact (root theta = 0), checked against a
//           fine RK4 integration; errors: RMS of theta(t) - theta_ref(t) over the DDA steps
//           before the reference impact, over theta0 ("angle"), and |t_impact - t_ref| / t_ref,
//           the DDA impact time extrapolated from the last step before the contact closes.
//  biaxial  the paper's biaxial test (50 eleven-sided particles, consolidation to 200 kPa) with
//           a short protocol, load to eps1 = 0.5 % (before the lattice's first collapse near
//           0.6 %; past it the response does not converge under refinement). Reference: the
//           paper's contact model (pn = 100 E adaptive, g3 = 4e-4) with the strain step halved
//           from 6.25e-7 until the two finest levels differ by less than a tenth of the smallest
//           error reported, or the next level would exceed --reference-max-steps (at commit
//           e756bce: 7.8e-8, 64,098 steps; the difference stalls at 6.5e-4 in q, so the check
//           does not pass). The penalty is not refined in the reference by default
//           (--reference-g3-factor does): with a stiffer contact (smaller g3, fixed large pn) the lattice
//           collapses earlier (0.3 % at g3 = 6e-6), so the curve does not converge in pn; the
//           "g3" and "fixed pn" families measure that model change. Errors: L2 of q(eps1) and
//           eps_v(eps1) on 100 points, over the reference's largest |q| / |eps_v|, and
//           |phi_peak - phi_ref| (deg). Particles rigid, linearised rotation, other g2 or
//           open-close limits are measured against the same reference.
//  biaxial_order  polygon order 8, 11, 16, 32 against the round-grain limit (order 32, strain
//           step refined to 2.5e-6): a model change, not a discretisation knob.
//
// Knobs: time step (incline, rocking) / strain per step (biaxial), maximum displacement ratio
// g2, penalty factor (fixed or adaptive) and target penetration g3, open-close limit, rigid vs
// deformable blocks, exact vs linearised rotation, polygon order.
//
//   build/examples/speed_vs_error                       # default run, about 4 minutes
//   build/examples/speed_vs_error --scenes rocking --repeats 1 -o /tmp/sve
//   python3 examples/plot_speed_vs_error.py runs/speed_vs_error
#include <boost/program_options.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "dda/biaxial.h"
#include "dda/dda.h"
#include "dda/errors.h"
#include "dda/hard_case_scenes.h"
#include "dda/solver.h"
#include "dda/verification_scenes.h"

#ifdef DDA_HAVE_SUNDIALS
#include <cvode/cvode.h>
#include <cvode/cvode_diag.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#endif

namespace po = boost::program_options;
using namespace dda;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ------------------------------------------------------------------------------------------
// Knobs and results

struct Knobs {
  std::string family = "base";  // which variation this run belongs to (for the plot's colours)
  double dt = 1e-3;             // time step (s); incline, rocking
  double g2 = 0.01;             // maximum displacement ratio
  double penalty_factor = 100;  // pn / E at the start
  bool adaptive = false;        // adaptive penalty
  double g3 = 4e-4;             // penetration target (adaptive)
  int oc_limit = 8;             // open-close iterations per attempt
  BlockModel model = BlockModel::Rigid;
  bool exact_rotation = true;
  int order = 11;                // polygon order (biaxial)
  double strain_per_step = 2e-5; // biaxial
  LinearSolverKind solver = LinearSolverKind::Auto;  // auto: the block Cholesky below 1,000 unknowns (all these scenes)
};

struct RunResult {
  bool ok = true;
  std::string status = "ok";
  std::vector<double> errors;
  std::vector<double> walls;  // one per repeat (s)
  long steps = 0, oc_iterations = 0, cut_steps = 0, unconverged = 0;
  StageTimes times;
  double wall() const {
    std::vector<double> w = walls;
    std::sort(w.begin(), w.end());
    return w.empty() ? NAN : w[w.size() / 2];
  }
};

void accumulate(RunResult& r, const StepReport& s) {
  ++r.steps;
  r.oc_iterations += s.total_iterations;
  r.cut_steps += s.cuts.empty() ? 0 : 1;
  r.unconverged += s.converged ? 0 : 1;
  r.times.broad_phase += s.times.broad_phase;
  r.times.contact_detect += s.times.contact_detect;
  r.times.pattern += s.times.pattern;
  r.times.assemble_block += s.times.assemble_block;
  r.times.assemble_contact += s.times.assemble_contact;
  r.times.factorize += s.times.factorize;
  r.times.solve += s.times.solve;
  r.times.open_close += s.times.open_close;
  r.times.update += s.times.update;
}

void apply_common(Settings& s, const Knobs& k) {
  s.max_displacement_ratio = k.g2;
  s.penalty_factor = k.penalty_factor;
  s.adaptive_penalty = k.adaptive;
  s.penetration_target = k.g3;
  s.open_close_limit = k.oc_limit;
  s.exact_rotation = k.exact_rotation;
  s.linear_solver = k.solver;
}

// ------------------------------------------------------------------------------------------
// Scene (a): incline

constexpr double kInclineSlope = 30, kInclineFriction = 20, kInclineTime = 1.0;

RunResult run_incline(const Knobs& k) {
  RunResult r;
  Scene scene = scenes::incline(kInclineSlope, kInclineFriction, AnalysisMode::Dynamic);
  apply_common(scene.settings, k);
  scene.settings.time_step = scene.settings.max_time_step = k.dt;
  scene.blocks[1].model = k.model;
  World world(scene);
  const long limit = static_cast<long>(20 * kInclineTime / k.dt) + 20000;  // g2 may cut dt
  while (world.time() < kInclineTime - 1e-9 && r.steps < limit) accumulate(r, world.step());
  const double a = deg_to_rad(kInclineSlope), phi = deg_to_rad(kInclineFriction), t = world.time();
  const double exact = 0.5 * 9.81 * (std::sin(a) - std::cos(a) * std::tan(phi)) * t * t;
  r.errors = {std::abs(scenes::incline_displacement(world, kInclineSlope) - exact) / exact};
  if (world.time() < kInclineTime - 1e-9) {
    r.ok = false;
    r.status = "step limit";
  }
  return r;
}

// ------------------------------------------------------------------------------------------
// Scene (b): Housner's rocking block, reference by CVODE

constexpr double kRockB = 0.1, kRockH = 0.3, kRockG = 9.81;

struct RockingReference {
  double theta0 = 0, alpha = 0, p2 = 0, impact = 0;
  double h = 0;                  // grid spacing of the tabulated solution (s)
  std::vector<double> th, om;    // theta, theta' on the grid t = k h, up to the impact
  std::string integrator;
  double rk4_check = 0;          // largest |theta_cvode - theta_rk4| / theta0 on the grid
  double rk4_impact_check = 0;   // |t_impact difference| / t_impact
  double tolerance_check = 0;    // the same against CVODE at rtol 1e-10
  // Cubic Hermite interpolation of theta (exact to O(h^4)).
  double theta(double t) const {
    if (t <= 0) return th.front();
    const double x = t / h;
    size_t k = static_cast<size_t>(x);
    if (k + 1 >= th.size()) k = th.size() - 2;
    const double s = x - k;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    return h00 * th[k] + h10 * h * om[k] + h01 * th[k + 1] + h11 * h * om[k + 1];
  }
};

// theta'' = -p^2 sin(alpha - theta): classical RK4 with step h, impact by linear interpolation
// refined with one Hermite root bracket (used as a check of CVODE, and as the reference
// where SUNDIALS is missing).
void rocking_rk4(RockingReference& ref, double h, std::vector<double>& th, std::vector<double>& om, double& impact) {
  auto f = [&](double theta, double omega, double& dth, double& dom) {
    dth = omega;
    dom = -ref.p2 * std::sin(ref.alpha - theta);
  };
  double y0 = ref.theta0, y1 = 0;
  th.assign(1, y0);
  om.assign(1, y1);
  impact = NAN;
  for (long k = 0; k < 100000000; ++k) {
    double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
    f(y0, y1, k1a, k1b);
    f(y0 + 0.5 * h * k1a, y1 + 0.5 * h * k1b, k2a, k2b);
    f(y0 + 0.5 * h * k2a, y1 + 0.5 * h * k2b, k3a, k3b);
    f(y0 + h * k3a, y1 + h * k3b, k4a, k4b);
    const double n0 = y0 + h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a), n1 = y1 + h / 6 * (k1b + 2 * k2b + 2 * k3b + k4b);
    if (n0 <= 0) {
      // root of the cubic Hermite between (y0, y1) and (n0, n1) by bisection
      double lo = 0, hi = 1;
      for (int it = 0; it < 200; ++it) {
        const double s = 0.5 * (lo + hi);
        const double v = (1 + 2 * s) * (1 - s) * (1 - s) * y0 + s * (1 - s) * (1 - s) * h * y1 + s * s * (3 - 2 * s) * n0 +
                         s * s * (s - 1) * h * n1;
        (v > 0 ? lo : hi) = s;
      }
      impact = (k + 0.5 * (lo + hi)) * h;
      th.push_back(n0);
      om.push_back(n1);
      return;
    }
    y0 = n0;
    y1 = n1;
    th.push_back(y0);
    om.push_back(y1);
  }
}

#ifdef DDA_HAVE_SUNDIALS
struct CvodeData {
  double p2, alpha;
};
int rocking_rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const CvodeData* d = static_cast<const CvodeData*>(user);
  NV_Ith_S(ydot, 0) = NV_Ith_S(y, 1);
  NV_Ith_S(ydot, 1) = -d->p2 * std::sin(d->alpha - NV_Ith_S(y, 0));
  return 0;
}
int rocking_root(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  g[0] = NV_Ith_S(y, 0);
  return 0;
}
// Integrates to every grid time k h and stops at the impact; returns false on a CVODE failure.
bool rocking_cvode(const RockingReference& ref, double h, double rtol, std::vector<double>& th, std::vector<double>& om,
                   double& impact, std::string& message) {
  static_assert(sizeof(sunrealtype) == sizeof(double), "SUNDIALS must be built in double precision");
  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &ctx) != 0) return false;
#else
  if (SUNContext_Create(nullptr, &ctx) != 0) return false;
#endif
  N_Vector y = N_VNew_Serial(2, ctx);
  NV_Ith_S(y, 0) = ref.theta0;
  NV_Ith_S(y, 1) = 0;
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  CvodeData data{ref.p2, ref.alpha};
  int rootdir = -1;
  bool ok = mem && CVodeInit(mem, rocking_rhs, 0.0, y) == CV_SUCCESS &&
            CVodeSStolerances(mem, rtol, rtol * 1e-2 * ref.theta0) == CV_SUCCESS && CVodeSetUserData(mem, &data) == CV_SUCCESS &&
            CVDiag(mem) == CV_SUCCESS && CVodeSetMaxNumSteps(mem, 1000000) == CV_SUCCESS &&
            CVodeRootInit(mem, 1, rocking_root) == CV_SUCCESS && CVodeSetRootDirection(mem, &rootdir) == CV_SUCCESS;
  th.assign(1, ref.theta0);
  om.assign(1, 0.0);
  impact = NAN;
  for (long k = 1; ok && k < 10000000; ++k) {
    sunrealtype t = 0;
    const int flag = CVode(mem, k * h, y, &t, CV_NORMAL);
    if (flag == CV_ROOT_RETURN) {
      impact = t;
      // the grid point past the impact, for the interpolation of the last interval
      th.push_back(NV_Ith_S(y, 0));
      om.push_back(NV_Ith_S(y, 1));
      break;
    }
    if (flag < 0) {
      message = "CVode returned " + std::to_string(flag);
      ok = false;
      break;
    }
    th.push_back(NV_Ith_S(y, 0));
    om.push_back(NV_Ith_S(y, 1));
  }
  long nsteps = 0;
  if (mem) CVodeGetNumSteps(mem, &nsteps);
  char rt[32];
  std::snprintf(rt, sizeof rt, "%.0e", rtol);
  if (ok) message = std::string("CVODE ") + SUNDIALS_VERSION + " Adams, rtol " + rt + ", " + std::to_string(nsteps) + " steps";
  CVodeFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return ok && std::isfinite(impact);
}
#endif

RockingReference rocking_reference() {
  RockingReference ref;
  ref.alpha = std::atan(kRockB / kRockH);
  ref.theta0 = 0.5 * ref.alpha;
  ref.p2 = 3 * kRockG / (4 * std::hypot(kRockB, kRockH));
  ref.h = 1e-4;
  std::vector<double> th_rk, om_rk;
  double impact_rk = 0;
  rocking_rk4(ref, ref.h / 10, th_rk, om_rk, impact_rk);  // RK4 at 1e-5 s: error ~1e-16
#ifdef DDA_HAVE_SUNDIALS
  std::string message;
  std::vector<double> th_lo, om_lo;
  double impact_lo = 0;
  if (rocking_cvode(ref, ref.h, 1e-12, ref.th, ref.om, ref.impact, message)) {
    ref.integrator = message;
    std::string m2;
    if (rocking_cvode(ref, ref.h, 1e-10, th_lo, om_lo, impact_lo, m2)) {
      for (size_t k = 0; k < std::min(th_lo.size(), ref.th.size()) - 1; ++k)
        ref.tolerance_check = std::max(ref.tolerance_check, std::abs(th_lo[k] - ref.th[k]) / ref.theta0);
    }
    for (size_t k = 0; 10 * k < th_rk.size() - 1 && k < ref.th.size() - 1; ++k)
      ref.rk4_check = std::max(ref.rk4_check, std::abs(th_rk[10 * k] - ref.th[k]) / ref.theta0);
    ref.rk4_impact_check = std::abs(impact_rk - ref.impact) / ref.impact;
    return ref;
  }
  std::fprintf(stderr, "speed_vs_error: CVODE failed (%s); the rocking reference falls back to RK4\n", message.c_str());
#endif
  ref.integrator = "RK4, h = 1e-5 s (SUNDIALS not available)";
  ref.impact = impact_rk;
  for (size_t k = 0; k < th_rk.size(); k += 10) {
    ref.th.push_back(th_rk[k]);
    ref.om.push_back(om_rk[k]);
  }
  if ((th_rk.size() - 1) % 10) {  // keep the point past the impact
    ref.th.push_back(th_rk.back());
    ref.om.push_back(om_rk.back());
  }
  return ref;
}

RunResult run_rocking(const Knobs& k, const RockingReference& ref) {
  RunResult r;
  Scene scene = scenes::rocking_block(kRockB, kRockH, ref.theta0, k.dt);
  apply_common(scene.settings, k);
  scene.blocks[1].model = k.model;
  World world(scene);
  double sum2 = 0, last_theta = scenes::rocking_angle_rad(world), last_t = 0, last_rate = 0, impact = NAN;
  long samples = 0;
  const long limit = static_cast<long>(2 * ref.impact / k.dt) + 100;
  while (r.steps < limit) {
    accumulate(r, world.step());
    const double t = world.time(), theta = scenes::rocking_angle_rad(world);
    if (t <= ref.impact) {
      const double e = theta - ref.theta(t);
      sum2 += e * e;
      ++samples;
    }
    if (theta <= 0 && last_theta > 0) {
      // The contact stops the rotation inside the impact step, so interpolating theta across
      // that step is biased: extrapolate from the last free step with its angular velocity.
      impact = last_rate > 0 ? std::clamp(last_t + last_theta / last_rate, last_t, t)
                             : last_t + (t - last_t) * last_theta / (last_theta - theta);
      break;
    }
    last_theta = theta;
    last_t = t;
    last_rate = world.blocks().velocity[1][kR0];  // d(rotation)/dt = -d(theta)/dt
  }
  const double angle = samples ? std::sqrt(sum2 / samples) / ref.theta0 : NAN;
  if (!std::isfinite(impact)) {
    r.ok = false;
    r.status = "no impact within 2 t_ref";
    impact = world.time();
  }
  r.errors = {angle, std::abs(impact - ref.impact) / ref.impact};
  return r;
}

// ------------------------------------------------------------------------------------------
// Scene (c): biaxial test

struct BiaxialCurve {
  std::vector<double> q, ev;  // on the grid
  double phi_peak = 0;
  long steps = 0;
};

std::vector<double> biaxial_grid(double target, int n = 100) {
  std::vector<double> g;
  for (int k = 1; k <= n; ++k) g.push_back(target * k / n);
  return g;
}

BiaxialConfig biaxial_config(const Knobs& k, double target) {
  BiaxialConfig c;
  c.layout.order = k.order;
  c.particle_model = k.model;
  c.strain_per_step = k.strain_per_step;
  c.protocol = {{ProtocolSegment::Kind::Load, target}};
  c.consolidation_max_steps = 3000;  // the default run needs about 100; a failing one stops early
  apply_common(c.settings, k);
  return c;
}

// The biaxial test driven step by step through BiaxialTest's public controls, so that every
// StepReport (and its stage times) is seen: the same sequence of calls as
// BiaxialTest::consolidate() and run_protocol() for a protocol of one loading segment (checked
// against them once per run of the program, see biaxial_driver_check()).
std::vector<BiaxialSample> drive_biaxial(BiaxialTest& test, RunResult* r) {
  const BiaxialConfig& c = test.config();
  World& world = test.world();
  std::vector<BiaxialSample> history;
  auto servo = [&](double sigma_top) {
    const double h = test.height(), w = test.width();
    if (sigma_top > 0) world.set_point_load(0, Vec2(0, -sigma_top * w));
    world.set_point_load(1, Vec2(c.sigma3 * h, 0));
    world.set_point_load(2, Vec2(-c.sigma3 * h, 0));
  };
  double h0 = 0, w0 = 0;
  bool consolidated = false;
  auto advance = [&](int segment) {
    const StepReport rep = world.step();
    if (r) accumulate(*r, rep);
    BiaxialSample s = test.sample(rep);
    s.segment = segment;
    if (consolidated) {
      s.eps1 = (h0 - s.height) / h0;
      s.eps3 = (w0 - s.width) / w0;
      s.eps_v = 1 - s.height * s.width / (h0 * w0);
    }
    if (!std::isfinite(s.q)) throw SolverError("non-finite deviator at step " + std::to_string(rep.step), rep.step);
    history.push_back(s);
    return std::pair<BiaxialSample, double>(s, rep.max_displacement_ratio);
  };
  world.set_prescribed(test.top_plate(), 1 << kU0 | 1 << kR0, Vec6::Zero());
  int calm = 0;
  for (int k = 0; k < c.consolidation_max_steps && !consolidated; ++k) {
    servo(c.consolidation_stress);
    const auto [s, ratio] = advance(-1);
    const bool stresses = std::abs(s.sigma1 / c.consolidation_stress - 1) < c.consolidation_tolerance &&
                          std::abs(s.sigma3 / c.sigma3 - 1) < c.consolidation_tolerance;
    calm = stresses && ratio < c.equilibrium_displacement ? calm + 1 : 0;
    if (calm >= c.equilibrium_steps) {
      consolidated = true;
      h0 = test.height();
      w0 = test.width();
    }
  }
  if (!consolidated) throw SolverError("consolidation did not reach equilibrium", world.step_count());
  if (c.protocol.size() != 1 || c.protocol[0].kind != ProtocolSegment::Kind::Load)
    throw InputError("drive_biaxial: one loading segment only");
  const double target = c.protocol[0].target, dz = c.strain_per_step * h0;
  const long limit = static_cast<long>(4 * target / c.strain_per_step) + 1000;
  for (long n = 0; history.back().eps1 < target; ++n) {
    if (n > limit) throw SolverError("loading did not reach its target", world.step_count());
    Vec6 rate = Vec6::Zero();
    rate[kV0] = -dz / world.time_step();
    world.set_prescribed(test.top_plate(), 1 << kU0 | 1 << kV0 | 1 << kR0, rate);
    servo(0);
    advance(0);
  }
  return history;
}

// Runs the test and samples q and eps_v on the eps1 grid (linear interpolation in eps1).
BiaxialCurve curve_of(const std::vector<BiaxialSample>& history, double sigma3, double target) {
  BiaxialCurve out;
  std::vector<const BiaxialSample*> shear;
  for (const BiaxialSample& s : history)
    if (s.segment >= 0) shear.push_back(&s);
  out.phi_peak = summarize(history, sigma3).phi_peak_deg;
  out.steps = static_cast<long>(history.size());
  size_t j = 1;
  for (double e : biaxial_grid(target)) {
    while (j + 1 < shear.size() && shear[j]->eps1 < e) ++j;
    const BiaxialSample* a = shear[j - 1];
    const BiaxialSample* b = shear[j];
    const double w = b->eps1 > a->eps1 ? std::clamp((e - a->eps1) / (b->eps1 - a->eps1), 0.0, 1.0) : 1.0;
    out.q.push_back((1 - w) * a->q + w * b->q);
    out.ev.push_back((1 - w) * a->eps_v + w * b->eps_v);
  }
  return out;
}

BiaxialCurve run_biaxial_curve(const Knobs& k, double target, RunResult* r) {
  BiaxialTest test(biaxial_config(k, target));
  return curve_of(drive_biaxial(test, r), test.config().sigma3, target);
}

// The step-by-step driver must reproduce BiaxialTest::consolidate() + run_protocol() exactly.
bool biaxial_driver_check(const Knobs& k, double target, std::string& message) {
  BiaxialTest official(biaxial_config(k, target));
  official.consolidate();
  official.run_protocol();
  BiaxialTest mine(biaxial_config(k, target));
  const std::vector<BiaxialSample> h = drive_biaxial(mine, nullptr);
  bool same = h.size() == official.history().size();
  for (size_t i = 0; same && i < h.size(); ++i)
    same = h[i].q == official.history()[i].q && h[i].eps1 == official.history()[i].eps1 && h[i].eps_v == official.history()[i].eps_v;
  message = same ? "the step-by-step driver reproduces BiaxialTest::consolidate() + run_protocol() bit for bit (" +
                       std::to_string(h.size()) + " steps)"
                 : "WARNING: the step-by-step driver differs from BiaxialTest (" + std::to_string(h.size()) + " vs " +
                       std::to_string(official.history().size()) + " steps): biaxial.cpp changed; update drive_biaxial()";
  return same;
}

// Errors of a curve against the reference: {L2(q) / max|q_ref|, L2(eps_v) / max|eps_v_ref|, |dphi| (deg)}.
std::vector<double> biaxial_errors(const BiaxialCurve& c, const BiaxialCurve& ref) {
  double sq = 0, se = 0, mq = 0, me = 0;
  for (size_t k = 0; k < ref.q.size(); ++k) {
    sq += (c.q[k] - ref.q[k]) * (c.q[k] - ref.q[k]);
    se += (c.ev[k] - ref.ev[k]) * (c.ev[k] - ref.ev[k]);
    mq = std::max(mq, std::abs(ref.q[k]));
    me = std::max(me, std::abs(ref.ev[k]));
  }
  const double n = static_cast<double>(ref.q.size());
  return {std::sqrt(sq / n) / mq, std::sqrt(se / n) / me, std::abs(c.phi_peak - ref.phi_peak)};
}

// The one-knob variations of a run of the small scenes: deformable instead of rigid, linear
// instead of exact rotation, open-close limit 2, (g2 = 0.001,) adaptive penalty, and CHOLMOD
// instead of the LDL^T that Auto picks at this size (when the library has CHOLMOD).
std::vector<Knobs> one_knob_variations(const Knobs& k, bool with_g2) {
  std::vector<Knobs> out;
  auto vary = [&](const char* family, const std::function<void(Knobs&)>& change) {
    Knobs v = k;
    v.family = family;
    change(v);
    out.push_back(v);
  };
  vary("deformable", [](Knobs& v) { v.model = BlockModel::Deformable; });
  vary("linear rot", [](Knobs& v) { v.exact_rotation = false; });
  vary("oc limit 2", [](Knobs& v) { v.oc_limit = 2; });
  if (with_g2) vary("g2 0.001", [](Knobs& v) { v.g2 = 0.001; });
  vary("adaptive pn", [](Knobs& v) { v.adaptive = true; });
  if (cholmod_available()) vary("cholmod", [](Knobs& v) { v.solver = LinearSolverKind::CholmodSupernodal; });
  return out;
}

// ------------------------------------------------------------------------------------------
// Output

struct SceneTable {
  std::string scene;
  std::vector<std::string> error_names;
  std::vector<std::pair<Knobs, RunResult>> rows;
  std::vector<std::string> notes;  // written as comment lines at the top of the CSV
};

std::string knob_summary(const std::string& scene, const Knobs& k) {
  std::ostringstream s;
  if (scene.rfind("biaxial", 0) == 0) s << "sps " << k.strain_per_step << " n " << k.order;
  else s << "dt " << k.dt;
  s << " g2 " << k.g2 << " pf " << k.penalty_factor << (k.adaptive ? " adapt g3 " : " fixed") ;
  if (k.adaptive) s << k.g3;
  s << " oc " << k.oc_limit << " " << (k.model == BlockModel::Rigid ? "rigid" : "deformable") << " "
    << (k.exact_rotation ? "exact" : "linear") << " " << to_string(k.solver);
  return s.str();
}

void write_csv(const SceneTable& t, const std::string& dir) {
  const std::string path = dir + "/" + t.scene + ".csv";
  std::ofstream f(path);
  for (const std::string& n : t.notes) f << "# " << n << "\n";
  f << "scene,family,dt,g2,penalty_factor,adaptive_penalty,penetration_target,oc_limit,model,rotation,order,strain_per_step,"
       "solver";
  for (const std::string& e : t.error_names) f << "," << e;
  f << ",wall_s,wall_min_s,wall_max_s,repeats,steps,oc_iterations,cut_steps,unconverged,t_broad_phase,t_contact_detect,"
       "t_pattern,t_assemble_block,t_assemble_contact,t_factorize,t_solve,t_open_close,t_update,status\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  for (const auto& [k, r] : t.rows) {
    f << t.scene << "," << k.family << "," << num(k.dt) << "," << num(k.g2) << "," << num(k.penalty_factor) << ","
      << (k.adaptive ? 1 : 0) << "," << num(k.g3) << "," << k.oc_limit << ","
      << (k.model == BlockModel::Rigid ? "rigid" : "deformable") << "," << (k.exact_rotation ? "exact" : "linear") << ","
      << k.order << "," << num(k.strain_per_step) << "," << to_string(k.solver);
    for (double e : r.errors) f << "," << num(e);
    const auto [mn, mx] = std::minmax_element(r.walls.begin(), r.walls.end());
    f << "," << num(r.wall()) << "," << num(*mn) << "," << num(*mx) << "," << r.walls.size() << "," << r.steps << ","
      << r.oc_iterations << "," << r.cut_steps << "," << r.unconverged << "," << num(r.times.broad_phase) << ","
      << num(r.times.contact_detect) << "," << num(r.times.pattern) << "," << num(r.times.assemble_block) << "," << num(r.times.assemble_contact) << ","
      << num(r.times.factorize) << "," << num(r.times.solve) << "," << num(r.times.open_close) << ","
      << num(r.times.update) << "," << r.status << "\n";
  }
  std::printf("  wrote %s (%zu runs)\n", path.c_str(), t.rows.size());
}

void print_table(const SceneTable& t) {
  std::printf("\n== %s ==\n", t.scene.c_str());
  for (const std::string& n : t.notes) std::printf("  %s\n", n.c_str());
  std::printf("  %-12s %-64s", "family", "knobs");
  for (const std::string& e : t.error_names) std::printf(" %12s", e.c_str());
  std::printf(" %10s %7s %8s %5s %s\n", "wall_ms", "steps", "oc_its", "cuts", "status");
  for (const auto& [k, r] : t.rows) {
    std::printf("  %-12s %-64s", k.family.c_str(), knob_summary(t.scene, k).c_str());
    for (double e : r.errors) std::printf(" %12.3e", e);
    std::printf(" %10.2f %7ld %8ld %5ld %s\n", 1e3 * r.wall(), r.steps, r.oc_iterations, r.cut_steps, r.status.c_str());
  }
}

// Runs `fn` `repeats` times; the result of the first run, the wall times of all.
RunResult timed(int repeats, const std::function<RunResult()>& fn) {
  RunResult first;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = Clock::now();
    RunResult r;
    try {
      r = fn();
    } catch (const std::exception& e) {
      r.ok = false;
      r.status = std::string("error: ") + e.what();
      std::replace(r.status.begin(), r.status.end(), ',', ';');
      std::replace(r.status.begin(), r.status.end(), '\n', ' ');
    }
    const double w = seconds_since(t0);
    if (k == 0) first = r;
    else if (r.errors != first.errors) first.status += " (repeat differs)";
    first.walls.push_back(w);
    if (!first.ok) break;  // a failing run is not repeated
  }
  return first;
}

}  // namespace

int run(int argc, char** argv) {
  std::string out = "runs/speed_vs_error", scene_list = "incline,rocking,biaxial,biaxial_order";
  int repeats = 3, biaxial_repeats = 3;
  double biaxial_target = 0.005;
  long reference_max_steps = 70000;
  double reference_g3_factor = 1;
  bool reference_fixed_penalty = false;
  bool quick = false;
  po::options_description opt("speed_vs_error: error against wall time over grids of knobs, one CSV per scene");
  opt.add_options()("help,h", "show this help")
      ("out,o", po::value(&out)->default_value(out), "folder for the CSV files")
      ("scenes", po::value(&scene_list)->default_value(scene_list), "comma-separated: incline, rocking, biaxial, biaxial_order")
      ("repeats", po::value(&repeats)->default_value(repeats), "timed runs per point (median); incline and rocking")
      ("biaxial-repeats", po::value(&biaxial_repeats)->default_value(biaxial_repeats), "timed runs per point, biaxial scenes")
      ("biaxial-target", po::value(&biaxial_target)->default_value(biaxial_target), "axial strain the biaxial protocol loads to (-)")
      ("reference-max-steps", po::value(&reference_max_steps)->default_value(reference_max_steps),
       "biaxial: the reference's strain step is halved until the convergence check passes or the next level would "
       "take more steps than this")
      ("reference-g3-factor", po::value(&reference_g3_factor)->default_value(reference_g3_factor),
       "biaxial: each reference level also multiplies the penetration target g3 by this (1: the paper's contact "
       "model, g3 = 4e-4, at every level; < 1 refines the penalty too, toward rigid contacts)")
      ("reference-fixed-penalty", po::bool_switch(&reference_fixed_penalty),
       "biaxial: the reference levels keep pn = 100 E fixed instead of the adaptive rule (which updates pn once per "
       "step, so that the contact model itself depends on the step count)")
      ("quick", po::bool_switch(&quick), "smaller grids (a smoke run)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opt), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "speed_vs_error: %s\n", e.what());
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return 0;
  }
  if (repeats < 1 || biaxial_repeats < 1) {
    std::fprintf(stderr, "speed_vs_error: --repeats must be at least 1\n");
    return 2;
  }
  auto wanted = [&](const std::string& s) { return ("," + scene_list + ",").find("," + s + ",") != std::string::npos; };
  {
    std::stringstream names(scene_list);
    int known = 0;
    for (std::string name; std::getline(names, name, ',');) {
      if (name != "incline" && name != "rocking" && name != "biaxial" && name != "biaxial_order") {
        std::fprintf(stderr, "speed_vs_error: --scenes: no scene '%s' (incline, rocking, biaxial, biaxial_order)\n",
                     name.c_str());
        return 2;
      }
      ++known;
    }
    if (known == 0) {
      std::fprintf(stderr, "speed_vs_error: --scenes names no scene\n");
      return 2;
    }
  }
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made) {
    std::fprintf(stderr, "speed_vs_error: cannot create the output folder %s: %s\n", out.c_str(), made.message().c_str());
    return 2;
  }
  const auto t_start = Clock::now();
  std::string cpu = "unknown CPU";
  {
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);)
      if (line.rfind("model name", 0) == 0) {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
  }
  const std::string machine = "single thread on " + cpu + ", wall time = median of " + std::to_string(repeats) + " runs (" +
                              std::to_string(biaxial_repeats) + " for the biaxial scenes)";
  std::printf("speed_vs_error: %s; output %s\n", machine.c_str(), out.c_str());

  // ---- (a) incline ----
  if (wanted("incline")) {
    SceneTable t{"incline", {"err_displacement"}, {}, {machine}};
    t.notes.push_back("block on a 30 deg incline, friction 20 deg, dynamic, d(t = 1 s) against g (sin a - cos a tan phi) t^2 / 2");
    const std::vector<double> dts = quick ? std::vector<double>{1e-3, 1e-2} : std::vector<double>{1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
    const std::vector<double> pfs = quick ? std::vector<double>{100} : std::vector<double>{1, 10, 100, 1e3, 1e4};
    std::vector<Knobs> runs;
    for (double dt : dts)
      for (double pf : pfs) {
        Knobs k;
        k.family = "dt x penalty";
        k.dt = dt;
        k.penalty_factor = pf;
        runs.push_back(k);
      }
    for (double dt : dts) {
      Knobs k;
      k.dt = dt;
      for (const Knobs& x : one_knob_variations(k, true)) runs.push_back(x);
    }
    for (const Knobs& k : runs) t.rows.emplace_back(k, timed(repeats, [&] { return run_incline(k); }));
    print_table(t);
    write_csv(t, out);
  }

  // ---- (b) rocking ----
  if (wanted("rocking")) {
    const auto t0 = Clock::now();
    const RockingReference ref = rocking_reference();
    SceneTable t{"rocking", {"err_angle", "err_impact_time"}, {}, {machine}};
    char note[400], checks[160] = "no CVODE: the checks against it are not available";
    if (ref.integrator.rfind("CVODE", 0) == 0)
      std::snprintf(checks, sizeof checks, "check against RK4 h = 1e-5 s: theta %.1e theta0, impact %.1e; CVODE rtol 1e-10 vs "
                    "1e-12: %.1e theta0", ref.rk4_check, ref.rk4_impact_check, ref.tolerance_check);
    std::snprintf(note, sizeof note,
                  "Housner block b = %.2f m h = %.2f m, alpha = %.6f rad, theta0 = %.6f rad, p = %.6f 1/s; reference %s "
                  "(%.3f s): impact at %.9f s; %s",
                  kRockB, kRockH, ref.alpha, ref.theta0, std::sqrt(ref.p2), ref.integrator.c_str(), seconds_since(t0),
                  ref.impact, checks);
    t.notes.push_back(note);
    {
      std::ofstream f(out + "/rocking_reference.csv");
      f << "# " << note << "\nt,theta,omega\n";
      for (size_t k = 0; k < ref.th.size(); ++k) f << k * ref.h << "," << ref.th[k] << "," << ref.om[k] << "\n";
    }
    const std::vector<double> dts = quick ? std::vector<double>{1e-3} : std::vector<double>{5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3};
    const std::vector<double> pfs = quick ? std::vector<double>{100} : std::vector<double>{10, 100, 1e3, 1e4};
    std::vector<Knobs> runs;
    for (double dt : dts)
      for (double pf : pfs) {
        Knobs k;
        k.family = "dt x penalty";
        k.dt = dt;
        k.penalty_factor = pf;
        runs.push_back(k);
      }
    for (double dt : dts) {
      Knobs k;
      k.dt = dt;
      for (const Knobs& x : one_knob_variations(k, false)) runs.push_back(x);
    }
    for (const Knobs& k : runs) t.rows.emplace_back(k, timed(repeats, [&] { return run_rocking(k, ref); }));
    print_table(t);
    write_csv(t, out);
  }

  // ---- (c) biaxial: knobs around the paper's defaults, against a refined reference ----
  // The reference is refined (strain step halved) until its two finest levels differ by less
  // than a tenth of the smallest error of the runs against it, or until the next level would
  // take more than --reference-max-steps steps; the runs' curves are kept, so each refinement
  // only re-measures the errors.
  auto biaxial_scene_study = [&](const std::string& name, int reference_order, double reference_sps, const std::vector<Knobs>& runs) {
    Knobs base;
    base.g2 = 0.005;
    base.adaptive = true;
    base.model = BlockModel::Deformable;
    base.order = reference_order;
    std::string driver_note;
    biaxial_driver_check(base, biaxial_target, driver_note);
    std::printf("  %s\n", driver_note.c_str());
    SceneTable t{name, {"err_q_l2", "err_ev_l2", "err_phi_peak_deg"}, {}, {machine}};
    std::vector<BiaxialCurve> curves(runs.size());
    for (size_t i = 0; i < runs.size(); ++i) {
      t.rows.emplace_back(runs[i], timed(biaxial_repeats, [&] {
                            RunResult r;
                            curves[i] = run_biaxial_curve(runs[i], biaxial_target, &r);
                            // a fingerprint of the curve until the reference is known, so that timed()
                            // still sees a repeat that differs
                            double sq = 0, se = 0;
                            for (size_t g = 0; g < curves[i].q.size(); ++g) {
                              sq += curves[i].q[g];
                              se += curves[i].ev[g];
                            }
                            r.errors = {sq, se, curves[i].phi_peak};
                            return r;
                          }));
    }
    // In the polygon-order study the run of the reference's own order measures the step error of
    // that model, the others the model change: the check is against the latter.
    const bool order_study = name == "biaxial_order";
    Knobs finer = base;
    finer.strain_per_step = 2 * reference_sps;
    finer.g3 = base.g3 / reference_g3_factor;
    finer.adaptive = !reference_fixed_penalty;
    BiaxialCurve ref = run_biaxial_curve(finer, biaxial_target, nullptr), lvl;
    std::vector<double> level_diff, smallest(3);
    double t_ref = 0;
    std::vector<std::string> levels;
    for (;;) {
      lvl = std::move(ref);
      finer.strain_per_step /= 2;
      finer.g3 *= reference_g3_factor;
      const auto t0 = Clock::now();
      ref = run_biaxial_curve(finer, biaxial_target, nullptr);
      t_ref = seconds_since(t0);
      level_diff = biaxial_errors(lvl, ref);
      for (size_t i = 0; i < runs.size(); ++i)
        if (t.rows[i].second.ok) t.rows[i].second.errors = biaxial_errors(curves[i], ref);
      bool passed = true;
      for (size_t e = 0; e < 3; ++e) {
        smallest[e] = INFINITY;
        for (const auto& [k, r] : t.rows)
          if (r.ok && r.errors[e] > 0 && !(order_study && k.order == reference_order)) smallest[e] = std::min(smallest[e], r.errors[e]);
        passed = passed && level_diff[e] < 0.1 * smallest[e];
      }
      char lv[240];
      std::snprintf(lv, sizeof lv, "reference level strain step %.4g, g3 %.3g: %ld steps, %.1f s; differs from the level above by "
                    "q %.2e, eps_v %.2e, phi %.2e deg", finer.strain_per_step, finer.g3, ref.steps, t_ref, level_diff[0],
                    level_diff[1], level_diff[2]);
      levels.push_back(lv);
      std::printf("  %s\n", lv);
      if (passed || 2 * ref.steps > reference_max_steps) break;
    }
    char note[500];
    std::snprintf(note, sizeof note,
                  "biaxial test, order %d, load to eps1 = %.3g %%; reference: the contact model pn0 = 100 E %s "
                  "with g3 = %.3g (the paper's: adaptive, 4e-4) and the strain step refined to %.3g (%ld steps, %.1f s), "
                  "phi_peak %.4f deg; the level above (strain step %.3g) differs by q %.2e, eps_v %.2e, phi %.2e deg",
                  reference_order, 100 * biaxial_target, finer.adaptive ? "adaptive" : "fixed", finer.g3, finer.strain_per_step, ref.steps, t_ref, ref.phi_peak,
                  2 * finer.strain_per_step, level_diff[0], level_diff[1], level_diff[2]);
    t.notes.push_back(note);
    t.notes.push_back(driver_note);
    for (const std::string& l : levels) t.notes.push_back(l);
    {
      char ld[200];
      std::snprintf(ld, sizeof ld, "level_difference err_q_l2=%.3e err_ev_l2=%.3e err_phi_peak_deg=%.3e", level_diff[0],
                    level_diff[1], level_diff[2]);
      t.notes.push_back(ld);  // the plot draws 10 x these: smaller errors are not resolved by the reference
    }
    {
      std::ofstream f(out + "/" + name + "_reference.csv");
      f << "# " << note << "\neps1,q,eps_v,q_level_above,eps_v_level_above\n";
      const auto grid = biaxial_grid(biaxial_target);
      for (size_t k = 0; k < grid.size(); ++k)
        f << grid[k] << "," << ref.q[k] << "," << ref.ev[k] << "," << lvl.q[k] << "," << lvl.ev[k] << "\n";
    }
    // The convergence check of the protocol: the two finest levels should differ by less than a
    // tenth of the smallest error reported.
    for (size_t e = 0; e < 3; ++e) {
      char c[360];
      std::snprintf(c, sizeof c, "convergence check %s: finest levels differ by %.2e, smallest error reported%s %.2e: %s",
                    t.error_names[e].c_str(), level_diff[e], order_study ? " (other orders)" : "", smallest[e],
                    level_diff[e] < 0.1 * smallest[e]
                        ? "passed (< 1/10)"
                        : "NOT passed (>= 1/10 of the smallest error; errors below 10 x the level difference are not "
                          "resolved by this reference, and the next level would exceed --reference-max-steps)");
      t.notes.push_back(c);
    }
    print_table(t);
    write_csv(t, out);
  };

  if (wanted("biaxial")) {
    Knobs base;
    base.g2 = 0.005;
    base.adaptive = true;
    base.model = BlockModel::Deformable;
    base.order = 11;
    base.family = "paper default";
    std::vector<Knobs> runs{base};
    const std::vector<double> spss = quick ? std::vector<double>{4e-5} : std::vector<double>{8e-5, 4e-5, 2e-5, 1e-5};
    const std::vector<double> pfs = quick ? std::vector<double>{100} : std::vector<double>{10, 100, 1000};
    for (double sps : spss)
      for (double pf : pfs) {
        Knobs k = base;
        k.family = "sps x pn0";  // adaptive penalty from pn0 = pf E
        k.strain_per_step = sps;
        k.penalty_factor = pf;
        if (!(sps == base.strain_per_step && pf == base.penalty_factor)) runs.push_back(k);
      }
    if (!quick) {
      for (double g3 : {1.6e-3, 1e-4, 2.5e-5}) {
        Knobs k = base;
        k.family = "g3";
        k.g3 = g3;
        runs.push_back(k);
      }
      for (double pf : {100.0, 1000.0}) {
        Knobs k = base;
        k.family = "fixed pn";
        k.adaptive = false;
        k.penalty_factor = pf;
        runs.push_back(k);
      }
      for (double g2 : {0.0025, 0.01, 0.02}) {
        Knobs k = base;
        k.family = "g2";
        k.g2 = g2;
        runs.push_back(k);
      }
      for (int oc : {3, 20}) {
        Knobs k = base;
        k.family = "oc limit";
        k.oc_limit = oc;
        runs.push_back(k);
      }
      if (cholmod_available())
        for (double sps : {4e-5, 2e-5}) {
          Knobs c = base;
          c.family = "cholmod";
          c.solver = LinearSolverKind::CholmodSupernodal;
          c.strain_per_step = sps;
          runs.push_back(c);
        }
      for (double sps : {4e-5, 2e-5, 1e-5}) {
        Knobs r = base;
        r.family = "rigid";
        r.model = BlockModel::Rigid;
        r.strain_per_step = sps;
        runs.push_back(r);
        Knobs l = base;
        l.family = "linear rot";
        l.exact_rotation = false;
        l.strain_per_step = sps;
        runs.push_back(l);
      }
    }
    biaxial_scene_study("biaxial", 11, quick ? 5e-6 : 6.25e-7, runs);
  }
  if (wanted("biaxial_order")) {
    Knobs base;
    base.g2 = 0.005;
    base.adaptive = true;
    base.model = BlockModel::Deformable;
    base.family = "order";
    std::vector<Knobs> runs;
    for (int n : quick ? std::vector<int>{8, 32} : std::vector<int>{8, 11, 16, 32}) {
      Knobs k = base;
      k.order = n;
      k.family = "order " + std::to_string(n);
      runs.push_back(k);
    }
    biaxial_scene_study("biaxial_order", 32, quick ? 1e-5 : 2.5e-6, runs);
  }
  std::printf("\nspeed_vs_error: done in %.1f s\n", seconds_since(t_start));
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a failed write or a refused scene: said, not aborted
    std::fprintf(stderr, "speed_vs_error: %s\n", e.what());
    return 1;
  }
}
