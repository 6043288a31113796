"""Suspension controllers: passive, skyhook, groundhook, hybrid (ideal active and semi-active) and LQR.

Every controller is a callable ``controller(t, state) -> numpy.ndarray`` that returns the active suspension force
``u`` [N] per corner (+ extends the suspension: it pushes the body up and the wheel down, see
:mod:`vv_mujoco.params`), reading only the documented attributes of the state object (a
:class:`~vv_mujoco.sim.VehicleState`, or any object with the same attributes). Pure numpy/scipy: this package never
imports MuJoCo.

* :mod:`~vv_mujoco.control.hooks`: :class:`Passive`, :class:`Skyhook`, :class:`Groundhook` and :class:`Hybrid`,
  each ideal active or semi-active (a variable damper in ``[c_min, c_max]``, :data:`MODES`); and
  :class:`ClippedOptimal`, the semi-active damper that follows an active controller (the LQR) where it can.
* :mod:`~vv_mujoco.control.lqr`: :class:`LQR`, full-state feedback designed on the analytic twin
  (:class:`~vv_mujoco.linear.LinearModel`) with the road as a disturbance, and its expected cost on ISO 8608 roads.
* :mod:`~vv_mujoco.control.preview`: :class:`PreviewLQR`, the optimal preview controller (the LQR plus a feedforward
  of the road ahead) of a one-corner car, and its expected cost.
* :mod:`~vv_mujoco.control.tuning`: :func:`tuned_hook`, the hook gain that minimizes the LQR's cost on the twin.
* :mod:`~vv_mujoco.control.envelope`: :func:`performance_envelope`, comfort against road holding at equal travel for
  the passive car, the LQ and the preview-LQ optima.
"""

from .hooks import MODES, ClippedOptimal, Groundhook, Hybrid, Passive, Skyhook
from .envelope import performance_envelope
from .lqr import DEFAULT_LQR_WEIGHTS, LQR
from .preview import PREVIEW_POINTS, PreviewLQR
from .tuning import tuned_hook

__all__ = ["DEFAULT_LQR_WEIGHTS", "LQR", "MODES", "PREVIEW_POINTS", "ClippedOptimal", "Groundhook", "Hybrid",
           "Passive", "PreviewLQR", "Skyhook", "performance_envelope", "tuned_hook"]
