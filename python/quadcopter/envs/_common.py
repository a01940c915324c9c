"""The shared core of ``quadcopter.envs``: tasks, actions, observations, rewards and termination.

Everything here works on N drones at once, and both environments use it: ``QuadcopterEnv`` is this
core at N = 1 and ``QuadcopterVectorEnv`` at any N, so each definition exists once and the two agree
step for step. An action of all N is one C++ call (``_EnvStepper.step``, include/quadcopter/batch/
env.hpp): the physics, then each drone's step counter, reference, observation, reward and episode
end. What stays in NumPy is the start of an episode: every random draw of it (domain randomisation,
reference, start state) comes from one draw of the environment's own generator (``EnvCore.reset``).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from .._batch import PARAM_FIELDS
from .._checks import finite as _finite, finite_vector as _finite_vector
from .._core import (_ENV_DEFAULTS, FrozenParams, NewtonEulerQuaternion, Params, _env_observation_layout, _env_reference,
                     _env_validate_params, _EnvStepper, euler_to_quaternion_state, hover_speed)
from ._task import TERMS, REFERENCES, Reward, Task
from .turbulence import Gusts, Turbulence

ACTIONS = ("rotor_speeds", "ctbr")
ROTATIONS = ("quaternion", "matrix")
# The task's defaults (reward weights, arena, rates) and the observation's layout are C++'s
# (include/quadcopter/batch/env.hpp: EnvSpec, env_observation_layout), which steps the environments.
_D = _ENV_DEFAULTS
_COL = {name: j for j, name in enumerate(PARAM_FIELDS)}
_WIND_COLS = [_COL[f] for f in ("wind_x", "wind_y", "wind_z")]
#: Uniforms drawn per episode: parameters 0-8, goal 9-11, random curve 12-29, start state 30-41 (with
#: motors one more, 42: the lag).
_DRAWS = 42


def checked_seed(where: str, s):
    """A seed as Gymnasium takes it: None or an integer >= 0 (ValueError naming ``where`` otherwise)."""
    if s is None:
        return None
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 0:
        raise ValueError(f"{where} must be an integer >= 0 or None, got {s!r}")
    return int(s)


@dataclass(frozen=True)
class Randomization:
    """Per-episode domain randomisation, drawn at every reset from the environment's own generator.

    Each relative spread ``s`` scales the nominal value by ``U(1 - s, 1 + s)``.

    Attributes
    ----------
    mass : float
        Spread of ``m``, in [0, 1).
    inertia : float
        Spread of ``Ixx``, ``Iyy`` and ``Izz`` (drawn independently), in [0, 1); ``Izz`` is then kept
        a millionth inside a rigid body's limits ``|Ixx - Iyy| <= Izz <= Ixx + Iyy`` (the triangle
        inequalities; a flat quadrotor is near the upper one, and wide spreads reach the lower; the
        margin keeps the moments valid in float32 physics).
    motor : float
        Spread of the motor constants ``k`` (thrust) and ``b`` (drag torque), drawn independently,
        in [0, 1).
    wind : float
        Each component of the constant wind ``wind_x, wind_y, wind_z`` is ``U(-wind, wind)`` [m/s];
        it acts through the linear drag ``Ax, Ay, Az``.
    turbulence : Turbulence, mapping or None
        Dryden turbulence on top of that wind, one seeded realisation per episode (a mapping: the
        fields of :class:`Turbulence`); None: none.
    lag : float
        Spread of the motor time constant ``tau_m``, in [0, 1); environments with ``motors=True`` only
        (an identified vehicle's lag, ``quadcopter.sysid``).
    """

    mass: float = 0.0
    inertia: float = 0.0
    motor: float = 0.0
    wind: float = 0.0
    turbulence: Optional[Turbulence] = None
    lag: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "turbulence", Turbulence.of(self.turbulence, "Randomization.turbulence"))
        for name in ("mass", "inertia", "motor", "lag"):
            v = _finite(f"Randomization.{name}", getattr(self, name))
            if not 0.0 <= v < 1.0:
                raise ValueError(f"Randomization.{name} = {v!r} must be in [0, 1)")
        if not _finite("Randomization.wind", self.wind) >= 0.0:
            raise ValueError(f"Randomization.wind = {self.wind!r} must be finite and >= 0 [m/s]")


@dataclass(frozen=True)
class EnvConfig:
    """Everything that defines an environment (the keywords of QuadcopterEnv / QuadcopterVectorEnv)."""

    task: Task = field(default_factory=Task)
    action: str = "rotor_speeds"
    rotation: str = "quaternion"
    control_hz: float = _D["control_hz"]
    physics_hz: float = _D["physics_hz"]
    params: Optional[Params] = None
    thrust_to_weight: float = 2.5
    max_rates: tuple = _D["max_rates"]
    rate_gains: Optional[tuple] = None  # None: the C++ rate law's own default (RateGains: _D["rate_gains"])
    randomization: Randomization = field(default_factory=Randomization)
    reward: Reward = field(default_factory=Reward)
    physics_dtype: str = "float64"
    motors: bool = False

    def __post_init__(self):
        for name, cls in (("task", Task), ("randomization", Randomization), ("reward", Reward)):
            v = getattr(self, name)
            if isinstance(v, Mapping):  # {"mass": 0.1}: those fields, the others the defaults
                object.__setattr__(self, name, cls(**v))
            elif not isinstance(v, cls):
                raise TypeError(f"{name} must be a {cls.__name__} or a mapping of its fields, got {type(v).__name__}")
        for name in ("control_hz", "physics_hz", "thrust_to_weight"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        object.__setattr__(self, "max_rates", _finite_vector("max_rates", self.max_rates, 3))
        if self.rate_gains is not None:
            object.__setattr__(self, "rate_gains", _finite_vector("rate_gains", self.rate_gains, 3))
        if isinstance(self.params, Mapping):  # {"Ixx": 0.01}: those fields, the others Params()'s
            object.__setattr__(self, "params", Params(**self.params))
        elif self.params is not None and not isinstance(self.params, (Params, FrozenParams)):
            raise TypeError(f"params must be a Params or a mapping of its fields, got {type(self.params).__name__}")
        if self.physics_dtype not in ("float64", "float32"):
            raise ValueError(f"physics_dtype must be 'float64' or 'float32', got {self.physics_dtype!r}")
        if not isinstance(self.motors, (bool, np.bool_)):
            raise TypeError(f"motors must be True or False, got {self.motors!r}")
        if self.randomization.lag > 0 and not self.motors:
            raise ValueError("randomization.lag spreads the motors' time constant: it needs motors=True")
        if self.action not in ACTIONS:
            raise ValueError(f"action must be one of {ACTIONS}, got {self.action!r}")
        if self.rotation not in ROTATIONS:
            raise ValueError(f"rotation must be one of {ROTATIONS}, got {self.rotation!r}")
        for name in ("control_hz", "physics_hz"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r} must be finite and > 0")
        ratio = self.physics_hz / self.control_hz
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(f"physics_hz / control_hz = {ratio!r} must be a whole number >= 1")
        turbulence = self.randomization.turbulence
        if turbulence is not None and turbulence.period < self.task.episode_seconds:
            raise ValueError(f"randomization.turbulence.period ({turbulence.period:g} s) must be at least the "
                             f"episode ({self.task.episode_seconds:g} s): the realisation repeats after it")
        if not (np.isfinite(self.thrust_to_weight) and self.thrust_to_weight > 1.0):
            raise ValueError(f"thrust_to_weight = {self.thrust_to_weight!r} must be finite and > 1")
        if len(self.max_rates) != 3 or not all(np.isfinite(r) and r > 0 for r in self.max_rates):
            raise ValueError(f"max_rates must be 3 finite rates > 0 [rad/s], got {self.max_rates!r}")
        if self.rate_gains is not None and (len(self.rate_gains) != 3 or
                                            not all(np.isfinite(k) and k > 0 for k in self.rate_gains)):
            raise ValueError(f"rate_gains must be 3 finite gains > 0 [1/s], got {self.rate_gains!r}")

    @property
    def physics_per_action(self) -> int:
        return int(round(self.physics_hz / self.control_hz))

    @property
    def observation_layout(self) -> tuple:
        """The observation's parts in order, ``(name, entries, bound)`` each: position, velocity, the
        attitude (quaternion or rotation matrix), body rates, position and velocity errors."""
        return tuple(_env_observation_layout(self.rotation == "matrix"))

    @property
    def obs_size(self) -> int:
        return sum(size for _, size, _ in self.observation_layout)


#: Observation bounds: position, velocity [m, m/s], body rates [rad/s] (the errors: twice the first
#: two). An observation is clipped to them (only a drone far outside every task's arena reaches them).
_BOUNDS = {name: bound for name, _, bound in _env_observation_layout(False)}
OBS_LIMITS = {"position": _BOUNDS["position"], "velocity": _BOUNDS["velocity"], "rate": _BOUNDS["body_rates"]}


def observation_bounds(config: EnvConfig) -> np.ndarray:
    """The upper bounds (obs_size,) of the observation, float32; the lower ones are their negatives."""
    return np.concatenate([np.full(size, bound) for _, size, bound in config.observation_layout]).astype(np.float32)


def nominal_params(config: EnvConfig) -> Params:
    """The drone of every episode before randomisation: ``config.params`` (default ``Params()``), with
    ``omega_max`` set from ``thrust_to_weight`` when it is unbounded."""
    p = Params() if config.params is None else params_from_row(config.params.values())
    if not np.isfinite(p.omega_max):
        p.omega_max = hover_speed(p) * np.sqrt(config.thrust_to_weight)
    return p


def params_from_row(row) -> Params:
    """A new, editable Params from its values in PARAM_FIELDS order (a row of the parameter table)."""
    return Params(**{f: float(v) for f, v in zip(PARAM_FIELDS, row)})


class EnvCore:
    """State of N environments; their step, observation, reward and end are _EnvStepper's (C++)."""

    def __init__(self, config: EnvConfig, n: int):
        self.config = config
        self.n = int(n)
        self.max_steps = int(round(config.task.episode_seconds * config.control_hz))
        self.nominal = nominal_params(config)
        row = np.asarray(self.nominal.values(), dtype=np.float64)
        # Without randomisation every env flies the nominal drone: one shared row, not a table.
        self.randomized = config.randomization != Randomization()
        self.params = np.tile(row, (self.n, 1)) if self.randomized else row[None, :].copy()
        self._float32 = config.physics_dtype == "float32"
        _env_validate_params(self.params, self._float32)
        self.motors = bool(config.motors)
        # Only the tracking tasks have a moving reference; the fixed ones keep no sinusoids (terms = 0).
        self.moving = config.task.reference in ("figure-eight", "random")
        terms = TERMS if self.moving else 0
        self.center = np.zeros((self.n, 3))
        self.amp = np.zeros((self.n, 3, terms))
        self.freq = np.zeros((self.n, 3, terms))
        self.phase = np.zeros((self.n, 3, terms))
        self.steps = np.zeros(self.n, dtype=np.int64)
        self.obs_high = observation_bounds(config)
        task, w = config.task, config.reward
        self._stepper = _EnvStepper(
            ctbr=config.action == "ctbr", matrix=config.rotation == "matrix", dt=1.0 / config.physics_hz,
            physics_per_action=config.physics_per_action, control_hz=config.control_hz,
            max_steps=self.max_steps, max_rates=config.max_rates, rate_gains=config.rate_gains,
            arena_low=task.arena_low, arena_high=task.arena_high, position_scale=w.position_scale,
            velocity_weight=w.velocity_weight, rate_weight=w.rate_weight, crash_penalty=w.crash_penalty,
            obs_high=self.obs_high, terms=terms, motors=self.motors)
        # The state in the physics precision: float32 flies twice as many drones per SIMD lane vector.
        # With motors the rotor speeds w1..w4 follow the 13 (at the drone's hover speeds at each reset).
        self.x = np.zeros((self.n, self._stepper.state_size), dtype=np.dtype(config.physics_dtype))
        self.x[:, 6] = 1.0
        if self.motors:
            self.x[:, 13:17] = self._hover_speeds(np.arange(self.n))
        self._no_action = np.zeros((self.n, 4))
        self._all = np.ones(self.n, dtype=bool)
        turbulence = config.randomization.turbulence  # each env's realisation, added to its constant wind
        self.gusts = None if turbulence is None else Gusts(turbulence, self.n, self.max_steps, config.control_hz)

    # ---- episodes ----
    def reset(self, rows: Sequence[int], rngs: Sequence[np.random.Generator]) -> None:
        """Start new episodes in envs `rows`, env rows[j] drawing from rngs[j]: ONE draw of
        _DRAWS uniforms per env (whatever the task uses of them), then the same transforms for
        every row, so an env's episode depends only on its own generator."""
        rows = np.asarray(rows, dtype=np.int64)
        if rows.size == 0:
            return
        # with motors one more, the lag's spread, last: the other 42 keep their places in this draw
        u = np.stack([rng.random(_DRAWS + self.motors) for rng in rngs])  # (R, _DRAWS [+ 1]) in [0, 1)
        task, rnd = self.config.task, self.config.randomization

        def spread(cols, s):  # U(1 - s, 1 + s)
            return 1.0 + s * (2.0 * u[:, cols] - 1.0)

        if self.randomized:
            p = np.tile(np.asarray(self.nominal.values(), dtype=np.float64), (len(rows), 1))
            p[:, _COL["m"]] *= spread(0, rnd.mass)
            for j, f in enumerate(("Ixx", "Iyy", "Izz")):
                p[:, _COL[f]] *= spread(1 + j, rnd.inertia)
            # A rigid body's moments obey the triangle inequalities; with Ixx and Iyy drawn, all three
            # hold iff |Ixx - Iyy| <= Izz <= Ixx + Iyy (the upper equality: a flat plate, which a
            # quadrotor is near; the default moments reach the lower one from a spread of about 0.48
            # on). Izz is clipped a millionth inside, so that the bounds still hold rounded to float32.
            ixx, iyy = p[:, _COL["Ixx"]], p[:, _COL["Iyy"]]
            p[:, _COL["Izz"]] = np.clip(p[:, _COL["Izz"]], np.abs(ixx - iyy) * (1 + 1e-6), (ixx + iyy) * (1 - 1e-6))
            for j, f in enumerate(("k", "b")):
                p[:, _COL[f]] *= spread(4 + j, rnd.motor)
            for j, f in enumerate(("wind_x", "wind_y", "wind_z")):
                p[:, _COL[f]] = rnd.wind * (2.0 * u[:, 6 + j] - 1.0)
            if self.motors:
                p[:, _COL["tau_m"]] *= spread(_DRAWS, rnd.lag)
            _env_validate_params(p, self._float32)  # once per episode, in the physics precision
            self.params[rows] = p
        if self.gusts is not None:  # its seed after the episode's uniforms: those are as without turbulence
            self.gusts.reset(rows, rngs, self.params[np.ix_(rows, _WIND_COLS)])

        home = np.asarray(task.home, dtype=np.float64)
        self.center[rows] = home
        self.amp[rows] = self.freq[rows] = self.phase[rows] = 0.0
        if task.reference == "waypoint":
            lo, hi = np.asarray(task.goal_low), np.asarray(task.goal_high)
            self.center[rows] = lo + (hi - lo) * u[:, 9:12]
        elif task.reference == "figure-eight":  # LemniscateReference: (a sin wt, b/2 sin 2wt, 0)
            a, b, period = task.figure_eight
            w = 2 * np.pi / period
            self.amp[rows, 0, 0], self.freq[rows, 0, 0] = a, w
            self.amp[rows, 1, 0], self.freq[rows, 1, 0] = 0.5 * b, 2 * w
        elif task.reference == "random":
            f_lo, f_hi = task.random_frequency
            self.amp[rows] = u[:, 12:18].reshape(-1, 3, TERMS) * np.asarray(task.random_amplitude)[:, None]
            self.freq[rows] = 2 * np.pi * (f_lo + (f_hi - f_lo) * u[:, 18:24].reshape(-1, 3, TERMS))
            self.phase[rows] = 2 * np.pi * u[:, 24:30].reshape(-1, 3, TERMS)

        self.steps[rows] = 0
        dp, dv, da, dw = task.start_noise
        noise = 2.0 * u[:, 30:42] - 1.0
        ref_p, ref_v = self.reference(rows)  # at t = 0
        self.x[rows, 0:3] = (home if task.reference == "waypoint" else ref_p) + dp * noise[:, 0:3]
        self.x[rows, 3:6] = (ref_v if self.moving else 0.0) + dv * noise[:, 3:6]
        x12 = np.zeros((len(rows), 12))
        x12[:, 6:9] = da * noise[:, 6:9]  # roll, pitch, yaw -> the engine's own quaternion
        self.x[rows, 6:10] = euler_to_quaternion_state(x12)[:, 6:10]
        self.x[rows, 10:13] = dw * noise[:, 9:12]
        if self.motors:
            self.x[rows, 13:17] = self._hover_speeds(rows)

    def _hover_speeds(self, rows: np.ndarray) -> np.ndarray:
        """The rotor speeds (len(rows), 4) [rad/s] that hold each env's (randomised) drone in hover."""
        def hover(row):  # within the motors' range: a randomised drone's hover may need more than omega_max
            p = params_from_row(row)
            return np.clip(np.asarray(NewtonEulerQuaternion(p).hover_input()), p.omega_min, p.omega_max)
        if not self.randomized:
            return np.tile(hover(self.params[0]), (len(rows), 1))
        return np.array([hover(self.params[i]) for i in rows])

    def reference(self, rows: Optional[np.ndarray] = None, t: Optional[np.ndarray] = None):
        """Reference position and velocity (len(rows), 3) of the given envs (default all) at times t
        [s] (default: each env's current time): the C++ law the steps use (batch/env.hpp)."""
        sel = slice(None) if rows is None else np.asarray(rows, dtype=np.int64)
        if t is None:
            t = self.steps[sel] / self.config.control_hz
        return _env_reference(np.ascontiguousarray(self.center[sel]), np.ascontiguousarray(self.amp[sel]),
                              np.ascontiguousarray(self.freq[sel]), np.ascontiguousarray(self.phase[sel]),
                              np.ascontiguousarray(t, dtype=np.float64))

    # ---- one action ----
    def check_actions(self, actions, shape) -> np.ndarray:
        """Actions as float64 of `shape`, clipped to [-1, 1]; ValueError for a wrong shape or non-finite values."""
        a = np.asarray(actions)
        if a.dtype.kind not in "fiu" or a.shape != shape:
            raise ValueError(f"action must be a real array of shape {shape} (normalised {self.config.action} in "
                             f"[-1, 1]), got shape {a.shape} and dtype {a.dtype}")
        a = a.astype(np.float64)
        if not np.isfinite(a).all():
            bad = np.argwhere(~np.isfinite(a))[0]
            raise ValueError(f"action must be finite, got {a[tuple(bad)]} at index {tuple(int(b) for b in bad)}")
        return np.clip(a, -1.0, 1.0, out=a)  # documented: values outside the space are clipped

    def step(self, a: np.ndarray, hold: Optional[np.ndarray] = None):
        """One action of every env (a: (n, 4) float64, checked): the physics and the episode logic in
        one C++ call. Envs in `hold` (just reset) are not stepped and report their reset observation.

        Returns obs (n, obs_size) float32, reward, terminated, truncated and the info arrays."""
        if self.gusts is not None:  # the wind of this action: held over its physics steps
            self.params[:, _WIND_COLS] = self.gusts.wind(self.steps)
        obs, reward, terminated, truncated, e_p, crashed, out, diverged = self._stepper.step(
            self.x, self.params, self.steps, self.center, self.amp, self.freq, self.phase, a.reshape(self.n, 4),
            hold)
        info = {"position_error": e_p, "crashed": crashed, "out_of_bounds": out, "diverged": diverged}
        return obs, reward, terminated, truncated, info

    def observe(self):
        """The observation and info of every env as it is (no physics): after a reset."""
        obs, _, _, _, info = self.step(self._no_action, self._all)
        return obs, info

    def drone_params(self, i: int) -> Params:
        """Env i's (randomised) Params (with turbulence: its wind is that of the last action flown)."""
        return params_from_row(self.params[i if self.randomized else 0])


def seeds_for(seed, n: int) -> Sequence:
    """Per-env seeds as SyncVectorEnv makes them: None -> [None]*n, int s -> [s, s+1, ...], a list as is."""
    if seed is None:
        return [None] * n
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
        return [checked_seed("seed", seed) + i for i in range(n)]
    if not isinstance(seed, (list, tuple, np.ndarray)):
        raise ValueError(f"seed must be an integer >= 0, a list of num_envs = {n} of them, or None; got {seed!r}")
    seeds = list(seed)
    if len(seeds) != n:
        raise ValueError(f"seed: a list of seeds must have num_envs = {n} entries, got {len(seeds)}")
    return [checked_seed(f"seed[{i}]", s) for i, s in enumerate(seeds)]
