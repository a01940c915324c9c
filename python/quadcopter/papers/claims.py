"""The claims table: what each paper reports (or, for this engine's own SE(3) scenarios, what this
project states with its bound), what the engine measures, and whether it holds.

One place for the CLI's ``demo`` table and the tests. A scenario's claims are measured on its
trajectory (and, for the checkpoint flight, on the controller's memory; for the SE(3) scenarios, on
the controller's reference):

>>> from quadcopter.papers import claims, scenarios
>>> rows = claims.measure("tang-phelps-lqr", scenarios.get("tang-phelps-lqr").run())
>>> rows[0].holds, rows[0].verdict
(True, 'yes')

A claim the paper makes that is known not to hold names its erratum (``docs/errata.md``) and says
``no (<why>: erratum <id>)``.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Dict, Optional, Tuple, Union

import numpy as np

from .. import _core
from . import scenarios

__all__ = ["CLAIMS", "NAMES", "SOURCES", "Claim", "measure"]

Value = Union[float, Tuple[float, ...], None]


@dataclass(frozen=True)
class Claim:
    """One row of the table.

    ``claim`` is the statement, ``paper`` what the source states (the paper's value, or this
    project's bound), ``engine`` the measured value as printed, ``value`` the measured number(s) the
    verdict is decided on (None for informational rows), ``holds`` the verdict (None for
    informational rows), ``why_not`` a short reason printed when it does not hold, ``erratum`` the id
    of the erratum (``docs/errata.md``) when the paper's claim is known not to hold and ``source``
    who makes the claim (``measure`` fills in the scenario's, ``SOURCES``).
    """

    claim: str
    paper: str
    engine: str
    value: Value
    holds: Optional[bool]
    why_not: str = ""
    erratum: Optional[str] = None
    source: str = ""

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


def _rotations(traj):
    """R_WB (n, 3, 3) of a quaternion-attitude trajectory (qw qx qy qz at columns 6..9)."""
    w, x, y, z = traj.x[:, 6:10].T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)], axis=1)


def _reference(name, ctrl):
    """The FlatReference the scenario's Se3Controller tracks (a fresh one when ``ctrl`` is None)."""
    return (ctrl if ctrl is not None else scenarios.get(name).make_input()).reference


def roll_turned(traj):
    """The roll about x_B turned so far [rad], per sample: the unwrapped angle of the body's y axis in
    the world y-z plane (0 at a level start; a roll flip ends near 2 pi)."""
    yb = _rotations(traj)[:, :, 1]
    a = np.unwrap(np.arctan2(yb[:, 2], yb[:, 1]))
    return a - a[0]


def flip_attitude_error(traj, reference):
    """The angle [rad] between R_WB and the commanded R_c at each sample of the attitude mode (the
    flip window), as (times, angles)."""
    R = _rotations(traj)
    ts, errs = [], []
    for k, t in enumerate(traj.t):
        cmd = reference.attitude(float(t))
        if cmd is None:
            continue
        c = (np.trace(cmd["R_c"].T @ R[k]) - 1.0) / 2.0
        ts.append(t)
        errs.append(np.arccos(np.clip(c, -1.0, 1.0)))
    return np.array(ts), np.array(errs)


def tracking_error(traj, reference):
    """|xi(t) - xi_d(t)| [m] at every sample."""
    pos = np.array([reference.at(float(t))["pos"] for t in traj.t])
    return np.linalg.norm(traj.x[:, :3] - pos, axis=1)


def _unit_norm_claim(traj):
    dq = float(np.max(np.abs(np.linalg.norm(traj.x[:, 6:10], axis=1) - 1.0)))
    return Claim("unit quaternion kept throughout", "| |q| - 1 | < 1e-12", f"max | |q| - 1 | = {dq:.0e}", dq,
                 dq < 1e-12)


# Bounds of this engine's own SE(3) claims: about twice the value measured when the scenario was
# written (RK4, 1 ms, continuous control, Table 1 parameters), so a real regression fails them.
# Measured: flip attitude error 0.82 deg, altitude loss 0.267 m, error at 5 s 0.24 mm; figure-eight
# after 4 s RMS 0.57 mm, max 0.92 mm (what remains is mostly the uncompensated gyroscopic torque).
SE3_FLIP_BOUNDS = {"attitude_error_deg": 2.0, "altitude_loss": 0.5, "final_error": 5e-4}
SE3_FIGURE_EIGHT_SETTLE = 4.0  # s: one period of the reference; the errors are measured after it
SE3_FIGURE_EIGHT_BOUNDS = {"rms": 1.2e-3, "max": 2e-3}


def _measure_se3_flip(traj, ctrl):
    ref = _reference("se3-flip", ctrl)
    turn = np.degrees(roll_turned(traj))
    R = _rotations(traj)
    upside = float(np.min(R[:, 2, 2]))  # z_B . e3: -1 upside down
    _, err = flip_attitude_error(traj, ref)
    e_att = float(np.degrees(err.max()))
    goal = ref.at(0.0)["pos"]
    loss = float(goal[2] - traj.x[:, 2].min())
    e_end = float(np.linalg.norm(traj.x[-1, :3] - goal))
    tilt_end = float(np.degrees(np.arccos(np.clip(R[-1, 2, 2], -1.0, 1.0))))
    b = SE3_FLIP_BOUNDS
    return (
        Claim("rolls a full turn about x_B", "360 deg (+- 1)", f"{turn[-1]:.2f} deg (peak {turn.max():.1f})",
              (turn[-1], turn.max()), abs(turn[-1] - 360.0) < 1.0),
        Claim("upside down half way", "z_B . e3 = -1", f"min z_B . e3 = {upside:.4f}", upside, upside < -0.999),
        Claim("attitude error during the flip (vs R_c(t))", f"< {b['attitude_error_deg']:g} deg",
              f"max {e_att:.2f} deg", e_att, e_att < b["attitude_error_deg"]),
        Claim("altitude lost during the flip", f"< {b['altitude_loss'] * 100:g} cm", f"{loss * 100:.1f} cm", loss,
              loss < b["altitude_loss"]),
        Claim(f"back in hover at the set point at {traj.t[-1]:g} s", f"< {b['final_error'] * 1000:g} mm, level",
              f"{e_end * 1000:.2f} mm, tilt {tilt_end:.3f} deg", (e_end, tilt_end),
              e_end < b["final_error"] and tilt_end < 0.1),
        _unit_norm_claim(traj),
    )


def _measure_se3_figure_eight(traj, ctrl):
    ref = _reference("se3-figure-eight", ctrl)
    e = tracking_error(traj, ref)
    late = traj.t >= SE3_FIGURE_EIGHT_SETTLE
    rms, worst = float(np.sqrt(np.mean(e[late] ** 2))), float(e[late].max())
    pos = np.array([ref.at(float(t))["pos"] for t in traj.t])
    ext = np.ptp(traj.x[late, :2], axis=0)
    ext_ref = np.ptp(pos[late, :2], axis=0)
    b, ts = SE3_FIGURE_EIGHT_BOUNDS, f"after {SE3_FIGURE_EIGHT_SETTLE:g} s"
    return (
        Claim(f"RMS position error {ts}", f"< {b['rms'] * 1000:g} mm", f"{rms * 1000:.3f} mm", rms, rms < b["rms"]),
        Claim(f"max position error {ts}", f"< {b['max'] * 1000:g} mm", f"{worst * 1000:.3f} mm", worst,
              worst < b["max"]),
        Claim("flies the figure-eight: extent in x and y", f"{ext_ref[0]:.2f} m x {ext_ref[1]:.2f} m (+- 2 %)",
              f"{ext[0]:.3f} m x {ext[1]:.3f} m", tuple(ext), bool(np.all(np.abs(ext / ext_ref - 1.0) < 0.02))),
        Claim(f"max error in the first {SE3_FIGURE_EIGHT_SETTLE:g} s (from hover at the centre)", "-",
              f"{e[~late].max() * 100:.1f} cm", None, None),
        _unit_norm_claim(traj),
    )


CLAIMS: Dict[str, Callable[[object, object], Tuple[Claim, ...]]] = {
    "luukkonen-open-loop": _measure_open_loop,
    "luukkonen-pd": _measure_pd,
    "luukkonen-feedforward": _measure_feedforward,
    "luukkonen-integrated-pd": _measure_integrated_pd,
    "luukkonen-checkpoints": _measure_checkpoints,
    "tang-phelps-uncontrolled": _measure_tp_uncontrolled,
    "tang-phelps-lqr": _measure_tp_lqr,
    "se3-flip": _measure_se3_flip,
    "se3-figure-eight": _measure_se3_figure_eight,
}
NAMES: Tuple[str, ...] = tuple(CLAIMS)

#: Who makes each scenario's claims: a paper, or this project (its own SE(3) scenarios).
SOURCES: Dict[str, str] = {
    **{n: "Luukkonen 2011" for n in NAMES if n.startswith("luukkonen-")},
    **{n: "Tang & Phelps 2017" for n in NAMES if n.startswith("tang-phelps-")},
    **{n: "own (SE(3): Lee et al. 2010)" for n in NAMES if n.startswith("se3-")},
}


def measure(name: str, traj, ctrl=None) -> Tuple[Claim, ...]:
    """The claims of scenario ``name`` measured on ``traj`` (``ctrl``: the input instance that flew it,
    needed by the checkpoint flight, whose claims read the controller's memory)."""
    try:
        fn = CLAIMS[name]
    except KeyError:
        raise ValueError(f"no claims for scenario {name!r}; scenarios with claims: {', '.join(NAMES)}") from None
    if name == "luukkonen-checkpoints" and ctrl is None:
        raise ValueError("the checkpoint claims need the controller that flew the trajectory (ctrl)")
    return tuple(c if c.source else replace(c, source=SOURCES[name]) for c in fn(traj, ctrl))
