// SPDX-License-Identifier: MIT
/// @file
/// The plane-strain biaxial test of the paper: a specimen between four rigid plates, isotropic
/// consolidation, then a displacement-controlled loading-unloading-reloading protocol.
///
/// Plates are what they are: rigid blocks with one free direction each. The bottom plate is
/// fixed; the top plate moves only vertically (u0 and r0 prescribed to zero; v0 loaded by a
/// force during consolidation, prescribed during the protocol); the side plates move only
/// horizontally and carry sigma3 times the current height between the plates (a servo that
/// holds the lateral stress on the current contact length). Plates never touch each other.
///
/// Sign conventions: stresses compression positive (Pa); strains compression positive:
///   eps1 = (H0 - H) / H0,  eps3 = (W0 - W) / W0,  eps_v = 1 - H W / (H0 W0)
/// with H, W the distances between the plates' inner faces and H0, W0 their values at the end
/// of consolidation (the paper's strains start at the start of shear).
#pragma once
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dda/packing_state.h"
#include "dda/specimen.h"
#include "dda/specimen_perturbation.h"
#include "dda/world.h"

namespace dda {

class BinaryReader;  ///< checkpoint.h

/// One segment of the shear protocol.
struct ProtocolSegment {
  enum class Kind { Load, Unload };
  Kind kind = Kind::Load;
  double target = 0;  ///< Load: axial strain to reach (-); Unload: deviator q to go down to (Pa)
};

/// The default protocol: an unloading-reloading loop before the peak, one after it, and on
/// into the residual state: load to 0.6 %, unload to q = 20 kPa, load to 4 %, unload to
/// q = 20 kPa, load to 13 %.
std::vector<ProtocolSegment> default_protocol();

/// Parses {"segments": [{"load_to_strain": 0.006}, {"unload_to_deviator": 20000}, ...]}.
/// Throws InputError naming the segment and field that do not fit.
std::vector<ProtocolSegment> parse_protocol(const std::string& json_text);
std::vector<ProtocolSegment> load_protocol(const std::string& path);

struct BiaxialConfig {
  SpecimenLayout layout;                              ///< the paper: d = 20 mm, 11-gons, 11 rows of 5/4
  /// Any other specimen (e.g. random_specimen + compact_specimen); when set, `layout` is unused.
  /// Its particles must lie in [0, width] x [0, height]: the plates' inner faces go there.
  std::optional<Specimen> specimen;
  /// Applied to the specimen (layout or given) before the plates are placed: the seeded
  /// small moves of an ensemble member (specimen_perturbation.h). Default: none.
  SpecimenPerturbation perturbation;
  Material particle{"sand grain", 1e9, 0.25, 2650};   // E = 1000 MPa, nu = 0.25
  BlockModel particle_model = BlockModel::Deformable;
  double particle_friction_deg = 25;
  double plate_friction_deg = 2;
  double sigma3 = 200e3;                 ///< lateral stress held by the side plates (Pa)
  double consolidation_stress = 200e3;   ///< sigma1 = sigma3 at the end of consolidation (Pa)
  double plate_thickness = 0.01;         ///< (m)
  /// Density of the plates (kg/m^3; 0: the particles'). In static mode a plate's mass is no
  /// physical inertia, only its regulariser 2 m / dt^2, which a servo-loaded side plate carries
  /// on top of its servo force while it moves (delta in a step costs 2 m delta / dt^2 more), so
  /// the contact force, sigma3, falls short of the servo's by that much. The default, a hundredth
  /// of the grains' density, holds sigma3 within 0.5 % of its target over the paper's whole
  /// protocol, collapses of the lattice included (plates of the grains' density: 22 %; test
  /// Sigma3HoldsOverTheFullDefaultProtocol, docs/biaxial_test.md). Light plates move farther in
  /// a step before they touch the grains (compact_specimen keeps the grains' density for that).
  double plate_density = 26.5;
  double plate_overhang = 0.5;           ///< plates extend this fraction of the specimen size beyond it
  /// Consolidation equilibrium: both stresses within `consolidation_tolerance` of the target
  /// and the largest displacement per step below `equilibrium_displacement` * w0, for
  /// `equilibrium_steps` consecutive steps.
  double consolidation_tolerance = 0.01;
  double equilibrium_displacement = 1e-6;
  int equilibrium_steps = 20;
  int consolidation_max_steps = 20000;
  /// > 0: consolidation also ends as soon as the box porosity is at or below this value (used
  /// by compact_specimen to prepare a specimen of a target porosity).
  double consolidation_stop_porosity = 0;
  /// 0 (the paper): consolidation runs in settings.mode (static). In (0, 1]: it runs in dynamic
  /// mode carrying this fraction of each grain's velocity into the next step (a damped
  /// dynamic consolidation, Settings::velocity_ratio), so that a large specimen compacts at the
  /// speed of its grains' motion rather than creeping against static mode's inertia term; the
  /// protocol then runs in settings.mode again, from rest.
  double consolidation_velocity_ratio = 0;
  /// (-) 0 (the paper): the protocol runs in settings.mode (static), where the grains' inertia
  /// term is a drag 2 m d / dt^2 that can carry most of the top plate's load in a large
  /// specimen (the d = 2 mm one: docs/d2mm.md). In (0, 1]: the protocol runs in dynamic mode carrying
  /// this fraction of the velocity (consolidation still runs as above, then the protocol starts
  /// from rest). BiaxialTest::set_loading_velocity_ratio changes it later.
  double loading_velocity_ratio = 0;
  double strain_per_step = 2e-5;         ///< axial strain increment per step of the top plate (-)
  std::vector<ProtocolSegment> protocol = default_protocol();
  Settings settings = default_settings();

  /// Static mode, plane strain, pn = 100 E_max adaptive with g3 = 4e-4 (paper eq. 5-6);
  /// an open-close loop that does not settle even at the smallest step stops the run.
  static Settings default_settings();
};

/// One row of the macro history.
struct BiaxialSample {
  long step = 0;
  int segment = -1;        ///< protocol segment index; -1 during consolidation
  double sigma1 = 0, sigma3 = 0, q = 0;  ///< from the plates' contact forces (Pa)
  double eps1 = 0, eps3 = 0, eps_v = 0;  ///< (-), compression positive
  double width = 0, height = 0;          ///< between the plates' inner faces (m)
  double porosity = 0;                   ///< 1 - particle area / (W H)
  int contacts = 0, open = 0, sliding = 0, locked = 0;
  int open_close_iterations = 0, attempts = 1;
  bool converged = true;
  double max_penetration = 0;            ///< (m)
  double penalty = 0;                    ///< pn of the step (N/m per m of thickness)
  double step_seconds = 0;               ///< wall time of the step (s)
  /// The bottom plate's contact force / width (Pa): sigma1 at the specimen's base. It falls
  /// short of sigma1 (the top plate's) by what the side plates' friction and the grains'
  /// inertia term take; in static mode that term is a drag 2 m d / dt^2 on every grain, which
  /// a loading faster than the time step lets through reads as strength at the top plate
  /// (docs/d2mm.md). NaN in a history read from a checkpoint that predates it.
  double sigma1_bottom = 0;
  /// The friction settling (Settings::friction_settle_limit): re-solves made over the step's
  /// attempts, and whether its friction settled within the limit (true when no settling is asked).
  int friction_solves = 0;
  bool friction_settled = true;
};

class BiaxialTest {
 public:
  explicit BiaxialTest(const BiaxialConfig& config);

  const BiaxialConfig& config() const { return config_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  int particles() const { return particles_; }        // blocks 0 .. particles-1
  int bottom_plate() const { return particles_; }
  int top_plate() const { return particles_ + 1; }
  int left_plate() const { return particles_ + 2; }
  int right_plate() const { return particles_ + 3; }

  double width() const;    ///< distance between the side plates' inner faces (m)
  double height() const;   ///< distance between the bottom and top plates' inner faces (m)
  double sigma1() const;   ///< top plate contact force / width (Pa)
  double sigma3() const;   ///< mean of the side plates' contact forces / height (Pa)
  double sigma1_bottom() const;  ///< bottom plate contact force / width (Pa; BiaxialSample::sigma1_bottom)
  BiaxialSample sample(const StepReport& r) const;

  /// The plates' servo loads for the next step, as consolidate() sets them before each step:
  /// the top plate pushed down with sigma_top * width (skipped when sigma_top <= 0, Pa), the side
  /// plates pushed in with config.sigma3 * height, from the current width and height.
  void set_servo_loads(double sigma_top);

  using Observer = std::function<void(const BiaxialSample&)>;
  /// Isotropic consolidation to consolidation_stress. Returns the number of steps; throws
  /// SolverError if equilibrium is not reached within consolidation_max_steps.
  int consolidate(const Observer& observe = {});
  /// Runs the protocol from the consolidated state (call consolidate() first).
  void run_protocol(const Observer& observe = {});
  /// The plates for the next step of a protocol segment, as run_protocol sets them: the top plate
  /// moved strain_per_step * initial_height (m) in the step, down when `load`, else up, free
  /// only in v0's rate; the side plates at sigma3, the top's servo off. For diagnosis steps.
  void prescribe_shear_step(bool load = true);
  /// Sets config.loading_velocity_ratio (-, in [0, 1]; 0: the protocol in settings.mode). Takes
  /// effect at once when the protocol is under way (World::set_analysis_mode: leaving dynamic
  /// mode zeroes the velocities), else at the end of consolidation; kept in checkpoints. A change
  /// once shear steps exist is added to warnings() (with set_particle_model's): figures over the
  /// whole shear history, such as the summary's peak, then mix two loadings.
  void set_loading_velocity_ratio(double ratio);
  /// Sets Settings::time_step_hold_iterations (>= 0) in config.settings and in the world.
  void set_time_step_hold(int iterations);
  /// Sets Settings::prediction_iterations (>= 0; 0: off) in config.settings and in the world.
  void set_prediction_iterations(int iterations);
  /// Sets Settings::friction_settle_limit and friction_settle_tolerance in config.settings and in
  /// the world (World::set_friction_settling).
  void set_friction_settling(int limit, double tolerance);
  /// Sets Settings::threads (1 to kMaxThreads) in config.settings and in the world.
  void set_threads(int threads);
  /// Sets config.particle_model (Deformable or Rigid) and switches every particle to it between
  /// steps (World::set_block_model); kept in checkpoints through the world's scene. Rigid halves
  /// the unknowns; the grains' elastic strain (stress / E) is then left out of the kinematics.
  void set_particle_model(BlockModel model);

  /// Checkpoint: the world, the history, the protocol position and the config fields the
  /// test reads while running; `extra` is any caller text stored alongside (e.g. the example's
  /// own tracking). A test resumed from it continues bit-identically (same state hash), from a
  /// checkpoint written by an observer at any step. Format (checkpoint.h): the World's framed
  /// section, then the biaxial one ("libdda-biaxial 5", its length, its fields, a checksum).
  void save_checkpoint(std::ostream& out, const std::string& extra = "") const;
  /// Reads the rest of `in` (a whole checkpoint); throws InputError naming the field when the
  /// data are truncated, corrupted (checksum) or out of range, before anything is trusted.
  static BiaxialTest load_checkpoint(std::istream& in, std::string* extra = nullptr);
  /// Where the run is: -1 before the protocol, else the segment being run.
  int segment() const { return segment_; }

  const std::vector<BiaxialSample>& history() const { return history_; }
  /// Wall time of each pipeline stage (s), summed over the steps this object took (a test
  /// resumed from a checkpoint counts from the resume): where a run's time went.
  const StageTimes& stage_seconds() const { return stage_seconds_; }
  /// Protocol segments that ended at once because their target was already met (e.g. an
  /// unloading to q = 20 kPa after the specimen had collapsed below it), one line each.
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool consolidated() const { return consolidated_; }
  /// The packing at the end of consolidation (packing_state: contacts by state, coordination of
  /// all and interior grains, lattice bonds closed, box and lattice porosity; its per-grain lists
  /// left empty), kept in checkpoints for the run's summary; empty before consolidation ends.
  const std::optional<PackingState>& consolidated_packing() const { return packing_; }
  double initial_height() const { return h0_; }  // H0 between the plates after consolidation (m)
  double initial_width() const { return w0_; }   // W0 (m)

 private:
  BiaxialTest(const BiaxialConfig& config, World&& world);
  static BiaxialTest load_sections(BinaryReader& in, std::string* extra);
  BiaxialSample advance(int segment);
  BiaxialConfig config_;
  int particles_ = 0;
  World world_;
  // particle_area_: the grains' initial area (m^2), kept in the checkpoint's format; the porosity
  // uses their current area.
  double h0_ = 0, w0_ = 0, particle_area_ = 0, last_ratio_ = 0;
  bool consolidated_ = false;
  std::vector<BiaxialSample> history_;
  StageTimes stage_seconds_;
  std::vector<std::string> warnings_;
  void note_loading_change(const std::string& what);  ///< the warning of set_loading_velocity_ratio / set_particle_model
  int segment_ = -1;           ///< protocol segment in progress (-1: not started)
  long segment_steps_ = 0;     ///< steps done in it
  int calm_ = 0;               ///< consecutive steps meeting the consolidation criterion
  std::optional<PackingState> packing_;
};

/// Stage 2 of a random specimen's preparation: isotropic compaction between the plates with
/// reduced friction (`compaction_friction_deg` between particles and on the plates), stopped
/// at `target_porosity` of the box, at equilibrium under config.consolidation_stress, when the
/// box porosity has stopped falling (kCompactionPlateauSteps, below), or after
/// config.consolidation_max_steps steps (dt is 10 x config's, so that the plates close the
/// loose packing faster). The
/// compacted particles are returned with the box's lower-left inner corner at the origin;
/// the shear test then consolidates them again with its own friction. Any other SolverError
/// (a step that the smallest time step does not tame) is thrown as the compaction's, with its
/// step and porosity: the state it leaves is no specimen to start a test from.
struct CompactionResult {
  Specimen specimen;
  double porosity = 0;     ///< box porosity reached
  int steps = 0;
  bool reached_target = false;  ///< false: equilibrium or the step limit came first
  std::string stop_reason;      // "target porosity", "equilibrium", "porosity plateau" or "step limit"
  /// The compacted box's porosity in cells of about 8 mean grain diameters (cell_porosity): the
  /// compaction stops on the box's porosity, and a large specimen can end with dense and loose
  /// parts (a 5,500-grain one: a loose channel up its middle, docs/d2mm.md).
  CellPorosity cells;
};
/// Cells of a compaction whose porosities differ by more than this are reported as uneven (-).
constexpr double kUnevenCompaction = 0.15;
/// The compaction has stopped densifying when its box porosity fell by less than
/// kCompactionPlateauPorosity over the last kCompactionPlateauSteps steps (a rate under 1e-6 a
/// step; compact_specimen's `plateau_steps` sets the window). Frictionless grains jostle on at
/// their jammed density and never meet the strict equilibrium test, so without this a compaction
/// to equilibrium (target porosity 0) ran to the step limit: 2,000 grains of 1.5-2.5 mm sat at
/// 0.1692-0.1693 from step 2,055 to the limit of 3,000 (docs/d2mm.md).
constexpr int kCompactionPlateauSteps = 200;
constexpr double kCompactionPlateauPorosity = 2e-4;
/// `observe` (optional) is called after every compaction step with its sample (progress).
/// `plateau_steps`: the window of the porosity-plateau stop (0: no such stop, so a compaction to
/// equilibrium runs to the step limit). A plateau is a jam, not a final state: 50 frictionless
/// grains sat at porosity 0.2343 from step 309 to 8,000 and had reached 0.2120 by step 20,000.
CompactionResult compact_specimen(const Specimen& loose, BiaxialConfig config, double target_porosity,
                                  double compaction_friction_deg = 0,
                                  const std::function<void(const BiaxialSample&)>& observe = {},
                                  int plateau_steps = kCompactionPlateauSteps);

/// Builds the scene of the test (specimen + plates); used by BiaxialTest.
Scene biaxial_scene(const BiaxialConfig& config, int* particle_count = nullptr);

}  // namespace dda

namespace dda {

/// Mean elastic axial strain of the particles (-), compression positive, from their stresses
/// with the plane-strain compliance: eps_y = ((1 - nu^2) sigma_y - nu (1 + nu) sigma_x) / E.
double mean_particle_axial_strain(const BiaxialTest& test);

}  // namespace dda

#include "dda/biaxial_summary.h"  // summarize() and the figures of a finished run
