// Must not compile, with the static_assert's message (tests/cpp/CMakeLists.txt, test compile_fail_*):
// the motors go inside the wind, WithWind<WithMotors<M>>.
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/with_wind.hpp>

int main() {
  using Windy = quadcopter::WithWind<quadcopter::NewtonEuler<double>>;
  quadcopter::WithMotors<Windy>* wrong = nullptr;
  return sizeof(*wrong) > 0 ? 0 : 1;
}
