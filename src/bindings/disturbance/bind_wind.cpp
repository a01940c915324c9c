// Wind models (include/quadcopter/disturbance/wind.hpp): quadcopter._core.WindConstant, WindGust,
// WindDryden, WindSum, which python/quadcopter/wind.py names Constant, Gust, Dryden, Sum (classes at
// the module's top level: a submodule would need a stub package instead of _core.pyi). Every class
// has velocity(t): (3,) for a scalar t, (n, 3) for an array of n times. The models flown through one
// are bound in models/bind_with_wind.cpp.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <quadcopter/disturbance/wind.hpp>

#include "common.hpp"

namespace qcb {
namespace {

namespace qw = quadcopter::wind;

/// velocity(t) of any wind: (3,) for a number, (n, 3) for a 1-D array of times [s].
template <class W>
py::object velocity_of(const W& w, const py::handle& t_obj) {
  const DoubleArray t = as_double_array(t_obj, "t");  // numbers and NumPy scalars are 0-d
  if (t.ndim() > 1) throw py::value_error("t must be a number or a 1-D array of times [s], got shape " + shape_of(t));
  require_finite(t.data(), t.size(), "t");
  if (t.ndim() == 0) return py::cast(Eigen::Vector3d(w.velocity(t.data()[0])));
  py::array_t<double> out({t.shape(0), py::ssize_t(3)});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < t.shape(0); ++i) {
      const Vec3 v = w.velocity(t.data()[i]);
      o[3 * i] = v[0], o[3 * i + 1] = v[1], o[3 * i + 2] = v[2];
    }
  }
  return out;
}

template <class F>
auto checked(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

qw::Sum::Part part_of(const py::handle& obj) {
  if (py::isinstance<qw::Constant>(obj)) return obj.cast<qw::Constant>();
  if (py::isinstance<qw::Gust>(obj)) return obj.cast<qw::Gust>();
  if (py::isinstance<qw::Dryden>(obj)) return obj.cast<qw::Dryden>();
  throw py::type_error("a wind sum holds wind.Constant, wind.Gust, wind.Dryden or wind.Sum objects, got " +
                       std::string(py::str(py::type::of(obj))));
}

qw::Sum sum_of(const py::iterable& items) {
  qw::Sum s;
  for (const py::handle& item : items) {
    if (py::isinstance<qw::Sum>(item)) {
      for (const auto& p : item.cast<const qw::Sum&>().parts()) s.add(p);
    } else {
      s.add(part_of(item));
    }
  }
  return s;
}

/// The parts of a Sum as Python wind objects.
py::list parts_of(const qw::Sum& s) {
  py::list out;
  for (const auto& part : s.parts()) out.append(std::visit([](const auto& w) { return py::cast(w); }, part));
  return out;
}

template <class C>
void add_common(C& cls) {
  cls.def(
      "velocity", [](const typename C::type& w, const py::object& t) { return velocity_of(w, t); }, py::arg("t"),
      "Wind velocity [m/s], world frame, at time t [s]: (3,) for a number, (n, 3) for an array of n times.");
  cls.def("__add__", [](const typename C::type& a, const py::object& b) {
    py::list items;
    items.append(py::cast(a));
    items.append(b);
    return sum_of(items);
  });
}

}  // namespace

void bind_wind(py::module_& m) {
  // WindSum first: every wind's __add__ returns one (so the signatures name it).
  py::class_<qw::Sum> sum(m, "WindSum", "A sum of winds (also made by ``a + b``); itself a wind.");
  py::class_<qw::Constant> constant(m, "WindConstant", "A constant wind v [m/s], world frame.");
  constant.def(py::init([](const py::object& v) { return checked([&] { return qw::Constant(to_vector<3>(v, "v")); }); }),
               py::arg("v"))
      .def_property_readonly("v", [](const qw::Constant& c) { return Eigen::Vector3d(c.v_W); })
      // Every wind pickles as its settings (a Dryden realisation is rebuilt from its seed, the same bits).
      .def(py::pickle([](const qw::Constant& c) { return py::make_tuple(Eigen::Vector3d(c.v_W)); },
                      [](const py::tuple& t) {
                        return qw::Constant(pickle_state(t, 1, "wind.Constant")[0].cast<Eigen::Vector3d>());
                      }))
      .def("__repr__", [](const qw::Constant& c) {
        std::ostringstream os;
        os << "wind.Constant(v=(" << c.v_W[0] << ", " << c.v_W[1] << ", " << c.v_W[2] << "))";
        return os.str();
      });
  add_common(constant);

  py::class_<qw::Gust> gust(m, "WindGust", R"doc(
The discrete "1 - cosine" gust of MIL-F-8785C, per world axis.

0 before ``start``, ``amplitude / 2 (1 - cos(pi (t - start) / rise))`` while it rises, then ``amplitude``
(the standard's gust length d_m flown at airspeed V gives ``rise = d_m / V``). With ``hold >= 0`` it
stays at its peak for ``hold`` seconds and returns along the mirrored cosine (a passing gust).

Parameters
----------
amplitude : array_like (3,)
    Peak wind [m/s], world frame.
start : float
    Onset [s].
rise : float
    Rise time [s], > 0.
hold : float, optional
    Seconds at the peak before the return; negative (default): the gust stays.
)doc");
  gust.def(py::init([](const py::object& a, double start, double rise, double hold) {
             return checked([&] { return qw::Gust(to_vector<3>(a, "amplitude"), start, rise, hold); });
           }),
           py::arg("amplitude"), py::arg("start"), py::arg("rise"), py::arg("hold") = -1.0)
      .def_property_readonly("amplitude", [](const qw::Gust& g) { return Eigen::Vector3d(g.amplitude); })
      .def_readonly("start", &qw::Gust::start)
      .def_readonly("rise", &qw::Gust::rise)
      .def_readonly("hold", &qw::Gust::hold)
      .def(py::pickle(
          [](const qw::Gust& g) { return py::make_tuple(Eigen::Vector3d(g.amplitude), g.start, g.rise, g.hold); },
          [](const py::tuple& t) {
            pickle_state(t, 4, "wind.Gust");
            return checked([&] {
              return qw::Gust(t[0].cast<Eigen::Vector3d>(), t[1].cast<double>(), t[2].cast<double>(), t[3].cast<double>());
            });
          }));
  add_common(gust);

  py::class_<qw::Dryden> dryden(m, "WindDryden", R"doc(
Dryden turbulence (MIL-F-8785C spectra), one seeded realisation: u, v, w along x_W, y_W, z_W.

Spectral synthesis on a periodic grid (include/quadcopter/disturbance/wind.hpp, docs/wind.md): the
sum over omega_k = 2 pi k / period of sqrt(2 Phi(omega_k) d_omega) cos(omega_k t + phi_k), phases
from ``seed``, sampled every ``dt`` and interpolated linearly; it repeats after ``period``.

Parameters
----------
sigma : array_like (3,)
    Intensities sigma_u, sigma_v, sigma_w [m/s], >= 0.
scale : array_like (3,)
    Scale lengths L_u, L_v, L_w [m], > 0 (MIL-F-8785C's; MIL-HDBK-1797's lateral and vertical
    lengths are half of these for the same spectrum).
airspeed : float
    V [m/s], > 0: the speed at which the frozen turbulence is flown through (Omega = omega / V).
seed : int
    Same seed, same realisation (on every platform).
period : float
    Length of the realisation [s] (default 1024); choose it longer than the flight.
dt : float
    Grid step [s] (default 0.01); period / dt must be an even whole number.
offset : float
    Read the realisation this much later [s] (default 0): velocity(t) is the realisation at
    t + offset. ``shifted`` and ``fleet`` give such copies without building the grid again.
)doc");
  dryden
      .def(py::init([](const py::object& sigma, const py::object& scale, double airspeed, std::uint64_t seed,
                       double period, double dt, double offset) {
             qw::Dryden::Spec s;
             s.sigma = to_vector<3>(sigma, "sigma");
             s.scale = to_vector<3>(scale, "scale");
             s.airspeed = airspeed, s.seed = seed, s.period = period, s.dt = dt, s.offset = offset;
             return checked([&] {
               py::gil_scoped_release release;
               return qw::Dryden(s);
             });
           }),
           py::arg("sigma"), py::arg("scale"), py::arg("airspeed"), py::arg("seed") = 0, py::arg("period") = 1024.0,
           py::arg("dt") = 0.01, py::arg("offset") = 0.0)
      .def_property_readonly("sigma", [](const qw::Dryden& d) { return Eigen::Vector3d(d.spec().sigma); })
      .def_property_readonly("scale", [](const qw::Dryden& d) { return Eigen::Vector3d(d.spec().scale); })
      .def_property_readonly("airspeed", [](const qw::Dryden& d) { return d.spec().airspeed; })
      .def_property_readonly("seed", [](const qw::Dryden& d) { return d.spec().seed; })
      .def_property_readonly("period", [](const qw::Dryden& d) { return d.spec().period; })
      .def_property_readonly("dt", [](const qw::Dryden& d) { return d.spec().dt; })
      .def_property_readonly("offset", [](const qw::Dryden& d) { return d.spec().offset; })
      .def(
          "shifted", [](const qw::Dryden& d, double offset) { return checked([&] { return d.shifted(offset); }); },
          py::arg("offset"), R"doc(
The same realisation read ``offset`` [s] later than its start: a copy that shares this one's grid
(no FFT, no memory of its own).
)doc")
      .def(
          "fleet", [](const qw::Dryden& d, std::int64_t n) { return checked([&] { return d.fleet(n); }); },
          py::arg("n"), R"doc(
n drones in this realisation, drone i read at ``offset + i * period / n``: one shared grid for all.

Pass the list as ``rollout(..., wind=...)``: the batch then reads the grid directly on its lanes.
Two drones never read the same stretch while a flight is shorter than ``period / n``; at equal times
their winds correlate as the spectrum's autocorrelation at that lag (docs/wind.md, "Fleets").
1 <= n <= period / dt.

Returns
-------
list of Dryden
)doc")
      .def("shares_realisation", [](const qw::Dryden& a, const qw::Dryden& b) { return a.grid() == b.grid(); },
           py::arg("other"), "True when ``other`` reads the same grid (a copy, ``shifted`` or ``fleet``).")
      .def_property_readonly("realised_variance", [](const qw::Dryden& d) { return Eigen::Vector3d(d.realised_variance()); },
                             "sum Phi(omega_k) d_omega per axis [(m/s)^2]: sigma^2 less the spectrum off the grid.")
      .def(
          "psd",
          [](const qw::Dryden& d, const py::object& omega_obj) {
            const DoubleArray om = as_double_array(omega_obj, "omega");
            if (om.ndim() != 1) throw py::value_error("omega must be a 1-D array [rad/s], got shape " + shape_of(om));
            py::array_t<double> out({om.shape(0), py::ssize_t(3)});
            for (py::ssize_t i = 0; i < om.shape(0); ++i)
              for (int a = 0; a < 3; ++a) out.mutable_data()[3 * i + a] = d.psd(a, om.data()[i]);
            return out;
          },
          py::arg("omega"),
          "The analytic one-sided Dryden PSD (n, 3) [(m/s)^2/(rad/s)] of u, v, w at omega (n,) [rad/s].")
      .def(py::pickle(
          [](const qw::Dryden& d) {
            const auto& s = d.spec();
            return py::make_tuple(Eigen::Vector3d(s.sigma), Eigen::Vector3d(s.scale), s.airspeed, s.seed, s.period,
                                  s.dt, s.offset);
          },
          [](const py::tuple& t) {
            if (t.size() != 6) pickle_state(t, 7, "wind.Dryden");  // 6: pickled before offsets existed
            qw::Dryden::Spec s;
            s.sigma = t[0].cast<Eigen::Vector3d>(), s.scale = t[1].cast<Eigen::Vector3d>();
            s.airspeed = t[2].cast<double>(), s.seed = t[3].cast<std::uint64_t>();
            s.period = t[4].cast<double>(), s.dt = t[5].cast<double>();
            if (t.size() == 7) s.offset = t[6].cast<double>();
            return checked([&] {
              py::gil_scoped_release release;
              return qw::Dryden(s);
            });
          }));
  add_common(dryden);

  sum.def(py::init([](const py::iterable& parts) { return sum_of(parts); }), py::arg("parts"))
      .def("__len__", [](const qw::Sum& s) { return s.parts().size(); })
      .def_property_readonly("parts", &parts_of, "The winds summed, in order (copies).")
      .def(py::pickle([](const qw::Sum& s) { return py::make_tuple(parts_of(s)); },
                      [](const py::tuple& t) { return sum_of(pickle_state(t, 1, "wind.Sum")[0].cast<py::list>()); }));
  add_common(sum);
}

/// Any wind object (Constant, Gust, Dryden, Sum) as the Sum a model holds (common.hpp).
qw::Sum wind_sum_of(const py::handle& obj) {
  if (py::isinstance<qw::Sum>(obj)) return obj.cast<qw::Sum>();
  return qw::Sum({part_of(obj)});
}

std::vector<qw::Sum> wind_list_of(const py::object& obj, py::ssize_t n) {
  std::vector<qw::Sum> winds;
  if (obj.is_none()) return winds;
  if (!(py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj))) {
    try {
      winds.push_back(wind_sum_of(obj));
    } catch (const py::type_error& e) {
      throw py::type_error(std::string("wind must be a wind object or a list or tuple of N of them: ") + e.what());
    }
    return winds;
  }
  const py::sequence seq = obj;
  if (static_cast<py::ssize_t>(seq.size()) != n)
    throw py::value_error("wind: a sequence must hold one wind per drone, N = " + std::to_string(n) + ", got " +
                          std::to_string(seq.size()));
  winds.reserve(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i) {
    try {
      winds.push_back(wind_sum_of(seq[i]));
    } catch (const py::type_error& e) {
      throw py::type_error("wind[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return winds;
}

}  // namespace qcb
