"""Design families: the 1/8 car over (zeta, wn) and the quarter car over (ks, cs), vectorized over designs.

A *family* fixes everything but two design variables, a spring and a damping, and evaluates the closed-form
frequency responses and state-space matrices of many designs at once (numpy broadcasting over the design arrays).
The RMS optimization (:mod:`vv_mujoco.design.rms`), the bump optimization (:mod:`vv_mujoco.design.time_response`)
and the invariant frequencies (:mod:`vv_mujoco.design.invariant`) are built on them.

Sign convention as in :mod:`vv_mujoco.params`: displacements from static equilibrium, z up; suspension travel is
positive in extension (``z_body - z_wheel``, for the 1/8 car ``z_body - z_road``); the dynamic tire force is
positive in compression, ``kt (z_road - z_wheel) + ct (z_road' - z_wheel')``.

References
----------
Jazar & Marzbani (2024), ch. 8 (the 1/8 car, ``m x'' + c (x' - y') + k (x - y) = 0``) and eq. 5.14 (the quarter car
in matrix form, with tire damping ``c_u``); the transfer functions below are eq. 5.14 in Laplace form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import ParameterError, nonnegative, positive
from ..params import OneEighthCar, QuarterCar

__all__ = ["OneEighthFamily", "QuarterCarFamily", "as_design_arrays", "check_family"]

_OUTPUTS_18 = ("body_accel", "body_disp", "suspension_travel")
_OUTPUTS_QC = ("body_accel", "body_disp", "wheel_disp", "wheel_accel", "suspension_travel", "tire_deflection",
               "tire_force")


def as_design_arrays(spring, damping, spring_name: str, damping_name: str, spring_unit: str, damping_unit: str):
    """Return ``spring`` and ``damping`` as broadcast float arrays; raise ParameterError unless finite and > 0
    (spring) or >= 0 (damping)."""
    out = []
    for name, value, unit, low in ((spring_name, spring, spring_unit, 0.0), (damping_name, damping, damping_unit,
                                                                               None)):
        raw = np.asarray(value)
        if raw.dtype.kind not in "iuf":
            raise ParameterError(f"{name} must be finite real numbers [{unit}], got {value!r}")
        a = raw.astype(float)
        bad = ~np.isfinite(a) | ((a <= 0.0) if low is not None else (a < 0.0))
        if bad.any():
            rule = "> 0" if low is not None else ">= 0"
            raise ParameterError(f"{name} must be finite numbers {rule} {unit}, got {float(a[bad].flat[0])!r}")
        out.append(a)
    return np.broadcast_arrays(*out)


@dataclass(frozen=True)
class OneEighthFamily:
    """The 1/8 car ``m x'' + c (x' - y') + k (x - y) = 0`` as a family over ``(zeta, wn)``.

    The responses per unit road motion depend on ``zeta = c / (2 sqrt(k m))`` [-] and ``wn = sqrt(k/m)`` [rad/s]
    only; ``mass`` [kg] (default 1) is used only to build the :class:`~vv_mujoco.OneEighthCar` of a design
    (``k = m wn^2``, ``c = 2 zeta m wn``).

    Notes
    -----
    With ``D(s) = s^2 + 2 zeta wn s + wn^2`` (Jazar & Marzbani 2024, ch. 8; eq. 6.5 with base excitation):

    .. math:: \\frac{X}{Y} = \\frac{2\\zeta\\omega_n s + \\omega_n^2}{D(s)}, \\qquad
              \\frac{s^2 X}{Y} = s^2 \\frac{X}{Y}, \\qquad \\frac{X - Y}{Y} = -\\frac{s^2}{D(s)} .
    """

    mass: float = 1.0

    spring_name = "wn"
    damping_name = "zeta"
    spring_unit = "rad/s"
    damping_unit = "(dimensionless)"
    outputs = _OUTPUTS_18

    def __post_init__(self):
        object.__setattr__(self, "mass", positive("mass", self.mass, "kg"))

    def arrays(self, spring, damping):
        """``(wn, zeta)`` as checked, broadcast float arrays."""
        return as_design_arrays(spring, damping, "wn", "zeta", "rad/s", "(dimensionless)")

    def vehicle(self, wn: float, zeta: float) -> OneEighthCar:
        """The :class:`~vv_mujoco.OneEighthCar` of one design: ``k = m wn^2`` [N/m], ``c = 2 zeta m wn`` [N s/m]."""
        wn, zeta = (float(a) for a in self.arrays(wn, zeta))
        return OneEighthCar(m=self.mass, k=self.mass * wn**2, c=2.0 * zeta * self.mass * wn)

    def natural_frequencies(self, wn, zeta) -> np.ndarray:
        """Undamped natural frequencies [rad/s], shape ``broadcast + (1,)``."""
        wn, _ = self.arrays(wn, zeta)
        return wn[..., None]

    def frf(self, freqs_hz, wn, zeta, output: str) -> np.ndarray:
        """Complex response of ``output`` per unit road displacement, shape ``broadcast(wn, zeta) + (nf,)``.

        ``output`` is one of ``"body_accel"`` [(m/s^2)/m], ``"body_disp"`` [m/m], ``"suspension_travel"`` [m/m].
        """
        wn, zeta = self.arrays(wn, zeta)
        s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
        wn, zeta = wn[..., None], zeta[..., None]
        d = s**2 + 2.0 * zeta * wn * s + wn**2
        disp = (2.0 * zeta * wn * s + wn**2) / d
        if output == "body_disp":
            return disp
        if output == "body_accel":
            return s**2 * disp
        if output == "suspension_travel":
            return -(s**2) / d
        raise ParameterError(f"output must be one of {list(self.outputs)}, got {output!r}")

    def power_gains(self, freqs_hz, wn, zeta, outputs) -> dict:
        """``|H|^2`` of each output (see :meth:`frf`) in real arithmetic, shape ``broadcast(wn, zeta) + (nf,)``."""
        wn, zeta = self.arrays(wn, zeta)
        w2 = (2.0 * np.pi * np.asarray(freqs_hz, dtype=float)) ** 2
        wn, zeta = wn[..., None], zeta[..., None]
        damping2 = 4.0 * zeta**2 * wn**2 * w2
        d2 = (wn**2 - w2) ** 2 + damping2
        out = {}
        for name in outputs:
            if name == "body_disp":
                out[name] = (wn**4 + damping2) / d2
            elif name == "body_accel":
                out[name] = w2**2 * (wn**4 + damping2) / d2
            elif name == "suspension_travel":
                out[name] = w2**2 / d2
            else:
                raise ParameterError(f"output must be one of {list(self.outputs)}, got {name!r}")
        return out

    def has_feedthrough(self, output: str) -> bool:
        """Whether ``output`` responds to the road velocity without attenuation at high frequency (the damper
        acting on the body: the absolute acceleration tends to ``2 zeta wn s Y``), so that its variance is unbounded
        for white road velocity without an upper band limit."""
        return output == "body_accel"

    def state_space(self, wn, zeta):
        """Batched state space ``x' = A x + B u``, ``y = C x + D u`` of each design.

        States ``[x, x']`` [m, m/s]; inputs ``u = [y, y']`` (road height [m], rate [m/s]); outputs
        ``[body_accel, suspension_travel]``. Returns ``(A, B, C, D)`` with a leading design axis.
        """
        wn, zeta = (a.ravel() for a in self.arrays(wn, zeta))
        n = wn.size
        k, c = wn**2, 2.0 * zeta * wn
        A = np.zeros((n, 2, 2))
        A[:, 0, 1] = 1.0
        A[:, 1, 0], A[:, 1, 1] = -k, -c
        B = np.zeros((n, 2, 2))
        B[:, 1, 0], B[:, 1, 1] = k, c
        C = np.zeros((n, 2, 2))
        C[:, 0, 0], C[:, 0, 1] = -k, -c
        C[:, 1, 0] = 1.0
        D = np.zeros((n, 2, 2))
        D[:, 0, 0], D[:, 0, 1] = k, c
        D[:, 1, 0] = -1.0
        return A, B, C, D


@dataclass(frozen=True)
class QuarterCarFamily:
    """The quarter car as a family over the suspension ``(ks, cs)``, with ``ms, mu, kt, ct`` fixed.

    Parameters
    ----------
    ms : float
        Sprung mass [kg], > 0.
    mu : float
        Unsprung mass [kg], > 0.
    kt : float
        Tire stiffness [N/m], > 0.
    ct : float
        Tire damping [N s/m], >= 0 (default 0).

    Notes
    -----
    Eq. 5.14 of Jazar & Marzbani (2024) in Laplace form, with

    .. math:: \\Delta(s) = m_s m_u s^4 + (c_s (m_s + m_u) + c_t m_s) s^3
              + (m_s (k_s + k_t) + m_u k_s + c_s c_t) s^2 + (c_s k_t + k_s c_t) s + k_s k_t,

    .. math:: \\frac{X_s}{Y} = \\frac{(k_t + c_t s)(c_s s + k_s)}{\\Delta}, \\qquad
              \\frac{X_u}{Y} = \\frac{(k_t + c_t s)(m_s s^2 + c_s s + k_s)}{\\Delta},

    travel ``(X_s - X_u)/Y = -(k_t + c_t s) m_s s^2 / Delta``, tire deflection ``(Y - X_u)/Y`` (compression) and
    dynamic tire force ``(k_t + c_t s)(Y - X_u)/Y``.
    """

    ms: float
    mu: float
    kt: float
    ct: float = 0.0

    spring_name = "ks"
    damping_name = "cs"
    spring_unit = "N/m"
    damping_unit = "N s/m"
    outputs = _OUTPUTS_QC

    def __post_init__(self):
        for name, check, unit in (("ms", positive, "kg"), ("mu", positive, "kg"), ("kt", positive, "N/m"),
                                  ("ct", nonnegative, "N s/m")):
            object.__setattr__(self, name, check(name, getattr(self, name), unit))

    @classmethod
    def of(cls, car: QuarterCar) -> "QuarterCarFamily":
        """The family of a quarter car (its ``ms, mu, kt, ct``)."""
        if not isinstance(car, QuarterCar):
            raise ParameterError(f"car must be a vv_mujoco.QuarterCar, got {type(car).__name__}")
        return cls(car.ms, car.mu, car.kt, car.ct)

    def arrays(self, spring, damping):
        """``(ks, cs)`` as checked, broadcast float arrays."""
        return as_design_arrays(spring, damping, "ks", "cs", "N/m", "N s/m")

    def vehicle(self, ks: float, cs: float) -> QuarterCar:
        """The linear :class:`~vv_mujoco.QuarterCar` of one design."""
        ks, cs = (float(a) for a in self.arrays(ks, cs))
        return QuarterCar(ms=self.ms, mu=self.mu, ks=ks, cs=cs, kt=self.kt, ct=self.ct)

    def natural_frequencies(self, ks, cs) -> np.ndarray:
        """Undamped natural frequencies [rad/s] (body bounce, wheel hop), shape ``broadcast + (2,)``.

        Roots of ``ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0`` (Jazar & Marzbani 2024, ch. 3 key symbols:
        ``w^4 - ((1 + eps) ws^2 + wu^2) w^2 + ws^2 wu^2 = 0``).
        """
        ks, _ = self.arrays(ks, cs)
        a, b, c = self.ms * self.mu, self.ms * (ks + self.kt) + self.mu * ks, ks * self.kt
        root = np.sqrt(b**2 - 4.0 * a * c)
        return np.sqrt(np.stack([2.0 * c / (b + root), (b + root) / (2.0 * a)], axis=-1))

    def _polynomials(self, s, ks, cs):
        ms, mu, kt, ct = self.ms, self.mu, self.kt, self.ct
        delta = (ms * mu * s**4 + (cs * (ms + mu) + ct * ms) * s**3 + (ms * (ks + kt) + mu * ks + cs * ct) * s**2
                 + (cs * kt + ks * ct) * s + ks * kt)
        return delta, kt + ct * s

    def frf(self, freqs_hz, ks, cs, output: str) -> np.ndarray:
        """Complex response of ``output`` per unit road displacement, shape ``broadcast(ks, cs) + (nf,)``.

        ``output`` is one of :attr:`outputs`: ``body_accel``, ``wheel_accel`` [(m/s^2)/m], ``body_disp``,
        ``wheel_disp``, ``suspension_travel``, ``tire_deflection`` [m/m], ``tire_force`` [N/m].
        """
        ks, cs = self.arrays(ks, cs)
        s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
        ks, cs = ks[..., None], cs[..., None]
        delta, tire = self._polynomials(s, ks, cs)
        body = tire * (cs * s + ks) / delta
        wheel = tire * (self.ms * s**2 + cs * s + ks) / delta
        responses = {
            "body_disp": lambda: body, "body_accel": lambda: s**2 * body, "wheel_disp": lambda: wheel,
            "wheel_accel": lambda: s**2 * wheel, "suspension_travel": lambda: -tire * self.ms * s**2 / delta,
            "tire_deflection": lambda: 1.0 - wheel, "tire_force": lambda: tire * (1.0 - wheel),
        }
        if output not in responses:
            raise ParameterError(f"output must be one of {list(self.outputs)}, got {output!r}")
        return responses[output]()

    def power_gains(self, freqs_hz, ks, cs, outputs) -> dict:
        """``|H|^2`` of each output (see :meth:`frf`) in real arithmetic, shape ``broadcast(ks, cs) + (nf,)``.

        With ``s = i w``: ``Delta = D_r + i D_i``, ``|kt + ct s|^2 = kt^2 + ct^2 w^2``, and each numerator split the
        same way.
        """
        ks, cs = self.arrays(ks, cs)
        w = 2.0 * np.pi * np.asarray(freqs_hz, dtype=float)
        w2 = w**2
        ks, cs = ks[..., None], cs[..., None]
        ms, mu, kt, ct = self.ms, self.mu, self.kt, self.ct
        d_re = ms * mu * w2**2 - (ms * (ks + kt) + mu * ks + cs * ct) * w2 + ks * kt
        d_im = (cs * kt + ks * ct) * w - (cs * (ms + mu) + ct * ms) * w * w2
        d2 = d_re**2 + d_im**2
        tire2 = kt**2 + ct**2 * w2
        out = {}
        for name in outputs:
            if name in ("body_disp", "body_accel"):
                g = tire2 * (ks**2 + cs**2 * w2) / d2
                out[name] = g if name == "body_disp" else w2**2 * g
            elif name in ("wheel_disp", "wheel_accel"):
                g = tire2 * ((ks - ms * w2) ** 2 + cs**2 * w2) / d2
                out[name] = g if name == "wheel_disp" else w2**2 * g
            elif name == "suspension_travel":
                out[name] = tire2 * ms**2 * w2**2 / d2
            elif name in ("tire_deflection", "tire_force"):
                n_re = d_re - (kt * (ks - ms * w2) - ct * cs * w2)
                n_im = d_im - (kt * cs * w + ct * w * (ks - ms * w2))
                g = (n_re**2 + n_im**2) / d2
                out[name] = g if name == "tire_deflection" else tire2 * g
            else:
                raise ParameterError(f"output must be one of {list(self.outputs)}, got {name!r}")
        return out

    def has_feedthrough(self, output: str) -> bool:
        """Whether ``output`` passes road velocity unattenuated (only the tire force of a damped tire)."""
        return output == "tire_force" and self.ct > 0.0

    def state_space(self, ks, cs):
        """Batched state space of each design: states ``[xs, xu, xs', xu']``, inputs ``[y, y']``, outputs
        ``[body_accel, suspension_travel]``; returns ``(A, B, C, D)`` with a leading design axis."""
        ks, cs = (a.ravel() for a in self.arrays(ks, cs))
        n = ks.size
        ms, mu, kt, ct = self.ms, self.mu, self.kt, self.ct
        A = np.zeros((n, 4, 4))
        A[:, 0, 2] = A[:, 1, 3] = 1.0
        A[:, 2, 0], A[:, 2, 1], A[:, 2, 2], A[:, 2, 3] = -ks / ms, ks / ms, -cs / ms, cs / ms
        A[:, 3, 0], A[:, 3, 1] = ks / mu, -(ks + kt) / mu
        A[:, 3, 2], A[:, 3, 3] = cs / mu, -(cs + ct) / mu
        B = np.zeros((n, 4, 2))
        B[:, 3, 0], B[:, 3, 1] = kt / mu, ct / mu
        C = np.zeros((n, 2, 4))
        C[:, 0] = A[:, 2]
        C[:, 1, 0], C[:, 1, 1] = 1.0, -1.0
        D = np.zeros((n, 2, 2))
        return A, B, C, D


def check_family(family):
    """Return ``family``; raise :class:`~vv_mujoco.ParameterError` unless it is a design family of this module."""
    if not isinstance(family, (OneEighthFamily, QuarterCarFamily)):
        raise ParameterError(f"family must be a OneEighthFamily or a QuarterCarFamily, got {type(family).__name__}")
    return family
