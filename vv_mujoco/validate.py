"""Cross-validation of a MuJoCo model against its analytic twin and the ODE reference.

Each check returns plain numbers (relative errors and the values behind them), which the tests assert against the
acceptance bars and ``vv-mujoco validate`` prints as a table:

* :func:`check_static`: MuJoCo's static equilibrium (found by Newton on MuJoCo's own dynamics) vs ``K^-1 f_g``.
* :func:`check_eigenvalues`: ``mjd_transitionFD`` eigenvalues vs the twin's damped eigenvalues.
* :func:`check_frf`: steady sine dwells simulated in one batched rollout vs :meth:`LinearModel.frf`.
* :func:`check_bump`: a cosine bump vs :func:`~vv_mujoco.reference.reference_response` (solve_ivp).
* :func:`check_random_road`: RMS over a random ISO 8608 road vs :meth:`LinearModel.rms`.
* :func:`check_nonlinear`: any road, nonlinear elements and EH commands vs the solve_ivp reference (RMS and peak).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from .linear import LinearModel
from .params import element
from .reference import reference_response
from .roads import CosineBump, Profile, RoadPSD, Sine, sampled, welch_psd
from .sim import Simulator

__all__ = ["check_static", "check_eigenvalues", "check_frf", "check_bump", "check_separation",
           "check_contact_static", "check_random_road", "check_road_psd", "check_nonlinear", "frf_outputs",
           "frf_error_summary", "validation_rows", "road_rows", "contact_versus_point", "CROSS_COUPLED", "NEAR_ZERO"]


def check_static(vehicle) -> dict:
    """Relative errors of MuJoCo's static coordinates and tire loads vs the analytic statics.

    Coordinates (m and rad) are compared relative to the largest static displacement, so a level attitude does not
    divide by zero; tire loads relative to their own value.
    """
    lm = LinearModel(vehicle)
    sim = Simulator(vehicle, _flat, speed=1.0)
    mj = sim.static_state()
    q = lm.static_state()
    scale = np.abs(q).max()
    errors = {name: abs(mj[name] - q[i]) / scale for i, name in enumerate(_coordinate_keys(lm))}
    for key, load in lm.static_loads().items():
        if key.startswith("tire"):
            errors[key] = abs(mj[key] - load) / load
    return errors


def _coordinate_keys(lm):
    return list(lm.layout.coordinates)


def _flat(x):
    return np.zeros_like(np.asarray(x, dtype=float))


def check_eigenvalues(vehicle) -> dict:
    """Match MuJoCo's eigenvalues to the analytic ones (Hungarian matching); return both and the relative errors."""
    analytic = LinearModel(vehicle).eigenvalues()
    mujoco_ev = Simulator(vehicle, _flat, speed=1.0).eigenvalues()
    cost = np.abs(analytic[:, None] - mujoco_ev[None, :])
    rows, cols = linear_sum_assignment(cost)
    matched = mujoco_ev[cols[np.argsort(rows)]]
    return {"analytic": analytic, "mujoco": matched, "rel_error": np.abs(matched - analytic) / np.abs(analytic)}


def frf_outputs(vehicle) -> list[str]:
    """The outputs whose FRFs are validated: body accelerations, suspension travel and tire force per corner."""
    lm = LinearModel(vehicle)
    body = [n for n in ("body_accel", "pitch_accel", "roll_accel") if n in lm.outputs]
    corners = lm.layout.corner_names
    return body + [element(b, c) for c in corners for b in ("suspension_travel", "tire_force")]


def check_frf(vehicle, freqs_hz, *, speed: float = 10.0, tracks: str = "identical", amplitude: float = 1e-3,
              periods: int = 4, timestep: float | None = None) -> dict:
    """Sine dwells at ``freqs_hz`` [Hz] vs the analytic FRF (magnitude ratio error and phase error [deg]).

    Each frequency drives the road ``amplitude sin(2 pi f x / v)`` (the right track negated for
    ``tracks="opposite"``) in one batched rollout. The steady state is separated from the transient by least squares
    on ``[cos wt, sin wt]`` plus the free modes ``exp(lambda t)`` of MuJoCo's own linearization, over the record after
    a settling time; the input is the front road ``amplitude sin(w t)``.
    """
    freqs_hz = np.asarray(freqs_hz, dtype=float)
    lm = LinearModel(vehicle)
    base = Simulator(vehicle, _flat, speed=speed, timestep=timestep)
    lam = base.eigenvalues()
    decay = np.min(-lam.real)
    settle = min(12.0 / decay, 12.0)
    duration = settle + periods / freqs_hz.min()
    roads = []
    for f in freqs_hz:
        wave = Sine(amplitude, speed / f)
        roads.append((wave, _negated(wave)) if tracks == "opposite" else wave)
    trajectories = base.run_batch(duration, roads=roads)
    outputs = frf_outputs(vehicle)
    result = {"freqs_hz": freqs_hz, "tracks": tracks, "outputs": outputs, "mag_error": {}, "phase_error_deg": {},
              "analytic": {}, "simulated": {}}
    for name in outputs:
        analytic = lm.frf(freqs_hz, name, speed=speed, tracks=tracks)
        simulated = np.array([_steady_amplitude(tr.t, tr.output(name), f, lam, settle) for tr, f in
                              zip(trajectories, freqs_hz)]) / (-1j * amplitude)
        result["analytic"][name] = analytic
        result["simulated"][name] = simulated
        result["mag_error"][name] = np.abs(simulated) / np.abs(analytic) - 1.0
        result["phase_error_deg"][name] = np.degrees(np.angle(simulated / analytic))
    return result


CROSS_COUPLED = {"identical": frozenset({"roll_accel"}), "opposite": frozenset({"body_accel", "pitch_accel"})}
"""Body responses a track input does not drive directly: roll under identical tracks, bounce and pitch under a
pure roll input (opposite tracks). In an asymmetric car they are small differences of nearly cancelling
contributions, reported by :func:`check_frf` but not held to the FRF bars by :func:`frf_error_summary`."""

NEAR_ZERO = 0.1
"""Share of an FRF's peak over the checked band below which :func:`frf_error_summary` measures the complex error
``|H_sim - H| / peak`` instead of the relative magnitude and the phase, which are not defined at a zero."""


def frf_error_summary(result: dict) -> dict:
    """The worst errors of a :func:`check_frf` result over the responses its input drives.

    Where ``|H| >= NEAR_ZERO`` times the output's peak over the band: the relative magnitude error
    (``magnitude``) and the phase error [deg] (``phase_deg``); below that, near a transmission zero (front and rear
    inputs cancelling through the wheelbase delay, the bus's heavily damped tire force near 2.7 Hz), the complex
    error over the peak (``near_zero``). Outputs in :data:`CROSS_COUPLED` for the result's tracks, and outputs the
    input does not excite at all, are left out.
    """
    worst = {"magnitude": 0.0, "phase_deg": 0.0, "near_zero": 0.0}
    for name in result["outputs"]:
        analytic = result["analytic"][name]
        peak = np.abs(analytic).max()
        if peak < 1e-9 or name in CROSS_COUPLED[result["tracks"]]:
            continue
        large = np.abs(analytic) >= NEAR_ZERO * peak
        near_zero = np.abs(result["simulated"][name] - analytic)[~large] / peak
        for key, values in (("magnitude", result["mag_error"][name][large]),
                            ("phase_deg", result["phase_error_deg"][name][large]), ("near_zero", near_zero)):
            worst[key] = max(worst[key], float(np.abs(values).max(initial=0.0)))
    return worst


class _negated:
    """The road ``-f(x)`` with its exact slope."""

    def __init__(self, f):
        self.f = f

    def __call__(self, x):
        return -self.f(x)

    def slope(self, x):
        return -self.f.slope(x)


def _steady_amplitude(t, y, freq_hz, lam, settle) -> complex:
    """Complex amplitude Y of the steady part ``Re(Y exp(i w t))`` of ``y``, fitting the transient modes too."""
    keep = t >= settle
    t, y = t[keep], y[keep]
    tau = t - settle
    w = 2 * np.pi * freq_hz
    columns = [np.cos(w * t), np.sin(w * t), np.ones_like(t)]
    for mode in lam[lam.imag >= 0]:
        if mode.real * tau[-1] > -30:
            decay = np.exp(mode.real * tau)
            columns += [decay * np.cos(mode.imag * tau), decay * np.sin(mode.imag * tau)]
    coef, *_ = np.linalg.lstsq(np.column_stack(columns), y, rcond=None)
    return coef[0] - 1j * coef[1]


def _contact_road(road, speed, duration, dx=0.01):
    """The road of a contact-mode check: ``road`` sampled explicitly on a ``dx`` grid covering the run [m]."""
    return sampled(road, np.arange(-5.0, speed * duration + 5.0 + dx / 2, dx))


def check_bump(vehicle, *, height: float = 0.05, length: float = 1.0, speed: float = 10.0,
               duration: float = 2.0, tire: str = "point") -> dict:
    """A cosine bump (default 5 cm x 1 m at 10 m/s) vs the solve_ivp reference with unilateral tires.

    Returns ``max_error_over_peak``: per output of :func:`frf_outputs`, the maximum error over the record divided by
    the reference's peak magnitude; ``airborne_time`` per corner [s] and the reference's contact events; and the
    records: ``t`` [s], ``simulated`` and ``reference`` per output (about static equilibrium, SI units). In contact
    mode both sides drive the bump sampled on a 1 cm grid (obstacles shorter than about 1 m need <= 2 cm).
    """
    bump = CosineBump(height, length, start=1.0)
    if tire == "contact":
        bump = _contact_road(bump, speed, duration)
    trajectory = Simulator(vehicle, bump, speed, tire=tire).run(duration)
    reference = reference_response(vehicle, bump, speed, trajectory.t)
    outputs = frf_outputs(vehicle)
    simulated = {name: trajectory.output(name) for name in outputs}
    recorded = {name: reference.output(name) for name in outputs}
    errors = {name: float(np.abs(simulated[name] - recorded[name]).max() / np.abs(recorded[name]).max())
              for name in outputs}
    airborne = {c: float((~trajectory.in_contact[:, j]).mean() * duration) for j, c in enumerate(trajectory.corners)}
    return {"max_error_over_peak": errors, "airborne_time": airborne, "reference_events": reference.contact_events,
            "t": trajectory.t, "simulated": simulated, "reference": recorded, "tire": tire}


def check_nonlinear(vehicle, road, speed, duration: float, *, command=None, timestep: float | None = None,
                    outputs=None) -> dict:
    """MuJoCo vs the solve_ivp reference for a vehicle with nonlinear elements over ``road``.

    ``command(t) -> currents`` [A] drives the EH or MR dampers open loop in both. Returns, per output (default: body
    acceleration, travel and tire force per corner), ``rms_error`` = RMS(sim - ref) / RMS(ref) and ``peak_error`` =
    max|sim| / max|ref| - 1, with the reference's contact and bump-stop events.
    """
    sim = Simulator(vehicle, road, speed, timestep=timestep)
    trajectory = sim.run(duration, command=None if command is None else (lambda t, state: command(t)))
    reference = reference_response(vehicle, road, speed, trajectory.t, command=command)
    names = outputs or ["body_accel"] + [element(base, c) for c in trajectory.corners
                                         for base in ("suspension_travel", "tire_force")]
    errors = {}
    for name in names:
        ref, got = reference.output(name), trajectory.output(name)
        errors[name] = {"rms_error": float(np.sqrt(np.mean((got - ref) ** 2) / np.mean(ref**2))),
                        "peak_error": float(np.abs(got).max() / np.abs(ref).max() - 1.0)}
    return {"errors": errors, "contact_events": reference.contact_events, "stop_events": reference.stop_events}


def check_separation(vehicle, *, height: float = 0.10, length: float = 0.5, speed: float = 15.0,
                     duration: float = 1.5, tire: str = "point") -> dict:
    """A bump that throws the wheels (default 10 cm x 0.5 m at 15 m/s): airborne time [s] and peak lift [m].

    Lift is the largest gap between the unloaded tire and the road, ``z_wheel - z_road`` from the unloaded geometry;
    the reference times come from solve_ivp's contact events. Returns both sides and their relative errors, per corner.
    The 1/8 car's road element separates while its spring is still compressed (its damper would have to pull), so
    its largest gap is negative: the body's highest point relative to the road, compared all the same.
    """
    bump = _contact_road(CosineBump(height, length, start=2.0), speed, duration)
    sim = Simulator(vehicle, bump, speed, tire=tire)
    trajectory = sim.run(duration)
    reference = reference_response(vehicle, bump, speed, trajectory.t)
    lm = reference.linear
    result = {}
    for j, corner in enumerate(trajectory.corners):
        unloaded = trajectory.wheel_disp[:, j] + sim.plant.q_eq[sim.plant.wheel_q[j]]
        lift = float((unloaded - trajectory.road[:, j]).max())
        ref_lift = float((reference.q @ lm.P[:, j] - reference.road[:, j]).max())
        events = [t for t, c, _ in reference.contact_events if c == corner]
        ref_air = float(sum(b - a for a, b in zip(events[::2], events[1::2])))
        air = float((~trajectory.in_contact[:, j]).sum() * sim.timestep)
        result[corner] = {"airborne_s": air, "reference_airborne_s": ref_air, "lift_m": lift,
                          "reference_lift_m": ref_lift, "airborne_error": _relative(air, ref_air),
                          "lift_error": _relative(lift, ref_lift)}
    return result


def _relative(value: float, reference: float) -> float:
    """``value / reference - 1``; for a zero reference 0 when ``value`` is 0 too, else infinity."""
    if reference == 0.0:
        return 0.0 if value == 0.0 else np.inf
    return value / reference - 1.0


def check_contact_static(vehicle, *, offsets=(0.0, 0.25, 0.5, 0.75), slope: float = 0.0, dx: float = 0.05,
                         duration: float = 3.0) -> dict:
    """Contact-mode statics: settled tire deflection vs ``F_static / kt`` at positions within an hfield grid cell.

    For each offset (a fraction of ``dx``) the road grid is shifted so the corners stand that far into a cell, on a
    road of constant ``slope``; the car creeps at 1 mm/s for ``duration`` s. The deflection is the road height under
    the corner minus the unloaded-geometry height of the wheel. Returns the worst relative error of the deflections
    and of the tire loads (vs the analytic statics), per offset.
    """
    lm = LinearModel(vehicle)
    loads = np.array([lm.static_loads()[element("tire", c)] for c in lm.layout.corner_names])
    kt = np.array([c.kt for c in lm.layout.corners])
    result = {}
    for offset in offsets:
        x = np.arange(-8.0, 2.0, dx) + offset * dx
        road = Profile(x, slope * x)
        sim = Simulator(vehicle, road, 1e-3, tire="contact")
        trajectory = sim.run(duration)
        unloaded = trajectory.wheel_disp[-1] + sim.plant.q_eq[sim.plant.wheel_q]
        deflection = trajectory.road[-1] - unloaded
        result[offset] = {"deflection_error": float(np.abs(deflection * kt / loads - 1.0).max()),
                          "load_error": float(np.abs(trajectory.tire_force[-1] / loads - 1.0).max())}
    return result


def check_random_road(vehicle, *, road_class: str = "C", speed: float = 20.0, length: float = 2000.0,
                      dx: float = 0.01, band=(0.011, 2.83), seed: int = 0, tracks="identical",
                      tire: str = "point") -> dict:
    """RMS responses over a random ISO 8608 road: MuJoCo vs the twin on the same realization and on the ensemble.

    ``rel_error`` compares with :meth:`LinearModel.rms` (the cross-spectral ensemble result on the same band);
    ``rel_error_realization`` with :meth:`LinearModel.periodic_rms` of the very profile driven, which removes the
    scatter between realizations (none for one track, whose random-phase harmonics have fixed amplitudes; a few
    percent per 100 s for partially coherent tracks). The profile is periodic over ``length``, so the car drives it
    twice: the first pass lets the transient die out and the second, one whole period, is measured. The default
    band is the ISO 8608 classification band [cycle/m]; the default ``dx`` keeps the piecewise-linear profile within
    0.3 % of its harmonics' amplitude at the top of the band. The linear theory holds only while every tire stays
    on the road: ``airborne_fraction`` reports the share of samples with a wheel in the air.
    """
    psd = RoadPSD.iso8608(road_class)
    n_min, n_max = band
    period = psd.sample(length, dx, seed, tracks=None if tracks == "identical" else tracks, n_min=n_min, n_max=n_max)
    lm = LinearModel(vehicle)
    outputs = frf_outputs(vehicle)
    analytic = lm.rms(RoadPSD(psd.gd_n0, psd.w, psd.n0, n_min, n_max), speed, tracks=tracks, outputs=outputs)
    realization = lm.periodic_rms(period, speed, outputs=outputs)
    wheelbase = np.ptp([c.x for c in lm.layout.corners])
    duration = (2 * length - dx - wheelbase) / speed * 0.999
    trajectory = Simulator(vehicle, _two_periods(period), speed, tire=tire).run(duration)
    measure = trajectory.t >= duration - length / speed
    simulated = {name: float(np.sqrt(np.mean(trajectory.output(name)[measure] ** 2))) for name in outputs}
    return {"analytic": analytic, "realization": realization, "simulated": simulated,
            "airborne_fraction": float((~trajectory.in_contact[measure]).mean()),
            "rel_error": {n: simulated[n] / analytic[n] - 1.0 for n in outputs},
            "rel_error_realization": {n: simulated[n] / realization[n] - 1.0 for n in outputs},
            "record_s": length / speed}


def check_road_psd(road_class: str = "C", *, length: float = 20000.0, dx: float = 0.1, seed: int = 0,
                   band=(0.011, 2.83)) -> dict:
    """A generated ISO 8608 profile vs its target: Welch PSD over third-octave bands and the band variance.

    Returns the worst band-averaged ratio error ``|mean(G_welch) / mean(Gd) - 1|`` over the third-octave bands inside
    ``band`` [cycle/m] and the relative error of the profile's variance vs :meth:`RoadPSD.variance`.
    """
    psd = RoadPSD.iso8608(road_class, n_min=band[0], n_max=band[1])
    profile = psd.sample(length, dx, seed)
    n, G = welch_psd(profile)
    edges = band[0] * 2.0 ** (np.arange(0, 3 * np.log2(band[1] / band[0]) + 1) / 3)
    ratios = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (n >= lo) & (n < hi)
        if inside.sum() >= 3:
            ratios.append(G[inside].mean() / psd.psd(n[inside]).mean())
    return {"band_ratio_error": float(np.max(np.abs(np.array(ratios) - 1.0))),
            "variance_error": float(np.var(profile.z) / psd.variance() - 1.0)}


def road_rows(classes: str = "ABCDEFGH", seeds=(0, 1, 2)) -> list:
    """Rows ``(check, value, bar)`` of generated ISO 8608 profiles (20 km, dx 0.1 m) against their PSD, over the
    road ``classes`` and ``seeds`` (``vv-mujoco validate``'s first table):
    :func:`~vv_mujoco.validate.check_road_psd`'s worst third-octave ratio and band variance errors."""
    roads = [check_road_psd(road_class, seed=seed) for road_class in classes for seed in seeds]
    which = f"every class {classes[0]}-{classes[-1]}" if len(classes) > 1 else f"class {classes}"
    return [(f"{which}: Welch / target in 1/3 octaves", max(r["band_ratio_error"] for r in roads), 0.1),
            (f"{which}: band variance, rel. error", max(abs(r["variance_error"]) for r in roads), 0.05)]


def _two_periods(profile: Profile) -> Profile:
    """A periodic profile (``z[-1] == z[0]``) repeated twice."""
    x = np.concatenate([profile.x[:-1], profile.x + profile.length])
    tracks = [np.concatenate([z[:-1], z]) for z in (profile.z, profile.z_right) if z is not None]
    return Profile(x, *tracks)


def validation_rows(vehicle, *, freqs_hz=(0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0), contact=True, data=None):
    """Rows ``(check, worst measured value, acceptance bar)`` for one vehicle, yielded as each is computed (what
    ``vv-mujoco validate`` prints); a row passes when its value is at most its bar, and a bar of None marks a value
    reported without a claim. FRFs are judged by :func:`frf_error_summary` (cars with roll also under a pure roll
    input, opposite tracks), the bumps over the responses a bump under both tracks drives (:data:`CROSS_COUPLED`).

    With ``contact`` the hfield contact tire is checked too: statics in a grid cell and RMS over a random road, and
    the bumps; ``contact="statics"`` stops after the statics. The contact bumps hold their bar for one-corner models
    only: on the bicycle and full cars hfield facet edges after a landing give one-step tire-force dips (several %
    of the peak), so there they are reported without a bar.

    ``data``, a dict, receives each check's full result as it runs (``"static"``, ``"eigenvalues"``, ``"frf"`` by
    tracks, ``"bump"`` and ``"separation"`` by tire, ``"rms"`` by tire, ``"contact_static"``): what the validation
    report draws its figures from.
    """
    data = {} if data is None else data
    data["static"] = check_static(vehicle)
    yield "static deflection / load, rel. error", max(data["static"].values()), 1e-3
    data["eigenvalues"] = check_eigenvalues(vehicle)
    yield "damped eigenvalues, rel. error", float(data["eigenvalues"]["rel_error"].max()), 5e-3
    data["frf"] = {}
    for tracks in ("identical", "opposite") if "roll" in vehicle.layout().dofs else ("identical",):
        data["frf"][tracks] = check_frf(vehicle, freqs_hz, tracks=tracks)
        frf = frf_error_summary(data["frf"][tracks])
        label = "FRF 0.5-20 Hz" + (" roll input" if tracks == "opposite" else "")
        yield f"{label}: magnitude rel. error", frf["magnitude"], 1e-2
        yield f"{label}: phase error [deg]", frf["phase_deg"], 2.0
        yield f"{label}: near zeros, |error| / peak", frf["near_zero"], 1e-2
    yield from _bump_rows(vehicle, data, "point", 2e-2)
    rms = data["rms"] = {"point": check_random_road(vehicle)}
    yield "class C road at 20 m/s, RMS rel. error", _worst_error(rms["point"]), 2e-2
    if not contact:
        return
    cell = data["contact_static"] = check_contact_static(vehicle)
    yield "contact: static deflection in a grid cell", max(max(v.values()) for v in cell.values()), 1e-3
    if contact == "statics":
        return
    yield from _bump_rows(vehicle, data, "contact", 2e-2 if len(vehicle.layout().corners) == 1 else None)
    rms["contact"] = check_random_road(vehicle, tire="contact")
    yield "contact: class C RMS vs analytic", _worst_error(rms["contact"]), 2e-2
    versus = max(abs(contact_versus_point(rms, n)) for n in rms["point"]["simulated"])
    yield "contact: class C RMS vs point tire", versus, 1e-2


def contact_versus_point(rms: dict, name: str) -> float:
    """The contact tire's simulated RMS of output ``name`` over the point tire's, minus 1 [-] (``rms`` by tire, as
    :func:`validation_rows` keeps it)."""
    return rms["contact"]["simulated"][name] / rms["point"]["simulated"][name] - 1.0


def _worst_error(rms: dict) -> float:
    return max(abs(v) for v in rms["rel_error"].values())


def _bump_rows(vehicle, data: dict, tire: str, bar: float | None):
    """The bump and separating-bump rows of :func:`validation_rows` in one tire mode."""
    prefix = "contact: " if tire == "contact" else ""
    bump = data.setdefault("bump", {})[tire] = check_bump(vehicle, tire=tire)
    driven = [v for name, v in bump["max_error_over_peak"].items() if name not in CROSS_COUPLED["identical"]]
    yield f"{prefix}bump 5 cm x 1 m at 10 m/s, max error / peak", max(driven), bar
    separation = data.setdefault("separation", {})[tire] = check_separation(vehicle, tire=tire)
    yield f"{prefix}separating bump: airborne time, rel. error", _worst(separation, "airborne_error"), bar
    yield f"{prefix}separating bump: peak lift, rel. error", _worst(separation, "lift_error"), bar


def _worst(per_corner: dict, key: str) -> float:
    return float(max(abs(v[key]) for v in per_corner.values()))
