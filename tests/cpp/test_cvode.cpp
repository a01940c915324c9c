// SUNDIALS CVODE (BDF and Adams, Newton + dense linear solver): accuracy against tolerance on a
// smooth manoeuvre and on Luukkonen's section 3, exact vs difference-quotient Jacobians, events by
// CVodeRootInit, zero-order-hold restarts (CVodeReInit), failures with the partial result, silence
// on stderr, no leaks, and allocation-free stepping (also of RK45). Built only with quadcopter::cvode.
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include <quadcopter/cvode.hpp>

#include "section3_reference.hpp"
#include "counting_new.hpp"
#include "test_support.hpp"

using namespace qct;
using Catch::Matchers::Contains;
using quadcopter::Method;
using quadcopter::SimulateOptions;
using quadcopter::Status;

namespace {

const Input kSmoothInput(630, 605, 612, 640);

SimulateOptions cvode_options(Method m, double rtol, double t_final, double dt) {
  SimulateOptions opt;
  opt.method = m;
  opt.rtol = rtol;
  opt.atol = 1e-3 * rtol;
  opt.t_final = t_final;
  opt.dt = dt;
  return opt;
}

State smooth_reference(double t_final) {  // RK4 in long double at h = 1e-4
  const NewtonEuler<long double> model(Params<double>{}.cast<long double>());
  quadcopter::StateVector<long double> x = generic_state().cast<long double>();
  const quadcopter::RotorSpeeds<long double> u = kSmoothInput.cast<long double>();
  const int n = static_cast<int>(std::lround(t_final / 1e-4));
  for (int i = 0; i < n; ++i) x = quadcopter::rk4_step(model, x, u, 1e-4L);
  return x.cast<double>();
}


/// Everything written to stderr (fd 2) while fn runs.
template <class F>
std::string capture_stderr(F&& fn) {
  std::fflush(stderr);
  char path[] = "/tmp/quadcopter_stderr_XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  const int saved = dup(2);
  dup2(fd, 2);
  fn();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::string out;
  lseek(fd, 0, SEEK_SET);
  char buf[256];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fd);
  unlink(path);
  return out;
}

struct FreeFall {  // from rest, drag, no thrust: closed form
  Params<double> p;
  double z0 = 10.0;
  double z(double t) const { return z0 - p.m * p.g / p.Az * (t - p.m / p.Az * (1 - std::exp(-p.Az * t / p.m))); }
  double vz(double t) const { return -p.m * p.g / p.Az * (1 - std::exp(-p.Az * t / p.m)); }
  double time_at(double height) const {
    double t = 1.0;
    for (int i = 0; i < 60; ++i) t -= (z(t) - height) / vz(t);
    return t;
  }
};

}  // namespace

TEST_CASE("CVODE error falls with rtol and stays within 100 rtol (smooth manoeuvre)", "[cvode]") {
  REQUIRE(quadcopter::kHasCvode);
  const NewtonEuler<double> model;
  const State ref = smooth_reference(1.0);
  for (Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    double prev = 1.0;
    for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      const auto tr = quadcopter::simulate(model, generic_state(), quadcopter::constant_input(kSmoothInput),
                                           cvode_options(m, rtol, 1.0, 0.01));
      REQUIRE(tr.ok());
      const double err = rel_err(State(tr.x.row(tr.x.rows() - 1).transpose()), ref);
      INFO(quadcopter::to_string(m) << " rtol " << rtol << ": error " << err << " in " << tr.steps << " steps");
      CHECK(err < prev);
      CHECK(err < 100 * rtol);
      CHECK(tr.stats.reinits == 0);  // a constant input never restarts
      prev = err;
    }
  }
}

TEST_CASE("CVODE error falls with rtol and stays within 100 rtol (section 3, restarts at the breakpoints)", "[cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  for (Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    double prev = 1.0;
    for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      const auto tr = quadcopter::simulate(model, State::Zero().eval(), sched, cvode_options(m, rtol, 2.0, 0.01));
      REQUIRE(tr.ok());
      REQUIRE(tr.t.size() == 201);
      const double err = section3_error(tr);
      INFO(quadcopter::to_string(m) << " rtol " << rtol << ": error " << err << " in " << tr.steps << " steps, "
                                    << tr.stats.rhs_evals << " rhs evals");
      CHECK(err < prev);
      CHECK(err < 100 * rtol);
      CHECK(tr.stats.input_updates == 8);
      CHECK(tr.stats.reinits == 7);  // CVodeReInit at 0.25, 0.5, ..., 1.75
      prev = err;
    }
  }
}

TEST_CASE("CVODE BDF with the exact Jacobian needs fewer rhs evaluations than with difference quotients", "[cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  for (double rtol : {1e-6, 1e-10}) {
    SimulateOptions opt = cvode_options(Method::cvode_bdf, rtol, 2.0, 0.01);
    const auto ex = quadcopter::simulate(model, State::Zero().eval(), sched, opt);
    opt.jacobian = quadcopter::Jacobian::finite_difference;
    const auto fd = quadcopter::simulate(model, State::Zero().eval(), sched, opt);
    REQUIRE(ex.ok());
    REQUIRE(fd.ok());
    const auto &a = ex.stats, &b = fd.stats;
    INFO("rtol " << rtol << ": exact " << a.steps << " steps " << a.rhs_evals << " rhs " << a.jac_evals
                 << " jac; fd " << b.steps << " steps " << b.rhs_evals << " rhs (" << b.rhs_evals_jacobian
                 << " for the Jacobian) " << b.jac_evals << " jac");
    CHECK(a.jac_evals > 0);
    CHECK(b.jac_evals > 0);
    CHECK(a.rhs_evals_jacobian == 0);
    CHECK(b.rhs_evals_jacobian >= 12 * b.jac_evals);  // one evaluation per column
    CHECK(a.rhs_evals < b.rhs_evals);
    CHECK(a.nonlin_iters > 0);
    CHECK(a.lin_setups >= a.jac_evals);
    CHECK(a.steps == ex.steps);
    CHECK((ex.x.row(ex.x.rows() - 1) - fd.x.row(fd.x.rows() - 1)).lpNorm<Eigen::Infinity>() < 100 * rtol);
  }
}

TEST_CASE("CVODE locates free-fall ground contact and a checkpoint (CVodeRootInit)", "[cvode][events]") {
  const FreeFall ff;
  const NewtonEuler<double> model(ff.p);
  State x0 = State::Zero();
  x0[quadcopter::idx::z] = ff.z0;
  for (Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    SimulateOptions opt = cvode_options(m, 1e-10, 5.0, 0.1);
    opt.atol = 1e-12;
    opt.events.push_back(quadcopter::Event::crossing("climb through 5 m", quadcopter::idx::z, 5.0, +1, true));
    opt.events.push_back(quadcopter::Event::crossing("checkpoint", quadcopter::idx::z, 5.0, -1, false));
    opt.events.push_back(quadcopter::Event::crossing("ground", quadcopter::idx::z, 0.0, -1, true));
    const auto tr = quadcopter::simulate(model, x0, quadcopter::constant_input(Input::Zero().eval()), opt);
    CHECK(tr.status == Status::event);
    REQUIRE(tr.events.size() == 2);
    const auto &cp = tr.events[0], &gr = tr.events[1];
    const double t_cp = ff.time_at(5.0), t_gr = ff.time_at(0.0);
    INFO(quadcopter::to_string(m) << ": checkpoint " << cp.t - t_cp << " s off, ground " << gr.t - t_gr << " s off");
    CHECK(cp.name == "checkpoint");
    CHECK(cp.direction == -1);
    CHECK(gr.name == "ground");
    CHECK(std::abs(cp.t - t_cp) < 1e-7);  // the integration error at rtol 1e-10 over |vz| ~ 10 m/s
    CHECK(std::abs(gr.t - t_gr) < 1e-7);
    CHECK(std::abs(gr.x[quadcopter::idx::z]) < 1e-9);
    CHECK(gr.x[quadcopter::idx::vz] == Approx(ff.vz(t_gr)).epsilon(1e-7));
    CHECK(tr.t[tr.t.size() - 1] == gr.t);
    CHECK(tr.stats.root_evals > 0);
  }
}

TEST_CASE("CVODE event functions that throw propagate their exception", "[cvode][events]") {
  const NewtonEuler<double> model;
  SimulateOptions opt = cvode_options(Method::cvode_bdf, 1e-6, 1.0, 0.01);
  quadcopter::Event e;
  e.name = "boom";
  e.g = [](double t, const quadcopter::Event::StateRef&) -> double {
    if (t > 0.1) throw std::runtime_error("from the event function");
    return 1.0;
  };
  opt.events.push_back(e);
  CHECK_THROWS_WITH(quadcopter::simulate(model, model.hover_state(), quadcopter::constant_input(model.hover_input()), opt),
                    Contains("from the event function"));
}

TEST_CASE("CVODE samples a feedback law every control_dt like a fixed-step run aligned to the updates", "[cvode][zoh]") {
  const NewtonEuler<double> model;
  const double wh = model.hover_input()[0];
  auto law = [&](double, const State& x) {
    return Input(Input::Constant(wh + 40.0 * (1.0 - x[quadcopter::idx::z]) - 25.0 * x[quadcopter::idx::vz]));
  };
  SimulateOptions f;
  f.method = Method::rk4;
  f.t_final = 1.0;
  f.dt = 1e-4;
  f.control_dt = 0.01;
  f.record_every = 500;
  const auto ref = quadcopter::simulate(model, model.hover_state(), law, f);
  for (Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    SimulateOptions opt = cvode_options(m, 1e-10, 1.0, 0.05);
    opt.control_dt = 0.01;
    const auto tr = quadcopter::simulate(model, model.hover_state(), law, opt);
    REQUIRE(tr.ok());
    CHECK(tr.stats.input_updates == 100);
    CHECK(tr.stats.reinits == 99);
    REQUIRE(tr.t.size() == ref.t.size());
    const double err = (tr.x - ref.x).lpNorm<Eigen::Infinity>();
    INFO(quadcopter::to_string(m) << ": max deviation from the aligned fixed-step run " << err);
    CHECK(err < 1e-7);
  }
}

TEST_CASE("CVODE too much work keeps the samples and says where it stopped", "[cvode][errors]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  // Output every 0.5 s: the budget runs out inside a CVode call, which returns CV_TOO_MUCH_WORK.
  SimulateOptions opt = cvode_options(Method::cvode_bdf, 1e-8, 2.0, 0.5);
  opt.max_steps = 40;
  std::string err_out;
  quadcopter::Trajectory<double> tr;
  err_out = capture_stderr([&] { tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p), opt); });
  CHECK(err_out.empty());  // CVODE's own message is captured, not printed
  CHECK(tr.status == Status::too_much_work);
  CHECK_THAT(tr.message, Contains("CVODE returned CV_TOO_MUCH_WORK") && Contains("mxstep"));
  CHECK(tr.steps == 40);
  REQUIRE(tr.t.size() == 2);  // t = 0 and the state reached
  const double t_reached = tr.t[tr.t.size() - 1];
  CHECK(t_reached > 0.0);
  CHECK(t_reached < 0.5);
  std::ostringstream os;
  os << "at t = " << t_reached << " s";
  CHECK_THAT(tr.message, Contains(os.str()));
  CHECK(tr.x.row(1).allFinite());
  // With a fine output grid the budget can also run out between two calls: same status.
  opt.dt = 0.01;
  opt.max_steps = 60;
  tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p), opt);
  CHECK(tr.status == Status::too_much_work);
  CHECK_THAT(tr.message, Contains("CV_TOO_MUCH_WORK") && Contains("max_steps = 60"));
  CHECK(tr.steps == 60);
  CHECK(tr.t.size() > 5);
  for (Eigen::Index k = 1; k < tr.t.size(); ++k) CHECK(tr.t[k] > tr.t[k - 1]);
}

TEST_CASE("CVODE stops at the Euler singularity or fails cleanly, without printing", "[cvode][errors]") {
  const NewtonEuler<double> model;
  State x0 = model.hover_state();
  x0[quadcopter::idx::q] = 3.0;
  for (Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    quadcopter::Trajectory<double> tr;
    const std::string out = capture_stderr([&] {
      tr = quadcopter::simulate(model, x0, quadcopter::constant_input(Input::Zero().eval()),
                                cvode_options(m, 1e-8, 2.0, 0.01));
    });
    INFO(quadcopter::to_string(m) << ": " << quadcopter::to_string(tr.status) << ": " << tr.message);
    CHECK(out.empty());
    CHECK_FALSE(tr.ok());
    CHECK((tr.status == Status::euler_singularity || tr.status == Status::solver_error));
    CHECK(tr.t[tr.t.size() - 1] == Approx(M_PI / 6).margin(0.02));
  }
}

TEST_CASE("CvodeIntegrator reports bad tolerances as errors, not crashes", "[cvode][errors]") {
  const NewtonEuler<double> model;
  quadcopter::CvodeSettings s;
  s.rtol = -1.0;
  const Eigen::Matrix<double, 12, 1> atol = Eigen::Matrix<double, 12, 1>::Constant(1e-9);
  std::string out = capture_stderr([&] {
    CHECK_THROWS_WITH(quadcopter::CvodeIntegrator<NewtonEuler<double>>(model, s, atol, 0.0, generic_state(), kSmoothInput),
                      Contains("CVodeSVtolerances") && Contains("CV_ILL_INPUT"));
  });
  CHECK(out.empty());
  CHECK(quadcopter::cvode_flag_name(CV_TOO_MUCH_WORK) == "CV_TOO_MUCH_WORK");
}

TEST_CASE("Repeated CVODE runs do not leak", "[cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  SimulateOptions opt = cvode_options(Method::cvode_bdf, 1e-6, 2.0, 0.05);
  opt.events.push_back(quadcopter::Event::crossing("ground", quadcopter::idx::z, -1.0, -1));
  auto run = [&] { return quadcopter::simulate(model, State::Zero().eval(), sched, opt); };
  run();
#if defined(__GLIBC__)
  const std::size_t before = mallinfo2().uordblks;  // bytes in use, SUNDIALS' C allocations included
  for (int i = 0; i < 200; ++i) REQUIRE(run().ok());
  const std::size_t after = mallinfo2().uordblks;
  INFO("heap in use before " << before << " after " << after);
  CHECK(after <= before + 4096);
#else
  for (int i = 0; i < 200; ++i) REQUIRE(run().ok());
#endif
}

TEST_CASE("RK45 and CVODE steps do not allocate, a run allocates the same for any length", "[cvode][alloc]") {
  const NewtonEuler<double> model;
  const Eigen::Matrix<double, 12, 1> atol = Eigen::Matrix<double, 12, 1>::Constant(1e-10);
  quadcopter::Rk45Settings rs;
  rs.rtol = 1e-8;
  quadcopter::Rk45<NewtonEuler<double>> rk(model, rs, atol);
  quadcopter::CvodeSettings cs;
  cs.rtol = 1e-8;
  quadcopter::CvodeIntegrator<NewtonEuler<double>> cv(model, cs, atol, 0.0, generic_state(), kSmoothInput);
  cv.set_stop_time(1.0);
  cv.set_max_steps(100000);
  REQUIRE(rk.start(0.0, generic_state(), kSmoothInput, 1.0) == quadcopter::Rk45Status::ok);
  State acc = State::Zero();
  const long before = qct_alloc::count.load();
  while (rk.t() < 1.0) {
    REQUIRE(rk.step(1.0) == quadcopter::Rk45Status::ok);
    acc += rk.dense(0.5 * (rk.t() + rk.t_prev()));
  }
  while (cv.t() < 1.0) {
    REQUIRE(cv.advance(1.0, true) >= 0);
    acc += cv.dense(cv.t());
  }
  CHECK(qct_alloc::count.load() - before == 0);
  CHECK(rel_err(rk.x(), cv.x()) < 1e-6);
  CHECK(acc.allFinite());

  // Whole runs: allocations are set-up only, independent of the number of steps.
  const auto sched = quadcopter::luukkonen_open_loop_schedule(Params<double>{});
  for (Method m : {Method::rk45, Method::cvode_bdf}) {
    auto count = [&](double rtol) {
      SimulateOptions opt = cvode_options(m, rtol, 2.0, 0.01);
      const long b = qct_alloc::count.load();
      const auto tr = quadcopter::simulate(model, State::Zero().eval(), sched, opt);
      REQUIRE(tr.ok());
      return std::make_pair(qct_alloc::count.load() - b, tr.steps);
    };
    const auto [a1, s1] = count(1e-5);
    const auto [a2, s2] = count(1e-10);
    INFO(quadcopter::to_string(m) << ": " << a1 << " allocations for " << s1 << " steps, " << a2 << " for " << s2);
    CHECK(s2 > 3 * s1);
    CHECK(a1 == a2);
  }
}

TEST_CASE("CVODE BDF integrates fast motors (stiff) in far fewer steps than rk45, to the same answer", "[cvode][motors]") {
  // tau_m = 0.2 ms puts eigenvalues at -5000/s next to the body's slow ones: stiff. BDF with the
  // exact (AutoDiff) Jacobian of WithMotors steps on the slow time scale; rk45 is held by stability.
  Params<double> p;
  p.tau_m = 2e-4;
  p.omega_max = 900.0;
  const quadcopter::WithMotors<NewtonEuler<double>> m(p);
  const Input cmd(640, 600, 640, 600);
  SimulateOptions opt;
  opt.t_final = 1.0;
  opt.dt = 0.1;
  opt.rtol = 1e-8;
  opt.atol = 1e-8;
  auto run = [&](Method method) {
    opt.method = method;
    const auto tr = quadcopter::simulate(m, m.hover_state(), [&](double, const auto&) { return cmd; }, opt);
    REQUIRE(tr.status == Status::success);
    return tr;
  };
  const auto bdf = run(Method::cvode_bdf), rk = run(Method::rk45);
  CHECK(rel_err(bdf.x.row(bdf.x.rows() - 1), rk.x.row(rk.x.rows() - 1)) < 1e-6);
  CHECK(bdf.stats.steps * 5 < rk.stats.steps);
}
