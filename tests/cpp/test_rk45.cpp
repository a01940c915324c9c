// Dormand-Prince 5(4): fixed-step order, dense output, accuracy against tolerance on a smooth
// manoeuvre and on Luukkonen's section-3 schedule, events, zero-order-hold restarts, failures with
// the partial result, output grids and option validation. Eigen only (no SUNDIALS).
#include <vector>

#include "section3_reference.hpp"
#include "compiled_once.hpp"  // the open-loop and Schedule runs compiled once; first
#include "test_support.hpp"

using namespace qct;
using Catch::Matchers::Contains;
using quadcopter::Method;
using quadcopter::SimulateOptions;
using quadcopter::Status;

namespace {

const Input kSmoothInput(630, 605, 612, 640);

template <class Scalar, class Step>
quadcopter::StateVector<Scalar> fly_fixed(Step step, double h, double t_final) {
  const NewtonEuler<Scalar> model(Params<double>{}.cast<Scalar>());
  quadcopter::StateVector<Scalar> x = generic_state().cast<Scalar>();
  const quadcopter::RotorSpeeds<Scalar> u = kSmoothInput.cast<Scalar>();
  const int n = static_cast<int>(std::lround(t_final / h));
  for (int i = 0; i < n; ++i) x = step(model, x, u, Scalar(h));
  return x;
}

const auto kRk4 = [](const auto& m, const auto& x, const auto& u, auto h) { return quadcopter::rk4_step(m, x, u, h); };
const auto kDp5 = [](const auto& m, const auto& x, const auto& u, auto h) { return quadcopter::dp5_step(m, x, u, h); };

/// Tight reference of the smooth manoeuvre: RK4 in long double at h = 1e-4 (error ~1e-16).
State smooth_reference(double t_final) { return fly_fixed<long double>(kRk4, 1e-4, t_final).cast<double>(); }


SimulateOptions rk45_options(double rtol, double t_final, double dt) {
  SimulateOptions opt;
  opt.method = Method::rk45;
  opt.rtol = rtol;
  opt.atol = 1e-3 * rtol;  // states are O(1): absolute control well below the relative one
  opt.t_final = t_final;
  opt.dt = dt;
  return opt;
}

// Free fall from rest with drag and no thrust: vz = -(m g/Az)(1 - e^{-Az t/m}),
// z = z0 - (m g/Az)(t - (m/Az)(1 - e^{-Az t/m})).
struct FreeFall {
  Params<double> p;
  double z0 = 10.0;
  double z(double t) const { return z0 - p.m * p.g / p.Az * (t - p.m / p.Az * (1 - std::exp(-p.Az * t / p.m))); }
  double vz(double t) const { return -p.m * p.g / p.Az * (1 - std::exp(-p.Az * t / p.m)); }
  double time_at(double height) const {  // Newton on the closed form
    double t = 1.0;
    for (int i = 0; i < 60; ++i) t -= (z(t) - height) / vz(t);
    return t;
  }
  State x0() const {
    State x = State::Zero();
    x[quadcopter::idx::z] = z0;
    return x;
  }
};

}  // namespace

TEST_CASE("DP5 with fixed steps converges with order 5 on a smooth manoeuvre", "[rk45]") {
  const State ref = smooth_reference(1.0);
  const double e1 = (fly_fixed<double>(kDp5, 0.025, 1.0) - ref).norm();
  const double e2 = (fly_fixed<double>(kDp5, 0.0125, 1.0) - ref).norm();
  const double e3 = (fly_fixed<double>(kDp5, 0.00625, 1.0) - ref).norm();
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(std::log2(e1 / e2) == Approx(5.0).margin(0.15));
  CHECK(std::log2(e2 / e3) == Approx(5.0).margin(0.15));
}

TEST_CASE("RK45 dense output is exact at the step ends and locally of order 5 inside", "[rk45]") {
  const NewtonEuler<double> model;
  const Eigen::Matrix<double, 12, 1> atol = Eigen::Matrix<double, 12, 1>::Constant(1e-3);
  quadcopter::Rk45Settings s;
  s.rtol = 1e-3;  // loose, so that the first step of size h is accepted
  double prev_err = 0.0;
  for (double h : {0.04, 0.02, 0.01}) {
    s.first_step = h;
    s.max_step = h;
    quadcopter::Rk45<NewtonEuler<double>> rk(model, s, atol);
    REQUIRE(rk.start(0.0, generic_state(), kSmoothInput, 1.0) == quadcopter::Rk45Status::ok);
    REQUIRE(rk.step(1.0) == quadcopter::Rk45Status::ok);
    REQUIRE(rk.t() == Approx(h));
    CHECK(rk.dense(rk.t()) == rk.x());
    CHECK(rk.dense(0.0) == generic_state());
    // The interpolant at 0.3 h against 64 fixed DP5 sub-steps (error ~1e-19).
    State ref = generic_state();
    for (int i = 0; i < 64; ++i) ref = quadcopter::dp5_step(model, ref, kSmoothInput, 0.3 * h / 64);
    const double err = (rk.dense(0.3 * h) - ref).norm();
    INFO("h = " << h << " interpolation error " << err);
    if (prev_err > 0.0) CHECK(std::log2(prev_err / err) == Approx(5.0).margin(0.5));
    prev_err = err;
  }
}

TEST_CASE("RK45 error falls with rtol and stays within 100 rtol on a smooth manoeuvre", "[rk45]") {
  const NewtonEuler<double> model;
  const State ref = smooth_reference(1.0);
  double prev = 1.0;
  for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    const auto tr = quadcopter::simulate(model, generic_state(), quadcopter::constant_input(kSmoothInput),
                                         rk45_options(rtol, 1.0, 0.01));
    REQUIRE(tr.ok());
    const double err = rel_err(State(tr.x.row(tr.x.rows() - 1).transpose()), ref);
    INFO("rtol " << rtol << ": error " << err << " in " << tr.steps << " steps");
    CHECK(err < prev);
    CHECK(err < 100 * rtol);
    prev = err;
  }
}

TEST_CASE("RK45 error falls with rtol and stays within 100 rtol on Luukkonen's section 3", "[rk45]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  double prev = 1.0;
  long prev_steps = 0;
  for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    const auto tr = quadcopter::simulate(model, State::Zero().eval(), sched, rk45_options(rtol, 2.0, 0.01));
    REQUIRE(tr.ok());
    REQUIRE(tr.t.size() == 201);
    const double err = section3_error(tr);
    INFO("rtol " << rtol << ": error " << err << " in " << tr.steps << " steps");
    CHECK(err < prev);
    CHECK(err < 100 * rtol);
    CHECK(tr.steps > prev_steps);
    prev = err;
    prev_steps = tr.steps;
  }
}

TEST_CASE("RK45 counts its work honestly", "[rk45]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p),
                                       rk45_options(1e-8, 2.0, 0.01));
  REQUIRE(tr.ok());
  const auto& s = tr.stats;
  // 6 new stages per attempted step (FSAL), plus f(x0) and the starting-step probe, plus f(x) at
  // every restart.
  CHECK(s.rhs_evals == 6 * (s.steps + s.err_test_fails) + 2 + s.reinits);
  CHECK(s.steps == tr.steps);
  CHECK(s.jac_evals == 0);
  CHECK(s.input_updates == 8);  // t = 0 and the seven breakpoints inside (0, 2)
  CHECK(s.reinits == 7);
}

TEST_CASE("RK45 locates free-fall ground contact and a checkpoint within tolerance", "[rk45][events]") {
  const FreeFall ff;
  const NewtonEuler<double> model(ff.p);
  SimulateOptions opt = rk45_options(1e-10, 5.0, 0.1);
  opt.atol = 1e-12;
  opt.events.push_back(quadcopter::Event::crossing("climb through 5 m", quadcopter::idx::z, 5.0, +1, true));
  opt.events.push_back(quadcopter::Event::crossing("checkpoint", quadcopter::idx::z, 5.0, -1, false));
  opt.events.push_back(quadcopter::Event::crossing("ground", quadcopter::idx::z, 0.0, -1, true));
  const auto tr = quadcopter::simulate(model, ff.x0(), quadcopter::constant_input(Input::Zero().eval()), opt);
  CHECK(tr.status == Status::event);
  CHECK(tr.ok());
  CHECK_THAT(tr.message, Contains("ground"));
  REQUIRE(tr.events.size() == 2);  // the rising-only event never fires
  const auto& cp = tr.events[0];
  const auto& gr = tr.events[1];
  CHECK(cp.name == "checkpoint");
  CHECK(cp.index == 1);
  CHECK(cp.direction == -1);
  CHECK(gr.index == 2);
  const double t_cp = ff.time_at(5.0), t_gr = ff.time_at(0.0);
  INFO("checkpoint " << cp.t << " vs " << t_cp << ", ground " << gr.t << " vs " << t_gr);
  CHECK(std::abs(cp.t - t_cp) < 1e-9);
  CHECK(std::abs(gr.t - t_gr) < 1e-9);
  CHECK(std::abs(gr.x[quadcopter::idx::z]) < 1e-12);  // the root of the interpolant, to round-off
  CHECK(gr.x[quadcopter::idx::vz] == Approx(ff.vz(t_gr)).epsilon(1e-9));
  // The run ends at the event: output grid up to it, then the event sample.
  CHECK(tr.t[tr.t.size() - 1] == gr.t);
  CHECK(tr.t[tr.t.size() - 2] == Approx(1.6));
  CHECK(tr.stats.root_evals > 3 * tr.steps);
}

TEST_CASE("RK45 zero-order hold: constants never restart, schedules restart at changes only", "[rk45][zoh]") {
  const NewtonEuler<double> model;
  const double wh = model.hover_input()[0];
  const auto c = quadcopter::simulate(model, generic_state(), quadcopter::constant_input(kSmoothInput),
                                      rk45_options(1e-8, 1.0, 0.0));
  CHECK(c.stats.input_updates == 1);
  CHECK(c.stats.reinits == 0);
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> w(3, 4);
  w.row(0).setConstant(wh);
  w.row(1).setConstant(wh);  // a breakpoint without a jump: sampled, no restart
  w.row(2).setConstant(wh + 10);
  const quadcopter::Schedule<double> sched({0.0, 0.5, 1.0}, w);
  const auto s = quadcopter::simulate(model, model.hover_state(), sched, rk45_options(1e-8, 1.5, 0.0));
  REQUIRE(s.ok());
  CHECK(s.stats.input_updates == 3);
  CHECK(s.stats.reinits == 1);
  // Hover until 1.0 exactly, then climb: a step lands on the jump.
  bool has_one = false;
  for (Eigen::Index k = 0; k < s.t.size(); ++k) {
    if (s.t[k] <= 1.0) CHECK(std::abs(s.x(k, quadcopter::idx::z)) < 1e-12);
    has_one = has_one || s.t[k] == 1.0;
  }
  CHECK(has_one);
  CHECK(s.x(s.t.size() - 1, quadcopter::idx::z) > 0.01);
}

TEST_CASE("RK45 samples a feedback law every control_dt like a fixed-step run aligned to the updates", "[rk45][zoh]") {
  const NewtonEuler<double> model;
  const double wh = model.hover_input()[0];
  long calls = 0;
  // Altitude hold towards z = 1 m: the input depends on the state, so it must be sampled.
  auto law = [&](double, const State& x) {
    ++calls;
    return Input(Input::Constant(wh + 40.0 * (1.0 - x[quadcopter::idx::z]) - 25.0 * x[quadcopter::idx::vz]));
  };
  SimulateOptions opt = rk45_options(1e-11, 1.0, 0.05);
  opt.control_dt = 0.01;
  const auto a = quadcopter::simulate(model, model.hover_state(), law, opt);
  REQUIRE(a.ok());
  CHECK(a.stats.input_updates == 100);
  CHECK(calls == 100);
  CHECK(a.stats.reinits == 99);
  SimulateOptions f;
  f.method = Method::rk4;
  f.t_final = 1.0;
  f.dt = 1e-4;
  f.control_dt = 0.01;  // sampled every 100 steps
  f.record_every = 500;
  const auto b = quadcopter::simulate(model, model.hover_state(), law, f);
  REQUIRE(b.ok());
  CHECK(b.stats.input_updates == 100);
  REQUIRE(a.t.size() == b.t.size());
  for (Eigen::Index k = 0; k < a.t.size(); ++k) {
    CHECK(a.t[k] == Approx(b.t[k]).margin(1e-15));
    CHECK((a.x.row(k) - b.x.row(k)).lpNorm<Eigen::Infinity>() < 1e-9);
    CHECK((a.u.row(k) - b.u.row(k)).lpNorm<Eigen::Infinity>() < 1e-7);
  }
  CHECK(a.x(a.t.size() - 1, quadcopter::idx::z) > 0.3);  // it did climb
  // control_dt = 0 samples a feedback law every output interval dt, as a fixed-step run of that dt would.
  opt.control_dt = 0.0;
  const auto d = quadcopter::simulate(model, model.hover_state(), law, opt);
  CHECK(d.stats.input_updates == 20);
}

TEST_CASE("RK45 output: the fixed-step grid, one sample per step, or t_eval", "[rk45]") {
  const NewtonEuler<double> model;
  auto hover = quadcopter::constant_input(model.hover_input());
  SimulateOptions opt = rk45_options(1e-6, 0.105, 0.01);
  opt.record_every = 3;
  const auto g = quadcopter::simulate(model, generic_state(), hover, opt);
  SimulateOptions f;
  f.method = Method::rk4;
  f.t_final = 0.105;
  f.dt = 0.01;
  f.record_every = 3;
  const auto r = quadcopter::simulate(model, generic_state(), hover, f);
  REQUIRE(g.t.size() == r.t.size());
  for (Eigen::Index k = 0; k < g.t.size(); ++k) CHECK(g.t[k] == r.t[k]);
  CHECK((g.x - r.x).lpNorm<Eigen::Infinity>() < 1e-5);

  opt.dt = 0.0;
  opt.record_every = 1;
  const auto n = quadcopter::simulate(model, generic_state(), hover, opt);
  REQUIRE(n.ok());
  CHECK(n.t.size() == n.steps + 1);
  CHECK(n.t[n.t.size() - 1] == 0.105);
  for (Eigen::Index k = 1; k < n.t.size(); ++k) CHECK(n.t[k] > n.t[k - 1]);

  opt.t_eval = {0.0125, 0.05, 0.1};
  const auto e = quadcopter::simulate(model, generic_state(), hover, opt);
  REQUIRE(e.t.size() == 3);
  CHECK(e.t[0] == 0.0125);
  CHECK(e.t[2] == 0.1);
  f.record_every = 1;
  const auto r1 = quadcopter::simulate(model, generic_state(), hover, f);
  CHECK((e.x.row(1) - r1.x.row(5)).lpNorm<Eigen::Infinity>() < 1e-5);
  CHECK((e.x.row(2) - r1.x.row(10)).lpNorm<Eigen::Infinity>() < 1e-5);
}

TEST_CASE("RK45 reports too much work with the partial trajectory", "[rk45][errors]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  SimulateOptions opt = rk45_options(1e-10, 2.0, 0.01);
  opt.max_steps = 10;
  const auto tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p), opt);
  CHECK(tr.status == Status::too_much_work);
  CHECK_FALSE(tr.ok());
  CHECK_THAT(tr.message, Contains("max_steps = 10") && Contains("t = "));
  CHECK(tr.steps == 10);
  REQUIRE(tr.t.size() > 2);
  const double t_reached = tr.t[tr.t.size() - 1];
  CHECK(t_reached > 0.0);
  CHECK(t_reached < 2.0);
  for (Eigen::Index k = 1; k < tr.t.size(); ++k) CHECK(tr.t[k] > tr.t[k - 1]);
}

TEST_CASE("RK45 stops at the Euler singularity like the fixed-step loop", "[rk45][errors]") {
  const NewtonEuler<double> model;
  State x0 = model.hover_state();
  x0[quadcopter::idx::q] = 3.0;
  const auto tr = quadcopter::simulate(model, x0, quadcopter::constant_input(Input::Zero().eval()),
                                       rk45_options(1e-8, 2.0, 0.01));
  CHECK(tr.status == Status::euler_singularity);
  CHECK_THAT(tr.message, Contains("singularity"));
  // theta = 3 t reaches 90 deg at pi/6: reported at the end of the step that crossed it.
  const double t_end = tr.t[tr.t.size() - 1];
  CHECK(t_end > M_PI / 6);
  CHECK(t_end < M_PI / 6 + 0.01);
}

TEST_CASE("RK45 works for a float model", "[rk45]") {
  const NewtonEuler<float> mf(Params<double>{}.cast<float>());
  SimulateOptions opt = rk45_options(1e-5, 1.0, 0.1);
  const auto tr = quadcopter::simulate(mf, quadcopter::StateVector<float>(generic_state().cast<float>()),
                                       quadcopter::constant_input(quadcopter::RotorSpeeds<float>(kSmoothInput.cast<float>())), opt);
  REQUIRE(tr.ok());
  CHECK(rel_err(State(tr.x.row(10).transpose().cast<double>()), smooth_reference(1.0)) < 1e-4);
}

TEST_CASE("Brent's method finds a bracketed root to the tolerance", "[rk45]") {
  long calls = 0;
  auto f = [&](double t) { ++calls; return std::cos(t); };
  const double r = quadcopter::find_root(f, 0.0, 2.0, 1.0, std::cos(2.0), 1e-15);
  CHECK(std::abs(r - M_PI / 2) < 1e-15);
  CHECK(calls < 20);
}

TEST_CASE("Variable-step options are validated before anything runs", "[rk45][errors]") {
  const NewtonEuler<double> model;
  const auto hover = quadcopter::constant_input(model.hover_input());
  auto run = [&](const SimulateOptions& o) { return quadcopter::simulate(model, model.hover_state(), hover, o); };
  SimulateOptions o = rk45_options(1e-6, 1.0, 0.01);
  o.rtol = 0.0;
  CHECK_THROWS_WITH(run(o), Contains("rtol"));
  o.rtol = std::nan("");
  CHECK_THROWS_AS(run(o), std::invalid_argument);
  o = rk45_options(1e-6, 1.0, 0.01);
  o.atol = -1.0;
  CHECK_THROWS_WITH(run(o), Contains("atol"));
  o.atol = 1e-9;
  o.atol_state = {1e-9, 1e-9, 1e-9};
  CHECK_THROWS_WITH(run(o), Contains("atol_state has 3 values"));
  o.atol_state.assign(12, 1e-9);
  o.atol_state[4] = 0.0;
  CHECK_THROWS_WITH(run(o), Contains("atol[4]"));
  o = rk45_options(1e-6, 1.0, 0.01);
  o.max_steps = 0;
  CHECK_THROWS_WITH(run(o), Contains("max_steps"));
  o = rk45_options(1e-6, 1.0, 0.01);
  o.max_step = 0.0;
  CHECK_THROWS_WITH(run(o), Contains("max_step"));
  o = rk45_options(1e-6, 1.0, 0.01);
  o.t_eval = {0.5, 0.2};
  CHECK_THROWS_WITH(run(o), Contains("strictly increasing"));
  o.t_eval = {0.5, 2.0};
  CHECK_THROWS_WITH(run(o), Contains("t_eval[1]"));
  o = rk45_options(1e-6, 1.0, -0.01);
  CHECK_THROWS_WITH(run(o), Contains("output interval dt"));
  o = rk45_options(1e-6, 1.0, 0.01);
  o.events.push_back(quadcopter::Event::crossing("ground", quadcopter::idx::z, 0.0, 2));
  CHECK_THROWS_WITH(run(o), Contains("direction"));
  CHECK_THROWS_WITH(quadcopter::Event::crossing("bad", 12, 0.0), Contains("state index 12"));
  o = rk45_options(1e-6, 1.0, 0.01);
  o.method = Method::rk4;
  o.events.push_back(quadcopter::Event::crossing("ground", quadcopter::idx::z, 0.0));
  CHECK_THROWS_WITH(run(o), Contains("variable-step"));
  o = rk45_options(1e-6, 1.0, 0.0);  // a feedback law needs a sampling period
  CHECK_THROWS_WITH(quadcopter::simulate(model, model.hover_state(),
                                         [&](double, const State&) { return model.hover_input(); }, o),
                    Contains("control_dt"));
  CHECK(quadcopter::method_from_string("cvode") == Method::cvode_bdf);
  CHECK(quadcopter::method_from_string("cvode-adams") == Method::cvode_adams);
  CHECK(std::string(quadcopter::to_string(Method::rk45)) == "rk45");
  CHECK_THROWS_WITH(quadcopter::method_from_string("rk5"), Contains("rk45, cvode-bdf, cvode-adams"));
  if (!quadcopter::kHasCvode) {  // this executable is built without SUNDIALS
    o = rk45_options(1e-6, 1.0, 0.01);
    o.method = Method::cvode_bdf;
    CHECK_THROWS_WITH(run(o), Contains("SUNDIALS"));
  }
}
