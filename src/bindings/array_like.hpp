#pragma once
// ArrayLike: the parameter type of every array argument. It accepts any Python object (the
// conversion and its error message are ours: common.hpp's to_vector / as_double_array name the
// argument and the expected shape), and it gives the signatures and the generated stubs the type
// numpy.typing.ArrayLike instead of typing.Any.
#include <pybind11/pybind11.h>

namespace qcb {

namespace detail {
inline bool accept_any(PyObject*) noexcept { return true; }
}  // namespace detail

class ArrayLike : public pybind11::object {
 public:
  PYBIND11_OBJECT_DEFAULT(ArrayLike, pybind11::object, detail::accept_any)
};

}  // namespace qcb

namespace pybind11::detail {
template <>
struct handle_type_name<qcb::ArrayLike> {
  static constexpr auto name = const_name("numpy.typing.ArrayLike");
};
}  // namespace pybind11::detail
