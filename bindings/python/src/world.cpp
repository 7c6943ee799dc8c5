// SPDX-License-Identifier: MIT
// dda._core: World, StepReport, StageTimes, Contact. The block state is exposed as
// read-only numpy views of the World's own arrays (no copy; numpy `base` is the World, so a
// view keeps its World alive). The block arrays are sized once, when the World is built, and
// never reallocate; they are overwritten in place by every step, so a view always shows the
// current state. Contacts change in number from step to step: they are returned as copies.
#include <Python.h>

#include <sstream>

#include "bindings.h"
#include "dda/solver.h"

using namespace dda_py;

namespace {

using dda::World;

constexpr py::ssize_t kD = sizeof(double);

template <class T>
py::ssize_t stride_of() {
  return static_cast<py::ssize_t>(sizeof(T));
}

// Eigen fixed-size vectors are plain arrays of doubles (no padding before the data).
static_assert(sizeof(dda::Vec2) == 2 * sizeof(double), "Vec2 must be 2 contiguous doubles");
static_assert(sizeof(dda::Vec3) == 3 * sizeof(double), "Vec3 must be 3 contiguous doubles");
static_assert(sizeof(dda::Vec6) == 6 * sizeof(double), "Vec6 must be 6 contiguous doubles");
static_assert(sizeof(int) == 4, "vertex_begin is exposed as int32");

// (N, k) view of a std::vector of fixed-size Eigen vectors.
template <class Vec>
py::array vec_view(const py::handle& owner, const std::vector<Vec>& v) {
  constexpr int k = Vec::SizeAtCompileTime;
  return view<double>(owner, v.empty() ? nullptr : v.front().data(),
                      {static_cast<py::ssize_t>(v.size()), k}, {stride_of<Vec>(), kD});
}

py::array scalar_view(const py::handle& owner, const std::vector<double>& v) {
  return view<double>(owner, v.data(), {static_cast<py::ssize_t>(v.size())}, {kD});
}

void check_block(const World& w, int i) {
  if (i < 0 || i >= w.blocks().count())
    throw py::index_error("block " + std::to_string(i) + " does not exist (the world has " +
                          std::to_string(w.blocks().count()) + " blocks)");
}

std::string report_repr(const dda::StepReport& r) {
  std::ostringstream s;
  s << "StepReport(step=" << r.step << ", time_s=" << r.time << ", dt_s=" << r.dt
    << ", attempts=" << r.attempts << ", converged=" << (r.converged ? "True" : "False")
    << ", pairs=" << r.contacts << " (closed " << r.sliding + r.locked << ": sliding " << r.sliding << ", locked "
    << r.locked << "; open " << r.open << "), max_penetration_m=" << r.max_penetration << ", penalty=" << r.penalty
    << " N/m per m)";
  return s.str();
}

}  // namespace

namespace dda_py {

void init_world(py::module_& m) {
  using namespace dda;

  // StageTimes, StepReport ----------------------------------------------------------------
  py::class_<StageTimes>(m, "StageTimes", "Seconds spent in each pipeline stage during one step.")
      .def_readonly("broad_phase", &StageTimes::broad_phase, "(s)")
      .def_readonly("contact_detect", &StageTimes::contact_detect, "(s)")
      .def_readonly("pattern", &StageTimes::pattern, "choosing the step's matrix pattern and building it (s)")
      .def_readonly("assemble_block", &StageTimes::assemble_block, "(s)")
      .def_readonly("assemble_contact", &StageTimes::assemble_contact, "(s)")
      .def_readonly("factorize", &StageTimes::factorize, "(s)")
      .def_readonly("solve", &StageTimes::solve, "(s)")
      .def_readonly("open_close", &StageTimes::open_close, "(s)")
      .def_readonly("update", &StageTimes::update, "(s)")
      .def("total", &StageTimes::total, "sum of the stages (s)")
      .def("as_dict", [](const StageTimes& t) {
        py::dict d;
        d["broad_phase"] = t.broad_phase;
        d["contact_detect"] = t.contact_detect;
        d["pattern"] = t.pattern;
        d["assemble_block"] = t.assemble_block;
        d["assemble_contact"] = t.assemble_contact;
        d["factorize"] = t.factorize;
        d["solve"] = t.solve;
        d["open_close"] = t.open_close;
        d["update"] = t.update;
        return d;
      }, "the stage times as a dict (s)");

  py::class_<StepReport>(m, "StepReport", "What one step did (returned by World.step).")
      .def_readonly("step", &StepReport::step, "index of this step (0-based)")
      .def_readonly("time_s", &StepReport::time, "time at the end of the step (s)")
      .def_readonly("dt_s", &StepReport::dt, "accepted time step (s)")
      .def_readonly("attempts", &StepReport::attempts, "1 + number of redos")
      .def_readonly("cuts", &StepReport::cuts, "list of StepCut: reason of each redo, in order")
      .def_readonly("converged", &StepReport::converged,
                    "False: open-close did not settle even at the smallest dt")
      .def_readonly("open_close_iterations", &StepReport::open_close_iterations, "in the accepted attempt")
      .def_readonly("predicted_changes", &StepReport::predicted_changes,
                    "contact state changes picked by the state predictions, over all attempts (CHOLMOD path; "
                    "Settings.prediction_iterations)")
      .def_readonly("total_iterations", &StepReport::total_iterations, "over all attempts")
      .def_readonly("friction_solves", &StepReport::friction_solves,
                    "re-solves of the friction settling (Settings.friction_settle_limit), all attempts; each "
                    "reuses the factor")
      .def_readonly("friction_settled", &StepReport::friction_settled,
                    "False: the accepted attempt's friction had not settled within friction_settle_limit")
      .def_readonly("friction_change", &StepReport::friction_change,
                    "the accepted attempt's last largest change of a sliding contact's normal force, over the "
                    "largest normal force (-)")
      .def_readonly("contacts", &StepReport::contacts,
                    "number of contact pairs the search found, open ones included (closed = sliding + locked)")
      .def_property_readonly(
          "closed", [](const StepReport& r) { return r.sliding + r.locked; }, "contacts that carry force (sliding + locked)")
      .def_readonly("open", &StepReport::open, "open pairs (within the search distance, carrying no force)")
      .def_readonly("sliding", &StepReport::sliding, "sliding contacts")
      .def_readonly("locked", &StepReport::locked, "locked contacts")
      .def_readonly("max_penetration_m", &StepReport::max_penetration,
                    "largest penetration at the end of the step (m)")
      .def_readonly("max_displacement_ratio", &StepReport::max_displacement_ratio,
                    "largest vertex displacement / w0 (-)")
      .def_readonly("penalty", &StepReport::penalty, "pn used in the step (N/m per m of thickness)")
      .def_readonly("residual", &StepReport::residual, "||K D - F|| / ||F|| of the last solve (-)")
      .def_readonly("unknowns", &StepReport::unknowns, "number of free unknowns in the system")
      .def_readonly("pattern_reused", &StepReport::pattern_reused,
                    "symbolic factorisation reused from the previous step")
      .def_readonly("pattern_growths", &StepReport::pattern_growths,
                    "times the matrix pattern grew within the step (CHOLMOD path: a contact closed "
                    "whose block pair the pattern left out)")
      .def_readonly("times", &StepReport::times, "StageTimes of this step")
      .def("__repr__", &report_repr);

  // Contact -------------------------------------------------------------------------------
  py::class_<Contact>(m, "Contact",
                      "A contact (a copy): vertex va of block a touches edge vb (VertexEdge: vertex vb to\n"
                      "vb+1) or vertex vb (VertexVertex) of block b.")
      .def_readonly("kind", &Contact::kind, "ContactKind")
      .def_readonly("a", &Contact::a, "block a (the vertex side)")
      .def_readonly("va", &Contact::va, "vertex of block a")
      .def_readonly("b", &Contact::b, "block b")
      .def_readonly("vb", &Contact::vb, "edge (VertexEdge) or vertex (VertexVertex) of block b")
      .def_readonly("state", &Contact::state, "ContactState: Open, Sliding or Locked")
      .def_readonly("slip_sign", &Contact::slip_sign, "direction of slip along the tangent while sliding (+1 / -1)")
      .def_readonly("shear_elastic", &Contact::shear_elastic, "elastic shear displacement of the shear spring (m)")
      .def_readonly("gap", &Contact::gap, "signed normal gap at the end of the step (m); < 0 penetration")
      .def_readonly("normal_force", &Contact::normal_force, "compression positive (N/m)")
      .def_readonly("shear_force", &Contact::shear_force,
                    "force on block a along the tangent t = (-n_y, n_x) (N/m)")
      .def_property_readonly("point", [](const Contact& c) { return vec_copy(c.point); }, "(2,) contact point (m)")
      .def_property_readonly("normal", [](const Contact& c) { return vec_copy(c.normal); },
                             "(2,) unit normal, from b toward a")
      .def_readonly("length", &Contact::length, "L_c for cohesion and tensile strength (m)")
      .def_readonly("bonded", &Contact::bonded, "carries cohesion / tension until it first opens or slides")
      .def("__repr__", [](const Contact& c) {
        std::ostringstream s;
        s << "Contact(" << to_string(c.kind) << ", a=" << c.a << ", va=" << c.va << ", b=" << c.b
          << ", vb=" << c.vb << ", state=" << to_string(c.state) << ", normal_force=" << c.normal_force
          << ", gap=" << c.gap << ")";
        return s.str();
      });

  // World ---------------------------------------------------------------------------------
  py::class_<World> world(
      m, "World",
      "The state of a running simulation, built from a Scene (copied and validated: ValueError\n"
      "names the block or parameter), advanced by step().\n\n"
      "State arrays (vertices, centroids, stresses, ...) are read-only numpy views of the World's\n"
      "own memory, not copies: they keep the World alive and show the current state after every\n"
      "step without being fetched again. The block arrays never reallocate after construction; copy\n"
      "(np.array(view)) to keep a snapshot.");
  world
      .def(py::init<const Scene&>(), py::arg("scene"))
      .def("step", &World::step, py::call_guard<py::gil_scoped_release>(),
           "Advances one step; returns its StepReport. Raises SolverError when the step cannot be\n"
           "completed (the world is then left at the last good state). The step runs without the\n"
           "GIL: other Python threads go on, and must not touch this World until it returns.")
      // World.run(steps | until=, observer=, progress=) is the dda package's (_run.py).
      .def_property_readonly("time", &World::time, "simulated time (s)")
      .def_property_readonly("time_step", &World::time_step, "dt for the next step (s)")
      .def_property_readonly("set_time_step_value", &World::set_time_step_value,
                             "the dt the run is set to (s): Settings.time_step capped by max_time_step, or the last "
                             "set_time_step(); with adapt_time_step off dt grows back to it after a step cut")
      .def_property_readonly("penalty", &World::penalty, "pn for the next step (N/m per m)")
      .def_property_readonly("w0", &World::w0, "half the largest model extent (m)")
      .def_property_readonly("step_count", &World::step_count, "steps taken so far")
      .def_property_readonly("search_distance", &World::search_distance, "d0, contact search distance (m)")
      .def_property_readonly("penetration_limit", &World::penetration_limit,
                             "d9, largest penetration accepted at the end of a step (m)")
      .def_property_readonly("open_close_wave_limit", &World::open_close_wave_limit,
                             "most open-close iterations per attempt while few contacts change (Settings."
                             "open_close_wave_limit or its automatic value)")
      .def_property_readonly("active_solver", [](const World& w) { return w.solver_state().active; },
                             "the factorisation the last analysis used (LinearSolverKind; Auto resolved by size)")
      .def_property_readonly("max_youngs_modulus", &World::max_youngs_modulus, "E_max over the materials (Pa)")
      .def_property_readonly("block_count", [](const World& w) { return w.blocks().count(); }, "number of blocks N")
      .def_property_readonly(
          "vertex_count", [](const World& w) { return static_cast<int>(w.blocks().xy.size() / 2); },
          "total number of vertices V")
      .def_property_readonly(
          "scene", [](const World& w) { return w.scene(); },
          "a copy of the world's scene (point-load forces as last set)")
      .def_property_readonly(
          "settings", [](const World& w) { return w.settings(); }, "a copy of the settings")
      .def("state_hash", &World::state_hash,
           "FNV-1a hash (int, 64-bit) of the full state: vertices, stresses, velocities, rotations,\n"
           "contact memory, pn, dt, time. The same scene gives the same hash as from C++.")
      .def(
          "set_point_load", [](World& w, int load, const Vec2& force) { w.set_point_load(load, force); },
          py::arg("load"), py::arg("force"),
          "Sets the force (N/m) of point load `load`; IndexError if it does not exist.")
      .def(
          "set_prescribed",
          [](World& w, int block, int mask, const Vec6& rate) {
            if (mask < 0 || mask > 63)
              throw py::value_error("set_prescribed: mask must be a 6-bit mask (0..63), got " + std::to_string(mask));
            w.set_prescribed(block, static_cast<std::uint8_t>(mask), rate);
          },
          py::arg("block"), py::arg("mask"), py::arg("rate"),
          "Prescribes the unknowns in `mask` (bit k = Dof k) of `block` to move at `rate` (6,)\n"
          "(m/s, rad/s, 1/s) from the next step on; IndexError if the block does not exist.")
      .def("set_time_step", &World::set_time_step, py::arg("dt"),
           "Sets dt for the next step (s), capped at max_time_step.")
      .def("set_penalty", &World::set_penalty, py::arg("pn"), "Sets pn for the next step (N/m per m).")
      .def("set_time_step_hold", &World::set_time_step_hold, py::arg("iterations"),
           "Sets Settings.time_step_hold_iterations between steps (>= 0; 0: off), e.g. for a resumed run.")
      .def("set_prediction_iterations", &World::set_prediction_iterations, py::arg("iterations"),
           "Sets Settings.prediction_iterations between steps (>= 0; 0: off).")
      .def("set_friction_settling", &World::set_friction_settling, py::arg("limit"), py::arg("tolerance"),
           "Sets Settings.friction_settle_limit (>= 0; 0: the friction lags one iterate) and\n"
           "friction_settle_tolerance (in (0, 1]) between steps; ValueError naming the one out of range.")
      .def("set_threads", &World::set_threads, py::arg("threads"),
           "Sets Settings.threads between steps (1 to 64): the threads of the World's own task pool "
           "(the bits do not depend on them).")
      .def("set_block_model", &World::set_block_model, py::arg("block"), py::arg("model"),
           "Switches `block` between BlockModel.Deformable (6 unknowns) and BlockModel.Rigid (3) from the\n"
           "next step on. To rigid, the strain parts of its velocity and last displacement are zeroed and\n"
           "its stress is kept, no longer updated. ValueError for a fixed block or model Fixed, or when a\n"
           "prescribed unknown is not in the new model; IndexError if the block does not exist.")
      .def("set_analysis_mode", &World::set_analysis_mode, py::arg("mode"), py::arg("velocity_ratio") = 1.0,
           "Switches the AnalysisMode from the next step on; velocity_ratio in [0, 1] is the fraction of\n"
           "velocity carried between steps in dynamic mode (1 = undamped). Leaving dynamic mode zeroes\n"
           "the velocities. ValueError for a ratio outside [0, 1].")
      .def(
          "point_load_position",
          [](const World& w, int load) {
            if (load < 0 || load >= static_cast<int>(w.scene().point_loads.size()))
              throw py::index_error("point load " + std::to_string(load) + " does not exist");
            return vec_copy(w.point_load_position(load));
          },
          py::arg("load"), "Current position (m) of the material point of a point load.")
      .def(
          "anchor_position",
          [](const World& w, int anchor) {
            if (anchor < 0 || anchor >= static_cast<int>(w.scene().anchored_points.size()))
              throw py::index_error("anchored point " + std::to_string(anchor) + " does not exist");
            return vec_copy(w.anchor_position(anchor));
          },
          py::arg("anchor"), "Current position (m) of the material point of an anchored point.")
      .def(
          "joint",
          [](const World& w, int a, int b) {
            check_block(w, a);
            check_block(w, b);
            return w.joint(a, b);
          },
          py::arg("block_a"), py::arg("block_b"), "JointProperties between two blocks (a copy).")
      .def("step_cuts_log", &World::step_cuts_log,
           "Reports (copies) of every step that needed a redo or did not converge.")
      // State views (no copies) ------------------------------------------------------------
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            const World& w = self.cast<const World&>();
            const auto& xy = w.blocks().xy;
            return view<double>(self, xy.data(), {static_cast<py::ssize_t>(xy.size() / 2), 2}, {2 * kD, kD});
          },
          "(V, 2) float64 view: all vertex coordinates (m); block i owns rows "
          "vertex_begin[i]:vertex_begin[i+1]")
      .def_property_readonly(
          "vertex_begin",
          [](const py::object& self) {
            const auto& vb = self.cast<const World&>().blocks().vertex_begin;
            return view<int>(self, vb.data(), {static_cast<py::ssize_t>(vb.size())}, {stride_of<int>()});
          },
          "(N+1,) int32 view: CSR offsets of the blocks' vertices")
      .def(
          "block_vertices",
          [](const py::object& self, int i) {
            const World& w = self.cast<const World&>();
            check_block(w, i);
            const auto& b = w.blocks();
            return view<double>(self, b.xy.data() + 2 * b.vertex_begin[i], {b.vertex_count(i), 2}, {2 * kD, kD});
          },
          py::arg("block"), "(V_i, 2) float64 view of the vertices of one block (m)")
      .def_property_readonly(
          "centroids", [](const py::object& self) { return vec_view(self, self.cast<const World&>().blocks().centroid); },
          "(N, 2) float64 view: block centroids (m)")
      .def_property_readonly(
          "initial_centroids",
          [](const py::object& self) { return vec_view(self, self.cast<const World&>().blocks().initial_centroid); },
          "(N, 2) float64 view: block centroids at the start (m)")
      .def_property_readonly(
          "stresses", [](const py::object& self) { return vec_view(self, self.cast<const World&>().blocks().stress); },
          "(N, 3) float64 view: sigma_x, sigma_y, tau_xy (Pa), tension positive")
      .def_property_readonly(
          "velocities",
          [](const py::object& self) { return vec_view(self, self.cast<const World&>().blocks().velocity); },
          "(N, 6) float64 view: D-rate (m/s, rad/s, 1/s); zero in static mode")
      .def_property_readonly(
          "displacements",
          [](const py::object& self) {
            return vec_view(self, self.cast<const World&>().blocks().last_displacement);
          },
          "(N, 6) float64 view: D of the last accepted step (m, rad, -)")
      .def_property_readonly(
          "rotations_rad",
          [](const py::object& self) { return scalar_view(self, self.cast<const World&>().blocks().rotation_rad); },
          "(N,) float64 view: cumulative rigid rotation (rad), unwrapped, counter-clockwise positive")
      .def_property_readonly(
          "areas", [](const py::object& self) { return scalar_view(self, self.cast<const World&>().blocks().area); },
          "(N,) float64 view: block areas S (m^2)")
      .def_property_readonly(
          "contact_forces",
          [](const py::object& self) { return vec_view(self, self.cast<const World&>().blocks().contact_force); },
          "(N, 2) float64 view: resultant contact force on each block, last step (N/m)")
      .def_property_readonly(
          "block_models",
          [](const World& w) {
            py::list l;
            for (BlockModel x : w.blocks().model) l.append(py::cast(x));
            return l;
          },
          "list of BlockModel, one per block")
      .def_property_readonly(
          "prescribed_masks",
          [](const World& w) {
            const auto& m = w.blocks().prescribed;
            return py::array_t<std::uint8_t>(static_cast<py::ssize_t>(m.size()), m.data());
          },
          "(N,) uint8 copy: bit k set where the block's unknown k (u0, v0, r0, ...) is prescribed; 0 free")
      // Contacts (copies) ------------------------------------------------------------------
      .def("contacts", &World::contacts, "The contacts of the last step, as a list of Contact (copies).")
      .def(
          "contact_arrays",
          [](const World& w) {
            const auto& cs = w.contacts();
            const auto n = static_cast<py::ssize_t>(cs.size());
            py::array_t<std::int32_t> a(n), va(n), b(n), vb(n);
            py::array_t<std::uint8_t> kind(n), state(n);
            py::array_t<std::int8_t> slip(n);
            py::array_t<bool> bonded(n);
            py::array_t<double> fn(n), fs(n), gap(n), shear(n), length(n);
            py::array_t<double> point({n, py::ssize_t{2}}), normal({n, py::ssize_t{2}});
            auto a_ = a.mutable_unchecked<1>(), va_ = va.mutable_unchecked<1>(), b_ = b.mutable_unchecked<1>(),
                 vb_ = vb.mutable_unchecked<1>();
            auto kind_ = kind.mutable_unchecked<1>(), state_ = state.mutable_unchecked<1>();
            auto slip_ = slip.mutable_unchecked<1>();
            auto bonded_ = bonded.mutable_unchecked<1>();
            auto fn_ = fn.mutable_unchecked<1>(), fs_ = fs.mutable_unchecked<1>(), gap_ = gap.mutable_unchecked<1>(),
                 shear_ = shear.mutable_unchecked<1>(), length_ = length.mutable_unchecked<1>();
            auto point_ = point.mutable_unchecked<2>(), normal_ = normal.mutable_unchecked<2>();
            for (py::ssize_t k = 0; k < n; ++k) {
              const Contact& c = cs[static_cast<size_t>(k)];
              a_(k) = c.a;
              va_(k) = c.va;
              b_(k) = c.b;
              vb_(k) = c.vb;
              kind_(k) = static_cast<std::uint8_t>(c.kind);
              state_(k) = static_cast<std::uint8_t>(c.state);
              slip_(k) = static_cast<std::int8_t>(c.slip_sign);
              bonded_(k) = c.bonded;
              fn_(k) = c.normal_force;
              fs_(k) = c.shear_force;
              gap_(k) = c.gap;
              shear_(k) = c.shear_elastic;
              length_(k) = c.length;
              point_(k, 0) = c.point.x();
              point_(k, 1) = c.point.y();
              normal_(k, 0) = c.normal.x();
              normal_(k, 1) = c.normal.y();
            }
            py::dict d;
            d["a"] = a;
            d["va"] = va;
            d["b"] = b;
            d["vb"] = vb;
            d["kind"] = kind;
            d["state"] = state;
            d["slip_sign"] = slip;
            d["bonded"] = bonded;
            d["normal_force"] = fn;
            d["shear_force"] = fs;
            d["gap"] = gap;
            d["shear_elastic"] = shear;
            d["length"] = length;
            d["point"] = point;
            d["normal"] = normal;
            return d;
          },
          "The contacts of the last step as a dict of numpy arrays (copies), M = number of contacts:\n"
          "a, va, b, vb (M,) int32; kind (M,) uint8 (int(ContactKind)); state (M,) uint8\n"
          "(int(ContactState)); slip_sign (M,) int8; bonded (M,) bool; normal_force, shear_force (M,)\n"
          "(N/m); gap, shear_elastic, length (M,) (m); point (M, 2) (m); normal (M, 2) unit, b toward a.")
      .def("__repr__", [](const World& w) {
        std::ostringstream s;
        s << "World(<" << w.blocks().count() << " blocks, " << w.contacts().size() << " contacts>, step_count="
          << w.step_count() << ", time=" << w.time() << ")";
        return s.str();
      });
}

}  // namespace dda_py
