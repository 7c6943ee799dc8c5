// SPDX-License-Identifier: MIT
/// @file
/// The scene: everything a simulation starts from, as plain data. A World is built from a
/// Scene (World::World validates it); the scene itself is never modified by a run.
/// Units: SI (m, s, kg, Pa, N per metre of thickness); angles in degrees where named *_deg.
#pragma once
#include <string>
#include <vector>

#include "dda/types.h"

namespace dda {

/// Elastic and inertial properties of block material.
struct Material {
  std::string name = "default";
  double youngs_modulus = 1e9;  ///< E (Pa), > 0
  double poisson_ratio = 0.25;  ///< nu, in (-1, 0.5)
  double density = 2650;        ///< rho (kg/m^3), > 0
};

/// Mohr-Coulomb properties of a joint between two blocks (paper eq. 4).
struct JointProperties {
  double friction_deg = 0;     ///< phi (deg), in [0, 90)
  double cohesion = 0;         ///< c (Pa); contact carries c * L_c, L_c = half the reference edge
  double tensile_strength = 0; ///< (Pa); a bonded contact carries tension up to t * L_c
  bool contact_enabled = true;  ///< false: blocks of these groups never interact (e.g. plates)
};

/// Joint properties between blocks of joint groups a and b (order does not matter).
struct JointRule {
  int group_a = 0, group_b = 0;
  JointProperties joint;
};

/// A factor that varies in time (a load ramp, a motion that starts and stops): linear between
/// the points (time[k] s, factor[k]), times strictly increasing, held at the first factor before
/// the first time and at the last after the last. Empty: 1 at all times. A ramp to full load over
/// T then hold: {{0, T}, {0, 1}}. Scene files: "schedule": [[t0, f0], [t1, f1], ...].
struct TimeTable {
  std::vector<double> time;    ///< (s), strictly increasing
  std::vector<double> factor;  ///< (-), one per time
  /// The factor at time t (s).
  double at(double t) const;
  /// The factor averaged over [t0, t1] (s; exact for the linear pieces): what scales a rate
  /// over a step, so the distance moved is the integral of the scheduled rate.
  double mean(double t0, double t1) const;
  bool empty() const { return time.empty(); }
};
/// What is wrong with a table ("" if nothing): sizes that differ, a non-finite entry, times
/// that do not increase (naming the point).
std::string time_table_problem(const TimeTable& table);

struct BlockSpec {
  std::vector<Vec2> vertices;  ///< V by 2 vertex coordinates (m), counter-clockwise
  int material = 0;            ///< index into Scene::materials
  int joint_group = 0;         ///< selects JointProperties through Scene::joints
  BlockModel model = BlockModel::Deformable;
  /// Prescribed unknowns: bit k set (k = Dof index) means unknown k is not solved for but
  /// moves by prescribed_rate[k] * dt each step (m/s for u0, v0; rad/s for r0; 1/s for
  /// strains). Used for plates: a rigid plate free only in y has bits u0 and r0 set.
  std::uint8_t prescribed_dofs = 0;
  Vec6 prescribed_rate = Vec6::Zero();
  TimeTable rate_schedule{};  ///< scales prescribed_rate in time (empty: constant)
  Vec6 initial_velocity = Vec6::Zero();  ///< D-rate (m/s, rad/s, 1/s); dynamic mode only
  Vec3 initial_stress = Vec3::Zero();    ///< sigma_x, sigma_y, tau_xy (Pa), tension positive
};

/// A force applied at a material point of a block, moving with it.
struct PointLoad {
  int block = 0;
  Vec2 point = Vec2::Zero();  ///< (m), where the load acts at the start
  Vec2 force = Vec2::Zero();  ///< (N per metre of thickness)
  TimeTable schedule{};       ///< scales force in time: force * schedule.at(end of the step)
};

/// A material point tied by a stiff spring to an anchor (Shi's fixed point). The anchor
/// starts at `point` and moves with `velocity` (m/s): zero gives a fixed point, non-zero a
/// prescribed displacement. Spring stiffness: Settings::fixed_point_penalty_factor * E_max.
struct AnchoredPoint {
  int block = 0;
  Vec2 point = Vec2::Zero();     ///< (m)
  Vec2 velocity = Vec2::Zero();  ///< (m/s)
  TimeTable schedule{};          ///< scales velocity in time (empty: constant)
  /// How far the anchor moves over the step [t0, t0 + dt] (m): the scheduled velocity's mean times dt.
  Vec2 step_motion(double t0, double dt) const { return velocity * (schedule.mean(t0, t0 + dt) * dt); }
};

/// The factorisation of the global system K D = F (dda/solver.h). Auto: the block Cholesky
/// (BlockCholesky) below kAutoCholmodUnknowns (1,000) unknowns, CHOLMOD supernodal from there up
/// (Eigen's LDL^T there when the library was built without CHOLMOD; LDL^T everywhere when it was
/// built with DDA_DEFAULT_SOLVER_LDLT).
enum class LinearSolverKind { Auto, EigenLdlt, CholmodSupernodal, BlockCholesky };
const char* to_string(LinearSolverKind k);  // "auto", "ldlt", "cholmod", "blocks" (the scene-file names)
/// The kind named `name` (one of to_string's names) into `out`; false for any other name.
bool parse_linear_solver(const std::string& name, LinearSolverKind& out);

/// Fill-reducing ordering of the CHOLMOD path: METIS nested dissection, AMD or CHOLMOD's nested
/// dissection (NESDIS) on the block graph, or CHOLMOD's own choice on the scalar graph.
enum class FillOrdering { BlockMetis, BlockAmd, BlockNesdis, Scalar };
const char* to_string(FillOrdering o);  // "metis", "amd", "nesdis", "scalar" (the scene-file names)
/// The ordering named `name` (one of to_string's names) into `out`; false for any other name.
bool parse_fill_ordering(const std::string& name, FillOrdering& out);

/// Switches for diagnosing and measuring the linear solver and the open-close iteration. They
/// change how an answer is reached, or what is printed, never the model: the defaults are what
/// every run uses, and the ones marked "same bits" leave every number as it is. A World takes
/// them when it is made. Scene files: "settings": {"diagnostics": {...}}, written only when one
/// differs from its default.
struct SolverDiagnostics {
  bool trace_solver = false;      ///< print every analysis, factorisation, update and copy to stderr
  bool trace_open_close = false;  ///< print every open-close iteration's state changes to stderr
  /// CHOLMOD path: the fill-reducing ordering (metis measured the fastest at 5,495 particles;
  /// another ordering changes the factor's round-off).
  FillOrdering fill_ordering = FillOrdering::BlockMetis;
  /// CHOLMOD path: a supernodal factor from this ratio of flops to nnz(L) up, else simplicial
  /// (0: kSupernodalSwitch, dda/solver.h; CHOLMOD's own default is 40).
  double supernodal_switch = 0;
  bool low_rank_updates = true;  ///< CHOLMOD path: contact changes as low-rank updates where they pay
  /// CHOLMOD path: > 0 replaces the update rule (path work against flops) by this fixed largest
  /// rank, in springs (0: the rule).
  int update_max_rank = 0;
  /// CHOLMOD path: the engine's supernodal factorisation (false: cholmod_factorize for every
  /// factor; other last bits, the same answer).
  bool own_supernodal_factorization = true;
  /// CHOLMOD path: > 0, the BLAS threads under every numeric factorisation (a threaded BLAS,
  /// dda/solver.h: more than 1 gives other last bits, and an InputError at the factorisation
  /// when the BLAS cannot run them); 0: one, the engine's rule. For measuring cholmod_factorize,
  /// whose only parallelism is the BLAS's, at its best.
  int factor_blas_threads = 0;
  /// CHOLMOD path: allocate every factor's values afresh and let CHOLMOD copy and convert them
  /// for the updates, instead of the engine's kept arrays (same bits).
  bool fresh_factor_memory = false;
  /// CHOLMOD path: analyse a new pattern on a second thread from the moment it is built (false:
  /// at the factorisation; same bits).
  bool analysis_ahead = true;
  bool operator==(const SolverDiagnostics&) const = default;
};

struct Settings {
  AnalysisMode mode = AnalysisMode::Static;
  /// Dynamic mode: the fraction of a block's end-of-step velocity carried into the next step
  /// (Shi's dynamic parameter; 1 = undamped dynamics, below 1 a velocity damping that lets a
  /// quasi-static run move like a damped dynamic one). Static modes carry none, whatever this is.
  double velocity_ratio = 1.0;
  ElasticModel elastic = ElasticModel::PlaneStrain;
  Vec2 gravity = Vec2::Zero();  ///< body acceleration (m/s^2), e.g. (0, -9.81)

  /// Time step. In static mode dt is a pseudo-time: it scales the inertia regulariser
  /// 2M/dt^2 and the prescribed motions (rate * dt).
  double time_step = 1e-3;          ///< initial dt (s)
  double max_time_step = 1e-3;      ///< g1: dt never exceeds this (s)
  double max_displacement_ratio = 0.01;  ///< g2: target largest vertex move per step / w0
  bool adapt_time_step = true;      ///< grow dt (x1.3 at most) / shrink it to hold g2
  /// Growth held by the open-close loop (0: off, [N]'s rule). With N > 0, dt does not grow
  /// after a step that needed more than N open-close iterations or more than one attempt (a dt
  /// cut, or a retry with pn x 10): it stays as it was, and shrinks as before when the
  /// displacement ratio asks.
  /// [N]'s rule alone grows dt x 1.3 a step until the open-close loop fails, cuts it x 0.3 and
  /// grows it again; in a dense 5,495-grain loading that cycle has a cut every 4-5 steps, each
  /// redoing the step (docs/performance.md, "The time-step hold"). A numerical choice like dt itself: it changes
  /// the path a run takes (in static mode dt scales the inertia regulariser 2M/dt^2).
  int time_step_hold_iterations = 0;
  /// Prediction of a step's contact states (CHOLMOD path, 1,000 unknowns and up; 0: off): before
  /// the first solve of an attempt, this many conjugate-gradient iterations on K D = F,
  /// preconditioned by the last full factorisation (the last step's), give a trial displacement
  /// from which the open-close rules pick the states the attempt's factorisation is made at.
  /// The largest low-rank update of a step (the 600-900 contacts that change state in the first
  /// iteration at 5,500 grains) then mostly goes (docs/performance.md).
  /// The loop converges by the same rules; it may settle on another of the states they allow.
  /// Only in jammed packings (mean coordination 3 or more: the solver's prediction).
  int prediction_iterations = 6;
  /// Threads a step keeps busy, the calling one included (1 to kMaxThreads, dda/tasks.h): the
  /// size of the World's own ThreadPool. Its tasks: the second half of the contact detection
  /// (from 2,000 candidate pairs), the symbolic analysis and the factor's copy made ahead of
  /// the factorisation (the CHOLMOD path, from 1,000 unknowns), and the independent subtrees
  /// of a supernodal factorisation (the BLAS under them on one thread each). The bits do not
  /// depend on the count. The paper's 50 grains hand nothing over. 1: everything on the
  /// calling thread, for ensembles of one process per core (docs/engine.md, "Threads").
  int threads = 2;

  /// Penalty (paper eq. 5-6): pn = penalty_factor * E_max at the first step; then, if
  /// adaptive, pn <- max(pm / penetration_target, 1/3) pn after each step, pm = largest
  /// penetration / w0. Shear spring ks = shear_stiffness_ratio * pn.
  double penalty_factor = 100;
  bool adaptive_penalty = true;
  double penetration_target = 4e-4;  ///< g3 (dimensionless, times w0)
  double shear_stiffness_ratio = 0.4;
  double fixed_point_penalty_factor = 1e4;  ///< anchored-point spring = factor * E_max (N/m^2)

  /// Contact search. 0 means Shi's default: d0 = 2.5 g2 w0.
  double search_distance = 0;         ///< d0 (m)
  double angle_tolerance_deg = 3;     ///< h1 (deg): vertex-vertex cone tolerance
  /// Hysteresis of the open-close decision (dimensionless, times w0): an open contact closes
  /// when gap < -s0 w0, a closed one opens when gap > f0 w0. [N] uses s0 = 2e-4, which lets an
  /// open vertex sink 2e-4 w0 with no resistance and then snap shut; 0 closes at first touch.
  double open_to_close_tolerance = 0;     ///< s0
  double close_to_open_tolerance = 2e-7;  ///< f0
  /// Largest penetration accepted at the end of a step (m); beyond it the step is redone
  /// with pn x 10. 0 means d9 = max(0.3 d0, 3 g3 w0).
  double penetration_limit = 0;

  /// Penalty bounds: the adaptive rule never takes pn below min_penalty_factor * E_max and
  /// never grows it by more than max_penalty_growth in one step (an impact's transient
  /// penetration would otherwise blow pn up by orders of magnitude).
  double min_penalty_factor = 1.0;
  double max_penalty_growth = 10.0;

  /// Open-close iteration and step cuts.
  /// Iterations per attempt before the time step is cut, unless the loop is only carrying a
  /// few changes through the packing: a state change travels about one contact per iteration
  /// (a slip reversal running along a row of grains, say), so past open_close_limit the loop
  /// goes on while an iteration changes at most max(8, contacts / 500) contacts, up to
  /// open_close_wave_limit iterations in all (0: max(open_close_limit, ceil(sqrt(blocks))), the
  /// width of a packing in blocks). Such an iteration is a cheap low-rank update of the factor.
  /// On the last attempt (dt at its floor, or max_step_cuts reached) the loop goes on past both
  /// limits, up to 4 x open_close_wave_limit iterations: there is no smaller step to cut to,
  /// and it ends, since a contact is held after its second flip (open_close.cpp).
  int open_close_limit = 8;
  int open_close_wave_limit = 0;
  /// Friction settling ([N] leaves it out). A sliding contact's friction tan(phi) N comes from
  /// the normal force N of the previous solve, so the loop above can settle on states whose
  /// friction lags the last solve by one iterate. Once no contact changes state, the step is
  /// solved again with the friction of the last solve (only F changes: the factor serves, no new
  /// factorisation) until the largest change of a sliding contact's N between two solves is at
  /// most friction_settle_tolerance times the largest N of any closed contact, or
  /// friction_settle_limit such solves were made (0: no settling, the friction lags). A solve
  /// that changes a state goes back to the loop above. Not settled in the limit: the step is
  /// accepted and counted (StepReport::friction_settled = false).
  double friction_settle_tolerance = 1e-6;
  int friction_settle_limit = 20;
  double step_cut_factor = 0.3;  ///< dt multiplier on a cut
  int max_step_cuts = 12;        ///< attempts per step
  /// dt is never cut below this (s); 0 means max_time_step / 100. An open-close loop that has
  /// not settled at the smallest step is accepted and flagged (StepReport::converged = false,
  /// World::step_cuts_log()), or throws a SolverError if fail_on_unconverged.
  double min_time_step = 0;
  bool fail_on_unconverged = false;

  bool exact_rotation = true;  ///< post-correct the rigid rotation so blocks keep their area

  /// Factorisation of K D = F; Auto picks by size (see LinearSolverKind). CholmodSupernodal in
  /// a library built without CHOLMOD is refused by World's constructor.
  LinearSolverKind linear_solver = LinearSolverKind::Auto;

  SolverDiagnostics diagnostics;  ///< diagnosis and measurement switches (defaults: every run's)
};

/// How the scene is to be run when the command line does not say (`dda run SCENE.json --out RUN`
/// needs no other argument): the stop condition and the output requests. The engine itself
/// ignores them. Scene files: "run": {"steps" | "time", "frame_every", "checkpoint_every", "vtk"}.
struct RunRequest {
  long steps = 0;             ///< stop after this many steps (1 to 1e9; 0: not given)
  double time = 0;            ///< or once the simulated time reaches this (s, > 0; 0: not given)
  long frame_every = 0;       ///< a frame every K steps (K >= 0; 0: the first and the last only)
  long checkpoint_every = 0;  ///< a checkpoint every K steps (K >= 0; 0: none)
  bool vtk = false;           ///< ParaView files of each frame as well
  bool empty() const { return steps == 0 && time == 0 && frame_every == 0 && checkpoint_every == 0 && !vtk; }
};

struct Scene {
  std::vector<Material> materials{Material{}};
  std::vector<BlockSpec> blocks;
  JointProperties default_joint;  ///< for group pairs without a rule
  std::vector<JointRule> joints;
  std::vector<PointLoad> point_loads;
  std::vector<AnchoredPoint> anchored_points;
  Settings settings;
  RunRequest run;  ///< the stop condition and outputs of `dda run` (not the engine's)

  /// Adds a block and returns its index.
  int add_block(BlockSpec b) {
    blocks.push_back(std::move(b));
    return static_cast<int>(blocks.size()) - 1;
  }
};

}  // namespace dda
