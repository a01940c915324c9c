#pragma once
// The Python API every model shares, written once as templates: each bind_<area>.cpp calls
// def_model_api on its class and def_model_functions once per model type.
#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/integrate/fixed_step.hpp>
#include <quadcopter/models/concept.hpp>

#include <cstddef>
#include <string>

#include "bind_params.hpp"
#include "common.hpp"

namespace qcb {

/// derivative, params, linearize, ... on the model's class.
template <bool kParamsConstructor = true, class Model>
void def_model_api(py::class_<Model>& c) {
  using MState = typename Model::State;
  if constexpr (kParamsConstructor) {
    c.def(py::init<const Params&>(), py::arg("params") = Params{});
    // A model is its parameters: it pickles as them (for process pools and Dask workers).
    c.def(py::pickle([](const Model& self) { return py::make_tuple(Params(self.params())); },
                     [](const py::tuple& t) {
                       if (t.size() != 1) throw py::value_error("bad pickle state of a model (expected (params,))");
                       return Model(t[0].cast<Params>());
                     }));
  }
  c.def_property_readonly(
          "params", [](const Model& self) { return frozen_params(self.params()); },
          "The model's parameters, read-only (FrozenParams): a model's parameters cannot change after "
          "construction; build a new model from ``params.replace(...)``.")
      .def_property_readonly_static("n_states", [](const py::object&) { return Model::kStates; })
      .def_property_readonly_static("n_inputs", [](const py::object&) { return Model::kInputs; })
      .def_property_readonly_static(
          "STATE_NAMES",
          [](const py::object&) {
            py::list names;
            for (int i = 0; i < Model::kStates; ++i) {
              if constexpr (quadcopter::has_state_names_v<Model>) names.append(Model::kStateNames[static_cast<std::size_t>(i)]);
              else names.append("x[" + std::to_string(i) + "]");
            }
            return py::tuple(names);
          },
          "The name of every state component, in order (the columns of a Trajectory of this model).")
      .def(
          "derivative",
          [](const Model& self, const ArrayLike& x, const ArrayLike& omega) {
            return MState(self.derivative(to_state<Model>(x, "x", &self), to_model_input(omega, self)));
          },
          py::arg("x"), py::arg("omega"), R"doc(
State derivative ``x_dot = f(x, omega)``.

Parameters
----------
x : array_like, shape (n_states,)
    State (see the class docstring and ``STATE_NAMES``).
omega : array_like, shape (4,)
    Rotor speeds [rad/s], each within [0, params.omega_max].

Returns
-------
numpy.ndarray, shape (n_states,)

Raises
------
ValueError
    On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
    angles) or a quaternion that is not of unit norm.
)doc")
      .def(
          "linearize",
          [](const Model& self, const ArrayLike& x, const ArrayLike& omega, bool squared_inputs) {
            const MState xs = to_state<Model>(x, "x", &self);
            const Input w = to_model_input(omega, self);
            const auto lin = squared_inputs ? quadcopter::linearize_squared_inputs(self, xs, w)
                                            : quadcopter::linearize(self, xs, w);
            return py::make_tuple(lin.A, lin.B);
          },
          py::arg("x"), py::arg("omega"), py::arg("squared_inputs") = false, R"doc(
Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.

Parameters
----------
x : array_like, shape (n_states,)
omega : array_like, shape (4,)
    Rotor speeds [rad/s].
squared_inputs : bool
    If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
    every rotor speed must then be > 0.

Returns
-------
A : numpy.ndarray, shape (n_states, n_states)
    df/dx.
B : numpy.ndarray, shape (n_states, 4)
    df/domega (or df/du).
)doc")
      .def("hover_input", [](const Model& self) { return Input(self.hover_input()); },
           "Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].")
      .def("__repr__", [](const Model& self) {
        return std::string(py::str(py::type::of(py::cast(self)).attr("__name__"))) + "(" +
               std::string(py::repr(py::cast(self.params()))) + ")";
      });
}

/// rk4_step / euler_step overloads for one model type.
template <class Model>
void def_model_functions(py::module_& m) {
  using MState = typename Model::State;
  m.def(
      "rk4_step",
      [](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h) {
        return MState(quadcopter::rk4_step(model, to_state<Model>(x, "x", &model), to_model_input(omega, model),
                                           to_positive(h, "h")));
      },
      py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), R"doc(
One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
it does not project a quaternion state back onto |q| = 1 (``simulate`` does).

Returns
-------
numpy.ndarray, shape (n_states,)
)doc");
  m.def(
      "euler_step",
      [](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h) {
        return MState(quadcopter::euler_step(model, to_state<Model>(x, "x", &model), to_model_input(omega, model),
                                             to_positive(h, "h")));
      },
      py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"),
      "One forward-Euler step of size ``h`` [s] with rotor speeds held constant.");
}

}  // namespace qcb
