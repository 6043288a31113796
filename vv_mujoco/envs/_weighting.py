"""The ISO 2631-1 Wk weighting stepped a whole control period at a time: :class:`ChunkFilter`.

The filter lives with the other weighting filters in :mod:`vv_mujoco.metrics.weighting`; the environment uses the
digital filter of :func:`vv_mujoco.metrics.weighting_sos` at the physics rate, so its reward's weighted body
acceleration is the same filter as the episode's ``a_w`` metric.
"""

from ..metrics.weighting import ChunkFilter

__all__ = ["ChunkFilter"]
