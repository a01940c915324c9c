"""Batched, vectorised rollouts of many quadrotors at once: ``quadcopter.rollout``.

The work is done by ``quadcopter::batch::rollout`` (C++): the drones are packed into SIMD lanes
(one register per lane vector: 2 float64 or 4 float32 at baseline x86-64, 4 / 8 with AVX2, 8 / 16
with AVX-512; ``batch_lanes``) and split over threads with a static partition, so the results are
bit-identical whatever the thread count. The kernels run at the widest x86-64 level the CPU supports
(``batch_isa``; chosen at import, lowered by the environment variable ``QUADCOPTER_BATCH_ISA`` or by
``set_batch_isa``); every level gives the same bits. ``model`` picks the model, one of ``BATCH_MODELS`` (the C++
registry's batchable models): ``NewtonEuler`` (ZYX Euler angles, the default),
``NewtonEulerQuaternion`` (unit quaternion, projected back onto ``|q| = 1`` after every step, as
``simulate`` does) or ``NewtonEulerQuaternionWithMotors`` (that model with first-order motors: its
input is the motors' command, e.g. the normalised commands of an identified vehicle, ``quadcopter.sysid``). The GIL is released while it runs; Ctrl-C
interrupts it (``KeyboardInterrupt``) within about 20 ms of the end of a block.
"""
from __future__ import annotations

import sys
import time
import warnings
from dataclasses import dataclass
from typing import Callable, Mapping, Optional, Sequence, Union

import numpy as np

from ._checks import number as _number
from ._core import Params, PdController, PdGains, _rollout, batch_isa, batch_isa_levels, batch_lanes
from ._core import MODEL_REGISTRY, NewtonEuler, NewtonEulerQuaternion, _DRONE_STATUS_NAMES, set_batch_isa

__all__ = ["BATCH_ISA", "BATCH_MODELS", "PARAM_FIELDS", "PD_FIELDS", "STATUS_NAMES", "RolloutError", "RolloutResult", "batch_isa",
           "batch_isa_levels", "batch_lanes", "rollout", "set_batch_isa"]

#: The x86-64 level the batched kernels were set to at import ('baseline', 'avx2' or 'avx512'): the
#: widest this CPU runs, lowered by QUADCOPTER_BATCH_ISA. ``batch_isa()`` is the current one.
BATCH_ISA = batch_isa()

#: Order of the columns of a parameter table (``params`` as an (N, len(PARAM_FIELDS)) array): the
#: C++ field list itself (``Params.FIELDS``).
PARAM_FIELDS = tuple(Params.FIELDS)

#: Gains and set point of the in-loop PD (``controller="pd"`` or a mapping of these names), Luukkonen
#: (2011) eq. (23): the fields of ``PdGains`` (defaults: the paper's Table 2) and the set point of
#: ``PdController`` (default: hover at z = 0, level, yaw 0).
PD_SETPOINT_FIELDS = ("z_d", "phi_d", "theta_d", "psi_d")
PD_FIELDS = tuple(PdGains.FIELDS) + PD_SETPOINT_FIELDS

#: The model classes ``rollout(model=...)`` flies: the C++ registry's batchable models, in its order.
BATCH_MODELS = tuple(entry["cls"] for entry in MODEL_REGISTRY if entry["batch"])

#: Meaning of the per-drone status codes of a RolloutResult.
STATUS_NAMES = dict(_DRONE_STATUS_NAMES)  # C++'s (batch/problem.hpp, DroneStatus)


@dataclass(frozen=True)
class RolloutResult:
    """What ``rollout`` returns: every drone's states and status.

    Attributes
    ----------
    final : numpy.ndarray, shape (N, S)
        The states after the last step, in the dtype of x0; S = the model's ``n_states`` (12 for
        NewtonEuler, 13 for NewtonEulerQuaternion, 17 with motors).
    recorded : numpy.ndarray, shape (steps // record_every + 1, N, S), or None
        The states at steps 0, k, 2k, ... (``record_every=k``); None without recording.
    status : numpy.ndarray of uint8, shape (N,)
        0 for a good drone, 1 non-finite state, 2 the Euler singularity (``STATUS_NAMES``; never for
        the quaternion model, which has none).
    fail_step : numpy.ndarray of int64, shape (N,)
        The step by which each failure was detected, -1 if none.
    message : str
        One line naming the first failed drone ("" when all are fine).
    threads : int
        Threads the run used.
    """

    final: np.ndarray
    recorded: Optional[np.ndarray]
    status: np.ndarray
    fail_step: np.ndarray
    message: str = ""
    threads: int = 1

    @property
    def ok(self) -> bool:
        """True when no drone failed."""
        return not self.status.any()

    @property
    def failed(self) -> np.ndarray:
        """Indices of the drones that failed."""
        return np.flatnonzero(self.status)


class RolloutError(RuntimeError):
    """Some drones of a batch failed during the run (non-finite state or the Euler singularity).

    ``result`` is the RolloutResult with every drone's states (the failed ones are meaningless after
    their failure) and statuses; ``final``, ``recorded``, ``status``, ``fail_step`` and ``failed``
    are its fields. Pickles (for process pools).
    """

    def __init__(self, message: str, result: RolloutResult):
        super().__init__(message)
        self.result = result

    def __reduce__(self):
        return (type(self), (str(self), self.result))

    final = property(lambda self: self.result.final)
    recorded = property(lambda self: self.result.recorded)
    status = property(lambda self: self.result.status)
    fail_step = property(lambda self: self.result.fail_step)
    failed = property(lambda self: self.result.failed, doc="Indices of the drones that failed.")


class _ProgressBar:
    """A one-line text progress bar on stderr (no dependency): ``label [####....] 42.0%  1.2 s  rate unit``,
    the rate being ``done * scale`` per second (rollout: M drone-steps/s; sweep: flights/s)."""

    def __init__(self, width: int = 30, stream=None, *, label: str = "rollout", unit: str = "M drone-steps/s",
                 scale: float = 1e-6):
        self.width = width
        self.stream = stream if stream is not None else sys.stderr
        self.label, self.unit, self.scale = label, unit, scale
        self.start = time.perf_counter()

    def __call__(self, done: int, total: int) -> None:
        frac = done / total if total else 1.0
        filled = int(round(self.width * frac))
        elapsed = time.perf_counter() - self.start
        rate = done * self.scale / elapsed if elapsed > 0 else 0.0
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {100 * frac:5.1f}% "
                          f"{elapsed:6.1f} s {rate:8.1f} {self.unit}")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


def progress_callback(progress, **bar) -> Optional[Callable[[int, int], None]]:
    """What a ``progress`` argument means: True a _ProgressBar(**bar), False/None nothing, a
    callable(done, total) itself; ValueError otherwise."""
    if progress is True:
        return _ProgressBar(**bar)
    if progress is False or progress is None:
        return None
    if callable(progress):
        return progress
    raise ValueError("progress must be a bool or a callable(done, total)")


def _unmasked(a, name: str) -> np.ndarray:
    """np.asarray(a), refusing a masked array (asarray would drop its mask)."""
    if np.ma.isMaskedArray(a):
        raise ValueError(f"{name} must not be a masked array (its mask would be ignored); pass the values to "
                         f"use, e.g. a.filled(...)")
    return np.asarray(a)


def _real_array(a, name: str, dtype) -> np.ndarray:
    arr = _unmasked(a, name)
    if arr.dtype.kind not in "fiub":
        raise ValueError(f"{name} must be a real numeric array, got dtype {arr.dtype}")
    return np.asarray(arr, dtype=dtype, order="C")  # keeps 0-d (ascontiguousarray would not)


def _param_table(params, n: int) -> Optional[np.ndarray]:
    if params is None:
        return None
    if isinstance(params, Params):
        return np.array([params.values()], dtype=np.float64)
    if isinstance(params, Mapping):
        unknown = set(params) - set(PARAM_FIELDS)
        if unknown:
            raise ValueError(f"params: unknown field(s) {sorted(unknown)}; fields are {PARAM_FIELDS}")
        base = Params()
        table = np.empty((n, len(PARAM_FIELDS)))
        for j, f in enumerate(PARAM_FIELDS):
            v = _real_array(params.get(f, getattr(base, f)), f"params[{f!r}]", np.float64)
            if v.ndim > 1 or (v.ndim == 1 and v.shape[0] != n):
                raise ValueError(f"params[{f!r}] must be a scalar or have shape (N,) = ({n},), got {v.shape}")
            table[:, j] = v
        return table
    if isinstance(params, np.ndarray):
        return _real_array(params, "params", np.float64)
    items = list(params)
    if not all(isinstance(p, Params) for p in items):
        raise ValueError("params must be a Params, a sequence of N Params, a mapping of field -> value or "
                         "(N,) array, or an (N, len(PARAM_FIELDS)) array")
    if len(items) != n:
        raise ValueError(f"params: got {len(items)} Params for {n} drones")
    return np.array([p.values() for p in items], dtype=np.float64)


def pd_controller(fields: Mapping, params: Optional[Params] = None) -> PdController:
    """The in-loop PD of a mapping of PD_FIELDS on ``params`` (default ``Params()``): the gains given
    (the others: Table 2) and the set point (missing entries 0); ValueError naming a field that is
    unknown or not a number. The one reading of such a mapping (``rollout``, the sweep's flights)."""
    unknown = set(fields) - set(PD_FIELDS)
    if unknown:
        raise ValueError(f"controller: unknown PD field(s) {sorted(unknown)}; fields are {PD_FIELDS}")

    def number(k):
        return _number(fields.get(k, 0.0), f"controller[{k!r}]")

    gains = PdGains(**{k: number(k) for k in fields if k not in PD_SETPOINT_FIELDS})
    z_d, *eta_d = (number(k) for k in PD_SETPOINT_FIELDS)
    return PdController(Params() if params is None else params, gains, z_d, eta_d)


def _batch_model(model, params, x0):
    """(model class, params) of rollout's ``model`` and ``params`` (the C++ decoder checks the class)."""
    if model is None:
        width = x0.shape[1] if x0.ndim == 2 else None
        if width is None or width == NewtonEuler.n_states:
            return NewtonEuler, params
        # only the quaternion model's 13 columns, as before the motored model: any other width is named
        fits = [cls for cls in BATCH_MODELS if cls.n_states == width == NewtonEulerQuaternion.n_states]
        if len(fits) != 1:
            return NewtonEuler, params  # the decoder reports x0's shape against NewtonEuler's
        warnings.warn(f"rollout: x0 of {width} columns without model= is deprecated; pass "
                      f"model=quadcopter.{fits[0].__name__}", DeprecationWarning, stacklevel=3)
        return fits[0], params
    if isinstance(model, type):
        return model, params
    # A model object: its class, and its parameters unless params are given.
    return type(model), (model.params if params is None and hasattr(model, "params") else params)


def rollout(x0, omega=None, dt: float = 1e-3, steps: int = 1, *, model=None,
            params: Union[None, Params, Sequence[Params], Mapping, np.ndarray] = None,
            method: str = "rk4", record_every: Optional[int] = None, threads: Optional[int] = None,
            controller=None, x_ref=None, ctbr=None, rate_gains=None, wind=None, t0: float = 0.0,
            progress: Union[bool, Callable[[int, int], None], None] = False,
            check: bool = True) -> RolloutResult:
    """Simulate N Newton-Euler quadrotors at once with fixed steps.

    Parameters
    ----------
    x0 : array_like, shape (N, S)
        Initial states, S = ``model.n_states``: 12 for ``NewtonEuler`` (``quadcopter.STATE_NAMES``:
        x y z vx vy vz phi theta psi p q r), 13 for ``NewtonEulerQuaternion``
        (``NewtonEulerQuaternion.STATE_NAMES``: x y z vx vy vz qw qx qy qz p q r; each quaternion of
        unit norm within 1e-6, projected back onto ``|q| = 1`` after every step as ``simulate``
        does; no singularity; rotor speeds or ``ctbr``, no ``controller``; convert with
        ``euler_to_quaternion_state``), 17 for ``NewtonEulerQuaternionWithMotors`` (those 13, then the
        rotor speeds w1..w4 [rad/s], each in [omega_min, omega_max]). float32 and float64 are computed in that precision; float16
        becomes float32 and integers float64; anything else is a ValueError.
    omega : array_like, shape (N, 4), (4,) or (steps, N, 4), optional
        Rotor speeds [rad/s] held over the whole rollout (``(4,)`` is shared by every drone) or one
        set per step. Converted to the dtype of x0. With a ``controller`` it is the feedforward
        (default: each drone's hover speed). With motors it is the motors' command: commanded speeds
        [rad/s], or with a command map (``Params.motor_gain > 0``, the same kind for every drone)
        normalised commands ``u`` (``w_cmd = motor_offset + motor_gain u``); the motors saturate it, so
        any finite value is valid.
    dt : float
        Step [s], > 0.
    steps : int
        Number of steps, >= 0.
    model : class or model, optional
        The model flown, one of ``BATCH_MODELS`` (default ``NewtonEuler``); a model object stands
        for its class, and its parameters are the default of ``params``. Deprecated: a 13-column x0
        without ``model`` flies ``NewtonEulerQuaternion`` with a DeprecationWarning (the model is
        named, not guessed from the width).
    params : Params, sequence of N Params, mapping or (N, len(PARAM_FIELDS)) array, optional
        Shared or per-drone parameters (domain randomisation). A mapping gives fields by name
        (``{"m": masses, "Ixx": ...}``), each a scalar or an (N,) array; missing fields keep their
        defaults. Array columns follow ``PARAM_FIELDS``.
    method : {'rk4', 'euler'}
    record_every : int, optional
        Also return the states at steps 0, k, 2k, ... as an array (steps // k + 1, N, S), S the width
        of x0.
    threads : int, optional
        Worker threads; None (or 0, as in C++) uses every core. Results do not depend on it. At most one per
        chunk of lanes and 4 per core; threads the system refuses to start leave their share to
        the calling thread (``RolloutResult.threads`` says how many ran).
    controller : LqrController, array_like (4, 12), PdController, "pd" or mapping, optional
        In-loop control recomputed every step, by the same C++ law as the controller object in
        ``simulate``. An LqrController or a gain K: linear state feedback
        ``omega = omega_ff - K (x - x_ref)`` (or its squared-speed form for an LQR designed with
        ``squared_inputs``; yaw error wrapped, each rotor clipped to [0, omega_max]). A PdController:
        Luukkonen's altitude and attitude PD, eq. (23), with the best-feasible allocation within the
        rotor limits (``allocate``), with each drone's own parameters (when ``params`` is None: the
        controller's); ``"pd"`` or a mapping of ``PD_FIELDS`` builds one (defaults: the paper's
        Table 2, set point z_d = 0, level). With a PD, omega and x_ref must be None. The in-loop laws
        take the 12-state: with a 13-column x0 any controller is a ValueError.
    x_ref : array_like, shape (12,) or (N, 12), optional
        Reference state of the feedback (default: the controller's, else hover at the origin).
    ctbr : array_like, shape (N, 4) or (4,), optional
        Collective thrust [N] and body rates p q r [rad/s], held over the rollout and flown by the
        in-loop body-rate controller (``include/quadcopter/control/rate.hpp``) recomputed every step
        with each drone's own parameters: ``tau = I k_w o (w_cmd - w) + w x I w``, then the
        best-feasible allocation (``allocate``; the thrust is clipped to [0, 4 k omega_max^2]).
        Any batch model (with motors, the loop's rotor speeds are the motors' command,
        ``command_for_speeds``). Excludes omega and controller.
    rate_gains : array_like, shape (3,), optional
        The rate loop's gains k_w [1/s], each finite and > 0 (default 20, 20, 10): without
        saturation or rotor gyroscopic torque each rate error decays as exp(-k_w t).
    wind : wind.Constant, wind.Gust, wind.Dryden or wind.Sum, or a list of N of them, optional
        Time-varying wind [m/s], world frame, on top of each drone's constant ``Params`` wind
        (``wind_x``...): one object shared by every drone, or a list (or tuple) with one per drone,
        e.g. ``[qc.wind.Dryden(sigma, scale, airspeed, seed=i, period=16.0) for i in range(N)]``
        for per-drone turbulence. Drone i flies the law of ``NewtonEuler(params_i, wind=wind_i)``
        (or the given ``model``'s class) alone, to rounding, every RK4 stage
        at its own time (``t0 + s dt``, ``+ dt/2``, ``+ dt``). Each Dryden holds its realisation
        (``period / dt`` points x 3 doubles: 2.4 MB at the defaults); for many drones give them a
        shorter ``period`` (still longer than the run) or a coarser grid.
    t0 : float
        Time of x0 [s]: the wind's clock (a rollout continued from step s of another gives
        ``t0 = s dt``; bit for bit the whole run's times when dt is exact in binary, e.g. 2**-10).
    progress : bool or callable(done, total), optional
        True draws a text progress bar on stderr; a callable receives the drone-steps done and
        the total about every 0.1 s (from the calling thread, GIL held; an exception stops the run).
    check : bool
        Raise ``RolloutError`` when a drone fails (default); False returns the result anyway
        (see ``RolloutResult.status``).

    Returns
    -------
    RolloutResult
        ``final`` (N, S) in x0's dtype, ``recorded`` with ``record_every`` (else
        None), and each drone's ``status``.

    Raises
    ------
    ValueError
        Wrong shapes or dtypes, non-finite values, rotor speeds outside [0, omega_max] (a motored
        model's commands need only be finite; its x0's rotor speeds in [omega_min, omega_max]), drones
        of one motored call with both kinds of command (motor_gain > 0 and = 0), a
        non-positive dt, non-physical parameters, x0 at the Euler singularity (12 columns), a
        quaternion whose norm is not 1 within 1e-6 (13 columns), a controller with 13 columns, a
        wind list whose length is not N, a non-finite t0.
    TypeError
        ``wind`` (or an entry of it) is not a wind object.
    RolloutError
        A drone's state became non-finite or reached theta = +-90 deg during the run.
    KeyboardInterrupt
        Ctrl-C.
    """
    # Decoded once, in C++ (_rollout): the dtype policy, every shape, which argument excludes which.
    # Here only what is Python's own: the parameter table from Params or a mapping (it needs N), a
    # PdController from "pd" or a mapping, the progress bar.
    x0a = _unmasked(x0, "x0")
    n = x0a.shape[0] if x0a.ndim == 2 else 0
    model, params = _batch_model(model, params, x0a)
    if isinstance(controller, str):
        if controller != "pd":
            raise ValueError(f"controller: the only named controller is 'pd', got {controller!r}")
        controller = {}  # "pd": the PD of no fields given, Table 2 hovering at z = 0
    if isinstance(controller, Mapping):
        controller = pd_controller(controller)
    cb = progress_callback(progress)
    final, recorded, status, fail_step, message, used_threads = _rollout(
        x0=x0a, omega=omega, model=model, dt=dt, steps=steps, params=_param_table(params, max(n, 1)), method=method,
        record_every=record_every, threads=threads, controller=controller, x_ref=x_ref, ctbr=ctbr,
        rate_gains=rate_gains, wind=wind, t0=t0, progress=cb)
    result = RolloutResult(final, recorded, status, fail_step, message, int(used_threads))
    if check and not result.ok:
        raise RolloutError(message, result)
    return result
