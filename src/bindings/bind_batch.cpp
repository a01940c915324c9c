// Batched rollouts (include/quadcopter/batch/rollout.hpp): quadcopter._core._rollout, wrapped by
// quadcopter.rollout (python/quadcopter/_batch.py), which applies the dtype policy and builds the
// parameter table. The width of x0 picks the model (12: NewtonEuler, 13: NewtonEulerQuaternion).
// Here: shape checks (ValueError), the GIL released for the whole run, Ctrl-C
// (PyErr_CheckSignals) and the Python progress callback from the calling thread between blocks.
//
// Runtime dispatch (batch_kernels.hpp): the kernels run at the widest x86-64 level this CPU supports
// (batch/isa.hpp), lowered by QUADCOPTER_BATCH_ISA, chosen at import; set_batch_isa() changes it. The
// baseline kernels are part of this module; a wider level's are in _batch_<level>.so next to it,
// opened (RTLD_LOCAL) only when the CPU runs that level.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#if defined(__linux__) || defined(__APPLE__)
#include <dlfcn.h>
#define QUADCOPTER_HAS_DLOPEN 1
#endif

#include "batch_kernels.hpp"
#include "common.hpp"

namespace qcb {
namespace {

namespace qb = quadcopter::batch;

/// The kernel table of every level (null where unavailable, with the reason) and the current one.
struct Dispatch {
  const BatchKernels* table[3] = {nullptr, nullptr, nullptr};
  std::string why_not[3];
  qb::Isa current = qb::Isa::baseline;
  const BatchKernels& kernels() const { return *table[static_cast<int>(current)]; }
};

Dispatch& dispatch() {
  static Dispatch d;
  return d;
}

int dispatch_anchor = 0;  // an address inside this module, for dladdr

/// Opens _batch_<level>.so from this module's directory; the reason in `why` when it cannot.
const BatchKernels* load_level(qb::Isa isa, std::string& why) {
#ifdef QUADCOPTER_HAS_DLOPEN
  Dl_info info{};
  if (!dladdr(&dispatch_anchor, &info) || !info.dli_fname) {
    why = "cannot locate the module's directory (dladdr)";
    return nullptr;
  }
  std::string dir = info.dli_fname;
  const std::size_t slash = dir.find_last_of('/');
  dir = slash == std::string::npos ? std::string(".") : dir.substr(0, slash);
  const std::string name = qb::isa_name(isa);
  const std::string path = dir + "/_batch_" + name + ".so";
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    why = "cannot open " + path + ": " + (err ? err : "?");
    return nullptr;
  }
  using Entry = const BatchKernels* (*)() noexcept;
  const std::string symbol = "quadcopter_batch_kernels_" + name;
  void* sym = dlsym(handle, symbol.c_str());
  if (!sym) {
    why = path + " has no " + symbol;
    return nullptr;
  }
  Entry entry;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof(entry));
  const BatchKernels* t = entry();
  if (t->isa != isa) {
    why = path + " holds kernels for another level";
    return nullptr;
  }
  if (t->layout != interface_layout()) {
    why = path + " was built with another layout of the interface types";
    return nullptr;
  }
  return t;  // the handle stays open for the life of the process
#else
  (void)isa;
  why = "this platform has no dlopen";
  return nullptr;
#endif
}

/// At import: every level the CPU runs and whose kernels load, then the choice (QUADCOPTER_BATCH_ISA).
void init_dispatch() {
  Dispatch& d = dispatch();
  d.table[0] = quadcopter_batch_kernels_baseline();
  qb::Isa best = qb::Isa::baseline;
  for (qb::Isa isa : {qb::Isa::avx2, qb::Isa::avx512}) {
    const int i = static_cast<int>(isa);
    if (!qb::cpu_supports(isa)) {
      d.why_not[i] = std::string("this CPU does not run ") + qb::isa_name(isa);
      continue;
    }
#ifdef QUADCOPTER_BATCH_DISPATCH
    d.table[i] = load_level(isa, d.why_not[i]);
#else
    d.why_not[i] = "the module was built without the per-level kernels";
#endif
    if (d.table[i]) best = isa;
  }
  std::string warning;
  d.current = qb::select_isa(best, std::getenv(qb::kIsaEnvVar), &warning);
  // A requested level below `best` whose object did not load (avx2 missing, avx512 present): the
  // next lower level that did; the baseline's table is always there.
  while (!d.table[static_cast<int>(d.current)]) d.current = static_cast<qb::Isa>(static_cast<int>(d.current) - 1);
  if (!warning.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
}

std::vector<std::string> available_levels() {
  std::vector<std::string> out;
  for (qb::Isa isa : qb::kIsaLevels)
    if (dispatch().table[static_cast<int>(isa)]) out.emplace_back(qb::isa_name(isa));
  return out;
}

template <class T>
py::tuple sincos_impl(const py::array& x_obj) {
  using Arr = py::array_t<T, py::array::c_style | py::array::forcecast>;
  const Arr x = Arr::ensure(x_obj);
  py::array_t<T> s(x.size()), c(x.size());
  const BatchKernels& k = dispatch().kernels();
  SincosFn<T> f;
  if constexpr (sizeof(T) == 4)
    f = k.sincos_float;
  else
    f = k.sincos_double;
  f(x.data(), s.mutable_data(), c.mutable_data(), static_cast<std::int64_t>(x.size()));
  return py::make_tuple(s, c);
}
constexpr auto kParamFields = static_cast<py::ssize_t>(quadcopter::kParamCount);  // columns: Params.FIELDS

std::vector<Params> params_table(const py::handle& obj, py::ssize_t n) {
  std::vector<Params> out;
  if (obj.is_none()) return out;
  const DoubleArray a = as_double_array(obj, "params");
  if (a.ndim() != 2 || a.shape(1) != kParamFields || !(a.shape(0) == 1 || a.shape(0) == n)) {
    std::ostringstream os;
    os << "params must have shape (1, " << kParamFields << ") or (N, " << kParamFields << ") = (" << n << ", "
       << kParamFields << "), got " << shape_of(a);
    throw py::value_error(os.str());
  }
  out.resize(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const double* r = a.data() + kParamFields * i;
    // One pass over the field list per row (param_at per column would walk it once per field).
    std::size_t j = 0;
    quadcopter::for_each_param([&](const quadcopter::ParamInfo&, double& v) { v = r[j++]; },
                               out[static_cast<std::size_t>(i)]);
  }
  return out;
}

/// Runs `run`, the rollout kernel of Model (its state has Model<double>::kStates columns) at the
/// dispatched level, with the GIL released, and packs the outputs.
template <template <class> class Model, class T>
py::tuple run_model(RolloutFn<T> run, const qb::RolloutProblem<T>& pb, const qb::RolloutOptions& opt) {
  constexpr auto kN = static_cast<py::ssize_t>(Model<double>::kStates);
  const auto n = static_cast<py::ssize_t>(pb.n);
  const std::int64_t nrec = qb::recorded_count(opt.steps, opt.record_every);
  py::array_t<T> final_states({n, kN});
  py::array_t<T> recorded;
  if (nrec > 0) recorded = py::array_t<T>({py::ssize_t(nrec), n, kN});
  T* rec_ptr = nrec > 0 ? recorded.mutable_data() : nullptr;
  T* out_ptr = final_states.mutable_data();
  qb::RolloutReport report;
  {
    py::gil_scoped_release release;
    report = run(pb, opt, out_ptr, rec_ptr);
  }
  py::array_t<std::uint8_t> status(n);
  py::array_t<std::int64_t> fail_step(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    status.mutable_data()[i] = static_cast<std::uint8_t>(report.status[static_cast<std::size_t>(i)]);
    fail_step.mutable_data()[i] = report.fail_step[static_cast<std::size_t>(i)];
  }
  py::object rec_out = nrec > 0 ? py::object(recorded) : py::object(py::none());
  return py::make_tuple(final_states, rec_out, status, fail_step, report.message(), report.threads);
}

template <class T>
py::tuple rollout_impl(const py::array& x0_obj, const py::object& omega_obj, double dt, std::int64_t steps,
                       const py::object& params_obj, const std::string& method, std::int64_t record_every,
                       int threads, const py::object& gain_obj, const py::object& x_ref_obj,
                       bool squared_inputs, const py::object& progress, double progress_interval,
                       std::int64_t block_steps, const quadcopter::PdController* pd, const py::object& rate_obj,
                       const py::object& rate_gains_obj, const py::object& wind_obj, double t0) {
  using Arr = py::array_t<T, py::array::c_style | py::array::forcecast>;
  const Arr x0 = Arr::ensure(x0_obj);
  // The state length picks the model: 12 NewtonEuler (ZYX Euler angles), 13 NewtonEulerQuaternion.
  if (!x0 || x0.ndim() != 2 || !(x0.shape(1) == 12 || x0.shape(1) == 13) || x0.shape(0) < 1)
    throw py::value_error("x0 must have shape (N, 12) (NewtonEuler) or (N, 13) (NewtonEulerQuaternion) with N >= 1, got " +
                          shape_of(x0_obj));
  const bool quaternion = x0.shape(1) == 13;
  const py::ssize_t n = x0.shape(0);
  if (steps < 0) throw py::value_error("steps = " + std::to_string(steps) + " must be >= 0");
  if (record_every < 0) throw py::value_error("record_every must be >= 0");

  qb::RolloutProblem<T> pb;
  pb.n = n;
  pb.x0 = x0.data();
  Arr omega;
  if (!omega_obj.is_none()) {
    omega = Arr::ensure(omega_obj);
    if (!omega) throw py::value_error("omega must be an array of numbers");
    if (omega.ndim() == 2 && omega.shape(0) == n && omega.shape(1) == 4) {
      pb.omega_per_step = false;
    } else if (omega.ndim() == 3 && omega.shape(0) == steps && omega.shape(1) == n && omega.shape(2) == 4) {
      pb.omega_per_step = true;
    } else {
      std::ostringstream os;
      os << "omega must have shape (N, 4) = (" << n << ", 4) (constant) or (steps, N, 4) = (" << steps << ", " << n
         << ", 4) (per step), got " << shape_of(omega);
      throw py::value_error(os.str());
    }
    pb.omega = omega.data();
  }
  const std::vector<Params> params = params_table(params_obj, n);
  if (!params.empty()) {
    pb.params = params.data();
    pb.n_params = static_cast<std::int64_t>(params.size());
  }
  qb::LinearFeedback<T> fb;
  Arr x_ref;
  if (quaternion && (!gain_obj.is_none() || pd))
    throw py::value_error(
        "controller: the in-loop LQR and PD laws take the 12-state Euler-angle state; x0 of shape (N, 13) "
        "(NewtonEulerQuaternion) flies rotor speeds only (omega, constant or per step)");
  if (!gain_obj.is_none()) {
    const DoubleArray K = as_double_array(gain_obj, "controller gain K");
    if (K.ndim() != 2 || K.shape(0) != 4 || K.shape(1) != 12)
      throw py::value_error("controller gain K must have shape (4, 12), got " + shape_of(K));
    fb.K = Eigen::Map<const Eigen::Matrix<double, 4, 12, Eigen::RowMajor>>(K.data());
    fb.kind = squared_inputs ? quadcopter::InputKind::squared_rotor_speeds : quadcopter::InputKind::rotor_speeds;
    if (!x_ref_obj.is_none()) {
      x_ref = Arr::ensure(x_ref_obj);
      if (x_ref && x_ref.ndim() == 1 && x_ref.shape(0) == 12) {
        for (int j = 0; j < 12; ++j) fb.x_ref[j] = static_cast<double>(x_ref.data()[j]);
      } else if (x_ref && x_ref.ndim() == 2 && x_ref.shape(0) == n && x_ref.shape(1) == 12) {
        fb.x_ref_per_drone = x_ref.data();
      } else {
        throw py::value_error("x_ref must have shape (12,) or (N, 12) = (" + std::to_string(n) + ", 12), got " +
                              shape_of(x_ref_obj));
      }
    }
    pb.feedback = &fb;
  } else if (!x_ref_obj.is_none()) {
    throw py::value_error("x_ref needs a controller");
  }
  if (pd) {
    if (pb.omega || pb.feedback) throw py::value_error("the PD controller sets every rotor: omega must be None");
    pb.pd = pd;
  }
  // The body-rate loop (CTBR, control/rate.hpp): either model, every rotor set by the law.
  qb::RateLoop<T> rate;
  Arr rate_cmd;
  if (!rate_obj.is_none()) {
    if (pb.omega || pb.feedback || pb.pd)
      throw py::value_error("ctbr: the rate loop sets every rotor: omega and controller must be None");
    rate_cmd = Arr::ensure(rate_obj);
    if (!rate_cmd || rate_cmd.ndim() != 2 || rate_cmd.shape(0) != n || rate_cmd.shape(1) != 4)
      throw py::value_error("ctbr (collective thrust [N], body rates p q r [rad/s]) must have shape (N, 4) = (" +
                            std::to_string(n) + ", 4), got " + shape_of(rate_obj));
    rate.command = rate_cmd.data();
    if (!rate_gains_obj.is_none()) {
      const DoubleArray k = as_double_array(rate_gains_obj, "rate_gains");
      if (k.ndim() != 1 || k.shape(0) != 3) throw py::value_error("rate_gains must have shape (3,), got " + shape_of(k));
      rate.gains.k_w = Eigen::Map<const Eigen::Vector3d>(k.data());
    }
    pb.rate = &rate;
  } else if (!rate_gains_obj.is_none()) {
    throw py::value_error("rate_gains needs a ctbr command");
  }
  if (!pb.omega && !pb.feedback && !pb.pd && !pb.rate)
    throw py::value_error("omega is required unless a controller or a ctbr command is given");
  // Time-varying wind: one shared by every drone, or one per drone (bind_wind.cpp).
  const std::vector<quadcopter::wind::Sum> winds = wind_list_of(wind_obj, n);
  if (!winds.empty()) {
    pb.wind = winds.data();
    pb.n_wind = static_cast<std::int64_t>(winds.size());
  }

  qb::RolloutOptions opt;
  opt.dt = dt;
  opt.steps = steps;
  opt.record_every = record_every;
  opt.threads = threads;
  opt.block_steps = block_steps;
  opt.t0 = t0;
  if (method == "rk4")
    opt.method = qb::Step::rk4;
  else if (method == "euler")
    opt.method = qb::Step::euler;
  else
    throw py::value_error("method must be 'rk4' or 'euler', got '" + method + "'");

  // Ctrl-C and the Python progress callback: checked from the calling thread between blocks, at
  // most every 20 ms for signals and every progress_interval seconds for the callback.
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_signal = Clock::now(), last_progress = Clock::time_point{};
  const bool has_progress = !progress.is_none();
  opt.progress = [&](std::int64_t done, std::int64_t total) {
    const Clock::time_point now = Clock::now();
    const bool is_final = done == total;
    const bool want_signal = now - last_signal >= std::chrono::milliseconds(20);
    const bool want_progress =
        has_progress && (is_final || std::chrono::duration<double>(now - last_progress).count() >= progress_interval);
    if (!want_signal && !want_progress) return true;
    py::gil_scoped_acquire gil;
    if (want_signal) {
      last_signal = now;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    if (want_progress) {
      last_progress = now;
      progress(done, total);
    }
    return true;
  };

  const BatchKernels& kernels = dispatch().kernels();  // read with the GIL held (set_batch_isa)
  return quaternion ? run_model<quadcopter::NewtonEulerQuaternion>(kernels.rollout<quadcopter::NewtonEulerQuaternion, T>(), pb, opt)
                    : run_model<quadcopter::NewtonEuler>(kernels.rollout<quadcopter::NewtonEuler, T>(), pb, opt);
}

}  // namespace

const BatchKernels& current_kernels() { return dispatch().kernels(); }

void bind_batch(py::module_& m) {
  init_dispatch();
  m.def(
      "batch_isa", [] { return std::string(qb::isa_name(dispatch().current)); },
      "The x86-64 level the batched kernels (``rollout``) run at: 'baseline' (SSE2), 'avx2' (AVX2 + FMA) or\n"
      "'avx512' (AVX-512 F/DQ/VL). At import: the widest this CPU runs, lowered by the environment variable\n"
      "QUADCOPTER_BATCH_ISA; ``set_batch_isa`` changes it.");
  m.def("batch_isa_levels", &available_levels,
        "The levels ``set_batch_isa`` accepts here, narrowest first: those this CPU runs and this build has.");
  m.def(
      "set_batch_isa",
      [](const std::string& level) {
        qb::Isa isa;
        if (!qb::parse_isa(level.c_str(), isa))
          throw py::value_error("level must be 'baseline', 'avx2' or 'avx512', got '" + level + "'");
        Dispatch& d = dispatch();
        if (!d.table[static_cast<int>(isa)])
          throw py::value_error("level '" + level + "' is not available: " + d.why_not[static_cast<int>(isa)]);
        const std::string previous = qb::isa_name(d.current);
        d.current = isa;
        return previous;
      },
      py::arg("level"),
      "Runs the batched kernels at ``level`` from now on (every thread); returns the previous level.\n"
      "ValueError when this CPU or build does not have it (``batch_isa_levels``). Every level gives the same\n"
      "results, bit for bit (no FMA contraction), for any thread count.");
  m.def(
      "batch_lanes",
      [](const py::object& dtype) {
        const py::dtype dt = py::dtype::from_args(dtype);
        if (dt.is(py::dtype::of<float>())) return dispatch().kernels().lanes_float;
        if (dt.is(py::dtype::of<double>())) return dispatch().kernels().lanes_double;
        throw py::value_error("dtype must be float32 or float64, got " + std::string(py::str(dt)));
      },
      py::arg("dtype"), "Drones per lane vector at the current level for float32 or float64 (one register of the level).");
  m.def(
      "_batch_sincos",
      [](const py::array& x) {
        if (x.dtype().is(py::dtype::of<float>())) return sincos_impl<float>(x);
        return sincos_impl<double>(x);
      },
      py::arg("x"), "The batched kernels' vectorised sincos at the current level (tests): (sin x, cos x).");
  m.def(
      "_rollout",
      [](const py::array& x0, const py::object& omega, const py::object& dt_obj, const py::object& steps_obj,
         const py::object& params, const std::string& method, const py::object& record_every_obj,
         const py::object& threads_obj, const py::object& gain, const py::object& x_ref, bool squared_inputs,
         const py::object& progress, double progress_interval, std::int64_t block_steps,
         const quadcopter::PdController* pd, const py::object& ctbr, const py::object& rate_gains,
         const py::object& wind, const py::object& t0_obj) {
        // The options are converted and checked here (and by batch::validate_problem), not in Python.
        const double dt = real_number(dt_obj, "dt");
        const double t0 = real_number(t0_obj, "t0");
        const std::int64_t steps = integer_at_least(steps_obj, "steps", 0);
        const std::int64_t record_every =
            record_every_obj.is_none() ? 0 : integer_at_least(record_every_obj, "record_every", 1);
        const int threads = threads_obj.is_none() ? 0
                                                  : static_cast<int>(integer_at_least(
                                                        threads_obj, "threads", 0, std::numeric_limits<int>::max()));  // 0: every core, as C++'s RolloutOptions
        if (x0.dtype().is(py::dtype::of<float>()))
          return rollout_impl<float>(x0, omega, dt, steps, params, method, record_every, threads, gain, x_ref,
                                     squared_inputs, progress, progress_interval, block_steps, pd, ctbr, rate_gains, wind, t0);
        if (x0.dtype().is(py::dtype::of<double>()))
          return rollout_impl<double>(x0, omega, dt, steps, params, method, record_every, threads, gain, x_ref,
                                      squared_inputs, progress, progress_interval, block_steps, pd, ctbr, rate_gains, wind, t0);
        throw py::value_error("x0 must be float32 or float64, got " + std::string(py::str(x0.dtype())));
      },
      py::arg("x0"), py::arg("omega"), py::arg("dt"), py::arg("steps"), py::arg("params") = py::none(),
      py::arg("method") = "rk4", py::arg("record_every") = py::none(), py::arg("threads") = py::none(),
      py::arg("gain") = py::none(), py::arg("x_ref") = py::none(), py::arg("squared_inputs") = false,
      py::arg("progress") = py::none(), py::arg("progress_interval") = 0.1, py::arg("block_steps") = 0,
      py::arg("pd") = py::none(), py::arg("ctbr") = py::none(), py::arg("rate_gains") = py::none(),
      py::arg("wind") = py::none(), py::arg("t0") = 0.0, R"doc(
Low-level batched rollout; use ``quadcopter.rollout``.

Parameters
----------
x0 : numpy.ndarray, float32 or float64, shape (N, 12) (NewtonEuler) or (N, 13) (NewtonEulerQuaternion)
omega : array (N, 4) or (steps, N, 4) in the dtype of x0, or None with a gain
dt : float
steps : int
params : array (1, F) or (N, F) of float64, F = len(Params.FIELDS), columns in that order, or None
method : {'rk4', 'euler'}
record_every : int >= 1, or None: no recording
threads : int >= 1, or 0 or None: every core
gain : array (4, 12) or None, in-loop feedback ``omega = omega_ff - K (x - x_ref)`` (12-state x0 only)
x_ref : array (12,) or (N, 12) or None
squared_inputs : bool, the gain acts on squared rotor speeds (LqrController with squared inputs)
progress : callable(done, total) or None, called with the GIL held
progress_interval : float, seconds between progress calls
block_steps : int, steps per block (0 = automatic)
pd : PdController or None, its law (eq. 23 and the best-feasible allocation) in the loop; the
    drones' own params (default: the controller's); 12-state x0 only
ctbr : array (N, 4) in the dtype of x0, or None: collective thrust [N] and body rates p q r [rad/s]
    held, flown by the in-loop rate controller (control/rate.hpp) with each drone's params; either
    model; excludes omega, gain and pd
rate_gains : array (3,) or None: the rate loop's k_w [1/s] (default 20, 20, 10)
wind : wind object, list or tuple of N of them, or None: time-varying wind on top of each drone's
    params wind, shared or one per drone
t0 : float, time of x0 [s], the wind's clock

Returns
-------
tuple
    (final (N, S), recorded (steps // record_every + 1, N, S) or None, status (N,) uint8,
    fail_step (N,) int64, message str, threads used int), S = 12 or 13 as x0
)doc");
}

}  // namespace qcb
