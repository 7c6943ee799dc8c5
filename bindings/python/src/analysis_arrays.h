// SPDX-License-Identifier: MIT
// The numpy side of dda._core.analysis, shared by its two binding files: arrays in (with the
// offending argument and shape named), read-only views out whose numpy base is the owning
// object, and the Snapshot built from numpy arrays.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "bindings.h"
#include "dda/analysis/analysis.h"

namespace dda_py::analysis_arrays {

namespace an = dda::analysis;

constexpr py::ssize_t kD = sizeof(double);

// --- numpy in ------------------------------------------------------------------------------

inline std::string shape_of(const py::array& a) {
  std::ostringstream msg;
  msg << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) msg << (k ? ", " : "") << a.shape(k);
  msg << (a.ndim() == 1 ? ",)" : ")");
  return msg.str();
}

// #N by 2 points from an (N, 2) array_like, flattened x0, y0, x1, y1, ...
inline std::vector<double> flat_points(const py::handle& obj, const std::string& what) {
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
inline py::array vec2(const py::handle& self, const std::vector<double>& v) {
  return view<double>(self, v.data(), {static_cast<py::ssize_t>(v.size() / 2), 2}, {2 * kD, kD});
}
// std::vector<char> flags as a bool view (both one byte, values 0 / 1).
inline py::array bool_view(const py::handle& self, const std::vector<char>& v) {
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
// A flat x0, y0, x1, y1 vector as an (N, 2) array of its own.
inline py::array copy2(const std::vector<double>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size() / 2), py::ssize_t{2}});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}


template <class T>
const T& self_as(const py::object& self) {
  return self.cast<const T&>();
}

// --- Snapshot from arrays ------------------------------------------------------------------

inline std::vector<an::Contact> to_contacts(const py::handle& obj) {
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

inline an::Box to_box(const py::handle& obj, const std::vector<double>& xy) {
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
inline std::vector<double> polygon_centroids(const an::Snapshot& s) {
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

// The contacts argument of Snapshot and regular_polygon_snapshot, as the stubs name it.
using OptionalContacts = Typed<"collections.abc.Mapping[str, numpy.typing.ArrayLike] | None">;

inline an::Snapshot make_snapshot(const ArrayLike& xy, const ArrayLike& vertex_begin, const OptionalArrayLike& centroid,
                           const OptionalArrayLike& rotation_rad, const OptionalArrayLike& box, const OptionalContacts& contacts, bool check,
                           int wall_count = 4) {
  an::Snapshot s;
  s.wall_count = wall_count;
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
  s.rotation_rad = rotation_rad.is_none() ? std::vector<double>(n, 0.0) : vector_1d<double>(rotation_rad, "rotation_rad");
  s.box = to_box(box, s.xy);
  s.contacts = to_contacts(contacts);
  if (check) an::validate(s);
  return s;
}

inline py::dict contact_views(const py::object& self, const std::vector<an::Contact>& c) {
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

inline constexpr const char* kSnapshotDoc =
    "A plain snapshot of a granular state: the one input of every analysis function.\n\n"
    "Snapshot(xy, vertex_begin, centroid=None, rotation_rad=None, box=None, contacts=None, validate=True)\n"
    "  xy: (V, 2) vertex coordinates (m), counter-clockwise per particle\n"
    "  vertex_begin: (N+1,) offsets: particle i owns rows vertex_begin[i]:vertex_begin[i+1] of xy\n"
    "  centroid: (N, 2) centroids (m); None: the polygons' area centroids\n"
    "  rotation_rad: (N,) cumulative rotation (rad, CCW +); None: zeros\n"
    "  box: (xmin, xmax, ymin, ymax), the plates' inner faces (m); None: the vertices' bounding box\n"
    "  contacts: dict of (M,) / (M, 2) arrays a, b (particle index; walls -1 bottom, -2 top, -3 left,\n"
    "    -4 right), point (m), normal (unit, from b to a; default (0, 1)), normal_force (N/m,\n"
    "    compression +), shear_force (N/m), state (0 open, 1 sliding, 2 locked; default 0)\n"
    "  validate: check it (ValueError naming the array, particle or contact)\n"
    "The snapshot is immutable; its arrays are read-only views of its own memory.";

}  // namespace dda_py::analysis_arrays
