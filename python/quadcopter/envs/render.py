"""The ``rgb_array`` frames of QuadcopterEnv and the episode recorder of ``python -m quadcopter env``:
a matplotlib (Agg, off-screen) 3-D view of the drone, its path and its reference."""
from __future__ import annotations

from typing import Callable, Optional

import numpy as np

from .._core import quaternion_rotation_WB
from ._common import Task

#: Arm length drawn [m]: larger than the real one (0.225 m) so the attitude reads at arena scale.
_ARM = 0.3


class Renderer:
    """One off-screen figure, redrawn per frame. ``frame`` returns (H, W, 3) uint8."""

    def __init__(self, task: Task, size=(480, 480), dpi: int = 80):
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        self.task = task
        self.fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_subplot(projection="3d")

    def frame(self, x: np.ndarray, path: np.ndarray, ref: np.ndarray, t: float,
              curve: Optional[np.ndarray] = None) -> np.ndarray:
        """The drone at state x (13,), the path flown (K, 3), the reference point (3,) at time t and,
        for the tracking tasks, the whole reference curve (M, 3) (dashed)."""
        ax, task = self.ax, self.task
        ax.cla()
        ax.set_xlim(task.arena_low[0], task.arena_high[0])
        ax.set_ylim(task.arena_low[1], task.arena_high[1])
        ax.set_zlim(task.arena_low[2], task.arena_high[2])
        ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
        ax.set_title(f"t = {t:5.2f} s")
        if curve is not None:
            ax.plot(curve[:, 0], curve[:, 1], curve[:, 2], color="tab:red", lw=0.8, ls="--")
        if len(path) > 1:
            ax.plot(path[:, 0], path[:, 1], path[:, 2], color="tab:blue", lw=1)
        ax.scatter(*ref, color="tab:red", marker="x", s=40)
        R = quaternion_rotation_WB(x[6:10])
        c = x[0:3]
        for arm, color in ((np.array([1.0, 0, 0]), "tab:orange"), (np.array([0, 1.0, 0]), "k")):
            ends = np.stack([c - _ARM * R @ arm, c + _ARM * R @ arm])  # rotor 1 (front) arm in orange
            ax.plot(ends[:, 0], ends[:, 1], ends[:, 2], color=color, lw=3)
        up = np.stack([c, c + 0.5 * _ARM * R[:, 2]])
        ax.plot(up[:, 0], up[:, 1], up[:, 2], color="tab:green", lw=1.5)
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

    def close(self) -> None:
        self.fig.clear()


def _use_bundled_ffmpeg() -> None:
    """Points matplotlib at imageio-ffmpeg's ffmpeg binary when none is on the PATH and it is installed."""
    import shutil

    import matplotlib

    if shutil.which(matplotlib.rcParams["animation.ffmpeg_path"]):
        return
    try:
        import imageio_ffmpeg
    except ImportError:
        return
    matplotlib.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()


def record_episode(env, path: str, *, policy: Optional[Callable] = None, seed: Optional[int] = None,
                   fps: Optional[int] = None, every: int = 4) -> dict:
    """Fly one episode of `env` (render_mode='rgb_array') and write it as a GIF (pillow) or MP4 (ffmpeg).

    Parameters
    ----------
    env : gymnasium.Env
        Made with ``render_mode="rgb_array"``.
    path : str
        Output file; ``.gif`` needs pillow, ``.mp4`` ffmpeg (on the PATH, or imageio-ffmpeg's).
    policy : callable(obs, env) -> action, optional
        Default: random actions from the action space.
    seed : int, optional
        Seed of the episode (and of the random policy).
    fps : int, optional
        Frame rate of the file (default: env.metadata['render_fps']).
    every : int
        Render every `every`-th action (100 Hz actions, every=4: 25 frames per simulated second).

    Returns
    -------
    dict
        ``frames``, ``steps``, ``return`` (sum of rewards), ``terminated``, ``truncated``.
    """
    import matplotlib.animation as animation
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if path.lower().endswith(".gif"):
        try:
            import PIL  # noqa: F401
        except ImportError as e:
            raise RuntimeError("writing a GIF needs pillow (pip install pillow)") from e
        writer = animation.PillowWriter(fps=fps or env.metadata.get("render_fps", 25))
    elif path.lower().endswith(".mp4"):
        _use_bundled_ffmpeg()
        if not animation.FFMpegWriter.isAvailable():
            raise RuntimeError("writing an MP4 needs ffmpeg: on the PATH, or pip install imageio-ffmpeg "
                               "(its bundled binary); or write a .gif instead")
        writer = animation.FFMpegWriter(fps=fps or env.metadata.get("render_fps", 25))
    else:
        raise ValueError(f"the output must end in .gif or .mp4, got {path!r}")
    if int(every) < 1:
        raise ValueError(f"every = {every!r} must be >= 1")
    if policy is None:
        env.action_space.seed(seed)
        policy = lambda obs, env: env.action_space.sample()  # noqa: E731
    obs, _ = env.reset(seed=seed)
    frames = [env.render()]
    total, steps, terminated, truncated = 0.0, 0, False, False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, _ = env.step(policy(obs, env))
        total += reward
        steps += 1
        if steps % int(every) == 0 or terminated or truncated:
            frames.append(env.render())
    h, w, _ = frames[0].shape
    fig = Figure(figsize=(w / 100, h / 100), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    image = ax.imshow(frames[0])
    with writer.saving(fig, path, dpi=100):
        for f in frames:
            image.set_data(f)
            writer.grab_frame()
    return {"frames": len(frames), "steps": steps, "return": total, "terminated": terminated,
            "truncated": truncated}
