// Explicit instantiation for every scalar the engine supports: double, float and forward-mode
// AutoDiff. A template that does not compile for one of them fails the build here.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "test_support.hpp"

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 16, 1>>;

template struct quadcopter::Params<double>;
template struct quadcopter::Params<float>;
template struct quadcopter::Params<AD>;
template class quadcopter::NewtonEuler<double>;
template class quadcopter::NewtonEuler<float>;
template class quadcopter::NewtonEuler<AD>;
template class quadcopter::EulerLagrange<double>;
template class quadcopter::EulerLagrange<float>;
template class quadcopter::EulerLagrange<AD>;
template class quadcopter::TangPhelps<double>;
template class quadcopter::TangPhelps<float>;
template class quadcopter::TangPhelps<AD>;
template class quadcopter::WithMotors<quadcopter::NewtonEuler<double>>;
template class quadcopter::WithMotors<quadcopter::NewtonEuler<float>>;
template class quadcopter::WithMotors<quadcopter::NewtonEuler<AD>>;
template class quadcopter::NewtonEulerQuaternion<double>;
template class quadcopter::NewtonEulerQuaternion<float>;
template class quadcopter::NewtonEulerQuaternion<AD>;
template class quadcopter::WithWind<quadcopter::NewtonEuler<double>>;
template class quadcopter::WithWind<quadcopter::NewtonEuler<float>>;
template class quadcopter::WithWind<quadcopter::NewtonEuler<AD>>;
template class quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<double>, quadcopter::wind::Dryden>;
template class quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<float>, quadcopter::wind::Dryden>;
template class quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<AD>, quadcopter::wind::Dryden>;
template class quadcopter::WithWind<quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<AD>>>;
// The skeleton of both Newton-Euler models (models/rigid_body_model.hpp): a model's explicit
// instantiation above does not instantiate the members it inherits.
template class quadcopter::RigidBodyModel<quadcopter::NewtonEuler<double>, quadcopter::ZyxEulerAttitude<double>>;
template class quadcopter::RigidBodyModel<quadcopter::NewtonEuler<float>, quadcopter::ZyxEulerAttitude<float>>;
template class quadcopter::RigidBodyModel<quadcopter::NewtonEuler<AD>, quadcopter::ZyxEulerAttitude<AD>>;
template class quadcopter::RigidBodyModel<quadcopter::NewtonEulerQuaternion<double>, quadcopter::QuaternionAttitude<double>>;
template class quadcopter::RigidBodyModel<quadcopter::NewtonEulerQuaternion<float>, quadcopter::QuaternionAttitude<float>>;
template class quadcopter::RigidBodyModel<quadcopter::NewtonEulerQuaternion<AD>, quadcopter::QuaternionAttitude<AD>>;

#define QUADCOPTER_INSTANTIATE_STEPS(S)                                                              \
  template quadcopter::StateVector<S> quadcopter::euler_step(const NewtonEuler<S>&,                  \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;      \
  template quadcopter::StateVector<S> quadcopter::rk4_step(const NewtonEuler<S>&,                    \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;      \
  template quadcopter::StateVector<S> quadcopter::rk4_step(const quadcopter::EulerLagrange<S>&,      \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;      \
  template quadcopter::StateVector<S> quadcopter::rk4_step(const quadcopter::TangPhelps<S>&,         \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;      \
  template quadcopter::WithMotors<NewtonEuler<S>>::State quadcopter::rk4_step(                       \
      const quadcopter::WithMotors<NewtonEuler<S>>&, const quadcopter::WithMotors<NewtonEuler<S>>::State&, \
      const quadcopter::RotorSpeeds<S>&, const S&) noexcept;                                         \
  template quadcopter::QuaternionStateVector<S> quadcopter::rk4_step(                                  \
      const quadcopter::NewtonEulerQuaternion<S>&, const quadcopter::QuaternionStateVector<S>&,        \
      const quadcopter::RotorSpeeds<S>&, const S&) noexcept;                                           \
  template quadcopter::QuaternionStateVector<S> quadcopter::euler_step(                                \
      const quadcopter::NewtonEulerQuaternion<S>&, const quadcopter::QuaternionStateVector<S>&,        \
      const quadcopter::RotorSpeeds<S>&, const S&) noexcept;                                           \
  template quadcopter::QuaternionStateVector<S> quadcopter::euler_to_quaternion_state(                 \
      const Eigen::MatrixBase<quadcopter::StateVector<S>>&) noexcept;                                  \
  template quadcopter::StateVector<S> quadcopter::quaternion_to_euler_state(                           \
      const Eigen::MatrixBase<quadcopter::QuaternionStateVector<S>>&) noexcept;                        \
  template quadcopter::Matrix3<S> quadcopter::quaternion_rotation_WB(                                  \
      const Eigen::MatrixBase<quadcopter::Quaternion<S>>&) noexcept;                                   \
  template quadcopter::Matrix3<S> quadcopter::rotation_WB(const quadcopter::EulerTrig<S>&) noexcept; \
  template Eigen::Matrix<S, 4, 4> quadcopter::mixer_matrix(const quadcopter::Params<S>&);              \
  template quadcopter::StateVector<S> quadcopter::rk4_step(const quadcopter::WithWind<NewtonEuler<S>>&, \
      double, const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;  \
  template quadcopter::QuaternionStateVector<S> quadcopter::euler_step(                                \
      const quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<S>>&, double,                       \
      const quadcopter::QuaternionStateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;
using quadcopter::NewtonEuler;
QUADCOPTER_INSTANTIATE_STEPS(double)
QUADCOPTER_INSTANTIATE_STEPS(float)
QUADCOPTER_INSTANTIATE_STEPS(AD)

// The control laws: one templated copy each, for every scalar (the lanes in test_batch.cpp).
#define QUADCOPTER_INSTANTIATE_LAWS(S)                                                                   \
  template quadcopter::ThrustTorques<S> quadcopter::pd_law(const quadcopter::Params<S>&,                \
      const quadcopter::PdGains&, const quadcopter::PdSetpoint&, const quadcopter::StateVector<S>&) noexcept; \
  template quadcopter::RotorSpeeds<S> quadcopter::pd_rotor_speeds(const quadcopter::Params<S>&,         \
      const quadcopter::PdGains&, const quadcopter::PdSetpoint&, const quadcopter::StateVector<S>&) noexcept; \
  template quadcopter::AllocatedSpeeds<S> quadcopter::allocate_speeds(const quadcopter::Params<S>&,     \
      const S&, const quadcopter::Vector3<S>&) noexcept;                                                \
  template quadcopter::RotorSpeeds<S> quadcopter::linear_feedback(const Eigen::MatrixBase<Eigen::Matrix<S, 4, 12>>&, \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, quadcopter::InputKind, const S&, \
      const quadcopter::StateVector<S>&) noexcept;                                                      \
  template S quadcopter::wrap_angle(const S&);
QUADCOPTER_INSTANTIATE_LAWS(double)
QUADCOPTER_INSTANTIATE_LAWS(float)
QUADCOPTER_INSTANTIATE_LAWS(AD)

using namespace qct;

TEST_CASE("float model agrees with double to single precision", "[instantiation]") {
  const NewtonEuler<double> md;
  const NewtonEuler<float> mf(Params<double>{}.cast<float>());
  const State x = generic_state();
  const Input u(630, 605, 612, 640);
  const State d = md.derivative(x, u);
  const State f = mf.derivative(x.cast<float>(), u.cast<float>()).cast<double>();
  CHECK(rel_err(f, d) < 1e-5);
  const State sd = quadcopter::rk4_step(md, x, u, 1e-3);
  const State sf = quadcopter::rk4_step(mf, quadcopter::StateVector<float>(x.cast<float>()),
                                        quadcopter::RotorSpeeds<float>(u.cast<float>()), 1e-3f).cast<double>();
  CHECK(rel_err(sf, sd) < 1e-5);
}

TEST_CASE("AutoDiff through the model gives the Jacobian of central differences", "[instantiation]") {
  const NewtonEuler<AD> mad(Params<double>{}.cast<AD>());
  const NewtonEuler<double> md;
  const State x = generic_state();
  const Input u(630, 605, 612, 640);
  quadcopter::StateVector<AD> xa;
  quadcopter::RotorSpeeds<AD> ua;
  for (int i = 0; i < 12; ++i) xa[i] = AD(x[i], 16, i);
  for (int j = 0; j < 4; ++j) ua[j] = AD(u[j], 16, 12 + j);
  const auto fa = mad.derivative(xa, ua);
  Eigen::Matrix<double, 12, 16> J_ad, J_fd;
  for (int i = 0; i < 12; ++i) J_ad.row(i) = fa[i].derivatives().transpose();
  for (int j = 0; j < 16; ++j) {
    const double h = j < 12 ? 1e-6 : 1e-3;
    State xp = x, xm = x;
    Input up = u, um = u;
    if (j < 12) { xp[j] += h; xm[j] -= h; } else { up[j - 12] += h; um[j - 12] -= h; }
    J_fd.col(j) = (md.derivative(xp, up) - md.derivative(xm, um)) / (2 * h);
  }
  for (int i = 0; i < 12; ++i) CHECK(fa[i].value() == Approx(md.derivative(x, u)[i]).margin(1e-15));
  CHECK((J_ad - J_fd).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, J_fd.cwiseAbs().maxCoeff()));
}

TEST_CASE("AutoDiff through the PD law and its allocation gives the closed-loop Jacobian", "[instantiation]") {
  // The closed loop x_dot = f(x, pd(x)) differentiated through the model AND the controller: the
  // same templated code as PdController, so exact Jacobians of closed loops need no second copy.
  using AD12 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  const Params<double> p;
  const quadcopter::PdGains k;
  const quadcopter::PdSetpoint sp{0.5, Eigen::Vector3d(0.05, -0.02, 0.3)};
  const NewtonEuler<double> md(p);
  const NewtonEuler<AD12> mad(p.cast<AD12>());
  const Params<AD12> pad = p.cast<AD12>();
  State x = generic_state() * 0.2;  // near hover: the allocation is unsaturated
  auto closed = [&](const State& s) { return md.derivative(s, quadcopter::pd_rotor_speeds(p, k, sp, s)); };
  quadcopter::StateVector<AD12> xa;
  for (int i = 0; i < 12; ++i) xa[i] = AD12(x[i], 12, i);
  const auto fa = mad.derivative(xa, quadcopter::pd_rotor_speeds(pad, k, sp, xa));
  Eigen::Matrix<double, 12, 12> J_ad, J_fd;
  for (int i = 0; i < 12; ++i) J_ad.row(i) = fa[i].derivatives().transpose();
  for (int j = 0; j < 12; ++j) {
    State xp = x, xm = x;
    xp[j] += 1e-6;
    xm[j] -= 1e-6;
    J_fd.col(j) = (closed(xp) - closed(xm)) / 2e-6;
  }
  for (int i = 0; i < 12; ++i) CHECK(fa[i].value() == Approx(closed(x)[i]).margin(1e-12));
  CHECK((J_ad - J_fd).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, J_fd.cwiseAbs().maxCoeff()));
  // the PdController is this law
  quadcopter::PdController c(p, k, sp.z_d, sp.eta_d);
  CHECK(c.compute(0.0, x) == quadcopter::pd_rotor_speeds(p, k, sp, x));
}
