// The models flown through a time-varying wind (models/with_wind.hpp): one class per WithWind entry of
// the model registry (bound_models.hpp), e.g. NewtonEulerWithWind, which `Root(params, wind=...)` builds.
#include <string>

#include <quadcopter/disturbance/wind.hpp>
#include <quadcopter/models/with_wind.hpp>

#include "bound_models.hpp"
#include "common.hpp"
#include "models/bind_model.hpp"

namespace qcb {

namespace qw = quadcopter::wind;

namespace {

/// The class `name`: the model Base flown through a wind (WithWind<Base, wind::Sum>).
template <class Base>
void def_with_wind(py::module_& m, const char* name, const std::string& base_name) {
  using Windy = quadcopter::WithWind<Base, qw::Sum>;
  const std::string doc = base_name + R"doc( flown through a time-varying wind (models/with_wind.hpp, docs/wind.md).

The state and the input are )doc" + base_name + R"doc('s; the derivative depends on the time,
``x_dot = f(t, x, omega)``: the drag (and the aerodynamics, when on) act on the airspeed
``v_W - (params' wind + wind.velocity(t))``. ``)doc" + base_name + R"doc((params, wind=w)`` builds one.
Every integrator of ``simulate`` runs it; its Jacobians are exact at the wind of each instant.

Parameters
----------
params : Params, optional
    Physical parameters (their constant wind ``wind_x, wind_y, wind_z`` adds to ``wind``).
wind : wind.Constant, wind.Gust, wind.Dryden or wind.Sum
    The wind [m/s], world frame, as a function of time (shared, not copied: a Dryden grid is one).
)doc";
  py::class_<Windy> c(m, name, doc.c_str());
  c.def(py::init([](const Params& p, const py::object& wind) { return Windy(Base(p), wind_sum_of(wind)); }),
        py::arg("params") = Params{}, py::kw_only(), py::arg("wind"));
  // As its parameters and its wind (for process pools and Dask workers, as the other models).
  c.def(py::pickle([](const Windy& self) { return py::make_tuple(Params(self.params()), self.wind()); },
                   [](const py::tuple& t) {
                     pickle_state(t, 2, "model flown through a wind");
                     return Windy(Base(t[0].cast<Params>()), t[1].cast<qw::Sum>());
                   }));
  def_model_api<false>(c);
  c.def_property_readonly("wind", [](const Windy& self) { return self.wind(); },
                          "The time-varying wind (a wind.Sum of the parts given).")
      .def_property_readonly("base", [](const Windy& self) { return self.base(); },
                             "The same model without the time-varying wind.")
      .def(
          "wind_at", [](const Windy& self, double t) { return Eigen::Vector3d(self.wind_at(to_finite(t, "t"))); },
          py::arg("t"), "The wind the model flies in at time t [s]: params' constant wind + wind.velocity(t) [m/s].")
      .def(
          "hover_state",
          [](const Windy& self, const ArrayLike& position, double psi) {
            return typename Windy::State(self.hover_state(to_vector<3>(position, "position"), to_finite(psi, "psi")));
          },
          py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("psi") = 0.0,
          "The base model's hover state at ``position`` with yaw ``psi`` (level, at rest; in a wind no equilibrium).");
}

}  // namespace

void bind_wind_models(py::module_& m) {
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kWind) {
      using Inner = typename Layers<typename B::Model>::Inner;
      def_with_wind<Inner>(m, B::kName, py::str(py::type::of<Inner>().attr("__name__")));
    }
  });
}

}  // namespace qcb
