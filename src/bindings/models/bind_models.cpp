#include "models/bind_model.hpp"
#include "bound_models.hpp"

#include <quadcopter/models/motors.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>

namespace qcb {

namespace {

/// derivative_from_wrench and hover_state of a rigid-body model (models/rigid_body_model.hpp: Euler
/// angles or a quaternion), and a quaternion attitude's NORM_TOLERANCE, NORM_GAIN and normalize_state.
template <class Model>
void def_rigid_body_extras(py::class_<Model>& c) {
  using MState = typename Model::State;
  constexpr bool kQuaternion = std::is_same_v<typename Model::AttitudePolicy, quadcopter::QuaternionAttitude<double>>;
  c.def(
       "derivative_from_wrench",
       [](const Model& self, const ArrayLike& x, double thrust, const ArrayLike& tau_B, double spin_sum) {
         const Vec3 tau = to_vector<3>(tau_B, "tau_B");
         if (!std::isfinite(thrust)) throw py::value_error("thrust must be finite");
         if (!std::isfinite(spin_sum)) throw py::value_error("spin_sum must be finite");
         return MState(self.derivative_from_wrench(to_state<Model>(x, "x", &self), quadcopter::Wrench<double>{thrust, tau},
                                                   spin_sum));
       },
       py::arg("x"), py::arg("thrust"), py::arg("tau_B"), py::arg("spin_sum") = 0.0, R"doc(
State derivative driven directly by thrust [N] along z_B and body torques ``tau_B`` (3,) [N m];
``spin_sum`` = sum_i s_i w_i [rad/s] feeds the gyroscopic term (0: none).
)doc")
      .def(
          "hover_state",
          [](const Model& self, const ArrayLike& position, double psi) {
            return MState(self.hover_state(to_vector<3>(position, "position"), to_finite(psi, "psi")));
          },
          py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("psi") = 0.0,
          kQuaternion ? "Hover equilibrium state at ``position`` with yaw ``psi`` (q = (cos(psi/2), 0, 0, sin(psi/2)))."
                      : "Hover equilibrium state at ``position`` with yaw ``psi``.");
  if constexpr (kQuaternion) {
    c.attr("NORM_TOLERANCE") = Model::kNormTolerance;
    c.attr("NORM_GAIN") = Model::kNormGain;
    c.def(
        "normalize_state",
        [](const Model& self, const ArrayLike& x) {
          MState s = to_vector<Model::kStates>(x, "x");
          if (s.template segment<4>(quadcopter::qidx::quaternion).squaredNorm() == 0.0)
            throw py::value_error("x: the quaternion is zero and has no direction to normalise");
          self.normalize_state(s);
          return s;
        },
        py::arg("x"), "A copy of ``x`` with its quaternion divided by its norm (the projection simulate applies).");
  }
}

/// The class of a registry root model that has no hand-written one above (the test-only
/// RegistryProbe): the shared API, a rigid body's extras, a docstring made from its type.
template <class Model>
void def_generic_root(py::module_& m, const char* name) {
  static_assert(quadcopter::has_state_names_v<Model>, "a registry model names its states (kStateNames)");
  std::string states;
  for (std::size_t i = 0; i < Model::kStateNames.size(); ++i) states += std::string(i ? ", " : "") + Model::kStateNames[i];
  const std::string doc = std::string(name) + R"doc( (a model of the registry, bound_models.hpp, without a hand-written class).

State ``x`` ()doc" + std::to_string(Model::kStates) + ",): " + states + R"doc( (``STATE_NAMES``).
Input ``omega`` (4,): rotor speeds [rad/s].

Parameters
----------
params : Params, optional
    Physical parameters; Luukkonen's Table 1 by default. Copied and validated.
)doc";
  py::class_<Model> c(m, name, doc.c_str());
  def_model_api(c);
  if constexpr (quadcopter::has_attitude_policy_v<Model>) def_rigid_body_extras(c);
}

}  // namespace

/// The model `Base` with first-order motors (models/motors.hpp) as the class `name`.
template <class Base>
void def_with_motors(py::module_& m, const char* name) {
  using Motored = quadcopter::WithMotors<Base>;
  const std::string base_name = py::str(py::type::of<Base>().attr("__name__"));
  const int base_states = Base::kStates;
  const std::string doc = base_name + R"doc( with first-order motors (models/motors.hpp): the rotor speeds are states
and the input is the *commanded* speeds, ``w_dot = (clip(w_cmd, omega_min, omega_max) - w) / tau_m``.

State ``x`` ()doc" + std::to_string(base_states + 4) + ",): the " + std::to_string(base_states) + " " + base_name +
                          R"doc( states, then the rotor speeds ``w1 .. w4`` [rad/s]
(``STATE_NAMES``). Input ``omega`` (4,): commanded rotor speeds [rad/s]; any finite command is valid
(the motors saturate it). With ``params.motor_gain > 0`` the input is a normalised command ``u``
(e.g. PWM / 65535) instead, each motor driven towards ``motor_offset + motor_gain * u`` (what
``quadcopter.sysid`` identifies; a Controller's rotor speeds are converted by
``command_for_speeds``). ``)doc" + base_name + R"doc((params, motors=True)`` builds one. See
docs/motors-and-se3.md.

Parameters
----------
params : Params, optional
    Physical parameters, including ``tau_m`` [s], ``omega_min`` and ``omega_max`` [rad/s], and the
    command map ``motor_offset``, ``motor_gain`` [rad/s].
)doc";
  py::class_<Motored> c(m, name, doc.c_str());
  def_model_api(c);
  c.def(
      "hover_state",
      [](const Motored& self, const ArrayLike& position, double psi) {
        return typename Motored::State(self.hover_state(to_vector<3>(position, "position"), to_finite(psi, "psi")));
      },
      py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("psi") = 0.0,
      "Hover equilibrium at ``position`` with yaw ``psi``, the rotors at hover speed.");
  c.def(
       "command_for_speeds",
       [](const Motored& self, const ArrayLike& omega) { return Input(self.command_for_speeds(to_vector<4>(omega, "omega"))); },
       py::arg("omega"),
       "The input that commands rotor speeds ``omega`` (4,) [rad/s]: ``omega`` itself, or with a command map "
       "(``params.motor_gain > 0``) the normalised command ``(omega - motor_offset) / motor_gain``.")
      .def_property_readonly("commands_normalised", &Motored::commands_normalised,
                             "True when the input is a normalised command (``params.motor_gain > 0``), False "
                             "when it is the commanded rotor speeds [rad/s].");
}

void bind_models(py::module_& m) {
  py::list names;
  for (const char* n : quadcopter::kStateNames) names.append(n);
  m.attr("STATE_NAMES") = py::tuple(names);
  m.attr("ROTOR_SPIN") = py::make_tuple(quadcopter::kRotorSpin[0], quadcopter::kRotorSpin[1],
                                        quadcopter::kRotorSpin[2], quadcopter::kRotorSpin[3]);

  py::class_<Model> ne(m, "NewtonEuler", R"doc(
Newton-Euler quadrotor model (Luukkonen 2011, eq. 4, 10, 11, 21).

State ``x`` (12,): position (x, y, z) and velocity (vx, vy, vz) in the world frame (z up) [m, m/s],
ZYX Euler angles (phi, theta, psi) [rad], body rates (p, q, r) [rad/s]. Input ``omega`` (4,): rotor
speeds [rad/s]. See ``STATE_NAMES`` and the README for the rotor layout and spin directions.

Parameters
----------
params : Params, optional
    Physical parameters; Luukkonen's Table 1 by default. Copied and validated.
)doc");
  def_model_api(ne);
  def_rigid_body_extras(ne);

  using EL = quadcopter::EulerLagrange<double>;
  py::class_<EL> el(m, "EulerLagrange", R"doc(
Euler-Lagrange quadrotor model (Luukkonen 2011, eq. 13-20, with the generalised torques W^T tau_B).

State ``x`` (12,): position and velocity in the world frame, ZYX Euler angles (phi, theta, psi) and
their rates (phi_dot, theta_dot, psi_dot) — not body rates. Same drag and gyroscopic terms as
``NewtonEuler``, so both describe the same motion; convert with ``to_euler_lagrange_state`` and
``to_newton_euler_state``.
)doc");
  def_model_api(el);
  def_no_extras(el, "EulerLagrange", "the same motion; convert the state with to_newton_euler_state");

  using TP = quadcopter::TangPhelps<double>;
  py::class_<TP> tp(m, "TangPhelps", R"doc(
Tang & Phelps (2017) quadrotor model, eq. (1)-(11), faithful to the paper: 3-1-3 Euler angles
(R = Rz(psi) Rx(theta) Rz(phi)) with the paper's (ZYX) rate matrix of eq. (10), linear drag
k_d = params.Ax, its rotor numbering (1 at +y, 2 at -x, 3 at -y, 4 at +x) and torque signs, no
gyroscopic term. See docs/errata.md (TP1-TP8) for the paper's inconsistencies.
)doc");
  def_model_api(tp);
  def_no_extras(tp, "TangPhelps", "the paper's model has neither");

  m.def("to_euler_lagrange_state",
        [](const ArrayLike& x) { return State(quadcopter::to_euler_lagrange_state(to_state(x))); }, py::arg("x"),
        "Newton-Euler state (body rates) -> Euler-Lagrange state (Euler-angle rates).");
  m.def("to_newton_euler_state",
        [](const ArrayLike& x) { return State(quadcopter::to_newton_euler_state(to_state<EL>(x))); }, py::arg("x"),
        "Euler-Lagrange state (Euler-angle rates) -> Newton-Euler state (body rates).");

  using NQ = quadcopter::NewtonEulerQuaternion<double>;
  using QState = NQ::State;
  py::class_<NQ> nq(m, "NewtonEulerQuaternion", R"doc(
Newton-Euler quadrotor model with a unit-quaternion attitude: the forces and torques of
``NewtonEuler`` (the same C++ functions) without the ZYX singularity.

State ``x`` (13,): position (x, y, z) and velocity (vx, vy, vz) in the world frame (z up) [m, m/s],
the attitude as a unit Hamilton quaternion (qw, qx, qy, qz), scalar first, rotating body vectors into
the world frame (``R_WB``), and body rates (p, q, r) [rad/s]; see ``STATE_NAMES``. Input ``omega``
(4,): rotor speeds [rad/s]. Convert states with ``euler_to_quaternion_state`` and
``quaternion_to_euler_state``. Every state passed in must have ``| |q| - 1 | <= NORM_TOLERANCE``
(1e-6); ``simulate`` keeps it at 1 to rounding (docs/quaternion.md).

Parameters
----------
params : Params, optional
    Physical parameters; Luukkonen's Table 1 by default. Copied and validated.
)doc");
  def_model_api(nq);
  def_rigid_body_extras(nq);

  // The conversions, for one state (n,) or a stack of them (m, n).
  m.def(
      "euler_to_quaternion_state",
      [](const ArrayLike& x) -> py::array {
        const DoubleArray a = as_double_array(x, "x");
        if (a.ndim() == 1 && a.shape(0) == 12)
          return to_numpy(QState(quadcopter::euler_to_quaternion_state(to_vector<12>(x, "x"))));
        if (a.ndim() != 2 || a.shape(1) != 12)
          throw py::value_error("x must have shape (12,) or (n, 12), got " + shape_of(a));
        require_finite(a.data(), a.size(), "x");
        Eigen::Matrix<double, Eigen::Dynamic, 13, Eigen::RowMajor> out(a.shape(0), 13);
        for (py::ssize_t i = 0; i < a.shape(0); ++i)
          out.row(i) = quadcopter::euler_to_quaternion_state(Eigen::Map<const State>(a.data() + 12 * i)).transpose();
        return to_numpy(std::move(out));
      },
      py::arg("x"), R"doc(
NewtonEuler state(s) (12,) or (n, 12) -> NewtonEulerQuaternion state(s) (13,) or (n, 13): the same
position, velocity and body rates, the quaternion of the ZYX Euler angles (same R_WB). Defined for
every attitude, theta = +-90 deg included.
)doc");
  m.def(
      "quaternion_to_euler_state",
      [](const ArrayLike& x) -> py::array {
        const NQ model;
        const DoubleArray a = as_double_array(x, "x");
        if (a.ndim() == 1 && a.shape(0) == 13)
          return to_numpy(State(quadcopter::quaternion_to_euler_state(to_state<NQ>(x, "x", &model))));
        if (a.ndim() != 2 || a.shape(1) != 13)
          throw py::value_error("x must have shape (13,) or (n, 13), got " + shape_of(a));
        Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor> out(a.shape(0), 12);
        for (py::ssize_t i = 0; i < a.shape(0); ++i) {
          const QState row = Eigen::Map<const QState>(a.data() + 13 * i);
          try {
            model.validate_state(row);
          } catch (const std::invalid_argument& e) {
            throw py::value_error("x[" + std::to_string(i) + "]: " + e.what());
          }
          out.row(i) = quadcopter::quaternion_to_euler_state(row).transpose();
        }
        return to_numpy(std::move(out));
      },
      py::arg("x"), R"doc(
NewtonEulerQuaternion state(s) (13,) or (n, 13) -> NewtonEuler state(s) (12,) or (n, 12): ZYX Euler
angles phi, psi in [-pi, pi], theta in [-pi/2, pi/2]; q and -q give the same state. At theta = +-90
deg the angles are one valid split (NewtonEuler itself is singular there). Each quaternion must be
of unit norm (NewtonEulerQuaternion.NORM_TOLERANCE).
)doc");

  m.def("hover_speed", [](const Params& p) { p.validate(); return quadcopter::hover_speed(p); },
        py::arg("params") = Params{}, "Rotor speed of hover, sqrt(m g / 4 k) [rad/s].");
  m.def("mixer_matrix", [](const Params& p) { p.validate(); return Eigen::Matrix4d(quadcopter::mixer_matrix(p)); },
        py::arg("params") = Params{},
        "Matrix M with [T, tau_phi, tau_theta, tau_psi] = M @ omega**2, eq. (7)-(8).");
  m.def(
      "rotor_wrench",
      [](const Params& p, const ArrayLike& omega) {
        p.validate();
        const auto w = quadcopter::rotor_wrench(p, to_rotor_speeds(omega, p));
        return py::make_tuple(w.thrust, Vec3(w.tau_B));
      },
      py::arg("params"), py::arg("omega"),
      "Thrust T [N] and body torques tau_B (3,) [N m] from rotor speeds omega (4,) [rad/s], eq. (6)-(8).");
  m.def(
      "squared_rotor_speeds",
      [](const Params& p, double thrust, const ArrayLike& tau_B) {
        p.validate();
        return Input(quadcopter::squared_rotor_speeds(p, to_finite(thrust, "thrust"), to_vector<3>(tau_B, "tau_B")));
      },
      py::arg("params"), py::arg("thrust"), py::arg("tau_B"),
      "Squared rotor speeds realising thrust and torques exactly, eq. (24) corrected; may be negative.");
  m.def(
      "rotor_speeds",
      [](const Params& p, double thrust, const ArrayLike& tau_B) {
        p.validate();
        return Input(quadcopter::rotor_speeds(p, to_finite(thrust, "thrust"), to_vector<3>(tau_B, "tau_B")));
      },
      py::arg("params"), py::arg("thrust"), py::arg("tau_B"), R"doc(
Rotor speeds [rad/s] realising thrust [N] and body torques tau_B (3,) [N m], eq. (24) corrected.

Raises
------
ValueError
    If the request is infeasible (a squared speed < 0 or a speed above omega_max); the message
    names the rotor.
)doc");

  m.def("rotation_WB", [](const ArrayLike& eta) { return Eigen::Matrix3d(quadcopter::rotation_WB(to_vector<3>(eta, "eta"))); },
        py::arg("eta"), "R_WB = Rz(psi) Ry(theta) Rx(phi), eq. (3): maps body vectors to the world frame.");
  m.def(
      "quaternion_rotation_WB",
      [](const ArrayLike& q_obj) {
        const Eigen::Vector4d q = to_vector<4>(q_obj, "q");
        if (!(q.squaredNorm() > 0.0)) throw py::value_error("q must be a non-zero quaternion (qw, qx, qy, qz)");
        return Eigen::Matrix3d(quadcopter::quaternion_rotation_WB(q));
      },
      py::arg("q"),
      "R_WB of the quaternion q = (qw, qx, qy, qz) (Hamilton, scalar first), divided by |q|^2, so any non-zero\n"
      "q gives a rotation: maps body vectors to the world frame (NewtonEulerQuaternion's attitude).");
  m.def("euler_rates_to_body",
        [](const ArrayLike& eta) { return Eigen::Matrix3d(quadcopter::euler_rates_to_body(to_vector<3>(eta, "eta"))); },
        py::arg("eta"), "W_eta of eq. (4): body rates = W_eta @ Euler-angle rates.");
  m.def("body_to_euler_rates",
        [](const ArrayLike& eta) {
          const Vec3 e = to_vector<3>(eta, "eta");
          if (quadcopter::is_euler_singular(e[1])) throw py::value_error("eta: theta at the ZYX singularity");
          return Eigen::Matrix3d(quadcopter::body_to_euler_rates(e));
        },
        py::arg("eta"), "W_eta^-1 of eq. (4): Euler-angle rates = W_eta^-1 @ body rates.");

  using Linear = quadcopter::LinearModel<double>;
  py::class_<Linear> lm(m, "LinearModel", R"doc(
x_dot = A (x - x_ref) + B (v - v_h), v = omega or omega**2 (``squared_inputs``), v_h at hover:
a linear(ised) model run through the same integrators, controllers and plots.
)doc");
  lm.def(py::init([](const ArrayLike& A, const ArrayLike& B, bool squared, const Params& p) {
           return Linear(to_vector_matrix<12, 12>(A, "A"), to_vector_matrix<12, 4>(B, "B"),
                         squared ? quadcopter::InputKind::squared_rotor_speeds : quadcopter::InputKind::rotor_speeds, p);
         }),
         py::arg("A"), py::arg("B"), py::arg("squared_inputs") = false, py::arg("params") = Params{})
      .def_property_readonly("A", [](const Linear& l) { return Eigen::MatrixXd(l.A()); })
      .def_property_readonly("B", [](const Linear& l) { return Eigen::MatrixXd(l.B()); })
      .def(py::pickle(
          [](const Linear& l) {
            return py::make_tuple(Eigen::MatrixXd(l.A()), Eigen::MatrixXd(l.B()),
                                  l.input_kind() == quadcopter::InputKind::squared_rotor_speeds, Params(l.params()),
                                  State(l.reference_state()));
          },
          [](const py::tuple& t) {
            if (t.size() != 5) throw py::value_error("LinearModel: bad pickle state");
            return Linear(to_vector_matrix<12, 12>(py::object(t[0]), "A"),
                          to_vector_matrix<12, 4>(py::object(t[1]), "B"),
                          t[2].cast<bool>() ? quadcopter::InputKind::squared_rotor_speeds
                                            : quadcopter::InputKind::rotor_speeds,
                          t[3].cast<Params>(), t[4].cast<State>());
          }));
  def_model_api<false>(lm);

  // The registry's root models without a class above (a root is constructible from Params alone;
  // NewtonEulerInWindField and LinearModel are not, and bind their own), then the motored variants
  // (after their inner models; the windy ones: bind_with_wind.cpp).
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    using M = typename B::Model;
    if constexpr (!B::kVariant && std::is_constructible_v<M, const Params&>)
      if (!py::detail::get_type_info(typeid(M))) def_generic_root<M>(m, B::kName);
  });
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kMotors && !B::kWind) def_with_motors<typename Layers<typename B::Model>::Inner>(m, B::kName);
  });
}

namespace {

/// Root(params, *, motors=False, wind=None): __new__ builds the class of `variants[(motors, wind
/// given)]` (the registry's variants of Root) and __init__ the root itself when neither is asked for.
template <class Root>
void def_keywords(const py::dict& variants) {
  auto c = py::reinterpret_borrow<py::class_<Root>>(py::type::of<Root>());
  const std::string name = py::str(c.attr("__name__"));
  std::string offered;
  for (auto item : variants) {
    const auto key = py::reinterpret_borrow<py::tuple>(item.first);
    const bool motors = key[0].cast<bool>(), wind = key[1].cast<bool>();
    offered += std::string(offered.empty() ? "" : ", ") + name + "(params" + (motors ? ", motors=True" : "") +
               (wind ? ", wind=w" : "") + ")";
  }
  // Only reached with neither keyword set: __new__ has built a variant otherwise.
  c.def(py::init([name](const Params& p, bool motors, const py::object& wind) {
          if (motors || !wind.is_none())
            throw py::value_error(name + "(motors=True) and " + name + "(wind=...) are built by " + name + ".__new__");
          return Root(p);
        }),
        py::arg("params") = Params{}, py::kw_only(), py::arg("motors") = false, py::arg("wind") = py::none());
  py::object base_new = c.attr("__new__");
  auto new_ = [base_new, variants, name, offered](const py::args& args, const py::kwargs& kwargs) -> py::object {
    if (args.size() == 0) throw py::type_error(name + ".__new__(): the class is missing");
    const bool motors = kwargs.contains("motors") && py::bool_(kwargs["motors"]);
    const bool wind = kwargs.contains("wind") && !kwargs["wind"].is_none();
    if (!motors && !wind) return base_new(args[0]);
    const py::tuple key = py::make_tuple(motors, wind);
    if (!variants.contains(key))
      throw py::value_error(name + "(params" + (motors ? ", motors=True" : "") + (wind ? ", wind=w" : "") +
                            ") is not available; " + offered + (variants.size() == 1 ? " is" : " are"));
    py::tuple rest(args.size() - 1);
    for (std::size_t i = 1; i < args.size(); ++i) rest[i - 1] = args[i];
    py::dict kw;
    for (auto item : kwargs) {
      const std::string k = py::str(item.first);
      if (k != "motors" && (k != "wind" || wind)) kw[item.first] = item.second;
    }
    return variants[key](*rest, **kw);
  };
  c.attr("__new__") = py::staticmethod(py::cpp_function(
      new_, py::name("__new__"),
      "Root(params, *, motors=False, wind=None): the model, or with motors=True / a wind the registry's variant class."));
}

}  // namespace

void bind_model_keywords(py::module_& m) {
  py::list registry;
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    registry.append(py::dict(py::arg("cls") = py::type::of<typename B::Model>(), py::arg("name") = B::kName,
                             py::arg("root") = py::type::of<typename B::Root>(), py::arg("motors") = B::kMotors,
                             py::arg("wind") = B::kWind, py::arg("sensors") = B::kSensors,
                             py::arg("sensed") = B::kSensed, py::arg("steps") = B::kSteps, py::arg("batch") = B::kBatch,
                             py::arg("lqr") = B::kLqrClass == nullptr ? py::object(py::none()) : py::object(py::str(B::kLqrClass))));
    if constexpr (!B::kVariant && kHasVariants<typename B::Model>) {
      py::dict variants;
      for_each_model([&](auto v) {
        using V = decltype(v);
        if constexpr (V::kVariant && std::is_same_v<typename V::Root, typename B::Model>)
          variants[py::make_tuple(V::kMotors, V::kWind)] = py::type::of<typename V::Model>();
      });
      def_keywords<typename B::Model>(variants);
    }
  });
  // Every bound model with what the registry says of it (read by the package, e.g. to map a variant
  // to its root model): one dict per model, in registry order.
  m.attr("MODEL_REGISTRY") = py::tuple(registry);
}

}  // namespace qcb
