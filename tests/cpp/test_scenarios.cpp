#include "test_support.hpp"

using namespace qct;
using quadcopter::idx::phi;
using quadcopter::idx::psi;
using quadcopter::idx::theta;
using quadcopter::idx::z;

TEST_CASE("Luukkonen section 3: the open-loop manoeuvre reproduces the reported outcomes", "[scenarios]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  quadcopter::SimulateOptions opt;
  opt.t_final = 2.0;
  opt.dt = 1e-4;  // the paper's step
  const auto tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p), opt);
  REQUIRE(tr.ok());
  REQUIRE(tr.t.size() == 20001);
  auto at = [&](double t) { return State(tr.x.row(static_cast<Eigen::Index>(std::lround(t / opt.dt))).transpose()); };
  const double deg = 180.0 / M_PI;
  // "the quadcopter ascended 0.1 meters in the first 0.5 seconds"
  CHECK(at(0.5)[z] == Approx(0.10).margin(0.005));
  // "after 0.5 seconds in roll motion the roll angle phi had increased approx. 25 degrees"
  CHECK((at(1.0)[phi] - at(0.5)[phi]) * deg == Approx(25.0).margin(1.0));
  // "... the quadcopter accelerated in the direction of the negative y-axis"
  CHECK(at(1.0)[quadcopter::idx::vy] < -0.1);
  // "the pitch angle theta had increased approximately 22 degrees" and x accelerates positively
  CHECK((at(1.5)[theta] - at(1.0)[theta]) * deg == Approx(22.0).margin(1.0));
  CHECK(at(1.5)[quadcopter::idx::vx] > 0.1);
  // "the yaw angle psi increases approximately 10 degrees"
  CHECK((at(2.0)[psi] - at(1.5)[psi]) * deg == Approx(10.0).margin(1.0));
  // "the deviations of the roll and pitch angles ... the quadcopter ... is descending"
  CHECK(at(2.0)[quadcopter::idx::vz] < 0.0);
  // Thrust stays close to hover throughout (within the climb step).
  const double wh = quadcopter::hover_speed(p);
  CHECK((tr.u.array() - wh).abs().maxCoeff() <= 53.0 + 1e-9);
}
