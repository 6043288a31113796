r"""Random response to the road: mean squares of the outputs of a linear system on a stationary random road.

One engine serves the analytic twin (:meth:`LinearModel.rms <vv_mujoco.linear.LinearModel.rms>`) and the LQR
(:meth:`LQR.expected_cost <vv_mujoco.control.LQR.expected_cost>`). The system is driven by the road heights ``r``
under its corners [m] and their rates ``r'`` [m/s], and optionally by active forces ``u`` [N]:

.. math::

    \dot x = A x + B_u u + B_r r + B_v \dot r, \qquad y = C x + D_u u + D_r r + D_v \dot r.

The twin writes it in the relative coordinates ``x = [q - G r, q']`` with ``G = K^-1 K_r`` (the static shape under
the road), where a rigid lift of the whole car is no motion at all and the road enters through its rate only
(:meth:`LinearModel.road_system <vv_mujoco.linear.LinearModel.road_system>`). Two evaluators of ``E[y^2]``:

* **spectral**: ``integral of sum_jk H_j(f) S_jk(f) conj(H_k(f)) df`` with the frequency responses ``H_j`` from the
  road at corner j and the one-sided cross-spectrum of the corner inputs ``S_jk = G(f) rho_jk exp(-i 2 pi f
  (tau_j - tau_k))``, ``G(f) = Gd(f/v) / v`` (:func:`input_cross_spectrum`), by Simpson's rule in ``ln f`` on
  24001 points, with power-law tails beyond an unbounded end. Any waviness, band limits, wheelbase delays and track
  coherence.
* **lyapunov**: for waviness ``w = 2`` the road rate is white, of two-sided intensity ``q = 2 pi^2 n0^2 Gd(n0) v``
  [m^2/s] (its one-sided temporal PSD ``(2 pi f)^2 Gd(f/v) / v = 4 pi^2 n0^2 Gd(n0) v`` is flat), so
  ``A P + P A^T + q b b^T = 0`` with ``b = B_v 1`` gives ``E[y^2] = C P C^T``. Valid for no band limits and every
  corner on one undelayed road (:func:`lyapunov_valid`).

References: ISO 8608:2016 (the fitted displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w``, n0 = 0.1 cycle/m, w = 2,
whose slope PSD ``(2 pi n)^2 Gd(n)`` is then flat); Hrovat (1997), Automatica 33(10):1781-1817 (the road velocity as
white noise driving a linear suspension model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.integrate
import scipy.linalg

from ._checks import ParameterError, one_of
from .roads import check_psd, track_ratio

__all__ = ["RoadSystem", "delays", "input_cross_spectrum", "lyapunov_valid", "mean_squares", "METHODS", "ZETA_FLOOR",
           "LYAPUNOV_CONDITION", "lyapunov_condition"]

METHODS = ("auto", "spectral", "lyapunov")
"""The evaluators of :func:`mean_squares`: ``"auto"`` is Lyapunov when :func:`lyapunov_valid` and the equation's
condition is at most :data:`LYAPUNOV_CONDITION`, else spectral."""

_POINTS = 24001  # log-spaced frequencies of the spectral integral
_DECADES = 1e4  # an unbounded band reaches this factor below the slowest and above the fastest mode
ZETA_FLOOR = 1e-9
"""Smallest modal damping ratio of a system whose mean squares :func:`mean_squares` evaluates [-]. A resonance of
damping ratio zeta has a mean square of order ``1 / zeta`` that float64 carries with a relative rounding error of
about ``eps / zeta`` (2e-7 at this floor, ``eps = 2.2e-16``); below it, and for an undamped mode, the variance is
reported as unbounded instead of returned."""
LYAPUNOV_CONDITION = 1e8
"""Largest condition ``||A|| / min |Re(lambda)|`` of the Lyapunov equation for which :func:`mean_squares` solves it
[-]. Its solution carries a relative rounding error of about ``eps`` times this condition (2e-8 here); a lightly
damped slow mode next to a fast one exceeds it (a 1.4 t wheel under a 7 kg body: 6.7e12, and 2.6e-4 error), and
``method="auto"`` then integrates the spectrum instead, which stays accurate to about ``eps / zeta``."""
_LOCAL_STEP = 0.05  # step of the asinh-spaced grid around a lightly damped resonance: 0.05 of its half-width there
_LOCAL_REACH = 20.0  # the local grid reaches this many base-grid steps to either side of the resonance


@dataclass(frozen=True)
class RoadSystem:
    """``x' = A x + B_u u + B_r r + B_v r'``, ``y = C x + D_u u + D_r r + D_v r'`` with named outputs.

    Shapes: ``A`` (nx, nx), ``B_u`` (nx, nu), ``B_r`` and ``B_v`` (nx, nc), ``C`` (ny, nx), ``D_u`` (ny, nu),
    ``D_r`` and ``D_v`` (ny, nc), for ``nc`` road inputs (one per corner) and ``nu`` active forces (possibly none).
    """

    A: np.ndarray
    Bu: np.ndarray
    Br: np.ndarray
    Bv: np.ndarray
    C: np.ndarray
    Du: np.ndarray
    Dr: np.ndarray
    Dv: np.ndarray
    outputs: tuple[str, ...]

    def with_feedback(self, K: np.ndarray, Kr: np.ndarray, names) -> "RoadSystem":
        """The closed loop under ``u = -K x - K_r r``, with the forces ``u`` appended as outputs called ``names``.

        ``A - B_u K``, ``B_r - B_u K_r``, ``C - D_u K``, ``D_r - D_u K_r``; the result has no force input.
        """
        nx, nc = self.A.shape[0], self.Br.shape[1]
        none = np.zeros((nx, 0))
        C = np.vstack([self.C - self.Du @ K, -K])
        Dr = np.vstack([self.Dr - self.Du @ Kr, -Kr])
        Dv = np.vstack([self.Dv, np.zeros((K.shape[0], nc))])
        return RoadSystem(self.A - self.Bu @ K, none, self.Br - self.Bu @ Kr, self.Bv, C, np.zeros((C.shape[0], 0)),
                          Dr, Dv, tuple(self.outputs) + tuple(names))

    def frequency_response(self, freqs_hz) -> np.ndarray:
        """Complex response of every output per unit road height at each corner, shape (nf, ny, nc).

        ``H(s) = C (s I - A)^-1 (B_r + s B_v) + D_r + s D_v`` at ``s = i 2 pi f`` (no force input: close the loop
        first with :meth:`with_feedback`).
        """
        s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)[:, None, None]
        X = np.linalg.solve(s * np.eye(self.A.shape[0])[None] - self.A[None], self.Br[None] + s * self.Bv[None])
        return np.einsum("yx,fxc->fyc", self.C, X) + self.Dr[None] + s * self.Dv[None]

    def modal_frequencies(self) -> np.ndarray:
        """``|eig(A)| / 2 pi`` [Hz] of the non-zero eigenvalues."""
        lam = np.abs(np.linalg.eigvals(self.A)) / (2 * np.pi)
        return lam[lam > 0]


def delays(layout, speed: float) -> np.ndarray:
    """Time [s] after which each corner of ``layout`` meets the road the front corners see at t = 0:
    ``(x_front - x) / v`` at speed ``v`` [m/s]."""
    return np.array(layout.setbacks) / speed


def lyapunov_valid(road, layout, speed: float, tracks) -> bool:
    """Whether the Lyapunov evaluator applies: waviness w = 2, no band limits, and every corner of ``layout`` on one
    undelayed road (one track, or identical tracks, and no wheelbase)."""
    if callable(tracks):
        identical = False  # a coherence function is below 1 at some frequency
    else:
        rho = track_ratio(tracks, np.ones(1))
        identical = rho is None or bool(np.all(rho == 1.0))
    one_track = len(set(layout.tracks)) == 1 or identical
    undelayed = np.ptp(delays(layout, speed)) == 0
    return road.w == 2.0 and road.n_min is None and road.n_max is None and one_track and undelayed


def input_cross_spectrum(road, layout, speed: float, tracks, freqs_hz) -> np.ndarray:
    """One-sided cross-spectral matrix of the road heights under the corners [m^2/Hz], shape (nf, nc, nc).

    ``S_jk(f) = G(f) rho_jk(f/v) exp(-i 2 pi f (tau_j - tau_k))`` with the temporal PSD ``G(f) = Gd(f/v) / v``,
    ``rho_jk`` 1 on one track and the cross-track ratio of ``tracks`` (:func:`~vv_mujoco.roads.track_ratio`)
    across, and the delays ``tau`` of :func:`delays`. Where the log grid of ``freqs_hz`` no longer resolves a delay
    phase (more than 0.5 rad per step, far above the vehicle's modes), the delayed cross term integrates to zero and
    is dropped, or Simpson's rule would alias it.
    """
    f = np.asarray(freqs_hz, dtype=float)
    n = f / speed
    track = np.array(layout.tracks)
    rho = track_ratio("identical" if tracks is None else tracks, n)
    coherence = np.where((track[:, None] == track[None, :])[None], 1.0, rho[:, None, None])
    tau = delays(layout, speed)
    lag = (tau[:, None] - tau[None, :])[None]
    phase = np.exp(-2j * np.pi * f[:, None, None] * lag)
    step = np.gradient(np.log(f)) if f.size > 1 else np.zeros_like(f)
    resolved = 2 * np.pi * (f * step)[:, None, None] * np.abs(lag) < 0.5
    return (road.psd(n) / speed)[:, None, None] * coherence * phase * resolved


def mean_squares(system: RoadSystem, road, layout, speed: float, *, tracks="identical",
                 method: str = "auto") -> dict:
    """Mean square ``E[y^2]`` of every output of ``system`` on the random road ``road`` at ``speed``.

    Parameters
    ----------
    system : RoadSystem
        The system, without force input (close a loop first with :meth:`RoadSystem.with_feedback`).
    road : RoadPSD
        Road displacement PSD ``Gd(n)`` [m^3] with its optional band ``[n_min, n_max]``.
    layout : Layout
        The vehicle layout: corner positions (delays) and tracks.
    speed : float
        Forward speed [m/s], > 0 (checked by the caller).
    tracks : None, "identical", "independent", float or callable
        Right track relative to the left (:func:`~vv_mujoco.roads.track_ratio`; None is one track, as identical).
    method : {"auto", "spectral", "lyapunov"}
        See the module docstring.

    Returns
    -------
    dict
        Output name -> mean square, in the output's unit squared.

    Raises
    ------
    ParameterError
        When ``method`` is "lyapunov" but not valid or ill-conditioned (:data:`LYAPUNOV_CONDITION`), when a mode is
        undamped or damped below :data:`ZETA_FLOOR`, or when an output's variance is unbounded for this road (e.g.
        a direct feed of the white road rate, or a low-frequency drift, on a road without band limits).
    """
    method = one_of("method", method, set(METHODS))
    check_psd(road)
    _check_damped(system)
    valid = lyapunov_valid(road, layout, speed, tracks)
    if method == "lyapunov" and not valid:
        raise ParameterError("method 'lyapunov' needs w = 2, no band limit and one undelayed road input")
    condition = lyapunov_condition(system.A)
    if method == "lyapunov" and condition > LYAPUNOV_CONDITION:
        raise ParameterError(f"method 'lyapunov' is ill-conditioned for this system: ||A|| / min |Re(lambda)| = "
                             f"{condition:.3g} > {LYAPUNOV_CONDITION:g} (response.LYAPUNOV_CONDITION; a lightly damped "
                             "slow mode beside a fast one); use method 'spectral' or 'auto'")
    valid = valid and condition <= LYAPUNOV_CONDITION
    if method == "lyapunov" or (method == "auto" and valid):
        result = _lyapunov(system, road, speed)
    else:
        result = _spectral(system, road, layout, speed, tracks)
    for name, value in result.items():
        if not (math.isfinite(value) and value >= -1e-12 * max(abs(v) for v in result.values())):
            raise ParameterError(f"the mean square of {name} came out as {value!r}: not a finite variance in float64 "
                                 "for this system and road (see vv_mujoco.bounds)")
        result[name] = max(value, 0.0)
    return result


def _modes(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies [Hz] and damping ratios [-] of the eigenvalues of ``A`` (one per complex pair)."""
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag >= 0.0]
    mag = np.abs(lam)
    return mag / (2 * np.pi), np.where(mag > 0.0, -lam.real / np.where(mag > 0.0, mag, 1.0), 0.0)


def lyapunov_condition(A: np.ndarray) -> float:
    """The condition ``||A||_2 / min |Re(lambda)|`` of the Lyapunov equation ``A P + P A^T + Q = 0`` [-]."""
    lam = np.linalg.eigvals(A)
    slowest = np.abs(lam.real).min()
    return float(np.linalg.norm(A, 2) / slowest) if slowest > 0 else float("inf")


def _check_damped(system: RoadSystem) -> None:
    """Raise unless every mode of the system decays with a damping ratio of at least :data:`ZETA_FLOOR`."""
    freqs, zeta = _modes(system.A)
    weak = np.flatnonzero(~(zeta >= ZETA_FLOOR))
    if weak.size:
        k = weak[np.argmin(zeta[weak])]
        raise ParameterError(f"the variance of {', '.join(system.outputs)} is unbounded: the system has a mode at "
                             f"{freqs[k]:.6g} Hz with damping ratio {zeta[k]:.3g}, below {ZETA_FLOOR:g} (response."
                             "ZETA_FLOOR; undamped or unstable, or too lightly damped for float64); add damping")


def _grid(lo: float, hi: float, A: np.ndarray) -> np.ndarray:
    """Frequencies [Hz] of the spectral integral: :data:`_POINTS` log-spaced from ``lo`` to ``hi``, plus, around
    every resonance narrower than the log step allows, an asinh-spaced grid ``f_k exp(zeta_k sinh(t))`` whose step is
    a twentieth of the resonance's half-width at its peak and grows to the log step at its ends."""
    base = np.geomspace(lo, hi, _POINTS)
    step = np.log(hi / lo) / (_POINTS - 1)
    freqs, zeta = _modes(A)
    log_f = np.log(base)
    keep = np.ones(base.size, bool)
    local = []
    for fk, zk in zip(freqs, zeta):
        if not (zk < 50.0 * step and lo < fk < hi):
            continue
        reach = _LOCAL_REACH * step
        t = np.arange(-np.arcsinh(reach / zk), np.arcsinh(reach / zk) + _LOCAL_STEP / 2, _LOCAL_STEP)
        u = np.log(fk) + zk * np.sinh(t)
        local.append(u[(u > log_f[0]) & (u < log_f[-1])])
        keep &= np.abs(log_f - np.log(fk)) > zk * np.sinh(t[-1])
    if not local:
        return base
    return np.exp(np.unique(np.concatenate([log_f[keep]] + local)))


def _unbounded(name: str) -> ParameterError:
    return ParameterError(f"the variance of {name} is unbounded for a road without band limits; give the RoadPSD "
                          "n_min and n_max")


def _lyapunov(system: RoadSystem, road, speed: float) -> dict:
    ones = np.ones(system.Br.shape[1])
    drift, feed = system.Dr @ ones, system.Dv @ ones
    for i, name in enumerate(system.outputs):
        scale = np.abs(system.C[i]).max() + 1e-300
        if abs(feed[i]) > 1e-12 * scale or abs(drift[i]) > 1e-9 * scale:
            raise _unbounded(name)
    if np.abs(system.Br @ ones).max(initial=0.0) > 1e-9 * (np.abs(system.Br).max() + 1e-300):
        raise _unbounded("the state")  # a rigid lift of the road would move the state: it drifts as a random walk
    q = 2 * np.pi**2 * road.n0**2 * road.gd_n0 * speed
    b = system.Bv @ ones
    P = scipy.linalg.solve_continuous_lyapunov(system.A, -q * np.outer(b, b))
    return dict(zip(system.outputs, np.einsum("ij,jk,ik->i", system.C, P, system.C).tolist()))


def _spectral(system: RoadSystem, road, layout, speed: float, tracks) -> dict:
    modal = system.modal_frequencies()
    lo = road.n_min * speed if road.n_min is not None else modal.min() / _DECADES
    hi = road.n_max * speed if road.n_max is not None else modal.max() * _DECADES
    f = _grid(lo, hi, system.A)
    S = input_cross_spectrum(road, layout, speed, tracks, f)
    H = system.frequency_response(f)
    density = np.einsum("fyj,fjk,fyk->fy", H, S, H.conj()).real * f[:, None]  # integrand in d(ln f)
    log_f = np.log(f)
    result = {}
    for i, name in enumerate(system.outputs):
        d = density[:, i]
        variance = scipy.integrate.simpson(d, x=log_f)
        # power-law tails beyond an unbounded end: a density D f^a (in d ln f) leaves D / |a| beyond the end, and
        # needs a > 0 below the grid, a < 0 above it
        for end, inner, sign, bounded in ((0, 1, 1.0, road.n_min is not None),
                                          (-1, -2, -1.0, road.n_max is not None)):
            if bounded or d[end] <= 1e-12 * max(d.max(), 1e-300):
                continue
            a = sign * np.log(d[end] / d[inner]) / (log_f[end] - log_f[inner])
            if a <= 0.05:
                raise _unbounded(name)
            variance += d[end] / a
        result[name] = float(variance)
    return result
