#pragma once
// SUNDIALS CVODE for any model: BDF (stiff) or Adams-Moulton (non-stiff) with a Newton iteration
// and a dense direct linear solver, whose Jacobian is either exact -- forward-mode AutoDiff of the
// model's own templated derivative (quadcopter::state_jacobian) -- or CVODE's difference quotients.
//
// Needs SUNDIALS >= 6 (CVODE, NVECTOR_SERIAL, SUNMATRIX_DENSE, SUNLINSOL_DENSE) and is therefore not
// part of the Eigen-only umbrella quadcopter.hpp: link the CMake target quadcopter::cvode, which adds
// the SUNDIALS libraries and defines QUADCOPTER_HAS_CVODE=1 (simulate() then offers
// Method::cvode_bdf and Method::cvode_adams).
//
// CvodeIntegrator owns every SUNDIALS object (context, vectors, matrix, linear solver, CVODE memory)
// through RAII, keeps CVODE from printing (its error messages are captured and returned instead),
// never lets a C++ exception cross the C callbacks, and reports failures as CVODE return flags.
// The input u is held constant between restarts: restart() re-initialises CVODE (CVodeReInit) at a
// zero-order-hold update so that it never integrates across a jump of the input. A system
// (integrate/system.hpp) instead of a model sees the time and may evaluate its input itself, the
// closed loop of simulate(control = continuous); it may bring its own Jacobian.
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#if defined(QUADCOPTER_CVODES)  // SUNDIALS built with CVODES only (the sundials4py wheel): CVODE's API
#include <cvodes/cvodes.h>
#else
#include <cvode/cvode.h>
#endif
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_logger.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "../analysis/linearize.hpp"
#include "system.hpp"

#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR < 6
#error "quadcopter/integrate/cvode.hpp needs SUNDIALS 6 or newer"
#endif

namespace quadcopter {

enum class CvodeMethod { bdf, adams };

struct CvodeSettings {
  CvodeMethod method = CvodeMethod::bdf;
  double rtol = 1e-6;                                         ///< relative tolerance, > 0
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s]
  double first_step = 0.0;                                    ///< 0: CVODE's own estimate
  double min_step = 0.0;  ///< smallest step [s] (CVodeSetMinStep; 0: none): below it a failing step ends the run
  bool exact_jacobian = true;  ///< AutoDiff Jacobian (true) or CVODE's difference quotients (false)
};

/// CVODE's counters, summed over every restart (CVodeReInit resets CVODE's own).
struct CvodeStats {
  long steps = 0;               ///< internal steps
  long rhs_evals = 0;           ///< right-hand-side evaluations, those of difference-quotient Jacobians included
  long rhs_evals_jacobian = 0;  ///< ... of which for difference-quotient Jacobians
  long jac_evals = 0;           ///< Jacobian evaluations
  long err_test_fails = 0;      ///< local error test failures
  long nonlin_iters = 0;        ///< Newton iterations
  long nonlin_conv_fails = 0;   ///< Newton convergence failures
  long lin_setups = 0;          ///< linear solver setups (Newton matrix factorisations)
  long root_evals = 0;          ///< root-function (event) evaluations
  long reinits = 0;             ///< CVodeReInit calls

  CvodeStats& operator+=(const CvodeStats& o) noexcept {
    steps += o.steps; rhs_evals += o.rhs_evals; rhs_evals_jacobian += o.rhs_evals_jacobian;
    jac_evals += o.jac_evals; err_test_fails += o.err_test_fails; nonlin_iters += o.nonlin_iters;
    nonlin_conv_fails += o.nonlin_conv_fails; lin_setups += o.lin_setups; root_evals += o.root_evals;
    reinits += o.reinits;
    return *this;
  }
};

/// Name of a CVODE return flag, e.g. "CV_TOO_MUCH_WORK".
inline std::string cvode_flag_name(int flag) {
  char* s = CVodeGetReturnFlagName(static_cast<long int>(flag));  // malloc'ed by SUNDIALS
  std::string name = s ? s : "CV_UNKNOWN";
  std::free(s);
  return name;
}

namespace cvode_detail {
#if SUNDIALS_VERSION_MAJOR >= 7
inline SUNContext make_context() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(SUN_COMM_NULL, &ctx) != 0 || !ctx) throw std::runtime_error("CVODE: SUNContext_Create failed");
  return ctx;
}
#else
inline SUNContext make_context() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx) throw std::runtime_error("CVODE: SUNContext_Create failed");
  return ctx;
}
#endif
struct ContextDeleter {
  void operator()(std::remove_pointer_t<SUNContext>* c) const noexcept {
    SUNContext ctx = c;
    SUNContext_Free(&ctx);
  }
};
struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* m) const noexcept { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const noexcept { SUNLinSolFree(s); }
};
struct MemoryDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
#if SUNDIALS_VERSION_MAJOR >= 7
struct LoggerDeleter {
  void operator()(std::remove_pointer_t<SUNLogger>* l) const noexcept {
    SUNLogger logger = l;
    SUNLogger_Destroy(&logger);
  }
};
#endif
using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using Solver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter>;
using Memory = std::unique_ptr<void, MemoryDeleter>;

inline void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed: " + cvode_flag_name(flag));
}
}  // namespace cvode_detail

/// CVODE on a model with Scalar = double. Not copyable or movable (CVODE holds a pointer to it).
template <class Model>
class CvodeIntegrator {
 public:
  static_assert(std::is_same_v<typename Model::Scalar, double>, "CVODE integrates double-precision models");
  static constexpr int N = Model::kStates;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Weights = Eigen::Matrix<double, N, 1>;
  /// Root (event) functions g_i(t, x), written to g[0..n); a non-zero return aborts the run, and
  /// an exception it throws is caught and rethrown by advance().
  using RootFn = int (*)(void* ctx, double t, const State& x, double* g);

  /// Creates CVODE at (t0, x0) with input u0. atol: per-state absolute tolerances (> 0).
  /// n_roots > 0 enables root finding with `roots` (called with `root_ctx`); directions, if given,
  /// restricts each root to g increasing (+1) or decreasing (-1) through zero (0: both).
  /// Throws std::runtime_error if SUNDIALS cannot be set up (bad tolerances, no memory).
  CvodeIntegrator(const Model& model, const CvodeSettings& settings, const Weights& atol, double t0,
                  const State& x0, const Input& u0, int n_roots = 0, RootFn roots = nullptr,
                  void* root_ctx = nullptr, const int* directions = nullptr)
      : model_(model), u_(u0), root_fn_(roots), root_ctx_(root_ctx) {
    using namespace cvode_detail;
    ctx_.reset(make_context());
#if SUNDIALS_VERSION_MAJOR >= 7
    // Errors go to our handler only; warnings to a logger without output files.
    SUNLogger logger = nullptr;
    if (SUNLogger_Create(SUN_COMM_NULL, 0, &logger) == 0 && logger) {
      logger_.reset(logger);
      SUNContext_SetLogger(ctx_.get(), logger);
    }
    SUNContext_ClearErrHandlers(ctx_.get());
    SUNContext_PushErrHandler(ctx_.get(), &CvodeIntegrator::on_error, this);
#endif
    y_.reset(N_VNew_Serial(N, ctx_.get()));
    abstol_.reset(N_VNew_Serial(N, ctx_.get()));
    tmp_.reset(N_VNew_Serial(N, ctx_.get()));
    if (!y_ || !abstol_ || !tmp_) throw std::runtime_error("CVODE: N_VNew_Serial failed");
    Eigen::Map<State>(N_VGetArrayPointer(y_.get())) = x0;
    Eigen::Map<Weights>(N_VGetArrayPointer(abstol_.get())) = atol;
    mem_.reset(CVodeCreate(settings.method == CvodeMethod::bdf ? CV_BDF : CV_ADAMS, ctx_.get()));
    if (!mem_) throw std::runtime_error("CVODE: CVodeCreate failed");
    void* mem = mem_.get();
#if SUNDIALS_VERSION_MAJOR < 7
    check(CVodeSetErrHandlerFn(mem, &CvodeIntegrator::on_error, this), "CVodeSetErrHandlerFn");
#endif
    check(CVodeInit(mem, &CvodeIntegrator::rhs, t0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    check(CVodeSVtolerances(mem, settings.rtol, abstol_.get()), "CVodeSVtolerances");
    // No "t + h = t" warnings on stdout (SUNDIALS 7 builds with logging print them through the logger
    // whatever its files): a step that small ends in a status the driver reports.
    check(CVodeSetMaxHnilWarns(mem, -1), "CVodeSetMaxHnilWarns");
    A_.reset(SUNDenseMatrix(N, N, ctx_.get()));
    if (!A_) throw std::runtime_error("CVODE: SUNDenseMatrix failed");
    ls_.reset(SUNLinSol_Dense(y_.get(), A_.get(), ctx_.get()));
    if (!ls_) throw std::runtime_error("CVODE: SUNLinSol_Dense failed");
    check(CVodeSetLinearSolver(mem, ls_.get(), A_.get()), "CVodeSetLinearSolver");  // Newton (the default)
    if (settings.exact_jacobian) {
      // Only a model that casts to AutoDiff scalars can be differentiated (models/concept.hpp);
      // a system (integrate/system.hpp) may bring its own df/dx.
      if constexpr (is_differentiable_v<Model> || detail::has_own_jacobian<Model>::value)
        check(CVodeSetJacFn(mem, &CvodeIntegrator::jacobian), "CVodeSetJacFn");
      else
        throw std::invalid_argument("CVODE: an exact Jacobian needs the model's cast<T>() to AutoDiff scalars; "
                                    "use difference quotients (exact_jacobian = false)");
    }
    if (settings.max_step < std::numeric_limits<double>::infinity())
      check(CVodeSetMaxStep(mem, settings.max_step), "CVodeSetMaxStep");
    if (settings.first_step > 0.0) check(CVodeSetInitStep(mem, settings.first_step), "CVodeSetInitStep");
    if (settings.min_step > 0.0) check(CVodeSetMinStep(mem, settings.min_step), "CVodeSetMinStep");
    if (n_roots > 0) {
      check(CVodeRootInit(mem, n_roots, &CvodeIntegrator::root), "CVodeRootInit");
      if (directions) {
        dirs_.reset(new int[static_cast<std::size_t>(n_roots)]);
        for (int i = 0; i < n_roots; ++i) dirs_[static_cast<std::size_t>(i)] = directions[i];
        check(CVodeSetRootDirection(mem, dirs_.get()), "CVodeSetRootDirection");
      }
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
      n_roots_ = n_roots;
    }
    t_ = t0;
    x_ = x0;
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// A zero-order-hold update: new input u from (t, x) on; CVODE restarts there (CVodeReInit).
  void restart(double t, const State& x, const Input& u) {
    base_ += current();
    ++base_.reinits;
    u_ = u;
    Eigen::Map<State>(N_VGetArrayPointer(y_.get())) = x;
    cvode_detail::check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");
    t_ = t;
    x_ = x;
  }

  /// CVODE never steps past t_stop (CVodeSetStopTime).
  void set_stop_time(double t_stop) { cvode_detail::check(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime"); }

  /// Internal steps allowed per advance() call (CVodeSetMaxNumSteps; > 0).
  void set_max_steps(long n) { cvode_detail::check(CVodeSetMaxNumSteps(mem_.get(), n), "CVodeSetMaxNumSteps"); }

  /// CVode(tout): CV_NORMAL integrates to tout (interpolating), CV_ONE_STEP takes one internal step.
  /// Returns CVODE's flag: CV_SUCCESS, CV_TSTOP_RETURN, CV_ROOT_RETURN, or a failure (< 0), after
  /// which t() and x() are where CVODE got to and message() says why. A C++ exception thrown by a
  /// root function is rethrown here.
  int advance(double tout, bool one_step) {
    error_.clear();
    sunrealtype tret = t_;
    const int flag = CVode(mem_.get(), tout, y_.get(), &tret, one_step ? CV_ONE_STEP : CV_NORMAL);
    t_ = tret;
    x_ = Eigen::Map<const State>(N_VGetArrayPointer(y_.get()));
    if (pending_) {
      std::exception_ptr e = pending_;
      pending_ = nullptr;
      std::rethrow_exception(e);
    }
    return flag;
  }

  /// x(t) for t within the last internal step, from CVODE's interpolating polynomial (CVodeGetDky).
  State dense(double t) const {
    if (t == t_) return x_;
    if (CVodeGetDky(mem_.get(), t, 0, tmp_.get()) != CV_SUCCESS) return x_;
    return Eigen::Map<const State>(N_VGetArrayPointer(tmp_.get()));
  }

  /// After CV_ROOT_RETURN: found[i] = +1 / -1 if root i was crossed with g increasing / decreasing, else 0.
  void roots_found(int* found) const { CVodeGetRootInfo(mem_.get(), found); }

  double t() const noexcept { return t_; }
  const State& x() const noexcept { return x_; }
  long steps() const noexcept {
    long n = 0;
    CVodeGetNumSteps(mem_.get(), &n);
    return base_.steps + n;
  }
  /// Counters summed over every restart.
  CvodeStats stats() const noexcept {
    CvodeStats s = base_;
    s += current();
    return s;
  }
  /// The last error CVODE reported (empty if none).
  const std::string& message() const noexcept { return error_; }
  /// Warnings CVODE issued (not printed).
  long warnings() const noexcept { return warnings_; }

 private:
  CvodeStats current() const noexcept {
    CvodeStats s;
    void* mem = mem_.get();
    long nfe = 0, nfe_ls = 0;
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinRhsEvals(mem, &nfe_ls);
    CVodeGetNumJacEvals(mem, &s.jac_evals);
    CVodeGetNumErrTestFails(mem, &s.err_test_fails);
    CVodeGetNumNonlinSolvIters(mem, &s.nonlin_iters);
    CVodeGetNumNonlinSolvConvFails(mem, &s.nonlin_conv_fails);
    CVodeGetNumLinSolvSetups(mem, &s.lin_setups);
    if (n_roots_ > 0) CVodeGetNumGEvals(mem, &s.root_evals);
    s.rhs_evals = nfe + nfe_ls;
    s.rhs_evals_jacobian = nfe_ls;
    return s;
  }

  // --- C callbacks: never throw -------------------------------------------------------------------
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(data);
    const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
    Eigen::Map<State> xd(N_VGetArrayPointer(ydot));
    xd = detail::rhs(self->model_, t, x, self->u_);
    if (detail::rhs_failed(self->model_)) return -1;  // the system gave up: CV_RHSFUNC_FAIL, no retries
    return xd.allFinite() ? 0 : 1;  // > 0: recoverable, CVODE retries with a smaller step
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                      N_Vector) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(data);
    try {
      const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
      Eigen::Matrix<double, N, N> A;
      if constexpr (detail::has_own_jacobian<Model>::value) {
        if (!self->model_.jacobian(t, x, self->u_, A)) return detail::rhs_failed(self->model_) ? -1 : 1;
      } else if constexpr (is_differentiable_v<Model>) {
        A = state_jacobian(self->model_, x, self->u_, t);
      } else {
        return -1;  // not reached: CVodeSetJacFn is only called for the two cases above
      }
      if (!A.allFinite()) return 1;
      Eigen::Map<Eigen::Matrix<double, N, N>>(SUNDenseMatrix_Data(J)) = A;  // both column-major, ld = N
      return 0;
    } catch (...) {
      return -1;
    }
  }

  static int root(sunrealtype t, N_Vector y, sunrealtype* g, void* data) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(data);
    try {
      const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
      return self->root_fn_(self->root_ctx_, t, x, g);
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  void record_error(const char* function, const char* msg) noexcept {
    try {
      error_ = std::string(function ? function : "CVODE") + ": " + (msg ? msg : "");
    } catch (...) {
    }
  }
#if SUNDIALS_VERSION_MAJOR >= 7
  static void on_error(int, const char* func, const char*, const char* msg, SUNErrCode, void* data,
                       SUNContext) noexcept {
    static_cast<CvodeIntegrator*>(data)->record_error(func, msg);
  }
#else
  static void on_error(int code, const char*, const char* function, char* msg, void* data) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(data);
    if (code == CV_WARNING) {
      ++self->warnings_;
      return;
    }
    self->record_error(function, msg);
  }
#endif


 private:
  const Model& model_;
  Input u_;
  RootFn root_fn_;
  void* root_ctx_;
  int n_roots_ = 0;
  double t_ = 0.0;
  State x_;
  CvodeStats base_;
  std::string error_;
  long warnings_ = 0;
  std::exception_ptr pending_;
  // Destroyed in reverse order: CVODE memory first, then the solver objects, the context last
  // (and, in SUNDIALS 7, our logger after the context that refers to it).
#if SUNDIALS_VERSION_MAJOR >= 7
  std::unique_ptr<std::remove_pointer_t<SUNLogger>, cvode_detail::LoggerDeleter> logger_;
#endif
  cvode_detail::Context ctx_;
  cvode_detail::Vector y_, abstol_, tmp_;
  cvode_detail::Matrix A_;
  cvode_detail::Solver ls_;
  std::unique_ptr<int[]> dirs_;
  cvode_detail::Memory mem_;
};

}  // namespace quadcopter
