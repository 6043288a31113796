"""Hook controllers: passive, skyhook, groundhook and hybrid, each ideal active or semi-active; and the
clipped-optimal semi-active damper that follows any active controller's force where a damper can.

Every controller is a callable ``controller(t, state) -> numpy.ndarray`` that returns the active suspension force
``u`` [N] per corner (+ extends the suspension: it pushes the body up and the wheel down, see
:mod:`vv_mujoco.params`). It reads only the documented attributes of the state object (a
:class:`~vv_mujoco.sim.VehicleState` in :meth:`Simulator.run <vv_mujoco.sim.Simulator.run>`, or any object with the
same attributes), so the same objects drive MuJoCo, the analytic twin and Gymnasium environments. Gains are
precomputed at construction; a call is a few small numpy operations.

Conventions (per corner, SI):

* ``v_b`` body-corner velocity, ``v_w`` wheel velocity, ``v_r = v_b - v_w`` suspension travel rate (+ extension);
  for the 1/8 car the "wheel" is the road (``v_w`` is the road rate).
* **Ideal (active) hooks** add a force to the car, whose passive damper ``cs`` stays in place:
  skyhook ``u = -c_sky v_b`` (a damper from the body to the sky), groundhook ``u = +c_gnd v_w`` (a damper from the
  wheel to the ground: the force on the wheel is ``-u = -c_gnd v_w``), hybrid
  ``u = -G (alpha v_b - (1 - alpha) v_w)``.
* **Semi-active hooks** are a variable damper of coefficient ``c(t)`` in ``[c_min, c_max]`` that *replaces* the
  passive damper ``cs``: the damper force on the body is ``-c v_r`` (dissipative, ``F v_r <= 0``, since
  ``c >= c_min >= 0``). Since the model's passive damper already gives ``-cs v_r``, the returned active force is
  ``u = -(c - cs) v_r``, which makes the total exactly ``-c v_r``. :meth:`Hybrid.damping` returns ``c``.

References: Karnopp, Crosby & Harwood (1974), ASME J. Eng. Ind. 96(2):619-626 (skyhook); Valasek et al. (1997),
VSD 27:289-303 (groundhook); Goncalves & Ahmadian (2003), Shock Vib. 10:59-69 (hybrid); Tseng & Hrovat (2015),
VSD 53(7):1034-1062 (clipped-optimal semi-active control against the active optimum); Jazar & Marzbani (2024),
eqs. 3.4-3.6 (groundhook) and section 3.3.3 (semi-active suspension control).
"""

from __future__ import annotations

import numpy as np

from .._checks import ParameterError, array, in_range, one_of
from ..linear import LinearModel

__all__ = ["MODES", "ClippedOptimal", "Groundhook", "Hybrid", "Passive", "Skyhook"]

MODES = ("active", "on_off", "continuous")
"""Modes of the hook controllers: ideal active force, semi-active on-off damper, semi-active continuous damper."""

def _per_corner(name: str, arr: np.ndarray, nc: int) -> np.ndarray:
    if arr.ndim == 1 and arr.size != nc:
        raise ParameterError(f"{name} must be a scalar or have one value per corner ({nc}), got {arr.size} values")
    return np.broadcast_to(arr, (nc,)).copy()


def _damper_range(c_min, c_max, nc: int) -> tuple[np.ndarray, np.ndarray]:
    """A semi-active damper's range ``0 <= c_min <= c_max`` [N s/m], one value per corner each."""
    low = _per_corner("c_min", array("c_min", c_min, "N s/m", ndims=(0, 1), low=0.0), nc)
    high = _per_corner("c_max", array("c_max", c_max, "N s/m", ndims=(0, 1), low=0.0), nc)
    bad = np.flatnonzero(low > high)
    if bad.size:
        j = bad[0]
        raise ParameterError(f"c_max must be >= c_min = {low[j]:g} N s/m, got {high[j]:g} (corner {j})")
    return low, high


class _Kinematics:
    """Linear map from the twin's ``qdot`` (and the road rate) to ``[v_b, v_w, v_r]`` per corner."""

    def __init__(self, vehicle):
        lm = LinearModel(vehicle)
        corners = lm.layout.corners
        self.nc = len(corners)
        wheel = np.array([c.has_wheel for c in corners])
        # LinearModel: P[:, j] is the point on corner j's road element (the wheel, or the body for the 1/8 car);
        # Bu[:, j] is the travel vector (body point - wheel) for a wheel corner, the body point otherwise.
        body = np.where(wheel[None, :], lm.Bu + lm.P, lm.P).T
        wheel_map = np.where(wheel[None, :], lm.P, 0.0).T
        self.velocity = np.ascontiguousarray(np.vstack([body, wheel_map, body - wheel_map]))  # (3 nc, nq)
        # v_w and v_r of a corner without a wheel (1/8 car) take the road rate: v_w = r', v_r = v_b - r'
        no_wheel = (~wheel).astype(float)
        self.road_rate = np.concatenate([np.zeros(self.nc), no_wheel, -no_wheel])
        self.needs_road_rate = bool((~wheel).any())
        self.cs = np.array([c.cs if c.has_wheel else c.ct for c in corners], dtype=float)


def _state_velocities(kin: _Kinematics | None, state) -> list:
    """``[v_b..., v_w..., v_r...]`` per corner as floats: a linear map of ``state.qdot`` when the vehicle is known,
    else the state's own ``wheel_vel`` and ``travel_rate``."""
    if kin is None:
        vw = state.wheel_vel.tolist()
        vr = state.travel_rate.tolist()
        return [w + r for w, r in zip(vw, vr)] + vw + vr
    v = np.dot(kin.velocity, state.qdot)
    if kin.needs_road_rate:
        v += kin.road_rate * np.tile(state.road_rate, 3)
    return v.tolist()


class Passive:
    """The passive car: zero active force on every corner.

    Examples
    --------
    >>> import numpy as np
    >>> class State: road = np.zeros(4)
    >>> Passive()(0.0, State())
    array([0., 0., 0., 0.])
    """

    def __call__(self, t: float, state) -> np.ndarray:
        """Zero force [N] per corner (the length of ``state.road``)."""
        return np.zeros(len(state.road))

    def __repr__(self) -> str:
        return "Passive()"


class Hybrid:
    """Hybrid skyhook-groundhook control (Goncalves & Ahmadian 2003), ideal active or semi-active.

    Parameters
    ----------
    alpha : float
        Skyhook share in [0, 1]: 1 is pure skyhook, 0 pure groundhook.
    gain : float or array_like
        Hook damping G [N s/m], >= 0, scalar or one per corner.
    mode : {"active", "on_off", "continuous"}
        ``"active"``: the ideal active force ``u = -G (alpha v_b - (1 - alpha) v_w)`` added to the passive car.
        ``"on_off"`` and ``"continuous"``: a semi-active damper (see Notes).
    vehicle : parameter object, optional
        Required for the semi-active modes (the passive damper ``cs`` per corner that the variable damper
        replaces). When given, the corner velocities are computed from ``state.qdot`` by the twin's kinematics
        (exact for the quarter and 1/8 car, first order in the body angles otherwise), which is cheaper than the
        state's own ``body_corner_vel``, ``wheel_vel`` and ``travel_rate``; without it those are read.
    c_min, c_max : float or array_like, optional
        Damping range of the semi-active damper [N s/m], ``0 <= c_min <= c_max``; required for the semi-active
        modes, not allowed in active mode.

    Notes
    -----
    With the switching functions

    .. math::

        \\sigma_{sky} = v_b \\; [v_b v_r \\ge 0], \\qquad \\sigma_{gnd} = -v_w \\; [-v_w v_r \\ge 0],
        \\qquad F = G (\\alpha \\sigma_{sky} + (1 - \\alpha) \\sigma_{gnd}),

    the desired damping is ``c_d = F / v_r >= 0`` (0 where ``v_r = 0``) and ``"continuous"`` commands
    ``c = clip(c_d, c_min, c_max)``. ``"on_off"`` commands ``c_max`` where the ideal hybrid force opposes the travel
    rate, ``G (alpha v_b - (1 - alpha) v_w) v_r > 0``, and ``c_min`` elsewhere: Karnopp's ``v_b v_r > 0`` for
    alpha = 1, ``-v_w v_r > 0`` for alpha = 0. (Switching on ``c_d > 0`` instead would be degenerate for
    0 < alpha < 1: since ``v_r = v_b - v_w``, one of the two conditions always holds, so the damper would stay at
    ``c_max``.) The damper force on the body is ``-c v_r`` and the returned active force ``u = -(c - cs) v_r``.
    In the on-off mode G only matters through its sign (G = 0 always commands ``c_min``).

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> car = vv.presets.passenger_quarter_car()
    >>> ctrl = Hybrid(0.5, 3000.0, mode="continuous", vehicle=car, c_min=300.0, c_max=4000.0)
    >>> ctrl.semi_active
    True
    """

    def __init__(self, alpha: float, gain, *, mode: str = "active", vehicle=None, c_min=None, c_max=None):
        alpha = in_range("alpha", alpha, 0.0, 1.0, "(dimensionless)")
        self._setup(alpha, gain, "gain", mode, vehicle, c_min, c_max)

    def _setup(self, alpha, gain, gain_name, mode, vehicle, c_min, c_max):
        self.mode = one_of("mode", mode, MODES)
        self.alpha = alpha
        gain = array(gain_name, gain, "N s/m", ndims=(0, 1), low=0.0)
        self._kin = _Kinematics(vehicle) if vehicle is not None else None
        nc = self._kin.nc if self._kin is not None else (gain.size if gain.ndim == 1 else None)
        if nc is not None:
            gain = _per_corner(gain_name, gain, nc)
        self.gain = gain
        self.semi_active = self.mode != "active"
        self._continuous = self.mode == "continuous"
        self._nc = None
        if not self.semi_active:
            if c_min is not None or c_max is not None:
                raise ParameterError("c_min and c_max apply to the semi-active modes ('on_off', 'continuous') only; "
                                     f"mode is {self.mode!r}")
            self.c_min = self.c_max = self.cs = None
        else:
            if vehicle is None:
                raise ParameterError(f"vehicle must be given for the semi-active mode {self.mode!r} (the passive "
                                     "damper cs per corner that the variable damper replaces)")
            if c_min is None or c_max is None:
                raise ParameterError(f"c_min and c_max [N s/m] must be given for the semi-active mode {self.mode!r}")
            self.c_min, self.c_max = _damper_range(c_min, c_max, nc)
            self.cs = self._kin.cs.copy()
        if nc is not None:
            self._bind(nc)

    def _bind(self, nc: int) -> None:
        """Per-corner constants as Python floats (a call is then a short loop of float arithmetic)."""
        gain = np.broadcast_to(self.gain, (nc,))
        self._nc = nc
        self._corners = range(nc)
        self._sky = (self.alpha * gain).tolist()
        self._gnd = ((1.0 - self.alpha) * gain).tolist()
        if self.semi_active:
            self._cmin, self._cmax, self._cs = self.c_min.tolist(), self.c_max.tolist(), self.cs.tolist()

    def velocity_gain(self) -> np.ndarray:
        """The ideal active law as linear feedback on the twin's rates, ``u = -K_v qdot``, with
        ``K_v = diag(alpha G) V_b - diag((1 - alpha) G) V_w`` (nc, nq) [N s/m, N s/rad], ``V_b`` and ``V_w`` the
        maps from ``qdot`` to the body-corner and wheel velocities (active mode, built with a vehicle with wheels)."""
        if self.semi_active or self._kin is None or self._kin.needs_road_rate:
            raise ParameterError("velocity_gain() needs the active mode and a vehicle with wheels (vehicle=...)")
        nc = self._kin.nc
        sky, gnd = self.alpha * self.gain, (1.0 - self.alpha) * self.gain
        return sky[:, None] * self._kin.velocity[:nc] - gnd[:, None] * self._kin.velocity[nc:2 * nc]

    # ------------------------------------------------------------------------------------------------ control law
    def _velocities(self, state) -> list:
        v = _state_velocities(self._kin, state)
        nc = len(v) // 3
        if nc != self._nc:
            if self._nc is not None:
                raise ParameterError(f"state has {nc} corners, the controller was built for {self._nc}")
            self._bind(nc)
        return v

    def _damping(self, v) -> list:
        """Commanded damping per corner from ``v = [v_b..., v_w..., v_r...]``."""
        nc = self._nc
        out = []
        for j in self._corners:
            vb, vw, vr = v[j], v[nc + j], v[2 * nc + j]
            sky, gnd = self._sky[j], self._gnd[j]
            if not self._continuous:  # on the sign of the blended ideal force against the travel rate
                out.append(self._cmax[j] if (sky * vb - gnd * vw) * vr > 0.0 else self._cmin[j])
                continue
            num = 0.0
            if vb * vr >= 0.0:
                num += sky * vb
            if vw * vr <= 0.0:
                num -= gnd * vw
            cd = num / vr if vr != 0.0 else 0.0  # >= 0 by the switching conditions
            out.append(min(max(cd, self._cmin[j]), self._cmax[j]))
        return out

    def damping(self, t: float, state) -> np.ndarray:
        """Commanded damping ``c`` [N s/m] per corner, in ``[c_min, c_max]`` (semi-active modes only)."""
        if not self.semi_active:
            raise ParameterError(f"damping() is defined for the semi-active modes only; mode is {self.mode!r}")
        return np.array(self._damping(self._velocities(state)))

    def __call__(self, t: float, state) -> np.ndarray:
        """Active force [N] per corner: the ideal hook force, or ``-(c - cs) v_r`` in the semi-active modes."""
        v = self._velocities(state)
        nc = self._nc
        if self.semi_active:
            c = self._damping(v)
            return np.array([(self._cs[j] - c[j]) * v[2 * nc + j] for j in self._corners])
        return np.array([self._gnd[j] * v[nc + j] - self._sky[j] * v[j] for j in self._corners])

    def __repr__(self) -> str:
        return f"{type(self).__name__}(alpha={self.alpha}, gain={self.gain}, mode={self.mode!r})"


class Skyhook(Hybrid):
    """Skyhook control (Karnopp, Crosby & Harwood 1974): a damper from the body to an inertial reference.

    Parameters
    ----------
    c_sky : float or array_like
        Skyhook damping [N s/m], >= 0, scalar or one per corner.
    mode : {"active", "on_off", "continuous"}
        ``"active"``: the ideal force ``u = -c_sky v_b`` on top of the passive damper. ``"on_off"``:
        ``c = c_max if v_b v_r > 0 else c_min``. ``"continuous"`` (clipped): ``c = clip(c_sky v_b / v_r, c_min,
        c_max)`` where ``v_b v_r > 0``, else ``c_min``. See :class:`Hybrid` (alpha = 1) for the semi-active
        conventions: the variable damper replaces ``cs`` and the returned force is ``u = -(c - cs) v_r``.
    vehicle, c_min, c_max
        As in :class:`Hybrid`.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.03, 1.0, start=1.0), 10.0)
    >>> traj = sim.run(1.0, controller=Skyhook(2500.0))
    """

    def __init__(self, c_sky, *, mode: str = "active", vehicle=None, c_min=None, c_max=None):
        self._setup(1.0, c_sky, "c_sky", mode, vehicle, c_min, c_max)

    @property
    def c_sky(self):
        """Skyhook damping [N s/m]."""
        return self.gain

    def __repr__(self) -> str:
        return f"Skyhook(c_sky={self.gain}, mode={self.mode!r})"


class Groundhook(Hybrid):
    """Groundhook control (Valasek et al. 1997): a damper from the wheel to the ground.

    Parameters
    ----------
    c_gnd : float or array_like
        Groundhook damping [N s/m], >= 0, scalar or one per corner.
    mode : {"active", "on_off", "continuous"}
        ``"active"``: the ideal force on the wheel ``-c_gnd v_w``, i.e. ``u = +c_gnd v_w``. ``"on_off"``:
        ``c = c_max if -v_w v_r > 0 else c_min``. ``"continuous"``: ``c = clip(-c_gnd v_w / v_r, c_min, c_max)``
        where ``-v_w v_r > 0``, else ``c_min``. See :class:`Hybrid` (alpha = 0).
    vehicle, c_min, c_max
        As in :class:`Hybrid`.
    """

    def __init__(self, c_gnd, *, mode: str = "active", vehicle=None, c_min=None, c_max=None):
        self._setup(0.0, c_gnd, "c_gnd", mode, vehicle, c_min, c_max)

    @property
    def c_gnd(self):
        """Groundhook damping [N s/m]."""
        return self.gain

    def __repr__(self) -> str:
        return f"Groundhook(c_gnd={self.gain}, mode={self.mode!r})"


class ClippedOptimal:
    """Clipped-optimal semi-active control: a variable damper that gives an active controller's force wherever a
    damper can, and the damper force nearest to it elsewhere (Tseng & Hrovat 2015, VSD 53(7):1034-1062, who place it
    between the passive car and the active optimum it clips).

    Parameters
    ----------
    controller : callable
        The active target ``controller(t, state) -> u*`` [N] per corner, added to the passive car (e.g.
        :class:`~vv_mujoco.control.LQR`).
    vehicle : parameter object
        The car (the passive damper ``cs`` per corner that the variable damper replaces, and the kinematics of the
        travel rate, as for :class:`Hybrid`).
    c_min, c_max : float or array_like
        Damping range [N s/m], ``0 <= c_min <= c_max``, scalar or one per corner.

    Notes
    -----
    The target asks for the suspension force ``f* = u* - c_s v_r`` on the body (its force on top of the passive
    damper's ``-c_s v_r``). A damper of coefficient ``c`` gives ``-c v_r``, and the controller commands

    .. math::  c = \\operatorname{clip}(-f^* / v_r,\\; c_{min},\\; c_{max}) \\quad (c_{min} \\text{ where } v_r = 0),

    which is ``f*`` exactly where ``f*`` is dissipative (``f* v_r <= 0``) and inside the range, and otherwise the
    damper force of the range closest to ``f*``. It returns the active force ``u = -(c - c_s) v_r``, so the total is
    ``-c v_r``; :meth:`damping` returns ``c``.
    """

    semi_active = True

    def __init__(self, controller, vehicle, c_min, c_max):
        if not callable(controller):
            raise ParameterError(f"controller must be callable controller(t, state) -> forces [N], got "
                                 f"{type(controller).__name__}")
        self.controller = controller
        self._kin = _Kinematics(vehicle)
        self.c_min, self.c_max = _damper_range(c_min, c_max, self._kin.nc)
        self.cs = self._kin.cs.copy()

    def _command(self, t: float, state) -> tuple[np.ndarray, np.ndarray]:
        """``(c, v_r)`` per corner."""
        nc = self._kin.nc
        vr = np.array(_state_velocities(self._kin, state)[2 * nc:])
        target = np.asarray(self.controller(t, state), dtype=float) - self.cs * vr
        moving = vr != 0.0
        wanted = np.divide(-target, vr, out=np.zeros(nc), where=moving)
        return np.clip(np.where(moving, wanted, self.c_min), self.c_min, self.c_max), vr

    def damping(self, t: float, state) -> np.ndarray:
        """Commanded damping ``c`` [N s/m] per corner, in ``[c_min, c_max]``."""
        return self._command(t, state)[0]

    def __call__(self, t: float, state) -> np.ndarray:
        """Active force [N] per corner, ``-(c - cs) v_r``."""
        c, vr = self._command(t, state)
        return (self.cs - c) * vr

    def __repr__(self) -> str:
        return f"ClippedOptimal({self.controller!r}, c_min={self.c_min}, c_max={self.c_max})"
