// SPDX-License-Identifier: MIT
// dda._core: the biaxial test (dda/biaxial.h, dda/specimen.h) and the run folder writers
// (dda/run_output.h). SpecimenLayout, Specimen, paper_specimen, layout_filling,
// ProtocolSegment (+ default / parse / load), BiaxialConfig, BiaxialSample (also a numpy
// structured dtype: BiaxialTest.history is an array of it), BiaxialTest, BiaxialLoop,
// BiaxialSummary, summarize, mean_particle_axial_strain, biaxial_scene, history_csv_*,
// frame_json, write_file_atomic. SI units; angles in degrees where a name ends in _deg.
#include <Python.h>

#include <cmath>
#include <sstream>

#include "bindings.h"
#include "dda/biaxial.h"
#include "dda/ensemble_summary.h"
#include "dda/run_folder.h"
#include "dda/run_output.h"
#include "dda/specimen.h"

using namespace dda_py;

namespace {

using namespace dda;


ProtocolSegment make_segment(ProtocolSegment::Kind kind, double target) {
  // The same checks as parse_protocol, at the boundary.
  if (kind == ProtocolSegment::Kind::Load && !(target > 0 && target < 1))
    throw py::value_error("ProtocolSegment: load target is an axial strain in (0, 1), got " + std::to_string(target));
  if (!std::isfinite(target)) throw py::value_error("ProtocolSegment: target must be finite");
  return ProtocolSegment{kind, target};
}

std::string segment_repr(const ProtocolSegment& s) {
  std::ostringstream o;
  o << "ProtocolSegment(" << (s.kind == ProtocolSegment::Kind::Load ? "load_to_strain=" : "unload_to_deviator=")
    << s.target << ")";
  return o.str();
}

std::vector<ProtocolSegment> to_protocol(const py::handle& obj) {
  if (py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj))
    throw py::type_error("protocol must be a sequence of ProtocolSegment");
  std::vector<ProtocolSegment> out;
  size_t k = 0;
  for (auto item : obj) {
    if (!py::isinstance<ProtocolSegment>(item))
      throw py::type_error("protocol[" + std::to_string(k) + "] is not a ProtocolSegment");
    out.push_back(item.cast<ProtocolSegment>());
    ++k;
  }
  if (out.empty()) throw py::value_error("protocol must have at least one segment");
  return out;
}

// A per-step observer that calls a Python callable (or nothing) and lets Ctrl-C through. The run
// it observes goes without the GIL (other Python threads go on), so the observer takes the GIL
// for each call; it holds `fn` by address, so that the copies the run makes of it touch no
// Python object without the GIL. `fn` outlives the run (the binding's argument).
// An observer argument, as the stubs name it.
using SampleObserver = Typed<"collections.abc.Callable[[BiaxialSample], None] | None">;

BiaxialTest::Observer make_observer(const SampleObserver& fn) {
  if (!fn.is_none() && !PyCallable_Check(fn.ptr()))
    throw py::type_error("observer must be callable as observer(sample) or None");
  const py::object* callable = &fn;
  return [callable](const BiaxialSample& s) {
    py::gil_scoped_acquire gil;
    if (!callable->is_none()) (*callable)(s);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
}

py::array history_array(const std::vector<BiaxialSample>& h) {
  return py::array_t<BiaxialSample>(static_cast<py::ssize_t>(h.size()), h.data());
}

// A history from a structured array of BiaxialSample.dtype or a sequence of BiaxialSample.
std::string sample_repr(const BiaxialSample& s) {
  std::ostringstream o;
  o << "BiaxialSample(step=" << s.step << ", segment=" << s.segment << ", sigma1_Pa=" << s.sigma1
    << ", sigma3_Pa=" << s.sigma3 << ", q_Pa=" << s.q << ", eps1=" << s.eps1 << ", eps_v=" << s.eps_v
    << ", porosity=" << s.porosity << ", contacts=" << s.contacts << ")";
  return o.str();
}

}  // namespace

namespace dda_py {

void init_biaxial(py::module_& m) {
  // The history as a numpy structured array: one record per step, the fields of BiaxialSample
  // under history.csv's names and in its order (units in the names), so that a live test's
  // history and a saved run's read alike (tests/python/test_biaxial.py pins the two).
  PYBIND11_NUMPY_DTYPE_EX(BiaxialSample, step, "step", segment, "segment", sigma1, "sigma1_Pa", sigma3, "sigma3_Pa",
                          q, "q_Pa", eps1, "eps1", eps3, "eps3", eps_v, "eps_v", width, "width_m",
                          height, "height_m", porosity, "porosity", contacts, "contacts", open, "open",
                          sliding, "sliding", locked, "locked", open_close_iterations, "open_close_iterations",
                          attempts, "attempts", converged, "converged", max_penetration, "max_penetration_m",
                          penalty, "penalty", sigma1_bottom, "sigma1_bottom_Pa", friction_solves, "friction_solves",
                          friction_settled, "friction_settled", step_seconds, "step_seconds");

  // Specimen ------------------------------------------------------------------------------
  py::class_<SpecimenLayout> layout(
      m, "SpecimenLayout",
      "The paper's layout: a triangular stack of regular polygons, rows alternately of `long_row`\n"
      "and `long_row - 1` particles, centre spacing = circumscribed diameter d along a row and\n"
      "between rows at 60 deg (row pitch d sin 60). SpecimenLayout(**fields).");
  layout.def(py::init([](const py::kwargs& kw) { return from_kwargs(SpecimenLayout{}, kw, "SpecimenLayout"); }))
      .def_readwrite("diameter", &SpecimenLayout::diameter, "d (m), circumscribed diameter. Default 0.02")
      .def_readwrite("order", &SpecimenLayout::order, "polygon order n (vertices per particle). Default 11")
      .def_readwrite("rows", &SpecimenLayout::rows, "number of rows. Default 11")
      .def_readwrite("long_row", &SpecimenLayout::long_row,
                     "particles in the bottom row (the next has one fewer). Default 5")
      .def_readwrite("first_vertex_deg", &SpecimenLayout::first_vertex_deg,
                     "direction of the first vertex from the centroid (deg). Default 90 (straight up)")
      .def_readwrite("closed_lattice", &SpecimenLayout::closed_lattice,
                     "True (default): spacing and row_pitch left at 0 are the lattice's touching distances\n"
                     "times (1 + closure_clearance), so consolidation closes every lattice bond; False: d and\n"
                     "d sin 60 (the circles touch, the polygons do not)")
      .def_readwrite("closure_clearance", &SpecimenLayout::closure_clearance,
                     "gap of a closed lattice, fraction of d in [0, 0.01]. Default 5e-5")
      .def_readwrite("spacing", &SpecimenLayout::spacing, "centre spacing along a row (m); 0: see closed_lattice")
      .def_readwrite("row_pitch", &SpecimenLayout::row_pitch, "distance between rows' centre lines (m); 0: see closed_lattice")
      .def_readwrite("row_shift", &SpecimenLayout::row_shift, "shift of the odd rows (m); 0: spacing / 2")
      .def_readwrite("odd_row", &SpecimenLayout::odd_row, "particles in the odd rows; 0: long_row - 1")
      .def("__repr__", [](const SpecimenLayout& l) {
        std::ostringstream o;
        o << "SpecimenLayout(diameter=" << l.diameter << ", order=" << l.order << ", rows=" << l.rows
          << ", long_row=" << l.long_row << ", first_vertex_deg=" << l.first_vertex_deg
          << ", closed_lattice=" << (l.closed_lattice ? "True" : "False") << ")";
        return o.str();
      });
  add_copy<SpecimenLayout>(layout);
  m.def("resolved_layout", &resolved_layout, py::arg("layout"),
        "The layout with the spacing and row pitch paper_specimen builds it with (closed_lattice).");

  py::class_<SpecimenPerturbation> pert(
      m, "SpecimenPerturbation",
      "Seeded small moves of every grain, for ensembles (dda/specimen_perturbation.h): each grain\n"
      "moved by position * U(-1, 1) in x and in y (m) and turned by rotation_rad * U(-1, 1) (rad)\n"
      "about its centroid. SpecimenPerturbation(**fields).");
  pert.def(py::init([](const py::kwargs& kw) { return from_kwargs(SpecimenPerturbation{}, kw, "SpecimenPerturbation"); }))
      .def_readwrite("position", &SpecimenPerturbation::position, "(m), in [0, 1e-3]. Default 0")
      .def_readwrite("rotation_rad", &SpecimenPerturbation::rotation_rad, "(rad), in [0, 0.1]. Default 0")
      .def_readwrite("seed", &SpecimenPerturbation::seed, "seed of the SplitMix64 stream. Default 0")
      .def("__repr__", [](const SpecimenPerturbation& p) {
        std::ostringstream o;
        o << "SpecimenPerturbation(position=" << p.position << ", rotation_rad=" << p.rotation_rad << ", seed=" << p.seed << ")";
        return o.str();
      });
  add_copy<SpecimenPerturbation>(pert);

  py::class_<Specimen>(m, "Specimen",
                       "Particles of a specimen (copies) and its box. Specimen(particles, width, height): a list of\n"
                       "(V_i, 2) counter-clockwise vertex arrays (m) inside [0, width] x [0, height] (m), e.g. for\n"
                       "BiaxialConfig.specimen.")
      .def(py::init([](const py::sequence& particles, double width, double height) {
             if (!(width > 0) || !(height > 0) || !std::isfinite(width) || !std::isfinite(height))
               throw py::value_error("Specimen: width and height must be positive and finite");
             Specimen s;
             size_t k = 0;
             for (auto p : particles) {
               s.particles.push_back(to_vertices(p, ("Specimen particle " + std::to_string(k++)).c_str()));
               if (s.particles.back().size() < 3)
                 throw py::value_error("Specimen particle " + std::to_string(k - 1) + " has fewer than 3 vertices");
             }
             s.width = width;
             s.height = height;
             return s;
           }),
           py::arg("particles"), py::arg("width"), py::arg("height"))
      .def_property_readonly(
          "particles",
          [](const Specimen& s) {
            py::list l;
            for (const auto& p : s.particles) l.append(from_vertices(p));
            return l;
          },
          "list of (V_i, 2) counter-clockwise vertex arrays (m), copies")
      .def_readonly("width", &Specimen::width, "bounding box width of the circumscribed circles (m)")
      .def_readonly("height", &Specimen::height, "bounding box height (m)")
      .def("count", &Specimen::count, "number of particles")
      .def("__len__", &Specimen::count)
      .def("__repr__", [](const Specimen& s) {
        std::ostringstream o;
        o << "Specimen(<" << s.count() << " particles>, width=" << s.width << ", height=" << s.height << ")";
        return o.str();
      });

  py::class_<RandomSpecimenSpec> rs(
      m, "RandomSpecimenSpec",
      "A random polydisperse specimen, stage 1: random sequential addition of the particles'\n"
      "circumscribed circles (largest first) into a box of the given width, its height set so the\n"
      "circles cover loose_coverage of it. Deterministic for a seed. RandomSpecimenSpec(**fields).");
  rs.def(py::init([](const py::kwargs& kw) { return from_kwargs(RandomSpecimenSpec{}, kw, "RandomSpecimenSpec"); }))
      .def_readwrite("count", &RandomSpecimenSpec::count, "number of particles. Default 200")
      .def_readwrite("width", &RandomSpecimenSpec::width, "box width (m). Default 0.1")
      .def_readwrite("d_min", &RandomSpecimenSpec::d_min, "smallest circumscribed diameter (m). Default 0.01")
      .def_readwrite("d_max", &RandomSpecimenSpec::d_max, "largest circumscribed diameter (m). Default 0.03")
      .def_readwrite("log_uniform", &RandomSpecimenSpec::log_uniform,
                     "diameters uniform in log d instead of uniform by number. Default False")
      .def_readwrite("order", &RandomSpecimenSpec::order, "vertices per particle; 0: random in [order_min, order_max]")
      .def_readwrite("order_min", &RandomSpecimenSpec::order_min, "Default 8")
      .def_readwrite("order_max", &RandomSpecimenSpec::order_max, "Default 16")
      .def_readwrite("random_orientation", &RandomSpecimenSpec::random_orientation,
                     "first vertex direction uniform in [0, 2 pi). Default True")
      .def_readwrite("loose_coverage", &RandomSpecimenSpec::loose_coverage,
                     "circle area / box area of the loose packing (-), in (0, 0.55). Default 0.45")
      .def_readwrite("seed", &RandomSpecimenSpec::seed, "seed of the SplitMix64 generator. Default 1")
      .def_readwrite("attempts_per_particle", &RandomSpecimenSpec::attempts_per_particle, "Default 20000");
  add_copy<RandomSpecimenSpec>(rs);
  m.def("random_specimen", &random_specimen, py::arg_v("spec", RandomSpecimenSpec{}, "RandomSpecimenSpec()"),
        "The loose random specimen of a RandomSpecimenSpec (no two circles overlap). ValueError for a\n"
        "spec out of range or a particle that cannot be placed.");

  py::class_<CellPorosity>(m, "CellPorosity", "A specimen's box porosity in cells (cell_porosity).")
      .def_readonly("nx", &CellPorosity::nx, "cells across")
      .def_readonly("ny", &CellPorosity::ny, "cells up")
      .def_property_readonly(
          "porosity",
          [](const CellPorosity& c) {
            py::array_t<double> a({c.ny, c.nx});
            std::copy(c.porosity.begin(), c.porosity.end(), a.mutable_data());
            return a;
          },
          "(ny, nx) array of porosity (-), row 0 at the bottom")
      .def("min", &CellPorosity::min)
      .def("max", &CellPorosity::max);
  m.def("cell_porosity", &cell_porosity, py::arg("specimen"), py::arg("cell"),
        "Porosity of the specimen's box in cells of about `cell` m (each particle's area in the cell of\n"
        "its centroid), to see whether a packing is even. ValueError for a cell <= 0 or a centroid\n"
        "outside the box.");
  m.attr("UNEVEN_COMPACTION") = kUnevenCompaction;
  m.attr("COMPACTION_PLATEAU_STEPS") = kCompactionPlateauSteps;
  m.attr("COMPACTION_PLATEAU_POROSITY") = kCompactionPlateauPorosity;

  m.def("paper_specimen", &paper_specimen, py::arg_v("layout", SpecimenLayout{}, "SpecimenLayout()"),
        "The paper's layout with the lower-left corner of the circles' bounding box at the origin:\n"
        "width = long_row d, height = d + (rows - 1) d sin 60 (m). ValueError for a bad layout.");
  m.def(
      "layout_filling",
      [](double width, double height, double diameter, int order) {
        const std::pair<const char*, double> values[] = {{"width", width}, {"height", height}, {"diameter", diameter}};
        for (const auto& [name, v] : values)
          if (!(v > 0) || !std::isfinite(v))
            throw py::value_error(std::string("layout_filling: ") + name + " must be positive and finite, got " +
                                  std::to_string(v));
        if (order < 3) throw py::value_error("layout_filling: order must be at least 3, got " + std::to_string(order));
        if (width < 2 * diameter || height < diameter)
          throw py::value_error("layout_filling: a " + std::to_string(width) + " x " + std::to_string(height) +
                                " m box does not hold a row of two particles of d = " + std::to_string(diameter) + " m");
        return layout_filling(width, height, diameter, order);
      },
      py::arg("width"), py::arg("height"), py::arg("diameter"), py::arg("order") = 11,
      "The SpecimenLayout that fills a width x height box (m) with particles of diameter d (m):\n"
      "long_row = floor(width / d), rows = 1 + floor((height - d) / (d sin 60)).\n"
      "layout_filling(0.100, 0.193, 0.002) is the d = 2 mm reading (5,495 particles).");

  // Protocol ------------------------------------------------------------------------------
  py::enum_<ProtocolSegment::Kind>(m, "ProtocolKind", "Kind of a protocol segment (C++ ProtocolSegment::Kind).")
      .value("Load", ProtocolSegment::Kind::Load, "displacement-controlled loading to an axial strain")
      .value("Unload", ProtocolSegment::Kind::Unload, "unloading until the deviator q is down to a value (Pa)");

  py::class_<ProtocolSegment> seg(m, "ProtocolSegment", "One segment of the shear protocol.");
  seg.def(py::init(&make_segment), py::arg("kind"), py::arg("target"),
          "kind: ProtocolKind; target: Load: axial strain to reach (-), in (0, 1); Unload: deviator q\n"
          "to go down to (Pa). ValueError when out of range.")
      .def_static(
          "load_to_strain", [](double e) { return make_segment(ProtocolSegment::Kind::Load, e); },
          py::arg("strain"), "Loading to axial strain `strain` (-), in (0, 1).")
      .def_static(
          "unload_to_deviator", [](double q) { return make_segment(ProtocolSegment::Kind::Unload, q); },
          py::arg("q"), "Unloading until the deviator is down to `q` (Pa).")
      .def_readonly("kind", &ProtocolSegment::kind, "ProtocolKind")
      .def_readonly("target", &ProtocolSegment::target, "Load: axial strain (-); Unload: deviator q (Pa)")
      .def("__eq__",
           [](const ProtocolSegment& a, const ProtocolSegment& b) { return a.kind == b.kind && a.target == b.target; })
      .def("__hash__", [](const ProtocolSegment& s) {
        return py::hash(py::make_tuple(static_cast<int>(s.kind), s.target));
      })
      .def("__repr__", &segment_repr);
  add_copy<ProtocolSegment>(seg);

  m.def("default_protocol", &default_protocol,
        "The default protocol: load to eps1 = 0.6 %, unload to q = 20 kPa, load to 4 %, unload to\n"
        "20 kPa, load to 13 % (a loop before the peak, one after it, on into the residual state).");
  m.def("parse_protocol", &parse_protocol, py::arg("json_text"),
        "Parses {\"segments\": [{\"load_to_strain\": 0.006}, {\"unload_to_deviator\": 20000}, ...]}.\n"
        "ValueError naming the segment and field that do not fit.");
  m.def("load_protocol", &load_protocol, py::arg("path"),
        "parse_protocol of a file; ValueError if it cannot be opened or does not fit.");

  // Config --------------------------------------------------------------------------------
  py::class_<BiaxialConfig> cfg(
      m, "BiaxialConfig",
      "Everything the biaxial test needs; defaults are the paper's. BiaxialConfig(**fields); the\n"
      "layout's fields may be given by their names (BiaxialConfig(rows=5, diameter=0.01)).\n"
      "layout, particle and settings are edited in place (config.settings.penetration_target = ...).");
  cfg.def(py::init([](const py::kwargs& kw) {
        // The layout's fields also by their own names, as the repr shows them: BiaxialConfig(rows=5).
        py::object config = py::cast(BiaxialConfig{});
        py::object layout = config.attr("layout");
        py::kwargs rest;
        bool by_name = false;
        for (auto item : kw) {
          const std::string key = py::str(item.first);
          if (key.rfind("_", 0) != 0 && !py::hasattr(config, key.c_str()) && py::hasattr(layout, key.c_str())) {
            layout.attr(key.c_str()) = item.second;
            by_name = true;
          } else {
            rest[item.first] = item.second;
          }
        }
        if (by_name && rest.contains("layout"))
          throw py::type_error("BiaxialConfig(): give the layout's fields either as layout=SpecimenLayout(...) or by "
                               "their names (rows=..., diameter=...), not both");
        BiaxialConfig c = from_kwargs(BiaxialConfig{}, rest, "BiaxialConfig");
        if (by_name) c.layout = layout.cast<SpecimenLayout>();
        return c;
      }))
      .def_readwrite("layout", &BiaxialConfig::layout,
                     "SpecimenLayout: the paper's d = 20 mm 11-gons, 11 rows of 5/4 (50 particles)")
      .def_readwrite("particle", &BiaxialConfig::particle,
                     "Material of the particles (and plates): E = 1000 MPa (Pa), nu = 0.25, rho = 2650 kg/m^3")
      .def_readwrite("particle_model", &BiaxialConfig::particle_model,
                     "BlockModel of the particles: Deformable (default, 6 unknowns) or Rigid (3)")
      .def_readwrite("particle_friction_deg", &BiaxialConfig::particle_friction_deg,
                     "inter-particle friction angle (deg). Default 25")
      .def_readwrite("plate_friction_deg", &BiaxialConfig::plate_friction_deg,
                     "particle-plate friction angle (deg). Default 2")
      .def_readwrite("sigma3", &BiaxialConfig::sigma3, "lateral stress held by the side plates (Pa). Default 200e3")
      .def_readwrite("consolidation_stress", &BiaxialConfig::consolidation_stress,
                     "sigma1 = sigma3 at the end of consolidation (Pa). Default 200e3")
      .def_readwrite("plate_thickness", &BiaxialConfig::plate_thickness, "(m). Default 0.01")
      .def_readwrite("plate_density", &BiaxialConfig::plate_density,
                     "(kg/m^3); 0: the particles'. In static mode it only scales the plates' inertia\n"
                     "regulariser, which a moving side plate carries on top of its servo force: the default 26.5\n"
                     "(a hundredth of the grains') holds sigma3 within 0.5 % over the paper's protocol, the\n"
                     "grains' density lets it swing by up to 22 %. Default 26.5")
      .def_readwrite("perturbation", &BiaxialConfig::perturbation,
                     "SpecimenPerturbation applied to the specimen before the plates are placed (ensembles).\n"
                     "Default: none")
      .def_readwrite("plate_overhang", &BiaxialConfig::plate_overhang,
                     "plates extend this fraction of the specimen size beyond it (-). Default 0.5")
      .def_readwrite("consolidation_tolerance", &BiaxialConfig::consolidation_tolerance,
                     "consolidation ends when both plate stresses are within this fraction of the target (-)\n"
                     "and the largest displacement per step is below equilibrium_displacement * w0, for\n"
                     "equilibrium_steps consecutive steps. Default 0.01")
      .def_readwrite("equilibrium_displacement", &BiaxialConfig::equilibrium_displacement,
                     "largest displacement per step at equilibrium (-, times w0). Default 1e-6")
      .def_readwrite("equilibrium_steps", &BiaxialConfig::equilibrium_steps,
                     "consecutive calm steps that end consolidation. Default 20")
      .def_readwrite("consolidation_max_steps", &BiaxialConfig::consolidation_max_steps,
                     "consolidate() raises SolverError past this many steps. Default 20000")
      .def_property(
          "specimen",
          [](const BiaxialConfig& c) {
            return py::typing::Optional<Specimen>(c.specimen ? py::cast(*c.specimen) : py::none());
          },
          [](BiaxialConfig& c, const py::typing::Optional<Specimen>& s) {
            if (s.is_none()) c.specimen.reset();
            else c.specimen = s.cast<Specimen>();
          },
          "Specimen to test instead of the paper layout (a copy; None: use `layout`). Its particles\n"
          "must lie in [0, width] x [0, height] (m): the plates' inner faces go there")
      .def_readwrite("consolidation_stop_porosity", &BiaxialConfig::consolidation_stop_porosity,
                     "> 0: consolidation also ends once the box porosity is at or below this (-). Default 0")
      .def_readwrite("consolidation_velocity_ratio", &BiaxialConfig::consolidation_velocity_ratio,
                     "0 (the paper): consolidate in settings.mode. In (0, 1]: consolidate in dynamic mode\n"
                     "carrying this fraction of the velocity between steps (damped), then run the protocol\n"
                     "in settings.mode from rest (-). Default 0")
      .def_readwrite("loading_velocity_ratio", &BiaxialConfig::loading_velocity_ratio,
                     "0 (the paper): the protocol in settings.mode (static: the grains' inertia term is a drag\n"
                     "2 m d / dt^2). In (0, 1]: the protocol in dynamic mode carrying this fraction of the\n"
                     "velocity; consolidation runs as before (-). Default 0")
      .def_readwrite("strain_per_step", &BiaxialConfig::strain_per_step,
                     "axial strain increment per step of the top plate (-), in (0, 0.01). Default 2e-5")
      .def_property(
          "protocol",
          [](const BiaxialConfig& c) {
            return py::reinterpret_steal<py::typing::Tuple<ProtocolSegment, py::ellipsis>>(
                py::tuple(py::cast(c.protocol)).release());
          },
          [](BiaxialConfig& c, const Typed<"collections.abc.Iterable[ProtocolSegment]">& p) { c.protocol = to_protocol(p); },
          "tuple of ProtocolSegment (a copy: assign a list or tuple to change it). Default\n"
          "default_protocol()")
      .def_readwrite("settings", &BiaxialConfig::settings,
                     "Settings of the world: BiaxialConfig.default_settings() (static mode, plane strain,\n"
                     "pn = 100 E_max adaptive with g3 = 4e-4, g2 = 0.005, dt = 1e-3 s)")
      .def_static("default_settings", &BiaxialConfig::default_settings,
                  "Static mode, plane strain, pn = 100 E_max adaptive with g3 = 4e-4 (paper eq. 5-6).")
      .def("__repr__", [](const BiaxialConfig& c) {
        std::ostringstream o;
        o << "BiaxialConfig(diameter=" << c.layout.diameter << ", order=" << c.layout.order
          << ", rows=" << c.layout.rows << ", long_row=" << c.layout.long_row
          << ", particle_friction_deg=" << c.particle_friction_deg << ", sigma3=" << c.sigma3
          << ", strain_per_step=" << c.strain_per_step << ", protocol=<" << c.protocol.size() << " segments>)";
        return o.str();
      });
  add_copy<BiaxialConfig>(cfg);

  // Sample --------------------------------------------------------------------------------
  py::class_<BiaxialSample> sample(m, "BiaxialSample",
                                   "One row of the macro history (compression positive). BiaxialSample(**fields).");
  sample.def(py::init([](const py::kwargs& kw) { return from_kwargs(BiaxialSample{}, kw, "BiaxialSample"); }))
      .def_readwrite("step", &BiaxialSample::step, "step index")
      .def_readwrite("segment", &BiaxialSample::segment, "protocol segment index; -1 during consolidation")
      .def_readwrite("sigma1_Pa", &BiaxialSample::sigma1, "top plate contact force / width (Pa)")
      .def_readwrite("sigma3_Pa", &BiaxialSample::sigma3, "mean side plate contact force / height (Pa)")
      .def_readwrite("q_Pa", &BiaxialSample::q, "deviator sigma1 - sigma3 (Pa)")
      .def_readwrite("eps1", &BiaxialSample::eps1, "axial strain (H0 - H) / H0 (-), compression positive")
      .def_readwrite("eps3", &BiaxialSample::eps3, "lateral strain (W0 - W) / W0 (-)")
      .def_readwrite("eps_v", &BiaxialSample::eps_v, "volume strain 1 - HW / (H0 W0) (-), dilation negative")
      .def_readwrite("width_m", &BiaxialSample::width, "W between the side plates' inner faces (m)")
      .def_readwrite("height_m", &BiaxialSample::height, "H between the bottom and top plates' inner faces (m)")
      .def_readwrite("porosity", &BiaxialSample::porosity, "1 - particle area / (W H) (-)")
      .def_readwrite("contacts", &BiaxialSample::contacts, "number of contacts")
      .def_readwrite("open", &BiaxialSample::open, "open contacts")
      .def_readwrite("sliding", &BiaxialSample::sliding, "sliding contacts")
      .def_readwrite("locked", &BiaxialSample::locked, "locked contacts")
      .def_readwrite("open_close_iterations", &BiaxialSample::open_close_iterations, "in the accepted attempt")
      .def_readwrite("attempts", &BiaxialSample::attempts, "1 + step cuts")
      .def_readwrite("converged", &BiaxialSample::converged, "False: open-close did not settle")
      .def_readwrite("max_penetration_m", &BiaxialSample::max_penetration, "largest penetration (m)")
      .def_readwrite("penalty", &BiaxialSample::penalty, "pn of the step (N/m per m)")
      .def_readwrite("step_seconds", &BiaxialSample::step_seconds, "wall time of the step (s)")
      .def_readwrite("sigma1_bottom_Pa", &BiaxialSample::sigma1_bottom,
                     "bottom plate contact force / width (Pa): sigma1 at the base, short of sigma1 by the side "
                     "plates' friction and the grains' inertia term (static mode's drag); NaN from a checkpoint "
                     "that predates it")
      .def_readwrite("friction_solves", &BiaxialSample::friction_solves,
                     "re-solves of the friction settling over the step's attempts (Settings.friction_settle_limit)")
      .def_readwrite("friction_settled", &BiaxialSample::friction_settled,
                     "False: the sliding contacts' friction had not settled within Settings.friction_settle_limit")
      .def_property_readonly_static(
          "dtype", [](const py::object&) { return py::dtype::of<BiaxialSample>(); },
          "numpy structured dtype of one record of BiaxialTest.history (the fields above)")
      .def("__repr__", &sample_repr);
  add_copy<BiaxialSample>(sample);

  // Test ----------------------------------------------------------------------------------
  py::class_<BiaxialTest>(
      m, "BiaxialTest",
      "The plane-strain biaxial test: a specimen between four rigid plates (blocks particles ..\n"
      "particles+3: bottom, top, left, right), isotropic consolidation, then the protocol.\n"
      "BiaxialTest(config) builds the world (ValueError names the bad parameter).")
      .def(py::init<const BiaxialConfig&>(), py::arg_v("config", BiaxialConfig{}, "BiaxialConfig()"))
      .def_property_readonly("config", [](const BiaxialTest& t) { return t.config(); }, "a copy of the BiaxialConfig")
      .def_property_readonly(
          "world", [](BiaxialTest& t) -> World& { return t.world(); }, py::return_value_policy::reference_internal,
          "The test's World itself (no copy; keeps the test alive): its state views show the\n"
          "specimen and plates. consolidate() / run_protocol() drive the test; step it directly only\n"
          "to diagnose a state (after set_servo_loads), as dda.biaxial.force_balance's example does.")
      .def_property_readonly("particles", &BiaxialTest::particles, "number of particles (blocks 0 .. particles-1)")
      .def_property_readonly("bottom_plate", &BiaxialTest::bottom_plate, "block index of the bottom plate")
      .def_property_readonly("top_plate", &BiaxialTest::top_plate, "block index of the top plate")
      .def_property_readonly("left_plate", &BiaxialTest::left_plate, "block index of the left plate")
      .def_property_readonly("right_plate", &BiaxialTest::right_plate, "block index of the right plate")
      .def_property_readonly("width", &BiaxialTest::width, "distance between the side plates' inner faces (m)")
      .def_property_readonly("height", &BiaxialTest::height,
                             "distance between the bottom and top plates' inner faces (m)")
      .def_property_readonly("sigma1", &BiaxialTest::sigma1, "top plate contact force / width (Pa)")
      .def_property_readonly("sigma3", &BiaxialTest::sigma3, "mean of the side plates' contact forces / height (Pa)")
      .def_property_readonly("sigma1_bottom", &BiaxialTest::sigma1_bottom,
                             "bottom plate contact force / width (Pa): sigma1 at the specimen's base")
      .def("set_servo_loads", &BiaxialTest::set_servo_loads, py::arg("sigma_top"),
           "The plates' servo loads for the next step, as consolidate() sets them before each step:\n"
           "the top plate pushed down with sigma_top * width (skipped when sigma_top <= 0, Pa), the\n"
           "side plates pushed in with config.sigma3 * height. For diagnosis steps taken on\n"
           "test.world (e.g. dda.biaxial.force_balance).")
      .def("sample", &BiaxialTest::sample, py::arg("report"),
           "The BiaxialSample of the current state, with the counters of a StepReport.")
      .def(
          "consolidate",
          [](BiaxialTest& t, const SampleObserver& observer) {
            const BiaxialTest::Observer observe = make_observer(observer);
            py::gil_scoped_release free;
            return t.consolidate(observe);
          },
          py::arg("observer") = py::none(),
          "Isotropic consolidation to config.consolidation_stress; returns the number of steps.\n"
          "observer(sample) is called after every step with its BiaxialSample (an exception raised\n"
          "in it, or Ctrl-C, stops the run and propagates). SolverError if equilibrium is not\n"
          "reached within config.consolidation_max_steps.")
      .def(
          "run_protocol",
          [](BiaxialTest& t, const SampleObserver& observer) {
            const BiaxialTest::Observer observe = make_observer(observer);
            py::gil_scoped_release free;
            t.run_protocol(observe);
          },
          py::arg("observer") = py::none(),
          "Runs config.protocol from the consolidated state (ValueError if consolidate() was not\n"
          "called). observer(sample) after every step, as in consolidate(). SolverError when a\n"
          "segment cannot reach its target.")
      .def("prescribe_shear_step", &BiaxialTest::prescribe_shear_step, py::arg("load") = true,
           "The plates for the next step of a protocol segment, as run_protocol sets them: the top\n"
           "plate moved strain_per_step * initial_height (m) in the step (down when load), the side\n"
           "plates at sigma3. For diagnosis steps (examples/force_balance.py --load).")
      .def("set_loading_velocity_ratio", &BiaxialTest::set_loading_velocity_ratio, py::arg("ratio"),
           "Sets config.loading_velocity_ratio (-, in [0, 1]; 0: the protocol in settings.mode, static by\n"
           "default, whose inertia term is a drag 2 m d / dt^2 on every grain; > 0: dynamic mode at that\n"
           "ratio). At once when the protocol is under way (leaving dynamic mode zeroes the velocities),\n"
           "else at the end of consolidation; kept in checkpoints.")
      .def("set_time_step_hold", &BiaxialTest::set_time_step_hold, py::arg("iterations"),
           "Sets Settings.time_step_hold_iterations (>= 0) in config.settings and in the world.")
      .def("set_prediction_iterations", &BiaxialTest::set_prediction_iterations, py::arg("iterations"),
           "Sets Settings.prediction_iterations (>= 0; 0: off) in config.settings and in the world.")
      .def("set_friction_settling", &BiaxialTest::set_friction_settling, py::arg("limit"), py::arg("tolerance"),
           "Sets Settings.friction_settle_limit and friction_settle_tolerance in config.settings and in\n"
           "the world (World.set_friction_settling).")
      .def("set_threads", &BiaxialTest::set_threads, py::arg("threads"),
           "Sets Settings.threads (1 to 64) in config.settings and in the world.")
      .def("set_particle_model", &BiaxialTest::set_particle_model, py::arg("model"),
           "Sets config.particle_model (BlockModel.Deformable or BlockModel.Rigid) and switches every\n"
           "particle to it from the next step on (World.set_block_model); kept in checkpoints. Rigid\n"
           "halves the unknowns and leaves the grains' elastic strain out.")
      .def_property_readonly(
          "history", [](const BiaxialTest& t) { return history_array(t.history()); },
          "the macro history so far: a numpy structured array (a copy) of BiaxialSample.dtype, one\n"
          "record per step (h['q'], h['eps1'], h[-1]); consolidation steps have segment -1")
      .def("warnings", &BiaxialTest::warnings,
           "protocol segments that ended at once because their target was already met (one line each)")
      .def_property_readonly("consolidated", &BiaxialTest::consolidated, "True after consolidate()")
      .def_property_readonly("initial_height", &BiaxialTest::initial_height, "H0 at the end of consolidation (m)")
      .def_property_readonly("initial_width", &BiaxialTest::initial_width, "W0 at the end of consolidation (m)")
      .def("__repr__", [](const BiaxialTest& t) {
        std::ostringstream o;
        o << "BiaxialTest(<" << t.particles() << " particles>, steps=" << t.history().size()
          << ", consolidated=" << (t.consolidated() ? "True" : "False") << ")";
        return o.str();
      });

  py::class_<CompactionResult>(m, "CompactionResult", "What compact_specimen reached.")
      .def_readonly("specimen", &CompactionResult::specimen,
                    "the compacted Specimen, the box's lower-left inner corner at the origin")
      .def_readonly("porosity", &CompactionResult::porosity, "box porosity reached (-)")
      .def_readonly("steps", &CompactionResult::steps, "steps of the compaction")
      .def_readonly("reached_target", &CompactionResult::reached_target,
                    "False: equilibrium, the porosity plateau or the step limit came first")
      .def_readonly("stop_reason", &CompactionResult::stop_reason,
                    "what stopped it: 'target porosity', 'equilibrium', 'porosity plateau' (the box porosity fell by\n"
                    "less than COMPACTION_PLATEAU_POROSITY over the last COMPACTION_PLATEAU_STEPS steps) or 'step limit'")
      .def_readonly("cells", &CompactionResult::cells,
                    "CellPorosity of the compacted box, cells of about 8 mean grain diameters (uneven when they\n"
                    "differ by more than UNEVEN_COMPACTION)");
  m.def(
      "compact_specimen",
      [](const Specimen& loose, const BiaxialConfig& config, double target_porosity, double friction_deg,
         const SampleObserver& observer, int plateau_steps) {
        const BiaxialTest::Observer observe = make_observer(observer);
        py::gil_scoped_release free;
        return compact_specimen(loose, config, target_porosity, friction_deg, observe, plateau_steps);
      },
      py::arg("loose"), py::arg("config"), py::arg("target_porosity"), py::arg("compaction_friction_deg") = 0.0,
      py::arg("observer") = py::none(), py::arg("plateau_steps") = kCompactionPlateauSteps,
      "Stage 2 of a random specimen: isotropic compaction between the plates with reduced friction\n"
      "(deg), stopped at target_porosity (-) of the box, at equilibrium under\n"
      "config.consolidation_stress, when the box porosity fell by less than COMPACTION_PLATEAU_POROSITY\n"
      "over the last plateau_steps steps (0: no such stop; a plateau is a jam that a longer run may\n"
      "leave), or after config.consolidation_max_steps. observer(sample) after every compaction step,\n"
      "as in BiaxialTest.consolidate. ValueError for a target outside [0, 1) or plateau_steps < 0;\n"
      "SolverError, naming the compaction's step and porosity, for any other failure.");

  m.def(
      "biaxial_scene", [](const BiaxialConfig& c) { return biaxial_scene(c); }, py::arg("config"),
      "The Scene of the test (specimen + the four plates, their joints and servo point loads), as\n"
      "BiaxialTest builds it. ValueError names the bad parameter.");

  init_biaxial_summary(m);
}

}  // namespace dda_py
