"""
Compiled core of the quadcopter dynamics engine (C++ / Eigen, bound with pybind11).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Allocation', 'CHECKPOINT_WIND_SEED', 'CONTROL_MODES', 'CheckpointController', 'ComplementaryEstimator', 'Controller', 'ControllerCommand', 'EigenvalueInfo', 'EulerLagrange', 'Event', 'FIXED_STEP_METHODS', 'FeedforwardController', 'FlatReference', 'FlipReference', 'FrozenParams', 'HAS_CVODE', 'HoverReference', 'Imu', 'IntegratedPdController', 'IntegratedPdGains', 'JounceAxis', 'JounceTrajectory', 'LemniscateReference', 'LinearModel', 'LqrController', 'LqrControllerEulerLagrange', 'LqrControllerLinear', 'LqrControllerTangPhelps', 'MODEL_REGISTRY', 'Magnetometer', 'NewtonEuler', 'NewtonEulerInWindField', 'NewtonEulerQuaternion', 'NewtonEulerQuaternionWithMotors', 'NewtonEulerQuaternionWithMotorsWithWind', 'NewtonEulerQuaternionWithWind', 'NewtonEulerWithMotors', 'NewtonEulerWithWind', 'Params', 'PdController', 'PdGains', 'PositionSensor', 'ROTOR_SPIN', 'RegistryProbe', 'SCENARIO_SPECS', 'STATE_NAMES', 'Schedule', 'Se3Controller', 'Se3Gains', 'SensedController', 'SimulateOptions', 'SolverStats', 'StabilityReport', 'TangPhelps', 'VARIABLE_STEP_METHODS', 'WindConstant', 'WindDryden', 'WindField', 'WindGust', 'WindSum', 'allocate', 'batch_isa', 'batch_isa_levels', 'batch_lanes', 'body_to_euler_rates', 'controllability_matrix', 'design_hover_lqr', 'euler_rates_to_body', 'euler_step', 'euler_to_quaternion_state', 'hover_speed', 'linear_response', 'lqr', 'luukkonen_checkpoint_wind', 'luukkonen_checkpoints', 'luukkonen_feedforward_plan', 'luukkonen_integrated_pd_plan', 'luukkonen_open_loop_schedule', 'luukkonen_pd_initial_state', 'matrix_rank', 'mixer_matrix', 'quaternion_rotation_WB', 'quaternion_to_euler_state', 'rate_control', 'rk4_step', 'rotation_WB', 'rotor_speeds', 'rotor_wrench', 'set_batch_isa', 'squared_rotor_speeds', 'stability', 'tang_phelps_lqr_controller', 'tang_phelps_printed_linearization', 'tang_phelps_printed_model', 'tilt_thrust', 'to_euler_lagrange_state', 'to_newton_euler_state']
class Params:
    """
    Physical parameters of the quadrotor (SI units). Defaults are Luukkonen (2011), Table 1.
    
    Parameters
    ----------
    m : float
        Mass. [kg]
    g : float
        Gravitational acceleration; 0 turns gravity off. [m/s^2]
    l : float
        Arm length, rotor hub to centre of mass. [m]
    k : float
        Lift constant, f_i = k w_i^2. [N s^2/rad^2]
    b : float
        Rotor drag-torque constant, tau_i = b w_i^2. [N m s^2/rad^2]
    I_M : float
        Rotor moment of inertia; 0 turns the gyroscopic term off. [kg m^2]
    Ixx : float
        Body principal inertia about x_B. [kg m^2]
    Iyy : float
        Body principal inertia about y_B. [kg m^2]
    Izz : float
        Body principal inertia about z_B. [kg m^2]
    Ax : float
        Linear drag coefficient along x_W, eq. (21). [kg/s]
    Ay : float
        Linear drag coefficient along y_W, eq. (21). [kg/s]
    Az : float
        Linear drag coefficient along z_W, eq. (21). [kg/s]
    omega_max : float
        Rotor speed limit; +inf (the default) is unbounded. [rad/s]
    omega_min : float
        Lowest rotor speed of a motor (models with motors). [rad/s]
    tau_m : float
        Motor time constant, w_dot = (w_cmd - w) / tau_m (models with motors). [s]
    Ixy : float
        Inertia tensor entry I[0][1] = I[1][0] (body frame). [kg m^2]
    Ixz : float
        Inertia tensor entry I[0][2] = I[2][0] (body frame). [kg m^2]
    Iyz : float
        Inertia tensor entry I[1][2] = I[2][1] (body frame). [kg m^2]
    r1x : float
        Rotor hub position along x_B, in arm lengths l. [l]
    r1y : float
        Rotor hub position along y_B, in arm lengths l. [l]
    r1z : float
        Rotor hub position along z_B, in arm lengths l. [l]
    r2x : float
        Rotor hub position along x_B, in arm lengths l. [l]
    r2y : float
        Rotor hub position along y_B, in arm lengths l. [l]
    r2z : float
        Rotor hub position along z_B, in arm lengths l. [l]
    r3x : float
        Rotor hub position along x_B, in arm lengths l. [l]
    r3y : float
        Rotor hub position along y_B, in arm lengths l. [l]
    r3z : float
        Rotor hub position along z_B, in arm lengths l. [l]
    r4x : float
        Rotor hub position along x_B, in arm lengths l. [l]
    r4y : float
        Rotor hub position along y_B, in arm lengths l. [l]
    r4z : float
        Rotor hub position along z_B, in arm lengths l. [l]
    s1 : float
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
    s2 : float
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
    s3 : float
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
    s4 : float
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
    c_Dx : float
        Parasitic drag coefficient along x_B (quadratic in airspeed). [N s^2/m^2]
    c_Dy : float
        Parasitic drag coefficient along y_B. [N s^2/m^2]
    c_Dz : float
        Parasitic drag coefficient along z_B. [N s^2/m^2]
    k_d : float
        Rotor drag (H-force) in the rotor plane, per rotor speed. [N s^2/(m rad)]
    k_z : float
        Rotor drag along the rotor axis (induced inflow). [N s^2/(m rad)]
    k_h : float
        Translational lift, k_h (v_ix^2 + v_iy^2) per rotor. [N s^2/m^2]
    k_flap : float
        Blade-flapping moment, -k_flap w_i (v_i x e3) per rotor. [N s^2/rad]
    wind_x : float
        Constant wind velocity along x_W. [m/s]
    wind_y : float
        Constant wind velocity along y_W. [m/s]
    wind_z : float
        Constant wind velocity along z_W. [m/s]
    rotor_radius : float
        Rotor radius; > 0 switches ground effect on (Cheeseman-Bennett). [m]
    ground_z : float
        Height of the ground plane along z_W (ground effect and contact). [m]
    ground_stiffness : float
        Ground contact stiffness; > 0 puts a ground plane at ground_z. [N/m]
    ground_damping : float
        Ground contact damping (normal direction). [N s/m]
    ground_friction : float
        Coulomb friction coefficient of the ground contact. [1]
    motor_offset : float
        Motors' commanded speed at command u = 0, w_cmd = motor_offset + motor_gain u (models with motors). [rad/s]
    motor_gain : float
        Motors' commanded speed per unit command u; 0 (default): the input is the commanded speed itself. [rad/s]
    layout : {"+", "x"}, optional
        Rotor layout preset (sets r1x..r4z and s1..s4; default "+").
    rotor_positions : array_like (4, 3), optional
        Hub positions [m] (stored in arm lengths of l).
    rotor_spins : array_like (4,), optional
        Spin directions, +1 or -1 each.
    inertia : array_like (3, 3), optional
        Symmetric inertia tensor [kg m^2] (Ixx..Izz, Ixy, Ixz, Iyz).
    c_D : array_like (3,), optional
        Parasitic drag coefficients (c_Dx, c_Dy, c_Dz) [N s^2/m^2].
    wind : array_like (3,), optional
        Constant wind in the world frame [m/s] (wind_x, wind_y, wind_z).
        The groups are keywords of Params(...) and replace(...); single fields given as well are applied
        after them.
    
    Attributes
    ----------
    FIELDS : tuple of str
        The field names in order (the columns of a parameter table).
    
    Raises
    ------
    ValueError
        If a value is not physical (checked on construction, on assignment of a field, and by ``validate()``).
    """
    FIELDS: typing.ClassVar[tuple] = ('m', 'g', 'l', 'k', 'b', 'I_M', 'Ixx', 'Iyy', 'Izz', 'Ax', 'Ay', 'Az', 'omega_max', 'omega_min', 'tau_m', 'Ixy', 'Ixz', 'Iyz', 'r1x', 'r1y', 'r1z', 'r2x', 'r2y', 'r2z', 'r3x', 'r3y', 'r3z', 'r4x', 'r4y', 'r4z', 's1', 's2', 's3', 's4', 'c_Dx', 'c_Dy', 'c_Dz', 'k_d', 'k_z', 'k_h', 'k_flap', 'wind_x', 'wind_y', 'wind_z', 'rotor_radius', 'ground_z', 'ground_stiffness', 'ground_damping', 'ground_friction', 'motor_offset', 'motor_gain')
    LAYOUTS: typing.ClassVar[tuple] = ('+', 'x')
    __hash__: typing.ClassVar[None] = None
    def __copy__(self) -> Params:
        ...
    def __deepcopy__(self, memo: dict) -> Params:
        ...
    def __eq__(self, other: Params) -> bool:
        ...
    def __getstate__(self) -> tuple:
        ...
    @typing.overload
    def __init__(self, *, m: typing.SupportsFloat | typing.SupportsIndex = 0.468, g: typing.SupportsFloat | typing.SupportsIndex = 9.81, l: typing.SupportsFloat | typing.SupportsIndex = 0.225, k: typing.SupportsFloat | typing.SupportsIndex = 2.98e-06, b: typing.SupportsFloat | typing.SupportsIndex = 1.14e-07, I_M: typing.SupportsFloat | typing.SupportsIndex = 3.357e-05, Ixx: typing.SupportsFloat | typing.SupportsIndex = 0.004856, Iyy: typing.SupportsFloat | typing.SupportsIndex = 0.004856, Izz: typing.SupportsFloat | typing.SupportsIndex = 0.008801, Ax: typing.SupportsFloat | typing.SupportsIndex = 0.25, Ay: typing.SupportsFloat | typing.SupportsIndex = 0.25, Az: typing.SupportsFloat | typing.SupportsIndex = 0.25, omega_max: typing.SupportsFloat | typing.SupportsIndex = ..., omega_min: typing.SupportsFloat | typing.SupportsIndex = 0.0, tau_m: typing.SupportsFloat | typing.SupportsIndex = 0.05, Ixy: typing.SupportsFloat | typing.SupportsIndex = 0.0, Ixz: typing.SupportsFloat | typing.SupportsIndex = 0.0, Iyz: typing.SupportsFloat | typing.SupportsIndex = 0.0, r1x: typing.SupportsFloat | typing.SupportsIndex = 1.0, r1y: typing.SupportsFloat | typing.SupportsIndex = 0.0, r1z: typing.SupportsFloat | typing.SupportsIndex = 0.0, r2x: typing.SupportsFloat | typing.SupportsIndex = 0.0, r2y: typing.SupportsFloat | typing.SupportsIndex = -1.0, r2z: typing.SupportsFloat | typing.SupportsIndex = 0.0, r3x: typing.SupportsFloat | typing.SupportsIndex = -1.0, r3y: typing.SupportsFloat | typing.SupportsIndex = 0.0, r3z: typing.SupportsFloat | typing.SupportsIndex = 0.0, r4x: typing.SupportsFloat | typing.SupportsIndex = 0.0, r4y: typing.SupportsFloat | typing.SupportsIndex = 1.0, r4z: typing.SupportsFloat | typing.SupportsIndex = 0.0, s1: typing.SupportsFloat | typing.SupportsIndex = -1.0, s2: typing.SupportsFloat | typing.SupportsIndex = 1.0, s3: typing.SupportsFloat | typing.SupportsIndex = -1.0, s4: typing.SupportsFloat | typing.SupportsIndex = 1.0, c_Dx: typing.SupportsFloat | typing.SupportsIndex = 0.0, c_Dy: typing.SupportsFloat | typing.SupportsIndex = 0.0, c_Dz: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_d: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_z: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_h: typing.SupportsFloat | typing.SupportsIndex = 0.0, k_flap: typing.SupportsFloat | typing.SupportsIndex = 0.0, wind_x: typing.SupportsFloat | typing.SupportsIndex = 0.0, wind_y: typing.SupportsFloat | typing.SupportsIndex = 0.0, wind_z: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotor_radius: typing.SupportsFloat | typing.SupportsIndex = 0.0, ground_z: typing.SupportsFloat | typing.SupportsIndex = 0.0, ground_stiffness: typing.SupportsFloat | typing.SupportsIndex = 0.0, ground_damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, ground_friction: typing.SupportsFloat | typing.SupportsIndex = 0.0, motor_offset: typing.SupportsFloat | typing.SupportsIndex = 0.0, motor_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @typing.overload
    def __init__(self, **kwargs) -> None:
        """
        Params from fields and the group keywords layout ("+" or "x"), rotor_positions ((4, 3) [m], stored in arm lengths of l), rotor_spins ((4,)), inertia ((3, 3), symmetric), c_D ((3,)) and wind ((3,)).
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def replace(self, **kwargs) -> Params:
        """
        A new (editable) Params with the given fields and groups (layout, rotor_positions, rotor_spins, inertia, c_D, wind) changed, validated: ``model.params.replace(m=0.5, layout="x")``.
        """
    def to_dict(self) -> dict:
        """
        All fields as a dict (name -> value in SI units); ``Params(**d)`` rebuilds it.
        """
    def validate(self) -> None:
        """
        Raise ValueError naming the first non-physical field.
        """
    def values(self) -> tuple:
        """
        The field values in the order of FIELDS (a row of a parameter table).
        """
    @property
    def Ax(self) -> float:
        """
        Linear drag coefficient along x_W, eq. (21). [kg/s]
        """
    @Ax.setter
    def Ax(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ay(self) -> float:
        """
        Linear drag coefficient along y_W, eq. (21). [kg/s]
        """
    @Ay.setter
    def Ay(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Az(self) -> float:
        """
        Linear drag coefficient along z_W, eq. (21). [kg/s]
        """
    @Az.setter
    def Az(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def I_M(self) -> float:
        """
        Rotor moment of inertia; 0 turns the gyroscopic term off. [kg m^2]
        """
    @I_M.setter
    def I_M(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixx(self) -> float:
        """
        Body principal inertia about x_B. [kg m^2]
        """
    @Ixx.setter
    def Ixx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixy(self) -> float:
        """
        Inertia tensor entry I[0][1] = I[1][0] (body frame). [kg m^2]
        """
    @Ixy.setter
    def Ixy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixz(self) -> float:
        """
        Inertia tensor entry I[0][2] = I[2][0] (body frame). [kg m^2]
        """
    @Ixz.setter
    def Ixz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iyy(self) -> float:
        """
        Body principal inertia about y_B. [kg m^2]
        """
    @Iyy.setter
    def Iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iyz(self) -> float:
        """
        Inertia tensor entry I[1][2] = I[2][1] (body frame). [kg m^2]
        """
    @Iyz.setter
    def Iyz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Izz(self) -> float:
        """
        Body principal inertia about z_B. [kg m^2]
        """
    @Izz.setter
    def Izz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def b(self) -> float:
        """
        Rotor drag-torque constant, tau_i = b w_i^2. [N m s^2/rad^2]
        """
    @b.setter
    def b(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_D(self) -> numpy.ndarray:
        """
        Parasitic drag coefficients along x_B, y_B, z_B [N s^2/m^2], shape (3,).
        """
    @property
    def c_Dx(self) -> float:
        """
        Parasitic drag coefficient along x_B (quadratic in airspeed). [N s^2/m^2]
        """
    @c_Dx.setter
    def c_Dx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_Dy(self) -> float:
        """
        Parasitic drag coefficient along y_B. [N s^2/m^2]
        """
    @c_Dy.setter
    def c_Dy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_Dz(self) -> float:
        """
        Parasitic drag coefficient along z_B. [N s^2/m^2]
        """
    @c_Dz.setter
    def c_Dz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def g(self) -> float:
        """
        Gravitational acceleration; 0 turns gravity off. [m/s^2]
        """
    @g.setter
    def g(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_damping(self) -> float:
        """
        Ground contact damping (normal direction). [N s/m]
        """
    @ground_damping.setter
    def ground_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction(self) -> float:
        """
        Coulomb friction coefficient of the ground contact. [1]
        """
    @ground_friction.setter
    def ground_friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_stiffness(self) -> float:
        """
        Ground contact stiffness; > 0 puts a ground plane at ground_z. [N/m]
        """
    @ground_stiffness.setter
    def ground_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_z(self) -> float:
        """
        Height of the ground plane along z_W (ground effect and contact). [m]
        """
    @ground_z.setter
    def ground_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> numpy.ndarray:
        """
        The body-frame inertia tensor [kg m^2], shape (3, 3).
        """
    @property
    def k(self) -> float:
        """
        Lift constant, f_i = k w_i^2. [N s^2/rad^2]
        """
    @k.setter
    def k(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_d(self) -> float:
        """
        Rotor drag (H-force) in the rotor plane, per rotor speed. [N s^2/(m rad)]
        """
    @k_d.setter
    def k_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_flap(self) -> float:
        """
        Blade-flapping moment, -k_flap w_i (v_i x e3) per rotor. [N s^2/rad]
        """
    @k_flap.setter
    def k_flap(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_h(self) -> float:
        """
        Translational lift, k_h (v_ix^2 + v_iy^2) per rotor. [N s^2/m^2]
        """
    @k_h.setter
    def k_h(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_z(self) -> float:
        """
        Rotor drag along the rotor axis (induced inflow). [N s^2/(m rad)]
        """
    @k_z.setter
    def k_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def l(self) -> float:
        """
        Arm length, rotor hub to centre of mass. [m]
        """
    @l.setter
    def l(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def m(self) -> float:
        """
        Mass. [kg]
        """
    @m.setter
    def m(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_gain(self) -> float:
        """
        Motors' commanded speed per unit command u; 0 (default): the input is the commanded speed itself. [rad/s]
        """
    @motor_gain.setter
    def motor_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_offset(self) -> float:
        """
        Motors' commanded speed at command u = 0, w_cmd = motor_offset + motor_gain u (models with motors). [rad/s]
        """
    @motor_offset.setter
    def motor_offset(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def omega_max(self) -> float:
        """
        Rotor speed limit; +inf (the default) is unbounded. [rad/s]
        """
    @omega_max.setter
    def omega_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def omega_min(self) -> float:
        """
        Lowest rotor speed of a motor (models with motors). [rad/s]
        """
    @omega_min.setter
    def omega_min(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1x(self) -> float:
        """
        Rotor hub position along x_B, in arm lengths l. [l]
        """
    @r1x.setter
    def r1x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1y(self) -> float:
        """
        Rotor hub position along y_B, in arm lengths l. [l]
        """
    @r1y.setter
    def r1y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1z(self) -> float:
        """
        Rotor hub position along z_B, in arm lengths l. [l]
        """
    @r1z.setter
    def r1z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2x(self) -> float:
        """
        Rotor hub position along x_B, in arm lengths l. [l]
        """
    @r2x.setter
    def r2x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2y(self) -> float:
        """
        Rotor hub position along y_B, in arm lengths l. [l]
        """
    @r2y.setter
    def r2y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2z(self) -> float:
        """
        Rotor hub position along z_B, in arm lengths l. [l]
        """
    @r2z.setter
    def r2z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3x(self) -> float:
        """
        Rotor hub position along x_B, in arm lengths l. [l]
        """
    @r3x.setter
    def r3x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3y(self) -> float:
        """
        Rotor hub position along y_B, in arm lengths l. [l]
        """
    @r3y.setter
    def r3y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3z(self) -> float:
        """
        Rotor hub position along z_B, in arm lengths l. [l]
        """
    @r3z.setter
    def r3z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4x(self) -> float:
        """
        Rotor hub position along x_B, in arm lengths l. [l]
        """
    @r4x.setter
    def r4x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4y(self) -> float:
        """
        Rotor hub position along y_B, in arm lengths l. [l]
        """
    @r4y.setter
    def r4y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4z(self) -> float:
        """
        Rotor hub position along z_B, in arm lengths l. [l]
        """
    @r4z.setter
    def r4z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_positions(self) -> numpy.ndarray:
        """
        Rotor hub positions in the body frame [m], shape (4, 3): l (r<i>x, r<i>y, r<i>z).
        """
    @property
    def rotor_radius(self) -> float:
        """
        Rotor radius; > 0 switches ground effect on (Cheeseman-Bennett). [m]
        """
    @rotor_radius.setter
    def rotor_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_spins(self) -> numpy.ndarray:
        """
        Spin of each rotor about +z_B, shape (4,): +1 counter-clockwise seen from above, -1 clockwise.
        """
    @property
    def s1(self) -> float:
        """
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
        """
    @s1.setter
    def s1(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s2(self) -> float:
        """
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
        """
    @s2.setter
    def s2(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s3(self) -> float:
        """
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
        """
    @s3.setter
    def s3(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s4(self) -> float:
        """
        Rotor spin about +z_B: +1 counter-clockwise seen from above, -1 clockwise. [1]
        """
    @s4.setter
    def s4(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_m(self) -> float:
        """
        Motor time constant, w_dot = (w_cmd - w) / tau_m (models with motors). [s]
        """
    @tau_m.setter
    def tau_m(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind(self) -> numpy.ndarray:
        """
        Constant wind velocity in the world frame [m/s], shape (3,).
        """
    @property
    def wind_x(self) -> float:
        """
        Constant wind velocity along x_W. [m/s]
        """
    @wind_x.setter
    def wind_x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_y(self) -> float:
        """
        Constant wind velocity along y_W. [m/s]
        """
    @wind_y.setter
    def wind_y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_z(self) -> float:
        """
        Constant wind velocity along z_W. [m/s]
        """
    @wind_z.setter
    def wind_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class FrozenParams(Params):
    """
    Read-only Params, as reported by a model or controller (``model.params``): the parameters of an
    existing model cannot change. Assigning a field raises AttributeError; ``replace(**fields)`` gives
    an editable copy to build a new model from.
    """
    def __getstate__(self) -> tuple:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def Ax(self) -> float:
        ...
    @Ax.setter
    def Ax(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ay(self) -> float:
        ...
    @Ay.setter
    def Ay(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Az(self) -> float:
        ...
    @Az.setter
    def Az(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def I_M(self) -> float:
        ...
    @I_M.setter
    def I_M(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixx(self) -> float:
        ...
    @Ixx.setter
    def Ixx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixy(self) -> float:
        ...
    @Ixy.setter
    def Ixy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Ixz(self) -> float:
        ...
    @Ixz.setter
    def Ixz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iyy(self) -> float:
        ...
    @Iyy.setter
    def Iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iyz(self) -> float:
        ...
    @Iyz.setter
    def Iyz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Izz(self) -> float:
        ...
    @Izz.setter
    def Izz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def b(self) -> float:
        ...
    @b.setter
    def b(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_Dx(self) -> float:
        ...
    @c_Dx.setter
    def c_Dx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_Dy(self) -> float:
        ...
    @c_Dy.setter
    def c_Dy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c_Dz(self) -> float:
        ...
    @c_Dz.setter
    def c_Dz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def g(self) -> float:
        ...
    @g.setter
    def g(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_damping(self) -> float:
        ...
    @ground_damping.setter
    def ground_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction(self) -> float:
        ...
    @ground_friction.setter
    def ground_friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_stiffness(self) -> float:
        ...
    @ground_stiffness.setter
    def ground_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_z(self) -> float:
        ...
    @ground_z.setter
    def ground_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k(self) -> float:
        ...
    @k.setter
    def k(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_d(self) -> float:
        ...
    @k_d.setter
    def k_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_flap(self) -> float:
        ...
    @k_flap.setter
    def k_flap(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_h(self) -> float:
        ...
    @k_h.setter
    def k_h(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_z(self) -> float:
        ...
    @k_z.setter
    def k_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def l(self) -> float:
        ...
    @l.setter
    def l(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def m(self) -> float:
        ...
    @m.setter
    def m(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_gain(self) -> float:
        ...
    @motor_gain.setter
    def motor_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_offset(self) -> float:
        ...
    @motor_offset.setter
    def motor_offset(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def omega_max(self) -> float:
        ...
    @omega_max.setter
    def omega_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def omega_min(self) -> float:
        ...
    @omega_min.setter
    def omega_min(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1x(self) -> float:
        ...
    @r1x.setter
    def r1x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1y(self) -> float:
        ...
    @r1y.setter
    def r1y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r1z(self) -> float:
        ...
    @r1z.setter
    def r1z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2x(self) -> float:
        ...
    @r2x.setter
    def r2x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2y(self) -> float:
        ...
    @r2y.setter
    def r2y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r2z(self) -> float:
        ...
    @r2z.setter
    def r2z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3x(self) -> float:
        ...
    @r3x.setter
    def r3x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3y(self) -> float:
        ...
    @r3y.setter
    def r3y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r3z(self) -> float:
        ...
    @r3z.setter
    def r3z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4x(self) -> float:
        ...
    @r4x.setter
    def r4x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4y(self) -> float:
        ...
    @r4y.setter
    def r4y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r4z(self) -> float:
        ...
    @r4z.setter
    def r4z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_radius(self) -> float:
        ...
    @rotor_radius.setter
    def rotor_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s1(self) -> float:
        ...
    @s1.setter
    def s1(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s2(self) -> float:
        ...
    @s2.setter
    def s2(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s3(self) -> float:
        ...
    @s3.setter
    def s3(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def s4(self) -> float:
        ...
    @s4.setter
    def s4(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_m(self) -> float:
        ...
    @tau_m.setter
    def tau_m(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_x(self) -> float:
        ...
    @wind_x.setter
    def wind_x(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_y(self) -> float:
        ...
    @wind_y.setter
    def wind_y(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_z(self) -> float:
        ...
    @wind_z.setter
    def wind_z(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class NewtonEuler:
    """
    Newton-Euler quadrotor model (Luukkonen 2011, eq. 4, 10, 11, 21).
    
    State ``x`` (12,): position (x, y, z) and velocity (vx, vy, vz) in the world frame (z up) [m, m/s],
    ZYX Euler angles (phi, theta, psi) [rad], body rates (p, q, r) [rad/s]. Input ``omega`` (4,): rotor
    speeds [rad/s]. See ``STATE_NAMES`` and the README for the rotor layout and spin directions.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters; Luukkonen's Table 1 by default. Copied and validated.
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    @staticmethod
    def __new__(*args, **kwargs) -> typing.Any:
        """
        Root(params, *, motors=False, wind=None): the model, or with motors=True / a wind the registry's variant class.
        """
    def __getstate__(self) -> tuple[Params]:
        ...
    @typing.overload
    def __init__(self, params: Params = ...) -> None:
        ...
    @typing.overload
    def __init__(self, params: Params = ..., *, motors: bool = False, wind: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def derivative_from_wrench(self, x: numpy.typing.ArrayLike, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike, spin_sum: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative driven directly by thrust [N] along z_B and body torques ``tau_B`` (3,) [N m];
        ``spin_sum`` = sum_i s_i w_i [rad/s] feeds the gyroscopic term (0: none).
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        Hover equilibrium state at ``position`` with yaw ``psi``.
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class EulerLagrange:
    """
    Euler-Lagrange quadrotor model (Luukkonen 2011, eq. 13-20, with the generalised torques W^T tau_B).
    
    State ``x`` (12,): position and velocity in the world frame, ZYX Euler angles (phi, theta, psi) and
    their rates (phi_dot, theta_dot, psi_dot) — not body rates. Same drag and gyroscopic terms as
    ``NewtonEuler``, so both describe the same motion; convert with ``to_euler_lagrange_state`` and
    ``to_newton_euler_state``.
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'phi_dot', 'theta_dot', 'psi_dot')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __getstate__(self) -> tuple[Params]:
        ...
    @typing.overload
    def __init__(self, params: Params = ...) -> None:
        ...
    @typing.overload
    def __init__(self, params: Params = ..., *, motors: bool = False, wind: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class TangPhelps:
    """
    Tang & Phelps (2017) quadrotor model, eq. (1)-(11), faithful to the paper: 3-1-3 Euler angles
    (R = Rz(psi) Rx(theta) Rz(phi)) with the paper's (ZYX) rate matrix of eq. (10), linear drag
    k_d = params.Ax, its rotor numbering (1 at +y, 2 at -x, 3 at -y, 4 at +x) and torque signs, no
    gyroscopic term. See docs/errata.md (TP1-TP8) for the paper's inconsistencies.
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __getstate__(self) -> tuple[Params]:
        ...
    @typing.overload
    def __init__(self, params: Params = ...) -> None:
        ...
    @typing.overload
    def __init__(self, params: Params = ..., *, motors: bool = False, wind: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class NewtonEulerQuaternion:
    """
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
    """
    NORM_GAIN: typing.ClassVar[float] = 1.0
    NORM_TOLERANCE: typing.ClassVar[float] = 1e-06
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 13
    @staticmethod
    def __new__(*args, **kwargs) -> typing.Any:
        """
        Root(params, *, motors=False, wind=None): the model, or with motors=True / a wind the registry's variant class.
        """
    def __getstate__(self) -> tuple[Params]:
        ...
    @typing.overload
    def __init__(self, params: Params = ...) -> None:
        ...
    @typing.overload
    def __init__(self, params: Params = ..., *, motors: bool = False, wind: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def derivative_from_wrench(self, x: numpy.typing.ArrayLike, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike, spin_sum: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        State derivative driven directly by thrust [N] along z_B and body torques ``tau_B`` (3,) [N m];
        ``spin_sum`` = sum_i s_i w_i [rad/s] feeds the gyroscopic term (0: none).
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        Hover equilibrium state at ``position`` with yaw ``psi`` (q = (cos(psi/2), 0, 0, sin(psi/2))).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 13]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    def normalize_state(self, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        A copy of ``x`` with its quaternion divided by its norm (the projection simulate applies).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class LinearModel:
    """
    x_dot = A (x - x_ref) + B (v - v_h), v = omega or omega**2 (``squared_inputs``), v_h at hover:
    a linear(ised) model run through the same integrators, controllers and plots.
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], bool, Params, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]]:
        ...
    def __init__(self, A: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike, squared_inputs: bool = False, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class RegistryProbe:
    """
    RegistryProbe (a model of the registry, bound_models.hpp, without a hand-written class).
    
    State ``x`` (13,): x, y, z, vx, vy, vz, qw, qx, qy, qz, p, q, r (``STATE_NAMES``).
    Input ``omega`` (4,): rotor speeds [rad/s].
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters; Luukkonen's Table 1 by default. Copied and validated.
    """
    NORM_GAIN: typing.ClassVar[float] = 1.0
    NORM_TOLERANCE: typing.ClassVar[float] = 1e-06
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 13
    def __getstate__(self) -> tuple[Params]:
        ...
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def derivative_from_wrench(self, x: numpy.typing.ArrayLike, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike, spin_sum: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        State derivative driven directly by thrust [N] along z_B and body torques ``tau_B`` (3,) [N m];
        ``spin_sum`` = sum_i s_i w_i [rad/s] feeds the gyroscopic term (0: none).
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        Hover equilibrium state at ``position`` with yaw ``psi`` (q = (cos(psi/2), 0, 0, sin(psi/2))).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 13]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    def normalize_state(self, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        A copy of ``x`` with its quaternion divided by its norm (the projection simulate applies).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class NewtonEulerWithMotors:
    """
    NewtonEuler with first-order motors (models/motors.hpp): the rotor speeds are states
    and the input is the *commanded* speeds, ``w_dot = (clip(w_cmd, omega_min, omega_max) - w) / tau_m``.
    
    State ``x`` (16,): the 12 NewtonEuler states, then the rotor speeds ``w1 .. w4`` [rad/s]
    (``STATE_NAMES``). Input ``omega`` (4,): commanded rotor speeds [rad/s]; any finite command is valid
    (the motors saturate it). With ``params.motor_gain > 0`` the input is a normalised command ``u``
    (e.g. PWM / 65535) instead, each motor driven towards ``motor_offset + motor_gain * u`` (what
    ``quadcopter.sysid`` identifies; a Controller's rotor speeds are converted by
    ``command_for_speeds``). ``NewtonEuler(params, motors=True)`` builds one. See
    docs/motors-and-se3.md.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters, including ``tau_m`` [s], ``omega_min`` and ``omega_max`` [rad/s], and the
        command map ``motor_offset``, ``motor_gain`` [rad/s].
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r', 'w1', 'w2', 'w3', 'w4')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 16
    def __getstate__(self) -> tuple[Params]:
        ...
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def command_for_speeds(self, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that commands rotor speeds ``omega`` (4,) [rad/s]: ``omega`` itself, or with a command map (``params.motor_gain > 0``) the normalised command ``(omega - motor_offset) / motor_gain``.
        """
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
        """
        Hover equilibrium at ``position`` with yaw ``psi``, the rotors at hover speed.
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 16]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def commands_normalised(self) -> bool:
        """
        True when the input is a normalised command (``params.motor_gain > 0``), False when it is the commanded rotor speeds [rad/s].
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class NewtonEulerQuaternionWithMotors:
    """
    NewtonEulerQuaternion with first-order motors (models/motors.hpp): the rotor speeds are states
    and the input is the *commanded* speeds, ``w_dot = (clip(w_cmd, omega_min, omega_max) - w) / tau_m``.
    
    State ``x`` (17,): the 13 NewtonEulerQuaternion states, then the rotor speeds ``w1 .. w4`` [rad/s]
    (``STATE_NAMES``). Input ``omega`` (4,): commanded rotor speeds [rad/s]; any finite command is valid
    (the motors saturate it). With ``params.motor_gain > 0`` the input is a normalised command ``u``
    (e.g. PWM / 65535) instead, each motor driven towards ``motor_offset + motor_gain * u`` (what
    ``quadcopter.sysid`` identifies; a Controller's rotor speeds are converted by
    ``command_for_speeds``). ``NewtonEulerQuaternion(params, motors=True)`` builds one. See
    docs/motors-and-se3.md.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters, including ``tau_m`` [s], ``omega_min`` and ``omega_max`` [rad/s], and the
        command map ``motor_offset``, ``motor_gain`` [rad/s].
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'p', 'q', 'r', 'w1', 'w2', 'w3', 'w4')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 17
    def __getstate__(self) -> tuple[Params]:
        ...
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def command_for_speeds(self, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that commands rotor speeds ``omega`` (4,) [rad/s]: ``omega`` itself, or with a command map (``params.motor_gain > 0``) the normalised command ``(omega - motor_offset) / motor_gain``.
        """
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
        """
        Hover equilibrium at ``position`` with yaw ``psi``, the rotors at hover speed.
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 17]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def commands_normalised(self) -> bool:
        """
        True when the input is a normalised command (``params.motor_gain > 0``), False when it is the commanded rotor speeds [rad/s].
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
class WindField:
    """
    A seeded random horizontal force field F(x, y) [N] (mean plus four spatial modes): the unmodelled
    forces of the checkpoint flight. Use ``WindField.random``; the same seed gives the same field.
    """
    @staticmethod
    def random(seed: typing.SupportsInt | typing.SupportsIndex, mean_force: typing.SupportsFloat | typing.SupportsIndex, gust_force: typing.SupportsFloat | typing.SupportsIndex, wavelength: typing.SupportsFloat | typing.SupportsIndex = 4.0) -> WindField:
        ...
    def __getstate__(self) -> tuple:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def force(self, x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Force (2,) [N] at (x, y), world frame.
        """
class NewtonEulerInWindField:
    """
    NewtonEuler with a WindField force on the translational dynamics.
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __getstate__(self) -> tuple[Params, WindField]:
        ...
    def __init__(self, params: Params, wind: WindField) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
    @property
    def wind(self) -> WindField:
        ...
class WindSum:
    """
    A sum of winds (also made by ``a + b``); itself a wind.
    """
    def __add__(self, arg0: typing.Any) -> WindSum:
        ...
    def __getstate__(self) -> tuple[list]:
        ...
    def __init__(self, parts: collections.abc.Iterable) -> None:
        ...
    def __len__(self) -> int:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def velocity(self, t: typing.Any) -> typing.Any:
        """
        Wind velocity [m/s], world frame, at time t [s]: (3,) for a number, (n, 3) for an array of n times.
        """
    @property
    def parts(self) -> list:
        """
        The winds summed, in order (copies).
        """
class WindConstant:
    """
    A constant wind v [m/s], world frame.
    """
    def __add__(self, arg0: typing.Any) -> WindSum:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
    def __init__(self, v: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def velocity(self, t: typing.Any) -> typing.Any:
        """
        Wind velocity [m/s], world frame, at time t [s]: (3,) for a number, (n, 3) for an array of n times.
        """
    @property
    def v(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class WindGust:
    """
    The discrete "1 - cosine" gust of MIL-F-8785C, per world axis.
    
    0 before ``start``, ``amplitude / 2 (1 - cos(pi (t - start) / rise))`` while it rises, then ``amplitude``
    (the standard's gust length d_m flown at airspeed V gives ``rise = d_m / V``). With ``hold >= 0`` it
    stays at its peak for ``hold`` seconds and returns along the mirrored cosine (a passing gust).
    
    Parameters
    ----------
    amplitude : array_like (3,)
        Peak wind [m/s], world frame.
    start : float
        Onset [s].
    rise : float
        Rise time [s], > 0.
    hold : float, optional
        Seconds at the peak before the return; negative (default): the gust stays.
    """
    def __add__(self, arg0: typing.Any) -> WindSum:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], float, float, float]:
        ...
    def __init__(self, amplitude: typing.Any, start: typing.SupportsFloat | typing.SupportsIndex, rise: typing.SupportsFloat | typing.SupportsIndex, hold: typing.SupportsFloat | typing.SupportsIndex = -1.0) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def velocity(self, t: typing.Any) -> typing.Any:
        """
        Wind velocity [m/s], world frame, at time t [s]: (3,) for a number, (n, 3) for an array of n times.
        """
    @property
    def amplitude(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def hold(self) -> float:
        ...
    @property
    def rise(self) -> float:
        ...
    @property
    def start(self) -> float:
        ...
class WindDryden:
    """
    Dryden turbulence (MIL-F-8785C spectra), one seeded realisation: u, v, w along x_W, y_W, z_W.
    
    Spectral synthesis on a periodic grid (include/quadcopter/disturbance/wind.hpp, docs/wind.md): the
    sum over omega_k = 2 pi k / period of sqrt(2 Phi(omega_k) d_omega) cos(omega_k t + phi_k), phases
    from ``seed``, sampled every ``dt`` and interpolated linearly; it repeats after ``period``.
    
    Parameters
    ----------
    sigma : array_like (3,)
        Intensities sigma_u, sigma_v, sigma_w [m/s], >= 0.
    scale : array_like (3,)
        Scale lengths L_u, L_v, L_w [m], > 0 (MIL-F-8785C's; MIL-HDBK-1797's lateral and vertical
        lengths are half of these for the same spectrum).
    airspeed : float
        V [m/s], > 0: the speed at which the frozen turbulence is flown through (Omega = omega / V).
    seed : int
        Same seed, same realisation (on every platform).
    period : float
        Length of the realisation [s] (default 1024); choose it longer than the flight.
    dt : float
        Grid step [s] (default 0.01); period / dt must be an even whole number.
    offset : float
        Read the realisation this much later [s] (default 0): velocity(t) is the realisation at
        t + offset. ``shifted`` and ``fleet`` give such copies without building the grid again.
    """
    def __add__(self, arg0: typing.Any) -> WindSum:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"], float, int, float, float, float]:
        ...
    def __init__(self, sigma: typing.Any, scale: typing.Any, airspeed: typing.SupportsFloat | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0, period: typing.SupportsFloat | typing.SupportsIndex = 1024.0, dt: typing.SupportsFloat | typing.SupportsIndex = 0.01, offset: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def fleet(self, n: typing.SupportsInt | typing.SupportsIndex) -> list[WindDryden]:
        """
        n drones in this realisation, drone i read at ``offset + i * period / n``: one shared grid for all.
        
        Pass the list as ``rollout(..., wind=...)``: the batch then reads the grid directly on its lanes.
        Two drones never read the same stretch while a flight is shorter than ``period / n``; at equal times
        their winds correlate as the spectrum's autocorrelation at that lag (docs/wind.md, "Fleets").
        1 <= n <= period / dt.
        
        Returns
        -------
        list of Dryden
        """
    def psd(self, omega: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        The analytic one-sided Dryden PSD (n, 3) [(m/s)^2/(rad/s)] of u, v, w at omega (n,) [rad/s].
        """
    def shares_realisation(self, other: WindDryden) -> bool:
        """
        True when ``other`` reads the same grid (a copy, ``shifted`` or ``fleet``).
        """
    def shifted(self, offset: typing.SupportsFloat | typing.SupportsIndex) -> WindDryden:
        """
        The same realisation read ``offset`` [s] later than its start: a copy that shares this one's grid
        (no FFT, no memory of its own).
        """
    def velocity(self, t: typing.Any) -> typing.Any:
        """
        Wind velocity [m/s], world frame, at time t [s]: (3,) for a number, (n, 3) for an array of n times.
        """
    @property
    def airspeed(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def offset(self) -> float:
        ...
    @property
    def period(self) -> float:
        ...
    @property
    def realised_variance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        sum Phi(omega_k) d_omega per axis [(m/s)^2]: sigma^2 less the spectrum off the grid.
        """
    @property
    def scale(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class NewtonEulerWithWind:
    """
    NewtonEuler flown through a time-varying wind (models/with_wind.hpp, docs/wind.md).
    
    The state and the input are NewtonEuler's; the derivative depends on the time,
    ``x_dot = f(t, x, omega)``: the drag (and the aerodynamics, when on) act on the airspeed
    ``v_W - (params' wind + wind.velocity(t))``. ``NewtonEuler(params, wind=w)`` builds one.
    Every integrator of ``simulate`` runs it; its Jacobians are exact at the wind of each instant.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters (their constant wind ``wind_x, wind_y, wind_z`` adds to ``wind``).
    wind : wind.Constant, wind.Gust, wind.Dryden or wind.Sum
        The wind [m/s], world frame, as a function of time (shared, not copied: a Dryden grid is one).
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __getstate__(self) -> tuple[Params, WindSum]:
        ...
    def __init__(self, params: Params = ..., *, wind: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(t, x, omega)`` in the wind of time ``t`` [s].
        
        Parameters
        ----------
        t : float
            Time [s] (the wind's argument).
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s] (commanded speeds for a model with motors).
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        The base model's hover state at ``position`` with yaw ``psi`` (level, at rest; in a wind no equilibrium).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    def wind_at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The wind the model flies in at time t [s]: params' constant wind + wind.velocity(t) [m/s].
        """
    @property
    def base(self) -> NewtonEuler:
        """
        The same model without the time-varying wind.
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
    @property
    def wind(self) -> WindSum:
        """
        The time-varying wind (a wind.Sum of the parts given).
        """
class NewtonEulerQuaternionWithWind:
    """
    NewtonEulerQuaternion flown through a time-varying wind (models/with_wind.hpp, docs/wind.md).
    
    The state and the input are NewtonEulerQuaternion's; the derivative depends on the time,
    ``x_dot = f(t, x, omega)``: the drag (and the aerodynamics, when on) act on the airspeed
    ``v_W - (params' wind + wind.velocity(t))``. ``NewtonEulerQuaternion(params, wind=w)`` builds one.
    Every integrator of ``simulate`` runs it; its Jacobians are exact at the wind of each instant.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters (their constant wind ``wind_x, wind_y, wind_z`` adds to ``wind``).
    wind : wind.Constant, wind.Gust, wind.Dryden or wind.Sum
        The wind [m/s], world frame, as a function of time (shared, not copied: a Dryden grid is one).
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'p', 'q', 'r')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 13
    def __getstate__(self) -> tuple[Params, WindSum]:
        ...
    def __init__(self, params: Params = ..., *, wind: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        State derivative ``x_dot = f(t, x, omega)`` in the wind of time ``t`` [s].
        
        Parameters
        ----------
        t : float
            Time [s] (the wind's argument).
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s] (commanded speeds for a model with motors).
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        The base model's hover state at ``position`` with yaw ``psi`` (level, at rest; in a wind no equilibrium).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 13]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    def wind_at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The wind the model flies in at time t [s]: params' constant wind + wind.velocity(t) [m/s].
        """
    @property
    def base(self) -> NewtonEulerQuaternion:
        """
        The same model without the time-varying wind.
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
    @property
    def wind(self) -> WindSum:
        """
        The time-varying wind (a wind.Sum of the parts given).
        """
class NewtonEulerQuaternionWithMotorsWithWind:
    """
    NewtonEulerQuaternionWithMotors flown through a time-varying wind (models/with_wind.hpp, docs/wind.md).
    
    The state and the input are NewtonEulerQuaternionWithMotors's; the derivative depends on the time,
    ``x_dot = f(t, x, omega)``: the drag (and the aerodynamics, when on) act on the airspeed
    ``v_W - (params' wind + wind.velocity(t))``. ``NewtonEulerQuaternionWithMotors(params, wind=w)`` builds one.
    Every integrator of ``simulate`` runs it; its Jacobians are exact at the wind of each instant.
    
    Parameters
    ----------
    params : Params, optional
        Physical parameters (their constant wind ``wind_x, wind_y, wind_z`` adds to ``wind``).
    wind : wind.Constant, wind.Gust, wind.Dryden or wind.Sum
        The wind [m/s], world frame, as a function of time (shared, not copied: a Dryden grid is one).
    """
    STATE_NAMES: typing.ClassVar[tuple] = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'p', 'q', 'r', 'w1', 'w2', 'w3', 'w4')
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 17
    def __getstate__(self) -> tuple[Params, WindSum]:
        ...
    def __init__(self, params: Params = ..., *, wind: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def derivative(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
        """
        State derivative ``x_dot = f(t, x, omega)`` in the wind of time ``t`` [s].
        
        Parameters
        ----------
        t : float
            Time [s] (the wind's argument).
        x : array_like, shape (n_states,)
            State (see the class docstring and ``STATE_NAMES``).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s] (commanded speeds for a model with motors).
        
        Returns
        -------
        numpy.ndarray, shape (n_states,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range, a singular attitude (Euler
            angles) or a quaternion that is not of unit norm.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The input that holds hover: rotor speeds all sqrt(m g / 4 k) [rad/s] (with motors and a command map, params.motor_gain > 0: their normalised command).
        """
    def hover_state(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
        """
        The base model's hover state at ``position`` with yaw ``psi`` (level, at rest; in a wind no equilibrium).
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 17]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (n_states,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        t : float
            Time [s], keyword, models in a time-varying wind only: the wind of that instant.
        
        Returns
        -------
        A : numpy.ndarray, shape (n_states, n_states)
            df/dx.
        B : numpy.ndarray, shape (n_states, 4)
            df/domega (or df/du).
        """
    def wind_at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The wind the model flies in at time t [s]: params' constant wind + wind.velocity(t) [m/s].
        """
    @property
    def base(self) -> NewtonEulerQuaternionWithMotors:
        """
        The same model without the time-varying wind.
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
    @property
    def wind(self) -> WindSum:
        """
        The time-varying wind (a wind.Sum of the parts given).
        """
class Controller:
    """
    Base class of every controller: ``compute(t, x) -> omega`` (rotor speeds [rad/s], shape (4,)).
    
    Subclass it in Python and override ``compute`` (and ``reset`` / ``is_stateless`` if it has memory);
    ``simulate`` calls it from the integration loop. The C++ controllers (``PdController``,
    ``FeedforwardController``, ``IntegratedPdController``, ``CheckpointController``, ``LqrController``)
    derive from it too and run entirely in C++ (the GIL is released); they are final (subclassing one
    raises TypeError), since ``simulate`` would run their C++ law and ignore a Python override:
    subclass ``Controller`` and call one of them from ``compute`` instead.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    def __init__(self) -> None:
        ...
    def accepts_quaternion_state(self) -> bool:
        """
        True when the controller also flies quaternion-attitude states (NewtonEulerQuaternion, 13 states; Se3Controller); the others take the 12-state (Euler-angle) layout only.
        """
    def compute(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds [rad/s] at time t [s] in state x (12,).
        """
    def is_stateless(self) -> bool:
        """
        True when compute depends only on (t, x), so that it may run with control='continuous'.
        """
    def jacobian(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Any:
        """
        du/dx of ``compute`` at (t, x): the derivative of the rotor speeds with respect to the state, shape
        (4, 12), or None when the controller has none.
        
        The C++ controllers differentiate their own law exactly (automatic differentiation; at a saturating
        rotor, the derivative of the active branch). A Python subclass may override it (return the (4, 12)
        array, or None). ``simulate(..., control="continuous")`` with a CVODE method uses it for the exact
        Newton matrix of the closed loop, and differences ``compute`` where it is None.
        """
    def reset(self) -> None:
        """
        Back to the initial internal state (controllers with memory).
        """
    def stop_times(self) -> list[float]:
        """
        Times [s] where ``compute`` is not smooth in t: the piece boundaries of a ``FeedforwardController``'s
        or ``IntegratedPdController``'s plan, the breakpoints of an ``Se3Controller``'s reference (a flip's
        start and end). With ``control="continuous"`` the variable-step methods stop and restart there
        instead of stepping across a kink. A Python subclass may override it (a list of floats); the
        default has none.
        """
class JounceAxis:
    """
    One axis of Luukkonen's eq. (28) jounce plan (with erratum E9): accelerate over 4b, coast c, the
    mirror image to stop; from rest at p0 at time t0 to rest at t0 + 8b + c.
    
    Parameters
    ----------
    a : float
        Jounce amplitude [m/s^4] (its sign sets the direction).
    b : float
        Quarter length of the accelerating part [s], > 0.
    c : float
        Coasting time [s], >= 0.
    t0, p0 : float
        Start time [s] and position [m].
    """
    @staticmethod
    def for_displacement(distance: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0, p0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> JounceAxis:
        """
        The plan of shape (b, c) that moves by distance [m].
        """
    def __init__(self, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0, p0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float, float, float, float]:
        """
        (position, velocity, acceleration, jerk, snap) at time t.
        """
    @property
    def a(self) -> float:
        ...
    @property
    def b(self) -> float:
        ...
    @property
    def breakpoints(self) -> list[float]:
        """
        Piece boundaries [s] (where the snap's derivative jumps); empty if it does not move.
        """
    @property
    def c(self) -> float:
        ...
    @property
    def cruise_velocity(self) -> float:
        ...
    @property
    def displacement(self) -> float:
        ...
    @property
    def t0(self) -> float:
        ...
    @property
    def t_end(self) -> float:
        ...
class JounceTrajectory:
    """
    A 3-D plan: one ``JounceAxis`` per world axis (x, y, z) from ``start``, constant yaw ``psi``.
    """
    @staticmethod
    def line(start: numpy.typing.ArrayLike, end: numpy.typing.ArrayLike, b: typing.SupportsFloat | typing.SupportsIndex = 0.5, c: typing.SupportsFloat | typing.SupportsIndex = 1.0, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0, psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> JounceTrajectory:
        """
        Straight plan from start to end, every axis of shape (b, c).
        """
    def __init__(self, axes: collections.abc.Sequence[JounceAxis], start: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> dict:
        """
        Planned pos, vel, acc, jerk, snap (each (3,)) and psi at time t.
        """
    @property
    def axes(self) -> tuple[JounceAxis, JounceAxis, JounceAxis]:
        ...
    @property
    def breakpoints(self) -> list[float]:
        """
        Every axis's piece boundaries [s], sorted (the controllers' stop_times()).
        """
    @property
    def final_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def t_end(self) -> float:
        ...
class Allocation:
    """
    Result of ``allocate`` (and of a controller's command): best feasible rotor speeds and what they deliver.
    
    Attributes
    ----------
    omega : numpy.ndarray (4,)
        Rotor speeds [rad/s] within [0, omega_max].
    thrust : float
        Thrust delivered [N].
    tau_B : numpy.ndarray (3,)
        Body torques delivered [N m].
    tilt_scale, yaw_scale : float
        Fractions in [0, 1] of the requested roll/pitch and yaw torques delivered.
    saturated : tuple of str
        The commands not met in full: "thrust", "roll", "pitch", "yaw".
    feasible : bool
        No command saturated.
    """
    def __repr__(self) -> str:
        ...
    @property
    def feasible(self) -> bool:
        ...
    @property
    def omega(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def saturated(self) -> tuple:
        ...
    @property
    def tau_B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def thrust(self) -> float:
        ...
    @property
    def tilt_scale(self) -> float:
        ...
    @property
    def yaw_scale(self) -> float:
        ...
class ControllerCommand:
    """
    A controller's full command at (t, x) (``controller.command(t, x)``).
    
    Attributes
    ----------
    eta, eta_dot, eta_ddot : numpy.ndarray (3,)
        Commanded (phi, theta, psi) [rad] and their rates [rad/s] and accelerations [rad/s^2].
    thrust : float
        Requested thrust [N].
    tau_B : numpy.ndarray (3,)
        Requested body torques [N m].
    allocation : Allocation
        The rotor speeds realising it within the limits, and what they deliver.
    """
    def __repr__(self) -> str:
        ...
    @property
    def allocation(self) -> Allocation:
        ...
    @property
    def eta(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def eta_ddot(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def eta_dot(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def tau_B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def thrust(self) -> float:
        ...
class PdGains:
    """
    Gains of eq. (23); Luukkonen's Table 2 by default (keyword arguments).
    """
    FIELDS: typing.ClassVar[tuple] = ('kz_p', 'kz_d', 'kphi_p', 'kphi_d', 'ktheta_p', 'ktheta_d', 'kpsi_p', 'kpsi_d')
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, other: PdGains) -> bool:
        ...
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, **kwargs) -> None:
        """
        PdGains(**gains): any of FIELDS by keyword, the rest Table 2.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def kphi_d(self) -> float:
        ...
    @kphi_d.setter
    def kphi_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kphi_p(self) -> float:
        ...
    @kphi_p.setter
    def kphi_p(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kpsi_d(self) -> float:
        ...
    @kpsi_d.setter
    def kpsi_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kpsi_p(self) -> float:
        ...
    @kpsi_p.setter
    def kpsi_p(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ktheta_d(self) -> float:
        ...
    @ktheta_d.setter
    def ktheta_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ktheta_p(self) -> float:
        ...
    @ktheta_p.setter
    def ktheta_p(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kz_d(self) -> float:
        ...
    @kz_d.setter
    def kz_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kz_p(self) -> float:
        ...
    @kz_p.setter
    def kz_p(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PdController(Controller):
    """
    PD stabilisation of altitude and attitude, Luukkonen (2011) eq. (23) with the inverse rotor map
    eq. (24) inside the rotor limits (``allocate``). x and y are not controlled.
    
    Parameters
    ----------
    params : Params
        The controller's model of the vehicle.
    gains : PdGains, optional
        Table 2 by default.
    z_d : float
        Desired altitude [m].
    eta_d : array_like (3,)
        Desired (phi, theta, psi) [rad].
    """
    def __getstate__(self) -> tuple[Params, PdGains, float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
    def __init__(self, params: Params = ..., gains: PdGains = ..., z_d: typing.SupportsFloat | typing.SupportsIndex = 0.0, eta_d: numpy.typing.ArrayLike = (0.0, 0.0, 0.0)) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def command(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> ControllerCommand:
        """
        The full command at (t, x) as a ControllerCommand: commanded angles ``eta``, rates, ``thrust``, ``tau_B`` and the ``allocation`` (rotor speeds, delivered thrust and torques, which commands ``saturated``).
        """
    @property
    def eta_d(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Desired (phi, theta, psi) [rad].
        """
    @property
    def gains(self) -> PdGains:
        """
        Its PdGains.
        """
    @property
    def params(self) -> typing.Any:
        """
        The controller's Params (read-only).
        """
    @property
    def z_d(self) -> float:
        """
        Desired altitude [m].
        """
class FeedforwardController(Controller):
    """
    Luukkonen (2011) section 5.1: open-loop inversion of a plan (eq. 25-27 with erratum E7, the drag on
    the airspeed; torques from Euler's equation with the full inertia tensor, eq. 20 with erratum E8 for a
    diagonal one; the rotor gyroscopic term included) -- rotor speeds as a function of time.
    """
    def __init__(self, params: Params, plan: JounceTrajectory) -> None:
        ...
    def command(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> ControllerCommand:
        """
        The full command at (t, x) as a ControllerCommand: commanded angles ``eta``, rates, ``thrust``, ``tau_B`` and the ``allocation`` (rotor speeds, delivered thrust and torques, which commands ``saturated``).
        """
    @property
    def plan(self) -> JounceTrajectory:
        """
        The plan it inverts.
        """
class IntegratedPdGains:
    """
    Gains of eq. (29)-(30) per axis / angle; Luukkonen's Table 3 by default.
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def katt_d(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @katt_d.setter
    def katt_d(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def katt_p(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @katt_p.setter
    def katt_p(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def kd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @kd.setter
    def kd(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def kdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @kdd.setter
    def kdd(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def kp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @kp.setter
    def kp(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class IntegratedPdController(Controller):
    """
    Luukkonen (2011) section 5.2: the trajectory inversion with d from a PD on position, eq. (29) (the
    measured acceleration eliminated through eq. 27: erratum E10), and the attitude PD of eq. (30).
    """
    def __init__(self, params: Params, plan: JounceTrajectory, gains: IntegratedPdGains = ...) -> None:
        ...
    def command(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> ControllerCommand:
        """
        The full command at (t, x) as a ControllerCommand: commanded angles ``eta``, rates, ``thrust``, ``tau_B`` and the ``allocation`` (rotor speeds, delivered thrust and torques, which commands ``saturated``).
        """
    @property
    def plan(self) -> JounceTrajectory:
        """
        The plan it follows.
        """
class CheckpointController(Controller):
    """
    Luukkonen (2011) Fig. 14: fly through checkpoints with the section 5.1 feedforward, replanning from
    the actual position whenever a leg's plan ends (to the next checkpoint if within ``radius``, else to
    the same one). Has memory: use it sampled (the default), and ``reset()`` before reusing it.
    ``simulate`` updates this object (``legs``, ``reached`` after the run) and so runs it in one call
    at a time: a second concurrent ``simulate`` with it (another thread) raises RuntimeError.
    """
    def __init__(self, params: Params, checkpoints: numpy.typing.ArrayLike, *, b: typing.SupportsFloat | typing.SupportsIndex = 0.5, c: typing.SupportsFloat | typing.SupportsIndex = 1.0, radius: typing.SupportsFloat | typing.SupportsIndex = 0.25, max_legs: typing.SupportsInt | typing.SupportsIndex = 100) -> None:
        ...
    @property
    def arrival_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def arrival_time(self) -> float:
        """
        When the destination was found reached [s] (NaN before).
        """
    @property
    def checkpoints_reached(self) -> int:
        ...
    @property
    def legs(self) -> list:
        """
        Every leg planned: (t0, from, to, checkpoint index).
        """
    @property
    def reached(self) -> bool:
        """
        All checkpoints reached.
        """
class Se3Gains:
    """
    Gains of the SE(3) controller, normalised by the mass and the inertia (as RotorPy's SE3Control, whose
    defaults they are): ``k_x`` [1/s^2] and ``k_v`` [1/s] per world axis, ``k_R`` [1/s^2] and ``k_w``
    [1/s] per body axis. Each is a number (every axis) or 3 values, finite and > 0.
    """
    def __init__(self, *, k_x: typing.Any = None, k_v: typing.Any = None, k_R: typing.Any = None, k_w: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def k_R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Attitude gains [1/s^2].
        """
    @property
    def k_v(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Velocity gains [1/s].
        """
    @property
    def k_w(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Rate gains [1/s].
        """
    @property
    def k_x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Position gains [1/s^2].
        """
class FlatReference:
    """
    What ``Se3Controller`` tracks. Subclass it in Python and override ``at(t)``, returning a dict with
    ``pos``, ``vel``, ``acc``, ``jerk``, ``snap`` (3,) [m, m/s, ...] and ``psi``, ``psi_dot``,
    ``psi_ddot`` [rad, rad/s, rad/s^2] (missing keys are zero). Optionally override ``attitude(t)``:
    None (position mode) or a dict ``R_c`` (3, 3), ``thrust`` [N], ``w_c``, ``w_c_dot`` (3,) that commands
    the attitude directly (a flip). The library's references: ``HoverReference``,
    ``LemniscateReference``, ``FlipReference``.
    """
    def __init__(self) -> None:
        ...
    def at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> dict:
        """
        The flat output at time t [s], as a dict.
        """
    def attitude(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Any:
        """
        None (position mode) or the attitude command at t, as a dict (R_c, thrust, w_c, w_c_dot).
        """
    def breakpoints(self) -> list[float]:
        """
        Times [s] where the reference is not smooth (a mode switch; FlipReference: its start and end); Se3Controller.stop_times() returns them. A subclass may override it; none by default.
        """
class HoverReference(FlatReference):
    """
    Hold ``position`` (3,) [m] at yaw ``yaw`` [rad].
    """
    def __init__(self, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
class LemniscateReference(FlatReference):
    """
    A figure-eight at constant yaw, ``x = c_x + a sin(w t)``, ``y = c_y + (b/2) sin(2 w t)``, ``z = c_z``,
    ``w = 2 pi / period``, with its derivatives up to the snap in closed form.
    """
    def __init__(self, center: numpy.typing.ArrayLike = (0.0, 0.0, 1.0), a: typing.SupportsFloat | typing.SupportsIndex = 1.0, b: typing.SupportsFloat | typing.SupportsIndex = 1.0, period: typing.SupportsFloat | typing.SupportsIndex = 6.0, yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def period(self) -> float:
        """
        Period [s].
        """
class FlipReference(FlatReference):
    """
    Hold ``position``, and over [t_start, t_start + duration] turn a full 360 deg about the body axis
    ``axis`` (default y_B: through theta = 90 deg, where Euler angles are singular) in attitude mode at
    thrust ``thrust`` [N]. The angle follows a quintic from rest to rest. Afterwards the position loop
    brings the drone back.
    """
    def __init__(self, position: numpy.typing.ArrayLike, t_start: typing.SupportsFloat | typing.SupportsIndex, duration: typing.SupportsFloat | typing.SupportsIndex, thrust: typing.SupportsFloat | typing.SupportsIndex, axis: numpy.typing.ArrayLike = (0.0, 1.0, 0.0), yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def duration(self) -> float:
        """
        Length of the flip [s].
        """
    @property
    def t_start(self) -> float:
        """
        Start of the flip [s].
        """
class Se3Controller(Controller):
    """
    Geometric tracking on SE(3), Lee, Leok & McClamroch (2010), in this engine's z-up frames, with the
    reference's exact feed-forward rates, drag compensation and the best-feasible allocation. A pure
    function of (t, x): runs sampled or continuously with every method. See docs/motors-and-se3.md.
    
    Parameters
    ----------
    params : Params
        The controller's model of the vehicle.
    reference : FlatReference
        What to track (``HoverReference``, ``LemniscateReference``, ``FlipReference`` or a subclass).
    gains : Se3Gains, optional
        RotorPy's defaults.
    """
    def __init__(self, params: Params, reference: FlatReference, gains: Se3Gains = ...) -> None:
        ...
    def law(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> tuple[float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        """
        Thrust [N] and body torques tau_B (3,) [N m] before the allocation.
        """
    @property
    def gains(self) -> Se3Gains:
        """
        Its Se3Gains.
        """
    @property
    def params(self) -> typing.Any:
        """
        The controller's Params (read-only).
        """
    @property
    def reference(self) -> FlatReference:
        """
        Its FlatReference.
        """
class EigenvalueInfo:
    """
    One distinct eigenvalue (a cluster within tol) of a StabilityReport.
    """
    def __repr__(self) -> str:
        ...
    @property
    def algebraic_multiplicity(self) -> int:
        """
        How many of the n eigenvalues it stands for.
        """
    @property
    def index(self) -> int:
        """
        Its multiplicity as a root of the minimal polynomial (the size of its largest Jordan block).
        """
    @property
    def value(self) -> complex:
        """
        The eigenvalue (complex).
        """
class StabilityReport:
    """
    The result of ``stability(A)``: read-only.
    """
    def __repr__(self) -> str:
        ...
    @property
    def classification(self) -> str:
        """
        "asymptotically stable", "marginally stable" or "unstable".
        """
    @property
    def distinct(self) -> tuple:
        """
        The distinct eigenvalues, a tuple of EigenvalueInfo.
        """
    @property
    def eigenvalues(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        """
        All n eigenvalues (n,), complex.
        """
    @property
    def minimal_polynomial(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Coefficients of the minimal polynomial, highest power first (monic, real).
        """
class LqrController(Controller):
    """
    LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
    yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
    plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"], bool, float]:
        ...
    def __init__(self, K: numpy.typing.ArrayLike, x_ref: numpy.typing.ArrayLike, omega_ref: numpy.typing.ArrayLike, squared_inputs: bool = False, omega_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        The law from its pieces: gain K (4, 12), reference state and rotor speeds, the input kind and the upper clip (``design_hover_lqr`` designs K on a model).
        """
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
        """
    @property
    def omega_max(self) -> float:
        """
        Upper clip of every rotor command [rad/s].
        """
    @property
    def omega_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def squared_inputs(self) -> bool:
        ...
    @property
    def x_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class LqrControllerEulerLagrange(Controller):
    """
    LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
    yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
    plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"], bool, float]:
        ...
    def __init__(self, K: numpy.typing.ArrayLike, x_ref: numpy.typing.ArrayLike, omega_ref: numpy.typing.ArrayLike, squared_inputs: bool = False, omega_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        The law from its pieces: gain K (4, 12), reference state and rotor speeds, the input kind and the upper clip (``design_hover_lqr`` designs K on a model).
        """
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
        """
    @property
    def omega_max(self) -> float:
        """
        Upper clip of every rotor command [rad/s].
        """
    @property
    def omega_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def squared_inputs(self) -> bool:
        ...
    @property
    def x_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class LqrControllerTangPhelps(Controller):
    """
    LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
    yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
    plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"], bool, float]:
        ...
    def __init__(self, K: numpy.typing.ArrayLike, x_ref: numpy.typing.ArrayLike, omega_ref: numpy.typing.ArrayLike, squared_inputs: bool = False, omega_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        The law from its pieces: gain K (4, 12), reference state and rotor speeds, the input kind and the upper clip (``design_hover_lqr`` designs K on a model).
        """
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
        """
    @property
    def omega_max(self) -> float:
        """
        Upper clip of every rotor command [rad/s].
        """
    @property
    def omega_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def squared_inputs(self) -> bool:
        ...
    @property
    def x_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class LqrControllerLinear(Controller):
    """
    LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
    yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
    plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"], bool, float]:
        ...
    def __init__(self, K: numpy.typing.ArrayLike, x_ref: numpy.typing.ArrayLike, omega_ref: numpy.typing.ArrayLike, squared_inputs: bool = False, omega_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        The law from its pieces: gain K (4, 12), reference state and rotor speeds, the input kind and the upper clip (``design_hover_lqr`` designs K on a model).
        """
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
        """
    @property
    def omega_max(self) -> float:
        """
        Upper clip of every rotor command [rad/s].
        """
    @property
    def omega_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def squared_inputs(self) -> bool:
        ...
    @property
    def x_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
class SolverStats:
    """
    What the integrator did during a run (``Trajectory.stats``): counts, zero for what the method does
    not do (e.g. ``jac_evals`` for rk4). Fields: steps, rhs_evals, rhs_evals_jacobian, jac_evals, err_test_fails,
    nonlin_iters, nonlin_conv_fails, lin_setups, root_evals, input_updates, reinits (see
    ``SolverStats.FIELDS``). Read as attributes (``stats.steps``) or as a read-only mapping
    (``stats["steps"]``, ``dict(stats)``).
    """
    FIELDS: typing.ClassVar[tuple] = ('steps', 'rhs_evals', 'rhs_evals_jacobian', 'jac_evals', 'err_test_fails', 'nonlin_iters', 'nonlin_conv_fails', 'lin_setups', 'root_evals', 'input_updates', 'reinits')
    __hash__: typing.ClassVar[None] = None
    def __contains__(self, arg0: typing.Any) -> bool:
        ...
    def __eq__(self, arg0: SolverStats) -> bool:
        ...
    def __getitem__(self, name: str) -> typing.Any:
        ...
    def __getstate__(self) -> tuple:
        ...
    def __init__(self) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def as_dict(self) -> dict:
        """
        The fields as a new dict.
        """
    def items(self) -> typing.Any:
        ...
    def keys(self) -> typing.Any:
        ...
    def values(self) -> typing.Any:
        ...
    @property
    def err_test_fails(self) -> int:
        ...
    @property
    def input_updates(self) -> int:
        ...
    @property
    def jac_evals(self) -> int:
        ...
    @property
    def lin_setups(self) -> int:
        ...
    @property
    def nonlin_conv_fails(self) -> int:
        ...
    @property
    def nonlin_iters(self) -> int:
        ...
    @property
    def reinits(self) -> int:
        ...
    @property
    def rhs_evals(self) -> int:
        ...
    @property
    def rhs_evals_jacobian(self) -> int:
        ...
    @property
    def root_evals(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
class Schedule:
    """
    Piecewise-constant rotor speeds: ``speeds[i]`` applies on ``[times[i], times[i+1])`` and the last
    row from ``times[-1]`` on (the first row also before ``times[0]``).
    
    The variable-step methods stop exactly at every breakpoint and restart there when the speeds change.
    Breakpoints within 64 eps (relative, at least 1) of each other are one breakpoint: the solver stops
    at the first and applies the row in force after the last, so a row that lasts less than that is
    skipped (as a fixed step of rk4 or euler skips it unless the step starts inside it).
    
    Parameters
    ----------
    times : array_like, shape (n,)
        Breakpoints [s], strictly increasing.
    speeds : array_like, shape (n, 4)
        Rotor speeds [rad/s], finite and >= 0.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds in force at time t.
        """
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 4]"]]:
        ...
    def __init__(self, times: numpy.typing.ArrayLike, speeds: numpy.typing.ArrayLike) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def speeds(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 4]"]:
        """
        Rotor speeds (n, 4) [rad/s].
        """
    @property
    def times(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Breakpoints [s].
        """
class Event:
    """
    An event ``g(t, x) = 0`` for the variable-step methods (rk45, cvode-bdf, cvode-adams), located on
    the solver's dense output (rk45) or by CVODE's root finding.
    
    Parameters
    ----------
    g : callable
        ``g(t, x) -> float`` with ``x`` of shape (n_states,) of the model simulated. Called from the integration loop (the GIL is held
        for the whole run); exceptions propagate.
    name : str
        Reported in ``Trajectory.events`` and in the stop message.
    direction : {-1, 0, +1}
        Only crossings where g decreases (-1) / increases (+1) through zero; 0: both.
    terminal : bool
        Stop the run at the event (``Trajectory.status == "event"``); otherwise record it and go on.
    
    See also ``Event.crossing`` (a state component reaching a value; evaluated in C++, GIL released).
    """
    @staticmethod
    def crossing(state: typing.Any, value: typing.SupportsFloat | typing.SupportsIndex, *, direction: typing.SupportsInt | typing.SupportsIndex = 0, terminal: bool = True, name: str = '') -> Event:
        """
        The event ``x[state] = value``, e.g. ground contact ``Event.crossing("z", 0.0, direction=-1)``.
        ``state`` is a state name (``STATE_NAMES`` of the model simulated, e.g. ``"qw"`` for
        ``NewtonEulerQuaternion``; resolved when the run starts, ValueError if the model has no such state)
        or an index. Evaluated in C++.
        """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> float:
        """
        g(t, x), x of shape (n_states,) of the model it watches.
        """
    def __init__(self, g: collections.abc.Callable, *, name: str = '', direction: typing.SupportsInt | typing.SupportsIndex = 0, terminal: bool = True) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> int:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def terminal(self) -> bool:
        ...
class SimulateOptions:
    """
    Options of one ``simulate`` run, converted and validated once, in C++ (``quadcopter::SimulateOptions``
    and ``validate_options``). ``simulate`` builds one from its keywords; build one yourself to check or
    reuse a set of options. The parameters are ``simulate``'s (see there); None means "not given" (the
    C++ default), and a variable-step option given to a fixed-step method is an error. Read-only.
    """
    def __init__(self, *, t_final: typing.Any, dt: typing.Any = None, method: str = 'rk4', record_every: typing.Any = 1, rtol: typing.Any = None, atol: typing.Any = None, max_steps: typing.Any = None, max_step: typing.Any = None, first_step: typing.Any = None, t_eval: typing.Any = None, events: typing.Any = None, jacobian: typing.Any = None, control_dt: typing.Any = None, control: typing.Any = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def atol(self) -> typing.Any:
        """
        A number, or one per state.
        """
    @property
    def control(self) -> str:
        ...
    @property
    def control_dt(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def first_step(self) -> float:
        ...
    @property
    def jacobian(self) -> str:
        ...
    @property
    def max_step(self) -> float:
        ...
    @property
    def max_steps(self) -> int:
        ...
    @property
    def method(self) -> str:
        """
        The method's canonical name ("cvode" reads "cvode-bdf").
        """
    @property
    def n_events(self) -> int:
        ...
    @property
    def record_every(self) -> int:
        ...
    @property
    def rtol(self) -> float:
        ...
    @property
    def t_eval(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def t_final(self) -> float:
        ...
    @property
    def variable_step(self) -> bool:
        ...
class _EnvStepper:
    """
    The stepping of ``quadcopter.envs`` in C++ (include/quadcopter/batch/env.hpp); used by its core.
    
    One ``step`` is one action of N environments: the physics (RK4 of NewtonEulerQuaternion, with
    ``motors`` of WithMotors of it, on SIMD lanes; the CTBR rate loop at every physics step), then per environment the step counter, the
    reference, the observation, the reward and the episode's end.
    """
    def __init__(self, ctbr: bool, matrix: bool, dt: typing.SupportsFloat | typing.SupportsIndex, physics_per_action: typing.SupportsInt | typing.SupportsIndex, control_hz: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex, max_rates: typing.Any, rate_gains: typing.Any, arena_low: typing.Any, arena_high: typing.Any, position_scale: typing.SupportsFloat | typing.SupportsIndex, velocity_weight: typing.SupportsFloat | typing.SupportsIndex, rate_weight: typing.SupportsFloat | typing.SupportsIndex, crash_penalty: typing.SupportsFloat | typing.SupportsIndex, obs_high: typing.Any, terms: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0, motors: bool = False) -> None:
        ...
    def step(self, x: numpy.typing.ArrayLike, params: numpy.typing.ArrayLike, steps: numpy.typing.ArrayLike, center: numpy.typing.ArrayLike, amp: numpy.typing.ArrayLike, freq: numpy.typing.ArrayLike, phase: numpy.typing.ArrayLike, actions: numpy.typing.ArrayLike, hold: typing.Any = None) -> tuple:
        """
        One action of every environment; x (N, S) float32/float64 and steps (N,) int64 are updated in place.
        
        Parameters
        ----------
        x : numpy.ndarray (N, S), float32 or float64, C-contiguous; S = 13, or 17 with motors (w1..w4 last)
        params : numpy.ndarray (1, F) or (N, F) float64, F = len(Params.FIELDS), rows validated by ``_env_validate_params``
        steps : numpy.ndarray (N,) int64, actions taken in each episode
        center : numpy.ndarray (N, 3) float64
        amp, freq, phase : numpy.ndarray (N, 3, terms) float64, reference = center + sum amp sin(freq t + phase)
        actions : numpy.ndarray (N, 4) float64, finite and in [-1, 1]
        hold : numpy.ndarray (N,) bool or None, environments not stepped (just reset): reward 0, flags False
        
        Returns
        -------
        tuple
            (obs (N, D) float32, reward (N,), terminated (N,) bool, truncated (N,) bool, position_error (N,),
            crashed, out_of_bounds, diverged (N,) bool)
        """
    @property
    def obs_size(self) -> int:
        """
        Entries of one observation (19 or 24).
        """
    @property
    def state_size(self) -> int:
        """
        Entries of one environment's state (13, or 17 with motors: w1..w4 last).
        """
class Imu:
    """
    An IMU: accelerometer (specific force, body frame [m/s^2]) and gyroscope (body rates [rad/s]).
    
    Per axis, at period ``dt = 1 / rate``: ``y = clip(truth + bias + b_k + N / sqrt(dt) n_k, -range, range)``
    with ``b_{k+1} = b_k + K sqrt(dt) m_k`` (``b_0 = 0``) and standard normal ``n_k, m_k`` (IEEE Std 952 /
    Kalibr's noise model; docs/sensors.md): Allan deviation ``N / sqrt(tau)`` and ``K sqrt(tau / 3)``.
    A drone at rest, level, reads ``+g`` on z. Seeded: the same seed, the same readings on every platform.
    
    Parameters
    ----------
    rate : float
        Samples per second [Hz], > 0.
    accel_noise_density, gyro_noise_density : float
        N [(m/s^2)/sqrt(Hz)], [(rad/s)/sqrt(Hz)], >= 0.
    accel_bias_random_walk, gyro_bias_random_walk : float
        K [(m/s^3)/sqrt(Hz)], [(rad/s^2)/sqrt(Hz)], >= 0.
    accel_bias, gyro_bias : array_like (3,), optional
        Constant biases [m/s^2], [rad/s].
    accel_range, gyro_range : float
        Saturation [m/s^2], [rad/s], > 0 (inf: none).
    seed : int
    """
    def __init__(self, *, rate: typing.SupportsFloat | typing.SupportsIndex = 200.0, accel_noise_density: typing.SupportsFloat | typing.SupportsIndex = 0.0, accel_bias_random_walk: typing.SupportsFloat | typing.SupportsIndex = 0.0, accel_bias: typing.Any = None, accel_range: typing.SupportsFloat | typing.SupportsIndex = ..., gyro_noise_density: typing.SupportsFloat | typing.SupportsIndex = 0.0, gyro_bias_random_walk: typing.SupportsFloat | typing.SupportsIndex = 0.0, gyro_bias: typing.Any = None, gyro_range: typing.SupportsFloat | typing.SupportsIndex = ..., seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def measure(self, f_B: numpy.typing.ArrayLike, w_B: numpy.typing.ArrayLike) -> tuple:
        """
        The next readings of the true specific force ``f_B`` and body rates ``w_B`` (body frame): one
        sample per row, consecutive samples ``1 / rate`` apart. Returns ``(accel, gyro)`` of the same shape.
        """
    def reset(self) -> None:
        """
        Back to the first sample of the seed's sequence.
        """
    @property
    def accel_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The accelerometer's total bias now (constant + walk) [m/s^2].
        """
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The gyroscope's total bias now (constant + walk) [rad/s].
        """
    @property
    def period(self) -> float:
        ...
    @property
    def rate(self) -> float:
        ...
    @property
    def seed(self) -> int:
        ...
class PositionSensor:
    """
    A position and velocity sensor (motion capture, GNSS-like), world frame, with latency.
    
    The reading at time t reports the truth of ``t - latency`` (interpolated linearly between the sensor's
    own samples) plus independent Gaussian noise of standard deviation ``position_noise`` [m] and
    ``velocity_noise`` [m/s] per axis. Seeded.
    
    Parameters
    ----------
    rate : float
        [Hz], > 0.
    position_noise, velocity_noise : float or array_like (3,)
        Standard deviations per world axis, >= 0.
    latency : float
        [s], >= 0.
    seed : int
    """
    def __init__(self, *, rate: typing.SupportsFloat | typing.SupportsIndex = 50.0, position_noise: typing.Any = 0.0, velocity_noise: typing.Any = 0.0, latency: typing.SupportsFloat | typing.SupportsIndex = 0.0, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def measure(self, t: numpy.typing.ArrayLike, position: numpy.typing.ArrayLike, velocity: numpy.typing.ArrayLike) -> numpy.ndarray:
        """
        Stores the truth of times ``t`` (increasing) and returns the readings, shape (n, 7): the time each
        describes (``t - latency``), position (3) and velocity (3); rows of NaN before the sensor has seen
        ``t - latency``.
        """
    def reset(self) -> None:
        """
        Back to the start: no history, the seed's first draw.
        """
    @property
    def latency(self) -> float:
        ...
    @property
    def period(self) -> float:
        ...
    @property
    def rate(self) -> float:
        ...
    @property
    def seed(self) -> int:
        ...
class Magnetometer:
    """
    A three-axis magnetometer: the Earth's field seen from the body, ``R_WB^T field_W + bias + noise``
    (body frame [gauss]). Its horizontal part is the heading reference that makes the yaw observable:
    ``ComplementaryEstimator.correct_heading`` and ``SensedController(..., magnetometer=)`` fuse it. Seeded.
    
    Parameters
    ----------
    rate : float
        [Hz], > 0.
    field_W : array_like (3,)
        The field, world frame [gauss] (default: 0.2 G along x_W, 0.45 G down); its horizontal part (x, y)
        must not be zero.
    noise : float or array_like (3,)
        Standard deviation per body axis [gauss], >= 0.
    bias : array_like (3,), optional
        Constant (hard-iron) offset, body frame [gauss].
    seed : int
    """
    def __init__(self, *, rate: typing.SupportsFloat | typing.SupportsIndex = 50.0, field_W: typing.Any = None, noise: typing.Any = 0.0, bias: typing.Any = None, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def measure(self, R_WB: numpy.typing.ArrayLike) -> typing.Any:
        """
        The next readings at the attitudes ``R_WB`` (body to world), (3, 3) or (n, 3, 3): one sample each,
        consecutive samples ``1 / rate`` apart. Returns (3,) or (n, 3) [gauss], body frame.
        """
    def reset(self) -> None:
        """
        Back to the first sample of the seed's sequence.
        """
    @property
    def bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Constant (hard-iron) offset, body frame [gauss].
        """
    @property
    def field_W(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def noise(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Standard deviation per body axis [gauss].
        """
    @property
    def period(self) -> float:
        ...
    @property
    def rate(self) -> float:
        ...
    @property
    def seed(self) -> int:
        ...
class ComplementaryEstimator:
    """
    A complementary filter: Mahony's attitude filter with gyro-bias estimation (levelled by the
    accelerometer, ``k_acc``, and turned by the velocity innovation, ``k_vel``) and strapdown translation
    pulled by position and velocity readings (``k_pos``, ``k_v``). include/quadcopter/sensors/estimator.hpp,
    docs/sensors.md. The yaw is not observable from the IMU and a position sensor (a gyro bias about z_B
    drifts it): ``correct_heading`` fuses a magnetometer's reading (``k_mag``), which makes it so.
    
    Parameters
    ----------
    x0 : array_like (13,)
        The starting estimate: x y z vx vy vz qw qx qy qz p q r (unit quaternion).
    g : float
        Gravity [m/s^2].
    k_acc, k_vel, k_bias, k_pos, k_v, k_mag : float
        Gains, >= 0: [rad/s], [rad/m], [1/s], [1/s], [1/s], [rad/s].
    """
    def __init__(self, x0: numpy.typing.ArrayLike, *, g: typing.SupportsFloat | typing.SupportsIndex = 9.81, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def correct(self, position: numpy.typing.ArrayLike, velocity: numpy.typing.ArrayLike, period: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Fuses one position/velocity reading (world frame), period [s] after the last.
        """
    def correct_heading(self, m_B: numpy.typing.ArrayLike, field_W: numpy.typing.ArrayLike) -> None:
        """
        Fuses one magnetometer reading m_B (body frame) of the world field field_W: the heading correction
        (about z_W only, gain k_mag) until the next reading.
        """
    def predict(self, accel: numpy.typing.ArrayLike, gyro: numpy.typing.ArrayLike, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Advances the estimate by one IMU sample, dt [s] after the last.
        """
    def state(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
        """
        The estimate (13,): x y z vx vy vz qw qx qy qz p q r.
        """
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class SensedController(Controller):
    """
    A controller flown on the estimated state (software in the loop): at each sample it reads the IMU
    from the model's truth, advances a ComplementaryEstimator, reads the position sensor when due and
    fuses it, and returns the inner controller's command at the estimate. It has memory: simulate it with
    sampled control every ``control_dt = imu.period``. The sensors start from their seeds (copies of
    ``imu`` and ``position``'s settings, not of their state); the estimate starts at the true state of
    the first sample. ``history()`` gives the estimate of every sample. A second run needs ``reset()``
    first (sensors, estimator, history and inner controller back to their start); without it the first
    sample is refused with a ValueError that says so.
    
    Parameters
    ----------
    model : NewtonEuler, NewtonEulerQuaternion, or either with wind
        The model flown (its derivative gives the accelerometer's truth).
    controller : Controller
        The inner controller (kept alive by this one).
    imu : sensors.Imu
    position : sensors.Position
    magnetometer : sensors.Magnetometer, optional
        Read at its own rate and fused by ``correct_heading``: the heading (and the z gyro bias) become
        observable.
    k_acc, k_vel, k_bias, k_pos, k_v, k_mag : float
        The estimator's gains (ComplementaryEstimator).
    """
    @typing.overload
    def __init__(self, model: NewtonEuler, controller: Controller, imu: Imu, position: PositionSensor, *, magnetometer: Magnetometer = None, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    @typing.overload
    def __init__(self, model: NewtonEulerQuaternion, controller: Controller, imu: Imu, position: PositionSensor, *, magnetometer: Magnetometer = None, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    @typing.overload
    def __init__(self, model: NewtonEulerWithWind, controller: Controller, imu: Imu, position: PositionSensor, *, magnetometer: Magnetometer = None, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    @typing.overload
    def __init__(self, model: NewtonEulerQuaternionWithWind, controller: Controller, imu: Imu, position: PositionSensor, *, magnetometer: Magnetometer = None, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    @typing.overload
    def __init__(self, model: RegistryProbe, controller: Controller, imu: Imu, position: PositionSensor, *, magnetometer: Magnetometer = None, k_acc: typing.SupportsFloat | typing.SupportsIndex = 0.05, k_vel: typing.SupportsFloat | typing.SupportsIndex = 0.5, k_bias: typing.SupportsFloat | typing.SupportsIndex = 0.2, k_pos: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_v: typing.SupportsFloat | typing.SupportsIndex = 4.0, k_mag: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def history(self) -> tuple[numpy.ndarray, numpy.ndarray]:
        """
        (t (n,), x (n, 13)): the time and the estimate of every sample so far.
        """
    @property
    def gyro_bias(self) -> typing.Any:
        """
        The estimator's gyro bias now [rad/s] (None before the first sample).
        """
@typing.overload
def _attitude_truth(model: NewtonEuler, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerQuaternion, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerWithMotors, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerQuaternionWithMotors, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerWithWind, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerQuaternionWithWind, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: NewtonEulerQuaternionWithMotorsWithWind, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
@typing.overload
def _attitude_truth(model: RegistryProbe, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.
    """
def _batch_sincos(x: numpy.ndarray) -> tuple:
    """
    The batched kernels' vectorised sincos at the current level (tests): (sin x, cos x).
    """
def _env_observation_layout(matrix: bool) -> list:
    """
    The observation's parts in order: (name, entries, bound) each (batch/env.hpp).
    """
def _env_reference(center: typing.Any, amp: typing.Any, freq: typing.Any, phase: typing.Any, t: typing.Any) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Reference position and velocity (N, 3) at times t (N,) [s]: the law env steps use.
    """
def _env_validate_params(params: typing.Any, float_physics: bool = False) -> None:
    """
    ValueError unless every row (N, F) float64 is a valid Params, also rounded to float32 with
    float_physics (once per episode: the steps trust the rows).
    """
@typing.overload
def _imu_truth(model: NewtonEuler, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerQuaternion, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerWithMotors, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerQuaternionWithMotors, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerWithWind, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerQuaternionWithWind, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: NewtonEulerQuaternionWithMotorsWithWind, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _imu_truth(model: RegistryProbe, t: numpy.typing.ArrayLike, x: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].
    """
@typing.overload
def _record(model: NewtonEuler) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: EulerLagrange) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: TangPhelps) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerInWindField) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: LinearModel) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerQuaternion) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerWithMotors) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerQuaternionWithMotors) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerWithWind) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerQuaternionWithWind) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: NewtonEulerQuaternionWithMotorsWithWind) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
@typing.overload
def _record(model: RegistryProbe) -> tuple:
    """
    The model's derivative recorded once on symbolic x and u, its parameters as constants: (nodes, outputs, n_states, n_inputs, state_names), a node (op, args, value) with args the indices of earlier nodes. ValueError when the law cannot be recorded (a wind that depends on time). Used by quadcopter.export.
    """
def _rollout(x0: numpy.typing.ArrayLike, omega: typing.Any = None, dt: typing.Any = 0.001, steps: typing.Any = 1, *, model: typing.Any, params: typing.Any = None, method: str = 'rk4', record_every: typing.Any = None, threads: typing.Any = None, controller: typing.Any = None, x_ref: typing.Any = None, ctbr: typing.Any = None, rate_gains: typing.Any = None, wind: typing.Any = None, t0: typing.Any = 0.0, progress: typing.Any = None, progress_interval: typing.SupportsFloat | typing.SupportsIndex = 0.1, block_steps: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple:
    """
    Low-level batched rollout; use ``quadcopter.rollout``, which forwards its arguments here by name.
    
    The arguments are those of ``quadcopter.rollout`` except: ``model`` (keyword) is required and is a class
    (``MODEL_REGISTRY`` entries with ``batch``), never an instance; ``params`` is None or an array (1, F) or
    (N, F) of float64, F = len(Params.FIELDS), columns in that order; ``controller`` is None, an
    LqrController, a gain K (4, 12) or a PdController (not "pd" or a mapping); ``progress`` is None or
    a callable(done, total), called with the GIL held every ``progress_interval`` seconds;
    ``block_steps`` is the steps per block (0 = automatic).
    
    Returns
    -------
    tuple
        (final (N, S), recorded (steps // record_every + 1, N, S) or None, status (N,) uint8,
        fail_step (N,) int64, message str, threads used int), S = model.n_states
    """
def _scenario_setup(name: str, params: Params = ...) -> tuple[typing.Any, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Any]:
    """
    (model, x0, input) of a named scenario: the objects of its one C++ definition, a fresh input each call.
    """
@typing.overload
def _simulate(model: NewtonEuler, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: EulerLagrange, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: TangPhelps, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerInWindField, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: LinearModel, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerQuaternion, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerWithMotors, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerQuaternionWithMotors, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerWithWind, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerQuaternionWithWind, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: NewtonEulerQuaternionWithMotorsWithWind, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: RegistryProbe, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
def allocate(params: Params, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike) -> Allocation:
    """
    Best feasible rotor speeds for thrust [N] and body torques tau_B (3,) [N m] within [0, omega_max]:
    thrust clipped first, then roll/pitch scaled together, yaw scaled last (given up first).
    
    Returns
    -------
    Allocation
        ``omega`` (4,), delivered ``thrust`` and ``tau_B``, ``tilt_scale`` and ``yaw_scale`` in [0, 1],
        ``saturated``: the names of the commands not met in full ("thrust", "roll", "pitch", "yaw").
    
    Raises
    ------
    ValueError
        A non-finite thrust or tau_B, or a request so large that its squared rotor speeds (eq. 24)
        overflow a double (e.g. thrust = 1e308 N): the speeds would not be finite.
    """
def batch_isa() -> str:
    """
    The x86-64 level the batched kernels (``rollout``) run at: 'baseline' (SSE2), 'avx2' (AVX2 + FMA) or
    'avx512' (AVX-512 F/DQ/VL). At import: the widest this CPU runs, lowered by the environment variable
    QUADCOPTER_BATCH_ISA; ``set_batch_isa`` changes it.
    """
def batch_isa_levels() -> list[str]:
    """
    The levels ``set_batch_isa`` accepts here, narrowest first: those this CPU runs and this build has.
    """
def batch_lanes(dtype: typing.Any) -> int:
    """
    Drones per lane vector at the current level for float32 or float64 (one register of the level).
    """
def body_to_euler_rates(eta: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    W_eta^-1 of eq. (4): Euler-angle rates = W_eta^-1 @ body rates.
    """
def controllability_matrix(A: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    [B, AB, ..., A^(n-1) B], shape (n, n m).
    """
@typing.overload
def design_hover_lqr(model: NewtonEuler, Q: numpy.typing.ArrayLike, R: numpy.typing.ArrayLike, squared_inputs: bool = False, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[LqrController, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]]:
    """
    Design an LQR on the exact linearisation of ``model`` at hover (position, yaw psi).
    
    Returns
    -------
    controller : LqrController
        Callable ``controller(t, x) -> omega``.
    P : numpy.ndarray, shape (12, 12)
        Riccati solution.
    closed_loop_eigenvalues : numpy.ndarray, shape (12,), complex
    """
@typing.overload
def design_hover_lqr(model: EulerLagrange, Q: numpy.typing.ArrayLike, R: numpy.typing.ArrayLike, squared_inputs: bool = False, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[LqrControllerEulerLagrange, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]]:
    """
    Design an LQR on the exact linearisation of ``model`` at hover (position, yaw psi).
    
    Returns
    -------
    controller : LqrController
        Callable ``controller(t, x) -> omega``.
    P : numpy.ndarray, shape (12, 12)
        Riccati solution.
    closed_loop_eigenvalues : numpy.ndarray, shape (12,), complex
    """
@typing.overload
def design_hover_lqr(model: TangPhelps, Q: numpy.typing.ArrayLike, R: numpy.typing.ArrayLike, squared_inputs: bool = False, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[LqrControllerTangPhelps, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]]:
    """
    Design an LQR on the exact linearisation of ``model`` at hover (position, yaw psi).
    
    Returns
    -------
    controller : LqrController
        Callable ``controller(t, x) -> omega``.
    P : numpy.ndarray, shape (12, 12)
        Riccati solution.
    closed_loop_eigenvalues : numpy.ndarray, shape (12,), complex
    """
@typing.overload
def design_hover_lqr(model: LinearModel, Q: numpy.typing.ArrayLike, R: numpy.typing.ArrayLike, squared_inputs: bool = False, position: numpy.typing.ArrayLike = (0.0, 0.0, 0.0), psi: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[LqrControllerLinear, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]]:
    """
    Design an LQR on the exact linearisation of ``model`` at hover (position, yaw psi).
    
    Returns
    -------
    controller : LqrController
        Callable ``controller(t, x) -> omega``.
    P : numpy.ndarray, shape (12, 12)
        Riccati solution.
    closed_loop_eigenvalues : numpy.ndarray, shape (12,), complex
    """
def euler_rates_to_body(eta: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    W_eta of eq. (4): body rates = W_eta @ Euler-angle rates.
    """
@typing.overload
def euler_step(model: NewtonEuler, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: EulerLagrange, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: TangPhelps, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerQuaternion, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerWithMotors, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerQuaternionWithMotors, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerQuaternionWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: NewtonEulerQuaternionWithMotorsWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
@typing.overload
def euler_step(model: RegistryProbe, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant (from time ``t`` [s], keyword, for a model in a time-varying wind).
    """
def euler_to_quaternion_state(x: numpy.typing.ArrayLike) -> numpy.ndarray:
    """
    NewtonEuler state(s) (12,) or (n, 12) -> NewtonEulerQuaternion state(s) (13,) or (n, 13): the same
    position, velocity and body rates, the quaternion of the ZYX Euler angles (same R_WB). Defined for
    every attitude, theta = +-90 deg included.
    """
def hover_speed(params: Params = ...) -> float:
    """
    Rotor speed of hover, sqrt(m g / 4 k) [rad/s].
    """
def linear_response(A: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike, K: numpy.typing.ArrayLike, x0: numpy.typing.ArrayLike, t_final: typing.SupportsFloat | typing.SupportsIndex, n_samples: typing.SupportsInt | typing.SupportsIndex) -> tuple[numpy.ndarray, numpy.ndarray, numpy.ndarray]:
    """
    Exact response of x_dot = (A - B K) x from x0 on ``n_samples`` evenly spaced times over [0, t_final]
    (matrix exponential, no integration error).
    
    Returns
    -------
    t : (n_samples,)
    x : (n_samples, n)
    u : (n_samples, m), u = -K x
    """
def lqr(A: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike, Q: numpy.typing.ArrayLike, R: numpy.typing.ArrayLike) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]]:
    """
    Continuous-time LQR: minimises the integral of x^T Q x + u^T R u subject to x_dot = A x + B u.
    
    Solves A^T P + P A - P B R^-1 B^T P + Q = 0 by the Schur method on the (scaled) Hamiltonian with
    Newton-Kleinman refinement (for n <= 20).
    
    Returns
    -------
    K : numpy.ndarray, shape (m, n)
        Optimal gain, u = -K x.
    P : numpy.ndarray, shape (n, n)
        Stabilising Riccati solution.
    closed_loop_eigenvalues : numpy.ndarray, shape (n,), complex
        eig(A - B K).
    
    Raises
    ------
    ValueError
        Mismatched shapes, non-finite entries, Q not symmetric positive semi-definite, R not
        positive definite, or no stabilising solution ((A, B) not stabilisable, or a mode on the
        imaginary axis that Q does not see).
    RuntimeError
        If the problem is too ill-conditioned for the computed closed loop to come out stable.
    """
def luukkonen_checkpoint_wind(seed: typing.SupportsInt | typing.SupportsIndex = 2011) -> WindField:
    """
    The checkpoint flight's wind field.
    """
def luukkonen_checkpoints() -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    Fig. 14's checkpoints (n, 3) [m]; the last is the destination.
    """
def luukkonen_feedforward_plan() -> JounceTrajectory:
    """
    Section 5.1's plan (a=1, b=0.5, c=2 along x).
    """
def luukkonen_integrated_pd_plan() -> JounceTrajectory:
    """
    Section 5.2's plan.
    """
def luukkonen_open_loop_schedule(params: Params = ..., *, climb: typing.SupportsFloat | typing.SupportsIndex = 53.0, roll: typing.SupportsFloat | typing.SupportsIndex = 20.5, pitch: typing.SupportsFloat | typing.SupportsIndex = 20.0, yaw: typing.SupportsFloat | typing.SupportsIndex = 47.0) -> Schedule:
    """
    Rotor-speed schedule of Luukkonen (2011) section 3: eight 0.25 s phases around hover (climb and stop,
    roll and stop, pitch and stop, yaw and stop), then hover. The steps [rad/s] are this engine's choice
    (the paper prints none), tuned to its reported outcomes.
    """
def luukkonen_pd_initial_state() -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    Section 4's initial state: z = 1 m, angles 10 deg.
    """
def matrix_rank(M: numpy.typing.ArrayLike, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-10) -> int:
    """
    Numerical rank by SVD (relative tolerance rtol).
    """
def mixer_matrix(params: Params = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    """
    Matrix M with [T, tau_phi, tau_theta, tau_psi] = M @ omega**2, eq. (7)-(8).
    """
def quaternion_rotation_WB(q: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    R_WB of the quaternion q = (qw, qx, qy, qz) (Hamilton, scalar first), divided by |q|^2, so any non-zero
    q gives a rotation: maps body vectors to the world frame (NewtonEulerQuaternion's attitude).
    """
def quaternion_to_euler_state(x: numpy.typing.ArrayLike) -> numpy.ndarray:
    """
    NewtonEulerQuaternion state(s) (13,) or (n, 13) -> NewtonEuler state(s) (12,) or (n, 12): ZYX Euler
    angles phi, psi in [-pi, pi], theta in [-pi/2, pi/2]; q and -q give the same state. At theta = +-90
    deg the angles are one valid split (NewtonEuler itself is singular there). Each quaternion must be
    of unit norm (NewtonEulerQuaternion.NORM_TOLERANCE).
    """
def rate_control(params: Params, thrust: typing.SupportsFloat | typing.SupportsIndex, w_cmd: numpy.typing.ArrayLike, w_B: numpy.typing.ArrayLike, k_w: numpy.typing.ArrayLike = (20.0, 20.0, 10.0)) -> Allocation:
    """
    The body-rate loop (collective thrust and body rates, CTBR; include/quadcopter/control/rate.hpp) of
    one drone: torques ``tau_B = I k_w o (w_cmd - w_B) + w_B x I w_B`` for thrust [N], commanded rates
    w_cmd (3,) and body rates w_B (3,) [rad/s], then their best-feasible allocation (``allocate``). The
    same law ``rollout(ctbr=...)`` runs in the loop of every drone.
    
    Returns
    -------
    Allocation
        ``omega`` (4,) [rad/s] and what was delivered (see ``allocate``).
    
    Raises
    ------
    ValueError
        A non-finite input, a gain k_w (3,) that is not finite and > 0, or rates so large that the
        torques or their squared rotor speeds overflow a double.
    """
@typing.overload
def rk4_step(model: NewtonEuler, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: EulerLagrange, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: TangPhelps, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerQuaternion, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerWithMotors, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerQuaternionWithMotors, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerQuaternionWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: NewtonEulerQuaternionWithMotorsWithWind, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex, *, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[17, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
@typing.overload
def rk4_step(model: RegistryProbe, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[13, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant. A bare step:
    it does not project a quaternion state back onto |q| = 1 (``simulate`` does). A model in a
    time-varying wind takes the step's start time ``t`` [s] (keyword).
    
    Returns
    -------
    numpy.ndarray, shape (n_states,)
    """
def rotation_WB(eta: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    R_WB = Rz(psi) Ry(theta) Rx(phi), eq. (3): maps body vectors to the world frame.
    """
def rotor_speeds(params: Params, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    Rotor speeds [rad/s] realising thrust [N] and body torques tau_B (3,) [N m], eq. (24) corrected.
    
    Raises
    ------
    ValueError
        If the request is infeasible (a squared speed < 0 or a speed above omega_max); the message
        names the rotor.
    """
def rotor_wrench(params: Params, omega: numpy.typing.ArrayLike) -> tuple[float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
    """
    Thrust T [N] and body torques tau_B (3,) [N m] from rotor speeds omega (4,) [rad/s], eq. (6)-(8).
    """
def set_batch_isa(level: str) -> str:
    """
    Runs the batched kernels at ``level`` from now on (every thread); returns the previous level.
    ValueError when this CPU or build does not have it (``batch_isa_levels``). Every level gives the same
    results, bit for bit (no FMA contraction), for any thread count.
    """
def squared_rotor_speeds(params: Params, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    """
    Squared rotor speeds realising thrust and torques exactly, eq. (24) corrected; may be negative.
    """
def stability(A: numpy.typing.ArrayLike, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-08) -> StabilityReport:
    """
    Stability of ``x_dot = A x`` (Tang & Phelps section 2.3).
    
    Asymptotically stable iff every eigenvalue has Re < 0; marginally stable iff every Re <= 0 and those
    on the imaginary axis are simple roots of the minimal polynomial; unstable otherwise.
    
    Returns
    -------
    StabilityReport
        ``classification``, ``eigenvalues`` (n,), ``distinct`` (EigenvalueInfo: value, algebraic
        multiplicity, index in the minimal polynomial), ``minimal_polynomial`` (highest power first).
    """
def tang_phelps_lqr_controller(model: LinearModel) -> LqrControllerLinear:
    """
    Their LQR (Q = I, R = I) on the printed matrices, for a LinearModel.
    """
def tang_phelps_printed_linearization(appendix: bool = True) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]]:
    """
    Tang & Phelps' printed A (12, 12), B (12, 4) (inputs Omega^2) and initial state X0 (Appendix A).
    """
def tang_phelps_printed_model(params: Params = ...) -> LinearModel:
    """
    Tang & Phelps' printed A, B (Appendix A) as a LinearModel on squared rotor speeds.
    """
def tilt_thrust(params: Params, d: numpy.typing.ArrayLike, psi: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float, float]:
    """
    eq. (26) with erratum E7: (phi, theta, thrust) producing d (eq. 27, world frame) at yaw psi.
    """
def to_euler_lagrange_state(x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    Newton-Euler state (body rates) -> Euler-Lagrange state (Euler-angle rates).
    """
def to_newton_euler_state(x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    Euler-Lagrange state (Euler-angle rates) -> Newton-Euler state (body rates).
    """
CHECKPOINT_WIND_SEED: int = 2011
CONTROL_MODES: tuple = ('sampled', 'continuous')
FIXED_STEP_METHODS: tuple = ('euler', 'rk4')
HAS_CVODE: bool = True
MODEL_REGISTRY: tuple = ({'cls': NewtonEuler, 'name': 'NewtonEuler', 'root': NewtonEuler, 'motors': False, 'wind': False, 'sensors': True, 'sensed': True, 'steps': True, 'batch': True, 'lqr': 'LqrController'}, {'cls': EulerLagrange, 'name': 'EulerLagrange', 'root': EulerLagrange, 'motors': False, 'wind': False, 'sensors': False, 'sensed': False, 'steps': True, 'batch': False, 'lqr': 'LqrControllerEulerLagrange'}, {'cls': TangPhelps, 'name': 'TangPhelps', 'root': TangPhelps, 'motors': False, 'wind': False, 'sensors': False, 'sensed': False, 'steps': True, 'batch': False, 'lqr': 'LqrControllerTangPhelps'}, {'cls': NewtonEulerInWindField, 'name': 'NewtonEulerInWindField', 'root': NewtonEulerInWindField, 'motors': False, 'wind': False, 'sensors': False, 'sensed': False, 'steps': False, 'batch': False, 'lqr': None}, {'cls': LinearModel, 'name': 'LinearModel', 'root': LinearModel, 'motors': False, 'wind': False, 'sensors': False, 'sensed': False, 'steps': False, 'batch': False, 'lqr': 'LqrControllerLinear'}, {'cls': NewtonEulerQuaternion, 'name': 'NewtonEulerQuaternion', 'root': NewtonEulerQuaternion, 'motors': False, 'wind': False, 'sensors': True, 'sensed': True, 'steps': True, 'batch': True, 'lqr': None}, {'cls': NewtonEulerWithMotors, 'name': 'NewtonEulerWithMotors', 'root': NewtonEuler, 'motors': True, 'wind': False, 'sensors': True, 'sensed': False, 'steps': True, 'batch': False, 'lqr': None}, {'cls': NewtonEulerQuaternionWithMotors, 'name': 'NewtonEulerQuaternionWithMotors', 'root': NewtonEulerQuaternion, 'motors': True, 'wind': False, 'sensors': True, 'sensed': False, 'steps': True, 'batch': True, 'lqr': None}, {'cls': NewtonEulerWithWind, 'name': 'NewtonEulerWithWind', 'root': NewtonEuler, 'motors': False, 'wind': True, 'sensors': True, 'sensed': True, 'steps': True, 'batch': False, 'lqr': None}, {'cls': NewtonEulerQuaternionWithWind, 'name': 'NewtonEulerQuaternionWithWind', 'root': NewtonEulerQuaternion, 'motors': False, 'wind': True, 'sensors': True, 'sensed': True, 'steps': True, 'batch': False, 'lqr': None}, {'cls': NewtonEulerQuaternionWithMotorsWithWind, 'name': 'NewtonEulerQuaternionWithMotorsWithWind', 'root': NewtonEulerQuaternion, 'motors': True, 'wind': True, 'sensors': True, 'sensed': False, 'steps': True, 'batch': False, 'lqr': None}, {'cls': RegistryProbe, 'name': 'RegistryProbe', 'root': RegistryProbe, 'motors': False, 'wind': False, 'sensors': True, 'sensed': True, 'steps': True, 'batch': False, 'lqr': None})
ROTOR_SPIN: tuple = (-1, 1, -1, 1)
SCENARIO_SPECS: tuple = ({'name': 'luukkonen-open-loop', 'description': 'Luukkonen (2011) section 3: open-loop manoeuvre from hover (climb, roll, pitch, yaw)', 't_final': 2.0, 'dt': 0.0001, 'method': 'rk4', 'control': 'sampled', 'record_every': 1, 'states': 12}, {'name': 'luukkonen-pd', 'description': 'Luukkonen (2011) section 4: PD stabilisation from z = 1 m, angles 10 deg (eq. 23, Table 2)', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1, 'states': 12}, {'name': 'luukkonen-feedforward', 'description': 'Luukkonen (2011) section 5.1: open-loop inversion of a jounce plan along x (a=1, b=0.5, c=2)', 't_final': 8.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1, 'states': 12}, {'name': 'luukkonen-integrated-pd', 'description': 'Luukkonen (2011) section 5.2: integrated PD tracking the section 5.1 plan (eq. 29-30, Table 3)', 't_final': 12.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1, 'states': 12}, {'name': 'luukkonen-checkpoints', 'description': 'Luukkonen (2011) Fig. 14: checkpoint flight through seeded random wind, replanning', 't_final': 30.0, 'dt': 0.001, 'method': 'rk4', 'control': 'sampled', 'record_every': 10, 'states': 12}, {'name': 'tang-phelps-uncontrolled', 'description': 'Tang & Phelps (2017) section 3.2.1: printed linear model from y = 1 m, psi = 45 deg, no control', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 20, 'states': 12}, {'name': 'tang-phelps-lqr', 'description': 'Tang & Phelps (2017) section 3.2.2: printed linear model with their LQR (Q = I, R = I)', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 20, 'states': 12}, {'name': 'se3-flip', 'description': "This engine's own (not the papers'): a 360 deg roll flip on the quaternion model, SE(3) controller (Lee, Leok & McClamroch 2010), hover to hover", 't_final': 5.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1, 'states': 13}, {'name': 'se3-figure-eight', 'description': "This engine's own (not the papers'): SE(3) tracking (Lee, Leok & McClamroch 2010) of a figure-eight on the quaternion model, from hover", 't_final': 12.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1, 'states': 13})
STATE_NAMES: tuple = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
VARIABLE_STEP_METHODS: tuple = ('rk45', 'cvode-bdf', 'cvode-adams')
_DRONE_STATUS_NAMES: dict = {0: 'ok', 1: 'non-finite state', 2: 'pitch reached the ZYX Euler singularity (theta = +-90 deg)'}
_ENV_DEFAULTS: dict = {'physics_hz': 1000.0, 'control_hz': 100.0, 'max_rates': (10.0, 10.0, 5.0), 'rate_gains': (20.0, 20.0, 10.0), 'arena_low': (-3.0, -3.0, 0.0), 'arena_high': (3.0, 3.0, 4.0), 'position_scale': 0.5, 'velocity_weight': 0.05, 'rate_weight': 0.01, 'crash_penalty': 10.0, 'terms': 2}
__version__: str = '0.1.0'
