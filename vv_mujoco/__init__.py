"""vv_mujoco: the vehicle-vibration models of Jazar & Marzbani, *Vehicle Vibrations* (Springer 2024), as MuJoCo
simulations cross-validated against their analytic linear twins.

Use it as ``import vv_mujoco as vv``:

* parameters: :class:`OneEighthCar`, :class:`QuarterCar`, :class:`Corner`, :class:`BicycleCar`, :class:`HalfCar`,
  :class:`FullCar`, documented parameter sets in :mod:`vv_mujoco.presets`, and the bounds every vehicle is checked
  against at construction, with their reasons, in :mod:`vv_mujoco.bounds`;
* the analytic twin :class:`LinearModel` (M, C, K, state space, modes, FRFs, RMS responses to ISO 8608 roads) and the
  one-DOF closed forms in :mod:`vv_mujoco.sdof` (:func:`step_metrics`, :func:`free_response`, ...);
* nonlinear suspension elements in :mod:`vv_mujoco.elements` (:class:`BumpStops`, :class:`Damper`,
  :class:`SemiActiveDamper`, :class:`MRDamper`);
* roads in :mod:`vv_mujoco.roads` (:class:`RoadPSD`, :class:`Profile`, events);
* ride metrics (ISO 2631-1 weightings, a_w, VDV, ...) in :mod:`vv_mujoco.metrics` and controllers (passive,
  skyhook, groundhook, hybrid, clipped-optimal semi-active, LQR, preview LQR) and the performance envelope in
  :mod:`vv_mujoco.control`; the random-road response of a linear system, shared by :meth:`LinearModel.rms` and
  the LQR's expected cost, in :mod:`vv_mujoco.response`;
* the MuJoCo side: :func:`build_model` and :class:`Simulator` (runs, batched rollouts, MuJoCo's own eigenvalues),
  and tire-road separation maps in :mod:`vv_mujoco.separation`;
* parameter studies (grids and Monte Carlo over roads, speeds and controllers; threads or Ray; resumable Parquet
  results) in :mod:`vv_mujoco.sweep`;
* the book's analysis and design tools (RMS and bump optimization, invariant frequencies, vibration absorber, flat
  ride, springs and dampers) in :mod:`vv_mujoco.design`, and generic n-DOF systems in :mod:`vv_mujoco.mdof`;
* every figure (matplotlib, the ``plot`` extra) in :mod:`vv_mujoco.plots`.

The analytic modules (params, variants, bounds, elements, linear, response, sdof, mdof, roads, metrics, control,
design) never import MuJoCo; ``import vv_mujoco`` loads MuJoCo lazily, on first use of :func:`build_model` or
:class:`Simulator`.
Units are SI; the sign convention and the corner names are written once in :mod:`vv_mujoco.params`.
Without a display, importing the package picks a headless OpenGL backend for MuJoCo's renderer (EGL, else
OSMesa; :mod:`vv_mujoco._gl`), so it should be imported before MuJoCo.
"""

from ._gl import choose_backend as _choose_backend

_choose_backend()  # before anything imports MuJoCo, which reads MUJOCO_GL once

from . import bounds, control, design, elements, mdof, metrics, presets, roads, sdof
from ._checks import ParameterError
from .elements import BumpStops, Damper, MRDamper, SemiActiveDamper
from .linear import LinearModel, Mode, StateSpace
from .params import BicycleCar, Corner, FullCar, HalfCar, OneEighthCar, QuarterCar
from .roads import Profile, RoadPSD
from .sdof import free_response, step_metrics, step_response, transmissibility

__version__ = "0.1.0"

_LAZY = {"build_model": "mjcf", "Simulator": "sim", "Trajectory": "sim", "SimulationError": "sim",
         "VehicleState": "sim", "render": None, "separation": None, "sweep": None}

__all__ = ["OneEighthCar", "QuarterCar", "Corner", "BicycleCar", "HalfCar", "FullCar", "LinearModel", "Mode",
           "StateSpace", "RoadPSD", "Profile", "ParameterError", "free_response", "step_metrics", "step_response",
           "transmissibility", "bounds", "presets", "roads", "sdof", "design", "mdof", "control", "elements", "metrics",
           "BumpStops", "Damper", "SemiActiveDamper", "MRDamper", *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        if _LAZY[name] is None:  # a submodule that imports MuJoCo
            return importlib.import_module(f".{name}", __name__)
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# Gymnasium environments (the "rl" extra): register one id per spec file of envs/ ("vv_mujoco/QuarterCarActive-v0",
# ...) with string entry points, so MuJoCo is still imported lazily; vv.make_env(path) makes one from a user's spec.
try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # without gymnasium there is nothing to register
    pass
else:
    from .envs import register_envs as _register_envs

    _register_envs()
    _LAZY.update(make_env="envs", make_vec="envs")
    __all__ += ["make_env", "make_vec"]
