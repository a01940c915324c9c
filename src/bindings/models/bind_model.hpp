#pragma once
// The Python API every model shares, written once as templates: each bind_<area>.cpp calls
// def_model_api on its class and def_model_functions once per model type.
#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/integrate/fixed_step.hpp>
#include <quadcopter/models/concept.hpp>

#include <cstddef>
#include <string>

#include "bind_params.hpp"
#include "bound_models.hpp"
#include "common.hpp"

namespace qcb {

/// derivative and linearize: (x, omega) of a time-invariant model, (t, x, omega) and a keyword t
/// of a time-varying one (WithWind).
/// The end of every derivative docstring.
inline constexpr const char* kDerivativeReturns = R"doc(
Returns
-------
numpy.ndarray, shape (n_states,)

Raises
------
ValueError
    On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
    angles) or a quaternion that is not of unit norm.
)doc";

template <class Model>
void def_derivative_and_linearize(py::class_<Model>& c) {
  using MState = typename Model::State;
  constexpr bool kTimed = quadcopter::is_time_varying_v<Model>;
  if constexpr (kTimed) {
    c.def(
        "derivative",
        [](const Model& self, double t, const ArrayLike& x, const ArrayLike& omega) {
          return MState(model_rhs(self, to_finite(t, "t"), to_state<Model>(x, "x", &self), to_model_input(omega, self)));
        },
        py::arg("t"), py::arg("x"), py::arg("omega"), (R"doc(
State derivative ``x_dot = f(t, x, omega)`` in the wind of time ``t`` [s].

Parameters
----------
t : float
    Time [s] (the wind's argument).
x : array_like, shape (n_states,)
    State (see the class docstring and ``STATE_NAMES``).
omega : array_like, shape (4,)
    Rotor speeds [rad/s] (commanded speeds for a model with motors).
)doc" + std::string(kDerivativeReturns)).c_str());
  } else {
    c.def(
        "derivative",
        [](const Model& self, const ArrayLike& x, const ArrayLike& omega) {
          return MState(model_rhs(self, 0.0, to_state<Model>(x, "x", &self), to_model_input(omega, self)));
        },
        py::arg("x"), py::arg("omega"), (R"doc(
State derivative ``x_dot = f(x, omega)``.

Parameters
----------
x : array_like, shape (n_states,)
    State (see the class docstring and ``STATE_NAMES``).
omega : array_like, shape (4,)
    Rotor speeds [rad/s], each within [0, params.omega_max].
)doc" + std::string(kDerivativeReturns)).c_str());
  }
  auto lin = [](const Model& self, const ArrayLike& x, const ArrayLike& omega, bool squared_inputs, double t) {
    const MState xs = to_state<Model>(x, "x", &self);
    const Input w = to_model_input(omega, self);
    to_finite(t, "t");
    const auto l = squared_inputs ? quadcopter::linearize_squared_inputs(self, xs, w, t) : quadcopter::linearize(self, xs, w, t);
    return py::make_tuple(l.A, l.B);
  };
  const char* lin_doc = R"doc(
Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.

Parameters
----------
x : array_like, shape (n_states,)
omega : array_like, shape (4,)
    Rotor speeds [rad/s].
squared_inputs : bool
    If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
    every rotor speed must then be > 0.
t : float
    Time [s], keyword, models in a time-varying wind only: the wind of that instant.

Returns
-------
A : numpy.ndarray, shape (n_states, n_states)
    df/dx.
B : numpy.ndarray, shape (n_states, 4)
    df/domega (or df/du).
)doc";
  if constexpr (kTimed) {
    c.def("linearize", lin, py::arg("x"), py::arg("omega"), py::arg("squared_inputs") = false, py::kw_only(),
          py::arg("t") = 0.0, lin_doc);
  } else {
    c.def(
        "linearize",
        [lin](const Model& self, const ArrayLike& x, const ArrayLike& omega, bool squared_inputs) {
          return lin(self, x, omega, squared_inputs, 0.0);
        },
        py::arg("x"), py::arg("omega"), py::arg("squared_inputs") = false, lin_doc);
  }
}

/// Model(params, *, motors=False, wind=None) for a model that has neither: the keywords of
/// NewtonEuler's constructor accepted at their defaults, and otherwise a ValueError that says where
/// motors and wind are (instead of pybind11's list of overloads).
template <class Model>
void def_no_extras(py::class_<Model>& c, const std::string& name, const std::string& hint) {
  c.def(py::init([name, hint](const Params& p, bool motors, const py::object& wind) {
          if (motors || !wind.is_none())
            throw py::value_error(name + " has no " + (motors ? "motors" : "wind") +
                                  ": they are NewtonEuler's and NewtonEulerQuaternion's (" + hint + ")");
          return Model(p);
        }),
        py::arg("params") = Params{}, py::kw_only(), py::arg("motors") = false, py::arg("wind") = py::none());
}

/// derivative, params, linearize, ... on the model's class.
template <bool kParamsConstructor = true, class Model>
void def_model_api(py::class_<Model>& c) {
  if constexpr (kParamsConstructor) {
    c.def(py::init<const Params&>(), py::arg("params") = Params{});
    // A model is its parameters: it pickles as them (for process pools and Dask workers).
    c.def(py::pickle([](const Model& self) { return py::make_tuple(Params(self.params())); },
                     [](const py::tuple& t) {
                       return Model(pickle_state(t, 1, "model")[0].cast<Params>());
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
          "The name of every state component, in order (the columns of a Trajectory of this model).");
  def_derivative_and_linearize(c);
  c.def("hover_input", [](const Model& self) { return Input(self.hover_input()); },
           "The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command "
           "map, params.motor_gain > 0: their normalised command).")
      .def("__repr__", [](const Model& self) {
        return std::string(py::str(py::type::of(py::cast(self)).attr("__name__"))) + "(" +
               std::string(py::repr(py::cast(self.params()))) + ")";
      });
}

/// rk4_step / euler_step overloads for one model type (with the start time t of the step, a
/// keyword, for a time-varying model).
template <class Model>
void def_model_functions(py::module_& m) {
  using MState = typename Model::State;
  auto rk4 = [](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h, double t) {
    return MState(quadcopter::rk4_step(ErasedModelOf<Model>(model), to_finite(t, "t"), to_state<Model>(x, "x", &model),
                                       to_model_input(omega, model), to_positive(h, "h")));
  };
  auto euler = [](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h, double t) {
    return MState(quadcopter::euler_step(ErasedModelOf<Model>(model), to_finite(t, "t"), to_state<Model>(x, "x", &model),
                                         to_model_input(omega, model), to_positive(h, "h")));
  };
  const char* rk4_doc = R"doc(
One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
time-varying wind takes the step's start time ``t`` [s] (keyword).

Returns
-------
numpy.ndarray, shape (n_states,)
)doc";
  const char* euler_doc = "One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], "
                          "keyword, for a model in a time-varying wind).";
  if constexpr (quadcopter::is_time_varying_v<Model>) {
    m.def("rk4_step", rk4, py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), py::kw_only(),
          py::arg("t") = 0.0, rk4_doc);
    m.def("euler_step", euler, py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), py::kw_only(),
          py::arg("t") = 0.0, euler_doc);
  } else {
    m.def(
        "rk4_step",
        [rk4](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h) { return rk4(model, x, omega, h, 0.0); },
        py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), rk4_doc);
    m.def(
        "euler_step",
        [euler](const Model& model, const ArrayLike& x, const ArrayLike& omega, double h) {
          return euler(model, x, omega, h, 0.0);
        },
        py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), euler_doc);
  }
}

}  // namespace qcb
