// Builds against the *installed* quadcopter package (see examples/cpp/CMakeLists.txt).
// Hover is an equilibrium; the section-3 manoeuvre climbs about 0.1 m in its first 0.5 s.
#include <cmath>
#include <cstdio>

#include <quadcopter/quadcopter.hpp>

int main() {
  quadcopter::Params<double> p;  // defaults = Luukkonen (2011) Table 1
  quadcopter::NewtonEuler<double> model{p};

  Eigen::Matrix<double, 12, 1> x = model.hover_state();
  const Eigen::Vector4d omega = model.hover_input();
  const Eigen::Matrix<double, 12, 1> xdot = model.derivative(x, omega);
  for (int i = 0; i < 1000; ++i) x = quadcopter::rk4_step(model, x, omega, 1e-3);

  quadcopter::SimulateOptions opt;
  opt.t_final = 0.5;
  opt.dt = 1e-4;
  const auto tr = quadcopter::simulate(model, model.hover_state(), quadcopter::luukkonen_open_loop_schedule(p), opt);

  std::printf("quadcopter %s: hover speed %.2f rad/s, |xdot| at hover %.1e, drift after 1 s %.1e m, "
              "section-3 climb %.3f m\n",
              QUADCOPTER_VERSION_STRING, omega[0], xdot.norm(), x.head<3>().norm(), tr.x(tr.x.rows() - 1, 2));
  const bool ok = xdot.norm() < 1e-12 && x.head<3>().norm() < 1e-12 && tr.ok() &&
                  std::abs(tr.x(tr.x.rows() - 1, 2) - 0.1) < 0.005;
  return ok ? 0 : 1;
}
