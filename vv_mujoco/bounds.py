"""The bounds every vehicle is checked against at construction, so that the analytic twin and the reference solution
stay computable and meaningful for any parameter set that is accepted.

Each field is first checked on its own (a finite number, > 0 or >= 0, in its unit: :mod:`vv_mujoco._checks`). A
vehicle is then checked as a whole, because no value is wrong on its own: ``kt = 1e-12 N/m`` is a "positive
stiffness", yet under a 4 kN wheel load it is a tire deflection of 4e15 m and a stiffness matrix that float64 holds as
singular. The bounds are ratios of like quantities, the static deflections under gravity, and a window of absolute
scale, each with its reason:

* :data:`RATIO_LIMIT` (1e4): every ratio of like quantities of one vehicle, both ways: the unsprung mass over the
  sprung mass its corner carries, the tire over the suspension stiffness, a bump-stop slope over the spring's, a
  knee's slope ratio, the anti-roll bar over the springs it couples, the dynamic indices ``Iy / (m a1 a2)`` and
  ``Ix / (m b1 b2)``, ``a1 / a2`` and ``b1 / b2``; and the spread of the twin's undamped natural frequencies,
  ``f_max / f_min``. Why 1e4: the twin solves ``K x = f`` and the eigenproblem ``K phi = omega^2 M phi``.
  A symmetric eigensolver finds every ``omega^2`` to an absolute error of about ``eps omega_max^2`` (``eps = 2.2e-16``),
  so the slowest mode carries a relative error of ``eps (f_max / f_min)^2``: 2.2e-8 at a spread of 1e4. The
  passenger quarter car with ``kt = 1e-12 N/m`` has a spread of 4.6e8, and float64 returns its slowest
  ``omega^2`` as 7.1e-15 instead of 2.4e-15 rad^2/s^2. Ratios of 1e4 in the inputs make spreads of that order, so no
  accepted vehicle loses more than half of float64's 16 digits. Real vehicles sit deep inside: unsprung over sprung
  mass 0.1-0.2, tire over spring stiffness 6-12, dynamic index 0.6-1.9, frequency spread 8-11 (the presets).
* :data:`MAX_DAMPED_SPREAD` (``RATIO_LIMIT**2``): the spread of the magnitudes of the damped eigenvalues (the state
  matrix A), for the same reason one power higher (A's eigenvalues are the ``omega``, not ``omega^2``, of a problem
  whose absolute error is ``eps |lambda|_max``).
* :data:`MAX_DAMPING_RATIO` (50): the damping ratio of every damping element against the oscillator it damps,
  ``c / (2 sqrt(k m))`` (the suspension against its spring and the reduced mass of body and wheel, the tire against
  its stiffness and the wheel; a damper law's steepest slope, friction's pre-yield slope, an MR damper's pre-yield
  damping, an EH damper at full current). An oscillator of damping ratio zeta has real poles ``omega (zeta +- sqrt(
  zeta^2 - 1))``, whose spread is about ``4 zeta^2``: 50 keeps it at :data:`RATIO_LIMIT`. Real dampers sit at 0.2-1.
* :data:`MAX_STATIC_DEFLECTION` (10 m): every spring's and tire's static deflection under the weight it carries,
  ``W / k = g / omega^2`` for the mass on it, hence an element frequency of at least 0.16 Hz. Passenger-car
  suspensions sag 0.1-0.3 m (body 1-1.5 Hz), soft air-sprung coaches up to about 0.5 m, tires 0.01-0.05 m. Both the
  simulator and the reference solution integrate absolute coordinates from the unloaded geometry, so their rounding
  and their relative tolerance act on the sag: ``rtol = 1e-10`` on 10 m is 1e-9 m, a 1e-7 share of a 1 cm bump; the
  4e15 m of ``kt = 1e-12 N/m`` leave no digit of the motion at all.
* :data:`MAX_FREQUENCY` (10 kHz): the highest undamped natural frequency of the twin. A lumped rigid-body model
  means nothing above the structural and acoustic modes of real components (tire belt and body panels from about 30 Hz,
  steel parts at a few kHz), and the twin's frequency grids reach 1e4 times beyond the fastest mode, which must stay
  far inside float64's range.
* :data:`MASS_RANGE` (1 g to 1000 t per mass) and :data:`LENGTH_RANGE` (1 mm to 1 km): the absolute scale. A gram
  is far below any laboratory model of a suspension (the per-unit-mass Golden Car has ms = 1 kg and mu = 0.15 kg)
  and a thousand tonnes above any road vehicle's corner (the largest haul trucks weigh under 1000 t in all). The
  simulator's absolute constants rely on this window (its contact-mode road bodies of 1e9 kg, its "unbounded" force
  of 1e12 N and its smallest force range of 1e-9 N, against weights of 1e-2 to 1e7 N), and lengths far from 1 m
  would make the rotational entries ``k a^2`` of K differ from the translational ones ``k`` by more than float64
  resolves next to the physics.
* Static loads: every tire must press on the road at rest (a tire cannot pull, so a non-positive load is an
  impossible equilibrium), with at least ``1 / RATIO_LIMIT`` of the mean corner load, so that the sign is not a
  rounding error; a bump stop's limits lie outside the static equilibrium by at least ``1 / RATIO_LIMIT`` of the
  spring's static compression (nearer, the stop is engaged at rest for any practical purpose and the linear twin,
  which leaves it out, describes no motion at all), within ``MAX_STATIC_DEFLECTION``, and the rebound limit within
  the spring's static compression.

Road spectra (:class:`~vv_mujoco.roads.RoadPSD`) have bounds of the same kind: :data:`MAX_ROAD_PSD` (1 m^3, four
times the mean of ISO 8608's roughest class H, 0.26 m^3), :data:`MAX_WAVINESS` (10; ISO 8608 fits w = 2 and measured
roads 1.5-3.5, while ``(n / n0)^-w`` over the 1e12 span of :data:`SPATIAL_FREQUENCY_RANGE` must stay far inside
float64) and :data:`SPATIAL_FREQUENCY_RANGE` (1e-6 to 1e6 cycle/m: wavelengths of 1 micrometre to 1000 km, for
``n0``, ``n_min`` and ``n_max``, and the sweep of :class:`~vv_mujoco.roads.SweptSine`). Road events
(:mod:`vv_mujoco.roads.events`) have heights of at most :data:`MAX_ROAD_HEIGHT` (10 m; curbs are 0.15 m, humps
0.1 m), lengths within :data:`ROAD_LENGTH_RANGE` (0.1 mm to 100 km) and grades within :data:`MAX_GRADE` (10, a
slope of 84 degrees), so that every height and slope they return is finite.

Where a check cannot name one field (a spread of frequencies comes from several), its message names the fields that
set the two frequencies. The checks run in the vehicles' ``__post_init__`` (:mod:`vv_mujoco.params`) and again in
:class:`~vv_mujoco.linear.LinearModel`, which the whole-vehicle checks use.
"""

from __future__ import annotations

__all__ = ["RATIO_LIMIT", "MAX_DAMPED_SPREAD", "MAX_DAMPING_RATIO", "MAX_STATIC_DEFLECTION", "MAX_FREQUENCY",
           "MASS_RANGE", "LENGTH_RANGE", "DAMPING_SPEED", "MAX_ROAD_PSD", "MAX_WAVINESS", "SPATIAL_FREQUENCY_RANGE",
           "MAX_ROAD_HEIGHT", "ROAD_LENGTH_RANGE", "MAX_GRADE"]

RATIO_LIMIT = 1e4
"""Largest ratio of two like quantities of one vehicle (either way), and of its highest to its lowest undamped natural
frequency [-]."""

MAX_DAMPED_SPREAD = RATIO_LIMIT**2
"""Largest ratio of the largest to the smallest damped eigenvalue magnitude of the twin's state matrix [-]."""

MAX_DAMPING_RATIO = 50.0
"""Largest damping ratio ``c / (2 sqrt(k m))`` of any damping element against the oscillator it damps [-]
(``4 zeta^2 = RATIO_LIMIT``)."""

MAX_STATIC_DEFLECTION = 10.0
"""Largest static deflection of a spring or tire under the weight it carries [m] (an element frequency of at least
``sqrt(g / 10 m) / 2 pi = 0.16 Hz``); also the largest bump-stop limit."""

MAX_FREQUENCY = 1e4
"""Highest undamped natural frequency of a vehicle [Hz]."""

MASS_RANGE = (1e-3, 1e6)
"""Smallest and largest mass of a vehicle [kg]: sprung mass, unsprung mass, 1/8-car mass."""

LENGTH_RANGE = (1e-3, 1e3)
"""Smallest and largest CG-to-axle and CG-to-track distance [m]."""

DAMPING_SPEED = 1.0
"""Travel rate [m/s] at which a quadratic damper coefficient ``b`` [N s^2/m^2] is compared as the damping ``b v``
[N s/m] (suspension travel rates on roads are up to about 1 m/s)."""

MAX_ROAD_PSD = 1.0
"""Largest ``Gd(n0)`` of a road displacement PSD [m^3] (ISO 8608 class H has a mean of 0.26 m^3)."""

MAX_WAVINESS = 10.0
"""Largest waviness exponent ``w`` of a road displacement PSD [-] (ISO 8608: 2)."""

SPATIAL_FREQUENCY_RANGE = (1e-6, 1e6)
"""Smallest and largest reference frequency and band limit of a road displacement PSD [cycle/m]."""

MAX_ROAD_HEIGHT = 10.0
"""Largest height, depth or amplitude of a road event [m]."""

ROAD_LENGTH_RANGE = (1e-4, 1e5)
"""Smallest and largest length, ramp length or wavelength of a road event [m]."""

MAX_GRADE = 10.0
"""Largest magnitude of a :class:`~vv_mujoco.roads.Ramp` grade [m/m]."""
