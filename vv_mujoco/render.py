"""Offscreen frames and videos of a simulated trajectory, with the road drawn as height fields under the wheels.

Rendering uses a drawing copy of the model in the contact-tire layout (:mod:`vv_mujoco.mjcf`): every track becomes
an hfield on a road strip under its corners, moved by the distance travelled, whatever tire mode simulated the
run. :class:`RoadScene` draws one state at a time (the Gymnasium environments use it); :func:`render_frames` draws a
recorded :class:`~vv_mujoco.sim.Trajectory`. The ``side`` camera is fixed to the road frame (body heave, pitch and
the road's bumps move across it); ``chase`` follows the body.

Without a display, ``import vv_mujoco`` picks a headless OpenGL backend (EGL, else OSMesa) before MuJoCo is imported
(:func:`vv_mujoco._gl.choose_backend`); when none can make a context, :class:`RoadScene` raises
:class:`RenderError` naming the packages to install.

Videos: :func:`write_video` writes an mp4 with mediapy, through the system ``ffmpeg`` when there is one and else the
binary that the ``imageio-ffmpeg`` wheel ships; :func:`read_video` reads one back through ``imageio-ffmpeg``
(mediapy's reader passes an option, ``-vsync``, that ffmpeg 9 no longer accepts).
"""

from __future__ import annotations

import numpy as np

from ._checks import ParameterError, positive
from ._gl import HEADLESS_PACKAGES, RenderError
from .mjcf import build_model
from .params import element
from .roads.input import RoadInput, distances
from .roads import Profile, sampled

__all__ = ["RoadScene", "RenderError", "render_frames", "write_video", "read_video"]

_DRAW_DX = 0.02  # [m] grid on which a callable road is sampled for drawing (drawing only; physics never resamples)
_LEAD = 5.0  # [m] road drawn before the start
_NEAR_PLANE = 0.05  # [m] nearest distance drawn


def _drawable_tracks(road: RoadInput, reach: float):
    """The road's tracks as Profiles (callables sampled on a drawing grid from -5 m to ``reach`` + 5 m)."""
    tracks = road.tracks[:1] if road.tracks[0] is road.tracks[1] else road.tracks
    grid = np.arange(-_LEAD, reach + _LEAD + _DRAW_DX, _DRAW_DX)
    return tuple(t if isinstance(t, Profile) else sampled(t, grid) for t in tracks)


class RoadScene:
    """An offscreen drawing of one vehicle over its road, one state at a time.

    Parameters
    ----------
    vehicle : parameter object
        The vehicle (its MJCF model is rebuilt in the contact layout for drawing).
    road : road accepted by :class:`~vv_mujoco.Simulator`
        The road; callables are sampled on a 2 cm grid up to ``reach``.
    reach : float
        Largest road distance to draw [m].
    timestep : float
        Timestep of the drawing model [s] (no effect on the picture).
    width, height : int
        Image size [pixels] (at most the model's offscreen buffer, 640 x 480).
    camera : str
        A camera of the model: ``"side"`` (every model; fixed to the road frame, level with the car) or ``"chase"``
        (bicycle, half and full car; follows the body).

    Raises
    ------
    RenderError
        If no OpenGL context can be made (no display and no headless backend installed).
    """

    def __init__(self, vehicle, road, reach: float, *, timestep: float, width: int = 640, height: int = 480,
                 camera: str = "side"):
        import mujoco

        self._mujoco = mujoco
        tracks = _drawable_tracks(RoadInput(road), positive("reach", reach, "m"))
        self.model = build_model(vehicle, timestep=timestep, tire="contact", tracks=tracks)
        # the near clipping plane scales with the model's extent, which a long road strip makes hundreds of metres
        self.model.vis.map.znear = min(self.model.vis.map.znear, _NEAR_PLANE / self.model.stat.extent)
        self.data = mujoco.MjData(self.model)
        cameras = [self.model.camera(i).name for i in range(self.model.ncam)]
        if camera not in cameras:
            raise ParameterError(f"camera must be one of {cameras}, got {camera!r}")
        self.camera = camera
        buffer = (self.model.vis.global_.offwidth, self.model.vis.global_.offheight)
        if not (0 < width <= buffer[0] and 0 < height <= buffer[1]):
            raise ParameterError(f"width x height must fit the offscreen buffer {buffer[0]} x {buffer[1]} pixels, "
                                 f"got {width} x {height}")
        self.renderer = None
        try:
            self.renderer = mujoco.Renderer(self.model, height=height, width=width)
        except Exception as error:  # the GL backends raise ImportError, mujoco.FatalError, OpenGL errors
            raise RenderError(_no_context(error)) from error
        self._corners = vehicle.layout().corner_names
        self._road = [(self.model.body(element("road", c.name)).mocapid[0], c.x, c.y)
                      for c in vehicle.layout().corners]
        self._tread = [self.model.joint(element("tread", c)).qposadr[0] for c in self._corners]
        self._joint_map = None

    def _joints(self, plant):
        """(drawing qpos address, plant qpos address) of every vehicle joint."""
        if self._joint_map is None:
            names = [plant.model.joint(j).name for j in range(plant.model.njnt)]
            self._joint_map = [(self.model.joint(n).qposadr[0], plant.model.joint(n).qposadr[0]) for n in names]
        return self._joint_map

    def draw(self, plant, qpos: np.ndarray, s: np.ndarray, road: np.ndarray) -> np.ndarray:
        """One frame: the vehicle at ``qpos`` (of ``plant.model``), corner distances ``s`` [m] and road heights
        ``road`` [m] under the corners. Returns (height, width, 3) uint8."""
        data = self.data
        data.qpos[:] = 0.0
        for dst, src in self._joints(plant):
            data.qpos[dst] = qpos[src]
        for j in range(len(self._corners)):
            mocap, x, y = self._road[j]
            data.mocap_pos[mocap] = [x - s[j], y, 0.0]
            data.qpos[self._tread[j]] = road[j]
        self._mujoco.mj_forward(self.model, data)
        self.renderer.update_scene(data, camera=self.camera)
        return self.renderer.render()

    def close(self) -> None:
        """Release the rendering context."""
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def render_frames(sim, trajectory, *, fps: float = 30.0, width: int = 640, height: int = 480,
                  camera: str = "side") -> np.ndarray:
    """Render ``trajectory`` of ``sim`` at ``fps`` frames per second.

    Parameters
    ----------
    sim : Simulator
        The simulator that produced the trajectory (its vehicle, road and speed).
    trajectory : Trajectory
        The record to draw.
    fps : float
        Frame rate [1/s].
    width, height : int
        Image size [pixels] (at most the model's offscreen buffer, 640 x 480).
    camera : str
        A camera of the model (``"side"``; the bicycle, half and full cars also have ``"chase"``).

    Returns
    -------
    numpy.ndarray
        Frames, shape (nframes, height, width, 3), uint8.
    """
    fps = positive("fps", fps, "1/s")
    plant = sim.plant
    reach = float(sim.speed.distance(trajectory.t[-1]))
    step = max(1, int(round(1.0 / (fps * sim.timestep))))
    frames = []
    names = [plant.model.joint(j).name for j in range(plant.model.njnt)]
    with RoadScene(sim.vehicle, sim.road, max(reach, 1.0), timestep=sim.timestep, width=width, height=height,
                   camera=camera) as scene:
        for k in range(0, trajectory.t.size, step):
            qpos = np.zeros(plant.model.nq)
            for name in names:
                qpos[plant.model.joint(name).qposadr[0]] = _joint_position(plant, trajectory, name, k)
            s = distances(plant.layout, sim.speed, trajectory.t[k])[0]
            frames.append(scene.draw(plant, qpos, s, trajectory.road[k]))
    return np.stack(frames)


def _joint_position(plant, trajectory, name, k) -> float:
    """Absolute joint coordinate at sample k: recorded displacement from equilibrium plus the equilibrium."""
    q_eq = plant.q_eq[plant.model.joint(name).qposadr[0]]
    if name == "heave":
        return q_eq + trajectory.body_disp[k]
    if name in ("pitch", "roll"):
        return q_eq + getattr(trajectory, name)[k]
    return q_eq + trajectory.wheel_disp[k, trajectory.corners.index(name.removeprefix("wheel").lstrip("_"))]


def _no_context(error: Exception) -> str:
    import os

    backend = os.environ.get("MUJOCO_GL")
    return (f"offscreen rendering could not create an OpenGL context (MUJOCO_GL={backend!r}: "
            f"{type(error).__name__}: {error}). Install {HEADLESS_PACKAGES}; MUJOCO_GL must be set before MuJoCo "
            "is first imported, which `import vv_mujoco` does by itself when no display is set, so import "
            "vv_mujoco before mujoco or set MUJOCO_GL=egl yourself")


def write_video(frames: np.ndarray, path, *, fps: float = 30.0) -> None:
    """Write frames (n, height, width, 3) uint8 to an mp4 with mediapy at ``fps`` [1/s].

    mediapy runs the system ``ffmpeg`` when there is one on the PATH, else the binary of the ``imageio-ffmpeg``
    wheel (set with ``mediapy.set_ffmpeg``).
    """
    try:
        import imageio_ffmpeg
        import mediapy
    except ImportError as error:
        raise ParameterError("writing video needs mediapy and imageio-ffmpeg: pip install 'vv_mujoco[video]'"
                             ) from error
    import shutil

    fps = positive("fps", fps, "1/s")
    if shutil.which("ffmpeg") is None:
        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    mediapy.write_video(str(path), frames, fps=fps)


def read_video(path) -> tuple[np.ndarray, float]:
    """Read a video back: frames (n, height, width, 3) uint8 and the frame rate [1/s], through ``imageio-ffmpeg``.

    Raises
    ------
    FileNotFoundError
        If ``path`` is not a file.
    """
    from pathlib import Path

    try:
        import imageio_ffmpeg
    except ImportError as error:
        raise ParameterError("reading video needs imageio-ffmpeg: pip install 'vv_mujoco[video]'") from error
    if not Path(path).is_file():
        raise FileNotFoundError(f"video {str(path)!r} does not exist")
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    frames = [np.frombuffer(frame, dtype=np.uint8).reshape(height, width, 3) for frame in reader]
    return np.stack(frames), float(meta["fps"])
