// SPDX-License-Identifier: MIT
// dda._core: module set-up, error translation, enums, polygon geometry and the
// verification scenes (dda::scenes). Scene types: scene.cpp; the World: world.cpp; the biaxial
// test and run folder writers: biaxial.cpp; the analysis submodule: analysis.cpp.
#include <cmath>
#include <sstream>

#include "bindings.h"
#include "dda/biaxial_settings.h"
#include "dda/settings_table.h"
#include "dda/solver.h"

#ifndef DDA_VERSION_STRING
#define DDA_VERSION_STRING "0.0.0"
#endif

namespace dda_py {

std::vector<dda::Vec2> to_vertices(const py::handle& obj, const char* what) {
  Float2D a = Float2D::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(what) + " must be an (N, 2) array of float coordinates");
  }
  if (a.ndim() != 2 || a.shape(1) != 2) {
    std::ostringstream msg;
    msg << what << " must be an (N, 2) array, got shape (";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) msg << (k ? ", " : "") << a.shape(k);
    msg << (a.ndim() == 1 ? ",)" : ")");
    throw py::value_error(msg.str());
  }
  auto r = a.unchecked<2>();
  std::vector<dda::Vec2> v;
  v.reserve(static_cast<size_t>(r.shape(0)));
  for (py::ssize_t k = 0; k < r.shape(0); ++k) v.emplace_back(r(k, 0), r(k, 1));
  return v;
}

py::array from_vertices(const std::vector<dda::Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (size_t k = 0; k < v.size(); ++k) {
    m(k, 0) = v[k].x();
    m(k, 1) = v[k].y();
  }
  return a;
}

py::array make_read_only(py::array a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace dda_py

using namespace dda_py;

namespace {

PYBIND11_CONSTINIT py::gil_safe_call_once_and_store<py::object> solver_error_storage;

void init_errors(py::module_& m) {
  auto& stored = solver_error_storage.call_once_and_store_result([&]() {
    py::dict attrs;
    attrs["step"] = -1;
    attrs["block"] = -1;
    attrs["contact"] = -1;
    PyObject* type = PyErr_NewExceptionWithDoc(
        "dda.SolverError",
        "Numerical failure in a step (singular system, non-finite values, an open-close loop\n"
        "that does not settle, penetration past the bound). Subclass of RuntimeError.\n\n"
        "Attributes:\n"
        "    step (int): index of the step where it happened.\n"
        "    block (int): the offending block, -1 if none.\n"
        "    contact (int): the offending contact slot, -1 if none.\n\n"
        "The world is left at the last good state.",
        PyExc_RuntimeError, attrs.ptr());
    if (!type) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(type);
  });
  m.attr("SolverError") = stored.get_stored();

  // dda::InputError (a std::invalid_argument) -> ValueError, std::out_of_range -> IndexError, as
  // pybind11's own translator maps them, but with the message decoded leniently: a refused file's
  // excerpt may hold bytes that are not UTF-8, which pybind11's strict decode turns into a
  // UnicodeDecodeError that hides the message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      PyObject* text = PyUnicode_DecodeUTF8(what.data(), static_cast<Py_ssize_t>(what.size()), "backslashreplace");
      if (!text) return;  // the decode's own error is set
      PyErr_SetObject(PyExc_ValueError, text);
      Py_DECREF(text);
    } catch (const dda::SolverError& e) {
      py::object type = solver_error_storage.get_stored();
      py::object inst = type(py::str(e.what()));
      inst.attr("step") = e.step();
      inst.attr("block") = e.block();
      inst.attr("contact") = e.contact();
      PyErr_SetObject(type.ptr(), inst.ptr());
    }
  });
}

void init_enums(py::module_& m) {
  py::enum_<dda::BlockModel>(m, "BlockModel",
                             "Which of Shi's six unknowns a block solves for.")
      .value("Deformable", dda::BlockModel::Deformable,
             "all six: u0, v0, r0, eps_x, eps_y, gamma_xy (Shi's first-order kinematics)")
      .value("Rigid", dda::BlockModel::Rigid, "u0, v0, r0 only (strain held at zero)")
      .value("Fixed", dda::BlockModel::Fixed, "none: never moves, stays out of the matrix");
  py::enum_<dda::AnalysisMode>(m, "AnalysisMode")
      .value("Dynamic", dda::AnalysisMode::Dynamic,
             "velocities carried from step to step (Newmark beta = 1/2, gamma = 1)")
      .value("Static", dda::AnalysisMode::Static,
             "velocities zeroed each step; inertia term kept as a regulariser")
      .value("PureStatic", dda::AnalysisMode::PureStatic,
             "no inertia term: a block without support makes the system singular (SolverError)");
  py::enum_<dda::ElasticModel>(m, "ElasticModel")
      .value("PlaneStress", dda::ElasticModel::PlaneStress)
      .value("PlaneStrain", dda::ElasticModel::PlaneStrain);
  py::enum_<dda::LinearSolverKind>(m, "LinearSolverKind", "factorisation of K D = F (Settings.linear_solver)")
      .value("Auto", dda::LinearSolverKind::Auto, "block Cholesky below 1,000 unknowns, CHOLMOD supernodal from there up")
      .value("EigenLdlt", dda::LinearSolverKind::EigenLdlt, "Eigen's SimplicialLDLT with AMD ordering")
      .value("CholmodSupernodal", dda::LinearSolverKind::CholmodSupernodal,
             "CHOLMOD supernodal LL^T, METIS on the block graph, low-rank updates in the open-close loop")
      .value("BlockCholesky", dda::LinearSolverKind::BlockCholesky,
             "block Cholesky (L D L^T) over the blocks' 6 x 6 couplings, AMD on the block graph");
  py::enum_<dda::FillOrdering>(m, "FillOrdering", "CHOLMOD path's fill-reducing ordering (SolverDiagnostics.fill_ordering)")
      .value("BlockMetis", dda::FillOrdering::BlockMetis, "METIS nested dissection on the block graph (the default)")
      .value("BlockAmd", dda::FillOrdering::BlockAmd, "AMD on the block graph")
      .value("BlockNesdis", dda::FillOrdering::BlockNesdis, "CHOLMOD's nested dissection on the block graph")
      .value("Scalar", dda::FillOrdering::Scalar, "CHOLMOD's own choice on the scalar graph");
  py::enum_<dda::ContactState>(m, "ContactState")
      .value("Open", dda::ContactState::Open)
      .value("Sliding", dda::ContactState::Sliding)
      .value("Locked", dda::ContactState::Locked);
  py::enum_<dda::ContactKind>(m, "ContactKind")
      .value("VertexEdge", dda::ContactKind::VertexEdge,
             "vertex va of block a against edge vb (vertex vb to vb+1) of block b")
      .value("VertexVertex", dda::ContactKind::VertexVertex,
             "vertex va of block a against vertex vb of block b");
  py::enum_<dda::StepCut>(m, "StepCut", "Why an attempt at a step was redone.")
      .value("OpenCloseLimit", dda::StepCut::OpenCloseLimit)
      .value("DisplacementRatio", dda::StepCut::DisplacementRatio)
      .value("Penetration", dda::StepCut::Penetration)
      .value("Inversion", dda::StepCut::Inversion);
  py::enum_<dda::Dof>(m, "Dof", py::arithmetic(),
                      "Index of each of Shi's six block unknowns D = [u0, v0, r0, eps_x, eps_y, "
                      "gamma_xy]; bit k of a prescribed-DOF mask is unknown k.")
      .value("U0", dda::kU0, "x translation of the centroid (m)")
      .value("V0", dda::kV0, "y translation of the centroid (m)")
      .value("R0", dda::kR0, "rigid rotation about the centroid (rad)")
      .value("EPS_X", dda::kEpsX, "normal strain x")
      .value("EPS_Y", dda::kEpsY, "normal strain y")
      .value("GAMMA_XY", dda::kGammaXY, "engineering shear strain");
}

void init_geometry(py::module_& m) {
  py::class_<dda::PolygonMoments>(m, "PolygonMoments",
                                  "Area, centroid and central second moments of a polygon "
                                  "(per unit thickness).")
      .def_readonly("area", &dda::PolygonMoments::area, "S (m^2); negative for clockwise input")
      .def_property_readonly(
          "centroid", [](const dda::PolygonMoments& p) { return vec_copy(p.centroid); },
          "(x0, y0) (m)")
      .def_readonly("sxx", &dda::PolygonMoments::sxx, "integral of X^2 dA, X = x - x0 (m^4)")
      .def_readonly("syy", &dda::PolygonMoments::syy, "integral of Y^2 dA, Y = y - y0 (m^4)")
      .def_readonly("sxy", &dda::PolygonMoments::sxy, "integral of X*Y dA (m^4)")
      .def("__repr__", [](const dda::PolygonMoments& p) {
        std::ostringstream s;
        s << "PolygonMoments(area=" << p.area << ", centroid=(" << p.centroid.x() << ", "
          << p.centroid.y() << "), sxx=" << p.sxx << ", syy=" << p.syy << ", sxy=" << p.sxy << ")";
        return s.str();
      });

  m.def("blas_description", &dda::blas_description,
        "The BLAS under the supernodal factorisation and CHOLMOD's solves, by its own config string (e.g. "
        "'OpenBLAS 0.3.21 ... MAX_THREADS=64'), or 'a BLAS without thread control (taken as single-threaded)'. "
        "The engine runs it on one thread (set before each CHOLMOD step) and threads the factorisation "
        "itself (Settings.threads).");
  m.def(
      "polygon_moments",
      [](const ArrayLike& vertices) {
        const auto v = to_vertices(vertices);
        if (v.size() < 3) throw py::value_error("polygon_moments needs at least 3 vertices");
        return dda::polygon_moments(v);
      },
      py::arg("vertices"),
      "Moments of a simple polygon (exact triangle-fan integration, convex or concave).\n\n"
      "vertices: #V by 2 vertex coordinates (m), counter-clockwise (clockwise gives a negative "
      "area).");
  m.def(
      "signed_area", [](const ArrayLike& vertices) { return dda::signed_area(to_vertices(vertices)); },
      py::arg("vertices"), "Signed area (m^2) of an (N, 2) polygon: positive when counter-clockwise.");
  m.def(
      "validate_polygon",
      [](const ArrayLike& vertices, double min_edge) {
        return dda::validate_polygon(to_vertices(vertices), min_edge);
      },
      py::arg("vertices"), py::arg("min_edge") = 0.0,
      "Checks an (N, 2) vertex array as a DDA block (>= 3 finite vertices, no coincident or\n"
      "collinear consecutive vertices, no crossing edges, counter-clockwise). Returns '' when\n"
      "valid, otherwise what is wrong. min_edge: shortest allowed edge (m).");
  m.def(
      "regular_polygon",
      [](int n, double circumradius, const dda::Vec2& center, double first_vertex_angle) {
        if (n < 3) throw py::value_error("regular_polygon: n must be at least 3, got " + std::to_string(n));
        if (!(circumradius > 0) || !std::isfinite(circumradius))
          throw py::value_error("regular_polygon: circumradius must be positive and finite");
        return from_vertices(dda::regular_polygon(n, circumradius, center, first_vertex_angle));
      },
      py::arg("n"), py::arg("circumradius"), py::arg_v("center", dda::Vec2(0, 0), "(0.0, 0.0)"),
      py::arg("first_vertex_angle_rad") = dda::kPi / 2,
      "Regular n-gon as an (n, 2) array, counter-clockwise, centred at `center` (m), "
      "circumscribed radius (m); the first vertex at `first_vertex_angle_rad` (rad) from the x axis "
      "(pi/2: straight up).");
}

void init_scenes(py::module_& m) {
  py::module_ s = m.def_submodule(
      "scenes", "Verification scenes with analytic answers (the same fixed inputs as the C++ "
                "tests, examples and benchmarks).");
  s.def("incline", &dda::scenes::incline, py::arg("slope_deg"), py::arg("friction_deg"),
        py::arg_v("mode", dda::AnalysisMode::Dynamic, "AnalysisMode.Dynamic"), py::arg("g") = 9.81, py::arg("size") = 0.5,
        py::arg("length") = 4.0, py::arg("start") = 3.0,
        "A square block (side `size`, m) on a fixed plank (`length`, m) inclined at `slope_deg`,\n"
        "`start` (m) up the slope; gravity (0, -g) (m/s^2); friction `friction_deg` (deg).\n"
        "Block 0: the plank, block 1: the sliding block. Fixed penalty.\n"
        "Analytic: d(t) = g (sin a - cos a tan phi) t^2 / 2 when phi < a, else 0.");
  s.def("incline_displacement", &dda::scenes::incline_displacement, py::arg("world"),
        py::arg("slope_deg"),
        "Displacement (m) of the incline block along the slope, down-slope positive.");
  s.def("spinning_square", &dda::scenes::spinning_square, py::arg("omega_rad_s"), py::arg("dt"),
        py::arg("exact_rotation"),
        "A free 1 m square spinning at `omega_rad_s` (rad/s), dynamic, no gravity; time step `dt` (s).");
  s.def("compressed_block", &dda::scenes::compressed_block, py::arg("force"),
        py::arg("youngs_modulus") = 1e8, py::arg("poisson_ratio") = 0.25, py::arg("size") = 1.0,
        "A deformable square (side `size`, m) between a fixed bottom plate and a rigid top plate\n"
        "loaded by `force` (N/m) downward; plane strain. Blocks: 0 bottom, 1 specimen, 2 top;\n"
        "point load 0. E in Pa.");
  s.def("stack", &dda::scenes::stack, py::arg("count"), py::arg("size") = 1.0, py::arg("g") = 9.81,
        py::arg("density") = 2000.0,
        "`count` rigid squares (side `size`, m; density kg/m^3) on a fixed base under gravity g\n"
        "(m/s^2), static mode. Block 0: base, 1..count from the bottom up.");
  s.def("square_grid", &dda::scenes::square_grid, py::arg("rows"), py::arg("columns"), py::arg("size") = 1.0,
        "rows x columns deformable squares (side `size`, m) stacked touching on a fixed base under\n"
        "gravity, static mode (E 1e10 Pa, nu 0.25, rho 2600 kg/m^3, friction 30 deg): the benchmarks'\n"
        "static grids (5 x 5 to 80 x 80: 26 to 6,401 blocks). Block 0: base; 1 + r * columns + c: row r\n"
        "from the bottom, column c from the left.");
  s.def("diamonds", &dda::scenes::diamonds, py::arg("force"), py::arg("size") = 1.0,
        "Two squares (side `size`, m) rotated 45 deg corner on corner; the top one rigid, pushed down by `force` "
        "(N/m). Blocks: 0 bottom (fixed), 1 top.");
  s.def("granular_box", &dda::scenes::granular_box, py::arg("rows") = 10, py::arg("columns") = 10,
        "rows x columns jittered 11-gons (deterministic) falling into a fixed box, dynamic mode:\n"
        "the determinism scene.");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "libdda: 2-D Discontinuous Deformation Analysis (Shi & Goodman). SI units throughout;\n"
      "angles in degrees where a name ends in _deg.";
  m.attr("__version__") = DDA_VERSION_STRING;
  init_errors(m);
  init_enums(m);
  init_geometry(m);
  init_scene(m);
  init_world(m);
  init_scenes(m);
  init_biaxial(m);
  init_io(m);
  // The settings tables (dda/settings_table.h, dda/biaxial_settings.h): one dict per setting,
  // the ranges World and the biaxial test check.
  py::list table;
  dda::SettingsTable all = dda::settings_table();
  all.insert(all.end(), dda::biaxial_settings_table().begin(), dda::biaxial_settings_table().end());
  for (const dda::SettingInfo& i : all) {
    py::dict d;
    d["group"] = i.group;
    d["name"] = i.name;
    d["unit"] = i.unit;
    const char* types[] = {"real", "integer", "boolean", "choice", "vector2"};
    d["type"] = types[static_cast<int>(i.type)];
    d["min"] = i.min;
    d["max"] = i.max;
    d["min_open"] = i.min_open;
    d["max_open"] = i.max_open;
    d["range"] = dda::range_text(i);
    d["default"] = i.default_text;
    d["choices"] = i.choices;
    d["doc"] = i.doc;
    table.append(d);
  }
  m.attr("SETTINGS") = table;
#ifdef DDA_HAVE_ANALYSIS
  init_analysis(m);
#endif
#ifdef DDA_HAVE_CLI
  init_cli(m);
#endif
}
