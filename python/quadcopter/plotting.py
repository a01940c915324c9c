"""Figures in the style of the papers: positions, Euler angles and rotor speeds against time."""
from __future__ import annotations

import numpy as np

from ._sim import Trajectory

__all__ = ["plot_trajectory", "plot_path_xy"]


def plot_trajectory(traj: Trajectory, title: str = "", path=None):
    """Plot positions [m], angles [deg] and rotor speeds [rad/s] on three stacked axes.

    Parameters
    ----------
    traj : Trajectory
        Result of ``simulate``.
    title : str
        Figure title.
    path : str or Path, optional
        Where to save the figure (PNG at 150 dpi); the figure is returned either way.

    Returns
    -------
    matplotlib.figure.Figure
    """
    # A figure of its own (not pyplot's), so saving never switches the user's backend or closes
    # their figures; in a notebook the returned figure still displays.
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 9), constrained_layout=True)
    axes = fig.subplots(3, 1, sharex=True)
    t = traj.t
    for i, name in enumerate(("x", "y", "z")):
        axes[0].plot(t, traj.x[:, i], label=name)
    axes[0].set_ylabel("position [m]")
    for i, name in enumerate((r"$\phi$", r"$\theta$", r"$\psi$")):
        axes[1].plot(t, np.degrees(traj.x[:, 6 + i]), label=name)
    axes[1].set_ylabel("angle [deg]")
    for i, style in enumerate(("-", "--", "-.", ":")):  # styles keep coinciding rotors visible
        axes[2].step(t, traj.u[:, i], where="post", linestyle=style, label=rf"$\omega_{i + 1}$")
    axes[2].set_ylabel("rotor speed [rad/s]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", ncol=4, fontsize="small")
    if title:
        fig.suptitle(title)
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
