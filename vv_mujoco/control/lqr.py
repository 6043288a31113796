"""The linear-quadratic regulator designed on the analytic twin, with the road as a disturbance, and its expected
cost on ISO 8608 random roads.

The controller is a callable ``controller(t, state) -> numpy.ndarray`` of active suspension forces [N] per corner,
like the hooks of :mod:`vv_mujoco.control.hooks`.

References: Hrovat (1997), "Survey of advanced suspension developments and related optimal control applications",
Automatica 33(10):1781-1817 (LQ suspension design); Tseng & Hrovat (2015), Vehicle System Dynamics 53(7):1034-1062;
Jazar & Marzbani (2024), section 3.3.3 (LQR among the suspension control strategies); Hedrick & Butsuen (1990),
Proc. IMechE D 204:21-27 (invariant points).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.linalg

from .. import response
from .._checks import ParameterError, array, nonnegative, positive, shown
from ..linear import LinearModel
from ..params import element, split_element

__all__ = ["DEFAULT_LQR_WEIGHTS", "LQR", "RICCATI_TOLERANCE"]

RICCATI_TOLERANCE = 1e-8
"""Largest Riccati residual of an accepted design, relative to the largest of the equation's terms [-] (the presets
solve to 1e-15 to 1e-12)."""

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
        if weights is not None and not isinstance(weights, Mapping):
            raise ParameterError(f"weights must be a mapping {{name: weight >= 0}} (e.g. {{'body_accel': 1.0}}), got "
                                 f"{shown(weights)}")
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
        if not (np.all(np.isfinite(self.P)) and np.all(np.isfinite(self.gain))):
            raise ParameterError("weights: no finite Riccati solution for these weights (their magnitudes are too far "
                                 "apart for float64)")
        if self._relative_residual() > RICCATI_TOLERANCE:
            raise ParameterError(f"weights: the Riccati solution is inaccurate in float64 (relative residual "
                                 f"{self._relative_residual():.2g} > {RICCATI_TOLERANCE:g}); bring the weights closer "
                                 "together")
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

    def _relative_residual(self) -> float:
        """The Riccati residual over the largest of its terms ``A^T P``, ``Q`` and ``K^T R K``."""
        P, B, N = self.P, self.B, self.N
        coupling = (P @ B + N) @ np.linalg.solve(self.R, B.T @ P + N.T)
        res = self.A.T @ P + P @ self.A - coupling + self.Q
        scale = max(np.abs(self.A.T @ P).max(), np.abs(self.Q).max(), np.abs(coupling).max(), 1e-300)
        return float(np.abs(res).max() / scale)

    def riccati_residual(self) -> float:
        """Largest entry of the Riccati residual relative to the largest entry of Q."""
        P, B, N = self.P, self.B, self.N
        res = self.A.T @ P + P @ self.A - (P @ B + N) @ np.linalg.solve(self.R, B.T @ P + N.T) + self.Q
        return float(np.abs(res).max() / np.abs(self.Q).max())

    # ------------------------------------------------------------------------------------------- expected cost
    def expected_cost(self, road, speed: float, *, passive: bool = False, gain=None, tracks="identical",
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
        gain : array_like, optional
            Another linear state feedback ``u = -gain xi`` (nc, 2 nq) on :attr:`states` to evaluate under this cost
            instead (e.g. a hook's ``[0, K_v]``, :meth:`Hybrid.velocity_gain <vv_mujoco.control.Hybrid.velocity_gain>`).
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
        ms = self.expected_mean_squares(road, speed, passive=passive, gain=gain, tracks=tracks, method=method)
        return float(sum(self.term_weights[n] * v for n, v in ms.items()))

    def expected_mean_squares(self, road, speed: float, *, passive: bool = False, gain=None, tracks="identical",
                              method: str = "auto") -> dict:
        """Mean square ``E[y^2]`` of every weighted term (:attr:`terms`), in the term's unit squared.

        Same arguments as :meth:`expected_cost`, which is ``sum(term_weights[n] * E[y_n^2])``.
        """
        speed = positive("speed", speed, "m/s")
        K, Kr = (np.zeros_like(self.gain), np.zeros_like(self.road_gain)) if passive else (self.gain, self.road_gain)
        if gain is not None:
            if passive:
                raise ParameterError("give either passive=True or a gain, not both")
            K = array("gain", gain, "[N/m, N/rad, N s/m, N s/rad]", ndims=(2,))
            if K.shape != self.gain.shape:
                raise ParameterError(f"gain must have shape {self.gain.shape} (forces x the states {self.states}), "
                                     f"got shape {K.shape}")
            Kr = np.zeros_like(self.road_gain)
        closed = self.design.with_feedback(K, Kr, self.terms[len(self.design.outputs):])
        return response.mean_squares(closed, road, self.linear.layout, speed, tracks=tracks, method=method)

    def __repr__(self) -> str:
        return f"LQR({type(self.vehicle).__name__}, weights={self.weights})"
