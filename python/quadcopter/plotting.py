"""Figures of a trajectory: positions, Euler angles (or the quaternion) and rotor speeds against time.
The papers' own figures (the SE(3) flights, the checkpoint path) are in :mod:`quadcopter.papers.figures`."""
from __future__ import annotations

import numpy as np

from ._sim import Trajectory

__all__ = ["plot_trajectory", "plot_attitude", "plot_rotors"]


def plot_trajectory(traj: Trajectory, title: str = "", path=None):
    """Plot positions [m], angles [deg] (the quaternion's components for a quaternion-attitude model)
    and rotor speeds [rad/s] on three stacked axes.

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
    plot_attitude(axes[1], traj)
    plot_rotors(axes[2], traj)
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", ncol=4, fontsize="small")
    if title:
        fig.suptitle(title)
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig


def plot_attitude(ax, traj):
    """Draw the attitude of ``traj`` on ``ax``: the ZYX angles [deg], or the unit quaternion's components
    for a quaternion-attitude model."""
    if "qw" in traj.state_names:  # quaternion attitude: its components (the Euler angles may jump)
        for i, name in enumerate(("qw", "qx", "qy", "qz")):
            ax.plot(traj.t, traj.x[:, 6 + i], label=rf"$q_{name[1]}$")
        ax.set_ylabel("unit quaternion")
        return
    for i, name in enumerate((r"$\phi$", r"$\theta$", r"$\psi$")):
        ax.plot(traj.t, np.degrees(traj.x[:, 6 + i]), label=name)
    ax.set_ylabel("angle [deg]")


def plot_rotors(ax, traj):
    """Draw the rotor speeds of ``traj`` on ``ax`` as steps (the input is held over each step)."""
    for i, style in enumerate(("-", "--", "-.", ":")):  # styles keep coinciding rotors visible
        ax.step(traj.t, traj.u[:, i], where="post", linestyle=style, label=rf"$\omega_{i + 1}$")
    ax.set_ylabel("rotor speed [rad/s]")


def __getattr__(name):
    # The papers' figures moved (PEP 562): one release of the old names, with a warning.
    if name in ("plot_se3", "plot_path_xy"):
        from ._compat import warn_moved

        warn_moved(f"quadcopter.plotting.{name}", f"quadcopter.papers.figures.{name}")
        from .papers import figures

        return getattr(figures, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
