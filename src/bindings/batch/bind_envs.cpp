// The stepping of quadcopter.envs (include/quadcopter/batch/env.hpp): quadcopter._core._EnvStepper,
// used by python/quadcopter/envs/_core.py. The Python core owns the arrays (state, parameter
// table, counters, reference coefficients) and keeps them in the exact dtypes and shapes checked
// here, so a call copies nothing in; the kernel runs at the dispatched ISA level with the GIL released.
#include <cstdint>
#include <string>
#include <vector>

#include "batch_kernels.hpp"
#include "common.hpp"

namespace qcb {
namespace {

namespace qb = quadcopter::batch;

/// `obj` as a C-contiguous array of exactly T (no conversion: the kernel writes into some of them)
/// with the given shape (-1: any extent); ValueError naming it otherwise.
template <class T>
py::array_t<T, py::array::c_style> exact(const py::handle& obj, const char* name, std::vector<py::ssize_t> shape,
                                         bool writable = false) {
  using A = py::array_t<T, py::array::c_style>;
  auto what = [&] {
    std::string s = std::string(name) + " must be a C-contiguous " + py::str(py::dtype::of<T>()).cast<std::string>() +
                    " array of shape (";
    for (std::size_t i = 0; i < shape.size(); ++i)
      s += (shape[i] < 0 ? std::string("*") : std::to_string(shape[i])) + (i + 1 < shape.size() ? ", " : "");
    return s + (shape.size() == 1 ? ",)" : ")");
  };
  if (!py::isinstance<A>(obj)) throw py::value_error(what() + ", got " + py::repr(obj).cast<std::string>().substr(0, 80));
  A a = py::reinterpret_borrow<A>(obj);
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || a.shape(static_cast<py::ssize_t>(i)) == shape[i];
  if (!ok) throw py::value_error(what() + ", got shape " + shape_of(a));
  if (writable && !a.writeable()) throw py::value_error(std::string(name) + " must be writable");
  return a;
}

class EnvStepper {
 public:
  EnvStepper(bool ctbr, bool matrix, double dt, std::int64_t physics_per_action, double control_hz,
             std::int64_t max_steps, const py::handle& max_rates, const py::handle& rate_gains,
             const py::handle& arena_low, const py::handle& arena_high, double position_scale,
             double velocity_weight, double rate_weight, double crash_penalty, const py::handle& obs_high,
             int terms, int threads, bool motors) {
    spec_.ctbr = ctbr;
    spec_.motors = motors;
    spec_.matrix = matrix;
    spec_.dt = to_positive(dt, "dt");
    if (physics_per_action < 1) throw py::value_error("physics_per_action must be >= 1");
    spec_.physics_per_action = physics_per_action;
    spec_.control_hz = to_positive(control_hz, "control_hz");
    if (max_steps < 1) throw py::value_error("max_steps must be >= 1");
    spec_.max_steps = max_steps;
    const Vec3 r = to_vector<3>(max_rates, "max_rates"), lo = to_vector<3>(arena_low, "arena_low"),
               hi = to_vector<3>(arena_high, "arena_high");
    for (int j = 0; j < 3; ++j) {
      spec_.max_rates[j] = r[j];
      spec_.arena_low[j] = lo[j];
      spec_.arena_high[j] = hi[j];
    }
    if (!rate_gains.is_none()) spec_.rate_gains.k_w = to_vector<3>(rate_gains, "rate_gains");
    try {
      spec_.rate_gains.validate();
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    spec_.position_scale = to_positive(position_scale, "position_scale");
    spec_.velocity_weight = to_finite(velocity_weight, "velocity_weight");
    spec_.rate_weight = to_finite(rate_weight, "rate_weight");
    spec_.crash_penalty = to_finite(crash_penalty, "crash_penalty");
    if (terms < 0) throw py::value_error("terms must be >= 0");
    spec_.terms = terms;
    spec_.threads = threads;
    const auto high = exact<float>(obs_high, "obs_high", {spec_.obs_size()});
    obs_high_.assign(high.data(), high.data() + spec_.obs_size());
    for (float h : obs_high_)  // std::clamp needs -h <= h
      if (!(std::isfinite(h) && h > 0.0f)) throw py::value_error("obs_high must be finite and > 0 (each entry)");
    spec_.obs_high = obs_high_.data();
  }
  EnvStepper(const EnvStepper&) = delete;  // spec_.obs_high points into this object
  EnvStepper& operator=(const EnvStepper&) = delete;

  // ArrayLike (any object, typed numpy.typing.ArrayLike in the stub): the checks below refuse what is not
  // an array of the exact dtype and shape (the arrays are written in place).
  py::tuple step(const ArrayLike& x, const ArrayLike& params, const ArrayLike& steps, const ArrayLike& center,
                 const ArrayLike& amp, const ArrayLike& freq, const ArrayLike& phase, const ArrayLike& actions,
                 const py::object& hold) const {
    if (!py::isinstance<py::array>(x))
      throw py::value_error("x must be a numpy array (N, " + std::to_string(spec_.state_size()) + ") of float32 or float64");
    if (py::reinterpret_borrow<py::array>(x).dtype().is(py::dtype::of<float>()))
      return run<float>(x, params, steps, center, amp, freq, phase, actions, hold);
    return run<double>(x, params, steps, center, amp, freq, phase, actions, hold);
  }

  int obs_size() const { return spec_.obs_size(); }
  int state_size() const { return spec_.state_size(); }

 private:
  template <class T>
  py::tuple run(const py::handle& x_obj, const py::handle& params_obj, const py::handle& steps_obj,
                const py::handle& center_obj, const py::handle& amp_obj, const py::handle& freq_obj,
                const py::handle& phase_obj, const py::handle& actions_obj, const py::handle& hold_obj) const {
    auto x = exact<T>(x_obj, "x", {-1, spec_.state_size()}, true);
    const py::ssize_t n = x.shape(0), terms = spec_.terms;
    if (n < 1) throw py::value_error("x must hold at least one environment");
    const auto params = exact<double>(params_obj, "params", {-1, static_cast<py::ssize_t>(quadcopter::kParamCount)});
    if (!(params.shape(0) == 1 || params.shape(0) == n))
      throw py::value_error("params must have 1 or N = " + std::to_string(n) + " rows, got " + shape_of(params));
    auto steps = exact<std::int64_t>(steps_obj, "steps", {n}, true);
    const auto center = exact<double>(center_obj, "center", {n, 3});
    const auto amp = exact<double>(amp_obj, "amp", {n, 3, terms});
    const auto freq = exact<double>(freq_obj, "freq", {n, 3, terms});
    const auto phase = exact<double>(phase_obj, "phase", {n, 3, terms});
    const auto actions = exact<double>(actions_obj, "actions", {n, 4});
    py::array_t<bool, py::array::c_style> hold;
    if (!hold_obj.is_none()) hold = exact<bool>(hold_obj, "hold", {n});

    qb::EnvArrays<T> env;
    env.n = n;
    env.x = x.mutable_data();
    env.params = params.data();
    env.n_params = params.shape(0);
    env.steps = steps.mutable_data();
    env.center = center.data();
    env.amp = amp.data();
    env.freq = freq.data();
    env.phase = phase.data();
    py::array_t<float> obs({n, static_cast<py::ssize_t>(spec_.obs_size())});
    py::array_t<double> reward(n), position_error(n);
    py::array_t<bool> terminated(n), truncated(n), crashed(n), out_of_bounds(n), diverged(n);
    auto flags = [](py::array_t<bool>& a) { return reinterpret_cast<std::uint8_t*>(a.mutable_data()); };
    const qb::EnvOutputs out{obs.mutable_data(), reward.mutable_data(), position_error.mutable_data(),
                             flags(terminated), flags(truncated), flags(crashed), flags(out_of_bounds),
                             flags(diverged)};
    const auto* held = hold_obj.is_none() ? nullptr : reinterpret_cast<const std::uint8_t*>(hold.data());
    const EnvStepFn<T> kernel = current_kernels().env_step<T>();  // with the GIL held (set_batch_isa)
    {
      py::gil_scoped_release release;
      kernel(spec_, env, actions.data(), held, out);
    }
    return py::make_tuple(obs, reward, terminated, truncated, position_error, crashed, out_of_bounds, diverged);
  }

  qb::EnvSpec spec_;
  std::vector<float> obs_high_;
};

}  // namespace

void bind_envs(py::module_& m) {
  py::class_<EnvStepper>(m, "_EnvStepper", R"doc(
The stepping of ``quadcopter.envs`` in C++ (include/quadcopter/batch/env.hpp); used by its core.

One ``step`` is one action of N environments: the physics (RK4 of NewtonEulerQuaternion, with
``motors`` of WithMotors of it, on SIMD lanes; the CTBR rate loop at every physics step), then per environment the step counter, the
reference, the observation, the reward and the episode's end.
)doc")
      .def(py::init<bool, bool, double, std::int64_t, double, std::int64_t, const py::handle&, const py::handle&,
                    const py::handle&, const py::handle&, double, double, double, double, const py::handle&, int,
                    int, bool>(),
           py::arg("ctbr"), py::arg("matrix"), py::arg("dt"), py::arg("physics_per_action"), py::arg("control_hz"),
           py::arg("max_steps"), py::arg("max_rates"), py::arg("rate_gains"), py::arg("arena_low"),
           py::arg("arena_high"), py::arg("position_scale"), py::arg("velocity_weight"), py::arg("rate_weight"),
           py::arg("crash_penalty"), py::arg("obs_high"), py::arg("terms"), py::arg("threads") = 0,
           py::arg("motors") = false)
      .def_property_readonly("obs_size", &EnvStepper::obs_size, "Entries of one observation (19 or 24).")
      .def_property_readonly("state_size", &EnvStepper::state_size,
                             "Entries of one environment's state (13, or 17 with motors: w1..w4 last).")
      .def("step", &EnvStepper::step, py::arg("x"), py::arg("params"), py::arg("steps"), py::arg("center"),
           py::arg("amp"), py::arg("freq"), py::arg("phase"), py::arg("actions"), py::arg("hold") = py::none(),
           R"doc(
One action of every environment; x (N, S) float32/float64 and steps (N,) int64 are updated in place.

Parameters
----------
x : numpy.ndarray (N, S), float32 or float64, C-contiguous; S = 13, or 17 with motors (w1..w4 last)
params : numpy.ndarray (1, F) or (N, F) float64, F = len(Params.FIELDS), rows validated by ``_env_validate_params``
steps : numpy.ndarray (N,) int64, actions taken in each episode
center : numpy.ndarray (N, 3) float64
amp, freq, phase : numpy.ndarray (N, 3, terms) float64, reference = center + sum amp sin(freq t + phase)
actions : numpy.ndarray (N, 4) float64, finite and in [-1, 1]
hold : numpy.ndarray (N,) bool or None, environments not stepped (just reset): reward 0, flags False

Returns
-------
tuple
    (obs (N, D) float32, reward (N,), terminated (N,) bool, truncated (N,) bool, position_error (N,),
    crashed, out_of_bounds, diverged (N,) bool)
)doc");
  // The task's defaults and the observation's layout, defined once (batch/env.hpp); envs/_common.py
  // takes its dataclasses' defaults and its observation space from them.
  const qb::EnvSpec d{};
  auto triple = [](const double* v) { return py::make_tuple(v[0], v[1], v[2]); };
  py::dict defaults;
  defaults["physics_hz"] = 1.0 / d.dt;
  defaults["control_hz"] = d.control_hz;
  defaults["max_rates"] = triple(d.max_rates);
  defaults["rate_gains"] = triple(d.rate_gains.k_w.data());
  defaults["arena_low"] = triple(d.arena_low);
  defaults["arena_high"] = triple(d.arena_high);
  defaults["position_scale"] = d.position_scale;
  defaults["velocity_weight"] = d.velocity_weight;
  defaults["rate_weight"] = d.rate_weight;
  defaults["crash_penalty"] = d.crash_penalty;
  defaults["terms"] = d.terms;
  m.attr("_ENV_DEFAULTS") = defaults;
  m.def(
      "_env_observation_layout",
      [](bool matrix) {
        py::list l;
        for (const qb::ObsSegment& g : qb::env_observation_layout(matrix)) l.append(py::make_tuple(g.name, g.size, g.bound));
        return l;
      },
      py::arg("matrix"), "The observation's parts in order: (name, entries, bound) each (batch/env.hpp).");
  m.def(
      "_env_validate_params",
      [](const py::handle& table, bool float_physics) {
        const auto t = exact<double>(table, "params", {-1, static_cast<py::ssize_t>(quadcopter::kParamCount)});
        try {
          qb::validate_env_params(t.data(), t.shape(0), float_physics);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("params"), py::arg("float_physics") = false,
      "ValueError unless every row (N, F) float64 is a valid Params, also rounded to float32 with\n"
      "float_physics (once per episode: the steps trust the rows).");
  m.def(
      "_env_reference",
      [](const py::handle& center_obj, const py::handle& amp_obj, const py::handle& freq_obj,
         const py::handle& phase_obj, const py::handle& t_obj) {
        const auto center = exact<double>(center_obj, "center", {-1, 3});
        const py::ssize_t n = center.shape(0);
        const auto amp = exact<double>(amp_obj, "amp", {n, 3, -1});
        const py::ssize_t terms = amp.shape(2);
        const auto freq = exact<double>(freq_obj, "freq", {n, 3, terms});
        const auto phase = exact<double>(phase_obj, "phase", {n, 3, terms});
        const auto t = exact<double>(t_obj, "t", {n});
        py::array_t<double> p({n, py::ssize_t(3)}), v({n, py::ssize_t(3)});
        for (py::ssize_t i = 0; i < n; ++i)
          qb::env_reference(center.data() + 3 * i, amp.data() + 3 * terms * i, freq.data() + 3 * terms * i,
                            phase.data() + 3 * terms * i, static_cast<int>(terms), t.data()[i],
                            p.mutable_data() + 3 * i, v.mutable_data() + 3 * i);
        return py::make_tuple(p, v);
      },
      py::arg("center"), py::arg("amp"), py::arg("freq"), py::arg("phase"), py::arg("t"),
      "Reference position and velocity (N, 3) at times t (N,) [s]: the law env steps use.");
}

}  // namespace qcb
