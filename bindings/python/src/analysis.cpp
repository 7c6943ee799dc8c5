// SPDX-License-Identifier: MIT
// dda._core.analysis: the micro-mechanics analysis library (dda/analysis/*.h, namespace
// dda::analysis). Every function reads a Snapshot, built from numpy arrays (or read from a
// saved frame), and returns numpy arrays or small result objects. Angles in radians, named *_rad
// (as are the functions that return one), SI units.
//
// Snapshots and results are immutable from Python: their array attributes are read-only
// views of the object's own memory (numpy `base` is the object), never reallocated.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "analysis_arrays.h"

namespace an = dda::analysis;
using namespace dda_py;
using namespace dda_py::analysis_arrays;


namespace dda_py {

void init_analysis(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "analysis",
      "Micro-mechanics analysis of DDA snapshots (dda::analysis): rotation, packing and fabric,\n"
      "Voronoi / power-cell porosity, local strain, shear bands, macro angles, the paper's force\n"
      "balance, and the run folder reader. Angles in radians, their names (and those of the functions\n"
      "that return one) ending in _rad; SI units.");
  m.attr("wall_bottom") = an::wall_bottom;
  m.attr("wall_top") = an::wall_top;
  m.attr("wall_left") = an::wall_left;
  m.attr("wall_right") = an::wall_right;

  // Snapshot ------------------------------------------------------------------------------
  py::class_<an::Snapshot>(m, "Snapshot", kSnapshotDoc)
      .def(py::init(&make_snapshot), py::arg("xy"), py::arg("vertex_begin"), py::arg("centroid") = py::none(),
           py::arg("rotation_rad") = py::none(), py::arg("box") = py::none(), py::arg("contacts") = py::none(),
           py::arg("validate") = true, py::arg("wall_count") = 4)
      .def_property_readonly(
          "wall_count", [](const an::Snapshot& s) { return s.wall_count; },
          "the walls a contact's b may name, -wall_count .. -1 (4: the biaxial plates; a scene's fixed and "
          "prescribed blocks)")
      .def_property_readonly(
          "xy", [](const py::object& self) { return vec2(self, self_as<an::Snapshot>(self).xy); },
          "(V, 2) vertex coordinates (m), read-only view")
      .def_property_readonly(
          "vertex_begin", [](const py::object& self) { return vec1(self, self_as<an::Snapshot>(self).vertex_begin); },
          "(N+1,) int32 offsets of the particles' vertices")
      .def_property_readonly(
          "centroid", [](const py::object& self) { return vec2(self, self_as<an::Snapshot>(self).centroid); },
          "(N, 2) centroids (m)")
      .def_property_readonly(
          "rotation_rad", [](const py::object& self) { return vec1(self, self_as<an::Snapshot>(self).rotation_rad); },
          "(N,) cumulative rotation (rad), counter-clockwise positive")
      .def_property_readonly(
          "box",
          [](const an::Snapshot& s) { return py::make_tuple(s.box.xmin, s.box.xmax, s.box.ymin, s.box.ymax); },
          "(xmin, xmax, ymin, ymax): the plates' inner faces (m)")
      .def_property_readonly(
          "contacts", [](const py::object& self) { return contact_views(self, self_as<an::Snapshot>(self).contacts); },
          "dict of read-only (M,) / (M, 2) views: a, b, point, normal, normal_force, shear_force, state")
      .def_property_readonly("particle_count", &an::Snapshot::particle_count, "N")
      .def_property_readonly(
          "contact_count", [](const an::Snapshot& s) { return s.contacts.size(); }, "M")
      .def(
          "particle_vertices",
          [](const py::object& self, int i) {
            const auto& s = self_as<an::Snapshot>(self);
            if (i < 0 || static_cast<size_t>(i) >= s.particle_count())
              throw py::index_error("particle " + std::to_string(i) + " does not exist (the snapshot has " +
                                    std::to_string(s.particle_count()) + ")");
            const int b = s.vertex_begin[i], e = s.vertex_begin[i + 1];
            return view<double>(self, s.xy.data() + 2 * b, {e - b, 2}, {2 * kD, kD});
          },
          py::arg("particle"), "(V_i, 2) read-only view of one particle's vertices (m)")
      .def("__len__", &an::Snapshot::particle_count)
      .def("__repr__", [](const an::Snapshot& s) {
        std::ostringstream o;
        o << "Snapshot(<" << s.particle_count() << " particles, " << s.contacts.size() << " contacts>, box=("
          << s.box.xmin << ", " << s.box.xmax << ", " << s.box.ymin << ", " << s.box.ymax << "))";
        return o.str();
      });

  m.def("validate", &an::validate, py::arg("snapshot"),
        "Checks a snapshot; ValueError naming the array, particle or contact that is wrong.");
  m.def(
      "particle_area",
      [](const an::Snapshot& s, int i) {
        if (i < 0 || static_cast<size_t>(i) >= s.particle_count())
          throw py::index_error("particle " + std::to_string(i) + " does not exist");
        return an::particle_area(s, static_cast<size_t>(i));
      },
      py::arg("snapshot"), py::arg("particle"), "Signed area (m^2) of one particle (shoelace).");
  m.def(
      "particle_areas", [](const an::Snapshot& s) { return copy1(an::particle_areas(s)); }, py::arg("snapshot"),
      "(N,) particle areas (m^2)");
  m.def(
      "area_equivalent_radii", [](const an::Snapshot& s) { return copy1(an::area_equivalent_radii(s)); },
      py::arg("snapshot"), "(N,) r_i = sqrt(A_i / pi) (m)");
  m.def(
      "regular_polygon_snapshot",
      [](const ArrayLike& centres, const ArrayLike& radius, const ArrayLike& sides, double first_vertex_angle_rad,
         const OptionalArrayLike& box, const OptionalContacts& contacts) {
        const auto c = flat_points(centres, "centres");
        const size_t n = c.size() / 2;
        auto per_particle = [&](const py::object& v, const char* what) {
          std::vector<double> out = py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)
                                        ? std::vector<double>(n, v.cast<double>())
                                        : vector_1d<double>(v, what);
          if (out.size() != n)
            throw py::value_error(std::string(what) + " has " + std::to_string(out.size()) + " entries for " +
                                  std::to_string(n) + " centres");
          return out;
        };
        const auto r = per_particle(radius, "radius"), k = per_particle(sides, "sides");
        an::Snapshot s;
        for (size_t i = 0; i < n; ++i) {
          if (!(r[i] > 0)) throw py::value_error("radius[" + std::to_string(i) + "] must be positive");
          if (k[i] < 3 || k[i] != std::floor(k[i])) throw py::value_error("sides[" + std::to_string(i) + "] must be an integer >= 3");
          an::append_regular_polygon(s, c[2 * i], c[2 * i + 1], r[i], static_cast<int>(k[i]), first_vertex_angle_rad);
        }
        s.box = to_box(box, s.xy);
        s.contacts = to_contacts(contacts);
        an::validate(s);
        return s;
      },
      py::arg("centres"), py::arg("radius"), py::arg("sides"), py::arg("first_vertex_angle_rad") = std::numbers::pi / 2,
      py::arg("box") = py::none(), py::arg("contacts") = py::none(),
      "A Snapshot of regular polygons: centres (N, 2) (m), circumradius (m) and sides, each a scalar\n"
      "or (N,); the first vertex at first_vertex_angle_rad (rad; pi/2 straight up). box and contacts as\n"
      "in Snapshot. Rotations are zero.");

  // Rotation ------------------------------------------------------------------------------
  m.def(
      "rotation_increments_rad",
      [](const an::Snapshot& a, const an::Snapshot& b) { return copy1(an::rotation_increments_rad(a, b)); },
      py::arg("before"), py::arg("after"),
      "(N,) rotation increments after - before (rad, CCW +), unwrapped. ValueError if the particle\n"
      "counts differ or a snapshot is invalid.");
  py::class_<an::RotationStatistics>(m, "RotationStatistics", "Statistics of a rotation field (rad).")
      .def_readonly("count", &an::RotationStatistics::count)
      .def_readonly("mean_rad", &an::RotationStatistics::mean_rad, "(rad)")
      .def_readonly("std_dev_rad", &an::RotationStatistics::std_dev_rad, "sample standard deviation (rad)")
      .def_readonly("mean_abs_rad", &an::RotationStatistics::mean_abs_rad, "(rad)")
      .def_readonly("rms_rad", &an::RotationStatistics::rms_rad, "(rad)")
      .def_readonly("min_rad", &an::RotationStatistics::min_rad, "(rad)")
      .def_readonly("max_rad", &an::RotationStatistics::max_rad, "(rad)")
      .def_readonly("p05_rad", &an::RotationStatistics::p05_rad, "(rad)")
      .def_readonly("p25_rad", &an::RotationStatistics::p25_rad, "(rad)")
      .def_readonly("median_rad", &an::RotationStatistics::median_rad, "(rad)")
      .def_readonly("p75_rad", &an::RotationStatistics::p75_rad, "(rad)")
      .def_readonly("p95_rad", &an::RotationStatistics::p95_rad, "(rad)")
      .def_readonly("fraction_ccw", &an::RotationStatistics::fraction_ccw, "share of values > 0")
      .def("__repr__", [](const an::RotationStatistics& r) {
        std::ostringstream o;
        o << "RotationStatistics(count=" << r.count << ", mean_rad=" << r.mean_rad << ", std_dev_rad=" << r.std_dev_rad
          << ", mean_abs_rad=" << r.mean_abs_rad << ", min_rad=" << r.min_rad << ", max_rad=" << r.max_rad << ")";
        return o.str();
      });
  m.def(
      "rotation_statistics",
      [](const ArrayLike& v) { return an::rotation_statistics(vector_1d<double>(v, "rotations_rad")); },
      py::arg("rotations_rad"), "RotationStatistics of (N,) rotations (rad); ValueError if empty or not finite.");
  m.def(
      "percentile", [](const ArrayLike& v, double f) { return an::percentile(vector_1d<double>(v, "values"), f); },
      py::arg("values"), py::arg("fraction"),
      "GSL's linearly interpolated percentile of (N,) values at fraction f in [0, 1].");

  // Neighbours ----------------------------------------------------------------------------
  py::class_<an::Adjacency>(m, "Adjacency",
                            "Adjacency in CSR form: the neighbours of point i are index[begin[i]:begin[i+1]].")
      .def_property_readonly(
          "begin", [](const py::object& self) { return vec1(self, self_as<an::Adjacency>(self).begin); },
          "(N+1,) int32 offsets")
      .def_property_readonly(
          "index", [](const py::object& self) { return vec1(self, self_as<an::Adjacency>(self).index); },
          "concatenated neighbour lists (int32), each sorted")
      .def_property_readonly(
          "hidden", [](const py::object& self) { return vec1(self, self_as<an::Adjacency>(self).hidden); },
          "points absent from a regular triangulation (empty power cell)")
      .def(
          "of",
          [](const an::Adjacency& a, int i) {
            if (i < 0 || static_cast<size_t>(i) >= a.size()) throw py::index_error("point " + std::to_string(i) + " does not exist");
            const auto s = a.of(static_cast<size_t>(i));
            return py::array_t<int>(static_cast<py::ssize_t>(s.size()), s.data());
          },
          py::arg("point"), "the neighbours of one point (a copy)")
      .def("__len__", &an::Adjacency::size);
  m.def(
      "delaunay_neighbours", [](const ArrayLike& xy) { return an::delaunay_neighbours(flat_points(xy, "xy")); },
      py::arg("xy"), "Delaunay neighbours (CGAL) of (N, 2) points (m). ValueError for coincident points.");
  m.def(
      "power_neighbours",
      [](const ArrayLike& xy, const ArrayLike& w) {
        return an::power_neighbours(flat_points(xy, "xy"), vector_1d<double>(w, "weights"));
      },
      py::arg("xy"), py::arg("weights"),
      "Regular-triangulation neighbours (dual of the power diagram) of (N, 2) points with (N,) weights\n"
      "(m^2, usually r_i^2).");

  // Packing -------------------------------------------------------------------------------
  py::class_<BranchVectors>(m, "BranchVectors",
                            "Touching particle pairs (all closed contacts merged), sorted by (a, b). Fields are\n"
                            "read-only (M,) views: a, b, vector (M, 2), length, orientation_rad, normal_force, contacts.")
      .def_property_readonly(
          "a", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<int>(s, v, v.empty() ? nullptr : &v[0].a); },
          "(M,) first particle (a < b)")
      .def_property_readonly(
          "b", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<int>(s, v, v.empty() ? nullptr : &v[0].b); },
          "(M,) second particle")
      .def_property_readonly(
          "vector", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<double>(s, v, v.empty() ? nullptr : &v[0].x, 2); },
          "(M, 2) centroid(b) - centroid(a) (m)")
      .def_property_readonly(
          "length", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<double>(s, v, v.empty() ? nullptr : &v[0].length); },
          "(M,) branch length (m)")
      .def_property_readonly(
          "orientation_rad", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<double>(s, v, v.empty() ? nullptr : &v[0].orientation_rad); },
          "(M,) centre-line direction in [0, pi) from +x (rad)")
      .def_property_readonly(
          "normal_force", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<double>(s, v, v.empty() ? nullptr : &v[0].normal_force); },
          "(M,) sum of the pair's closed-contact normal forces (N/m)")
      .def_property_readonly(
          "contacts", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<int>(s, v, v.empty() ? nullptr : &v[0].contacts); },
          "(M,) closed contacts merged into the pair")
      .def("__len__", [](const BranchVectors& b) { return b.items.size(); });
  m.def(
      "branch_vectors", [](const an::Snapshot& s) { return BranchVectors{an::branch_vectors(s)}; }, py::arg("snapshot"),
      "BranchVectors of the particle pairs with a closed contact (state != 0, normal_force > 0);\n"
      "wall contacts are ignored.");

  py::class_<an::OrientationHistogram>(m, "OrientationHistogram", "Histogram of centre-line orientations over [0, pi).")
      .def_property_readonly(
          "edges_rad", [](const py::object& s) { return vec1(s, self_as<an::OrientationHistogram>(s).edges_rad); },
          "(bins+1,) bin edges (rad)")
      .def_property_readonly(
          "counts", [](const py::object& s) { return vec1(s, self_as<an::OrientationHistogram>(s).counts); },
          "(bins,) counts or summed normal force (N/m)")
      .def_readonly("total", &an::OrientationHistogram::total,
                    "sum of counts: a number of contacts, or the summed normal force (N/m) when weighted");
  m.def(
      "orientation_histogram",
      [](const BranchVectors& b, int bins, bool by_force) { return an::orientation_histogram(b.items, bins, by_force); },
      py::arg("branches"), py::arg("bins"), py::arg("weight_by_force") = false,
      "Histogram of BranchVectors orientations with `bins` equal bins over [0, pi); weight_by_force\n"
      "sums normal forces instead of counting. ValueError if bins < 1.");

  py::class_<an::FabricTensor>(m, "FabricTensor",
                               "F = (1/Nc) sum n (x) n over the branch vectors; trace 1; a = 2 (F1 - F2) / (F1 + F2).")
      .def_readonly("xx", &an::FabricTensor::xx)
      .def_readonly("xy", &an::FabricTensor::xy)
      .def_readonly("yy", &an::FabricTensor::yy)
      .def_readonly("major", &an::FabricTensor::major, "F1")
      .def_readonly("minor", &an::FabricTensor::minor, "F2")
      .def_readonly("major_direction_rad", &an::FabricTensor::major_direction_rad, "direction of F1 in [0, pi) (rad)")
      .def_readonly("anisotropy", &an::FabricTensor::anisotropy, "a (-)")
      .def_readonly("count", &an::FabricTensor::count, "Nc")
      .def_property_readonly(
          "tensor",
          [](const an::FabricTensor& f) {
            py::array_t<double> a({2, 2});
            auto m = a.mutable_unchecked<2>();
            m(0, 0) = f.xx;
            m(0, 1) = m(1, 0) = f.xy;
            m(1, 1) = f.yy;
            return a;
          },
          "(2, 2) array (a copy)");
  m.def(
      "fabric_tensor", [](const BranchVectors& b) { return an::fabric_tensor(b.items); }, py::arg("branches"),
      "FabricTensor of BranchVectors (all zero when there are none).");

  py::class_<an::CoordinationOptions>(m, "CoordinationOptions", "CoordinationOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::CoordinationOptions{}, kw, "CoordinationOptions"); }))
      .def_readwrite("min_contacts", &an::CoordinationOptions::min_contacts,
                     "fewer distinct partners: a rattler (removed iteratively). Default 2")
      .def_readwrite("walls_count", &an::CoordinationOptions::walls_count,
                     "a touching wall counts as a partner. Default True");
  py::class_<an::Coordination>(m, "Coordination", "Coordination numbers from the closed contacts.")
      .def_property_readonly(
          "partners", [](const py::object& s) { return vec1(s, self_as<an::Coordination>(s).partners); },
          "(N,) distinct closed partners")
      .def_property_readonly(
          "rattler", [](const py::object& s) { return bool_view(s, self_as<an::Coordination>(s).rattler); },
          "(N,) bool: removed as a rattler")
      .def_readonly("particle_pairs", &an::Coordination::particle_pairs, "Cpp")
      .def_readonly("wall_pairs", &an::Coordination::wall_pairs, "Cpw")
      .def_readonly("rattlers", &an::Coordination::rattlers)
      .def_readonly("z", &an::Coordination::z, "2 Cpp / N")
      .def_readonly("z_with_walls", &an::Coordination::z_with_walls, "(2 Cpp + Cpw) / N")
      .def_readonly("z_no_rattlers", &an::Coordination::z_no_rattlers, "2 C'pp / N'")
      .def_readonly("z_no_rattlers_with_walls", &an::Coordination::z_no_rattlers_with_walls, "(2 C'pp + C'pw) / N'");
  m.def("coordination", &an::coordination, py::arg("snapshot"), py::arg_v("options", an::CoordinationOptions{}, "CoordinationOptions()"),
        "Coordination numbers (with and without rattlers).");

  py::enum_<an::PackingClass>(m, "PackingClass")
      .value("unclassified", an::PackingClass::unclassified, "fewer than min_contacts directions")
      .value("triangular", an::PackingClass::triangular, "gaps of 60 deg")
      .value("square", an::PackingClass::square, "gaps of 90 deg")
      .value("other", an::PackingClass::other);
  py::class_<an::PackingAngleOptions>(m, "PackingAngleOptions", "PackingAngleOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::PackingAngleOptions{}, kw, "PackingAngleOptions"); }))
      .def_readwrite("tolerance_rad", &an::PackingAngleOptions::tolerance_rad,
                     "a gap is 60 / 90 deg within this (rad), in (0, 15 deg) = (0, 0.2618 rad). "
                     "Default 7.5 deg = 0.1309 rad")
      .def_readwrite("min_contacts", &an::PackingAngleOptions::min_contacts, "fewer directions: unclassified. Default 3")
      .def_readwrite("include_walls", &an::PackingAngleOptions::include_walls,
                     "add the direction to a touching wall. Default False");
  static_assert(sizeof(an::PackingClass) == sizeof(int), "PackingClass is exposed as int32");
  py::class_<an::PackingAngles>(m, "PackingAngles",
                                "Per-particle gaps between consecutive centre-line directions (CSR) and the class.")
      .def_property_readonly(
          "gap_begin", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).gap_begin); },
          "(N+1,) offsets into gaps_rad and directions_rad")
      .def_property_readonly(
          "gaps_rad", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).gaps_rad); },
          "gaps (rad): 60 deg triangular, 90 deg square")
      .def_property_readonly(
          "directions_rad", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).directions_rad); },
          "sorted directions in [0, 2 pi) (rad)")
      .def_property_readonly(
          "median_gap_rad", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).median_gap_rad); },
          "(N,) median gap per particle (rad); NaN with < 2 directions")
      .def_property_readonly(
          "axis_half_angle_rad", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).axis_half_angle_rad); },
          "(N,) alpha = (gap containing +y) / 2 (rad): 30 deg triangular, 45 deg square-diamond")
      .def_property_readonly(
          "classes",
          [](const py::object& s) {
            const auto& c = self_as<an::PackingAngles>(s).classes;
            return view<int>(s, reinterpret_cast<const int*>(c.data()), {static_cast<py::ssize_t>(c.size())}, {4});
          },
          "(N,) int32 PackingClass values (0 unclassified, 1 triangular, 2 square, 3 other)")
      .def(
          "gaps_of_rad",
          [](const an::PackingAngles& a, int i) {
            if (i < 0 || static_cast<size_t>(i) + 1 >= a.gap_begin.size())
              throw py::index_error("particle " + std::to_string(i) + " does not exist");
            return py::array_t<double>(a.gap_begin[i + 1] - a.gap_begin[i], a.gaps_rad.data() + a.gap_begin[i]);
          },
          py::arg("particle"), "the gaps of one particle (rad, a copy)");
  m.def("packing_angles", &an::packing_angles, py::arg("snapshot"), py::arg_v("options", an::PackingAngleOptions{}, "PackingAngleOptions()"),
        "PackingAngles of a snapshot; ValueError for options out of range.");
  py::class_<an::PackingSummary>(m, "PackingSummary", "Counts and shares of the packing classes.")
      .def_readonly("triangular", &an::PackingSummary::triangular)
      .def_readonly("square", &an::PackingSummary::square)
      .def_readonly("other", &an::PackingSummary::other)
      .def_readonly("unclassified", &an::PackingSummary::unclassified)
      .def_readonly("fraction_triangular", &an::PackingSummary::fraction_triangular, "of the classified")
      .def_readonly("fraction_square", &an::PackingSummary::fraction_square)
      .def_readonly("fraction_other", &an::PackingSummary::fraction_other)
      .def_readonly("mean_median_gap_rad", &an::PackingSummary::mean_median_gap_rad, "(rad)")
      .def_readonly("mean_axis_half_angle_rad", &an::PackingSummary::mean_axis_half_angle_rad, "(rad)")
      .def("__repr__", [](const an::PackingSummary& p) {
        std::ostringstream o;
        o << "PackingSummary(triangular=" << p.triangular << ", square=" << p.square << ", other=" << p.other
          << ", unclassified=" << p.unclassified << ")";
        return o.str();
      });
  m.def("summarize", py::overload_cast<const an::PackingAngles&>(&an::summarize), py::arg("angles"),
        "PackingSummary of PackingAngles.");

  // Voronoi porosity ----------------------------------------------------------------------
  py::enum_<an::CellWeighting>(m, "CellWeighting")
      .value("automatic", an::CellWeighting::automatic, "power cells if the radii differ, else Voronoi")
      .value("voronoi", an::CellWeighting::voronoi)
      .value("power", an::CellWeighting::power);
  py::class_<an::VoronoiOptions>(m, "VoronoiOptions", "VoronoiOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::VoronoiOptions{}, kw, "VoronoiOptions"); }))
      .def_readwrite("weighting", &an::VoronoiOptions::weighting, "CellWeighting. Default automatic")
      .def_readwrite("equal_size_tolerance", &an::VoronoiOptions::equal_size_tolerance,
                     "(r_max - r_min) / r_max below which sizes are equal. Default 1e-9")
      .def_property(
          "domain", [](const an::VoronoiOptions& o) { return copy2(o.domain); },
          [](an::VoronoiOptions& o, const ArrayLike& v) { o.domain = flat_points(v, "domain"); },
          "(K, 2) convex counter-clockwise polygon the cells tile (m); empty: the snapshot's box. "
          "convex_hull_domain(snapshot) is the particles' convex hull");
  py::class_<an::VoronoiPorosity>(m, "VoronoiPorosity",
                                  "Voronoi / power cells clipped to the box and the porosities from them.")
      .def_readonly("weighted", &an::VoronoiPorosity::weighted, "power cells were used")
      .def_property_readonly(
          "cell_begin", [](const py::object& s) { return vec1(s, self_as<an::VoronoiPorosity>(s).cell_begin); },
          "(N+1,) offsets into cell_xy (rows)")
      .def_property_readonly(
          "cell_xy", [](const py::object& s) { return vec2(s, self_as<an::VoronoiPorosity>(s).cell_xy); },
          "(K, 2) cell vertices (m), counter-clockwise per cell")
      .def_property_readonly(
          "cell_area", [](const py::object& s) { return vec1(s, self_as<an::VoronoiPorosity>(s).cell_area); },
          "(N,) |V_i| (m^2)")
      .def_property_readonly(
          "particle_area", [](const py::object& s) { return vec1(s, self_as<an::VoronoiPorosity>(s).particle_area); },
          "(N,) A_i (m^2)")
      .def_property_readonly(
          "porosity", [](const py::object& s) { return vec1(s, self_as<an::VoronoiPorosity>(s).porosity); },
          "(N,) n_i = 1 - A_i / |V_i| (NaN for an empty cell)")
      .def_property_readonly(
          "void_ratio", [](const py::object& s) { return vec1(s, self_as<an::VoronoiPorosity>(s).void_ratio); },
          "(N,) e_i = |V_i| / A_i - 1")
      .def_readonly("box_area", &an::VoronoiPorosity::box_area, "(m^2)")
      .def_readonly("solid_area", &an::VoronoiPorosity::solid_area, "(m^2)")
      .def_readonly("cell_area_sum", &an::VoronoiPorosity::cell_area_sum, "(m^2), = box_area to rounding")
      .def_readonly("global_porosity", &an::VoronoiPorosity::global_porosity, "n = 1 - solid_area / box_area")
      .def_readonly("global_void_ratio", &an::VoronoiPorosity::global_void_ratio, "e = n / (1 - n)")
      .def(
          "cell",
          [](const py::object& self, int i) {
            const auto& v = self_as<an::VoronoiPorosity>(self);
            if (i < 0 || static_cast<size_t>(i) + 1 >= v.cell_begin.size())
              throw py::index_error("cell " + std::to_string(i) + " does not exist");
            const int b = v.cell_begin[i], e = v.cell_begin[i + 1];
            return view<double>(self, v.cell_xy.data() + 2 * b, {e - b, 2}, {2 * kD, kD});
          },
          py::arg("particle"), "(K_i, 2) read-only view of one cell's vertices (m)");
  m.def(
      "convex_hull_domain", [](const an::Snapshot& s) { return copy2(an::convex_hull_domain(s)); }, py::arg("snapshot"),
      "(K, 2) the convex hull of every particle vertex, counter-clockwise (m): VoronoiOptions.domain for a scene "
      "without a box");
  m.def("voronoi_porosity", &an::voronoi_porosity, py::arg("snapshot"), py::arg_v("options", an::VoronoiOptions{}, "VoronoiOptions()"),
        "Cells and porosities; ValueError if a centroid is outside the box or two coincide.");
  m.def("void_ratio_from_porosity", &an::void_ratio_from_porosity, py::arg("n"), "e = n / (1 - n)");
  m.def("porosity_from_void_ratio", &an::porosity_from_void_ratio, py::arg("e"), "n = e / (1 + e)");

  init_analysis_fields(m);
}

}  // namespace dda_py
