"""The papers' figures: an SE(3) flight against its reference with its tracking and attitude errors
(the claims' own measures, :mod:`quadcopter.papers.claims`), and the checkpoint flight's x-y path like
Luukkonen's Fig. 14. ``python -m quadcopter demo`` writes them; the library's trajectory figure is
:func:`quadcopter.plotting.plot_trajectory`."""
from __future__ import annotations

import textwrap

import numpy as np

from .._sim import Trajectory
from ..plotting import plot_attitude, plot_rotors
from .claims import flip_attitude_error, roll_turned, tracking_error

__all__ = ["plot_se3", "plot_path_xy"]


def plot_se3(traj: Trajectory, controller, title: str = "", path=None):
    """A flight of ``Se3Controller``: positions against its reference (dashed), the attitude (the
    quaternion, and the roll turned about x_B), the position error and, in attitude mode (a flip), the
    attitude error against R_c(t), and the rotor speeds; for a figure-eight also the x-y path.

    Parameters
    ----------
    traj : Trajectory
        A run of ``controller`` (12- or 13-state model).
    controller : Se3Controller
        The controller that flew it (its ``reference`` is drawn).
    """
    from matplotlib.figure import Figure

    ref = controller.reference
    t = traj.t
    pos = np.array([ref.at(float(tt))["pos"] for tt in t])
    quat = "qw" in traj.state_names
    fig8 = np.ptp(pos[:, :2], axis=0).min() > 0  # the reference moves in x and y
    fig = Figure(figsize=(8, 12 if fig8 else 10), constrained_layout=True)
    rows = 5 if fig8 else 4
    axes = fig.subplots(rows, 1, sharex=False)
    for i, name in enumerate(("x", "y", "z")):
        line, = axes[0].plot(t, traj.x[:, i], label=name)
        axes[0].plot(t, pos[:, i], "--", color=line.get_color(), linewidth=1, label=f"{name} ref")
    axes[0].set_ylabel("position [m]")
    plot_attitude(axes[1], traj)
    if quat:
        tw = axes[1].twinx()
        tw.plot(t, np.degrees(roll_turned(traj)), color="k", linewidth=1, label="roll turned")
        tw.set_ylabel("roll turned about $x_B$ [deg]")
        tw.legend(loc="lower right", fontsize="small")
    axes[2].semilogy(t, np.maximum(tracking_error(traj, ref), 1e-9), label=r"$|\xi - \xi_d|$ [m]")
    if quat:
        ta, ea = flip_attitude_error(traj, ref)
        if ta.size:
            axes[2].semilogy(ta, np.maximum(np.degrees(ea), 1e-9), label="attitude error vs $R_c$ [deg]")
    axes[2].set_ylabel("error")
    plot_rotors(axes[3], traj)
    for ax in axes[:4]:
        ax.set_xlabel("t [s]")
    if fig8:
        axes[4].plot(pos[:, 0], pos[:, 1], "--", color="0.5", label="reference")
        axes[4].plot(traj.x[:, 0], traj.x[:, 1], color="C0", label="flown")
        axes[4].plot(traj.x[0, 0], traj.x[0, 1], "s", color="k", label="start")
        axes[4].set_xlabel("x [m]")
        axes[4].set_ylabel("y [m]")
        axes[4].set_aspect("equal", adjustable="datalim")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", ncol=4, fontsize="small")
    if title:
        fig.suptitle(textwrap.fill(title, 90), fontsize="medium")
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig


def plot_path_xy(traj: Trajectory, checkpoints=None, legs=(), start=None, title: str = "", path=None):
    """The flown path in the x, y plane, like Luukkonen's Fig. 14: planned legs dashed, the realised
    path solid, start and destination black squares, checkpoints white squares, the replanning
    points crosses.

    Parameters
    ----------
    traj : Trajectory
    checkpoints : array_like (n, 3), optional
        The last row is the destination.
    legs : sequence of (t0, from, to, index), optional
        ``CheckpointController.legs``.
    start : array_like (2,), optional
        Default: the first sample.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 5), constrained_layout=True)
    ax = fig.subplots()
    for i, (_, a, b, _) in enumerate(legs):
        ax.annotate("", xy=(b[0], b[1]), xytext=(a[0], a[1]),
                    arrowprops=dict(arrowstyle="->", linestyle="--", color="0.5"))
        if i > 0:
            ax.plot(a[0], a[1], "x", color="C3", markersize=8, label="replanned from" if i == 1 else None)
    ax.plot(traj.x[:, 0], traj.x[:, 1], "-", color="C0", label="flown")
    s = traj.x[0, :2] if start is None else np.asarray(start)
    ax.plot(s[0], s[1], "s", color="k", markersize=10, label="start / destination")
    if checkpoints is not None:
        c = np.asarray(checkpoints)
        ax.plot(c[:-1, 0], c[:-1, 1], "s", markerfacecolor="w", markeredgecolor="k", markersize=10, label="checkpoints")
        ax.plot(c[-1, 0], c[-1, 1], "s", color="k", markersize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    if title:
        ax.set_title(title)
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig
