"""
Compiled core of the quadcopter dynamics engine (C++ / Eigen, bound with pybind11).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Allocation', 'CHECKPOINT_WIND_SEED', 'CONTROL_MODES', 'CheckpointController', 'Controller', 'ControllerCommand', 'EigenvalueInfo', 'EulerLagrange', 'Event', 'FIXED_STEP_METHODS', 'FeedforwardController', 'FrozenParams', 'HAS_CVODE', 'IntegratedPdController', 'IntegratedPdGains', 'JounceAxis', 'JounceTrajectory', 'LinearModel', 'LqrController', 'LqrControllerEulerLagrange', 'LqrControllerLinear', 'LqrControllerTangPhelps', 'NewtonEuler', 'Params', 'PdController', 'PdGains', 'ROTOR_SPIN', 'SCENARIO_SPECS', 'STATE_NAMES', 'Schedule', 'SimulateOptions', 'SolverStats', 'StabilityReport', 'TangPhelps', 'VARIABLE_STEP_METHODS', 'WindField', 'WindyNewtonEuler', 'allocate', 'batch_isa', 'batch_isa_levels', 'batch_lanes', 'body_to_euler_rates', 'controllability_matrix', 'design_hover_lqr', 'euler_rates_to_body', 'euler_step', 'hover_speed', 'linear_response', 'lqr', 'luukkonen_checkpoint_wind', 'luukkonen_checkpoints', 'luukkonen_feedforward_plan', 'luukkonen_integrated_pd_plan', 'luukkonen_open_loop_schedule', 'luukkonen_pd_initial_state', 'matrix_rank', 'mixer_matrix', 'rk4_step', 'rotation_WB', 'rotor_speeds', 'rotor_wrench', 'set_batch_isa', 'squared_rotor_speeds', 'stability', 'tang_phelps_lqr_controller', 'tang_phelps_printed_linearization', 'tang_phelps_printed_model', 'tilt_thrust', 'to_euler_lagrange_state', 'to_newton_euler_state']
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
    
    Attributes
    ----------
    FIELDS : tuple of str
        The field names in order (the columns of a parameter table).
    
    Raises
    ------
    ValueError
        If a value is not physical (checked on construction, on assignment of a field, and by ``validate()``).
    """
    FIELDS: typing.ClassVar[tuple] = ('m', 'g', 'l', 'k', 'b', 'I_M', 'Ixx', 'Iyy', 'Izz', 'Ax', 'Ay', 'Az', 'omega_max')
    __hash__: typing.ClassVar[None] = None
    def __copy__(self) -> Params:
        ...
    def __deepcopy__(self, memo: dict) -> Params:
        ...
    def __eq__(self, other: Params) -> bool:
        ...
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, *, m: typing.SupportsFloat | typing.SupportsIndex = 0.468, g: typing.SupportsFloat | typing.SupportsIndex = 9.81, l: typing.SupportsFloat | typing.SupportsIndex = 0.225, k: typing.SupportsFloat | typing.SupportsIndex = 2.98e-06, b: typing.SupportsFloat | typing.SupportsIndex = 1.14e-07, I_M: typing.SupportsFloat | typing.SupportsIndex = 3.357e-05, Ixx: typing.SupportsFloat | typing.SupportsIndex = 0.004856, Iyy: typing.SupportsFloat | typing.SupportsIndex = 0.004856, Izz: typing.SupportsFloat | typing.SupportsIndex = 0.008801, Ax: typing.SupportsFloat | typing.SupportsIndex = 0.25, Ay: typing.SupportsFloat | typing.SupportsIndex = 0.25, Az: typing.SupportsFloat | typing.SupportsIndex = 0.25, omega_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def replace(self, **kwargs) -> Params:
        """
        A new (editable) Params with the given fields changed, validated: ``model.params.replace(m=0.5)``.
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
    def Iyy(self) -> float:
        """
        Body principal inertia about y_B. [kg m^2]
        """
    @Iyy.setter
    def Iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    def g(self) -> float:
        """
        Gravitational acceleration; 0 turns gravity off. [m/s^2]
        """
    @g.setter
    def g(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k(self) -> float:
        """
        Lift constant, f_i = k w_i^2. [N s^2/rad^2]
        """
    @k.setter
    def k(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    def omega_max(self) -> float:
        """
        Rotor speed limit; +inf (the default) is unbounded. [rad/s]
        """
    @omega_max.setter
    def omega_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    def Iyy(self) -> float:
        ...
    @Iyy.setter
    def Iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    def g(self) -> float:
        ...
    @g.setter
    def g(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k(self) -> float:
        ...
    @k.setter
    def k(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    def omega_max(self) -> float:
        ...
    @omega_max.setter
    def omega_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (12,)
            State (see the class docstring).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (12,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range or a singular attitude.
        """
    def derivative_from_wrench(self, x: numpy.typing.ArrayLike, thrust: typing.SupportsFloat | typing.SupportsIndex, tau_B: numpy.typing.ArrayLike, spin_sum: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative driven directly by thrust [N] along z_B and body torques ``tau_B`` (3,) [N m];
        ``spin_sum`` = sum_i s_i w_i [rad/s] feeds the gyroscopic term (0: none).
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].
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
        x : array_like, shape (12,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        
        Returns
        -------
        A : numpy.ndarray, shape (12, 12)
            df/dx.
        B : numpy.ndarray, shape (12, 4)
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
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (12,)
            State (see the class docstring).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (12,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range or a singular attitude.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (12,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        
        Returns
        -------
        A : numpy.ndarray, shape (12, 12)
            df/dx.
        B : numpy.ndarray, shape (12, 4)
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
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __init__(self, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (12,)
            State (see the class docstring).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (12,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range or a singular attitude.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (12,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        
        Returns
        -------
        A : numpy.ndarray, shape (12, 12)
            df/dx.
        B : numpy.ndarray, shape (12, 4)
            df/domega (or df/du).
        """
    @property
    def params(self) -> typing.Any:
        """
        The model's parameters, read-only (FrozenParams): a model's parameters cannot change after construction; build a new model from ``params.replace(...)``.
        """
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
    def compute(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds [rad/s] at time t [s] in state x (12,).
        """
    def is_stateless(self) -> bool:
        """
        True when compute depends only on (t, x), so that it may run with control='continuous'.
        """
    def reset(self) -> None:
        """
        Back to the initial internal state (controllers with memory).
        """
class PdGains:
    """
    Gains of eq. (23); Luukkonen's Table 2 by default (keyword arguments).
    """
    FIELDS: typing.ClassVar[tuple] = ('kz_p', 'kz_d', 'kphi_p', 'kphi_d', 'ktheta_p', 'ktheta_d', 'kpsi_p', 'kpsi_d')
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, other: PdGains) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        PdGains(**gains): any of FIELDS by keyword, the rest Table 2.
        """
    def __repr__(self) -> str:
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
    def __init__(self, params: Params = ..., gains: PdGains = ..., z_d: typing.SupportsFloat | typing.SupportsIndex = 0.0, eta_d: numpy.typing.ArrayLike = (0.0, 0.0, 0.0)) -> None:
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
    def final_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def t_end(self) -> float:
        ...
class FeedforwardController(Controller):
    """
    Luukkonen (2011) section 5.1: open-loop inversion of a plan (eq. 25-27 with erratum E7, torques by
    eq. 20 with erratum E8, the rotor gyroscopic term included) -- rotor speeds as a function of time.
    """
    def __init__(self, params: Params, plan: JounceTrajectory) -> None:
        ...
    def command(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> ControllerCommand:
        """
        The full command at (t, x) as a ControllerCommand: commanded angles ``eta``, rates, ``thrust``, ``tau_B`` and the ``allocation`` (rotor speeds, delivered thrust and torques, which commands ``saturated``).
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
class WindField:
    """
    A seeded random horizontal force field F(x, y) [N] (mean plus four spatial modes): the unmodelled
    forces of the checkpoint flight. Use ``WindField.random``; the same seed gives the same field.
    """
    @staticmethod
    def random(seed: typing.SupportsInt | typing.SupportsIndex, mean_force: typing.SupportsFloat | typing.SupportsIndex, gust_force: typing.SupportsFloat | typing.SupportsIndex, wavelength: typing.SupportsFloat | typing.SupportsIndex = 4.0) -> WindField:
        ...
    def force(self, x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Force (2,) [N] at (x, y), world frame.
        """
class WindyNewtonEuler:
    """
    NewtonEuler with a WindField force on the translational dynamics.
    """
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __init__(self, params: Params, wind: WindField) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (12,)
            State (see the class docstring).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (12,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range or a singular attitude.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (12,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        
        Returns
        -------
        A : numpy.ndarray, shape (12, 12)
            df/dx.
        B : numpy.ndarray, shape (12, 4)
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
class LinearModel:
    """
    x_dot = A (x - x_ref) + B (v - v_h), v = omega or omega**2 (``squared_inputs``), v_h at hover:
    a linear(ised) model run through the same integrators, controllers and plots.
    """
    n_inputs: typing.ClassVar[int] = 4
    n_states: typing.ClassVar[int] = 12
    def __init__(self, A: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike, squared_inputs: bool = False, params: Params = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def derivative(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        State derivative ``x_dot = f(x, omega)``.
        
        Parameters
        ----------
        x : array_like, shape (12,)
            State (see the class docstring).
        omega : array_like, shape (4,)
            Rotor speeds [rad/s], each within [0, params.omega_max].
        
        Returns
        -------
        numpy.ndarray, shape (12,)
        
        Raises
        ------
        ValueError
            On a wrong shape, a non-finite value, a rotor speed out of range or a singular attitude.
        """
    def hover_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        Rotor speeds that hold hover, all sqrt(m g / 4 k) [rad/s].
        """
    def linearize(self, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, squared_inputs: bool = False) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 4]"]]:
        """
        Exact Jacobians at (x, omega) by forward-mode automatic differentiation of the C++ model.
        
        Parameters
        ----------
        x : array_like, shape (12,)
        omega : array_like, shape (4,)
            Rotor speeds [rad/s].
        squared_inputs : bool
            If True, ``B`` is with respect to the squared rotor speeds ``u = omega**2`` (Tang & Phelps' input);
            every rotor speed must then be > 0.
        
        Returns
        -------
        A : numpy.ndarray, shape (12, 12)
            df/dx.
        B : numpy.ndarray, shape (12, 4)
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
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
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
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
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
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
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
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Gain (4, 12).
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
    def __init__(self, times: numpy.typing.ArrayLike, speeds: numpy.typing.ArrayLike) -> None:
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
        ``g(t, x) -> float`` with ``x`` of shape (12,). Called from the integration loop (the GIL is held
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
        ``state`` is a name of ``STATE_NAMES`` or an index. Evaluated in C++.
        """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, x: numpy.typing.ArrayLike) -> float:
        """
        g(t, x).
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
def _batch_sincos(x: numpy.ndarray) -> tuple:
    """
    The batched kernels' vectorised sincos at the current level (tests): (sin x, cos x).
    """
def _rollout(x0: numpy.ndarray, omega: typing.Any, dt: typing.Any, steps: typing.Any, params: typing.Any = None, method: str = 'rk4', record_every: typing.Any = None, threads: typing.Any = None, gain: typing.Any = None, x_ref: typing.Any = None, squared_inputs: bool = False, progress: typing.Any = None, progress_interval: typing.SupportsFloat | typing.SupportsIndex = 0.1, block_steps: typing.SupportsInt | typing.SupportsIndex = 0, pd: PdController = None) -> tuple:
    """
    Low-level batched rollout; use ``quadcopter.rollout``.
    
    Parameters
    ----------
    x0 : numpy.ndarray, float32 or float64, shape (N, 12)
    omega : array (N, 4) or (steps, N, 4) in the dtype of x0, or None with a gain
    dt : float
    steps : int
    params : array (1, F) or (N, F) of float64, F = len(Params.FIELDS), columns in that order, or None
    method : {'rk4', 'euler'}
    record_every : int >= 1, or None: no recording
    threads : int >= 1, or None: every core
    gain : array (4, 12) or None, in-loop feedback ``omega = omega_ff - K (x - x_ref)``
    x_ref : array (12,) or (N, 12) or None
    squared_inputs : bool, the gain acts on squared rotor speeds (LqrController with squared inputs)
    progress : callable(done, total) or None, called with the GIL held
    progress_interval : float, seconds between progress calls
    block_steps : int, steps per block (0 = automatic)
    pd : PdController or None, its law (eq. 23 and the best-feasible allocation) in the loop; the
        drones' own params (default: the controller's)
    
    Returns
    -------
    tuple
        (final (N, 12), recorded (steps // record_every + 1, N, 12) or None, status (N,) uint8,
        fail_step (N,) int64, message str, threads used int)
    """
def _run_scenario(name: str, *, method: typing.Any = None, dt: typing.Any = None, t_final: typing.Any = None, record_every: typing.Any = None, control: typing.Any = None) -> tuple:
    """
    A named scenario run entirely in C++ (quadcopter::run_scenario); quadcopter.scenarios wraps it.
    """
def _scenario_setup(name: str, params: Params = ...) -> tuple[typing.Any, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"], typing.Any]:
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
def _simulate(model: WindyNewtonEuler, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
    """
    Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.
    """
@typing.overload
def _simulate(model: LinearModel, x0: numpy.typing.ArrayLike, omega: typing.Any, options: SimulateOptions) -> tuple:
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
    Drones per lane vector at the current level for float32 or float64 (two registers).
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
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant.
    """
@typing.overload
def euler_step(model: EulerLagrange, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant.
    """
@typing.overload
def euler_step(model: TangPhelps, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One forward-Euler step of size ``h`` [s] with rotor speeds held constant.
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
@typing.overload
def rk4_step(model: NewtonEuler, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant.
    
    Returns
    -------
    numpy.ndarray, shape (12,)
    """
@typing.overload
def rk4_step(model: EulerLagrange, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant.
    
    Returns
    -------
    numpy.ndarray, shape (12,)
    """
@typing.overload
def rk4_step(model: TangPhelps, x: numpy.typing.ArrayLike, omega: numpy.typing.ArrayLike, h: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
    """
    One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant.
    
    Returns
    -------
    numpy.ndarray, shape (12,)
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
ROTOR_SPIN: tuple = (-1, 1, -1, 1)
SCENARIO_SPECS: tuple = ({'name': 'luukkonen-open-loop', 'description': 'Luukkonen (2011) section 3: open-loop manoeuvre from hover (climb, roll, pitch, yaw)', 't_final': 2.0, 'dt': 0.0001, 'method': 'rk4', 'control': 'sampled', 'record_every': 1}, {'name': 'luukkonen-pd', 'description': 'Luukkonen (2011) section 4: PD stabilisation from z = 1 m, angles 10 deg (eq. 23, Table 2)', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1}, {'name': 'luukkonen-feedforward', 'description': 'Luukkonen (2011) section 5.1: open-loop inversion of a jounce plan along x (a=1, b=0.5, c=2)', 't_final': 8.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1}, {'name': 'luukkonen-integrated-pd', 'description': 'Luukkonen (2011) section 5.2: integrated PD tracking the section 5.1 plan (eq. 29-30, Table 3)', 't_final': 12.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 1}, {'name': 'luukkonen-checkpoints', 'description': 'Luukkonen (2011) Fig. 14: checkpoint flight through seeded random wind, replanning', 't_final': 30.0, 'dt': 0.001, 'method': 'rk4', 'control': 'sampled', 'record_every': 10}, {'name': 'tang-phelps-uncontrolled', 'description': 'Tang & Phelps (2017) section 3.2.1: printed linear model from y = 1 m, psi = 45 deg, no control', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 20}, {'name': 'tang-phelps-lqr', 'description': 'Tang & Phelps (2017) section 3.2.2: printed linear model with their LQR (Q = I, R = I)', 't_final': 10.0, 'dt': 0.001, 'method': 'rk4', 'control': 'continuous', 'record_every': 20})
STATE_NAMES: tuple = ('x', 'y', 'z', 'vx', 'vy', 'vz', 'phi', 'theta', 'psi', 'p', 'q', 'r')
VARIABLE_STEP_METHODS: tuple = ('rk45', 'cvode-bdf', 'cvode-adams')
__version__: str = '0.1.0'
