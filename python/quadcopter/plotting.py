"""Figures in the style of the papers: positions, Euler angles and rotor speeds against time."""
from __future__ import annotations

import numpy as np

from ._sim import Trajectory

__all__ = ["plot_trajectory"]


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
