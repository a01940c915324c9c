"""Monte-Carlo and parameter sweeps, on one machine or a Dask cluster: ``quadcopter.sweep``.

A sweep flies many drones that differ in their parameters (any ``Params`` field), initial state and
wind, and keeps a few numbers per flight (final error, largest attitude, time with a rotor at its
limit, settling time, diverged, crashed, failed). It is described by a :class:`SweepSpec` (a TOML
file, see :meth:`SweepSpec.from_toml`) and run by :func:`run`:

>>> from quadcopter import sweep
>>> spec = sweep.SweepSpec.from_dict({"samples": 64, "duration": 1.0,
...                                   "params": {"m": {"uniform": [0.4, 0.6]}}})
>>> result = sweep.run(spec, "out/sweep-mass")          # doctest: +SKIP
>>> result.summary["failure_rate"]                      # doctest: +SKIP

or from the shell, ``python -m quadcopter sweep SPEC.toml --out DIR``.

How it runs: the flights are numbered 0..N-1 and split into chunks of consecutive flights; each chunk
is a task on a ``dask.distributed`` cluster (an embedded ``LocalCluster`` of worker processes by
default, or a running scheduler: ``scheduler="tcp://HOST:PORT"`` or ``QUADCOPTER_SCHEDULER``). A
worker draws the chunk's samples and flies them with one ``qc.rollout`` (fixed-step methods without
wind: the batched engine, GIL released) or one ``qc.simulate`` per flight (variable-step methods,
wind, named scenarios), and sends back only the per-flight table (pandas). The client writes each
chunk to ``DIR/chunks/`` as it arrives, so memory stays flat and an interrupted sweep resumes where it
stopped (chunks on disk are not flown again); at the end the chunks are joined in flight order into
``DIR/flights.parquet`` (or ``.csv``) with a summary (``summary.json``: failure rate with its Wilson
95 % interval, percentiles of each metric) and a figure (``summary.png``).

Reproducible: flight i's random draws come from ``numpy.random.SeedSequence(seed, spawn_key=(i,))``
alone, never from the chunking or the worker that flies it, and the engine's results do not depend on
how drones are batched, so the table is the same bit for bit whatever the number of workers or the
chunk size, and the same as :func:`run_local` (one ``qc.rollout`` of all the flights).

Dask, pandas (and pyarrow for Parquet) are needed only here: ``import quadcopter`` does not import
them. Workers of a remote cluster need the same version of ``quadcopter`` installed.
"""
from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import itertools
import json
import math
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core, scenarios
from ._batch import PARAM_FIELDS, PD_FIELDS, _progress_callback, rollout
from ._sim import FIXED_STEP_METHODS, METHODS, SimulationError, simulate

__all__ = [
    "CONTROLLERS",
    "DISTRIBUTIONS",
    "METRICS",
    "SweepResult",
    "SweepSpec",
    "draw",
    "load_spec",
    "read_table",
    "run",
    "run_chunk",
    "run_local",
    "summarize",
    "wilson_interval",
]

#: Controllers a spec can name in ``[controller] type``: Luukkonen's altitude-attitude PD (eq. 23,
#: the fields of ``qc.PD_FIELDS``), an LQR designed at hover on the nominal parameters
#: (``design_hover_lqr``), or open loop at the nominal hover speed.
CONTROLLERS = ("pd", "lqr", "hover")

#: How a swept quantity is given: ``{uniform = [low, high]}``, ``{normal = [mean, std]}``, ``{grid =
#: [v1, v2, ...]}`` or ``{linspace = [start, stop, num]}``; a plain number keeps it fixed.
DISTRIBUTIONS = ("uniform", "normal", "grid", "linspace")

#: The per-flight metrics (``metrics = [...]`` keeps a subset; ``diverged`` and ``failed`` are always
#: kept). They are evaluated on the samples every ``record_every`` steps (``sample_dt``).
METRICS = {
    "final_error": "error at the end [m] (NaN if diverged)",
    "max_error": "largest error over the flight [m]",
    "max_attitude": "largest |roll| or |pitch| over the flight [rad]",
    "saturation_time": "time with some rotor at 0 or omega_max [s] (the samples before the last x sample_dt)",
    "settle_time": "first time after which the error stays within settle_tolerance [s] (NaN: never)",
    "min_z": "lowest altitude [m]",
    "crashed": "went below the floor (failure.floor)",
    "diverged": "the state became non-finite or reached the Euler singularity (the engine stopped it)",
    "failed": "diverged, crashed, or beyond a failure limit (failure.max_final_error, failure.max_attitude)",
}
_ALWAYS = ("diverged", "failed")
_UNITS = {"final_error": "m", "max_error": "m", "max_attitude": "rad", "saturation_time": "s", "settle_time": "s",
          "min_z": "m"}
_WIND_FIELDS = ("mean_force", "gust_force", "wavelength")
_WIND_DEFAULTS = {"mean_force": 0.0, "gust_force": 0.0, "wavelength": 4.0}
_TOP_KEYS = ("name", "seed", "samples", "duration", "dt", "method", "record_every", "scenario", "controller",
             "params", "initial", "wind", "metrics", "settle_tolerance", "target", "failure", "rtol", "atol")
_FAILURE_KEYS = ("floor", "max_final_error", "max_attitude")
_LQR_KEYS = ("Q", "R", "position", "psi", "squared_inputs")
_Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile


# ----------------------------------------------------------------------------------------------------
# The specification
# ----------------------------------------------------------------------------------------------------

def _number(v, what: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{what} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v


def _dimension(name: str, v) -> Tuple[str, tuple]:
    """A swept quantity in canonical form: ("fixed", (v,)), ("uniform", (lo, hi)), ("normal", (mu, sd))
    or ("grid", (v1, ...)); ValueError on a malformed, empty or inverted range."""
    if not isinstance(v, Mapping):
        return "fixed", (_number(v, name),)
    if len(v) != 1 or next(iter(v)) not in DISTRIBUTIONS:
        raise ValueError(f"{name}: give a number or exactly one of {{{', '.join(DISTRIBUTIONS)}}} = [...], "
                         f"got {dict(v)!r}")
    kind, args = next(iter(v.items()))
    if not isinstance(args, (list, tuple)):
        raise ValueError(f"{name}: {kind} takes a list, got {args!r}")
    if kind == "grid":
        if len(args) == 0:
            raise ValueError(f"{name}: grid is empty")
        return "grid", tuple(_number(a, f"{name}: grid value") for a in args)
    if kind == "linspace":
        if len(args) != 3:
            raise ValueError(f"{name}: linspace = [start, stop, num], got {list(args)!r}")
        start, stop = _number(args[0], f"{name}: start"), _number(args[1], f"{name}: stop")
        num = args[2]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise ValueError(f"{name}: linspace num must be an integer >= 1, got {num!r}")
        if num > 1 and not start < stop:
            raise ValueError(f"{name}: linspace range [{start:g}, {stop:g}] is "
                             f"{'empty' if start == stop else 'inverted'} (need start < stop)")
        return "grid", tuple(float(a) for a in np.linspace(start, stop, num))
    if len(args) != 2:
        raise ValueError(f"{name}: {kind} = [{'low, high' if kind == 'uniform' else 'mean, std'}], got {list(args)!r}")
    a, b = _number(args[0], f"{name}: {kind}[0]"), _number(args[1], f"{name}: {kind}[1]")
    if kind == "uniform" and not a < b:
        raise ValueError(f"{name}: uniform range [{a:g}, {b:g}] is {'empty' if a == b else 'inverted'} "
                         f"(need low < high)")
    if kind == "normal" and not b > 0:
        raise ValueError(f"{name}: normal std must be > 0, got {b:g}")
    return kind, (a, b)


def _dimensions(section: str, given, names: Sequence[str]) -> Dict[str, Tuple[str, tuple]]:
    if given is None:
        return {}
    if not isinstance(given, Mapping):
        raise ValueError(f"[{section}] must be a table of name = value, got {given!r}")
    unknown = sorted(set(given) - set(names))
    if unknown:
        raise ValueError(f"[{section}]: unknown name(s) {unknown}; valid: {', '.join(names)}")
    # Canonical order (the list's): the draws and the grid do not depend on the order of the file.
    return {n: _dimension(f"{section}.{n}", given[n]) for n in names if n in given}


def _check_physical(params: Mapping[str, Tuple[str, tuple]]) -> None:
    """Every fixed value, grid value and uniform bound must make valid Params (normal draws are
    checked when drawn)."""
    for name, (kind, args) in params.items():
        if kind == "normal":
            continue
        for v in args:
            try:
                _core.Params(**{name: v})
            except (ValueError, TypeError) as e:
                raise ValueError(f"params.{name} = {v:g}: {e}") from None


@dataclass(frozen=True)
class SweepSpec:
    """What to fly and what to keep: a plain-data description (it pickles, and travels to workers).

    Build one with :meth:`from_toml` or :meth:`from_dict`; the keys, all optional, are:

    ``name`` (str), ``seed`` (int, default 0), ``samples`` (random draws per grid point, default 1;
    flights = samples x the grid's points), ``duration`` [s] (default 5, a scenario's own),
    ``dt`` [s] (the step of a fixed-step method; the controller's hold period of a variable-step
    one; default 1e-3, a scenario's own), ``method`` (``qc.METHODS``, default "rk4"), ``rtol``,
    ``atol`` (variable-step methods), ``record_every`` (metric samples every k steps, default 10),
    ``scenario`` (a name of ``qc.scenarios.names()``: its model, initial state and input on each
    flight's parameters) or ``[controller]`` (``type`` in ``CONTROLLERS``; "pd": any of
    ``qc.PD_FIELDS``; "lqr": ``Q``, ``R`` (a number, a diagonal or a matrix), ``position``, ``psi``,
    ``squared_inputs``), ``[params]`` (any ``Params`` field), ``[initial]`` (any of
    ``qc.STATE_NAMES``, replacing the base initial state's: hover at the origin, or the scenario's),
    ``[wind]`` (``mean_force``, ``gust_force``, ``wavelength`` of ``qc.WindField.random``, whose seed
    is drawn per flight), ``metrics`` (names of ``METRICS``), ``settle_tolerance`` [m] (default
    0.05), ``target`` (reference position [x, y, z] of the error), ``[failure]`` (``floor`` [m],
    ``max_final_error`` [m], ``max_attitude`` [rad]).

    The nominal parameters (the LQR's design model, the open-loop hover speed) are the fixed
    ``[params]`` values, and ``Params()``'s defaults for the swept ones. The PD runs on each flight's
    own parameters and the LQR feeds forward each flight's hover speed, as ``qc.rollout`` does.

    Each entry of ``[params]``, ``[initial]`` and ``[wind]`` is a number (fixed) or one of
    ``{uniform = [low, high]}``, ``{normal = [mean, std]}``, ``{grid = [...]}``, ``{linspace = [start,
    stop, num]}``; the grids combine as a Cartesian product (the last name varies fastest).

    The error of a flight is |z - z_d| for the PD (it controls altitude and attitude only), the
    distance from the LQR's reference position, the drift from the start for open loop, and for a
    scenario the distance from the nominal flight's final position; ``target`` replaces it by the
    distance from that point.
    """

    name: str = "sweep"
    seed: int = 0
    samples: int = 1
    duration: float = 5.0
    dt: float = 1e-3
    method: str = "rk4"
    record_every: int = 10
    scenario: Optional[str] = None
    controller: Mapping[str, Any] = field(default_factory=lambda: {"type": "pd"})
    params: Mapping[str, Tuple[str, tuple]] = field(default_factory=dict)
    initial: Mapping[str, Tuple[str, tuple]] = field(default_factory=dict)
    wind: Mapping[str, Tuple[str, tuple]] = field(default_factory=dict)
    metrics: Tuple[str, ...] = tuple(METRICS)
    settle_tolerance: float = 0.05
    target: Optional[Tuple[float, float, float]] = None
    failure: Mapping[str, float] = field(default_factory=dict)
    rtol: Optional[float] = None
    atol: Optional[float] = None

    # -- construction ------------------------------------------------------------------------------
    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "SweepSpec":
        """Read a spec from a TOML file (keys as in the class docstring).

        Raises
        ------
        ValueError
            The file is missing, not TOML, or the spec is invalid (the message names the key).
        """
        import tomllib

        try:
            with open(path, "rb") as f:
                data = tomllib.load(f)
        except FileNotFoundError:
            raise ValueError(f"sweep spec {path}: no such file") from None
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"sweep spec {path}: not valid TOML ({e})") from None
        return cls.from_dict(data)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "SweepSpec":
        """A validated spec from a mapping (the TOML file's content).

        Raises
        ------
        ValueError
            An unknown key, parameter, state or metric name; an empty or inverted range; a
            non-physical parameter value; inconsistent settings.
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"a sweep spec is a table (mapping), got {type(data).__name__}")
        unknown = sorted(set(data) - set(_TOP_KEYS))
        if unknown:
            raise ValueError(f"sweep spec: unknown key(s) {unknown}; valid: {', '.join(_TOP_KEYS)}")
        d = dict(data)
        scenario = d.get("scenario")
        if scenario is not None:
            if scenario not in scenarios.names():
                raise ValueError(f"scenario: unknown scenario {scenario!r}; valid: {', '.join(scenarios.names())}")
            if "controller" in d:
                raise ValueError("give either scenario (its own input) or [controller], not both")
            if "wind" in d:
                raise ValueError("[wind] applies to controller sweeps; a scenario brings its own model")
            own = _core.SCENARIO_SPECS[scenarios.names().index(scenario)]
            defaults = {"duration": own["t_final"], "dt": own["dt"], "method": own["method"]}
        else:
            defaults = {"duration": 5.0, "dt": 1e-3, "method": "rk4"}

        def integer(key, default, low):
            v = d.get(key, default)
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise ValueError(f"{key} must be an integer >= {low}, got {v!r}")
            return v

        seed = integer("seed", 0, 0)
        samples = integer("samples", 1, 1)
        record_every = integer("record_every", 10, 1)
        duration = _number(d.get("duration", defaults["duration"]), "duration")
        dt = _number(d.get("dt", defaults["dt"]), "dt")
        if not duration > 0:
            raise ValueError(f"duration must be > 0, got {duration:g}")
        if not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt:g}")
        steps = round(duration / dt)
        if steps < 1 or abs(steps * dt - duration) > 1e-9 * duration:
            raise ValueError(f"duration ({duration:g} s) must be a whole number of steps dt ({dt:g} s)")
        if steps % record_every:
            raise ValueError(f"the {steps} steps must be a whole number of record_every ({record_every}) "
                             f"so that the last sample is the end")
        method = d.get("method", defaults["method"])
        if method == "cvode":
            method = "cvode-bdf"
        if method not in METHODS:
            raise ValueError(f"method: unknown method {method!r}; valid: {', '.join(METHODS)}")
        tolerances = {k: (None if d.get(k) is None else _number(d[k], k)) for k in ("rtol", "atol")}
        if method in FIXED_STEP_METHODS and any(v is not None for v in tolerances.values()):
            raise ValueError("rtol and atol apply to the variable-step methods only")

        controller: Dict[str, Any] = {}
        if scenario is None:
            controller = _controller(d.get("controller", {"type": "pd"}))
        params = _dimensions("params", d.get("params"), PARAM_FIELDS)
        _check_physical(params)
        initial = _dimensions("initial", d.get("initial"), _core.STATE_NAMES)
        wind = _dimensions("wind", d.get("wind"), _WIND_FIELDS)
        for n, (kind, args) in wind.items():
            if kind == "normal":
                raise ValueError(f"wind.{n}: a force or length must not be negative: use uniform, grid or linspace")
            if min(args) < 0 or (n == "wavelength" and min(args) <= 0):
                raise ValueError(f"wind.{n} must be {'> 0' if n == 'wavelength' else '>= 0'}, got {min(args):g}")

        metrics = d.get("metrics", list(METRICS))
        if not isinstance(metrics, (list, tuple)) or not all(isinstance(m, str) for m in metrics):
            raise ValueError(f"metrics must be a list of names, got {metrics!r}")
        bad = sorted(set(metrics) - set(METRICS))
        if bad:
            raise ValueError(f"metrics: unknown metric(s) {bad}; valid: {', '.join(METRICS)}")
        keep = tuple(m for m in METRICS if m in metrics or m in _ALWAYS)

        failure = d.get("failure", {})
        if not isinstance(failure, Mapping) or set(failure) - set(_FAILURE_KEYS):
            raise ValueError(f"[failure] takes {', '.join(_FAILURE_KEYS)}, got {failure!r}")
        failure = {k: _number(failure[k], f"failure.{k}") for k in _FAILURE_KEYS if k in failure}
        for k in ("max_final_error", "max_attitude"):
            if k in failure and not failure[k] > 0:
                raise ValueError(f"failure.{k} must be > 0, got {failure[k]:g}")
        target = d.get("target")
        if target is not None:
            if not isinstance(target, (list, tuple)) or len(target) != 3:
                raise ValueError(f"target must be a position [x, y, z], got {target!r}")
            target = tuple(_number(v, "target") for v in target)
        tol = _number(d.get("settle_tolerance", 0.05), "settle_tolerance")
        if not tol > 0:
            raise ValueError(f"settle_tolerance must be > 0, got {tol:g}")
        name = d.get("name", "sweep")
        if not isinstance(name, str):
            raise ValueError(f"name must be a string, got {name!r}")
        spec = cls(name=name, seed=seed, samples=samples, duration=duration, dt=dt, method=method,
                   record_every=record_every, scenario=scenario, controller=controller, params=params,
                   initial=initial, wind=wind, metrics=keep, settle_tolerance=tol, target=target, failure=failure,
                   **tolerances)
        if spec.n_flights > 2**40:
            raise ValueError(f"{spec.n_flights} flights: too many")
        if controller.get("type") == "lqr":  # designed now, so that bad weights fail here, not on a worker
            try:
                _lqr_of(spec)
            except (ValueError, RuntimeError) as e:
                raise ValueError(f"controller: the LQR design on the nominal parameters failed ({e})") from None
        return spec

    # -- derived -----------------------------------------------------------------------------------
    @property
    def steps(self) -> int:
        """Integration steps of a flight (``duration / dt``)."""
        return round(self.duration / self.dt)

    @property
    def sample_dt(self) -> float:
        """Interval between the samples the metrics see [s] (``record_every * dt``)."""
        return self.record_every * self.dt

    def _swept(self) -> List[Tuple[str, str, tuple]]:
        """(column, kind, args) of every swept quantity, in the canonical order."""
        out = [(n, k, a) for n, (k, a) in self.params.items()]
        out += [(f"init_{n}", k, a) for n, (k, a) in self.initial.items()]
        out += [(f"wind_{n}", k, a) for n, (k, a) in self.wind.items()]
        return [(c, k, a) for c, k, a in out if k != "fixed"]

    @property
    def grid_shape(self) -> Tuple[int, ...]:
        """Points of each grid dimension, in order (empty: no grid)."""
        return tuple(len(a) for _, k, a in self._swept() if k == "grid")

    @property
    def n_flights(self) -> int:
        """Flights in the sweep: ``samples`` times the number of grid points."""
        return self.samples * int(np.prod(self.grid_shape, dtype=np.int64))

    @property
    def uses_rollout(self) -> bool:
        """True when each chunk is one ``qc.rollout`` (fixed-step method, no scenario, no wind);
        otherwise one ``qc.simulate`` per flight."""
        return self.scenario is None and not self.wind and self.method in FIXED_STEP_METHODS

    def to_dict(self) -> Dict[str, Any]:
        """The canonical, JSON-able form (what ``DIR/spec.json`` holds; ``from_dict`` reads it back)."""
        def dims(m):
            out = {}
            for n, (k, a) in m.items():
                out[n] = a[0] if k == "fixed" else {k: list(a)}
            return out

        d: Dict[str, Any] = {"name": self.name, "seed": self.seed, "samples": self.samples,
                             "duration": self.duration, "dt": self.dt, "method": self.method,
                             "record_every": self.record_every}
        if self.scenario is not None:
            d["scenario"] = self.scenario
        else:
            d["controller"] = copy.deepcopy(dict(self.controller))
        for key, m in (("params", self.params), ("initial", self.initial), ("wind", self.wind)):
            if m:
                d[key] = dims(m)
        d["metrics"] = list(self.metrics)
        d["settle_tolerance"] = self.settle_tolerance
        if self.target is not None:
            d["target"] = list(self.target)
        if self.failure:
            d["failure"] = dict(self.failure)
        for k in ("rtol", "atol"):
            if getattr(self, k) is not None:
                d[k] = getattr(self, k)
        return d

    def digest(self) -> str:
        """A short hash of :meth:`to_dict` (names the sweep's Dask tasks)."""
        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]


def _controller(c) -> Dict[str, Any]:
    """The [controller] table, validated: {"type": ..., fields...} with plain numbers and lists."""
    if not isinstance(c, Mapping):
        raise ValueError(f"[controller] must be a table, got {c!r}")
    c = dict(c)
    kind = c.pop("type", "pd")
    if kind not in CONTROLLERS:
        raise ValueError(f"controller.type: unknown controller {kind!r}; valid: {', '.join(CONTROLLERS)}")
    out: Dict[str, Any] = {"type": kind}
    if kind == "pd":
        bad = sorted(set(c) - set(PD_FIELDS))
        if bad:
            raise ValueError(f"controller: unknown PD field(s) {bad}; fields are {', '.join(PD_FIELDS)}")
        out.update({k: _number(c[k], f"controller.{k}") for k in PD_FIELDS if k in c})
    elif kind == "lqr":
        bad = sorted(set(c) - set(_LQR_KEYS))
        if bad:
            raise ValueError(f"controller: unknown LQR key(s) {bad}; keys are {', '.join(_LQR_KEYS)}")
        for key, n in (("Q", 12), ("R", 4)):
            m = np.asarray(c.get(key, 1.0), dtype=float) if not isinstance(c.get(key, 1.0), str) else None
            if m is None or m.ndim > 2 or (m.ndim == 1 and m.shape != (n,)) or (m.ndim == 2 and m.shape != (n, n)):
                raise ValueError(f"controller.{key} must be a number, a diagonal ({n}) or a matrix ({n}x{n}), "
                                 f"got {c.get(key)!r}")
            if not np.isfinite(m).all():
                raise ValueError(f"controller.{key} must be finite")
            out[key] = m.tolist()
        pos = c.get("position", [0.0, 0.0, 0.0])
        if not isinstance(pos, (list, tuple)) or len(pos) != 3:
            raise ValueError(f"controller.position must be [x, y, z], got {pos!r}")
        out["position"] = [_number(v, "controller.position") for v in pos]
        out["psi"] = _number(c.get("psi", 0.0), "controller.psi")
        sq = c.get("squared_inputs", False)
        if not isinstance(sq, bool):
            raise ValueError(f"controller.squared_inputs must be true or false, got {sq!r}")
        out["squared_inputs"] = sq
    elif c:
        raise ValueError(f"controller: open loop at hover takes no settings, got {sorted(c)}")
    return out


def load_spec(spec: Union["SweepSpec", Mapping[str, Any], str, os.PathLike]) -> SweepSpec:
    """A SweepSpec from a SweepSpec, a mapping or a TOML file path."""
    if isinstance(spec, SweepSpec):
        return spec
    if isinstance(spec, Mapping):
        return SweepSpec.from_dict(spec)
    if isinstance(spec, (str, os.PathLike)):
        return SweepSpec.from_toml(spec)
    raise ValueError(f"a sweep spec is a SweepSpec, a mapping or a TOML path, got {type(spec).__name__}")


# ----------------------------------------------------------------------------------------------------
# The samples
# ----------------------------------------------------------------------------------------------------

def _check_range(spec: SweepSpec, start: int, stop: int) -> None:
    if not (isinstance(start, (int, np.integer)) and isinstance(stop, (int, np.integer))
            and 0 <= start <= stop <= spec.n_flights):
        raise ValueError(f"flights [{start}, {stop}) are not within [0, {spec.n_flights})")


def draw(spec: SweepSpec, start: int = 0, stop: Optional[int] = None) -> Dict[str, np.ndarray]:
    """The sampled quantities of flights ``start..stop-1``: column name -> values.

    Columns: ``flight``; ``grid`` (the grid point) when there is a grid; each swept ``Params`` field
    by its name, each swept initial-state entry as ``init_NAME``, each swept wind setting as
    ``wind_NAME``; ``wind_seed`` when the spec has ``[wind]``. Flight i's draws come from
    ``SeedSequence(spec.seed, spawn_key=(i,))`` in the canonical order, so they do not depend on
    ``start``/``stop``.
    """
    stop = spec.n_flights if stop is None else stop
    _check_range(spec, start, stop)
    n = stop - start
    swept = spec._swept()
    flights = np.arange(start, stop, dtype=np.int64)
    out: Dict[str, np.ndarray] = {"flight": flights}
    shape = spec.grid_shape
    if shape:
        out["grid"] = flights // spec.samples
        index = np.unravel_index(out["grid"], shape)
    gi = 0
    random_cols = []
    for col, kind, args in swept:
        if kind == "grid":
            out[col] = np.asarray(args, dtype=np.float64)[index[gi]]
            gi += 1
        else:
            random_cols.append((col, kind, args))
            out[col] = np.empty(n)
    if spec.wind:
        out["wind_seed"] = np.empty(n, dtype=np.int64)
    if random_cols or spec.wind:
        for j, i in enumerate(range(start, stop)):
            rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(spec.seed, spawn_key=(i,))))
            for col, kind, (a, b) in random_cols:
                out[col][j] = rng.uniform(a, b) if kind == "uniform" else rng.normal(a, b)
            if spec.wind:
                out["wind_seed"][j] = rng.integers(0, 2**63 - 1)
    return out


def _value(spec_dims, name, drawn, col, n, default) -> np.ndarray:
    """The (n,) values of ``name`` for the drawn flights: drawn, fixed by the spec, or ``default``."""
    kind_args = spec_dims.get(name)
    if kind_args is None:
        return np.full(n, default, dtype=np.float64)
    kind, args = kind_args
    if kind == "fixed":
        return np.full(n, args[0], dtype=np.float64)
    return drawn[col]


def _flights_setup(spec: SweepSpec, drawn: Mapping[str, np.ndarray]):
    """(parameter table (n, 13), list of n Params) of the drawn flights; ValueError naming the first
    flight whose parameters are not physical (a normal draw can leave the physical range)."""
    n = drawn["flight"].size
    base = _core.Params()
    table = np.column_stack([_value(spec.params, f, drawn, f, n, getattr(base, f)) for f in PARAM_FIELDS]) \
        if n else np.empty((0, len(PARAM_FIELDS)))
    plist = []
    for j in range(n):
        try:
            plist.append(_core.Params(**dict(zip(PARAM_FIELDS, table[j].tolist()))))
        except (ValueError, TypeError) as e:
            raise ValueError(f"flight {int(drawn['flight'][j])}: the drawn parameters are not physical ({e}); "
                             f"narrow the distribution or use uniform bounds") from None
    return table, plist


def _initial_states(spec: SweepSpec, drawn, base_x0: np.ndarray) -> np.ndarray:
    """Initial states (n, 12): ``base_x0`` with the spec's [initial] entries in place."""
    n = drawn["flight"].size
    x0 = np.tile(np.asarray(base_x0, dtype=np.float64), (n, 1))
    for k, s in enumerate(_core.STATE_NAMES):
        if s in spec.initial:
            x0[:, k] = _value(spec.initial, s, drawn, f"init_{s}", n, 0.0)
    return x0


def _lqr_of(spec: SweepSpec):
    """The LQR designed at hover on the nominal parameters (the spec's fixed values, else defaults)."""
    fixed = {n: a[0] for n, (k, a) in spec.params.items() if k == "fixed"}
    return _design_lqr(json.dumps({"controller": dict(spec.controller), "nominal": fixed}, sort_keys=True))


@functools.lru_cache(maxsize=8)
def _design_lqr(key: str):
    """``design_hover_lqr`` of a JSON {"controller": ..., "nominal": {field: value}}, once per process."""
    d = json.loads(key)
    c = d["controller"]
    Q, R = np.asarray(c["Q"], dtype=float), np.asarray(c["R"], dtype=float)
    Q = np.diag(Q) if Q.ndim == 1 else (Q * np.eye(12) if Q.ndim == 0 else Q)
    R = np.diag(R) if R.ndim == 1 else (R * np.eye(4) if R.ndim == 0 else R)
    ctrl, _, _ = _core.design_hover_lqr(_core.NewtonEuler(_core.Params(**d["nominal"])), Q, R,
                                        squared_inputs=c["squared_inputs"], position=c["position"], psi=c["psi"])
    return ctrl


def _nominal(spec: SweepSpec) -> _core.Params:
    return _core.Params(**{n: a[0] for n, (k, a) in spec.params.items() if k == "fixed"})


def _controllers(spec: SweepSpec, plist: Sequence[_core.Params]) -> list:
    """Each flight's controller object, the law the flight runs (rollout and simulate alike): the PD
    on the flight's own parameters; the LQR's gain and reference with the flight's hover speed as
    feedforward and its omega_max as clip (as ``qc.rollout`` does); open loop: the nominal hover."""
    c = spec.controller
    kind = c["type"]
    if kind == "pd":
        gains = _core.PdGains(**{k: v for k, v in c.items() if k in _core.PdGains.FIELDS})
        eta_d = [c.get(k, 0.0) for k in ("phi_d", "theta_d", "psi_d")]
        return [_core.PdController(p, gains, c.get("z_d", 0.0), eta_d) for p in plist]
    if kind == "lqr":
        lqr = _lqr_of(spec)
        return [_core.LqrController(lqr.K, lqr.x_ref, [_core.hover_speed(p)] * 4, lqr.squared_inputs, p.omega_max)
                for p in plist]
    w = _core.NewtonEuler(_nominal(spec)).hover_input()
    return [w] * len(plist)


def _reference(spec: SweepSpec, x0: np.ndarray):
    """("z", z_d) or ("position", (n, 3)) of the error, per the class docstring of SweepSpec."""
    n = x0.shape[0]
    if spec.target is not None:
        return "position", np.tile(np.asarray(spec.target), (n, 1))
    if spec.scenario is not None:
        return "position", np.tile(_scenario_nominal_end(spec.scenario, spec.duration, spec.dt, spec.method), (n, 1))
    kind = spec.controller["type"]
    if kind == "pd":
        return "z", float(spec.controller.get("z_d", 0.0))
    if kind == "lqr":
        return "position", np.tile(np.asarray(spec.controller["position"], dtype=float), (n, 1))
    return "position", x0[:, :3].copy()


@functools.lru_cache(maxsize=8)
def _scenario_nominal_end(name: str, duration: float, dt: float, method: str) -> np.ndarray:
    """Final position of scenario ``name`` on its own parameters (the reference of a scenario sweep)."""
    sc = scenarios.get(name)
    return np.asarray(_fly_scenario(sc, sc.x0, duration, dt, method, 1, None, None).x[-1, :3])


def _fly_scenario(sc, x0, duration, dt, method, record_every, rtol, atol):
    """A scenario's flight from ``x0``: fixed-step methods with its own control mode, variable-step
    ones sampling its controller every ``dt``, output every ``record_every * dt``."""
    sc = dataclasses.replace(sc, x0=np.asarray(x0, dtype=float))
    if method in FIXED_STEP_METHODS:
        return sc.run(method=method, dt=dt, t_final=duration, record_every=record_every)
    return sc.run(method=method, dt=dt * record_every, t_final=duration, record_every=1, control_dt=dt,
                  rtol=rtol, atol=atol)


# ----------------------------------------------------------------------------------------------------
# Flying a chunk and its metrics
# ----------------------------------------------------------------------------------------------------

def _metrics(spec: SweepSpec, x: np.ndarray, u: Optional[np.ndarray], valid: np.ndarray, diverged: np.ndarray,
             reference, omega_max: np.ndarray) -> Dict[str, np.ndarray]:
    """The METRICS of n flights from their samples ``x`` (K, n, 12) at times k * sample_dt, rotor speeds
    ``u`` (K, n, 4) (None: saturation not asked), ``valid`` (K, n) (samples before a failure)."""
    K = x.shape[0]
    kind, ref = reference
    with np.errstate(invalid="ignore"):
        if kind == "z":
            err = np.abs(x[..., 2] - ref)
        else:
            err = np.linalg.norm(x[..., :3] - ref[None], axis=-1)
    err = np.where(valid, err, np.nan)

    def masked_max(v):
        m = np.max(np.where(valid, v, -np.inf), axis=0)
        return np.where(np.isneginf(m), np.nan, m)

    out: Dict[str, np.ndarray] = {}
    out["final_error"] = np.where(diverged, np.nan, err[-1])
    out["max_error"] = masked_max(err)
    attitude = np.maximum(np.abs(x[..., 6]), np.abs(x[..., 7]))
    out["max_attitude"] = masked_max(attitude)
    if u is not None:
        # each sample stands for the interval up to the next one: at most the duration
        at_limit = ((u <= 0.0) | (u >= omega_max[None, :, None])).any(axis=-1) & valid
        out["saturation_time"] = at_limit[:-1].sum(axis=0) * spec.sample_dt
    else:
        out["saturation_time"] = np.full(x.shape[1], np.nan)
    outside = np.where(valid, err > spec.settle_tolerance, True)
    last_out = np.where(outside.any(axis=0), K - 1 - np.argmax(outside[::-1], axis=0), -1)
    settle = (last_out + 1) * spec.sample_dt
    out["settle_time"] = np.where(diverged | (last_out == K - 1), np.nan, settle)
    out["min_z"] = -masked_max(-x[..., 2])
    floor = spec.failure.get("floor")
    out["crashed"] = np.zeros(x.shape[1], dtype=bool) if floor is None else np.nan_to_num(out["min_z"], nan=np.inf) < floor
    out["diverged"] = diverged.copy()
    failed = out["diverged"] | out["crashed"]
    if "max_final_error" in spec.failure:
        failed |= ~(np.nan_to_num(out["final_error"], nan=np.inf) <= spec.failure["max_final_error"])
    if "max_attitude" in spec.failure:
        failed |= ~(np.nan_to_num(out["max_attitude"], nan=np.inf) <= spec.failure["max_attitude"])
    out["failed"] = failed
    return {m: out[m] for m in spec.metrics}


def _commands(controllers: Sequence, x: np.ndarray, valid: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Rotor speeds (K, n, 4) each flight's controller commands at its samples: the C++ law itself
    (``compute``); open loop: the constant. ``valid[:, j]`` is a prefix (the samples before a failure)."""
    K, n = valid.shape
    u = np.full((K, n, 4), np.nan)
    times = t.tolist()
    for j, c in enumerate(controllers):
        m = int(valid[:, j].sum())
        if isinstance(c, np.ndarray):
            u[:m, j] = c
        elif m:
            u[:m, j] = list(map(c.compute, times[:m], np.ascontiguousarray(x[:m, j])))
    return u


def _fly_rollout(spec: SweepSpec, table, plist, x0, controllers):
    ctrl = spec.controller
    kind = ctrl["type"]
    if kind == "pd":
        omega, law = None, {k: v for k, v in ctrl.items() if k != "type"}
    elif kind == "lqr":
        omega, law = None, _lqr_of(spec)
    else:
        omega, law = controllers[0] if controllers else np.zeros(4), None
    res = rollout(x0, omega, spec.dt, spec.steps, params=table, method=spec.method, record_every=spec.record_every,
                  threads=1, controller=law, check=False)
    k_steps = np.arange(res.recorded.shape[0]) * spec.record_every
    diverged = res.status != 0
    valid = ~diverged[None, :] | (k_steps[:, None] < res.fail_step[None, :])
    return res.recorded, valid, diverged


def _fly_simulate(spec: SweepSpec, plist, x0, controllers, drawn):
    """Each flight by ``qc.simulate`` (variable-step methods, wind, scenarios): samples (K, n, 12),
    rotor speeds (K, n, 4), valid (K, n), diverged (n,)."""
    K = spec.steps // spec.record_every + 1
    n = len(plist)
    x = np.full((K, n, 12), np.nan)
    u = np.full((K, n, 4), np.nan)
    diverged = np.zeros(n, dtype=bool)
    for j, p in enumerate(plist):
        try:
            if spec.scenario is not None:
                sc = scenarios.get(spec.scenario, p)
                traj = _fly_scenario(sc, x0[j], spec.duration, spec.dt, spec.method, spec.record_every,
                                     spec.rtol, spec.atol)
            else:
                if spec.wind:
                    wind = _core.WindField.random(int(drawn["wind_seed"][j]),
                                                  *(float(_value(spec.wind, w, drawn, f"wind_{w}", n,
                                                                 _WIND_DEFAULTS[w])[j]) for w in _WIND_FIELDS))
                    model = _core.WindyNewtonEuler(p, wind)
                else:
                    model = _core.NewtonEuler(p)
                if spec.method in FIXED_STEP_METHODS:
                    traj = simulate(model, x0[j], controllers[j], t_final=spec.duration, dt=spec.dt,
                                    method=spec.method, record_every=spec.record_every)
                else:
                    traj = simulate(model, x0[j], controllers[j], t_final=spec.duration, dt=spec.sample_dt,
                                    method=spec.method, control_dt=spec.dt, rtol=spec.rtol, atol=spec.atol)
        except SimulationError as e:
            traj = e.trajectory
            diverged[j] = True
        m = min(traj.x.shape[0], K)
        x[:m, j], u[:m, j] = traj.x[:m], traj.u[:m]
    valid = np.isfinite(x).all(axis=-1)
    return x, u, valid, diverged


def run_chunk(spec: SweepSpec, start: int, stop: int):
    """Fly flights ``start..stop-1`` and return their table (a pandas DataFrame, one row per flight:
    the :func:`draw` columns then the spec's metrics). What a Dask worker runs; deterministic.

    Raises
    ------
    ValueError
        Flights outside the sweep, or drawn parameters that are not physical.
    """
    import pandas as pd

    drawn = draw(spec, start, stop)
    n = stop - start
    table, plist = _flights_setup(spec, drawn)
    if spec.scenario is not None:
        base_x0 = scenarios.get(spec.scenario).x0
    elif spec.controller["type"] == "lqr":
        base_x0 = np.asarray(_lqr_of(spec).x_ref)
    else:
        base_x0 = np.zeros(12)
    x0 = _initial_states(spec, drawn, base_x0)
    controllers = [] if spec.scenario is not None else _controllers(spec, plist)
    t = np.arange(spec.steps // spec.record_every + 1) * spec.sample_dt
    if n == 0:
        x, u, valid, diverged = np.empty((t.size, 0, 12)), None, np.empty((t.size, 0), bool), np.empty(0, bool)
    elif spec.uses_rollout:
        x, valid, diverged = _fly_rollout(spec, table, plist, x0, controllers)
        u = _commands(controllers, x, valid, t) if "saturation_time" in spec.metrics else None
    else:
        x, u, valid, diverged = _fly_simulate(spec, plist, x0, controllers, drawn)
    omega_max = table[:, PARAM_FIELDS.index("omega_max")] if n else np.empty(0)
    metrics = _metrics(spec, x, u, valid, diverged, _reference(spec, x0), omega_max)
    return pd.DataFrame({**drawn, **metrics})


def run_local(spec, start: int = 0, stop: Optional[int] = None):
    """The sweep's table computed here, in one piece (no Dask, nothing written): the reference a
    distributed run equals bit for bit. ``spec``: a SweepSpec, a mapping or a TOML path."""
    spec = load_spec(spec)
    return run_chunk(spec, start, spec.n_flights if stop is None else stop)


# ----------------------------------------------------------------------------------------------------
# Summary
# ----------------------------------------------------------------------------------------------------

def wilson_interval(failures: int, n: int, z: float = _Z95) -> Tuple[float, float]:
    """Wilson score interval of a binomial proportion (default 95 %): (low, high); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = failures / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


PERCENTILES = (0, 5, 25, 50, 75, 95, 100)


def summarize(table) -> Dict[str, Any]:
    """Failure rate (with its Wilson 95 % interval), counts and percentiles (PERCENTILES) of each
    numeric metric of a sweep table, over the flights where it is defined (not NaN)."""
    n = int(len(table))
    failures = int(table["failed"].sum())
    low, high = wilson_interval(failures, n)
    out: Dict[str, Any] = {"flights": n, "failures": failures, "failure_rate": failures / n if n else float("nan"),
                           "failure_rate_95ci": [low, high],
                           "diverged": int(table["diverged"].sum())}
    if "crashed" in table:
        out["crashed"] = int(table["crashed"].sum())
    pct: Dict[str, Any] = {}
    for m in METRICS:
        if m in table and table[m].dtype.kind == "f":
            v = table[m].to_numpy()
            v = v[np.isfinite(v)]
            pct[m] = {"defined": int(v.size),
                      **({f"p{q}": float(x) for q, x in zip(PERCENTILES, np.percentile(v, PERCENTILES))} if v.size else {})}
    out["percentiles"] = pct
    return out


def _summary_text(spec_name: str, s: Mapping[str, Any]) -> str:
    lo, hi = s["failure_rate_95ci"]
    lines = [f"sweep {spec_name}: {s['flights']} flights, {s['failures']} failed "
             f"(rate {s['failure_rate']:.4f}, 95% CI [{lo:.4f}, {hi:.4f}]), {s['diverged']} diverged"]
    rows = [("metric", "defined") + tuple(f"p{q}" for q in PERCENTILES)]
    for m, p in s["percentiles"].items():
        rows.append((m, str(p["defined"])) + tuple(f"{p[f'p{q}']:.4g}" if f"p{q}" in p else "-" for q in PERCENTILES))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for j, r in enumerate(rows):
        lines.append("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
        if j == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _plot(table, summary: Mapping[str, Any], title: str, path: Path) -> None:
    """Histograms of each numeric metric, failed flights stacked in red: one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [m for m in summary["percentiles"] if summary["percentiles"][m]["defined"]]
    ncol = min(3, max(1, len(cols)))
    nrow = max(1, math.ceil(len(cols) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
    failed = table["failed"].to_numpy()
    for ax, m in zip(axes.flat, cols):
        v = table[m].to_numpy()
        ok = np.isfinite(v)
        bins = np.histogram_bin_edges(v[ok], bins=30)
        ax.hist([v[ok & ~failed], v[ok & failed]], bins=bins, stacked=True, color=["tab:blue", "tab:red"],
                label=["ok", "failed"])
        ax.set_xlabel(f"{m} [{_UNITS[m]}]")
        ax.set_ylabel("flights")
    for ax in list(axes.flat)[len(cols):]:
        ax.axis("off")
    if cols:
        axes.flat[0].legend()
    lo, hi = summary["failure_rate_95ci"]
    fig.suptitle(f"{title}: {summary['flights']} flights, failure rate {summary['failure_rate']:.3f} "
                 f"(95% CI {lo:.3f}-{hi:.3f})")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------------
# Output folder: chunks on disk, resume, the joined table
# ----------------------------------------------------------------------------------------------------

FORMATS = ("parquet", "csv")
_CHUNK_RE = re.compile(r"^flights-(\d{12})-(\d{12})\.(parquet|csv)$")


def _default_format() -> str:
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return "csv"
    return "parquet"


def _write_table(df, path: Path, fmt: str) -> None:
    """Write atomically (a temporary file renamed), so that a chunk on disk is always whole."""
    tmp = path.with_name(path.name + ".tmp")
    if fmt == "parquet":
        df.to_parquet(tmp, index=False)
    else:
        df.to_csv(tmp, index=False, float_format="%.17g")
    os.replace(tmp, path)


_INT_COLUMNS = ("flight", "grid", "wind_seed")
_BOOL_COLUMNS = ("crashed", "diverged", "failed")


def read_table(path: Union[str, os.PathLike], columns: Optional[Sequence[str]] = None):
    """A sweep's table file (``flights.parquet`` / ``.csv``, or a chunk) as a pandas DataFrame with the
    dtypes it was written with (for CSV: integers for the flight, grid and wind seed, booleans for the
    flags, float64 for the rest, so that a column of whole numbers stays float)."""
    return _read_table(Path(path), Path(path).suffix[1:], columns)


def _read_table(path: Path, fmt: str, columns: Optional[Sequence[str]] = None):
    import pandas as pd

    if fmt not in FORMATS:
        raise ValueError(f"{path}: not a sweep table (.parquet or .csv)")

    if fmt == "parquet":
        return pd.read_parquet(path, columns=None if columns is None else list(columns))
    header = pd.read_csv(path, nrows=0).columns
    dtypes = {c: ("int64" if c in _INT_COLUMNS else "bool" if c in _BOOL_COLUMNS else "float64") for c in header}
    return pd.read_csv(path, usecols=None if columns is None else list(columns), dtype=dtypes)


def _prepare(out: Path, spec: SweepSpec, fmt: str) -> List[Tuple[int, int]]:
    """Create the folder (or check it holds this sweep) and return the chunks already on disk."""
    try:
        (out / "chunks").mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"output folder {out}: cannot create it ({e.strerror})") from None
    manifest = {"spec": spec.to_dict(), "format": fmt}
    mpath = out / "spec.json"
    if mpath.exists():
        try:
            old = json.loads(mpath.read_text())
        except (OSError, ValueError) as e:
            raise ValueError(f"{mpath}: unreadable ({e}); remove the folder or choose another") from None
        if old.get("spec") != manifest["spec"]:
            raise ValueError(f"output folder {out} holds another sweep (its spec.json differs); choose another "
                             f"folder or remove it")
        if old.get("format") != fmt:
            raise ValueError(f"output folder {out} holds {old.get('format')} chunks; resume with that format")
    else:
        tmp = mpath.with_name("spec.json.tmp")
        tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
        os.replace(tmp, mpath)
    done = []
    for p in (out / "chunks").iterdir():
        m = _CHUNK_RE.match(p.name)
        if m and m.group(3) == fmt:
            a, b = int(m.group(1)), int(m.group(2))
            if a < b <= spec.n_flights:
                done.append((a, b))
    done.sort()
    for (a0, b0), (a1, b1) in zip(done, done[1:]):
        if a1 < b0:
            raise ValueError(f"{out / 'chunks'}: chunks [{a0}, {b0}) and [{a1}, {b1}) overlap")
    return done


def _missing(done: Sequence[Tuple[int, int]], n: int, chunk_size: int) -> List[Tuple[int, int]]:
    """The chunks (of at most chunk_size flights) that cover [0, n) minus the chunks done."""
    todo, pos = [], 0
    for a, b in list(done) + [(n, n)]:
        for s in range(pos, a, chunk_size):
            todo.append((s, min(s + chunk_size, a)))
        pos = max(pos, b)
    return todo


def _chunk_path(out: Path, a: int, b: int, fmt: str) -> Path:
    return out / "chunks" / f"flights-{a:012d}-{b:012d}.{fmt}"


def _join(out: Path, chunks: Sequence[Tuple[int, int]], fmt: str) -> Path:
    """The chunks in flight order as one table file, streamed (one chunk in memory at a time)."""
    path = out / f"flights.{fmt}"
    tmp = path.with_name(path.name + ".tmp")
    if fmt == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        writer = None
        try:
            for a, b in chunks:
                t = pq.read_table(_chunk_path(out, a, b, fmt))
                if writer is None:
                    writer = pq.ParquetWriter(tmp, t.schema)
                writer.write_table(t.cast(writer.schema))
        finally:
            if writer is not None:
                writer.close()
    else:
        with open(tmp, "wb") as f:
            for j, (a, b) in enumerate(chunks):
                with open(_chunk_path(out, a, b, fmt), "rb") as c:
                    header = c.readline()
                    if j == 0:
                        f.write(header)
                    f.write(c.read())
    os.replace(tmp, path)
    return path


# ----------------------------------------------------------------------------------------------------
# Running on Dask
# ----------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SweepResult:
    """What :func:`run` returns.

    Attributes
    ----------
    table_path : pathlib.Path
        The per-flight table (``DIR/flights.parquet`` or ``.csv``), in flight order.
    summary : dict
        :func:`summarize` of the table (also in ``DIR/summary.json``).
    plot_path : pathlib.Path or None
        ``DIR/summary.png`` (None with ``plot=False``).
    flights : int
        Flights in the sweep.
    flown : int
        Flights flown by this call (the rest were on disk already).
    chunks_run, chunks_reused : int
        Chunks flown by this call, and found on disk.
    seconds : float
        Wall time of the flying (connecting to or starting the cluster included).
    """

    table_path: Path
    summary: Dict[str, Any]
    plot_path: Optional[Path]
    flights: int
    flown: int
    chunks_run: int
    chunks_reused: int
    seconds: float

    def table(self):
        """The table as a pandas DataFrame (:func:`read_table`)."""
        return read_table(self.table_path)


def _connect(scheduler: Optional[str], timeout: float):
    """A Client on the scheduler at ``scheduler``; RuntimeError when none answers within ``timeout`` s."""
    from distributed import Client

    if not isinstance(scheduler, str) or not re.match(r"^[a-z]+://[^:/]+:\d+$", scheduler):
        raise ValueError(f"scheduler address must look like tcp://HOST:PORT, got {scheduler!r}")
    t0 = time.perf_counter()
    try:
        return Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError) as e:
        raise RuntimeError(f"no Dask scheduler answered at {scheduler} within {timeout:g} s "
                           f"({time.perf_counter() - t0:.1f} s: {type(e).__name__}: {e})") from None


def run(spec, out: Union[str, os.PathLike], *, client=None, scheduler: Optional[str] = None,
        workers: Optional[int] = None, chunk_size: Optional[int] = None, fmt: Optional[str] = None,
        progress: Union[bool, Callable[[int, int], None]] = True, timeout: float = 30.0,
        plot: bool = True) -> SweepResult:
    """Run a sweep on Dask, writing its table, summary and figure to the folder ``out``.

    Parameters
    ----------
    spec : SweepSpec, mapping or path of a TOML file
    out : path
        Output folder (created). Holding chunks of the same sweep, it resumes: those are not flown
        again. Holding another sweep (its ``spec.json`` differs): ValueError.
    client : distributed.Client, optional
        Run on this client's cluster (left open).
    scheduler : str, optional
        Address of a running scheduler, ``tcp://HOST:PORT``; default: ``$QUADCOPTER_SCHEDULER``, and
        without it an embedded ``LocalCluster`` (``workers`` processes of one thread, loopback only,
        no dashboard), closed at the end.
    workers : int, optional
        Worker processes of the embedded cluster (default: the CPU count).
    chunk_size : int, optional
        Flights per task (default: 4 tasks per worker thread, at most 256 flights each). The results
        do not depend on it.
    fmt : {"parquet", "csv"}, optional
        Table format (default Parquet when pyarrow is installed).
    progress : bool or callable(done, total)
        A text bar on stderr (True), nothing (False), or a callable receiving the flights done and
        the flights to fly, after each chunk (from the calling thread).
    timeout : float
        Seconds to wait for a scheduler (and for the embedded cluster to start).
    plot : bool
        Write ``summary.png``.

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        An invalid spec or option, an output folder holding another sweep.
    RuntimeError
        No scheduler answered within ``timeout``.
    """
    spec = load_spec(spec)
    if chunk_size is not None and (isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer))
                                   or chunk_size < 1):
        raise ValueError(f"chunk_size must be an integer >= 1, got {chunk_size!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if not (isinstance(timeout, (int, float)) and timeout > 0):
        raise ValueError(f"timeout must be > 0 s, got {timeout!r}")
    fmt = _default_format() if fmt is None else fmt
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}, got {fmt!r}")
    _progress_callback(progress)  # checked now; the bar itself starts with the flying
    if scheduler is None and client is None:
        scheduler = os.environ.get("QUADCOPTER_SCHEDULER") or None

    out = Path(out)
    done = _prepare(out, spec, fmt)
    t0 = time.perf_counter()
    todo = []
    if _missing(done, spec.n_flights, spec.n_flights or 1):
        todo = _fly_on_dask(spec, out, fmt, done, chunk_size, client, scheduler, workers, timeout, progress)
    seconds = time.perf_counter() - t0
    chunks = _prepare(out, spec, fmt)
    if _missing(chunks, spec.n_flights, spec.n_flights or 1):
        raise RuntimeError(f"{out}: flights are missing after the run")  # not expected: every task returned
    table_path = _join(out, chunks, fmt)
    cols = [c for c in ("failed", "diverged", *METRICS) if c in spec.metrics or c in _ALWAYS]
    cols = list(dict.fromkeys(cols))
    table = _read_table(table_path, fmt, cols)
    summary = summarize(table)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    (out / "summary.txt").write_text(_summary_text(spec.name, summary) + "\n")
    plot_path = None
    if plot:
        plot_path = out / "summary.png"
        _plot(table, summary, spec.name, plot_path)
    return SweepResult(table_path=table_path, summary=summary, plot_path=plot_path, flights=spec.n_flights,
                       flown=sum(b - a for a, b in todo), chunks_run=len(todo), chunks_reused=len(done),
                       seconds=seconds)


def _fly_on_dask(spec, out, fmt, done, chunk_size, client, scheduler, workers, timeout, progress) -> List[Tuple[int, int]]:
    """Fly the flights missing from ``done`` on a cluster, writing each chunk as it arrives; returns the
    chunks flown. Default chunk size: 4 chunks per worker thread, at most 256 flights."""
    try:
        from distributed import LocalCluster, as_completed
    except ImportError:
        raise RuntimeError("quadcopter.sweep.run needs dask.distributed: pip install 'dask[distributed]' "
                           "pandas pyarrow") from None
    own_cluster = own_client = None
    running: Dict[str, Any] = {}
    try:
        if client is None:
            if scheduler is not None:
                client = own_client = _connect(scheduler, timeout)
            else:
                from distributed import Client

                own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                           processes=True, host="127.0.0.1", dashboard_address=None,
                                           silence_logs=40)
                client = own_client = Client(own_cluster, timeout=timeout)
        threads = max(1, sum(client.nthreads().values()))
        missing = sum(b - a for a, b in _missing(done, spec.n_flights, spec.n_flights or 1))
        if chunk_size is None:
            chunk_size = max(1, min(256, math.ceil(missing / (4 * threads))))
        todo = _missing(done, spec.n_flights, int(chunk_size))
        total, flown = missing, 0
        bar = _progress_callback(progress, label="sweep", unit="flights/s", scale=1.0)
        if bar is not None:
            bar(0, total)
        digest = spec.digest()
        # A bounded window of tasks in flight (4 per worker thread): the client holds few results at once.
        window = 4 * threads
        pending = iter(todo)
        ranges: Dict[str, Tuple[int, int]] = {}

        def submit(a, b):
            f = client.submit(run_chunk, spec, a, b, key=f"quadcopter-sweep-{digest}-{a}-{b}", pure=False)
            ranges[f.key], running[f.key] = (a, b), f
            return f

        queue = as_completed([submit(a, b) for a, b in itertools.islice(pending, window)])
        for fut in queue:
            a, b = ranges.pop(fut.key)
            df = fut.result()  # a worker's exception is raised here (its own type and message)
            del running[fut.key]
            fut.release()
            _write_table(df, _chunk_path(out, a, b, fmt), fmt)
            flown += b - a
            if bar is not None:
                bar(flown, total)
            nxt = next(pending, None)
            if nxt is not None:
                queue.add(submit(*nxt))
    finally:
        if running and own_client is None:  # a caller's client: leave nothing of ours running on it
            client.cancel(list(running.values()))
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    return todo
