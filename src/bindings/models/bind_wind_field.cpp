// The force field of Luukkonen's checkpoint flight (models/wind_field.hpp): WindField and the model
// that flies through it, NewtonEulerInWindField (a root of the model registry, bound_models.hpp).
#include <quadcopter/models/wind_field.hpp>

#include "bind_params.hpp"
#include "models/bind_model.hpp"

namespace qcb {

void bind_wind_field(py::module_& m) {
  py::class_<quadcopter::WindField>(m, "WindField", R"doc(
A seeded random horizontal force field F(x, y) [N] (mean plus four spatial modes): the unmodelled
forces of the checkpoint flight. Use ``WindField.random``; the same seed gives the same field.
)doc")
      .def_static("random", &quadcopter::WindField::random, py::arg("seed"), py::arg("mean_force"),
                  py::arg("gust_force"), py::arg("wavelength") = 4.0)
      .def("force", [](const quadcopter::WindField& w, double x, double y) { return Eigen::Vector2d(w.force(x, y)); },
           py::arg("x"), py::arg("y"), "Force (2,) [N] at (x, y), world frame.")
      .def(py::pickle(
          // The field itself (mean, then each mode's amplitude, direction, wavevector, phase): 26 floats.
          [](const quadcopter::WindField& w) {
            py::list v;
            v.append(w.mean[0]), v.append(w.mean[1]);
            for (std::size_t k = 0; k < quadcopter::WindField::kModes; ++k) {
              v.append(w.amplitude[k]);
              v.append(w.direction[k][0]), v.append(w.direction[k][1]);
              v.append(w.wavevector[k][0]), v.append(w.wavevector[k][1]);
              v.append(w.phase[k]);
            }
            return py::tuple(v);
          },
          [](const py::tuple& t) {
            constexpr std::size_t kSize = 2 + 6 * quadcopter::WindField::kModes;
            if (t.size() != kSize) throw py::value_error("WindField: bad pickle state (expected 26 floats)");
            std::size_t i = 0;
            auto next = [&] { return to_finite(t[i++].cast<double>(), "WindField state"); };
            quadcopter::WindField w;
            w.mean[0] = next(), w.mean[1] = next();
            for (std::size_t k = 0; k < quadcopter::WindField::kModes; ++k) {
              w.amplitude[k] = next();
              w.direction[k][0] = next(), w.direction[k][1] = next();
              w.wavevector[k][0] = next(), w.wavevector[k][1] = next();
              w.phase[k] = next();
            }
            return w;
          }));

  using Windy = quadcopter::NewtonEulerInWindField<double>;
  py::class_<Windy> wm(m, "NewtonEulerInWindField", "NewtonEuler with a WindField force on the translational dynamics.");
  wm.def(py::init<const Params&, const quadcopter::WindField&>(), py::arg("params"), py::arg("wind"))
      .def_property_readonly("wind", &Windy::wind)
      .def(py::pickle([](const Windy& w) { return py::make_tuple(Params(w.params()), w.wind()); },
                      [](const py::tuple& t) {
                        if (t.size() != 2) throw py::value_error("NewtonEulerInWindField: bad pickle state");
                        return Windy(t[0].cast<Params>(), t[1].cast<quadcopter::WindField>());
                      }));
  def_model_api<false>(wm);
}

}  // namespace qcb
