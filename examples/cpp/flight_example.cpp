// Builds against the *installed* quadcopter package: the section 5.2 integrated PD follows the
// section 5.1 jounce plan (0.671 m along x in 6 s), controller evaluated at every RK4 stage.
#include <cmath>
#include <cstdio>

#include <quadcopter/quadcopter.hpp>

int main() {
  const quadcopter::Params<double> p;
  const quadcopter::NewtonEuler<double> model{p};
  quadcopter::IntegratedPdController controller{p, quadcopter::luukkonen_integrated_pd_plan()};

  quadcopter::SimulateOptions opt;
  opt.t_final = 12.0;
  opt.dt = 1e-3;
  opt.control = quadcopter::ControlMode::continuous;
  const auto tr = quadcopter::simulate(model, model.hover_state(), controller, opt);
  const auto goal = controller.plan().final_position();
  const double miss = (tr.x.bottomRows(1).leftCols(3).transpose() - goal).norm();
  std::printf("integrated PD: %s, %ld steps, final x = %.4f m (plan %.4f m), miss %.1e m\n",
              quadcopter::to_string(tr.status), tr.steps, tr.x(tr.x.rows() - 1, 0), goal[0], miss);
  return tr.ok() && miss < 5e-3 ? 0 : 1;
}
