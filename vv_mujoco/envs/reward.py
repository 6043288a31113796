"""The reward of a suspension environment: named terms computed from a control period's signals.

Every term is a cost (the reward is minus their sum), averaged over the physics steps of the control period and,
for per-corner signals, over the corners (the Rewards table of :mod:`vv_mujoco.envs.suspension`):

* ``comfort``: ``w_body_accel <a^2>``, ``a`` the CG heave acceleration [m/s^2], ISO 2631-1 Wk weighted (the
  environment's filter at the physics rate) or raw (``weighting = "none"``);
* ``pitch``, ``roll``: ``w <accel^2>`` [rad/s^2];
* ``travel``: ``w mean_c <e^2>``, ``e = max(|x| / x_stop - s, 0) / (1 - s)``, ``s`` the soft limit over the bump
  stop (``(x / x_stop)^2`` without one);
* ``tire_load``: ``w mean_c <((F_tire - F_static) / F_static)^2>``;
* ``force``: ``w mean_c <(F / force_limit)^2>``; ``power``: ``w mean_c <|F v|> / (force_limit x 1 m/s)``;
* ``action_rate``: ``w mean_c (a - a_prev)^2``;
* ``penalty``: charged for a bump-stop strike, and for every remaining step when an episode terminates.

:class:`Reward` declares the signals it needs (columns of the environment's signal map) and turns a batch of
control periods into the terms, one row per car, by name (:data:`TERMS`).

With ``kind = "lq"`` the terms are those of the LQR's cost instead (:class:`vv_mujoco.control.LQR`, weights
``[reward.lq]``), per physics step and summed over the corners: ``comfort`` ``w <a^2>`` (raw), ``pitch``, ``roll``
as above, ``travel`` ``w sum_c <x_c^2>`` [m^2], ``tire_load`` ``w sum_c <d_c^2>`` with the tire deflection
``d = (F_tire - F_static) / kt`` [m], ``force`` ``w sum_c <F_c^2>`` [N^2]. The mean reward per step of an episode
is then minus the time average of that cost, whose expectation under the LQR is ``LQR.expected_cost``.
"""

from __future__ import annotations

import numpy as np

from ..params import GRAVITY

__all__ = ["TERMS", "Reward"]

TERMS = ("comfort", "pitch", "roll", "travel", "tire_load", "force", "power", "action_rate", "penalty")
"""The reward terms; ``info["reward_<term>"]`` holds each (<= 0), and the reward is their sum."""


class Reward:
    """The reward terms of a spec on a plant.

    Parameters
    ----------
    config : EnvConfig
        The validated spec (its reward weights, limits and actuator).
    signals : SignalMap
        The environment's signal map; the reward adds its columns to it.
    plant : Plant
        The car (its sensors, equilibrium lengths and static tire loads).

    Attributes
    ----------
    index : dict
        Column of each term in the rows :meth:`terms` returns (the order of :data:`TERMS`).
    """

    def __init__(self, config, signals, plant):
        rew, limits, act = config.reward, config.limits, config.actuator
        nc, fs = plant.nc, config.frame_skip
        self.index = {name: i for i, name in enumerate(TERMS)}
        self.costs = np.array([i for name, i in self.index.items() if name != "penalty"])  # zeroed on a divergence
        self.x_stop, self.fs, self.nc = limits.bump_stop, fs, nc
        self.weighted = rew.weighting == "Wk"
        cg = plant.s_accel.start + 2
        self.cg = signals.add("cg_accel", [cg], 1.0, GRAVITY)
        self.travel = signals.add("travel", plant.s_length, 1.0 / self.x_stop, "length_eq")
        lq = rew.kind == "lq"
        tire = signals.add(*(("tire_deflection", plant.s_tire, "1/tire_stiffness") if lq else
                             ("tire_load", plant.s_tire, "1/static_tire_force")), "static_tire_force")
        self.force = self.rate = None
        if act.active:
            self.force = signals.add("force", plant.s_active, 1.0 / act.force_limit, 0.0)
            if rew.power > 0:
                self.rate = signals.add("travel_rate", plant.measured["travel_rate"], 1.0, 0.0)
        if lq:
            quadratic = self._lq_terms(rew.lq, tire, act.force_limit)
        else:
            quadratic = {"travel": (self.travel, rew.travel / (nc * fs)),
                         "tire_load": (tire, rew.tire_load / (nc * fs))}
            if not self.weighted:
                quadratic["comfort"] = (self.cg, rew.body_accel / fs)
            if act.active:
                quadratic["force"] = (self.force, rew.force / (nc * fs))
        for term, axis in (("pitch", 1), ("roll", 0)):
            weight = rew.lq[f"{term}_accel"] if rew.kind == "lq" else getattr(rew, f"{term}_accel")
            if weight > 0 and term in plant.layout.dofs:
                column = signals.add(f"{term}_accel", [plant.s_angacc.start + axis], 1.0, 0.0)
                quadratic[term] = (column, weight / fs)
        self._quadratic = quadratic
        self.soft = rew.travel_soft_limit / self.x_stop
        self.w_comfort = rew.body_accel / fs
        self.w_travel = rew.travel / (nc * fs)
        self.w_power = rew.power / (nc * fs)
        self.w_rate = rew.action_rate / nc
        self.penalty = limits.penalty
        self.G = None

    def _lq_terms(self, lq: dict, deflection: slice, force_limit: float) -> dict:
        """``kind = "lq"``: the LQR's cost ``w_a a^2 + sum_c (w_s x_c^2 + w_t d_c^2 + w_u F_c^2)`` per physics step
        (raw CG acceleration [m/s^2], travel [m], tire deflection ``(F_tire - F_static) / kt`` [m], the columns
        ``deflection``, force [N]), summed over the corners as :class:`vv_mujoco.control.LQR` weighs them."""
        fs = self.fs
        return {"comfort": (self.cg, lq["body_accel"] / fs),
                "travel": (self.travel, lq["suspension_travel"] * self.x_stop**2 / fs),
                "tire_load": (deflection, lq["tire_deflection"] / fs),
                "force": (self.force, lq["force"] * force_limit**2 / fs)}

    def bind(self, ncolumns: int) -> None:
        """Build the weights of the quadratic terms once the signal map is complete: ``G`` maps the flattened squares
        of a period's signals, (fs x ncolumns), to the terms."""
        g = np.zeros((ncolumns, len(TERMS)))
        for term, (columns, weight) in self._quadratic.items():
            if term == "travel" and self.soft > 0.0:
                continue  # the soft-limited travel is not a plain square
            g[columns, self.index[term]] = weight
        self.G = np.ascontiguousarray(np.tile(g, (self.fs, 1)))

    def terms(self, Z: np.ndarray, weighted: np.ndarray | None, action_change: np.ndarray | None, work: dict):
        """The cost terms (n, len(TERMS)) of a batch of control periods, before the penalty; with the sum of squares of
        the comfort signal over each period (n,) and the largest squared travel over the bump stop (n,).

        Parameters
        ----------
        Z : (n, fs, ncolumns) float
            The periods' signals (:class:`SignalMap` columns) at every physics step.
        weighted : (n, fs) float or None
            The Wk-weighted CG acceleration of each step [m/s^2] (None without the weighting).
        action_change : (n, nc) float or None
            ``a - a_prev`` of each car (None when the action-rate term is off).
        work : dict
            Buffers ``Zsq`` (like ``Z``) and ``terms`` (n, 1, len(TERMS)).
        """
        n = Z.shape[0]
        Zsq = np.multiply(Z, Z, out=work["Zsq"])
        out = np.matmul(Zsq.reshape(n, 1, -1), self.G, out=work["terms"])[:, 0]  # per car: bits independent of n
        if self.weighted:
            accel_sq = np.einsum("ij,ij->i", weighted, weighted)
            out[:, self.index["comfort"]] = self.w_comfort * accel_sq
        else:
            accel_sq = Zsq[:, :, self.cg.start].sum(axis=1)
        travel_sq = Zsq[:, :, self.travel].max(axis=(1, 2))
        if self.soft > 0.0:
            e = np.maximum(np.abs(Z[:, :, self.travel]) - self.soft, 0.0) / (1.0 - self.soft)
            out[:, self.index["travel"]] = self.w_travel * (e * e).sum(axis=(1, 2))
        if self.rate is not None:
            out[:, self.index["power"]] = self.w_power * np.abs(Z[:, :, self.force] * Z[:, :, self.rate]).sum(
                axis=(1, 2))
        if action_change is not None:
            out[:, self.index["action_rate"]] = self.w_rate * (action_change * action_change).sum(axis=1)
        return out, accel_sq, travel_sq
