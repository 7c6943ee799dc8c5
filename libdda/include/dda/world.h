// SPDX-License-Identifier: MIT
/// @file
/// The World: the state of a running simulation, built from a Scene, advanced by step().
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dda/scene.h"
#include "dda/tasks.h"
#include "dda/types.h"

namespace dda {

/// Blocks as structure-of-arrays. Vertices are flat with CSR offsets: vertex k of block i
/// is (xy[2*(vertex_begin[i]+k)], xy[2*(vertex_begin[i]+k)+1]).
struct Blocks {
  std::vector<double> xy;          ///< all vertices, flat (m)
  std::vector<int> vertex_begin;   ///< size count()+1
  std::vector<Vec2> centroid;      ///< (m)
  std::vector<double> area;        ///< S (m^2), current
  /// S0 (m^2): the area the block starts with. Its mass is rho S0 for the whole run, whatever
  /// its strain (assemble_block.cpp); Shi's code takes rho S, the current area, instead.
  std::vector<double> initial_area;
  std::vector<double> sxx, syy, sxy;  ///< central second moments (m^4)
  std::vector<BlockModel> model;
  std::vector<std::uint8_t> free_dofs;   ///< bit k: unknown k is solved for
  std::vector<std::uint8_t> prescribed;  ///< bit k: unknown k moves by prescribed_rate[k] dt
  std::vector<Vec6> prescribed_rate;     ///< D-rate of the prescribed unknowns (m/s, rad/s, 1/s)
  std::vector<int> material, joint_group;
  std::vector<Vec3> stress;        ///< sigma_x, sigma_y, tau_xy (Pa), tension positive
  std::vector<Vec6> velocity;      ///< D-rate (m/s, rad/s, 1/s); zero in static mode
  std::vector<double> rotation_rad;  ///< cumulative rigid rotation (rad), unwrapped, CCW positive
  std::vector<Vec2> initial_centroid;  ///< (m)
  std::vector<Vec2> contact_force; ///< resultant contact force on the block, last step (N/m)
  std::vector<Vec6> last_displacement; ///< D of the last accepted step (m, rad, -)

  int count() const { return static_cast<int>(centroid.size()); }
  int vertex_count(int i) const { return vertex_begin[i + 1] - vertex_begin[i]; }
  Vec2 vertex(int i, int k) const {
    const int g = vertex_begin[i] + k;
    return Vec2(xy[2 * g], xy[2 * g + 1]);
  }
  std::vector<Vec2> vertices(int i) const;
};

/// A contact and its memory. Keyed by (kind, a, va, b, vb) so that state and shear carry over
/// from step to step. Vertex va of block a touches either edge vb (from vertex vb to vb+1) of
/// block b (VertexEdge) or vertex vb of block b (VertexVertex).
struct Contact {
  ContactKind kind = ContactKind::VertexEdge;
  int a = 0, va = 0, b = 0, vb = 0;
  ContactState state = ContactState::Open;
  int slip_sign = 0;          ///< direction of slip along the tangent while sliding (+1 / -1)
  double shear_elastic = 0;   ///< elastic shear displacement carried by the shear spring (m)
  double gap = 0;             ///< signed normal gap at the end of the step (m); < 0 penetration
  double normal_force = 0;    ///< compression positive (N/m)
  double shear_force = 0;     ///< force on block a along the tangent t = (-n_y, n_x) (N/m)
  Vec2 point = Vec2::Zero();  ///< contact point (m)
  Vec2 normal = Vec2::Zero(); ///< unit normal, from b toward a
  double length = 0;          ///< L_c for cohesion and tensile strength (m)
  bool bonded = false;        ///< carries cohesion / tension until it first opens or slides
};

/// The contact's force on block a (N/m): normal_force n + shear_force t, t = (-n_y, n_x);
/// block b takes the opposite.
inline Vec2 contact_force_on_a(const Contact& c) {
  const Vec2 t(-c.normal.y(), c.normal.x());
  return c.normal_force * c.normal + c.shear_force * t;
}

struct StageTimes {  ///< seconds spent in each pipeline stage during one step
  double broad_phase = 0, contact_detect = 0;
  double pattern = 0;  ///< choosing the step's matrix pattern and building it
  double assemble_block = 0, assemble_contact = 0, factorize = 0, solve = 0, open_close = 0, update = 0;
  double total() const {
    return broad_phase + contact_detect + pattern + assemble_block + assemble_contact + factorize + solve +
           open_close + update;
  }
  StageTimes& operator+=(const StageTimes& o) {
    broad_phase += o.broad_phase;
    contact_detect += o.contact_detect;
    pattern += o.pattern;
    assemble_block += o.assemble_block;
    assemble_contact += o.assemble_contact;
    factorize += o.factorize;
    solve += o.solve;
    open_close += o.open_close;
    update += o.update;
    return *this;
  }
};

/// Why an attempt at a step was redone.
/// Inversion: the step's map would turn a deformable block inside out (the update stage).
enum class StepCut : std::uint8_t { OpenCloseLimit, DisplacementRatio, Penetration, Inversion };
const char* to_string(StepCut c);

struct StepReport {
  long step = 0;              ///< index of this step (0-based)
  double time = 0;            ///< time at the end of the step (s)
  double dt = 0;              ///< accepted time step (s)
  int attempts = 1;           ///< 1 + number of redos
  std::vector<StepCut> cuts;  ///< reason of each redo, in order
  bool converged = true;          ///< false: open-close did not settle even at the smallest dt
  int open_close_iterations = 0;  ///< in the accepted attempt
  int predicted_changes = 0;      ///< state changes picked by the predictions (CHOLMOD path; dda/solver.h), all attempts
  int total_iterations = 0;       ///< over all attempts
  /// Re-solves of the friction settling (Settings::friction_settle_limit), all attempts; each
  /// reuses the factor. friction_settled: the accepted attempt's friction settled (or no settling
  /// asked); friction_change: its last largest change of a sliding contact's normal force over
  /// the largest normal force (0 when nothing slides).
  int friction_solves = 0;
  bool friction_settled = true;
  double friction_change = 0;
  int contacts = 0, open = 0, sliding = 0, locked = 0;
  double max_penetration = 0;        ///< largest penetration at the end of the step (m)
  double max_displacement_ratio = 0; ///< largest vertex displacement / w0
  double penalty = 0;                ///< pn used in the step (N/m per m of thickness)
  double residual = 0;               ///< ||K D - F|| / ||F|| of the last solve
  int unknowns = 0;
  bool pattern_reused = false;       ///< symbolic factorisation reused from the previous step
  /// Times the matrix pattern grew within the step (CHOLMOD path: a contact closed whose block
  /// pair the pattern left out; each costs a new analysis and factorisation).
  int pattern_growths = 0;
  StageTimes times;
};

/// What a step changes: the blocks, the contacts and their memory, the moving points and the
/// step clock. A World owns one; the pipeline stages (libdda/src/) are handed the parts they
/// write, so that a stage's signature names them, and the user reads them through World's
/// accessors.
struct WorldState {
  Blocks blocks;                     ///< geometry, kinematics and stress of every block
  std::vector<Contact> contacts;     ///< the last step's contacts and the memory they carry
  std::vector<Vec2> load_points;     ///< where each Scene::point_loads acts now (m)
  std::vector<Vec2> anchor_points;   ///< where each Scene::anchored_points sits on its block now (m)
  std::vector<Vec2> anchor_targets;  ///< where each anchor's spring pulls it to (m)
  long step = 0;                     ///< steps taken
  double time = 0;                   ///< simulated time (s); a pseudo-time in static mode
  double dt = 0;                     ///< time step of the next step (s)
  double penalty = 0;                ///< pn of the next step (N/m per m of thickness)
};

struct SolverState;  ///< factorisation kept between steps (dda/solver.h)
struct StepContext;  ///< the step pipeline's working data (libdda/src/step_context.h)
struct CheckpointAccess;
struct WorldAccess;

/// w0: half the largest side of the box around every vertex of the scene (m). The scale of
/// Shi's dimensionless limits (g2 w0, g3 w0, d0 = 2.5 g2 w0).
double scene_half_extent(const Scene& scene);
/// Shi's default contact search distance d0 = 2.5 g2 w0 (m), which World uses when
/// Settings::search_distance is 0.
double shi_search_distance(const Scene& scene);

class World {
 public:
  /// Validates the scene (throws InputError naming the culprit) and builds the world.
  explicit World(const Scene& scene);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Advances one step through the pipeline. Throws SolverError when the step cannot be
  /// completed (see Settings::max_step_cuts); the world is then left at the last good state.
  StepReport step();
  /// Runs n steps; returns the report of the last one.
  StepReport run(int n);

  const Scene& scene() const { return scene_; }
  const Settings& settings() const { return scene_.settings; }
  const Blocks& blocks() const { return state_.blocks; }
  const std::vector<Contact>& contacts() const { return state_.contacts; }
  const std::vector<StepReport>& step_cuts_log() const { return cut_log_; }

  long step_count() const { return state_.step; }
  double time() const { return state_.time; }   // simulated time (s); a pseudo-time in static mode
  double time_step() const { return state_.dt; }  // dt for the next step (s)
  /// The dt the run is set to (s): Settings::time_step capped by max_time_step, or the last
  /// set_time_step(). With adapt_time_step off every step takes it, except after a step cut,
  /// from which dt grows back to it (the time-step rule, theory.md); time() is the time the steps covered.
  double set_time_step_value() const { return set_dt_; }
  double penalty() const { return state_.penalty; }  // pn for the next step (N/m per m of thickness)
  double w0() const { return w0_; }           // half the largest model extent (m)
  double search_distance() const { return d0_; }    // d0, contact search distance (m)
  double penetration_limit() const { return d9_; }  // d9, largest penetration accepted (m)
  /// Most open-close iterations per attempt while few contacts change (Settings::
  /// open_close_wave_limit, or its automatic value).
  int open_close_wave_limit() const { return open_close_wave_limit_; }
  /// The linear solver's state: the configured and active factorisation, analysis and
  /// factorisation counts, nnz(L) of the last analysis (dda/solver.h).
  const SolverState& solver_state() const { return *solver_; }
  double max_youngs_modulus() const { return e_max_; }  // E_max over the materials (Pa)

  /// Controls between steps (plates, servos, protocols).
  void set_point_load(int load, Vec2 force);                ///< N/m
  void set_prescribed(int block, std::uint8_t mask, const Vec6& rate);  ///< rate: m/s, rad/s, 1/s
  void set_time_step(double dt);  ///< s
  void set_penalty(double pn);    ///< N/m per m of thickness
  /// Settings::time_step_hold_iterations between steps (>= 0; 0: off), e.g. for a resumed run.
  void set_time_step_hold(int iterations);
  /// Settings::prediction_iterations between steps (>= 0; 0: off), e.g. for a resumed run.
  void set_prediction_iterations(int iterations);
  /// Settings::friction_settle_limit (>= 0; 0: the friction lags one iterate) and
  /// friction_settle_tolerance (in (0, 1]) between steps; InputError naming the one out of range.
  void set_friction_settling(int limit, double tolerance);
  /// Settings::threads between steps (1 to kMaxThreads): the threads of the World's own
  /// TaskSystem (dda/tasks.h), which do not change a result's bits.
  void set_threads(int threads);
  /// The TaskSystem the steps hand their tasks to: the World's own ThreadPool of
  /// Settings::threads threads, or the one set_task_system() gave.
  TaskSystem& tasks() const { return *tasks_; }
  /// Between steps: the steps hand their tasks to `system` (not owned; it must outlive the World
  /// or be replaced first), or to the World's own pool again when null. The tasks the solver
  /// started ahead on the last system are finished first. The bits do not change.
  void set_task_system(TaskSystem* system);
  /// Settings::diagnostics between steps (validated): the solver starts again from its memory
  /// under them, as a checkpoint's restore would (pattern and last factor made again, the
  /// factor's bits as the new switches make them), e.g. to compare solver switches from one
  /// restored state.
  void set_diagnostics(const SolverDiagnostics& diagnostics);
  /// Switches the analysis mode between steps (a damped dynamic consolidation before a static
  /// test, say): `velocity_ratio` in [0, 1] is Settings::velocity_ratio (read in dynamic mode).
  /// Leaving dynamic mode zeroes every velocity, so that a later return starts from rest.
  void set_analysis_mode(AnalysisMode mode, double velocity_ratio = 1.0);
  /// Zeroes every block's velocity (m/s, rad/s, 1/s) between steps: the next step starts from rest.
  void zero_velocities();
  /// Switches a block between deformable (6 unknowns) and rigid (3) between steps, e.g. to
  /// load a consolidated specimen of stiff grains with half the unknowns. To rigid: the strain
  /// parts of its velocity and last displacement are zeroed, its stress is kept as it is (a rigid
  /// block neither reads nor updates it). The factorisation is analysed afresh at the next step.
  /// Refuses a fixed block, Fixed as the new model, and a block whose prescribed unknowns the new
  /// model does not have.
  void set_block_model(int block, BlockModel model);
  /// Current positions of the load points and anchors (m).
  Vec2 point_load_position(int load) const { return state_.load_points[load]; }
  Vec2 anchor_position(int anchor) const { return state_.anchor_points[anchor]; }
  /// Where anchor `anchor`'s spring pulls it to (m): its scene point moved by its prescribed
  /// motion so far.
  Vec2 anchor_target(int anchor) const { return state_.anchor_targets[anchor]; }

  /// Contact properties between two blocks.
  const JointProperties& joint(int block_a, int block_b) const;

  /// FNV-1a hash of the full state (vertices, stresses, velocities, contact memory, pn, dt).
  std::uint64_t state_hash() const;

 private:
  friend struct CheckpointAccess;  ///< checkpoint.cpp: saves and restores every member below
  friend struct WorldAccess;       ///< world_access.h: the state, for tests that craft one
  void refuse_initial_overlaps() const;
  Scene scene_;
  WorldState state_;
  /// Joint lookup: block -> slot of its group (the distinct groups of the blocks, sorted); slot
  /// x slot -> index into joint_props_ (0: the default joint), dense while there are at most
  /// kDenseJointSlots slots, else the sorted (slot pair, index) list sparse_joints_.
  static constexpr int kDenseJointSlots = 1024;
  static std::uint64_t joint_key(int slot_lo, int slot_hi) {
    return static_cast<std::uint64_t>(slot_lo) << 32 | static_cast<std::uint32_t>(slot_hi);
  }
  std::vector<int> group_slot_;
  std::vector<int> joint_table_;
  std::vector<std::pair<std::uint64_t, int>> sparse_joints_;
  std::vector<JointProperties> joint_props_;
  int groups_ = 1;
  std::vector<StepReport> cut_log_;
  SolverState* solver_ = nullptr;  // (deleted before the task systems: it finishes its tasks)
  std::unique_ptr<StepContext> step_;  // kept across steps, so that a warm step allocates nothing
  std::unique_ptr<ThreadPool> own_tasks_;
  TaskSystem* tasks_ = nullptr;
  double set_dt_ = 0, w0_ = 0, d0_ = 0, d9_ = 0, e_max_ = 0;
  int open_close_wave_limit_ = 8;
};

}  // namespace dda
