"""The analytic twin: linear equations of motion of every vehicle model, from its parameter object.

The twin never imports MuJoCo. It assembles, by Lagrange's method for small motions about static equilibrium
(Jazar & Marzbani 2024, ch. 5.4-5.5),

.. math::  M \\ddot q + C \\dot q + K q = K_r r + C_r \\dot r + B_u u,

with ``q = [body dofs (heave [m], pitch [rad], roll [rad]), wheel heights [m]]``, ``r`` the road height under each
corner [m] and ``u`` the active suspension forces [N] (positive in extension). Each spring of stiffness k acting on a
deflection ``a . q`` adds ``k a a^T`` to K (the same for dampers and C); a tire on the point ``p . q`` over the road
``r_j`` adds ``k_t p p^T`` to K and ``k_t p`` to column j of K_r. See :mod:`vv_mujoco.params` for the sign convention.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from . import response
from ._checks import ParameterError, array, one_of, positive, shown
from .params import GRAVITY, Layout, element
from .response import RoadSystem
from .roads import Profile
from .twin_bounds import check_twin

__all__ = ["LinearModel", "Mode", "StateSpace"]

_BODY_MODE_NAMES = {"heave": "body bounce", "pitch": "body pitch", "roll": "body roll"}


def _frequencies(freqs_hz) -> np.ndarray:
    """Frequencies [Hz] of a frequency response: a number or a 1-D array of finite numbers >= 0, as a 1-D array."""
    return np.atleast_1d(array("freqs_hz", freqs_hz, "Hz", ndims=(0, 1), low=0.0))


@dataclass(frozen=True)
class Mode:
    """One vibration mode of the damped linear model.

    Attributes
    ----------
    eigenvalue : complex
        Continuous-time eigenvalue [rad/s] (the one with non-negative imaginary part of a complex pair).
    freq_hz : float
        Undamped natural frequency of the mode, ``|eigenvalue| / 2 pi`` [Hz].
    damping_ratio : float
        ``-Re(eigenvalue) / |eigenvalue|`` [-].
    shape : numpy.ndarray
        Displacement part of the eigenvector over the coordinates ``LinearModel.coordinates``, scaled so that its
        largest-magnitude entry is 1.
    name : str
        The dominant motion: "body bounce", "body pitch", "body roll", or "wheel hop" with the corners that move.
    energy : dict
        Share of the modal kinetic energy per coordinate name (sums to 1).
    """

    eigenvalue: complex
    freq_hz: float
    damping_ratio: float
    shape: np.ndarray
    name: str
    energy: dict


@dataclass(frozen=True)
class StateSpace:
    """``x' = A x + B w``, ``y = C x + D w`` with named states, inputs and outputs.

    States are ``[q, q']`` (see ``LinearModel.coordinates``); inputs are the road heights ``road_<corner>`` [m], the
    road rates ``road_rate_<corner>`` [m/s] when a road element has damping, and the active forces
    ``force_<corner>`` [N]; outputs are ``LinearModel.outputs``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]


@dataclass(frozen=True)
class _Output:
    """An output ``y = cq q + cv q' + ca q'' + dr r + dv r'`` before the acceleration is eliminated."""

    cq: np.ndarray
    cv: np.ndarray
    ca: np.ndarray
    dr: np.ndarray
    dv: np.ndarray


class LinearModel:
    """Linear analytic model of a vehicle about its static equilibrium.

    Nonlinear suspension elements (:mod:`vv_mujoco.elements`) enter as their linearization at equilibrium: bump stops
    are disengaged, the progressive spring's cubic term vanishes and a damper law counts with its mean low-speed
    coefficient ``cs``; the MuJoCo model and :mod:`vv_mujoco.reference` simulate the full laws.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The parameter object; the twin reads only its ``layout()``.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> lm = vv.LinearModel(vv.QuarterCar(ms=375, mu=45, ks=20e3, cs=1.5e3, kt=200e3))
    >>> [round(f, 4) for f in lm.natural_frequencies()]
    [1.1077, 11.1337]
    """

    def __init__(self, vehicle):
        layout = getattr(vehicle, "layout", None)
        if not callable(layout):
            raise ParameterError(f"vehicle must be a vv_mujoco vehicle (OneEighthCar, QuarterCar, BicycleCar, HalfCar "
                                 f"or FullCar), got {type(vehicle).__name__}")
        self.vehicle = vehicle
        self.layout: Layout = layout()
        self._assemble()
        check_twin(self)

    # ----------------------------------------------------------------------------------------------- assembly
    def _assemble(self) -> None:
        lay = self.layout
        nb = len(lay.dofs)
        wheels = [c for c in lay.corners if c.has_wheel]
        self.coordinates = lay.coordinates
        nq = len(self.coordinates)
        nc = len(lay.corners)
        self.M = np.diag([lay.inertia[d] for d in lay.dofs] + [c.mu for c in wheels]).astype(float)
        self.K = np.zeros((nq, nq))
        self.C = np.zeros((nq, nq))
        self.Kr = np.zeros((nq, nc))
        self.Cr = np.zeros((nq, nc))
        self.Bu = np.zeros((nq, nc))
        self.P = np.zeros((nq, nc))  # column j: the coordinates of the point on corner j's road element
        self._travel = {}  # corner -> (vector a on q, coefficient on r): deflection = a.q + d r
        self._point = {}  # corner -> vector p on q of the point on the road element
        wheel_index = {c.name: nb + i for i, c in enumerate(wheels)}
        for j, c in enumerate(lay.corners):
            body_point = np.zeros(nq)
            body_point[:nb] = [{"heave": 1.0, "pitch": -c.x, "roll": c.y}[d] for d in lay.dofs]
            if c.has_wheel:
                p = np.zeros(nq)
                p[wheel_index[c.name]] = 1.0
                a = body_point - p
                self.K += c.ks * np.outer(a, a)
                self.C += c.cs * np.outer(a, a)
                self._travel[c.name] = (a, 0.0)
                self.Bu[:, j] = a
            else:
                p = body_point
                self._travel[c.name] = (p, -1.0)
                self.Bu[:, j] = p
            self._point[c.name] = p
            self.P[:, j] = p
            self.K += c.kt * np.outer(p, p)
            self.C += c.ct * np.outer(p, p)
            self.Kr[:, j] = c.kt * p
            self.Cr[:, j] = c.ct * p
        names = lay.corner_names
        for bar in lay.bars:
            left, right = (lay.corners[names.index(n)] for n in (bar.left, bar.right))
            g = (self._travel[bar.left][0] - self._travel[bar.right][0]) / (left.y - right.y)
            self.K += bar.k_roll * np.outer(g, g)
        self._outputs = self._define_outputs()

    def _define_outputs(self) -> dict:
        nq, nc = self.M.shape[0], len(self.layout.corners)
        zq, zr = np.zeros(nq), np.zeros(nc)
        out = {}

        def add(name, cq=zq, cv=zq, ca=zq, dr=zr, dv=zr):
            out[name] = _Output(cq, cv, ca, dr, dv)

        for i, dof in enumerate(self.layout.dofs):
            e = np.eye(nq)[i]
            base = "body" if dof == "heave" else dof
            add(f"{base}_disp" if dof == "heave" else dof, cq=e)
            add(f"{base}_vel" if dof == "heave" else f"{dof}_rate", cv=e)
            add(f"{base}_accel", ca=e)
        for j, c in enumerate(self.layout.corners):
            ej = np.eye(nc)[j]
            p = self._point[c.name]
            a, d = self._travel[c.name]
            if c.has_wheel:
                add(element("wheel_disp", c.name), cq=p)
                add(element("wheel_accel", c.name), ca=p)
            add(element("suspension_travel", c.name), cq=a, dr=d * ej)
            add(element("suspension_rate", c.name), cv=a, dv=d * ej)
            add(element("tire_deflection", c.name), cq=-p, dr=ej)
            add(element("tire_force", c.name), cq=-c.kt * p, cv=-c.ct * p, dr=c.kt * ej, dv=c.ct * ej)
        return out

    @property
    def outputs(self) -> tuple[str, ...]:
        """Names of the outputs available to :meth:`frf`, :meth:`rms` and :meth:`state_space`."""
        return tuple(self._outputs)

    def _eliminated(self, name: str):
        """Output ``name`` as ``(cq, cv, dr, dv, du)`` with the acceleration replaced by the equations of motion."""
        o = self._outputs[self._check_output(name)]
        w = np.linalg.solve(self.M, o.ca)  # M symmetric: ca M^-1 = (M^-1 ca)^T
        return o.cq - w @ self.K, o.cv - w @ self.C, o.dr + w @ self.Kr, o.dv + w @ self.Cr, w @ self.Bu

    def output_from(self, name: str, q, qd, qdd, road, road_rate) -> np.ndarray:
        """The record of output ``name`` from records of the coordinates about static equilibrium.

        ``y = c_q q + c_v q' + c_a q'' + d_r r + d_v r'`` with the output's own coefficients (no use of the linear
        equations of motion, so it holds for a nonlinear simulation as well).

        Parameters
        ----------
        name : str
            One of :attr:`outputs`.
        q, qd, qdd : array_like
            (nt, nq) coordinates from static equilibrium [m, rad], their rates and accelerations.
        road, road_rate : array_like
            (nt, ncorner) road heights [m] and rates [m/s] under the corners.
        """
        o = self._outputs[self._check_output(name)]
        nq, nc = self.M.shape[0], len(self.layout.corners)
        records = []
        for field, value, unit, width in (("q", q, "m", nq), ("qd", qd, "m/s", nq), ("qdd", qdd, "m/s^2", nq),
                                          ("road", road, "m", nc), ("road_rate", road_rate, "m/s", nc)):
            x = array(field, value, unit, ndims=(2,))
            if x.shape[1] != width or (records and x.shape[0] != records[0].shape[0]):
                rows = records[0].shape[0] if records else "nt"
                raise ParameterError(f"{field} must have shape ({rows}, {width}), got {x.shape}")
            records.append(x)
        q, qd, qdd, road, road_rate = records
        return q @ o.cq + qd @ o.cv + qdd @ o.ca + road @ o.dr + road_rate @ o.dv

    # ---------------------------------------------------------------------------------------- state space
    def first_order(self) -> tuple[np.ndarray, np.ndarray]:
        """The state matrix ``A = [[0, I], [-M^-1 K, -M^-1 C]]`` on ``[q, q']`` and ``M^-1`` (the only place A is
        built)."""
        nq = self.M.shape[0]
        Minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((nq, nq)), np.eye(nq)], [-Minv @ self.K, -Minv @ self.C]]), Minv

    def state_space(self) -> StateSpace:
        """The model in state-space form (see :class:`StateSpace` for the input and output order)."""
        A, Minv = self.first_order()
        rate = self._has_road_rate
        names = self.layout.corner_names
        inputs = [element("road", c) for c in names]
        blocks = [self.Kr]
        if rate:
            inputs += [element("road_rate", c) for c in names]
            blocks.append(self.Cr)
        inputs += [element("force", c) for c in names]
        blocks.append(self.Bu)
        G = np.hstack(blocks)
        B = np.vstack([np.zeros_like(G), Minv @ G])
        rows_c, rows_d = [], []
        for name in self.outputs:
            cq, cv, dr, dv, du = self._eliminated(name)
            rows_c.append(np.concatenate([cq, cv]))
            rows_d.append(np.concatenate([dr, dv, du] if rate else [dr, du]))
        states = self.coordinates + tuple(f"{c}_rate" for c in self.coordinates)
        return StateSpace(A, B, np.array(rows_c), np.array(rows_d), states, tuple(inputs), self.outputs)

    def static_shape(self) -> np.ndarray:
        """``G = K^-1 K_r``: the static displacement of every coordinate per unit road height at each corner,
        shape (nq, ncorner) [m/m, rad/m] (a rigid lift of the car when every corner sees the same road)."""
        return np.linalg.solve(self.K, self.Kr)

    def road_system(self, outputs=None) -> RoadSystem:
        """The model driven by the road, in the relative coordinates ``x = [q - G r, q']`` (:meth:`static_shape`).

        With ``K G = K_r`` the equations of motion become ``x' = A x + B_u u + B_v r'``, ``B_u = [0; M^-1 B_u]``,
        ``B_v = [-G; M^-1 C_r]``: the road enters through its rate only, and an output ``y = C x + D_u u + D_r r
        + D_v r'`` keeps a road-height term ``D_r = c_q G + d_r`` only where the car cannot follow the road rigidly
        (the warp of four corners on three body dofs). ``D_r`` entries below ``1e-12`` of the output's largest
        state coefficient are rounding and set to 0. This is the system :mod:`vv_mujoco.response` evaluates on
        random roads and the LQR is designed on.

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names (default all :attr:`outputs`).
        """
        names = self.outputs if outputs is None else self._check_outputs(outputs)
        A, Minv = self.first_order()
        nq, nc = self.M.shape[0], len(self.layout.corners)
        G = self.static_shape()
        rows = [self._eliminated(name) for name in names]
        C = np.array([np.concatenate([cq, cv]) for cq, cv, *_ in rows]).reshape(len(rows), 2 * nq)
        Dr = np.array([cq @ G + dr for cq, _, dr, _, _ in rows]).reshape(len(rows), nc)
        scale = np.abs(C).max(axis=1, initial=0.0)[:, None] + 1e-300
        Dr = np.where(np.abs(Dr) > 1e-12 * scale, Dr, 0.0)
        Dv = np.array([dv for *_, dv, _ in rows]).reshape(len(rows), nc)
        Du = np.array([du for *_, du in rows]).reshape(len(rows), nc)
        Bu = np.vstack([np.zeros((nq, nc)), Minv @ self.Bu])
        Bv = np.vstack([-G, Minv @ self.Cr])
        return RoadSystem(A, Bu, np.zeros_like(Bv), Bv, C, Du, Dr, Dv, names)

    @property
    def _has_road_rate(self) -> bool:
        return any(c.ct > 0 for c in self.layout.corners)

    # ------------------------------------------------------------------------------------------------ statics
    def static_state(self) -> np.ndarray:
        """Static displacement of every coordinate from the unloaded geometry under gravity, ``K^-1 f_g`` [m, rad]."""
        return np.linalg.solve(self.K, self.gravity_force())

    def gravity_force(self) -> np.ndarray:
        """The weights as generalized forces ``f_g`` [N, N m]: ``-m g`` on heave and ``-m_u g`` on every wheel."""
        f = np.zeros(self.M.shape[0])
        f[self.layout.dofs.index("heave")] = -self.layout.mass * GRAVITY
        f[len(self.layout.dofs):] = -np.diag(self.M)[len(self.layout.dofs):] * GRAVITY
        return f

    def static_loads(self) -> dict:
        """Static forces per corner [N]: ``tire_<corner>`` (road on tire) and ``spring_<corner>`` (suspension,
        compression).

        For the 1/8 car the only element is the spring on the road, reported as ``tire``.
        """
        q = self.static_state()
        loads = {}
        for c in self.layout.corners:
            loads[element("tire", c.name)] = -c.kt * self._point[c.name] @ q
            if c.has_wheel:
                loads[element("spring", c.name)] = -c.ks * self._travel[c.name][0] @ q
        return loads

    # ----------------------------------------------------------------------------------------- eigen-analysis
    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies [Hz], ascending: ``sqrt(eig(K, M)) / 2 pi``."""
        return np.sqrt(scipy.linalg.eigvalsh(self.K, self.M)) / (2 * np.pi)

    def eigenvalues(self) -> np.ndarray:
        """Damped eigenvalues of the state matrix [rad/s, complex], ordered by magnitude then imaginary part."""
        lam = np.linalg.eigvals(self.state_space().A)
        return lam[np.lexsort((lam.imag, np.abs(lam)))]

    def modes(self) -> list[Mode]:
        """Damped modes (one per complex pair, or per real eigenvalue), ordered by natural frequency."""
        nq = self.M.shape[0]
        lam, vec = np.linalg.eig(self.state_space().A)
        keep = lam.imag >= -1e-12 * np.abs(lam)
        modes = []
        for lam_k, v in zip(lam[keep], vec[:, keep].T):
            shape = v[:nq] / v[:nq][np.argmax(np.abs(v[:nq]))]
            kinetic = np.abs(shape) ** 2 * np.diag(self.M)
            energy = dict(zip(self.coordinates, kinetic / kinetic.sum()))
            mag = abs(lam_k)
            modes.append(Mode(complex(lam_k), mag / (2 * np.pi), -lam_k.real / mag,
                              np.real_if_close(shape, tol=1e6), self._mode_name(shape, energy), energy))
        return sorted(modes, key=lambda m: m.freq_hz)

    def _mode_name(self, shape, energy) -> str:
        dofs = self.layout.dofs
        if sum(energy[d] for d in dofs) >= 0.5:
            return _BODY_MODE_NAMES[max(dofs, key=energy.get)]
        wheels = [(c.name, shape[self.coordinates.index(element("wheel", c.name))])
                  for c in self.layout.corners if c.has_wheel]
        lead = max(wheels, key=lambda w: abs(w[1]))[1]
        total = sum(abs(s) ** 2 for _, s in wheels)
        moving = [(n, s) for n, s in wheels if abs(s) ** 2 >= 0.1 * total]
        if len(moving) == 1 or not moving[0][0]:
            return f"wheel hop {moving[0][0]}".rstrip()
        signs = ["+" if (s / lead).real >= 0 else "-" for _, s in moving]
        return "wheel hop " + moving[0][0] + "".join(sg + n for sg, (n, _) in zip(signs[1:], moving[1:]))

    # ------------------------------------------------------------------------------------ frequency response
    def _road_frf(self, freqs_hz) -> np.ndarray:
        """Coordinate responses per unit road height at each corner, shape (nf, nq, ncorner) [m/m, rad/m]."""
        f = np.asarray(freqs_hz, dtype=float)
        w = 2 * np.pi * f[:, None, None]
        Z = self.K[None] - w**2 * self.M[None] + 1j * w * self.C[None]
        try:
            return np.linalg.solve(Z, self.Kr[None] + 1j * w * self.Cr[None])
        except np.linalg.LinAlgError:
            natural = ", ".join(f"{x:.6g}" for x in self.natural_frequencies())
            raise ParameterError(f"freqs_hz hits an undamped natural frequency of the model exactly ({natural} Hz), "
                                 "where the response is unbounded; move the frequency or add damping") from None

    def _output_frf(self, freqs_hz, name, Q=None) -> np.ndarray:
        """Output ``name`` per unit road height at each corner, shape (nf, ncorner); ``Q`` from :meth:`_road_frf`."""
        o = self._outputs[name]
        w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)[:, None]
        Q = self._road_frf(freqs_hz) if Q is None else Q
        row = o.cq[None] + 1j * w * o.cv[None] - w**2 * o.ca[None]
        return np.einsum("fq,fqc->fc", row, Q) + o.dr[None] + 1j * w * o.dv[None]

    def delays(self, speed: float) -> np.ndarray:
        """Time [s] after which each corner meets the road the front corners see at t = 0: ``(x_front - x) / v``."""
        return response.delays(self.layout, positive("speed", speed, "m/s"))

    def _track_of(self) -> np.ndarray:
        """Road track of each corner: 0 for left and centre corners, 1 for right ones (y < 0)."""
        return np.array(self.layout.tracks)

    def frf(self, freqs_hz, output: str, *, corner: str | None = None, speed: float | None = None,
            tracks: str = "identical") -> np.ndarray:
        """Complex frequency response of ``output`` per unit road displacement.

        Parameters
        ----------
        freqs_hz : array_like
            Frequencies [Hz].
        output : str
            One of :attr:`outputs`; e.g. ``"body_accel"`` [(m/s^2)/m], ``"suspension_travel"`` [m/m],
            ``"tire_force"`` (dynamic part) [N/m].
        corner : str, optional
            Excite only this corner's road input (the other roads stay flat).
        speed : float, optional
            Forward speed [m/s]; required for a model with several axles when ``corner`` is not given. Each corner
            sees its track delayed by :meth:`delays`: ``R_j = Y exp(-i omega tau_j)``.
        tracks : {"identical", "opposite"}
            Right track equal to the left one, or its negative (pure roll input).

        Returns
        -------
        numpy.ndarray
            Complex response, shape ``(len(freqs_hz),)``.
        """
        freqs_hz = _frequencies(freqs_hz)
        H = self._output_frf(freqs_hz, self._check_output(output))
        names = self.layout.corner_names
        if corner is not None:
            return H[:, names.index(one_of("corner", corner, names))]
        return np.sum(H * self._input_weights(freqs_hz, speed, one_of("tracks", tracks, {"identical", "opposite"})),
                      axis=1)

    def separation_limit(self, freqs_hz, *, corner: str | None = None) -> np.ndarray:
        """Road amplitude [m] at which a harmonic road first lifts a wheel off (Jazar & Marzbani 2024, ch. 14.2.2).

        In contact the dynamic tire force is ``|H_F(f)| Y``; the wheel separates once it reaches the static load
        ``F_0``, so ``Y_sep(f) = F_0 / |H_F(f)|``, with ``H_F`` the dynamic tire force per unit road displacement of
        ``corner`` (default: the only corner) with only that corner's road moving.

        Parameters
        ----------
        freqs_hz : array_like
            Road frequencies [Hz], > 0.
        corner : str, optional
            Corner name (required for a model with several corners).
        """
        names = self.layout.corner_names
        if corner is None and len(names) > 1:
            raise ParameterError(f"corner must be one of {list(names)} for a model with several corners")
        corner = names[0] if corner is None else one_of("corner", corner, names)
        freqs_hz = array("freqs_hz", freqs_hz, "Hz", ndims=(0, 1), low=0.0, strict=True, nonempty=True)
        H = self.frf(freqs_hz, element("tire_force", corner), corner=corner)
        return self.static_loads()[element("tire", corner)] / np.abs(H)

    def _input_weights(self, freqs_hz, speed, tracks) -> np.ndarray:
        """Road input at each corner per unit track amplitude, shape (nf, ncorner)."""
        x = np.array([c.x for c in self.layout.corners])
        if speed is None:
            if np.ptp(x) > 0:
                raise ParameterError("speed must be given (> 0 m/s) for a model with several axles")
            tau = np.zeros_like(x)
        else:
            tau = self.delays(speed)
        sign = np.where(self._track_of() == 1, -1.0 if tracks == "opposite" else 1.0, 1.0)
        w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)[:, None]
        return sign[None] * np.exp(-1j * w * tau[None])

    def _check_output(self, output):
        if not isinstance(output, str) or output not in self._outputs:
            raise ParameterError(f"output must be one of {list(self._outputs)}, got {shown(output)}")
        return output

    def _check_outputs(self, outputs) -> tuple[str, ...]:
        """A sequence of output names (not one name: a str would be read letter by letter)."""
        if isinstance(outputs, str) or not hasattr(outputs, "__iter__"):
            raise ParameterError(f"outputs must be a sequence of output names (e.g. ['body_accel']), got "
                                 f"{shown(outputs)}")
        return tuple(map(self._check_output, outputs))

    # ------------------------------------------------------------------------------------------ random roads
    def default_rms_outputs(self) -> tuple[str, ...]:
        """The outputs :meth:`rms` reports by default: body accelerations, suspension travel, tire deflection, force."""
        bases = ("suspension_travel", "tire_deflection", "tire_force")
        body = [n for n in self.outputs if n.endswith("_accel") and not n.startswith("wheel")]
        return tuple(body + [n for n in self.outputs if any(n == b or n.startswith(b + "_") for b in bases)])

    def rms(self, road, speed: float, *, tracks="identical", outputs=None, method: str = "auto") -> dict:
        """RMS responses to a stationary random road given by its PSD.

        Parameters
        ----------
        road : RoadPSD
            Spatial displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w`` [m^3] with its optional band ``[n_min, n_max]``.
        speed : float
            Forward speed [m/s], > 0. The temporal PSD is ``G(f) = Gd(f/v) / v``.
        tracks : "identical", "independent", float or callable
            Relation of the right track to the left: the real cross-spectral ratio ``rho(n) = S_LR(n) / S(n)``
            (1 identical, 0 independent). Corners on the same track see the same road delayed by :meth:`delays`.
        outputs : sequence of str, optional
            Outputs to report; default :meth:`default_rms_outputs`.
        method : {"auto", "spectral", "lyapunov"}
            ``spectral`` integrates ``sum_jk H_j S_jk conj(H_k)`` over frequency. ``lyapunov`` solves
            ``A P + P A^T + q B B^T = 0`` for white road velocity of intensity ``q = 2 pi^2 n0^2 Gd(n0) v``
            (valid for w = 2, no band limit, every corner on one undelayed input). ``auto`` picks ``lyapunov``
            when it is valid. Both are :func:`vv_mujoco.response.mean_squares` of :meth:`road_system`.

        Returns
        -------
        dict
            Output name -> RMS value in the output's unit (``tire_force`` is the dynamic part).

        Raises
        ------
        ParameterError
            When an output's variance is unbounded for this road (e.g. 1/8-car acceleration with no ``n_max``).
        """
        speed = positive("speed", speed, "m/s")
        system = self.road_system(self.default_rms_outputs() if outputs is None else self._check_outputs(outputs))
        mean_squares = response.mean_squares(system, road, self.layout, speed, tracks=tracks, method=method)
        return {name: float(np.sqrt(value)) for name, value in mean_squares.items()}

    def periodic_rms(self, profile, speed: float, *, outputs=None) -> dict:
        """Steady-state RMS responses to one realization: a periodic profile driven at ``speed``.

        The profile (uniform spacing, ``z[-1] == z[0]``, one or two tracks) is the Fourier series
        ``z(x) = sum_k Re(Z_k exp(i 2 pi n_k x))`` with ``n_k = k / length`` from its FFT. Corner j sees its track
        ``tau_j`` later (:meth:`delays`), so ``Y_k = sum_j H_j(n_k v) Z_k,track(j) exp(-i w_k tau_j)`` and the
        variance over a period is ``sum_k |Y_k|^2 / 2``. This is the response to the realization itself, without
        the scatter that separates one realization from the ensemble of :meth:`rms`.
        """
        speed = positive("speed", speed, "m/s")
        if not isinstance(profile, Profile):
            raise ParameterError(f"profile must be a vv_mujoco.Profile, got {shown(profile)}")
        x = np.asarray(profile.x, dtype=float)
        step = np.diff(x)
        tracks = [np.asarray(z, dtype=float) for z in (profile.z, profile.z_right) if z is not None]
        if not np.allclose(step, step[0], rtol=1e-9) or any(abs(z[-1] - z[0]) > 1e-12 * np.abs(z).max() + 1e-15
                                                           for z in tracks):
            raise ParameterError("profile must be periodic (z[-1] == z[0]) on a uniform grid")
        count = x.size - 1
        k = np.arange(1, (count + 1) // 2)  # below the Nyquist harmonic
        freqs = k / (x[-1] - x[0]) * speed
        Z = np.array([2.0 * np.fft.rfft(z[:-1])[k] / count for z in tracks])  # (ntrack, nk)
        carried = np.abs(Z).max(axis=0) > 1e-12 * np.abs(Z).max()  # skip empty harmonics (band-limited roads)
        freqs, Z = freqs[carried], Z[:, carried]
        track = np.minimum(self._track_of(), len(tracks) - 1)
        tau = self.delays(speed)
        R = Z[track].T * np.exp(-2j * np.pi * freqs[:, None] * tau[None, :])  # (nk, ncorner)
        outputs = self.default_rms_outputs() if outputs is None else self._check_outputs(outputs)
        Q = self._road_frf(freqs)
        return {name: float(np.sqrt(0.5 * np.sum(np.abs(np.sum(self._output_frf(freqs, name, Q) * R, axis=1)) ** 2)))
                for name in outputs}
