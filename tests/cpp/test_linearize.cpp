#include "test_support.hpp"

using namespace qct;

TEST_CASE("linearize matches central differences at a generic point", "[linearize]") {
  const NewtonEuler<double> model;
  const State x = generic_state();
  const Input u(630, 605, 612, 640);
  const auto lin = quadcopter::linearize(model, x, u);
  Eigen::Matrix<double, 12, 12> A_fd;
  Eigen::Matrix<double, 12, 4> B_fd;
  for (int j = 0; j < 12; ++j) {
    State xp = x, xm = x;
    xp[j] += 1e-6;
    xm[j] -= 1e-6;
    A_fd.col(j) = (model.derivative(xp, u) - model.derivative(xm, u)) / 2e-6;
  }
  for (int j = 0; j < 4; ++j) {
    Input up = u, um = u;
    up[j] += 1e-3;
    um[j] -= 1e-3;
    B_fd.col(j) = (model.derivative(x, up) - model.derivative(x, um)) / 2e-3;
  }
  CHECK((lin.A - A_fd).cwiseAbs().maxCoeff() < 1e-7);
  CHECK((lin.B - B_fd).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((quadcopter::state_jacobian(model, x, u) - lin.A).norm() == 0.0);
}

TEST_CASE("linearize at hover equals the closed-form hover linearisation", "[linearize]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const double wh = quadcopter::hover_speed(p);
  const auto lin = quadcopter::linearize(model, model.hover_state(), model.hover_input());
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(6, 9).setIdentity();
  A(3, 3) = -p.Ax / p.m;
  A(4, 4) = -p.Ay / p.m;
  A(5, 5) = -p.Az / p.m;
  A(3, 7) = p.g;   // pitch tilts thrust towards +x
  A(4, 6) = -p.g;  // roll tilts thrust towards -y
  Eigen::Matrix<double, 12, 4> B = Eigen::Matrix<double, 12, 4>::Zero();
  B.row(5).setConstant(2 * p.k * wh / p.m);
  const double r = 2 * p.l * p.k * wh;
  B(9, 1) = -r / p.Ixx;
  B(9, 3) = r / p.Ixx;
  B(10, 0) = -r / p.Iyy;
  B(10, 2) = r / p.Iyy;
  B.row(11) << 1, -1, 1, -1;
  B.row(11) *= 2 * p.b * wh / p.Izz;
  CHECK((lin.A - A).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((lin.B - B).cwiseAbs().maxCoeff() < 1e-12);
  // With squared speeds as inputs the columns scale by 1 / (2 w_h).
  const auto sq = quadcopter::linearize_squared_inputs(model, model.hover_state(), model.hover_input());
  CHECK((sq.B - B / (2 * wh)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK_THROWS_AS(quadcopter::linearize_squared_inputs(model, model.hover_state(), Input::Zero().eval()),
                  std::domain_error);
}
