// dda._core.analysis: the micro-mechanics analysis library (dda/analysis/*.h, namespace
// dda::analysis). Every function reads a Snapshot, built from numpy arrays (or read from a
// saved frame), and returns numpy arrays or small result objects. Angles in radians, SI units.
//
// Snapshots and results are immutable from Python: their array attributes are read-only
// views of the object's own memory (numpy `base` is the object), never reallocated.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "bindings.h"
#include "dda/analysis/analysis.h"

namespace an = dda::analysis;
using namespace dda_py;

namespace {

constexpr py::ssize_t kD = sizeof(double);

// --- numpy in ------------------------------------------------------------------------------

std::string shape_of(const py::array& a) {
  std::ostringstream msg;
  msg << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) msg << (k ? ", " : "") << a.shape(k);
  msg << (a.ndim() == 1 ? ",)" : ")");
  return msg.str();
}

// #N by 2 points from an (N, 2) array_like, flattened x0, y0, x1, y1, ...
std::vector<double> flat_points(const py::handle& obj, const std::string& what) {
  Float2D a = Float2D::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(what + " must be an (N, 2) array of floats");
  }
  if (a.ndim() != 2 || a.shape(1) != 2) throw py::value_error(what + " must be an (N, 2) array, got shape " + shape_of(a));
  return std::vector<double>(a.data(), a.data() + a.size());
}

template <class T>
std::vector<T> vector_1d(const py::handle& obj, const std::string& what) {
  using Arr = py::array_t<T, py::array::c_style | py::array::forcecast>;
  Arr a = Arr::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(what + " must be a 1-D array of numbers");
  }
  if (a.ndim() != 1) throw py::value_error(what + " must be a 1-D array, got shape " + shape_of(a));
  return std::vector<T>(a.data(), a.data() + a.size());
}

// --- numpy out: read-only views of an object's own memory ---------------------------------

template <class T>
py::array vec1(const py::handle& self, const std::vector<T>& v) {
  return view<T>(self, v.data(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))});
}
// A flat x0, y0, x1, y1 vector as an (N, 2) view.
py::array vec2(const py::handle& self, const std::vector<double>& v) {
  return view<double>(self, v.data(), {static_cast<py::ssize_t>(v.size() / 2), 2}, {2 * kD, kD});
}
// std::vector<char> flags as a bool view (both one byte, values 0 / 1).
py::array bool_view(const py::handle& self, const std::vector<char>& v) {
  return view<bool>(self, reinterpret_cast<const bool*>(v.data()), {static_cast<py::ssize_t>(v.size())}, {1});
}
// One field of a vector of structs, as a strided view (no copy).
template <class Field, class S>
py::array field_view(const py::handle& self, const std::vector<S>& v, const Field* first, int columns = 1) {
  const auto n = static_cast<py::ssize_t>(v.size());
  const auto stride = static_cast<py::ssize_t>(sizeof(S));
  if (columns == 1) return view<Field>(self, v.empty() ? nullptr : first, {n}, {stride});
  return view<Field>(self, v.empty() ? nullptr : first, {n, columns}, {stride, static_cast<py::ssize_t>(sizeof(Field))});
}

template <class T>
py::array copy1(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}


template <class T>
const T& self_as(const py::object& self) {
  return self.cast<const T&>();
}

// --- Snapshot from arrays ------------------------------------------------------------------

std::vector<an::Contact> to_contacts(const py::handle& obj) {
  std::vector<an::Contact> out;
  if (obj.is_none()) return out;
  if (!py::isinstance<py::dict>(obj))
    throw py::type_error("contacts must be a dict of arrays (a, b, point, normal, normal_force, shear_force, state)");
  const py::dict d = py::reinterpret_borrow<py::dict>(obj);
  static const char* known[] = {"a", "b", "point", "normal", "normal_force", "shear_force", "state"};
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) == std::end(known))
      throw py::value_error("contacts: unknown key '" + key +
                            "' (expected a, b, point, normal, normal_force, shear_force, state)");
  }
  for (const char* k : {"a", "b"})
    if (!d.contains(k)) throw py::value_error(std::string("contacts: missing array '") + k + "'");
  const auto a = vector_1d<int>(d["a"], "contacts['a']");
  const auto b = vector_1d<int>(d["b"], "contacts['b']");
  const size_t m = a.size();
  auto optional_1d = [&](const char* key, double fill) {
    std::vector<double> v = d.contains(key) ? vector_1d<double>(d[key], std::string("contacts['") + key + "']")
                                            : std::vector<double>(m, fill);
    if (v.size() != m)
      throw py::value_error(std::string("contacts['") + key + "'] has " + std::to_string(v.size()) + " entries, 'a' has " +
                            std::to_string(m));
    return v;
  };
  auto optional_2d = [&](const char* key, double fx, double fy) {
    std::vector<double> v;
    if (d.contains(key)) {
      v = flat_points(d[key], std::string("contacts['") + key + "']");
    } else {
      for (size_t k = 0; k < m; ++k) {
        v.push_back(fx);
        v.push_back(fy);
      }
    }
    if (v.size() != 2 * m)
      throw py::value_error(std::string("contacts['") + key + "'] has " + std::to_string(v.size() / 2) +
                            " rows, 'a' has " + std::to_string(m));
    return v;
  };
  if (b.size() != m)
    throw py::value_error("contacts['b'] has " + std::to_string(b.size()) + " entries, 'a' has " + std::to_string(m));
  const auto fn = optional_1d("normal_force", 0), fs = optional_1d("shear_force", 0), st = optional_1d("state", 0);
  const auto pt = optional_2d("point", 0, 0), nr = optional_2d("normal", 0, 1);
  for (size_t k = 0; k < m; ++k) {
    an::Contact c;
    c.a = a[k];
    c.b = b[k];
    c.px = pt[2 * k];
    c.py = pt[2 * k + 1];
    c.nx = nr[2 * k];
    c.ny = nr[2 * k + 1];
    c.normal_force = fn[k];
    c.shear_force = fs[k];
    c.state = static_cast<int>(st[k]);
    if (static_cast<double>(c.state) != st[k])
      throw py::value_error("contacts['state'][" + std::to_string(k) + "] must be 0, 1 or 2");
    out.push_back(c);
  }
  return out;
}

an::Box to_box(const py::handle& obj, const std::vector<double>& xy) {
  an::Box box;
  if (obj.is_none()) {
    box.xmin = box.ymin = std::numeric_limits<double>::infinity();
    box.xmax = box.ymax = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < xy.size(); k += 2) {
      box.xmin = std::min(box.xmin, xy[k]);
      box.xmax = std::max(box.xmax, xy[k]);
      box.ymin = std::min(box.ymin, xy[k + 1]);
      box.ymax = std::max(box.ymax, xy[k + 1]);
    }
    return box;
  }
  const auto v = vector_1d<double>(obj, "box");
  if (v.size() != 4) throw py::value_error("box must be (xmin, xmax, ymin, ymax), got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1], v[2], v[3]};
}

// Area centroids of the particles (shoelace); the vertex average where the area vanishes
// (validate() then names the particle).
std::vector<double> polygon_centroids(const an::Snapshot& s) {
  std::vector<double> c;
  for (size_t i = 0; i + 1 < s.vertex_begin.size(); ++i) {
    const int b = s.vertex_begin[i], e = s.vertex_begin[i + 1];
    double a2 = 0, cx = 0, cy = 0, mx = 0, my = 0;
    for (int k = b; k < e; ++k) {
      const int l = k + 1 < e ? k + 1 : b;
      const double x0 = s.xy[2 * k], y0 = s.xy[2 * k + 1], x1 = s.xy[2 * l], y1 = s.xy[2 * l + 1];
      const double cr = x0 * y1 - x1 * y0;
      a2 += cr;
      cx += (x0 + x1) * cr;
      cy += (y0 + y1) * cr;
      mx += x0;
      my += y0;
    }
    if (a2 != 0) {
      c.push_back(cx / (3 * a2));
      c.push_back(cy / (3 * a2));
    } else {
      const double n = std::max(1, e - b);
      c.push_back(mx / n);
      c.push_back(my / n);
    }
  }
  return c;
}

an::Snapshot make_snapshot(const py::object& xy, const py::object& vertex_begin, const py::object& centroid,
                           const py::object& rotation, const py::object& box, const py::object& contacts, bool check) {
  an::Snapshot s;
  s.xy = flat_points(xy, "xy");
  s.vertex_begin = vector_1d<int>(vertex_begin, "vertex_begin");
  if (s.vertex_begin.empty()) throw py::value_error("vertex_begin must have #particles+1 entries (at least [0])");
  const size_t n = s.vertex_begin.size() - 1;
  // Bounds before anything indexes xy with vertex_begin.
  for (size_t i = 0; i <= n; ++i)
    if (s.vertex_begin[i] < 0 || static_cast<size_t>(s.vertex_begin[i]) > s.xy.size() / 2 ||
        (i > 0 && s.vertex_begin[i] < s.vertex_begin[i - 1]))
      throw py::value_error("vertex_begin[" + std::to_string(i) + "] = " + std::to_string(s.vertex_begin[i]) +
                            " is not a non-decreasing offset into the " + std::to_string(s.xy.size() / 2) + " vertices");
  if (centroid.is_none()) {
    s.centroid = polygon_centroids(s);
  } else {
    s.centroid = flat_points(centroid, "centroid");
  }
  s.rotation = rotation.is_none() ? std::vector<double>(n, 0.0) : vector_1d<double>(rotation, "rotation");
  s.box = to_box(box, s.xy);
  s.contacts = to_contacts(contacts);
  if (check) an::validate(s);
  return s;
}

py::dict contact_views(const py::object& self, const std::vector<an::Contact>& c) {
  py::dict d;
  const an::Contact* f = c.empty() ? nullptr : c.data();
  d["a"] = field_view<int>(self, c, f ? &f->a : nullptr);
  d["b"] = field_view<int>(self, c, f ? &f->b : nullptr);
  d["point"] = field_view<double>(self, c, f ? &f->px : nullptr, 2);
  d["normal"] = field_view<double>(self, c, f ? &f->nx : nullptr, 2);
  d["normal_force"] = field_view<double>(self, c, f ? &f->normal_force : nullptr);
  d["shear_force"] = field_view<double>(self, c, f ? &f->shear_force : nullptr);
  d["state"] = field_view<int>(self, c, f ? &f->state : nullptr);
  return d;
}

// Owning list of branch vectors (so that the numpy fields can be views of it).
struct BranchVectors {
  std::vector<an::BranchVector> items;
};

const char* kSnapshotDoc =
    "A plain snapshot of a granular state: the one input of every analysis function.\n\n"
    "Snapshot(xy, vertex_begin, centroid=None, rotation=None, box=None, contacts=None, validate=True)\n"
    "  xy: (V, 2) vertex coordinates (m), counter-clockwise per particle\n"
    "  vertex_begin: (N+1,) offsets: particle i owns rows vertex_begin[i]:vertex_begin[i+1] of xy\n"
    "  centroid: (N, 2) centroids (m); None: the polygons' area centroids\n"
    "  rotation: (N,) cumulative rotation (rad, CCW +); None: zeros\n"
    "  box: (xmin, xmax, ymin, ymax), the plates' inner faces (m); None: the vertices' bounding box\n"
    "  contacts: dict of (M,) / (M, 2) arrays a, b (particle index; walls -1 bottom, -2 top, -3 left,\n"
    "    -4 right), point (m), normal (unit, from b to a; default (0, 1)), normal_force (N/m,\n"
    "    compression +), shear_force (N/m), state (0 open, 1 sliding, 2 locked; default 0)\n"
    "  validate: check it (ValueError naming the array, particle or contact)\n"
    "The snapshot is immutable; its arrays are read-only views of its own memory.";

}  // namespace

namespace dda_py {

void init_analysis(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "analysis",
      "Micro-mechanics analysis of DDA snapshots (dda::analysis): rotation, packing and fabric,\n"
      "Voronoi / power-cell porosity, local strain, shear bands, macro angles, the paper's force\n"
      "balance, and the run folder reader. Angles in radians, SI units.");
  m.attr("wall_bottom") = an::wall_bottom;
  m.attr("wall_top") = an::wall_top;
  m.attr("wall_left") = an::wall_left;
  m.attr("wall_right") = an::wall_right;

  // Snapshot ------------------------------------------------------------------------------
  py::class_<an::Snapshot>(m, "Snapshot", kSnapshotDoc)
      .def(py::init(&make_snapshot), py::arg("xy"), py::arg("vertex_begin"), py::arg("centroid") = py::none(),
           py::arg("rotation") = py::none(), py::arg("box") = py::none(), py::arg("contacts") = py::none(),
           py::arg("validate") = true)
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
          "rotation", [](const py::object& self) { return vec1(self, self_as<an::Snapshot>(self).rotation); },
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
      [](const py::object& centres, const py::object& radius, const py::object& sides, double first_vertex_angle,
         const py::object& box, const py::object& contacts) {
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
          an::append_regular_polygon(s, c[2 * i], c[2 * i + 1], r[i], static_cast<int>(k[i]), first_vertex_angle);
        }
        s.box = to_box(box, s.xy);
        s.contacts = to_contacts(contacts);
        an::validate(s);
        return s;
      },
      py::arg("centres"), py::arg("radius"), py::arg("sides"), py::arg("first_vertex_angle") = std::numbers::pi / 2,
      py::arg("box") = py::none(), py::arg("contacts") = py::none(),
      "A Snapshot of regular polygons: centres (N, 2) (m), circumradius (m) and sides, each a scalar\n"
      "or (N,); the first vertex at first_vertex_angle (rad; pi/2 straight up). box and contacts as\n"
      "in Snapshot. Rotations are zero.");

  // Rotation ------------------------------------------------------------------------------
  m.def(
      "rotation_increments",
      [](const an::Snapshot& a, const an::Snapshot& b) { return copy1(an::rotation_increments(a, b)); },
      py::arg("before"), py::arg("after"),
      "(N,) rotation increments after - before (rad, CCW +), unwrapped. ValueError if the particle\n"
      "counts differ or a snapshot is invalid.");
  py::class_<an::RotationStatistics>(m, "RotationStatistics", "Statistics of a rotation field (rad).")
      .def_readonly("count", &an::RotationStatistics::count)
      .def_readonly("mean", &an::RotationStatistics::mean, "(rad)")
      .def_readonly("std_dev", &an::RotationStatistics::std_dev, "sample standard deviation (rad)")
      .def_readonly("mean_abs", &an::RotationStatistics::mean_abs, "(rad)")
      .def_readonly("rms", &an::RotationStatistics::rms, "(rad)")
      .def_readonly("min", &an::RotationStatistics::min, "(rad)")
      .def_readonly("max", &an::RotationStatistics::max, "(rad)")
      .def_readonly("p05", &an::RotationStatistics::p05, "(rad)")
      .def_readonly("p25", &an::RotationStatistics::p25, "(rad)")
      .def_readonly("median", &an::RotationStatistics::median, "(rad)")
      .def_readonly("p75", &an::RotationStatistics::p75, "(rad)")
      .def_readonly("p95", &an::RotationStatistics::p95, "(rad)")
      .def_readonly("fraction_ccw", &an::RotationStatistics::fraction_ccw, "share of values > 0")
      .def("__repr__", [](const an::RotationStatistics& r) {
        std::ostringstream o;
        o << "RotationStatistics(count=" << r.count << ", mean=" << r.mean << ", std_dev=" << r.std_dev
          << ", mean_abs=" << r.mean_abs << ", min=" << r.min << ", max=" << r.max << ")";
        return o.str();
      });
  m.def(
      "rotation_statistics",
      [](const py::object& v) { return an::rotation_statistics(vector_1d<double>(v, "rotations")); },
      py::arg("rotations"), "RotationStatistics of (N,) rotations (rad); ValueError if empty or not finite.");
  m.def(
      "percentile", [](const py::object& v, double f) { return an::percentile(vector_1d<double>(v, "values"), f); },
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
      "delaunay_neighbours", [](const py::object& xy) { return an::delaunay_neighbours(flat_points(xy, "xy")); },
      py::arg("xy"), "Delaunay neighbours (CGAL) of (N, 2) points (m). ValueError for coincident points.");
  m.def(
      "power_neighbours",
      [](const py::object& xy, const py::object& w) {
        return an::power_neighbours(flat_points(xy, "xy"), vector_1d<double>(w, "weights"));
      },
      py::arg("xy"), py::arg("weights"),
      "Regular-triangulation neighbours (dual of the power diagram) of (N, 2) points with (N,) weights\n"
      "(m^2, usually r_i^2).");

  // Packing -------------------------------------------------------------------------------
  py::class_<BranchVectors>(m, "BranchVectors",
                            "Touching particle pairs (all closed contacts merged), sorted by (a, b). Fields are\n"
                            "read-only (M,) views: a, b, vector (M, 2), length, orientation, normal_force, contacts.")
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
          "orientation", [](const py::object& s) { auto& v = self_as<BranchVectors>(s).items; return field_view<double>(s, v, v.empty() ? nullptr : &v[0].orientation); },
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
          "edges", [](const py::object& s) { return vec1(s, self_as<an::OrientationHistogram>(s).edges); },
          "(bins+1,) bin edges (rad)")
      .def_property_readonly(
          "counts", [](const py::object& s) { return vec1(s, self_as<an::OrientationHistogram>(s).counts); },
          "(bins,) counts or summed normal force (N/m)")
      .def_readonly("total", &an::OrientationHistogram::total, "sum of counts");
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
      .def_readonly("major_direction", &an::FabricTensor::major_direction, "direction of F1 in [0, pi) (rad)")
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
  m.def("coordination", &an::coordination, py::arg("snapshot"), py::arg("options") = an::CoordinationOptions{},
        "Coordination numbers (with and without rattlers).");

  py::enum_<an::PackingClass>(m, "PackingClass")
      .value("unclassified", an::PackingClass::unclassified, "fewer than min_contacts directions")
      .value("triangular", an::PackingClass::triangular, "gaps of 60 deg")
      .value("square", an::PackingClass::square, "gaps of 90 deg")
      .value("other", an::PackingClass::other);
  py::class_<an::PackingAngleOptions>(m, "PackingAngleOptions", "PackingAngleOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::PackingAngleOptions{}, kw, "PackingAngleOptions"); }))
      .def_readwrite("tolerance", &an::PackingAngleOptions::tolerance,
                     "a gap is 60 / 90 deg within this (rad), in (0, 15 deg). Default 7.5 deg")
      .def_readwrite("min_contacts", &an::PackingAngleOptions::min_contacts, "fewer directions: unclassified. Default 3")
      .def_readwrite("include_walls", &an::PackingAngleOptions::include_walls,
                     "add the direction to a touching wall. Default False");
  static_assert(sizeof(an::PackingClass) == sizeof(int), "PackingClass is exposed as int32");
  py::class_<an::PackingAngles>(m, "PackingAngles",
                                "Per-particle gaps between consecutive centre-line directions (CSR) and the class.")
      .def_property_readonly(
          "gap_begin", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).gap_begin); },
          "(N+1,) offsets into gaps and directions")
      .def_property_readonly(
          "gaps", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).gaps); },
          "gaps (rad): 60 deg triangular, 90 deg square")
      .def_property_readonly(
          "directions", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).directions); },
          "sorted directions in [0, 2 pi) (rad)")
      .def_property_readonly(
          "median_gap", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).median_gap); },
          "(N,) median gap per particle (rad); NaN with < 2 directions")
      .def_property_readonly(
          "axis_half_angle", [](const py::object& s) { return vec1(s, self_as<an::PackingAngles>(s).axis_half_angle); },
          "(N,) alpha = (gap containing +y) / 2 (rad): 30 deg triangular, 45 deg square-diamond")
      .def_property_readonly(
          "classes",
          [](const py::object& s) {
            const auto& c = self_as<an::PackingAngles>(s).classes;
            return view<int>(s, reinterpret_cast<const int*>(c.data()), {static_cast<py::ssize_t>(c.size())}, {4});
          },
          "(N,) int32 PackingClass values (0 unclassified, 1 triangular, 2 square, 3 other)")
      .def(
          "gaps_of",
          [](const an::PackingAngles& a, int i) {
            if (i < 0 || static_cast<size_t>(i) + 1 >= a.gap_begin.size())
              throw py::index_error("particle " + std::to_string(i) + " does not exist");
            return py::array_t<double>(a.gap_begin[i + 1] - a.gap_begin[i], a.gaps.data() + a.gap_begin[i]);
          },
          py::arg("particle"), "the gaps of one particle (rad, a copy)");
  m.def("packing_angles", &an::packing_angles, py::arg("snapshot"), py::arg("options") = an::PackingAngleOptions{},
        "PackingAngles of a snapshot; ValueError for options out of range.");
  py::class_<an::PackingSummary>(m, "PackingSummary", "Counts and shares of the packing classes.")
      .def_readonly("triangular", &an::PackingSummary::triangular)
      .def_readonly("square", &an::PackingSummary::square)
      .def_readonly("other", &an::PackingSummary::other)
      .def_readonly("unclassified", &an::PackingSummary::unclassified)
      .def_readonly("fraction_triangular", &an::PackingSummary::fraction_triangular, "of the classified")
      .def_readonly("fraction_square", &an::PackingSummary::fraction_square)
      .def_readonly("fraction_other", &an::PackingSummary::fraction_other)
      .def_readonly("mean_median_gap", &an::PackingSummary::mean_median_gap, "(rad)")
      .def_readonly("mean_axis_half_angle", &an::PackingSummary::mean_axis_half_angle, "(rad)")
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
                     "(r_max - r_min) / r_max below which sizes are equal. Default 1e-9");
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
  m.def("voronoi_porosity", &an::voronoi_porosity, py::arg("snapshot"), py::arg("options") = an::VoronoiOptions{},
        "Cells and porosities; ValueError if a centroid is outside the box or two coincide.");
  m.def("void_ratio_from_porosity", &an::void_ratio_from_porosity, py::arg("n"), "e = n / (1 - n)");
  m.def("porosity_from_void_ratio", &an::porosity_from_void_ratio, py::arg("e"), "n = e / (1 + e)");

  // Local strain --------------------------------------------------------------------------
  py::class_<an::LocalStrainOptions>(m, "LocalStrainOptions", "LocalStrainOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::LocalStrainOptions{}, kw, "LocalStrainOptions"); }))
      .def_readwrite("max_neighbour_distance", &an::LocalStrainOptions::max_neighbour_distance,
                     "ignore Delaunay neighbours farther than this (m); 0 = no limit");
  py::class_<an::LocalStrain>(m, "LocalStrain",
                              "Best-fit displacement gradient per particle over its Delaunay neighbours; tensor\n"
                              "strains extension positive, eps_v compression positive.")
      .def_property_readonly(
          "gradient",
          [](const py::object& s) {
            const auto& g = self_as<an::LocalStrain>(s).gradient;
            return view<double>(s, g.data(), {static_cast<py::ssize_t>(g.size() / 4), 2, 2}, {4 * kD, 2 * kD, kD});
          },
          "(N, 2, 2) L = du/dx: [[L_xx, L_xy], [L_yx, L_yy]]")
      .def_property_readonly("eps_xx", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_xx); }, "(N,)")
      .def_property_readonly("eps_yy", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_yy); }, "(N,)")
      .def_property_readonly("eps_xy", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).eps_xy); }, "(N,)")
      .def_property_readonly(
          "volumetric", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).volumetric); },
          "(N,) eps_v = -(eps_xx + eps_yy), compression positive")
      .def_property_readonly(
          "deviatoric", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).deviatoric); },
          "(N,) eps_d = eps_1 - eps_2 >= 0")
      .def_property_readonly(
          "spin", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).spin); }, "(N,) omega (rad, CCW +)")
      .def_property_readonly(
          "principal_direction",
          [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).principal_direction); },
          "(N,) direction of the most extensional principal strain in [0, pi) (rad)")
      .def_property_readonly(
          "neighbour_count", [](const py::object& s) { return vec1(s, self_as<an::LocalStrain>(s).neighbour_count); },
          "(N,) neighbours used")
      .def_property_readonly(
          "valid", [](const py::object& s) { return bool_view(s, self_as<an::LocalStrain>(s).valid); },
          "(N,) bool: L was determined (else the fields are NaN)");
  m.def(
      "local_strain",
      [](const py::object& before, const py::object& after, const an::LocalStrainOptions& o) {
        if (py::isinstance<an::Snapshot>(before) && py::isinstance<an::Snapshot>(after))
          return an::local_strain(before.cast<const an::Snapshot&>(), after.cast<const an::Snapshot&>(), o);
        if (py::isinstance<an::Snapshot>(before) || py::isinstance<an::Snapshot>(after))
          throw py::type_error("local_strain: pass two Snapshots or two (N, 2) position arrays");
        return an::local_strain(flat_points(before, "before"), flat_points(after, "after"), o);
      },
      py::arg("before"), py::arg("after"), py::arg("options") = an::LocalStrainOptions{},
      "LocalStrain between two Snapshots (their centroids) or two (N, 2) position arrays (m), matched\n"
      "by index; neighbours from the Delaunay triangulation of `before`.");

  // Shear band ----------------------------------------------------------------------------
  m.def(
      "band_indicator",
      [](const an::LocalStrain& s, const py::object& rot, double w) {
        const std::vector<double> r = rot.is_none() ? std::vector<double>{} : vector_1d<double>(rot, "rotation_increments");
        return copy1(an::band_indicator(s, r, w));
      },
      py::arg("strain"), py::arg("rotation_increments") = py::none(), py::arg("rotation_weight") = 0.0,
      "(N,) f_i = eps_d_i + rotation_weight |d theta_i - median(d theta)| (NaN where invalid).");
  py::enum_<an::ThresholdRule>(m, "ThresholdRule")
      .value("otsu", an::ThresholdRule::otsu, "Otsu's two-class split (parameter ignored)")
      .value("fraction_of_max", an::ThresholdRule::fraction_of_max, "f > parameter * max f")
      .value("quantile", an::ThresholdRule::quantile, "f > quantile(parameter)");
  py::class_<an::ShearBandOptions>(m, "ShearBandOptions", "ShearBandOptions(**fields)")
      .def(py::init([](const py::kwargs& kw) { return from_kwargs(an::ShearBandOptions{}, kw, "ShearBandOptions"); }))
      .def_readwrite("bands", &an::ShearBandOptions::bands, "1, or 2 for a conjugate pair")
      .def_readwrite("threshold_rule", &an::ShearBandOptions::threshold_rule, "ThresholdRule. Default otsu")
      .def_readwrite("threshold_parameter", &an::ShearBandOptions::threshold_parameter, "Default 0.5")
      .def_readwrite("angle_step", &an::ShearBandOptions::angle_step, "Hough angle step (rad). Default 0.5 deg")
      .def_readwrite("window_width", &an::ShearBandOptions::window_width,
                     "strip and slice width W (m); 0 = 3 x median nearest-neighbour distance")
      .def_readwrite("min_separation", &an::ShearBandOptions::min_separation,
                     "smallest angle between conjugate bands (rad). Default 20 deg")
      .def_readwrite("permutations", &an::ShearBandOptions::permutations,
                     "shuffles of the field in the significance test; 0 skips it. Default 199")
      .def_readwrite("significance_level", &an::ShearBandOptions::significance_level,
                     "a band is significant at p <= this. Default 0.01")
      .def_readwrite("seed", &an::ShearBandOptions::seed, "seed of the shuffles (mt19937_64). Default 1")
      .def_readwrite("max_thickness_fraction", &an::ShearBandOptions::max_thickness_fraction,
                     "largest thickness / smaller side of the particles' bounding box still called a band. "
                     "Default 0.5");
  py::class_<an::ShearBand>(m, "ShearBand", "One detected band; angles from +x in [0, pi) (rad).")
      .def_readonly("angle", &an::ShearBand::angle, "centre-line direction (rad)")
      .def_readonly("cx", &an::ShearBand::cx, "a point of the centre line (m)")
      .def_readonly("cy", &an::ShearBand::cy, "(m)")
      .def_readonly("thickness", &an::ShearBand::thickness, "sqrt(12) * weighted std of the offsets (m)")
      .def_readonly("length", &an::ShearBand::length, "extent along the band (m)")
      .def_readonly("angle_std_error", &an::ShearBand::angle_std_error, "(rad); NaN if not estimated")
      .def_readonly("elongation", &an::ShearBand::elongation, "1 - l2/l1 in [0, 1]")
      .def_readonly("contrast", &an::ShearBand::contrast, "mean f of members / of non-selected")
      .def_readonly("weight_share", &an::ShearBand::weight_share, "members' share of the selected weight")
      .def_readonly("slices_used", &an::ShearBand::slices_used, "slices in the line fit (0: PCA fallback)")
      .def_readonly("explained_variance", &an::ShearBand::explained_variance,
                    "R^2 of inside |r| <= thickness/2 vs outside, in [0, 1]")
      .def_readonly("p_value", &an::ShearBand::p_value, "permutation p-value; NaN if not tested")
      .def_readonly("significant", &an::ShearBand::significant,
                    "p <= significance_level and thickness within max_thickness_fraction")
      .def_property_readonly(
          "members", [](const py::object& s) { return vec1(s, self_as<an::ShearBand>(s).members); },
          "particle indices (int32)")
      .def("__repr__", [](const an::ShearBand& b) {
        std::ostringstream o;
        o << "ShearBand(angle=" << b.angle << ", cx=" << b.cx << ", cy=" << b.cy << ", thickness=" << b.thickness
          << ", members=" << b.members.size() << ", p_value=" << b.p_value
          << ", significant=" << (b.significant ? "True" : "False") << ")";
        return o.str();
      });
  py::class_<an::ShearBandResult>(m, "ShearBandResult", "Threshold, selected particles and the bands found.")
      .def_readonly("threshold", &an::ShearBandResult::threshold)
      .def_property_readonly(
          "selected", [](const py::object& s) { return bool_view(s, self_as<an::ShearBandResult>(s).selected); },
          "(N,) bool: f_i > threshold")
      .def_readonly("bands", &an::ShearBandResult::bands,
                    "list of candidate ShearBand, strongest first (may be empty); a band if .significant")
      .def_readonly("significant", &an::ShearBandResult::significant, "at least one band is significant")
      .def_readonly("statistic", &an::ShearBandResult::statistic, "R^2 of bands[0] (NaN if none)")
      .def_readonly("p_value", &an::ShearBandResult::p_value, "p-value of bands[0] (NaN if none or not tested)")
      .def_readonly("null_median", &an::ShearBandResult::null_median, "median of the null R^2 (NaN if not tested)")
      .def_readonly("null_q95", &an::ShearBandResult::null_q95, "0.95 quantile of the null R^2")
      .def_readonly("null_q99", &an::ShearBandResult::null_q99, "0.99 quantile of the null R^2")
      .def_readonly("permutations", &an::ShearBandResult::permutations, "shuffles run")
      .def_readonly("specimen_size", &an::ShearBandResult::specimen_size,
                    "smaller side of the particles' bounding box (m)")
      .def_readonly("reason", &an::ShearBandResult::reason, "why there is no localisation; '' if significant");
  m.def(
      "detect_shear_bands",
      [](const py::object& xy, const py::object& field, const an::ShearBandOptions& o) {
        const std::vector<double> p = flat_points(xy, "xy");
        const std::vector<double> f = vector_1d<double>(field, "field");
        py::gil_scoped_release release;  // the permutation test runs (permutations + 1) detections
        return an::detect_shear_bands(p, f, o);
      },
      py::arg("xy"), py::arg("field"), py::arg("options") = an::ShearBandOptions{},
      "Candidate bands from (N, 2) positions (m) and an (N,) indicator field, each tested against\n"
      "the field shuffled among the particles (docs/shear_band.md); ValueError for mismatched sizes\n"
      "or options out of range.");
  py::class_<an::BandTheory>(m, "BandTheory", "Classical band inclinations to the minor principal direction (rad).")
      .def_readonly("mohr_coulomb", &an::BandTheory::mohr_coulomb, "45 + phi/2")
      .def_readonly("roscoe", &an::BandTheory::roscoe, "45 + psi/2")
      .def_readonly("arthur", &an::BandTheory::arthur, "45 + (phi + psi)/4");
  m.def("band_theory_angles", &an::band_theory_angles, py::arg("phi"), py::arg("psi"),
        "BandTheory from the friction and dilatancy angles (rad).");
  m.def("inclination_to_minor_axis", &an::inclination_to_minor_axis, py::arg("theta"),
        "min(theta, pi - theta) (rad): a band's acute inclination to the horizontal.");

  // Macro ---------------------------------------------------------------------------------
  m.def("friction_angle", &an::friction_angle, py::arg("sigma1"), py::arg("sigma3"),
        "sin phi = (sigma1 - sigma3) / (sigma1 + sigma3) (rad); stresses in Pa, compression +.");
  m.def("friction_angle_from_deviator", &an::friction_angle_from_deviator, py::arg("q"), py::arg("sigma3"),
        "sin phi = q / (q + 2 sigma3) (rad).");
  py::class_<an::PeakFriction>(m, "PeakFriction")
      .def_readonly("angle", &an::PeakFriction::angle, "(rad)")
      .def_readonly("index", &an::PeakFriction::index, "sample of the peak");
  m.def(
      "peak_friction_angle",
      [](const py::object& q, const py::object& s3) {
        return an::peak_friction_angle(vector_1d<double>(q, "q"), vector_1d<double>(s3, "sigma3"));
      },
      py::arg("q"), py::arg("sigma3"), "Largest mobilised friction angle over (K,) q and sigma3 (Pa).");
  m.def("dilatancy_angle_from_slope", &an::dilatancy_angle_from_slope, py::arg("slope"),
        "sin psi = -k / (2 - k), k = d eps_v / d eps1 (plane strain); ValueError if k >= 1.");
  py::class_<an::DilatancyFit>(m, "DilatancyFit", "Least-squares slope of eps_v against eps1 and psi.")
      .def_readonly("slope", &an::DilatancyFit::slope, "k = d eps_v / d eps1")
      .def_readonly("intercept", &an::DilatancyFit::intercept)
      .def_readonly("slope_std_error", &an::DilatancyFit::slope_std_error)
      .def_readonly("angle", &an::DilatancyFit::angle, "psi (rad)")
      .def_readonly("samples", &an::DilatancyFit::samples);
  m.def(
      "dilatancy_fit",
      [](const py::object& e1, const py::object& ev) {
        return an::dilatancy_fit(vector_1d<double>(e1, "eps1"), vector_1d<double>(ev, "eps_v"));
      },
      py::arg("eps1"), py::arg("eps_v"), "DilatancyFit over (K,) samples (K >= 3).");
  py::class_<an::RoweCheck>(m, "RoweCheck", "Rowe's stress-dilatancy relation in plane strain.")
      .def_readonly("stress_ratio", &an::RoweCheck::stress_ratio, "R = sigma1 / sigma3")
      .def_readonly("dilatancy_ratio", &an::RoweCheck::dilatancy_ratio, "D = 1 - k")
      .def_readonly("k_ratio", &an::RoweCheck::k_ratio, "K = R / D")
      .def_readonly("phi_mobilised", &an::RoweCheck::phi_mobilised, "(rad)")
      .def_readonly("psi", &an::RoweCheck::psi, "(rad)")
      .def_readonly("phi_f", &an::RoweCheck::phi_f, "Rowe's friction angle (rad)")
      .def_readonly("above_phi_mu", &an::RoweCheck::above_phi_mu, "phi_f >= phi_mu");
  m.def("rowe_check", &an::rowe_check, py::arg("sigma1"), py::arg("sigma3"), py::arg("slope"), py::arg("phi_mu"),
        "RoweCheck (stresses in Pa, phi_mu in rad).");
  m.def("rowe_stress_ratio", &an::rowe_stress_ratio, py::arg("phi_f"), py::arg("slope"),
        "R = tan^2(pi/4 + phi_f/2) (1 - k).");

  // Force balance -------------------------------------------------------------------------
  py::enum_<an::ForceBalanceMode>(m, "ForceBalanceMode")
      .value("loading", an::ForceBalanceMode::loading)
      .value("unloading", an::ForceBalanceMode::unloading);
  m.def("contact_force", &an::contact_force, py::arg("p1"), py::arg("alpha"), py::arg("phi"), py::arg("mode"),
        "Contact force between particles 1 and 3 at the onset of slip (N/m); angles in rad.");
  m.def("critical_load_ratio", &an::critical_load_ratio, py::arg("alpha"), py::arg("phi"), py::arg("mode"),
        "loading: P1/P3 = cot(alpha - phi); unloading: P3/P1 = tan(alpha + phi) (+inf when locked).");
  m.def("loading_packing_angle", &an::loading_packing_angle, py::arg("p1_over_p3"), py::arg("phi"),
        "alpha = phi + atan(P3/P1) (rad).");
  py::class_<an::ForceBalanceRow>(m, "ForceBalanceRow", "One row of the comparison with the paper.")
      .def_property_readonly("label", [](const an::ForceBalanceRow& r) { return std::string(r.label); })
      .def_readonly("mode", &an::ForceBalanceRow::mode)
      .def_readonly("alpha", &an::ForceBalanceRow::alpha, "(rad)")
      .def_readonly("phi", &an::ForceBalanceRow::phi, "(rad)")
      .def_readonly("paper_value", &an::ForceBalanceRow::paper_value)
      .def_readonly("value", &an::ForceBalanceRow::value)
      .def_property_readonly("closed_form", [](const an::ForceBalanceRow& r) { return std::string(r.closed_form); });
  m.def("paper_force_balance_table", &an::paper_force_balance_table,
        "The paper's four numbers with phi = 15 deg, then the same states with phi = 25 deg.");

  // Run reader ----------------------------------------------------------------------------
  py::class_<an::Frame>(m, "Frame", "One saved frame (frames/frame_NNNNNN.json).")
      .def_readonly("step", &an::Frame::step)
      .def_readonly("eps1", &an::Frame::eps1, "(-)")
      .def_readonly("q", &an::Frame::q, "(Pa)")
      .def_readonly("sigma1", &an::Frame::sigma1, "(Pa)")
      .def_readonly("sigma3", &an::Frame::sigma3, "(Pa)")
      .def_readonly("snapshot", &an::Frame::snapshot, "the Snapshot (owned by the frame)")
      .def_property_readonly(
          "stress",
          [](const py::object& s) {
            const auto& v = self_as<an::Frame>(s).stress;
            return view<double>(s, v.data(), {static_cast<py::ssize_t>(v.size() / 3), 3}, {3 * kD, kD});
          },
          "(N, 3) sigma_x, sigma_y, tau_xy (Pa, tension +)");
  m.def("read_frame", &an::read_frame, py::arg("path"), "Reads a frame file; ValueError naming the field that is wrong.");
  m.def("list_frames", &an::list_frames, py::arg("run_dir"), "Paths of a run's frames in step order.");
  m.def(
      "read_history",
      [](const std::string& path) {
        const an::History h = an::read_history(path);
        py::dict d;
        for (size_t k = 0; k < h.names.size(); ++k) d[py::str(h.names[k])] = copy1(h.columns[k]);
        return d;
      },
      py::arg("path"), "history.csv as a dict of float arrays by column name (the C++ reader).");
}

}  // namespace dda_py
