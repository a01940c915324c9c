#include <limits>

#include "compiled_once.hpp"  // the open-loop and Schedule runs compiled once; first
#include "test_support.hpp"

using namespace qct;
using Catch::Matchers::Contains;

TEST_CASE("simulate with a constant input matches a hand loop of rk4_step", "[simulate]") {
  const NewtonEuler<double> model;
  const Input u(630, 605, 612, 640);
  quadcopter::SimulateOptions opt;
  opt.t_final = 0.5;
  opt.dt = 1e-3;
  const auto tr = quadcopter::simulate(model, generic_state(), [&](double, const State&) { return u; }, opt);
  REQUIRE(tr.ok());
  REQUIRE(tr.t.size() == 501);
  State x = generic_state();
  for (int i = 0; i < 500; ++i) x = quadcopter::rk4_step(model, x, u, 1e-3);
  CHECK(rel_err(State(tr.x.row(500).transpose()), x) < 1e-14);
  CHECK(tr.t[500] == 0.5);
  CHECK(tr.u.row(250).transpose() == u);
  // The constant itself as the input (issue 32: an Eigen::Vector4d did not compile), fixed and
  // variable step; a dynamic vector of another size is refused.
  const auto tc = quadcopter::simulate(model, generic_state(), u, opt);
  CHECK(tc.x == tr.x);
  opt.method = quadcopter::Method::rk45;
  const auto ta = quadcopter::simulate(model, generic_state(), Eigen::VectorXd(u), opt);
  const auto tb = quadcopter::simulate(model, generic_state(), quadcopter::constant_input(u), opt);
  REQUIRE(ta.ok());
  CHECK(ta.x == tb.x);
  CHECK(ta.stats.input_updates == tb.stats.input_updates);
  CHECK_THROWS_WITH(quadcopter::simulate(model, generic_state(), Eigen::VectorXd::Ones(3), opt),
                    Contains("a constant input must have 4 entries, got 3 x 1"));
}

TEST_CASE("simulate lands exactly on t_final and thins with record_every", "[simulate]") {
  const NewtonEuler<double> model;
  quadcopter::SimulateOptions opt;
  opt.t_final = 0.105;
  opt.dt = 0.01;
  opt.record_every = 3;
  const auto tr = quadcopter::simulate(model, model.hover_state(), [&](double, const State&) {
    return model.hover_input();
  }, opt);
  REQUIRE(tr.ok());
  CHECK(tr.steps == 11);  // ten full steps and one of 5 ms
  CHECK(tr.t[tr.t.size() - 1] == 0.105);
  CHECK(tr.t.size() == 5);  // t = 0, 0.03, 0.06, 0.09 and the end
  CHECK(tr.t[1] == Approx(0.03));
}

TEST_CASE("a fixed step longer than t_final is one shortened step landing on t_final", "[simulate]") {
  const NewtonEuler<double> model;
  quadcopter::SimulateOptions opt;
  opt.t_final = 0.05;
  opt.dt = 1e9;
  const auto input = [&](double, const State&) { return Input(700, 600, 600, 600); };
  const auto tr = quadcopter::simulate(model, model.hover_state(), input, opt);
  REQUIRE(tr.ok());
  CHECK(tr.steps == 1);
  CHECK(tr.t[tr.t.size() - 1] == 0.05);
  opt.dt = 0.05;  // the same single step
  const auto ref = quadcopter::simulate(model, model.hover_state(), input, opt);
  CHECK(tr.x.bottomRows(1) == ref.x.bottomRows(1));
  CHECK((tr.x.bottomRows(1) - tr.x.topRows(1)).norm() > 1e-3);
  CHECK(quadcopter::detail::fixed_step_count(0.0, 1e-3) == 0);
  CHECK(quadcopter::detail::fixed_step_count(1e-300, 1.0) == 1);
}

TEST_CASE("should_stop cancels a run that never samples its input, fixed and variable step", "[simulate]") {
  const NewtonEuler<double> model;
  for (const auto method : {quadcopter::Method::rk4, quadcopter::Method::rk45}) {
    quadcopter::SimulateOptions opt;
    opt.method = method;
    opt.t_final = 1e4;
    opt.dt = 1e-4;
    opt.max_step = 1e-6;
    opt.max_steps = 1000000000000L;
    opt.control_dt = std::numeric_limits<double>::infinity();
    opt.record_every = 1000000;
    long polls = 0;
    opt.should_stop = [&] { return ++polls == 3; };
    const auto tr = quadcopter::simulate(model, model.hover_state(), [&](double, const State&) {
      return model.hover_input();
    }, opt);
    CHECK(tr.status == quadcopter::Status::cancelled);
    CHECK(polls == 3);
    CHECK(tr.t[tr.t.size() - 1] < 1e3);  // 3 polls 20 ms apart: far from t_final
    CHECK_THAT(tr.message, Contains("cancelled"));
  }
}

TEST_CASE("simulate follows a Schedule and reports infeasible commands with the partial run", "[simulate]") {
  Params<double> p;
  p.omega_max = 650.0;
  const NewtonEuler<double> model(p);
  const double wh = quadcopter::hover_speed(p);
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> speeds(2, 4);
  speeds.row(0).setConstant(wh);
  speeds.row(1).setConstant(660.0);
  const quadcopter::Schedule<double> sched({0.0, 0.2}, speeds);
  CHECK(sched(0.1)[0] == wh);
  CHECK(sched(0.2)[0] == 660.0);
  quadcopter::SimulateOptions opt;
  opt.t_final = 1.0;
  opt.dt = 0.01;
  const auto tr = quadcopter::simulate(model, model.hover_state(), sched, opt);
  CHECK(tr.status == quadcopter::Status::infeasible_input);
  CHECK_THAT(tr.message, Contains("rotor 1") && Contains("t = 0.2"));
  CHECK(tr.t.size() == 21);  // samples 0 .. 0.2 s kept
  CHECK(tr.x.row(20).norm() < 1e-9);
}

TEST_CASE("simulate stops at the Euler singularity and keeps the samples", "[simulate]") {
  const NewtonEuler<double> model;
  State x0 = model.hover_state();
  x0[quadcopter::idx::q] = 3.0;  // pitching up at 3 rad/s reaches 90 deg after about 0.52 s
  quadcopter::SimulateOptions opt;
  opt.t_final = 2.0;
  opt.dt = 1e-3;
  const Input u = Input::Constant(0.0);
  const auto tr = quadcopter::simulate(model, x0, [&](double, const State&) { return u; }, opt);
  CHECK(tr.status == quadcopter::Status::euler_singularity);
  CHECK_THAT(tr.message, Contains("singularity"));
  CHECK(tr.t[tr.t.size() - 1] == Approx(M_PI / 6).margin(2e-3));
  CHECK(tr.t.size() > 500);
}

TEST_CASE("simulate rejects bad options and initial states before running", "[simulate]") {
  const NewtonEuler<double> model;
  auto hover = [&](double, const State&) { return model.hover_input(); };
  quadcopter::SimulateOptions opt;
  opt.dt = 0.0;
  CHECK_THROWS_WITH(quadcopter::simulate(model, model.hover_state(), hover, opt), Contains("dt"));
  opt.dt = -1e-3;
  CHECK_THROWS_AS(quadcopter::simulate(model, model.hover_state(), hover, opt), std::invalid_argument);
  opt.dt = 1e-3;
  opt.t_final = std::nan("");
  CHECK_THROWS_WITH(quadcopter::simulate(model, model.hover_state(), hover, opt), Contains("t_final"));
  opt.t_final = 1.0;
  State bad = model.hover_state();
  bad[quadcopter::idx::vy] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(quadcopter::simulate(model, bad, hover, opt), Contains("vy"));
  bad = model.hover_state();
  bad[quadcopter::idx::theta] = M_PI / 2;
  CHECK_THROWS_WITH(quadcopter::simulate(model, bad, hover, opt), Contains("singularity"));
  CHECK_THROWS_AS(quadcopter::method_from_string("rk5"), std::invalid_argument);
}
