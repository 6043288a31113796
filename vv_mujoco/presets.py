"""Documented parameter sets, each with its source. Every function returns a new, validated parameter object.

Published sets are cited with their source; "typical" sets sit inside the passenger-car ranges of Gillespie,
*Fundamentals of Vehicle Dynamics* (SAE, 1992) and Wong, *Theory of Ground Vehicles* (Wiley, 4th ed. 2008): sprung
mass 250-450 kg and unsprung mass 30-60 kg per corner, body 1-1.5 Hz, wheel hop 10-12 Hz, tire 150-250 kN/m,
damping ratio 0.2-0.4.
"""

from __future__ import annotations

from .params import BicycleCar, Corner, FullCar, HalfCar, OneEighthCar, QuarterCar

__all__ = ["passenger_quarter_car", "mathworks_quarter_car", "bus_quarter_car", "golden_car", "one_eighth_car",
           "jazar_full_car", "jazar_bicycle_car", "jazar_half_car"]


def passenger_quarter_car() -> QuarterCar:
    """A typical passenger-car corner: ms 375 kg, mu 45 kg, ks 20 kN/m, cs 1.5 kN s/m, kt 200 kN/m.

    Body bounce 1.11 Hz, wheel hop 11.1 Hz (undamped). A typical set inside the passenger-car ranges of Gillespie
    (1992) and Wong (2008); the test car of the MuJoCo tire measurements in ``docs/contact_tire.md``.
    """
    return QuarterCar(ms=375.0, mu=45.0, ks=20e3, cs=1.5e3, kt=200e3)


def mathworks_quarter_car() -> QuarterCar:
    """MathWorks Robust Control Toolbox example "Robust Control of an Active Suspension"
    (https://www.mathworks.com/help/robust/examples/robust-control-of-an-active-suspension.html): ms 300, mu 60 kg,
    ks 16 kN/m, cs 1 kN s/m, kt 190 kN/m (also used by many public RL suspension environments)."""
    return QuarterCar(ms=300.0, mu=60.0, ks=16e3, cs=1e3, kt=190e3)


def bus_quarter_car() -> QuarterCar:
    """The bus quarter car of the University of Michigan Control Tutorials for MATLAB and Simulink (CTMS),
    "Suspension: System Modeling" (https://ctms.engin.umich.edu): ms 2500, mu 320 kg, ks 80 kN/m, cs 350 N s/m,
    kt 500 kN/m, tire damping 15020 N s/m."""
    return QuarterCar(ms=2500.0, mu=320.0, ks=80e3, cs=350.0, kt=500e3, ct=15020.0)


def golden_car() -> QuarterCar:
    """The IRI Golden Car per unit sprung mass (Sayers et al. 1986, World Bank TP 45/46; ASTM E1926):
    ks/ms = 63.3 1/s^2, cs/ms = 6.0 1/s, kt/ms = 653 1/s^2, mu/ms = 0.15."""
    return QuarterCar(ms=1.0, mu=0.15, ks=63.3, cs=6.0, kt=653.0)


def one_eighth_car() -> OneEighthCar:
    """The 1/8 car of :func:`passenger_quarter_car` (a typical set in the ranges of Gillespie 1992 and Wong 2008):
    its sprung mass on its suspension with a rigid tire."""
    q = passenger_quarter_car()
    return OneEighthCar(m=q.ms, k=q.ks, c=q.cs)


def jazar_full_car() -> FullCar:
    """Full car of Jazar (2017), *Vehicle Dynamics: Theory and Application*, 3rd ed., Springer, Example 508, as
    transcribed in a public MATLAB script of the example (not checked against the printed book): m 840 kg, Ix 820,
    Iy 1100 kg m^2, a1 1.4, a2 1.47 m, b1 0.7, b2 0.75 m; front corners mu 53 kg, ks 10 kN/m; rear mu 76 kg,
    ks 13 kN/m; kt 200 kN/m; anti-roll bar 10 kN m/rad (front). One departure: the transcription's 5 kN s/m
    dampers overdamp the body (damping ratio about 1.7), so this preset uses 1 kN s/m per corner (damping ratios:
    body modes 0.18-0.36, wheel hop 0.13-0.16)."""
    front = Corner(mu=53.0, ks=10e3, cs=1e3, kt=200e3)
    rear = Corner(mu=76.0, ks=13e3, cs=1e3, kt=200e3)
    return FullCar(m=840.0, Ix=820.0, Iy=1100.0, a1=1.4, a2=1.47, b1=0.7, b2=0.75, front_left=front,
                   front_right=front, rear_left=rear, rear_right=rear, k_roll_front=10e3)


def jazar_bicycle_car() -> BicycleCar:
    """The bicycle car of :func:`jazar_full_car` (Jazar 2017, Example 508): each axle's two corners summed into
    one."""
    f = jazar_full_car()
    return BicycleCar(m=f.m, Iy=f.Iy, a1=f.a1, a2=f.a2, front=f.front_left.scaled(2), rear=f.rear_left.scaled(2))


def jazar_half_car() -> HalfCar:
    """The front half car of :func:`jazar_full_car` (Jazar 2017, Example 508): the front axle with its share
    ``a2 / (a1 + a2)`` of the sprung mass and roll inertia."""
    f = jazar_full_car()
    share = f.a2 / (f.a1 + f.a2)
    return HalfCar(m=f.m * share, Ix=f.Ix * share, b1=f.b1, b2=f.b2, left=f.front_left, right=f.front_right,
                   k_roll=f.k_roll_front)
