// The bindings' type-erased model view (src/bindings/sim/erased_model.hpp), which every Python
// simulate() and rk4_step / euler_step runs on: each method gives the model's own simulate() bits,
// statuses and messages (a singular pitch, an infeasible rotor command, a non-unit quaternion), and
// CVODE's exact Newton matrices are the model's linearize (same steps and Jacobian evaluations).
// Also the engine's side of it (models/concept.hpp): traits read through the instance, and a model
// that brings its own linearization().
#include <string>

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <quadcopter/quadcopter.hpp>

#include "sim/erased_model.hpp"

namespace {

using namespace quadcopter;

template <class A, class B>
void same_run(const A& a, const B& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.message == b.message);
  CHECK(a.steps == b.steps);
  CHECK(a.stats.rhs_evals == b.stats.rhs_evals);
  CHECK(a.stats.jac_evals == b.stats.jac_evals);
  CHECK(a.stats.nonlin_iters == b.stats.nonlin_iters);
  REQUIRE(a.t.size() == b.t.size());
  CHECK(a.t == b.t);
  CHECK(a.x == b.x);
  CHECK(a.u == b.u);
}

/// Every method on `model` and on its erased view, from x0 with the constant input u (and, for
/// CVODE, both Jacobians).
template <class M>
void same_as_model(const M& model, const typename M::State& x0, const typename M::Input& u, double t_final) {
  const qcb::ErasedModelOf<M> erased(model);
  static_assert(is_differentiable_v<qcb::ErasedModelOf<M>> && has_singularity_v<qcb::ErasedModelOf<M>>);
  for (const Method method : kMethods) {
#if !QUADCOPTER_CVODE_ENABLED
    if (method == Method::cvode_bdf || method == Method::cvode_adams) continue;
#endif
    for (const Jacobian jac : {Jacobian::exact, Jacobian::finite_difference}) {
      SimulateOptions opt;
      opt.t_final = t_final;
      opt.dt = is_variable_step(method) ? 0.01 : 1e-3;
      opt.method = method;
      opt.jacobian = jac;
      INFO(to_string(method) << (jac == Jacobian::exact ? " exact" : " fd"));
      same_run(simulate(model, x0, u, opt), simulate(erased, x0, u, opt));
    }
  }
}

}  // namespace

TEST_CASE("erased model view: the model's own runs, bit for bit", "[erased][simulate]") {
  const Params<double> p;
  SECTION("Newton-Euler, flying and reaching the pitch singularity") {
    const NewtonEuler<double> ne(p);
    StateVector<double> x0 = ne.hover_state();
    x0[3] = 0.3;
    same_as_model(ne, x0, ne.hover_input() * 1.01, 0.5);
    x0[7] = 1.2;
    x0[10] = 5.0;  // pitching up through theta = 90 deg
    const auto run = simulate(qcb::ErasedModelOf<NewtonEuler<double>>(ne), x0, ne.hover_input(),
                              SimulateOptions{});
    CHECK(run.status == Status::euler_singularity);
    same_as_model(ne, x0, ne.hover_input(), 0.5);
  }
  SECTION("an infeasible rotor command") {
    Params<double> q;
    q.omega_max = 700.0;
    const NewtonEuler<double> ne(q);
    same_as_model(ne, ne.hover_state(), ne.hover_input() * 1.2, 0.2);
  }
  SECTION("the quaternion model with motors (17 states, a saturating input)") {
    Params<double> q;
    q.tau_m = 0.03;
    const WithMotors<NewtonEulerQuaternion<double>> model(q);
    typename WithMotors<NewtonEulerQuaternion<double>>::State x0 = model.hover_state();
    x0[3] = 0.2;
    same_as_model(model, x0, model.hover_input() * 1.05, 0.5);
    // The view refuses what the model refuses, with its message.
    x0[6] = 2.0;  // |q| != 1
    const qcb::ErasedModelOf<WithMotors<NewtonEulerQuaternion<double>>> erased(model);
    std::string a, b;
    try {
      validate_initial_state(model, x0);
    } catch (const std::invalid_argument& e) {
      a = e.what();
    }
    try {
      validate_initial_state(erased, x0);
    } catch (const std::invalid_argument& e) {
      b = e.what();
    }
    CHECK(!a.empty());
    CHECK(a == b);
  }
  SECTION("the steps and the Jacobians") {
    const EulerLagrange<double> el(p);
    const qcb::ErasedModelOf<EulerLagrange<double>> erased(el);
    StateVector<double> x = StateVector<double>::Zero();
    x[2] = 1.0;
    x[6] = 0.1;
    x[9] = 0.3;
    const Eigen::Vector4d u = Eigen::Vector4d::Constant(600.0);
    CHECK(rk4_step(erased, 0.0, x, u, 1e-3) == rk4_step(el, x, u, 1e-3));
    CHECK(euler_step(erased, 0.0, x, u, 1e-3) == euler_step(el, x, u, 1e-3));
    CHECK(linearize(erased, x, u).A == linearize(el, x, u).A);
    CHECK(linearize(erased, x, u).B == linearize(el, x, u).B);
    CHECK(erased.kStateNames == EulerLagrange<double>::kStateNames);
    CHECK(erased.singularity_measure(x) == EulerLagrange<double>::singularity_measure(x));
  }
}
