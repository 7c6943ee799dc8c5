// SPDX-License-Identifier: MIT
// dda._core scene types: Material, JointProperties, JointRule, BlockSpec, PointLoad,
// AnchoredPoint, Settings, Scene. Plain data, as in dda/scene.h; SI units, angles in degrees
// where named *_deg. Vectors (points, forces, rates) are read as array_likes and returned
// as read-only numpy copies: assign the whole attribute to change one.
#include <deque>
#include <sstream>

#include "bindings.h"
#include "dda/settings_table.h"

using namespace dda_py;

namespace {


template <class Vec>
void set_vec(Vec& target, const Vec& value, const char* name) {
  if (!value.allFinite()) throw py::value_error(std::string(name) + " must be finite");
  target = value;
}

// A scene list as a Python sequence whose items are copies: py::bind_vector hands out
// references into the std::vector, which dangle once it grows (add_block, append) or shrinks,
// so that a kept item crashed the interpreter or lost its edits. Change an item by assigning
// it back: b = scene.blocks[0]; b.model = ...; scene.blocks[0] = b.
template <class T>
void bind_copying_list(py::module_& m, const char* name) {
  using List = std::vector<T>;
  auto cls = py::bind_vector<List>(m, name);
  auto index = [](const List& v, py::ssize_t i) {
    const auto n = static_cast<py::ssize_t>(v.size());
    if (i < 0) i += n;
    if (i < 0 || i >= n) throw py::index_error("index " + std::to_string(i) + " out of range (" + std::to_string(n) + " items)");
    return static_cast<size_t>(i);
  };
  cls.def(
      "__getitem__", [index](const List& v, py::ssize_t i) { return T(v[index(v, i)]); }, py::arg("index"),
      py::prepend(), "A copy of item `index` (assign it back to change the list).");
  cls.def(
      "__iter__",
      [](const List& v) {
        py::list items;
        for (const T& x : v) items.append(py::cast(T(x)));
        return py::iter(items);
      },
      py::prepend(), "Iterates over copies of the items.");
  cls.def(
      "pop",
      [index](List& v, py::ssize_t i) {
        const size_t k = index(v, i);
        T x = v[k];
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(k));
        return x;
      },
      py::arg("i") = -1, py::prepend(), "Removes and returns item i (default: the last).");
}

}  // namespace

namespace dda_py {

void init_scene(py::module_& m) {
  using namespace dda;

  // Material ------------------------------------------------------------------------------
  py::class_<Material> material(m, "Material", "Elastic and inertial properties of block material.");
  material
      .def(py::init([](std::string name, double e, double nu, double rho) {
             Material x;
             x.name = std::move(name);
             x.youngs_modulus = e;
             x.poisson_ratio = nu;
             x.density = rho;
             return x;
           }),
           py::arg("name") = "default", py::arg("youngs_modulus") = 1e9, py::arg("poisson_ratio") = 0.25,
           py::arg("density") = 2650.0)
      .def_readwrite("name", &Material::name, "label used in error messages")
      .def_readwrite("youngs_modulus", &Material::youngs_modulus, "E (Pa), > 0")
      .def_readwrite("poisson_ratio", &Material::poisson_ratio, "nu (-), in (-1, 0.5)")
      .def_readwrite("density", &Material::density, "rho (kg/m^3), > 0")
      .def("__repr__", [](const Material& x) {
        std::ostringstream s;
        s << "Material(name='" << x.name << "', youngs_modulus=" << x.youngs_modulus
          << ", poisson_ratio=" << x.poisson_ratio << ", density=" << x.density << ")";
        return s.str();
      });
  add_copy<Material>(material);

  // JointProperties -----------------------------------------------------------------------
  py::class_<JointProperties> joint(m, "JointProperties",
                                    "Mohr-Coulomb properties of a joint between two blocks (paper eq. 4).");
  joint
      .def(py::init([](double phi, double c, double t, bool enabled) {
             JointProperties j;
             j.friction_deg = phi;
             j.cohesion = c;
             j.tensile_strength = t;
             j.contact_enabled = enabled;
             return j;
           }),
           py::arg("friction_deg") = 0.0, py::arg("cohesion") = 0.0, py::arg("tensile_strength") = 0.0,
           py::arg("contact_enabled") = true)
      .def_readwrite("friction_deg", &JointProperties::friction_deg, "phi (deg), in [0, 90)")
      .def_readwrite("cohesion", &JointProperties::cohesion,
                     "c (Pa); a bonded contact carries c * L_c, L_c = half the reference edge (m)")
      .def_readwrite("tensile_strength", &JointProperties::tensile_strength,
                     "t (Pa); a bonded contact carries tension up to t * L_c")
      .def_readwrite("contact_enabled", &JointProperties::contact_enabled,
                     "False: blocks of these groups never interact")
      .def("__repr__", [](const JointProperties& j) {
        std::ostringstream s;
        s << "JointProperties(friction_deg=" << j.friction_deg << ", cohesion=" << j.cohesion
          << ", tensile_strength=" << j.tensile_strength
          << ", contact_enabled=" << (j.contact_enabled ? "True" : "False") << ")";
        return s.str();
      });
  add_copy<JointProperties>(joint);

  py::class_<JointRule> rule(m, "JointRule",
                             "Joint properties between blocks of joint groups a and b (order does not matter).");
  rule.def(py::init([](int a, int b, const JointProperties& j) { return JointRule{a, b, j}; }),
           py::arg("group_a") = 0, py::arg("group_b") = 0, py::arg_v("joint", JointProperties{}, "JointProperties()"))
      .def_readwrite("group_a", &JointRule::group_a)
      .def_readwrite("group_b", &JointRule::group_b)
      .def_readwrite("joint", &JointRule::joint, "JointProperties (edited in place)")
      .def("__repr__", [](const JointRule& r) {
        return "JointRule(group_a=" + std::to_string(r.group_a) + ", group_b=" + std::to_string(r.group_b) + ")";
      });
  add_copy<JointRule>(rule);

  // TimeTable (before BlockSpec and the loads, whose signatures name it) -----------------
  py::class_<TimeTable> table(
      m, "TimeTable",
      "A factor of time that scales a load, an anchor's velocity or a block's prescribed rates: linear\n"
      "between the points (time[k] s, factor[k]), times increasing, held at the first factor before the\n"
      "first time and at the last after the last; empty: 1 throughout. TimeTable([0, 2], [0, 1]): a ramp\n"
      "to full value over 2 s, then held. ValueError on sizes that differ or times that do not increase.");
  table
      .def(py::init([](const std::vector<double>& time, const std::vector<double>& factor) {
             TimeTable t{time, factor};
             if (const std::string why = time_table_problem(t); !why.empty()) throw py::value_error("TimeTable " + why);
             return t;
           }),
           py::arg_v("time", std::vector<double>{}, "[]"), py::arg_v("factor", std::vector<double>{}, "[]"))
      .def_readwrite("time", &TimeTable::time, "list of times (s), increasing")
      .def_readwrite("factor", &TimeTable::factor, "list of factors (-), one per time")
      .def("at", &TimeTable::at, py::arg("t"), "the factor at time t (s)")
      .def("mean", &TimeTable::mean, py::arg("t0"), py::arg("t1"), "the factor's mean over [t0, t1] (s)")
      .def("__repr__", [](const TimeTable& t) {
        std::ostringstream s;
        s << "TimeTable(time=" << py::repr(py::cast(t.time)).cast<std::string>()
          << ", factor=" << py::repr(py::cast(t.factor)).cast<std::string>() << ")";
        return s.str();
      });
  add_copy<TimeTable>(table);

  // BlockSpec -----------------------------------------------------------------------------
  py::class_<BlockSpec> block(m, "BlockSpec", "One block of a scene.");
  block
      .def(py::init([](const ArrayLike& vertices, const py::kwargs& kw) {
             BlockSpec b;
             b.vertices = to_vertices(vertices);
             return from_kwargs(std::move(b), kw, "BlockSpec");
           }),
           py::arg("vertices"),
           "BlockSpec(vertices, *, material=0, joint_group=0, model=BlockModel.Deformable,\n"
           "          prescribed_dofs=0, prescribed_rate=0, initial_velocity=0, initial_stress=0)\n\n"
           "vertices: #V by 2 vertex coordinates (m), counter-clockwise.")
      .def_property(
          "vertices", [](const BlockSpec& b) { return make_read_only(from_vertices(b.vertices)); },
          [](BlockSpec& b, const ArrayLike& v) { b.vertices = to_vertices(v); },
          "#V by 2 vertex coordinates (m), counter-clockwise (a read-only copy; assign to change)")
      .def_readwrite("material", &BlockSpec::material, "index into Scene.materials")
      .def_readwrite("joint_group", &BlockSpec::joint_group, "selects JointProperties through Scene.joints")
      .def_readwrite("model", &BlockSpec::model, "BlockModel: Deformable, Rigid or Fixed")
      .def_property(
          "prescribed_dofs", [](const BlockSpec& b) { return static_cast<int>(b.prescribed_dofs); },
          [](BlockSpec& b, int mask) {
            if (mask < 0 || mask > 63)
              throw py::value_error("prescribed_dofs must be a 6-bit mask (0..63), got " + std::to_string(mask));
            b.prescribed_dofs = static_cast<std::uint8_t>(mask);
          },
          "bit k (k = Dof index) set: unknown k is not solved for but moves by prescribed_rate[k] * dt\n"
          "each step (dda.dof_mask(Dof.U0, Dof.R0) builds a mask)")
      .def_property(
          "prescribed_rate", [](const BlockSpec& b) { return vec_copy(b.prescribed_rate); },
          [](BlockSpec& b, const Vec6& v) { set_vec(b.prescribed_rate, v, "prescribed_rate"); },
          "(6,) rates of the prescribed unknowns (m/s for u0, v0; rad/s for r0; 1/s for strains)")
      .def_readwrite("rate_schedule", &BlockSpec::rate_schedule,
                     "TimeTable scaling prescribed_rate (its mean over each step: a motion covers the rate's integral)")
      .def_property(
          "initial_velocity", [](const BlockSpec& b) { return vec_copy(b.initial_velocity); },
          [](BlockSpec& b, const Vec6& v) { set_vec(b.initial_velocity, v, "initial_velocity"); },
          "(6,) initial D-rate (m/s, rad/s, 1/s); dynamic mode only")
      .def_property(
          "initial_stress", [](const BlockSpec& b) { return vec_copy(b.initial_stress); },
          [](BlockSpec& b, const Vec3& v) { set_vec(b.initial_stress, v, "initial_stress"); },
          "(3,) sigma_x, sigma_y, tau_xy (Pa), tension positive")
      .def("__repr__", [](const BlockSpec& b) {
        std::ostringstream s;
        s << "BlockSpec(<" << b.vertices.size() << " vertices>, model=" << to_string(b.model)
          << ", material=" << b.material << ", joint_group=" << b.joint_group << ")";
        return s.str();
      });
  add_copy<BlockSpec>(block);

  // PointLoad, AnchoredPoint --------------------------------------------------------------
  py::class_<RunRequest> request(
      m, "RunRequest",
      "How `dda run SCENE.json --out RUN` runs the scene when its command line does not say: steps (1 to\n"
      "1e9) or time (s), frame_every, checkpoint_every (steps, >= 0; 0: none) and vtk. The engine ignores it.\n"
      "RunRequest(**fields).");
  request.def(py::init([](const py::kwargs& kw) { return from_kwargs(RunRequest{}, kw, "RunRequest"); }))
      .def_readwrite("steps", &RunRequest::steps, "stop after this many steps (0: not given)")
      .def_readwrite("time", &RunRequest::time, "or once the simulated time reaches this (s; 0: not given)")
      .def_readwrite("frame_every", &RunRequest::frame_every, "a frame every K steps (0: the first and the last)")
      .def_readwrite("checkpoint_every", &RunRequest::checkpoint_every, "a checkpoint every K steps (0: none)")
      .def_readwrite("vtk", &RunRequest::vtk, "ParaView files of each frame as well");
  add_copy<RunRequest>(request);

  py::class_<PointLoad> load(m, "PointLoad", "A force applied at a material point of a block, moving with it.");
  load.def(py::init([](int b, const Vec2& p, const Vec2& f, const TimeTable& t) { return PointLoad{b, p, f, t}; }),
           py::arg("block") = 0, py::arg_v("point", Vec2(0, 0), "(0.0, 0.0)"), py::arg_v("force", Vec2(0, 0), "(0.0, 0.0)"),
           py::arg_v("schedule", TimeTable{}, "TimeTable()"))
      .def_readwrite("block", &PointLoad::block, "block index")
      .def_readwrite("schedule", &PointLoad::schedule, "TimeTable scaling the force (its value at each step's end)")
      .def_property(
          "point", [](const PointLoad& l) { return vec_copy(l.point); },
          [](PointLoad& l, const Vec2& v) { l.point = v; }, "(2,) where the load acts at the start (m)")
      .def_property(
          "force", [](const PointLoad& l) { return vec_copy(l.force); },
          [](PointLoad& l, const Vec2& v) { l.force = v; }, "(2,) force (N per metre of thickness)")
      .def("__repr__", [](const PointLoad& l) {
        std::ostringstream s;
        s << "PointLoad(block=" << l.block << ", point=(" << l.point.x() << ", " << l.point.y()
          << "), force=(" << l.force.x() << ", " << l.force.y() << "))";
        return s.str();
      });
  add_copy<PointLoad>(load);

  py::class_<AnchoredPoint> anchor(
      m, "AnchoredPoint",
      "A material point tied by a stiff spring (Settings.fixed_point_penalty_factor * E_max) to an\n"
      "anchor that starts at `point` and moves with `velocity`: zero gives Shi's fixed point.");
  anchor.def(py::init([](int b, const Vec2& p, const Vec2& v, const TimeTable& t) { return AnchoredPoint{b, p, v, t}; }),
             py::arg("block") = 0, py::arg_v("point", Vec2(0, 0), "(0.0, 0.0)"), py::arg_v("velocity", Vec2(0, 0), "(0.0, 0.0)"),
             py::arg_v("schedule", TimeTable{}, "TimeTable()"))
      .def_readwrite("block", &AnchoredPoint::block, "block index")
      .def_readwrite("schedule", &AnchoredPoint::schedule, "TimeTable scaling the velocity (its mean over each step)")
      .def_property(
          "point", [](const AnchoredPoint& a) { return vec_copy(a.point); },
          [](AnchoredPoint& a, const Vec2& v) { a.point = v; }, "(2,) material point and anchor start (m)")
      .def_property(
          "velocity", [](const AnchoredPoint& a) { return vec_copy(a.velocity); },
          [](AnchoredPoint& a, const Vec2& v) { a.velocity = v; }, "(2,) anchor velocity (m/s)")
      .def("__repr__", [](const AnchoredPoint& a) {
        std::ostringstream s;
        s << "AnchoredPoint(block=" << a.block << ", point=(" << a.point.x() << ", " << a.point.y()
          << "), velocity=(" << a.velocity.x() << ", " << a.velocity.y() << "))";
        return s.str();
      });
  add_copy<AnchoredPoint>(anchor);

  // Settings ------------------------------------------------------------------------------
  py::class_<SolverDiagnostics> diagnostics(
      m, "SolverDiagnostics",
      "Switches for diagnosing and measuring the linear solver and the open-close iteration\n"
      "(Settings.diagnostics): they change how an answer is reached, or what is printed, never the\n"
      "model; the defaults are every run's. A World takes them when it is made.\n"
      "SolverDiagnostics(**fields).");
  diagnostics.def(py::init([](const py::kwargs& kw) { return from_kwargs(SolverDiagnostics{}, kw, "SolverDiagnostics"); }))
      .def_readwrite("fill_ordering", &SolverDiagnostics::fill_ordering,
                     "FillOrdering of the CHOLMOD path. Default BlockMetis (another: other last bits)");
  // The numeric fields, their names, docs, defaults and ranges from the settings table.
  for (const SettingInfo& info : settings_table()) {
    if (info.group != "diagnostics" || info.type == SettingType::Choice) continue;
    const SettingInfo* entry = &info;  // the table lives as long as the process
    auto get = [entry](const SolverDiagnostics& d) -> py::object {
      Settings s;
      s.diagnostics = d;
      const double v = *setting_number(*entry, s);
      if (entry->type == SettingType::Boolean) return py::bool_(v != 0);
      if (entry->type == SettingType::Integer) return py::int_(static_cast<int>(v));
      return py::float_(v);
    };
    auto set = [entry](SolverDiagnostics& d, const py::object& value) {
      const bool is_bool = py::isinstance<py::bool_>(value);
      const bool fits = entry->type == SettingType::Boolean ? is_bool
                        : entry->type == SettingType::Integer ? py::isinstance<py::int_>(value) && !is_bool
                        : (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) && !is_bool;
      if (!fits)
        throw py::type_error("SolverDiagnostics." + entry->name + " takes " +
                             (entry->type == SettingType::Boolean ? "a bool" :
                              entry->type == SettingType::Integer ? "an int" : "a number") +
                             ", got " + std::string(py::str(value.get_type().attr("__name__"))));
      Settings s;
      s.diagnostics = d;
      set_setting_number(*entry, s, value.cast<double>());
      d = s.diagnostics;
    };
    const std::string range = entry->type == SettingType::Boolean ? "" : ", in " + range_text(*entry);
    static std::deque<std::string> docs;  // pybind11 may keep the pointer
    docs.push_back(entry->doc + range + ". Default " +
                   (entry->type == SettingType::Boolean ? (entry->default_value != 0 ? "True" : "False")
                                                        : entry->default_text));
    // Typed getters and setters, so that the signatures (and the stubs) name bool, int or float.
    auto add = [&]<py::typing::StringLiteral Type>() {
      using Value = Typed<Type>;
      diagnostics.def_property(
          entry->name.c_str(), [get](const SolverDiagnostics& d) { return Value(get(d)); },
          [set](SolverDiagnostics& d, const Value& value) { set(d, value); }, docs.back().c_str());
    };
    if (entry->type == SettingType::Boolean) add.template operator()<"bool">();
    else if (entry->type == SettingType::Integer) add.template operator()<"int">();
    else add.template operator()<"float">();
  }
  diagnostics
      .def("__eq__", [](const SolverDiagnostics& a, const SolverDiagnostics& b) { return a == b; }, py::is_operator());
  add_copy<SolverDiagnostics>(diagnostics);

  py::class_<Settings> settings(m, "Settings",
                                "Analysis settings. Settings(**fields) sets any of the fields below.");
  settings
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(Settings{}, kw, "Settings"); }))
      .def_readwrite("mode", &Settings::mode, "AnalysisMode: Dynamic, Static (default) or PureStatic")
      .def_readwrite("velocity_ratio", &Settings::velocity_ratio,
                     "dynamic mode: fraction of the end-of-step velocity carried into the next step, in [0, 1]\n"
                     "(Shi's dynamic parameter; 1 = undamped, the default; below 1 damps). Ignored in static modes")
      .def_readwrite("elastic", &Settings::elastic, "ElasticModel: PlaneStrain (default) or PlaneStress")
      .def_property(
          "gravity", [](const Settings& s) { return vec_copy(s.gravity); },
          [](Settings& s, const Vec2& g) { s.gravity = g; },
          "(2,) body acceleration (m/s^2), e.g. (0, -9.81); default (0, 0)")
      .def_readwrite("time_step", &Settings::time_step,
                     "initial dt (s); in static mode a pseudo-time that scales the inertia regulariser "
                     "2M/dt^2 and prescribed motions (rate * dt). Default 1e-3")
      .def_readwrite("max_time_step", &Settings::max_time_step, "g1: dt never exceeds this (s). Default 1e-3")
      .def_readwrite("max_displacement_ratio", &Settings::max_displacement_ratio,
                     "g2 (-): target largest vertex move per step / w0. Default 0.01")
      .def_readwrite("adapt_time_step", &Settings::adapt_time_step,
                     "grow dt (x1.3 at most) / shrink it to hold g2. Default True")
      .def_readwrite("penalty_factor", &Settings::penalty_factor,
                     "pn = penalty_factor * E_max (N/m per m of thickness) at the first step (paper eq. 5). Default 100")
      .def_readwrite("adaptive_penalty", &Settings::adaptive_penalty,
                     "after each step pn <- max(pm / penetration_target, 1/3) pn, pm = largest "
                     "penetration / w0 (paper eq. 6). Default True")
      .def_readwrite("penetration_target", &Settings::penetration_target,
                     "g3 (-, times w0): target penetration of the adaptive penalty. Default 4e-4")
      .def_readwrite("shear_stiffness_ratio", &Settings::shear_stiffness_ratio,
                     "ks = ratio * pn (-). Default 0.4")
      .def_readwrite("fixed_point_penalty_factor", &Settings::fixed_point_penalty_factor,
                     "anchored-point spring = factor * E_max (N/m per m). Default 1e4")
      .def_readwrite("search_distance", &Settings::search_distance,
                     "d0 (m): contact search distance; 0 means Shi's default 2.5 g2 w0")
      .def_readwrite("angle_tolerance_deg", &Settings::angle_tolerance_deg,
                     "h1 (deg): vertex-vertex cone tolerance, in [0, 45). Default 3")
      .def_readwrite("open_to_close_tolerance", &Settings::open_to_close_tolerance,
                     "s0 (-, times w0): an open contact closes when gap < -s0 w0. Default 0")
      .def_readwrite("close_to_open_tolerance", &Settings::close_to_open_tolerance,
                     "f0 (-, times w0): a closed contact opens when gap > f0 w0. Default 2e-7")
      .def_readwrite("penetration_limit", &Settings::penetration_limit,
                     "d9 (m): largest penetration accepted at the end of a step (redone with pn x 10 "
                     "beyond); 0 means max(0.3 d0, 3 g3 w0)")
      .def_readwrite("min_penalty_factor", &Settings::min_penalty_factor,
                     "the adaptive rule keeps pn >= factor * E_max (-). Default 1")
      .def_readwrite("max_penalty_growth", &Settings::max_penalty_growth,
                     "largest growth of pn in one step (-). Default 10")
      .def_readwrite("open_close_limit", &Settings::open_close_limit,
                     "open-close iterations per attempt before the time step is cut (unless few contacts "
                     "still change, see open_close_wave_limit). Default 8")
      .def_readwrite("open_close_wave_limit", &Settings::open_close_wave_limit,
                     "past open_close_limit the loop goes on while an iteration changes at most "
                     "max(8, contacts / 500) contacts, up to this many iterations; 0 (default) means "
                     "max(open_close_limit, ceil(sqrt(blocks))), World.open_close_wave_limit tells the value in use. "
                     "On a step's last attempt (dt at its floor) the loop runs on to 4 x this limit")
      .def_readwrite("friction_settle_limit", &Settings::friction_settle_limit,
                     "once no contact changes state, up to this many re-solves (on the same factor) with the "
                     "last solve's sliding friction, until it settles; 0: the friction lags one iterate ([N]). "
                     "Default 20")
      .def_readwrite("friction_settle_tolerance", &Settings::friction_settle_tolerance,
                     "settled when no sliding contact's normal force moved more than this times the largest "
                     "normal force between two solves (-), in (0, 1]. Default 1e-6")
      .def_readwrite("step_cut_factor", &Settings::step_cut_factor, "dt multiplier on a cut (-), in (0, 1). Default 0.3")
      .def_readwrite("max_step_cuts", &Settings::max_step_cuts, "attempts per step. Default 12")
      .def_readwrite("time_step_hold_iterations", &Settings::time_step_hold_iterations,
                     "N > 0: dt does not grow after a step that needed more than N open-close iterations or "
                     "was cut (more than one attempt); 0 (default): off, dt grows x 1.3 a step as g2 allows "
                     "([N]'s rule). Fewer redone steps in dense packings; it changes the run's path")
      .def_readwrite("prediction_iterations", &Settings::prediction_iterations,
                     "conjugate-gradient iterations of the state prediction before a step's factorisation "
                     "(CHOLMOD path, 1,000 unknowns and up), preconditioned by the last step's factor; "
                     "0: off. Default 6. It changes the run's path (the loop may settle on other allowed states)")
      .def_readwrite("threads", &Settings::threads,
                     "threads a step keeps busy, the calling one included (1 to 64, default 2): the World's "
                     "own task pool, which takes the second half of the contact detection (from 2,000 "
                     "candidate pairs), the analysis and factor copy made ahead (CHOLMOD path) and the "
                     "subtrees of a supernodal factorisation (the BLAS under them on one thread). The bits "
                     "do not depend on the count; 1 puts everything on the calling thread "
                     "(docs/engine.md, 'Threads'). dda.blas_description() names the BLAS")
      .def_readwrite("min_time_step", &Settings::min_time_step,
                     "dt is never cut below this (s); 0 means max_time_step / 100")
      .def_readwrite("fail_on_unconverged", &Settings::fail_on_unconverged,
                     "raise SolverError instead of accepting (and flagging) a step whose open-close "
                     "loop did not settle at the smallest dt. Default False")
      .def_readwrite("exact_rotation", &Settings::exact_rotation,
                     "post-correct the rigid rotation so that blocks keep their area. Default True")
      .def_readwrite("linear_solver", &Settings::linear_solver,
                     "factorisation of K D = F (LinearSolverKind). Default Auto: LDL^T below 1,000 unknowns, "
                     "CHOLMOD from there up")
      .def_readwrite("diagnostics", &Settings::diagnostics,
                     "SolverDiagnostics: diagnosis and measurement switches (the defaults are every run's)");
  add_copy<Settings>(settings);

  // Scene ---------------------------------------------------------------------------------
  bind_copying_list<Material>(m, "MaterialList");
  bind_copying_list<BlockSpec>(m, "BlockSpecList");
  bind_copying_list<JointRule>(m, "JointRuleList");
  bind_copying_list<PointLoad>(m, "PointLoadList");
  bind_copying_list<AnchoredPoint>(m, "AnchoredPointList");
  py::implicitly_convertible<py::list, std::vector<Material>>();
  py::implicitly_convertible<py::list, std::vector<BlockSpec>>();
  py::implicitly_convertible<py::list, std::vector<JointRule>>();
  py::implicitly_convertible<py::list, std::vector<PointLoad>>();
  py::implicitly_convertible<py::list, std::vector<AnchoredPoint>>();
  py::implicitly_convertible<py::tuple, std::vector<Material>>();
  py::implicitly_convertible<py::tuple, std::vector<BlockSpec>>();
  py::implicitly_convertible<py::tuple, std::vector<JointRule>>();
  py::implicitly_convertible<py::tuple, std::vector<PointLoad>>();
  py::implicitly_convertible<py::tuple, std::vector<AnchoredPoint>>();

  py::class_<Scene> scene(m, "Scene",
                          "Everything a simulation starts from, as plain data; World(scene) validates and\n"
                          "copies it. The lists (blocks, materials, ...) hand out copies of their items: change an\n"
                          "item by assigning it back (b = scene.blocks[0]; b.model = ...; scene.blocks[0] = b).");
  scene.def(py::init<>())
      .def_readwrite("materials", &Scene::materials, "MaterialList (default: one Material())")
      .def_readwrite("blocks", &Scene::blocks, "BlockSpecList")
      .def_readwrite("default_joint", &Scene::default_joint, "JointProperties for group pairs without a rule")
      .def_readwrite("joints", &Scene::joints, "JointRuleList")
      .def_readwrite("point_loads", &Scene::point_loads, "PointLoadList")
      .def_readwrite("anchored_points", &Scene::anchored_points, "AnchoredPointList")
      .def_readwrite("settings", &Scene::settings, "Settings (edited in place)")
      .def_readwrite("run", &Scene::run, "RunRequest: the stop condition and outputs of dda run (edited in place)")
      .def("add_block", [](Scene& s, const BlockSpec& b) { return s.add_block(b); }, py::arg("block"),
           "Adds a block and returns its index.")
      .def(
          "add_block",
          [](Scene& s, const ArrayLike& vertices, const py::kwargs& kw) {
            BlockSpec b;
            b.vertices = to_vertices(vertices);
            return s.add_block(from_kwargs(std::move(b), kw, "add_block"));
          },
          py::arg("vertices"),
          "add_block(vertices, **BlockSpec fields): builds the BlockSpec from an (N, 2) array and adds it.")
      .def(
          "add_material",
          [](Scene& s, const Material& mat) {
            s.materials.push_back(mat);
            return static_cast<int>(s.materials.size()) - 1;
          },
          py::arg("material"), "Appends a material and returns its index.")
      .def(
          "add_joint_rule",
          [](Scene& s, const JointRule& r) {
            s.joints.push_back(r);
            return static_cast<int>(s.joints.size()) - 1;
          },
          py::arg("rule"), "Appends a joint rule and returns its index.")
      .def(
          "add_point_load",
          [](Scene& s, const PointLoad& l) {
            s.point_loads.push_back(l);
            return static_cast<int>(s.point_loads.size()) - 1;
          },
          py::arg("load"), "Appends a point load and returns its index (World.set_point_load).")
      .def(
          "add_anchored_point",
          [](Scene& s, const AnchoredPoint& a) {
            s.anchored_points.push_back(a);
            return static_cast<int>(s.anchored_points.size()) - 1;
          },
          py::arg("anchor"), "Appends an anchored point and returns its index.")
      .def("__repr__", [](const Scene& s) {
        std::ostringstream o;
        const AnalysisMode m = s.settings.mode;
        o << "Scene(<" << s.blocks.size() << " blocks, " << s.materials.size() << " materials, "
          << s.point_loads.size() << " point loads, " << s.anchored_points.size() << " anchored points>, mode="
          << (m == AnalysisMode::Dynamic ? "dynamic" : m == AnalysisMode::Static ? "static" : "pure_static")
          << (m == AnalysisMode::Dynamic ? "" : " (time is a pseudo-time: no velocity carried between steps)")
          << ", time_step=" << s.settings.time_step << " s)";
        return o.str();
      });
  add_copy<Scene>(scene);
}

}  // namespace dda_py
