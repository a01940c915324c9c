#include "test_support.hpp"

using namespace qct;

TEST_CASE("Params defaults are Luukkonen (2011) Table 1", "[params]") {
  const Params<double> p;
  CHECK(p.g == 9.81);
  CHECK(p.m == 0.468);
  CHECK(p.l == 0.225);
  CHECK(p.k == 2.980e-6);
  CHECK(p.b == 1.140e-7);
  CHECK(p.I_M == 3.357e-5);
  CHECK(p.Ixx == 4.856e-3);
  CHECK(p.Iyy == 4.856e-3);
  CHECK(p.Izz == 8.801e-3);
  CHECK(p.Ax == 0.25);
  CHECK(p.Ay == 0.25);
  CHECK(p.Az == 0.25);
  CHECK(std::isinf(p.omega_max));
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("Params::validate names the offending field", "[params]") {
  using Catch::Matchers::Contains;
  Params<double> p;
  p.m = 0.0;
  CHECK_THROWS_WITH(p.validate(), Contains("m [kg]"));
  p = Params<double>{};
  p.Ixx = -1.0;
  CHECK_THROWS_WITH(p.validate(), Contains("Ixx"));
  p = Params<double>{};
  p.k = std::nan("");
  CHECK_THROWS_WITH(p.validate(), Contains("k ["));
  p = Params<double>{};
  p.Az = -0.1;
  CHECK_THROWS_WITH(p.validate(), Contains("Az"));
  p = Params<double>{};
  p.omega_max = 0.0;
  CHECK_THROWS_WITH(p.validate(), Contains("omega_max"));
  p = Params<double>{};
  p.Izz = 1.0;  // larger than Ixx + Iyy: no rigid body has these principal moments
  CHECK_THROWS_WITH(p.validate(), Contains("triangle inequality"));
  // Zero gravity, drag and rotor inertia are allowed: they switch terms off.
  CHECK_NOTHROW(free_body_params().validate());
  CHECK_THROWS_AS(NewtonEuler<double>(Params<double>{0.0}), std::invalid_argument);
}

TEST_CASE("Params::cast keeps every value", "[params]") {
  Params<double> p;
  p.m = 0.5;
  p.omega_max = 900.0;
  const Params<float> f = p.cast<float>();
  CHECK(f.m == 0.5f);
  CHECK(f.omega_max == 900.0f);
  CHECK(f.Izz == static_cast<float>(p.Izz));
  CHECK(std::isinf(Params<double>{}.cast<float>().omega_max));
}
