"""Closed-form responses of the one-degree-of-freedom oscillator m x'' + c x' + k x = f.

Every function works with the natural frequency ``wn = sqrt(k/m)`` [rad/s] and the damping ratio
``zeta = c / (2 sqrt(k m))`` (Jazar & Marzbani (2024), eqs. 6.3-6.5), so the same formulas serve any (m, c, k).

* :func:`damping_class` and :func:`free_response`: free vibration in each damping regime, including negative damping
  (ch. 6, eqs. 6.1-6.47 and 6.198-6.211).
* :func:`step_response` and :func:`step_metrics`: response to a suddenly applied constant force and the rise time,
  peak time, peak, overshoot and settling time of Example 66 (section 6.3, eqs. 6.562-6.590).
* :func:`transmissibility`: steady-state complex frequency responses for forced, base, eccentric and eccentric-base
  excitation. The book's chapter 7 is not in the available text, so these are the standard results, with the
  eccentric-base case built on the book's eq. 5.191.
* :func:`log_decrement`: the exact logarithmic decrement per period (the book's eq. 2.6 gives only the small-damping
  approximation ``2 pi zeta``).

* :func:`coulomb_stops` and :func:`coulomb_free_response`: free vibration with dry friction (:mod:`.coulomb`).
* :func:`polynomial_response` and :func:`ramp_response`: polynomial and ramp forces, Example 67 (:mod:`.inputs`).
* :func:`settling_time` and :func:`identify_step`: the exact settling time and ``zeta``, ``wn`` from a measured step
  response (:mod:`.identification`).

The package uses numpy (and scipy for the identification); it never imports MuJoCo.

References
----------
R. N. Jazar and H. Marzbani, *Vehicle Vibrations: Linear and Nonlinear Analysis, Optimization, and Design*,
Springer, 2024.
"""

from .coulomb import coulomb_free_response, coulomb_stops
from .identification import identify_step, settling_time
from .inputs import polynomial_response, ramp_response
from .responses import (DAMPING_CLASSES, TRANSMISSIBILITY_KINDS, damping_class, free_motion, free_response,
                        log_decrement, step_metrics, step_response, transmissibility)

__all__ = [
    "DAMPING_CLASSES",
    "TRANSMISSIBILITY_KINDS",
    "damping_class",
    "free_response",
    "free_motion",
    "step_response",
    "step_metrics",
    "transmissibility",
    "log_decrement",
    "coulomb_stops",
    "coulomb_free_response",
    "polynomial_response",
    "ramp_response",
    "settling_time",
    "identify_step",
]
