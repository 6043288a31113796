"""Generic linear n-DOF systems ``M q'' + C q' + K q = f(t)`` from their matrices: modes, free and forced response.

:class:`MDOF` takes symmetric ``M`` (positive definite), ``C`` and ``K`` (positive semi-definite) in consistent SI
units (kg, N s/m, N/m for translations; kg m^2, N m s/rad, N m/rad for rotations) and gives

* the undamped modes (``(K - w^2 M) u = 0``, mass-normalized shapes ``U^T M U = I``) and the modal damping of a
  proportionally damped system (:meth:`MDOF.modes`, :meth:`MDOF.is_proportional`);
* the damped eigenvalues and complex modes of the state matrix (:meth:`MDOF.damped_modes`);
* the free response from ``q(0), q'(0)`` (:meth:`MDOF.free_response`), exact by the matrix exponential;
* the receptance ``H(w) = (K - w^2 M + i w C)^-1`` and the response to harmonic forces or base motion
  (:meth:`MDOF.frf`, :meth:`MDOF.base_frf`);
* the response to a sampled force history (:meth:`MDOF.forced_response`), exact for forces linear between samples
  (first-order hold).

:func:`chain` builds the chain systems of Example 38 (masses joined by springs and dampers, eqs. 5.253-5.264).
The module uses only numpy and scipy; it never imports MuJoCo.

References
----------
Jazar & Marzbani (2024), §5.4-5.5 (eqs. 5.163-5.165, 5.237: symmetric ``[m], [c], [k]``), Example 39 (real
eigenvalues and orthogonal modes of symmetric matrices), §6.2 "Free Vibrations Multi-DOF" and §6.4 "Forced
Vibrations Multi-DOF" (text not in the available seed; standard modal analysis, e.g. L. Meirovitch, *Fundamentals
of Vibrations*, 2001, ch. 7). Proportional damping: T. K. Caughey and M. E. J. O'Kelly (1965), J. Appl. Mech. 32,
583-588 (``C M^-1 K = K M^-1 C``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ._checks import ParameterError

__all__ = ["MDOF", "UndampedModes", "DampedModes", "chain", "expm"]


@dataclass(frozen=True)
class UndampedModes:
    """Undamped modes, ascending in frequency.

    Attributes
    ----------
    freq_hz : (n,) natural frequencies [Hz].
    omega : (n,) natural frequencies [rad/s].
    shapes : (n, n) mass-normalized mode shapes as columns, ``U^T M U = I``, ``U^T K U = diag(omega^2)``.
    damping_ratio : (n,) modal damping ratios ``(U^T C U)_ii / (2 omega_i)`` [-] (exact only when
        :meth:`MDOF.is_proportional`; ``inf`` for rigid-body modes).
    """

    freq_hz: np.ndarray
    omega: np.ndarray
    shapes: np.ndarray
    damping_ratio: np.ndarray


@dataclass(frozen=True)
class DampedModes:
    """Damped modes of the state matrix: one per complex pair (non-negative imaginary part) or real eigenvalue.

    Attributes
    ----------
    eigenvalues : (k,) eigenvalues [rad/s], ordered by magnitude.
    freq_hz : (k,) ``|lambda| / 2 pi`` [Hz] (the undamped frequency of each mode).
    damped_freq_hz : (k,) ``Im(lambda) / 2 pi`` [Hz].
    damping_ratio : (k,) ``-Re(lambda)/|lambda|`` [-].
    shapes : (n, k) displacement parts of the eigenvectors, each scaled so its largest entry is 1.
    """

    eigenvalues: np.ndarray
    freq_hz: np.ndarray
    damped_freq_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray


def expm(a) -> np.ndarray:
    """Matrix exponential of a matrix or a stack of small matrices ``(..., n, n)``, in numpy only.

    Scaling and squaring with a degree-18 Taylor series: with the scaled 1-norm at most 1/2 the truncation error is
    below ``0.5^19 / 19! ~ 1e-23`` relative; the whole stack shares the squarings of its largest norm. It replaces
    ``scipy.linalg.expm`` in the loops of this package because the LAPACK solve of scipy's Pade step can cost
    milliseconds per small matrix when OpenBLAS threads contend for a loaded machine.
    """
    a = np.asarray(a, dtype=float)
    norm = np.abs(a).sum(axis=-2).max() if a.size else 0.0
    squarings = max(0, int(np.ceil(np.log2(max(norm, 1e-300) / 0.5))))
    x = a / 2.0**squarings
    eye = np.broadcast_to(np.eye(a.shape[-1]), a.shape)
    result, term = eye.copy(), eye.copy()
    for order in range(1, 19):
        term = term @ x / order
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def _square(name: str, value, n: int | None) -> np.ndarray:
    a = np.asarray(value)
    if a.dtype.kind not in "iuf":
        raise ParameterError(f"{name} must be a real square matrix, got {value!r}")
    a = np.atleast_2d(a.astype(float))
    if a.ndim != 2 or a.shape[0] != a.shape[1] or (n is not None and a.shape[0] != n):
        expected = f"({n}, {n})" if n is not None else "square"
        raise ParameterError(f"{name} must have shape {expected}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ParameterError(f"{name} must be finite")
    scale = np.abs(a).max()
    if np.abs(a - a.T).max() > 1e-9 * (scale + 1e-300):
        raise ParameterError(f"{name} must be symmetric (Lagrange's equations give symmetric matrices, eq. 5.237)")
    return 0.5 * (a + a.T)


class MDOF:
    """A linear n-DOF system ``M q'' + C q' + K q = f(t)``.

    Parameters
    ----------
    M : (n, n) array_like
        Mass matrix, symmetric positive definite [kg, kg m^2].
    C : (n, n) array_like or None
        Damping matrix, symmetric positive semi-definite [N s/m, N m s/rad] (None: undamped).
    K : (n, n) array_like
        Stiffness matrix, symmetric positive semi-definite [N/m, N m/rad].
    coordinates : sequence of str, optional
        Names of the coordinates (default ``q0, q1, ...``).

    Raises
    ------
    ParameterError
        If a matrix is not square of the same size, not symmetric, or ``M`` is not positive definite, or ``C``,
        ``K`` have a negative eigenvalue (beyond round-off).

    Examples
    --------
    >>> import numpy as np
    >>> from vv_mujoco.mdof import MDOF
    >>> sys = MDOF(np.diag([375.0, 45.0]), None, [[20e3, -20e3], [-20e3, 220e3]])
    >>> [round(f, 3) for f in sys.modes().freq_hz]
    [1.108, 11.134]
    """

    def __init__(self, M, C, K, *, coordinates=None):
        self.M = _square("M", M, None)
        n = self.M.shape[0]
        self.K = _square("K", K, n)
        self.C = np.zeros((n, n)) if C is None else _square("C", C, n)
        if np.linalg.eigvalsh(self.M).min() <= 0:
            raise ParameterError("M must be positive definite (every coordinate needs mass or inertia)")
        for name in ("C", "K"):
            a = getattr(self, name)
            if np.linalg.eigvalsh(a).min() < -1e-9 * (np.abs(a).max() + 1e-300):
                raise ParameterError(f"{name} must be positive semi-definite (a passive system)")
        self.coordinates = tuple(coordinates) if coordinates is not None else tuple(f"q{i}" for i in range(n))
        if len(self.coordinates) != n:
            raise ParameterError(f"coordinates must name {n} coordinates, got {len(self.coordinates)}")

    @property
    def n(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    # --------------------------------------------------------------------------------------------------- modes
    def modes(self) -> UndampedModes:
        """Undamped natural frequencies and mass-normalized mode shapes (``scipy.linalg.eigh(K, M)``).

        Each shape's largest-magnitude entry is made positive.
        """
        w2, U = scipy.linalg.eigh(self.K, self.M)
        w2 = np.clip(w2, 0.0, None)
        U = U * np.sign(U[np.argmax(np.abs(U), axis=0), np.arange(self.n)])
        omega = np.sqrt(w2)
        modal_c = np.diag(U.T @ self.C @ U)
        with np.errstate(divide="ignore", invalid="ignore"):
            zeta = np.where(omega > 0, modal_c / (2 * omega), np.inf)
        return UndampedModes(omega / (2 * np.pi), omega, U, zeta)

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies [Hz], ascending."""
        return self.modes().freq_hz

    def is_proportional(self, rtol: float = 1e-9) -> bool:
        """Whether the damping is classical: ``C M^-1 K = K M^-1 C`` (Caughey & O'Kelly 1965), so that the
        undamped modes also diagonalize ``C``."""
        Minv = np.linalg.inv(self.M)
        a, b = self.C @ Minv @ self.K, self.K @ Minv @ self.C
        return bool(np.abs(a - b).max() <= rtol * (np.abs(a).max() + np.abs(b).max() + 1e-300))

    def state_matrix(self) -> np.ndarray:
        """``A`` of ``x' = A x`` with ``x = [q, q']``: ``[[0, I], [-M^-1 K, -M^-1 C]]``."""
        n = self.n
        Minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])

    def damped_modes(self) -> DampedModes:
        """Damped eigenvalues and complex mode shapes of :meth:`state_matrix`."""
        lam, vec = np.linalg.eig(self.state_matrix())
        keep = lam.imag >= -1e-12 * np.maximum(np.abs(lam), 1e-300)
        lam, vec = lam[keep], vec[: self.n, keep]
        order = np.lexsort((lam.imag, np.abs(lam)))
        lam, vec = lam[order], vec[:, order]
        vec = vec / vec[np.argmax(np.abs(vec), axis=0), np.arange(vec.shape[1])]
        mag = np.abs(lam)
        with np.errstate(divide="ignore", invalid="ignore"):
            zeta = np.where(mag > 0, -lam.real / mag, np.nan)
        return DampedModes(lam, mag / (2 * np.pi), lam.imag / (2 * np.pi), zeta, vec)

    # ---------------------------------------------------------------------------------------------- responses
    def _vector(self, name, value) -> np.ndarray:
        v = np.asarray(value, dtype=float).ravel() if np.ndim(value) else np.full(self.n, float(value))
        if v.shape != (self.n,) or not np.isfinite(v).all():
            raise ParameterError(f"{name} must be {self.n} finite numbers, got {value!r}")
        return v

    @staticmethod
    def _times(t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if not (np.isfinite(t).all() and (t >= 0).all() and (np.diff(t) >= 0).all()):
            raise ParameterError("t must be finite, non-negative and non-decreasing times [s]")
        return t

    def free_response(self, t, q0, v0) -> np.ndarray:
        """Free vibration ``q(t)`` from ``q(0) = q0``, ``q'(0) = v0``: ``x(t) = e^{A t} x(0)`` exactly.

        Parameters
        ----------
        t : array_like
            Non-decreasing times [s], >= 0.
        q0, v0 : array_like
            Initial displacements [m, rad] and velocities [m/s, rad/s] (n each).

        Returns
        -------
        numpy.ndarray
            Displacements, shape ``(len(t), n)``.
        """
        t = self._times(t)
        x = np.concatenate([self._vector("q0", q0), self._vector("v0", v0)])
        A = self.state_matrix()
        out = np.empty((t.size, self.n))
        steps = np.diff(t, prepend=0.0)
        maps = {}
        state = x
        for k, h in enumerate(steps):
            key = round(h, 15)
            if key not in maps:
                maps[key] = expm(A * h)
            state = maps[key] @ state
            out[k] = state[: self.n]
        return out

    def frf(self, freq_hz, force=None) -> np.ndarray:
        """Receptance ``H(w) = (K - w^2 M + i w C)^-1`` [m/N], or the complex response to the force amplitudes.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].
        force : array_like, optional
            Complex force amplitudes F (n,) [N, N m]: the steady response to ``Re(F e^{i w t})`` is
            ``Re(H F e^{i w t})``.

        Returns
        -------
        numpy.ndarray
            ``(nf, n, n)`` receptance, or ``(nf, n)`` complex displacement amplitudes when ``force`` is given.
        """
        w = 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))[:, None, None]
        Z = self.K[None] - w**2 * self.M[None] + 1j * w * self.C[None]
        if force is None:
            return np.linalg.inv(Z)
        F = np.asarray(force, dtype=complex).ravel()
        if F.shape != (self.n,):
            raise ParameterError(f"force must have {self.n} amplitudes, got shape {np.shape(force)}")
        return np.linalg.solve(Z, np.broadcast_to(F, (w.shape[0], self.n))[..., None])[..., 0]

    def base_frf(self, freq_hz, kr, cr=None) -> np.ndarray:
        """Response per unit base (road) displacement entering as ``f = kr y + cr y'`` [N/m, N s/m]:
        ``H (kr + i w cr)``.

        Returns the complex coordinate amplitudes per metre of base motion, shape ``(nf, n)``.
        """
        kr = self._vector("kr", kr)
        cr = np.zeros(self.n) if cr is None else self._vector("cr", cr)
        w = 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))
        Z = self.K[None] - w[:, None, None] ** 2 * self.M[None] + 1j * w[:, None, None] * self.C[None]
        return np.linalg.solve(Z, (kr[None] + 1j * w[:, None] * cr[None])[..., None])[..., 0]

    def forced_response(self, t, force, q0=None, v0=None) -> np.ndarray:
        """Response to a sampled force history, exact for forces linear between samples (first-order hold).

        Parameters
        ----------
        t : array_like
            Uniformly spaced times [s], >= 0, starting at the initial time.
        force : array_like
            Forces [N, N m] at the times ``t``, shape ``(len(t), n)`` (or ``(len(t),)`` for n = 1).
        q0, v0 : array_like, optional
            Initial state (default rest).

        Returns
        -------
        numpy.ndarray
            Displacements ``(len(t), n)``.

        Notes
        -----
        With ``x = [q, q']``, ``x' = A x + B f``, ``B = [0; M^-1]``, one step of length h maps
        ``x_{k+1} = Phi x_k + Gamma_0 f_k + Gamma_1 (f_{k+1} - f_k)``, the blocks of
        ``expm([[A, B, 0], [0, 0, I/h], [0, 0, 0]] h)``.
        """
        t = self._times(t)
        F = np.asarray(force, dtype=float).reshape(t.size, -1)
        if F.shape[1] != self.n or not np.isfinite(F).all():
            raise ParameterError(f"force must be finite, shape ({t.size}, {self.n}), got {np.shape(force)}")
        if t.size > 1:
            h = t[1] - t[0]
            if h <= 0 or np.abs(np.diff(t) - h).max() > 1e-9 * max(h, t[-1]):
                raise ParameterError("t must be uniformly spaced for forced_response")
        n = self.n
        A = self.state_matrix()
        B = np.vstack([np.zeros((n, n)), np.linalg.inv(self.M)])
        x = np.concatenate([np.zeros(n) if q0 is None else self._vector("q0", q0),
                            np.zeros(n) if v0 is None else self._vector("v0", v0)])
        out = np.empty((t.size, n))
        out[0] = x[:n]
        if t.size == 1:
            return out
        big = np.zeros((4 * n, 4 * n))
        big[: 2 * n, : 2 * n] = A
        big[: 2 * n, 2 * n: 3 * n] = B
        big[2 * n: 3 * n, 3 * n:] = np.eye(n) / h
        E = expm(big * h)
        Phi, G0, G1 = E[: 2 * n, : 2 * n], E[: 2 * n, 2 * n: 3 * n], E[: 2 * n, 3 * n:]
        for k in range(t.size - 1):
            x = Phi @ x + G0 @ F[k] + G1 @ (F[k + 1] - F[k])
            out[k + 1] = x[:n]
        return out


def chain(masses, springs, dampers=None, *, coordinates=None) -> MDOF:
    """A chain of masses joined by springs (and dampers), Example 38 of Jazar & Marzbani (2024).

    ``ground - k_1 - m_1 - k_2 - m_2 - ... - m_n [- k_{n+1} - ground]``: with ``n`` springs the last mass is free,
    with ``n + 1`` it is tied to a second wall. ``k_ii = k_i + k_{i+1}``, ``k_{i,i+1} = -k_{i+1}`` (eqs.
    5.261-5.264), the same pattern for the dampers.

    Parameters
    ----------
    masses : sequence of float
        ``m_1 .. m_n`` [kg], > 0.
    springs : sequence of float
        ``k_1 .. k_n`` or ``k_1 .. k_{n+1}`` [N/m], >= 0.
    dampers : sequence of float, optional
        Same length as ``springs`` [N s/m], >= 0 (default none).
    coordinates : sequence of str, optional

    References
    ----------
    Jazar & Marzbani (2024), Examples 26, 30 and 38 (eqs. 5.54, 5.253-5.264).
    """
    m = np.asarray(masses, dtype=float).ravel()
    k = np.asarray(springs, dtype=float).ravel()
    c = np.zeros_like(k) if dampers is None else np.asarray(dampers, dtype=float).ravel()
    n = m.size
    if n < 1 or not (np.isfinite(m).all() and (m > 0).all()):
        raise ParameterError("masses must be one or more finite numbers > 0 kg")
    if k.size not in (n, n + 1) or not (np.isfinite(k).all() and (k >= 0).all()):
        raise ParameterError(f"springs must be {n} or {n + 1} finite numbers >= 0 N/m, got {k.size}")
    if c.shape != k.shape or not (np.isfinite(c).all() and (c >= 0).all()):
        raise ParameterError(f"dampers must be {k.size} finite numbers >= 0 N s/m")

    def matrix(e):
        out = np.zeros((n, n))
        out[0, 0] += e[0]  # element 1 ties the first mass to the ground
        for i in range(1, n):  # element i + 1 joins masses i and i + 1
            out[i - 1:i + 1, i - 1:i + 1] += e[i] * np.array([[1.0, -1.0], [-1.0, 1.0]])
        if e.size == n + 1:
            out[-1, -1] += e[n]  # the last element ties the last mass to the second wall
        return out

    return MDOF(np.diag(m), matrix(c), matrix(k), coordinates=coordinates)
