"""The papers' claims table: what each paper reports, what the engine measures, and whether it holds.

One place for the CLI's ``demo`` table and the tests. A scenario's claims are measured on its
trajectory (and, for the checkpoint flight, on the controller's memory):

>>> import quadcopter as qc
>>> rows = qc.claims.measure("tang-phelps-lqr", qc.scenarios.get("tang-phelps-lqr").run())
>>> rows[0].holds, rows[0].verdict
(True, 'yes')

A claim the paper makes that is known not to hold names its erratum (``docs/errata.md``) and says
``no (<why>: erratum <id>)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, Optional, Tuple, Union

import numpy as np

from . import _core

__all__ = ["CLAIMS", "NAMES", "Claim", "measure"]

Value = Union[float, Tuple[float, ...], None]


@dataclass(frozen=True)
class Claim:
    """One row of the table.

    ``claim`` is the paper's statement, ``paper`` what the paper reports, ``engine`` the measured value
    as printed, ``value`` the measured number(s) the verdict is decided on (None for informational
    rows), ``holds`` the verdict (None for informational rows), ``why_not`` a short reason printed when
    it does not hold and ``erratum`` the id of the erratum (``docs/errata.md``) when the paper's claim is
    known not to hold.
    """

    claim: str
    paper: str
    engine: str
    value: Value
    holds: Optional[bool]
    why_not: str = ""
    erratum: Optional[str] = None

    def __post_init__(self):
        # NumPy scalars in, plain Python out: ``holds is True`` and ``value == 0.1`` behave.
        if self.holds is not None:
            object.__setattr__(self, "holds", bool(self.holds))
        if isinstance(self.value, (tuple, list, np.ndarray)):
            object.__setattr__(self, "value", tuple(float(v) for v in self.value))
        elif self.value is not None:
            object.__setattr__(self, "value", float(self.value))
        if (self.value is None) != (self.holds is None):
            raise ValueError(f"{self.claim!r}: value and holds are both None (an informational row) or both set")

    @property
    def informational(self) -> bool:
        return self.holds is None

    @property
    def verdict(self) -> str:
        """``"yes"``, ``"no"``, ``"no (<why_not>[: erratum <id>])"`` or ``"-"`` (informational)."""
        if self.holds is None:
            return "-"
        if self.holds:
            return "yes"
        why = ": ".join(s for s in (self.why_not, f"erratum {self.erratum}" if self.erratum else "") if s)
        return "no" + (f" ({why})" if why else "")


def _at(traj, t):
    return traj.x[int(np.argmin(np.abs(traj.t - t)))]


def _measure_open_loop(traj, _ctrl):
    """The outcomes Luukkonen (2011) section 3 reports, measured on a trajectory."""
    at = lambda t: _at(traj, t)  # noqa: E731
    deg = np.degrees
    climb, roll = at(0.5)[2], deg(at(1.0)[6] - at(0.5)[6])
    pitch, yaw = deg(at(1.5)[7] - at(1.0)[7]), deg(at(2.0)[8] - at(1.5)[8])
    vy, vx, vz = at(1.0)[4], at(1.5)[3], at(2.0)[5]
    return (
        Claim("climb in the first 0.5 s", "about 0.1 m", f"{climb:.3f} m", climb, abs(climb - 0.1) < 0.01),
        Claim("roll increase during the roll phase (0.5-1.0 s)", "about 25 deg", f"{roll:.1f} deg", roll,
              abs(roll - 25) < 2),
        Claim("y velocity after the roll", "negative", f"{vy:+.3f} m/s", vy, vy < 0),
        Claim("pitch increase during the pitch phase (1.0-1.5 s)", "about 22 deg", f"{pitch:.1f} deg", pitch,
              abs(pitch - 22) < 2),
        Claim("x velocity after the pitch", "positive", f"{vx:+.3f} m/s", vx, vx > 0),
        Claim("yaw increase during the yaw phase (1.5-2.0 s)", "about 10 deg", f"{yaw:.1f} deg", yaw,
              abs(yaw - 10) < 2),
        Claim("vertical velocity at 2 s", "descending", f"{vz:+.3f} m/s", vz, vz < 0),
    )


def _measure_pd(traj, _ctrl):
    x5, xe = _at(traj, 5.0), traj.x[-1]
    ang5 = np.degrees(np.max(np.abs(x5[6:9])))
    return (
        Claim("altitude settled after 5 s (from z = 1 m)", "z -> 0", f"z(5 s) = {x5[2]:.3f} m", x5[2],
              abs(x5[2]) < 0.1),
        Claim("angles settled after 5 s (from 10 deg)", "-> 0", f"max |angle(5 s)| = {ang5:.2f} deg", ang5,
              ang5 < 0.5),
        Claim("x drift before hovering", "over 1 m, +x", f"x = {xe[0]:+.3f} m", xe[0], xe[0] > 1.0),
        Claim("y drift before hovering", "about 0.5 m, -y", f"y = {xe[1]:+.3f} m", xe[1], abs(xe[1] + 0.5) < 0.1),
    )


def _plan_error(traj, plan, t_from=0.0):
    err = [np.linalg.norm(x[:3] - plan.at(t)["pos"]) for t, x in zip(traj.t, traj.x) if t >= t_from]
    return max(err)


def _measure_feedforward(traj, _ctrl):
    plan = _core.luukkonen_feedforward_plan()
    e = _plan_error(traj, plan)
    yz = np.max(np.abs(traj.x[:, 1:3]))
    p = _core.Params()
    coast = plan.axes[0].cruise_velocity
    th_drag = np.degrees(np.arctan(p.Ax * coast / (p.m * p.g)))
    th3 = np.degrees(_at(traj, 3.0)[7])
    return (
        Claim("simulated x equals the planned x", "same", f"max |xi - plan| = {e:.1e} m", e, e < 1e-4),
        Claim("y and z stay zero", "zero", f"max |y|, |z| = {yz:.1e} m", yz, yz < 1e-4),
        Claim("theta constant while coasting (drag)", "constant", f"{th3:.3f} deg (drag needs {th_drag:.3f})",
              (th3, th_drag), abs(th3 - th_drag) < 1e-3),
        Claim("final position (a=1, b=0.5, c=2)", "-", f"x = {traj.x[-1, 0]:.4f} m", None, None),
    )


def _measure_integrated_pd(traj, _ctrl):
    plan = _core.luukkonen_integrated_pd_plan()
    e_all, e_late = _plan_error(traj, plan), _plan_error(traj, plan, 6.0)
    e_end = np.linalg.norm(traj.x[-1, :3] - plan.at(traj.t[-1])["pos"])
    return (
        Claim("close to the planned position after 6 s", "close", f"max error after 6 s = {e_late * 100:.1f} cm",
              e_late, e_late < 0.06),
        Claim("keeps fluctuating close to the plan", "fluctuates", f"max error {e_all * 100:.1f} cm, at the end "
              f"{e_end * 1000:.1f} mm", (e_all, e_late, e_end), e_all > e_late > e_end),
    )


def _measure_checkpoints(traj, ctrl):
    checkpoints = _core.luukkonen_checkpoints()
    dest = checkpoints[-1]
    legs = ctrl.legs
    replans = sum(1 for a, b in zip(legs, legs[1:]) if a[3] == b[3])
    d = np.linalg.norm(ctrl.arrival_position - dest) if ctrl.reached else float("nan")
    return (
        # value: the distance to the destination on arrival (nan when it was never reached)
        Claim("reaches the final destination", "reached", f"within {d:.2f} m at t = {ctrl.arrival_time:.1f} s",
              d, ctrl.reached),
        Claim("realised position differs from the plan; replans", "replans",
              f"{len(legs)} legs for {len(checkpoints)} checkpoints ({replans} replanned)", replans, replans >= 1),
    )


def _measure_tp_uncontrolled(traj, _ctrl):
    moved = np.max(np.abs(traj.x - traj.x[0]))
    return (Claim("position grows without bound", "grows", f"max |x(t) - X0| = {moved:.1e}", moved, moved > 1.0,
                  why_not="X0 is an equilibrium", erratum="TP10"),)


def _measure_tp_lqr(traj, _ctrl):
    r6 = np.linalg.norm(_at(traj, 6.0)[:3])
    return (Claim("back over the origin after 6 s", "hovers at 0", f"|xi(6 s)| = {r6 * 1000:.1f} mm", r6,
                  r6 < 5e-3),)


CLAIMS: Dict[str, Callable[[object, object], Tuple[Claim, ...]]] = {
    "luukkonen-open-loop": _measure_open_loop,
    "luukkonen-pd": _measure_pd,
    "luukkonen-feedforward": _measure_feedforward,
    "luukkonen-integrated-pd": _measure_integrated_pd,
    "luukkonen-checkpoints": _measure_checkpoints,
    "tang-phelps-uncontrolled": _measure_tp_uncontrolled,
    "tang-phelps-lqr": _measure_tp_lqr,
}
NAMES: Tuple[str, ...] = tuple(CLAIMS)


def measure(name: str, traj, ctrl=None) -> Tuple[Claim, ...]:
    """The claims of scenario ``name`` measured on ``traj`` (``ctrl``: the input instance that flew it,
    needed by the checkpoint flight, whose claims read the controller's memory)."""
    try:
        fn = CLAIMS[name]
    except KeyError:
        raise ValueError(f"no claims for scenario {name!r}; scenarios with claims: {', '.join(NAMES)}") from None
    if name == "luukkonen-checkpoints" and ctrl is None:
        raise ValueError("the checkpoint claims need the controller that flew the trajectory (ctrl)")
    return fn(traj, ctrl)
