"""Analysis and design tools of Jazar & Marzbani, *Vehicle Vibrations* (Springer 2024), one module per concept.

* :mod:`~vv_mujoco.design.families`: the 1/8 car over ``(wn, zeta)`` and the quarter car over ``(ks, cs)``,
  vectorized over designs (closed-form FRFs and state spaces).
* :mod:`~vv_mujoco.design.rms`: RMS optimization under a road spectrum (§8.4, §9): design charts, the comfort-optimal
  damping, the optimal design curve (least RMS acceleration for each RMS travel);
* :mod:`~vv_mujoco.design.white`: closed forms for white road velocity (its intensity, quarter-car variances).
* :mod:`~vv_mujoco.design.time_response`: the same on a bump, peak acceleration against peak travel (§8.5).
* :mod:`~vv_mujoco.design.invariant`: natural and invariant frequencies of the quarter car (§9.4).
* :mod:`~vv_mujoco.design.absorber`: Frahm's absorber with Den Hartog's tuning (§9.5), and the M, C, K of body +
  absorber, quarter car + absorber and quarter car + seat (Example 37).
* :mod:`~vv_mujoco.design.flat_ride`: flat ride tuning of the bicycle car (ch. 13): uncoupling, dynamic index,
  Olley's rules, the catch-up of the rear and the flat-ride speed, linear and (simulated) nonlinear dampers.
* :mod:`~vv_mujoco.design.springs`: spring and damper calculators (ch. 1 and 4).
* :mod:`~vv_mujoco.design.cli`: the ``vv-mujoco design`` commands; their figures are drawn by :mod:`vv_mujoco.plots`.

The generic n-DOF tools are in :mod:`vv_mujoco.mdof` and the chapter-6 one-DOF additions (Coulomb friction, ramp and
polynomial inputs, exact settling time, step identification) in :mod:`vv_mujoco.sdof`. Everything here but
:func:`~vv_mujoco.design.flat_ride.simulated_residual_pitch` and :func:`~vv_mujoco.design.rms.simulated_design_chart`
is analytic and never imports MuJoCo. SI units; the sign convention of :mod:`vv_mujoco.params`.
"""

from . import absorber, families, flat_ride, invariant, rms, springs, time_response, white
from .absorber import (absorber_frf, absorber_system, den_hartog, quarter_car_with_absorber, quarter_car_with_seat,
                       tune_absorber)
from .families import OneEighthFamily, QuarterCarFamily
from .flat_ride import (catch_up_speed, catch_up_time, coupling, dynamic_index, flat_ride_speed, olley_criteria,
                        pitch_response, residual_pitch, ride_frequencies, simulated_residual_pitch, uncoupled_rear_rate)
from .invariant import invariant_frequencies, natural_frequencies
from .rms import (DesignChart, DesignCurve, comfort_optimal_damping, design_chart, design_curve, grid_design_curve,
                  simulated_design_chart)
from .time_response import bump_design_chart, bump_design_curve, bump_response
from .white import quarter_car_white_variances, white_velocity_intensity, white_velocity_road

__all__ = ["absorber", "families", "flat_ride", "invariant", "rms", "springs", "time_response", "white",
           "OneEighthFamily", "QuarterCarFamily", "DesignChart", "DesignCurve", "design_chart", "design_curve",
           "grid_design_curve", "simulated_design_chart", "comfort_optimal_damping", "quarter_car_white_variances",
           "white_velocity_intensity", "white_velocity_road", "bump_response", "bump_design_chart",
           "bump_design_curve", "natural_frequencies", "invariant_frequencies", "den_hartog", "tune_absorber",
           "absorber_frf", "absorber_system", "quarter_car_with_absorber", "quarter_car_with_seat", "coupling",
           "uncoupled_rear_rate", "dynamic_index", "ride_frequencies", "olley_criteria", "catch_up_time",
           "catch_up_speed", "pitch_response", "residual_pitch", "flat_ride_speed", "simulated_residual_pitch"]
