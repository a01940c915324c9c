#pragma once
// One instance of the FMU (fmu.cpp holds the FMI 2.0 functions around it): the engine's own model
// type, its Params, the state, the held input, and the two ways to advance it, fixed-step RK4 and
// CVODE (co-simulation), or nothing (model exchange: the importer integrates fmi2GetDerivatives).
// No law is written here: the derivative, the steps, the checks that stop simulate(), the IMU's
// truth and CVODE are the headers of include/quadcopter, compiled into the FMU's shared object.
//
// The builder (quadcopter.fmu) defines: QCFMU_MODEL (the C++ model type), QCFMU_CVODE (0 / 1), the
// value references' offsets QCFMU_VR_* and the counts QCFMU_N_PARAMS / QCFMU_N_STATES it wrote into
// modelDescription.xml (checked against the headers' own below), the default internal step
// QCFMU_STEP and, for a model with wind, the default constant wind QCFMU_WIND_X/Y/Z.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include <quadcopter/disturbance/wind.hpp>
#include <quadcopter/integrate/fixed_step.hpp>
#include <quadcopter/models/motors.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/newton_euler_quaternion.hpp>
#include <quadcopter/models/with_wind.hpp>
#include <quadcopter/params.hpp>
#include <quadcopter/sensors/sensors.hpp>
#include <quadcopter/sim/checks.hpp>
#include <quadcopter/sim/options.hpp>
#if QCFMU_CVODE
#include <quadcopter/integrate/cvode.hpp>
#endif

namespace qcfmu {

namespace qc = quadcopter;
using Model = QCFMU_MODEL;
using State = typename Model::State;
using Input = typename Model::Input;
constexpr int kStates = Model::kStates;
constexpr int kInputs = Model::kInputs;

static_assert(QCFMU_N_PARAMS == static_cast<int>(qc::kParamCount),
              "modelDescription.xml was written for another Params field list than these headers'");
static_assert(QCFMU_N_STATES == kStates, "modelDescription.xml was written for another state size");
static_assert(qc::sensors::is_rigid_body_v<Model>, "the FMU's IMU outputs need a rigid-body model");

/// The value references of modelDescription.xml, in its order.
enum Vr : unsigned {
  kVrParams = 0,
  kVrStep = QCFMU_VR_SOLVER,  // solver.step, solver.rtol, solver.atol
  kVrRtol = QCFMU_VR_SOLVER + 1,
  kVrAtol = QCFMU_VR_SOLVER + 2,
  kVrWind = QCFMU_VR_WIND,    // wind.x, wind.y, wind.z
  kVrState = QCFMU_VR_STATE,  // the state, then its derivative
  kVrDerivative = QCFMU_VR_DERIVATIVE,
  kVrInput = QCFMU_VR_INPUT,
  kVrImu = QCFMU_VR_IMU,      // imu.accel_x..z, imu.gyro_x..z
  kVrEnd = QCFMU_VR_END,
};

template <class M, class = void>
struct has_wind : std::false_type {};
template <class M>
struct has_wind<M, std::void_t<typename M::WindModel>> : std::true_type {};

/// The model on `p`: Model(p), or for a WithWind model its base on p in the constant wind `w`.
/// Throws std::invalid_argument (the engine's Params validation) when p is not physical.
template <class M = Model>
std::unique_ptr<M> make_model(const qc::Params<double>& p, const Eigen::Vector3d& w) {
  if constexpr (has_wind<M>::value)
    return std::make_unique<M>(typename M::BaseModel(p),
                               qc::wind::Sum(std::vector<qc::wind::Sum::Part>{qc::wind::Constant(w)}));
  else
    return (static_cast<void>(w), std::make_unique<M>(p));
}

/// What an instance holds; the FMI functions (fmu.cpp) check the call sequence around it.
class Instance {
 public:
  Instance() { reset(); }

  /// Back to the state after fmi2Instantiate: default Params, the hover state and input.
  void reset() {
#if QCFMU_CVODE
    cvode_.reset();
#endif
    p = qc::Params<double>{};
    wind = Eigen::Vector3d(QCFMU_WIND_X, QCFMU_WIND_Y, QCFMU_WIND_Z);
    const qc::SimulateOptions defaults;  // simulate()'s own tolerances
    step = QCFMU_STEP;
    exact_jacobian = defaults.jacobian == qc::Jacobian::exact;
    rtol = defaults.rtol;
    atol = defaults.atol;
    max_steps = defaults.max_steps;
    model_ = make_model(p, wind);
    x = model_->hover_state();
    u = model_->hover_input();
    t = 0.0;
    stop_time = NAN;
    dirty_ = false;
  }

  /// The model on the current parameters (rebuilt after they changed); throws std::invalid_argument
  /// with the engine's message when they are not physical.
  const Model& model() {
    if (dirty_) {
#if QCFMU_CVODE
      cvode_.reset();  // it refers to the model
#endif
      model_ = make_model(p, wind);
      dirty_ = false;
    }
    return *model_;
  }
  void parameters_changed() noexcept { dirty_ = true; }

  /// Throws std::invalid_argument (simulate's own option checks) when the solver's parameters are unusable.
  void validate_solver() const {
    qc::SimulateOptions opt;
    opt.method = QCFMU_CVODE ? qc::Method::cvode_bdf : qc::Method::rk4;
    opt.dt = QCFMU_CVODE ? 0.0 : step;
    opt.t_final = 0.0;
    opt.rtol = rtol;
    opt.atol = atol;
    qc::validate_options(opt);
  }

  /// Empty when the held input may be applied (the rotor-limit check of simulate), else why not.
  std::string input_problem() { return qc::detail::InputCheck<Model>(model())(u, t); }

  /// x_dot at (t, x, u).
  State derivative() { return qc::detail::rhs(model(), t, x, u); }
  /// The accelerometer's and gyroscope's truths at (t, x, u): f_B [m/s^2], w_B [rad/s].
  qc::sensors::ImuReading imu() { return qc::sensors::imu_truth(model(), t, x, u); }

  /// Integrates [t, t + h] with the held input: empty on success, else what failed (the state is
  /// then the last one reached).
  std::string advance(double h) {
    if (std::string bad = input_problem(); !bad.empty()) return bad;
#if QCFMU_CVODE
    return advance_cvode(h);
#else
    return advance_rk4(h);
#endif
  }

  /// The state check after a step (simulate's): empty when x is finite and off the singularity.
  std::string state_problem(double measure_before, double at) {
    const qc::Status s = qc::check_state(model(), x, measure_before);
    return s == qc::Status::success ? std::string() : qc::detail::state_message(model(), s, at);
  }

  qc::Params<double> p;
  Eigen::Vector3d wind;
  double step = 0.0, rtol = 0.0, atol = 0.0;
  long max_steps = 0;
  bool exact_jacobian = true;
  State x;
  Input u;
  double t = 0.0;
  double stop_time = NAN;  // fmi2SetupExperiment's, when defined

 private:
  /// Sub-steps of at most `step` (within 1e-9 relative) that end on t + h, as simulate's fixed loop
  /// takes each: rk4_step, the projection onto the state manifold, the state check.
  std::string advance_rk4(double h) {
    const double r = h / step;
    if (!(r < 1e9)) return "fmi2DoStep: the communication step needs more than 1e9 sub-steps of solver.step";
    const long n = std::max(1L, static_cast<long>(std::ceil(r - 1e-9 * r)));
    const Model& m = model();
    const double t0 = t, t1 = t + h;
    for (long j = 0; j < n; ++j) {
      const double ta = j == 0 ? t0 : t0 + h * static_cast<double>(j) / static_cast<double>(n);
      const double tb = j + 1 == n ? t1 : t0 + h * static_cast<double>(j + 1) / static_cast<double>(n);
      const double measure_before = qc::detail::singularity_measure_of(m, x);
      x = qc::rk4_step(m, ta, x, u, tb - ta);
      qc::detail::normalize_if_any(m, x);
      t = tb;
      if (std::string bad = state_problem(measure_before, tb); !bad.empty()) return bad;
    }
    return {};
  }

  std::unique_ptr<Model> model_;  // before cvode_, which refers to it
  bool dirty_ = false;

#if QCFMU_CVODE
  /// CVODE as simulate's CVODE stepper drives it (integrate/cvode_stepper.hpp): created at the
  /// first step, restarted (CVodeReInit) only where the held input changed, never past t + h.
  std::string advance_cvode(double h) {
    const Model& m = model();
    const double t1 = t + h;
    const double span = std::isfinite(stop_time) ? stop_time : t1;
    qc::CvodeSettings set;
    set.rtol = rtol;
    set.exact_jacobian = exact_jacobian;
    set.min_step = 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(span));
    try {
      if (!cvode_) {
        using W = typename qc::CvodeIntegrator<Model>::Weights;
        cvode_ = std::make_unique<qc::CvodeIntegrator<Model>>(m, set, W::Constant(atol), t, x, u);
      } else if (u != u_held_) {
        cvode_->restart(t, x, u);
      }
      u_held_ = u;
      cvode_->set_stop_time(t1);
      cvode_->set_max_steps(max_steps);
      const double measure_before = qc::detail::singularity_measure_of(m, x);
      const int flag = cvode_->advance(t1, false);
      x = cvode_->x();
      t = cvode_->t();
      if (flag < 0) {
        std::ostringstream os;
        os << "CVODE returned " << qc::cvode_flag_name(flag) << " at t = " << t << " s";
        if (!cvode_->message().empty()) os << ": " << cvode_->message();
        cvode_.reset();
        return os.str();
      }
      qc::detail::normalize_if_any(m, x);  // what simulate records and restarts from
      t = t1;
      return state_problem(measure_before, t1);
    } catch (const std::exception& e) {
      cvode_.reset();
      return std::string("CVODE: ") + e.what();
    }
  }
  std::unique_ptr<qc::CvodeIntegrator<Model>> cvode_;
  Input u_held_;
#endif
};

}  // namespace qcfmu
