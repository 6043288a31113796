"""The ISO 2631-1 Wk weighting as a state-space filter stepped a whole control period at a time.

The reward's weighted body acceleration uses the digital filter of :func:`vv_mujoco.metrics.weighting_sos` at the
physics rate, so it is the same filter as the episode's ``a_w`` metric. Over one control period of ``n`` physics
steps the filter is linear in its state and the period's inputs, so one small matrix product gives the ``n``
outputs and the next state (no per-sample Python loop).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.signal

__all__ = ["ChunkFilter"]


def _cascade(sos: np.ndarray):
    """State space (A, B, C, D) of second-order sections in series (``y[k] = C x[k] + D u[k]``)."""
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for row in sos:
        a2, b2, c2, d2 = scipy.signal.tf2ss(row[:3], row[3:])
        n1, n2 = A.shape[0], a2.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [b2 @ C, a2]])
        B = np.vstack([B, b2 @ D])
        C = np.hstack([d2 @ C, c2])
        D = d2 @ D
    return A, B, C, D


class ChunkFilter:
    """A digital filter given as SOS, advanced ``steps`` samples per call.

    ``F @ [u; x] = [y; x_next]`` with ``u`` the ``steps`` inputs and ``x`` the filter state; the state starts at
    rest (zero), like :func:`scipy.signal.sosfilt`.

    Parameters
    ----------
    sos : numpy.ndarray
        (n_sections, 6) second-order sections.
    steps : int
        Samples per call.
    """

    def __init__(self, sos: np.ndarray, steps: int):
        A, B, C, D = _cascade(np.asarray(sos, dtype=float))
        n = A.shape[0]
        powers = [np.eye(n)]
        for _ in range(steps):
            powers.append(A @ powers[-1])
        Ox = np.vstack([C @ powers[j] for j in range(steps)])
        Tu = np.zeros((steps, steps))
        for i in range(steps):
            Tu[i, i] = D[0, 0]
            for j in range(i):
                Tu[i, j] = (C @ powers[i - j - 1] @ B)[0, 0]
        Bx = np.hstack([powers[steps - 1 - j] @ B for j in range(steps)])
        self.matrix = np.block([[Tu, Ox], [Bx, powers[steps]]])
        self.order = n
        self.steps = steps
        # input-normal coordinates: unit covariance of the state for a unit white input (x_n = T x)
        gramian = scipy.linalg.solve_discrete_lyapunov(A, B @ B.T)
        self.input_normal = np.linalg.inv(np.linalg.cholesky(0.5 * (gramian + gramian.T)))
