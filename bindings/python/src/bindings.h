// SPDX-License-Identifier: MIT
// Shared by the translation units of the extension dda._core: includes, the opaque
// scene lists (bound in scene.cpp as sequences that hand out copies of their items) and the
// numpy helpers. The bindings own no physics: every call goes straight to dda::dda.
#pragma once
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl_bind.h>
#include <pybind11/typing.h>

#include <string>
#include <vector>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

namespace py = pybind11;

// Scene lists are bound as Python sequences (py::bind_vector, items returned as copies).
PYBIND11_MAKE_OPAQUE(std::vector<dda::Material>)
PYBIND11_MAKE_OPAQUE(std::vector<dda::BlockSpec>)
PYBIND11_MAKE_OPAQUE(std::vector<dda::JointRule>)
PYBIND11_MAKE_OPAQUE(std::vector<dda::PointLoad>)
PYBIND11_MAKE_OPAQUE(std::vector<dda::AnchoredPoint>)

namespace dda_py {

// A Python object taken and returned as it is (no conversion), whose signature (and so the
// generated stubs, scripts/stubs.py) names it `Type`: for the arguments the bindings convert
// themselves, e.g. an array_like read by to_vertices, or a number checked against the settings table.
template <py::typing::StringLiteral Type>
class Typed : public py::object {
  PYBIND11_OBJECT_DEFAULT(Typed, object, PyObject_Type)
  using object::object;
};
using ArrayLike = Typed<"numpy.typing.ArrayLike">;
using OptionalArrayLike = Typed<"numpy.typing.ArrayLike | None">;

// __copy__ / __deepcopy__ for a bound value type T.
template <class T, class Cls>
void add_copy(Cls& c) {
  c.def("__copy__", [](const T& x) { return T(x); });
  c.def("__deepcopy__", [](const T& x, const py::dict&) { return T(x); }, py::arg("memo"));
}

// Sets attributes of a freshly made object from keyword arguments (TypeError on an unknown
// name): the constructor of the structs with many fields (Settings, BlockSpec, configs).
template <class T>
T from_kwargs(T value, const py::kwargs& kw, const char* type_name) {
  py::object obj = py::cast(std::move(value));
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    if (key.rfind("_", 0) == 0 || !py::hasattr(obj, key.c_str()))
      throw py::type_error(std::string(type_name) + "() got an unexpected keyword argument '" + key + "'");
    obj.attr(key.c_str()) = item.second;
  }
  return obj.cast<T>();
}

// A C-contiguous float64 array of shape (N, 2), converted from any array_like.
using Float2D = py::array_t<double, py::array::c_style | py::array::forcecast>;

// #V by 2 vertex coordinates from an (N, 2) array_like; ValueError on another shape.
std::vector<dda::Vec2> to_vertices(const py::handle& obj, const char* what = "vertices");
// A new (N, 2) float64 array holding `v` (a copy, owned by the array).
py::array from_vertices(const std::vector<dda::Vec2>& v);

// Clears the WRITEABLE flag of a numpy array (in place) and returns it.
py::array make_read_only(py::array a);

// A read-only copy of a fixed-size Eigen vector (so that `settings.gravity[1] = 0` raises
// instead of silently changing a temporary).
template <class Vec>
py::array vec_copy(const Vec& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < a.size(); ++k) m(k) = v[k];
  return make_read_only(a);
}

// A read-only view of memory owned by `owner` (a Python object that keeps it alive): no
// copy; numpy's `base` is `owner`, `flags.owndata` is False, `flags.writeable` is False.
template <class T>
py::array view(const py::handle& owner, const T* data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides_bytes) {
  static const T dummy{};  // an empty std::vector may give nullptr; numpy would then allocate
  const T* p = data ? data : &dummy;
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides_bytes), p, owner);
  return make_read_only(a);
}

void init_scene(py::module_& m);
void init_world(py::module_& m);
void init_biaxial(py::module_& m);
void init_biaxial_summary(py::module_& m);  // called by init_biaxial
void init_io(py::module_& m);  // scene files and checkpoints
#ifdef DDA_HAVE_ANALYSIS
void init_analysis_fields(py::module_& m);  // called by init_analysis
void init_analysis(py::module_& m);  // the submodule dda._core.analysis
void init_cli(py::module_& m);  // the dda command line's subcommands (python -m dda)
#endif

}  // namespace dda_py

namespace pybind11::detail {
template <typing::StringLiteral Type>
struct handle_type_name<dda_py::Typed<Type>> {
  static constexpr auto name = const_name(Type.name);
};
}  // namespace pybind11::detail
