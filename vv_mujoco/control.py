"""Suspension controllers: passive, skyhook, groundhook, hybrid (ideal active and semi-active) and LQR.

Every controller is a callable ``controller(t, state) -> numpy.ndarray`` that returns the active suspension force
``u`` [N] per corner (+ extends the suspension: it pushes the body up and the wheel down, see
:mod:`vv_mujoco.params`). It reads only the documented attributes of the state object (a
:class:`~vv_mujoco.sim.VehicleState` in :meth:`Simulator.run <vv_mujoco.sim.Simulator.run>`, or any object with the
same attributes), so the same objects drive MuJoCo, the analytic twin and Gymnasium environments. This module never
imports MuJoCo. Gains are precomputed at construction; a call is a few small numpy operations.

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
  ``u = -(c - cs) v_r``, which makes the total exactly ``-c v_r``. :meth:`damping` returns ``c``.
* :class:`LQR` is a full-state feedback designed on the analytic twin (:class:`~vv_mujoco.linear.LinearModel`).

References: Karnopp, Crosby & Harwood (1974), ASME J. Eng. Ind. 96(2):619-626 (skyhook); Valasek et al. (1997),
VSD 27:289-303 (groundhook); Goncalves & Ahmadian (2003), Shock Vib. 10:59-69 (hybrid); Hrovat (1997), Automatica
33(10):1781-1817 (LQ suspension design); Hedrick & Butsuen (1990), Proc. IMechE D 204:21-27 (invariant points).
"""

from __future__ import annotations

import numpy as np
import scipy.integrate
import scipy.linalg

from ._checks import ParameterError, array, in_range, nonnegative, one_of, positive
from . import response
from .linear import LinearModel
from .params import element, split_element

__all__ = ["DEFAULT_LQR_WEIGHTS", "LQR", "MODES", "Groundhook", "Hybrid", "Passive", "Skyhook"]

MODES = ("active", "on_off", "continuous")
"""Modes of the hook controllers: ideal active force, semi-active on-off damper, semi-active continuous damper."""

DEFAULT_LQR_WEIGHTS = {
    "body_accel": 1.0,
    "pitch_accel": 1.0,
    "roll_accel": 1.0,
    "suspension_travel": 1e4,
    "tire_deflection": 1e5,
    "force": 1e-8,
}
"""Default :class:`LQR` cost weights (keys absent from a vehicle are skipped): body heave acceleration [1],
pitch and roll accelerations [m^2/rad^2], suspension travel and tire deflection per corner [1/s^4], active force per
corner [1/kg^2]."""


def _per_corner(name: str, arr: np.ndarray, nc: int) -> np.ndarray:
    if arr.ndim == 1 and arr.size != nc:
        raise ParameterError(f"{name} must be a scalar or have one value per corner ({nc}), got {arr.size} values")
    return np.broadcast_to(arr, (nc,)).copy()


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
            self.c_min = _per_corner("c_min", array("c_min", c_min, "N s/m", ndims=(0, 1), low=0.0), nc)
            self.c_max = _per_corner("c_max", array("c_max", c_max, "N s/m", ndims=(0, 1), low=0.0), nc)
            bad = np.flatnonzero(self.c_min > self.c_max)
            if bad.size:
                j = bad[0]
                raise ParameterError(f"c_max must be >= c_min = {self.c_min[j]:g} N s/m, got {self.c_max[j]:g} "
                                     f"(corner {j})")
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


# ================================================================================================================ LQR
class LQR:
    """Linear-quadratic regulator designed on the analytic twin, with the road as a disturbance.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The parameter object (the twin is ``LinearModel(vehicle)``).
    weights : mapping, optional
        Cost weights ``{name: w}``, w >= 0. A name is a :attr:`LinearModel.outputs <vv_mujoco.linear.LinearModel>`
        name (e.g. ``"body_accel"``, ``"pitch_accel"``, ``"suspension_travel_fl"``, ``"tire_deflection"``,
        ``"tire_force"``), or such a name without its corner suffix (applies to every corner; a per-corner name
        overrides it), or ``"force"`` / ``"force_<corner>"`` for the active force. Default
        :data:`DEFAULT_LQR_WEIGHTS`. Weights have the units that make each term [m^2/s^4].

    Notes
    -----
    **Cost.** ``J = E[ sum_i w_i y_i^2 + sum_j w_u,j u_j^2 ]``, e.g. for the quarter car
    ``J = E[z_s''^2 + w_travel (z_s - z_u)^2 + w_tire (z_u - z_r)^2 + w_u u^2]`` (Hrovat 1997).

    **Design model.** The twin ``M q'' + C q' + K q = K_r r + C_r r' + B_u u`` is written in the relative coordinates

    .. math::  \\xi = [\\,q - G r,\\; \\dot q\\,], \\qquad G = K^{-1} K_r,

    where ``G r`` is the static deflection under road heights ``r`` (a rigid lift of the whole car when every
    corner sees the same road). Then ``xi' = A xi + B u + B_w r'`` with ``A = [[0, I], [-M^-1 K, -M^-1 C]]``,
    ``B = [0; M^-1 B_u]``, ``B_w = [-G; M^-1 C_r]``: the road enters only through its rate. For ISO 8608 roads
    (waviness w = 2) the road rate is white noise, so this is the standard LQR disturbance model; the design model
    takes one independent white road rate per corner and no preview (the rear road being the delayed front road is
    not used by the gain; :meth:`expected_cost` includes the delay exactly). Augmenting the twin's state with the road
    heights ``[q, q', r]`` would be equivalent but not stabilizable (the road integrators are uncontrollable), which is
    why the road heights are folded into ``xi``. Every output is ``y = C_y xi + D_y u + E_y r + F_y r'``; the
    cost matrices are ``Q = C_y^T W C_y``, ``N = C_y^T W D_y``, ``R = D_y^T W D_y + W_u`` (the body accelerations
    feed ``u`` through, ``z_s'' = C_a xi + u/m_s``, hence the cross term), and

    .. math::

        A^T P + P A - (P B + N) R^{-1} (B^T P + N^T) + Q = 0, \\qquad K = R^{-1} (B^T P + N^T)

    (``scipy.linalg.solve_continuous_are`` with ``s=N``). ``E_y`` is non-zero only where the road cannot be
    followed rigidly (the warp of four corners on three body dofs deflects the suspensions and tires statically);
    the road heights then get the feedforward ``K_r = R^-1 (B^T P_12 + D_y^T W E_y)`` with
    ``(A - B K)^T P_12 = -(C_y - D_y K)^T W E_y`` (the zero-discount limit of the LQR augmented with the road as a
    random walk). ``F_y r'`` (a direct feed of the white road rate, e.g. the 1/8 car's acceleration or a damped
    tire's force) does not affect the gain. The control law is

    .. math::  u = -K \\xi - K_r r = -K_q q - K_v \\dot q + (K_q G - K_r) r,

    evaluated from ``state.q``, ``state.qdot`` and ``state.road``.

    Attributes
    ----------
    gain : numpy.ndarray
        K, shape (nc, 2 nq), on ``xi`` [N/m, N/rad, N s/m, N s/rad].
    road_gain : numpy.ndarray
        K_r, shape (nc, nc) [N/m] (zero unless the road warps the car statically).
    static_shape : numpy.ndarray
        G = K^-1 K_r, shape (nq, nc) [m/m, rad/m].
    A, B, Bw, Q, R, N, P : numpy.ndarray
        The design matrices and the Riccati solution.
    states : tuple of str
        Names of ``xi``: ``rel_<coordinate>`` then ``<coordinate>_rate``.
    terms : tuple of str
        The weighted cost terms (output names, then ``force_<corner>``), with :attr:`term_weights`.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> lqr = LQR(vv.presets.passenger_quarter_car(), {"body_accel": 1, "suspension_travel": 1e4,
    ...                                                "tire_deflection": 1e5, "force": 0})
    >>> lqr.gain.shape
    (1, 4)
    >>> road = vv.RoadPSD.iso8608("C")
    >>> lqr.expected_cost(road, 20.0) < lqr.expected_cost(road, 20.0, passive=True)
    True
    """

    def __init__(self, vehicle, weights=None):
        lm = LinearModel(vehicle)
        self.vehicle, self.linear = vehicle, lm
        corners = lm.layout.corner_names
        nq, nc = lm.M.shape[0], len(corners)
        self.nq, self.nc = nq, nc
        self.weights = dict(DEFAULT_LQR_WEIGHTS if weights is None else weights)
        outputs, out_w, force_w = self._expand_weights(self.weights, lm, corners)

        design = lm.road_system(outputs)
        self.design = design
        self.static_shape = lm.static_shape()
        self.A, self.B, self.Bw = design.A, design.Bu, design.Bv
        Cy, Dy, Ey = design.C, design.Du, design.Dr
        W, Wu = np.diag(out_w), np.diag(force_w)
        self.terms = tuple(outputs) + tuple(element("force", c) for c in corners)
        self.term_weights = dict(zip(self.terms, np.concatenate([out_w, force_w]).tolist()))

        self.Q = Cy.T @ W @ Cy
        self.N = Cy.T @ W @ Dy
        self.R = Dy.T @ W @ Dy + Wu
        self.R = 0.5 * (self.R + self.R.T)
        eig_r = np.linalg.eigvalsh(self.R)
        if eig_r.min() <= 1e-12 * max(eig_r.max(), 1e-300):
            raise ParameterError("weights: the control weight matrix R = D^T W D + W_u is singular; give 'force' a "
                                 "weight > 0 [1/kg^2] (needed when the weighted outputs do not feed every force "
                                 "through, e.g. four corners and three body accelerations)")
        try:
            P = scipy.linalg.solve_continuous_are(self.A, self.B, self.Q, self.R, s=self.N)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ParameterError(f"weights: no stabilizing Riccati solution for these weights ({exc})") from None
        self.P = 0.5 * (P + P.T)
        self.gain = np.linalg.solve(self.R, self.B.T @ self.P + self.N.T)
        Acl = self.A - self.B @ self.gain
        if np.linalg.eigvals(Acl).real.max() >= 0.0:
            raise ParameterError("weights: the Riccati solution does not stabilize the closed loop")
        if np.abs(Ey).max(initial=0.0) > 0.0:
            P12 = np.linalg.solve(Acl.T, -(Cy - Dy @ self.gain).T @ W @ Ey)
            self.road_gain = np.linalg.solve(self.R, self.B.T @ P12 + Dy.T @ W @ Ey)
        else:
            self.road_gain = np.zeros((nc, nc))
        self.states = tuple(f"rel_{c}" for c in lm.coordinates) + tuple(f"{c}_rate" for c in lm.coordinates)
        # the law on the measured state: u = -Kq q - Kv qdot + (Kq G - K_r) r
        Kq, Kv = self.gain[:, :nq], self.gain[:, nq:]
        self._law = np.ascontiguousarray(np.hstack([-Kq, -Kv, Kq @ self.static_shape - self.road_gain]))

    @staticmethod
    def _expand_weights(weights, lm, corners):
        names = lm.outputs
        bases = {split_element(n, corners)[0] for n in names}
        force_names = {element("force", c) for c in corners} | {"force"}
        allowed = set(names) | bases | force_names
        checked = {}
        for key, value in weights.items():
            if key not in allowed:
                if key in DEFAULT_LQR_WEIGHTS:  # a default key the vehicle lacks (e.g. roll_accel on a bicycle car)
                    continue
                raise ParameterError(f"weights key must be one of {sorted(allowed)}, got {key!r}")
            checked[key] = nonnegative(f"weights[{key!r}]", value, "(cost weight)")
        weights = checked
        outputs, out_w = [], []
        for name in names:
            base, _ = split_element(name, corners)
            w = weights.get(name, weights.get(base, 0.0))
            if w > 0.0:
                outputs.append(name)
                out_w.append(float(w))
        force_w = [float(weights.get(element("force", c), weights.get("force", 0.0))) for c in corners]
        return outputs, np.array(out_w), np.array(force_w)

    # --------------------------------------------------------------------------------------------------- control
    def design_state(self, state) -> np.ndarray:
        """``xi = [q - G r, q']`` from ``state.q``, ``state.qdot`` and ``state.road``."""
        return np.concatenate([state.q - self.static_shape @ state.road, state.qdot])

    def __call__(self, t: float, state) -> np.ndarray:
        """Active force [N] per corner: ``u = -K_q q - K_v q' + (K_q G - K_r) r``."""
        return np.dot(self._law, np.concatenate((state.q, state.qdot, state.road)))

    def closed_loop_eigenvalues(self) -> np.ndarray:
        """Eigenvalues of ``A - B K`` [rad/s], ordered by magnitude."""
        lam = np.linalg.eigvals(self.A - self.B @ self.gain)
        return lam[np.argsort(np.abs(lam))]

    def riccati_residual(self) -> float:
        """Largest entry of the Riccati residual relative to the largest entry of Q."""
        P, B, N = self.P, self.B, self.N
        res = self.A.T @ P + P @ self.A - (P @ B + N) @ np.linalg.solve(self.R, B.T @ P + N.T) + self.Q
        return float(np.abs(res).max() / np.abs(self.Q).max())

    # ------------------------------------------------------------------------------------------- expected cost
    def expected_cost(self, road, speed: float, *, passive: bool = False, tracks="identical",
                      method: str = "auto") -> float:
        """Expected cost rate ``J = E[sum_i w_i y_i^2 + sum_j w_u,j u_j^2]`` on a stationary random road.

        Parameters
        ----------
        road : RoadPSD
            Road displacement PSD ``Gd(n)`` [m^3] (ISO 8608: ``RoadPSD.iso8608("C")``).
        speed : float
            Forward speed [m/s], > 0.
        passive : bool
            False: the closed loop with this LQR. True: the passive car (u = 0) under the same cost.
        tracks : "identical", "independent", float or callable
            Right track relative to the left, as in :meth:`LinearModel.rms <vv_mujoco.linear.LinearModel.rms>`.
        method : {"auto", "lyapunov", "spectral"}
            ``"lyapunov"``: ``A_cl P + P A_cl^T + q b b^T = 0`` with the closed loop ``A_cl = A - B K`` driven by
            the white road rate of two-sided intensity ``q = 2 pi^2 n0^2 Gd(n0) v`` [m^2/s] (the one-sided
            temporal road-velocity PSD ``(2 pi f)^2 Gd(f/v)/v = 4 pi^2 n0^2 Gd(n0) v`` is flat for w = 2);
            valid for w = 2, no band limits, every corner on one undelayed road (quarter car, 1/8 car, half car on
            identical tracks). ``"spectral"``: ``integral of sum_jk H_j S_jk conj(H_k) df`` of the closed-loop
            frequency responses from the corner roads, with the exact cross-spectrum (the rear corners see the
            front road ``(x_front - x)/v`` later; band limits and any w). ``"auto"``: Lyapunov when valid.

        Returns
        -------
        float
            J [m^2/s^4].
        """
        ms = self.expected_mean_squares(road, speed, passive=passive, tracks=tracks, method=method)
        return float(sum(self.term_weights[n] * v for n, v in ms.items()))

    def expected_mean_squares(self, road, speed: float, *, passive: bool = False, tracks="identical",
                              method: str = "auto") -> dict:
        """Mean square ``E[y^2]`` of every weighted term (:attr:`terms`), in the term's unit squared.

        Same arguments as :meth:`expected_cost`, which is ``sum(term_weights[n] * E[y_n^2])``.
        """
        speed = positive("speed", speed, "m/s")
        K = np.zeros_like(self.gain) if passive else self.gain
        Kr = np.zeros_like(self.road_gain) if passive else self.road_gain
        closed = self.design.with_feedback(K, Kr, self.terms[len(self.design.outputs):])
        return response.mean_squares(closed, road, self.linear.layout, speed, tracks=tracks, method=method)

    def __repr__(self) -> str:
        return f"LQR({type(self.vehicle).__name__}, weights={self.weights})"
