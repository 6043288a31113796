"""MJCF models: find the XML files and write a parameter object into them with ``mujoco.MjSpec``.

The XML files under ``assets/mjcf/`` hold topology only (bodies, joints, sites, tendons, actuators, sensors, visuals).
:func:`build_model` writes every physical number from the parameter object:

* masses and inertias of the body and the wheels;
* the corner positions (x, y of each suspension site and wheel);
* the suspension: a spatial tendon per corner with stiffness ``ks`` and damping ``cs``, whose spring length is its
  length in the reference configuration (``qpos = 0`` is the unloaded geometry);
* the tire: a unilateral affine actuator on the wheel joint, ``f = kt (ctrl - q) - ct q'`` clamped to ``f >= 0``, where
  the simulator feeds ``ctrl = z_road + (ct / kt) z_road'`` (the road follower: height and rate of the road under the
  contact point), so the force is ``kt (z_road - z) + ct (z_road' - z')`` while in contact and 0 in the air;
* the anti-roll bars: a fixed tendon ``roll - (z_wheel_left - z_wheel_right) / track`` [rad] of stiffness ``k_roll``;
* an active actuator per corner on the suspension (force [N], + extends the suspension), zero by default, and a
  damping-command actuator ``damper_cmd`` (force ``-ctrl x`` travel rate, ``ctrl`` in N s/m; the EH damper's
  ``gamma I``), zero by default;
* the nonlinear elements of :mod:`vv_mujoco.elements`, all native: each bump stop is a tendon on the suspension's
  path with a dead band (``springlength`` from the compression to the rebound limit about the equilibrium length) and
  polynomial stiffness ``[k - ks, 0, k3]``; the progressive spring a zero-width dead band at the equilibrium length
  with stiffness ``[0, 0, ks3]``; a damper law sets the suspension tendon's damping to ``[0, b, 0]`` (the quadratic
  term) and adds force-clamped affine actuators (``-c v`` clamped to one sign per side, and to ``c (1 - rho) vk`` for
  the part below the knee), whose sum is the piecewise-linear law; friction is one more such actuator, ``-(F0/vf) v``
  clamped to ``+-F0``, and an MR damper's yield force too, ``-c_pre v`` clamped to ``+-F_y(0)`` (the simulator
  changes that range at every step when the current is commanded).

For the 1/8 car the spring-damper joins the body to the road, so it is the road element itself.

Two tire modes (``tire=``):

* ``"point"`` (default): the road element above acts at the contact point from the road height under it; MuJoCo
  collision is off, and the model runs inside ``mujoco.rollout``.
* ``"contact"``: real MuJoCo collision with a height field, in the layout of ``docs/contact_tire.md`` (why and
  what was measured). Under each corner a light tread body (:data:`TREAD_MASS`, not part of ``mu``)
  rides on its own vertical slide; the tire spring-damper acts between the wheel and the tread through a fixed
  tendon ``z_wheel - z_tread`` and the same unilateral actuator (it pushes only, so the wheel can fly while the tread
  stays on the road, held by a constant down-force, :data:`TREAD_ACCEL` times its mass). Its spring acts on the
  tendon; its damper term is the control ``ctrl = ct (z_road' - z_wheel')`` [N] that the simulator writes before
  every step from the known road rate and the wheel velocity, so the clamp ``f = max(0, kt (z_tread - z_wheel) +
  ctrl)`` holds on the total force (a damper on the tendon velocity would pick up the tread's one-step velocity jolts
  at hfield facet edges, kN spikes). The tread's small sphere touches, near-rigidly, an hfield on a road surface body
  of its own. The car never translates; the road moves under it, driven only by rollout-compatible inputs: a mocap
  body ``road`` carries the x shift (x = -distance travelled), and its child ``road_surface`` (:data:`ROAD_MASS`, on a
  vertical slide) gets, through an applied force, the z-velocity = speed x slope under the tread, while the mocap's z
  cancels the child's height, so the surface stays in place and the contact sees the true normal closing velocity
  and no sliding. Each track's profile becomes one hfield asset
  (two identical rows, so the surface is linear in x between samples, normalized to [0, 1] above the profile minimum).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from ._checks import ParameterError, nonnegative, one_of, positive
from .linear import LinearModel
from .elements import MRDamper, stick_slip_law
from .params import GRAVITY, BicycleCar, FullCar, HalfCar, Layout, OneEighthCar, QuarterCar, element

__all__ = ["build_model", "build_spec", "model_path", "available_models", "element", "default_timestep",
           "MEASUREMENT_SENSORS",
           "tire_damping_ratio", "DEFAULT_TIMESTEP", "STICK_SLIP_TIMESTEP", "DAMPED_TIRE_TIMESTEP",
           "HEAVY_TIRE_DAMPING", "MODEL_FILES",
           "TIRE_MODES", "TREAD_MASS", "TREAD_RATED_LOAD", "TREAD_ACCEL", "ROAD_MASS"]

DEFAULT_TIMESTEP = 2.5e-4
"""Default physics timestep [s]. At 0.25 ms the implicitfast integrator keeps every damped eigenvalue within about
0.2 % of the continuous model (the error is first order in dt: 0.8 % at 1 ms for an 11 Hz wheel hop)."""

STICK_SLIP_TIMESTEP = 1e-4
"""Default physics timestep [s] of a vehicle with friction or an MR damper. A stick-slip law's error is first order in
dt and larger than the linear model's: the commanded MR damper over the bump of ``tests/test_nonlinear.py`` measures
1.5 % RMS body-acceleration error at 0.25 ms and 0.62 % at 0.1 ms (see :data:`vv_mujoco.elements.STIFF_SLOPE`)."""

DAMPED_TIRE_TIMESTEP = 1.25e-4
"""Default physics timestep [s] of a vehicle whose tire damping ratio exceeds :data:`HEAVY_TIRE_DAMPING`. The
implicit integration of the tire damper adds a first-order error that grows with it: at 0.25 ms the passenger
quarter car's tire-force FRF error over 0.5-20 Hz is 0.53 % with an undamped tire, 1.25 % at a tire damping ratio of
0.3 and 2.0 % at 0.6; the bus preset (0.59) measures 1.77 % at 0.25 ms and 0.89 % at 0.125 ms."""

HEAVY_TIRE_DAMPING = 0.3
"""Tire damping ratio ``ct / (2 sqrt(kt mu))`` above which a vehicle runs at :data:`DAMPED_TIRE_TIMESTEP`."""

MODEL_FILES = {
    OneEighthCar: "one_eighth_car.xml",
    QuarterCar: "quarter_car.xml",
    BicycleCar: "bicycle_car.xml",
    HalfCar: "half_car.xml",
    FullCar: "full_car.xml",
}

TIRE_MODES = ("point", "contact")
TREAD_MASS = 0.5
"""Mass of a contact-mode tread body [kg] under a static tire load up to :data:`TREAD_RATED_LOAD`; it adds only fast
real poles (about -1000 1/s and faster)."""
TREAD_RATED_LOAD = 4000.0
"""Static tire load [N] above which the tread mass grows in proportion (a 28 kN bus corner gets 3.5 kg): the tread's
contact force scales with its mass, and a tread too light for its load sinks through the hfield on a steep climb."""
TREAD_ACCEL = 2000.0
"""Constant down-force on each contact-mode tread per unit of its mass [N/kg], keeping it on the road while the
wheel flies (1000 N on a 0.5 kg tread)."""
_TREAD_RADIUS = 0.005  # [m] tread sphere: small against the road features, large enough not to sink into facets
_CONTACT_IMPEDANCE = 0.998  # solimp d: near-rigid (static penetration ~ 5 micrometres), yet no ringing of the tread
_CONTACT_GAP = 0.002  # [m] keep a contact row active across the convex kinks between hfield facets
ROAD_MASS = 1e9
"""Mass of each contact-mode road surface body [kg]: so heavy that the dynamic tire force changes its velocity by
less than 1e-9 m/s per step (1e10 kg degrades MuJoCo's constraint solver); the simulator sets its velocity through
an applied force (see :meth:`vv_mujoco.plant.Plant.road_controls`)."""
_HFIELD_HALF_WIDTH = 0.15  # [m] lateral half-width of each road strip (drawing; the tread is a point)
_LEAD_IN = 1.0  # [m] level road before the front corners' start, beyond the wheelbase
_WHEEL_RADIUS = 0.3  # [m] drawing only: the point tire acts at the wheel joint, not at a geometric contact
_SPRING_CLEARANCE = 0.25  # [m] suspension length left at full static compression, so the tendon never folds
_NOMINAL_GYRATION = 0.5  # [m] radius of gyration for rotations that are not degrees of freedom (no effect)
_SIDE_VIEW_HEIGHT = 0.45  # side camera height / unloaded body height: the road and the body both in view


def _asset_dirs() -> list[Path]:
    here = Path(__file__).resolve().parent
    return [here / "_data" / "assets" / "mjcf", here.parent / "assets" / "mjcf"]


def available_models() -> list[str]:
    """Names of the MJCF files shipped with the package."""
    for folder in _asset_dirs():
        if folder.is_dir():
            return sorted(p.name for p in folder.glob("*.xml"))
    return []


def model_path(name: str) -> Path:
    """Resolve a model file: a bare name (``"quarter_car.xml"``) against the shipped assets, or an explicit path.

    Raises
    ------
    FileNotFoundError
        Naming the path tried and listing the available models.
    """
    candidate = Path(name)
    if candidate.is_file():
        return candidate.resolve()
    for folder in _asset_dirs():
        if (folder / name).is_file():
            return folder / name
    raise FileNotFoundError(f"MJCF model {name!r} not found in {[str(d) for d in _asset_dirs()]}; "
                            f"available models: {available_models()}")


def tire_damping_ratio(corner) -> float:
    """Damping ratio of a corner's tire on its unsprung mass, ``ct / (2 sqrt(kt mu))`` (0 for the 1/8 car)."""
    return corner.ct / (2.0 * np.sqrt(corner.kt * corner.mu)) if corner.has_wheel else 0.0


def default_timestep(vehicle) -> float:
    """The physics timestep [s] a vehicle runs at by default: :data:`STICK_SLIP_TIMESTEP` when a corner has friction
    or an MR damper, :data:`DAMPED_TIRE_TIMESTEP` when a tire's damping ratio (:func:`tire_damping_ratio`) exceeds
    :data:`HEAVY_TIRE_DAMPING`, else :data:`DEFAULT_TIMESTEP`."""
    corners = vehicle.layout().corners
    if any(c.has_wheel and stick_slip_law(c) for c in corners):
        return STICK_SLIP_TIMESTEP
    if any(tire_damping_ratio(c) > HEAVY_TIRE_DAMPING for c in corners):
        return DAMPED_TIRE_TIMESTEP
    return DEFAULT_TIMESTEP


def build_model(vehicle, *, timestep: float | None = None, tire: str = "point", tracks=None, measurements=False,
                lag: float = 0.0, force_limit: float | None = None, damping_range=None, twin=None) -> mujoco.MjModel:
    """Compile the MuJoCo model of ``vehicle`` with every physical parameter written from it.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The parameter object.
    timestep : float, optional
        Physics timestep [s], > 0 (default :func:`default_timestep`).
    tire : {"point", "contact"}
        Tire mode (see the module docstring).
    tracks : sequence of Profile, optional
        Required for ``tire="contact"``: the left (and right) road profiles on uniform grids, one hfield each.
    measurements : bool
        Add the sensors a car carries, per corner (:data:`MEASUREMENT_SENSORS`): the body's vertical acceleration
        and velocity above the wheel, the suspension travel rate and the wheel's vertical acceleration. Sensors do
        not change the dynamics.
    lag : float
        Time constant [s], >= 0, of a first-order lag between the active force command and the force (MuJoCo
        ``filterexact`` dynamics on the ``active`` actuators; 0: none).
    force_limit : float, optional
        Limit the ``active`` actuators' control to ``+-force_limit`` [N] (``ctrlrange``; MuJoCo clamps it).
    damping_range : (float, float), optional
        Limit each corner's total damping to ``[c_min, c_max]`` [N s/m]: the ``damper_cmd`` control range becomes
        ``[c_min - cs, c_max - cs]``.
    twin : LinearModel, optional
        The vehicle's analytic twin, if already built (its static loads size the contact treads and place the
        bump stops' dead bands).

    Returns
    -------
    mujoco.MjModel
        ``qpos = 0`` is the unloaded reference geometry over a flat road at height 0.
    """
    spec = build_spec(vehicle, timestep=timestep, tire=tire, tracks=tracks, measurements=measurements, lag=lag,
                      force_limit=force_limit, damping_range=damping_range, twin=twin)
    model = spec.compile()
    if tire == "contact":
        _exclude_road_inertia(model)
    return model


def _exclude_road_inertia(model: mujoco.MjModel) -> None:
    """Base the solver's tolerance scale (``stat.meaninertia``) on the vehicle, not the :data:`ROAD_MASS` surfaces.

    MuJoCo scales its constraint-solver tolerance by the mean inertia; the 1e10 kg road surfaces would stop it
    early, and the tread contact would then be off by tenths of a percent.
    """
    road = {model.joint(j).dofadr[0] for j in range(model.njnt) if model.joint(j).name.startswith("road_z")}
    model.stat.meaninertia = float(np.mean([model.dof_M0[i] for i in range(model.nv) if i not in road]))


def build_spec(vehicle, *, timestep: float | None = None, tire: str = "point", tracks=None, measurements=False,
               lag: float = 0.0, force_limit: float | None = None, damping_range=None, twin=None) -> mujoco.MjSpec:
    """The editable ``mujoco.MjSpec`` behind :func:`build_model` (same arguments; for users who add elements before
    compiling)."""
    if type(vehicle) not in MODEL_FILES:
        raise ParameterError(f"vehicle must be one of {[c.__name__ for c in MODEL_FILES]}, "
                             f"got {type(vehicle).__name__}")
    spec = mujoco.MjSpec.from_file(str(model_path(MODEL_FILES[type(vehicle)])))
    spec.option.timestep = default_timestep(vehicle) if timestep is None else positive("timestep", timestep, "s")
    spec.option.gravity = [0.0, 0.0, -GRAVITY]
    layout = vehicle.layout()
    loads = (twin or LinearModel(vehicle)).static_loads()  # also checks that the stops lie outside equilibrium
    _write_body(spec, layout)
    for corner in layout.corners:
        _write_corner(spec, layout, corner)
    _write_bars(spec, layout)
    _write_nonlinear(spec, layout, loads)
    if measurements:
        _add_measurements(spec, layout)
    if nonnegative("lag", lag, "s") > 0.0:
        for c in layout.corners:
            act = spec.actuator(element("active", c.name))
            act.dyntype, act.dynprm[0] = mujoco.mjtDyn.mjDYN_FILTEREXACT, lag
    _write_command_ranges(spec, layout, force_limit, damping_range)
    if one_of("tire", tire, set(TIRE_MODES)) == "contact":
        lead_in = float(np.ptp([c.x for c in layout.corners])) + _LEAD_IN
        _add_contact_tires(spec, layout, loads, [_with_lead_in(t, lead_in) for t in _uniform_tracks(tracks)])
    elif tracks is not None:
        raise ParameterError("tracks are used only with tire='contact'")
    return spec


def _write_command_ranges(spec: mujoco.MjSpec, layout: Layout, force_limit, damping_range) -> None:
    """Control ranges of the active force [N] and of the damping command (total damping [N s/m] less ``cs``)."""
    for c in layout.corners:
        if force_limit is not None:
            limit = positive("force_limit", force_limit, "N")
            act = spec.actuator(element("active", c.name))
            act.ctrllimited, act.ctrlrange = True, [-limit, limit]
        if damping_range is not None and c.has_wheel:
            c_min, c_max = (nonnegative(name, value, "N s/m") for name, value in zip(("c_min", "c_max"), damping_range))
            if c_max <= c_min:
                raise ParameterError(f"damping_range must have c_max > c_min N s/m, got {damping_range}")
            act = spec.actuator(element("damper_cmd", c.name))
            act.ctrllimited, act.ctrlrange = True, [c_min - c.cs, c_max - c.cs]


MEASUREMENT_SENSORS = {"body_accel": (mujoco.mjtSensor.mjSENS_FRAMELINACC, "susp_top"),
                       "body_vel": (mujoco.mjtSensor.mjSENS_FRAMELINVEL, "susp_top"),
                       "travel_rate": (mujoco.mjtSensor.mjSENS_TENDONVEL, "susp"),
                       "wheel_accel": (mujoco.mjtSensor.mjSENS_FRAMELINACC, "susp_bottom")}
"""The sensors of ``measurements=True``, per corner, named ``measured_<signal>_<corner>``: (type, the site or
tendon it reads, per corner). Linear accelerations include gravity, as an accelerometer's do."""


def _add_measurements(spec: mujoco.MjSpec, layout: Layout) -> None:
    for c in layout.corners:
        if not c.has_wheel:
            raise ParameterError("measurements need a car with wheels (the 1/8 car has no suspension sensors)")
        for signal, (kind, target) in MEASUREMENT_SENSORS.items():
            objtype = mujoco.mjtObj.mjOBJ_TENDON if kind == mujoco.mjtSensor.mjSENS_TENDONVEL else \
                mujoco.mjtObj.mjOBJ_SITE
            spec.add_sensor(name=element(f"measured_{signal}", c.name), type=kind, objtype=objtype,
                            objname=element(target, c.name))


def _uniform_tracks(tracks):
    """Check that the contact-mode road tracks are Profiles on uniform grids (hfields cannot be resampled silently)."""
    if not tracks or len(tracks) > 2:
        raise ParameterError("tire='contact' needs tracks: one or two vv_mujoco.Profile road profiles")
    for i, track in enumerate(tracks):
        x = getattr(track, "x", None)
        if x is None or getattr(track, "z", None) is None:
            raise ParameterError(f"track {i} must be a vv_mujoco.Profile for tire='contact'; sample a callable road "
                                 "explicitly with vv_mujoco.roads.sampled(f, x)")
        step = np.diff(x)
        if not np.allclose(step, step[0], rtol=1e-9, atol=0.0):
            raise ParameterError(f"track {i} must be on a uniform grid for tire='contact' (an hfield has uniform "
                                 f"spacing), got spacings from {step.min():.6g} to {step.max():.6g} m")
    return tuple(tracks)


def _with_lead_in(track, length: float):
    """Grid ``(x, z)`` of a track with ``length`` [m] of level road at its first height before its start.

    This is the same flat lead-in a Profile reports before ``x[0]`` (the rear corners start behind the front ones),
    laid on the profile's own grid; nothing is resampled.
    """
    x, z = np.asarray(track.x, dtype=float), np.asarray(track.z, dtype=float)
    dx = x[1] - x[0]
    count = int(np.ceil(length / dx))
    lead = x[0] - dx * np.arange(count, 0, -1)
    return np.concatenate([lead, x]), np.concatenate([np.full(count, z[0]), z])


def _add_contact_tires(spec: mujoco.MjSpec, layout: Layout, loads: dict, tracks) -> None:
    """Add the hfield road strips, treads and wheel-to-tread tire tendons of ``tire="contact"``."""
    spec.option.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    dt = spec.option.timestep
    for i, (x, z) in enumerate(tracks):
        span = max(float(np.ptp(z)), 1e-9)
        field = spec.add_hfield(name=f"track{i}", nrow=2, ncol=z.size,
                                size=[0.5 * float(x[-1] - x[0]), _HFIELD_HALF_WIDTH, span, 0.1])
        field.userdata = list(np.tile((z - z.min()) / span, 2))
    for c in layout.corners:
        mass = TREAD_MASS * max(1.0, loads[element("tire", c.name)] / TREAD_RATED_LOAD)
        upper = element("wheel", c.name) if c.has_wheel else "heave"
        index = min(c.track, len(tracks) - 1)
        x, z = tracks[index]
        tread = spec.worldbody.add_body(name=element("tread", c.name), pos=[c.x, c.y, 0.0])
        tread.add_joint(name=element("tread", c.name), type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
        tread.mass, tread.inertia = mass, [1e-5] * 3
        tread.add_geom(name=element("tread", c.name), type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[_TREAD_RADIUS, 0, 0],
                       pos=[0, 0, _TREAD_RADIUS], contype=1, conaffinity=1, condim=1, priority=1, gap=_CONTACT_GAP,
                       solimp=[_CONTACT_IMPEDANCE, _CONTACT_IMPEDANCE, 0.001, 0.5, 2], solref=[2 * dt, 1.0],
                       material="wheel")
        length = spec.add_tendon(name=element("tire_length", c.name))
        length.wrap_joint(upper, 1.0)
        length.wrap_joint(element("tread", c.name), -1.0)
        tire = spec.actuator(element("tire", c.name))
        tire.trntype, tire.target = mujoco.mjtTrn.mjTRN_TENDON, element("tire_length", c.name)
        tire.gainprm[0] = 1.0  # f = -kt (z_upper - z_tread) + ctrl, ctrl = ct (z_road' - z_upper'), f >= 0
        tire.biasprm[2] = 0.0
        load = spec.add_actuator(name=element("tread_load", c.name), trntype=mujoco.mjtTrn.mjTRN_JOINT,
                                 target=element("tread", c.name))
        load.gainprm[0], load.biastype = 0.0, mujoco.mjtBias.mjBIAS_AFFINE
        load.biasprm[:3] = [-TREAD_ACCEL * mass, 0.0, 0.0]
        road = spec.worldbody.add_body(name=element("road", c.name), pos=[c.x, c.y, 0.0], mocap=True)
        surface = road.add_body(name=element("road_surface", c.name))
        surface.add_joint(name=element("road_z", c.name), type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
        surface.mass, surface.inertia, surface.gravcomp = ROAD_MASS, [ROAD_MASS] * 3, 1.0
        surface.add_geom(name=element("road", c.name), type=mujoco.mjtGeom.mjGEOM_HFIELD,
                         hfieldname=f"track{index}", pos=[0.5 * (x[0] + x[-1]), 0.0, float(z.min())], contype=1,
                         conaffinity=1, condim=1, material="road")


def _write_body(spec: mujoco.MjSpec, layout: Layout) -> None:
    body = spec.body("body")
    nominal = layout.mass * _NOMINAL_GYRATION**2
    ix, iy = layout.inertia.get("roll", nominal), layout.inertia.get("pitch", nominal)
    body.mass = layout.mass
    body.inertia = [ix, iy, ix + iy]
    if any(c.has_wheel for c in layout.corners):
        min_ks = min(c.ks for c in layout.corners if c.has_wheel)
        free_length = _SPRING_CLEARANCE + layout.mass * GRAVITY / min_ks
        top_offset = spec.site(element("susp_top", layout.corners[0].name)).pos[2]
        body.pos = [0.0, 0.0, _WHEEL_RADIUS + free_length - top_offset]
        side = spec.camera("side")
        side.pos = [side.pos[0], side.pos[1], _SIDE_VIEW_HEIGHT * body.pos[2]]


def _write_corner(spec: mujoco.MjSpec, layout: Layout, c) -> None:
    tire = spec.actuator(element("tire", c.name))
    tire.gainprm[0] = c.kt
    tire.biasprm[:3] = [0.0, -c.kt, -c.ct]
    if not c.has_wheel:
        return
    top = spec.site(element("susp_top", c.name))
    top.pos = [c.x, c.y, top.pos[2]]
    wheel = spec.body(element("wheel", c.name))
    wheel.pos = [c.x, c.y, _WHEEL_RADIUS]
    wheel.mass = c.mu
    wheel.inertia = [c.mu * 0.1 * _WHEEL_RADIUS**2] * 3
    tendon = spec.tendon(element("susp", c.name))
    tendon.stiffness = [c.ks, 0.0, 0.0]
    tendon.damping = [c.cs, 0.0, 0.0]


_BIG_FORCE = 1e12  # [N] "unbounded" side of a clamped damper actuator
MIN_FORCE_RANGE = 1e-9
"""Smallest half-width of a force range [N]: MuJoCo rejects an empty range, so a zero yield force is this."""
_BIG_LENGTH = 1e3  # [m] open end of a one-sided dead band


def _write_nonlinear(spec: mujoco.MjSpec, layout: Layout, loads: dict) -> None:
    """Write the bump stops, progressive springs, damper laws and MR dampers of every corner (see the module
    docstring)."""
    corners = [c for c in layout.corners
               if c.has_wheel and (c.stops or c.damper or c.ks3 > 0 or isinstance(c.semi_active, MRDamper))]
    for c in corners:
        susp = element("susp", c.name)
        length_eq = _reference_length(spec, c) - loads[element("spring", c.name)] / c.ks
        if c.stops is not None:
            st = c.stops
            _path_tendon(spec, susp, element("stop_bound", c.name), [st.k - c.ks, 0.0, st.k3],
                         [length_eq - st.compression, _BIG_LENGTH])
            _path_tendon(spec, susp, element("stop_rebound", c.name), [st.k_rebound - c.ks, 0.0, st.k3],
                         [0.0, length_eq + st.rebound])
        if c.ks3 > 0:
            _path_tendon(spec, susp, element("progressive", c.name), [0.0, 0.0, c.ks3], [length_eq, length_eq])
        if c.damper is not None:
            _write_damper_law(spec, c)
        if isinstance(c.semi_active, MRDamper):
            mr = c.semi_active
            fy = max(float(mr.yield_force(0.0)), MIN_FORCE_RANGE)
            _rate_actuator(spec, element("damper_mr", c.name), susp, mr.preyield, (-fy, fy))


def _reference_length(spec: mujoco.MjSpec, corner) -> float:
    """Length [m] of a corner's suspension tendon at ``qpos = 0``: from its top site on the body to the wheel."""
    top = np.add(spec.body("body").pos, spec.site(element("susp_top", corner.name)).pos)
    bottom = np.add(spec.body(element("wheel", corner.name)).pos, spec.site(element("susp_bottom", corner.name)).pos)
    return float(np.linalg.norm(top - bottom))


def _path_tendon(spec: mujoco.MjSpec, template: str, name: str, stiffness, springlength) -> None:
    """A spatial tendon on the same sites as ``template`` with polynomial ``stiffness`` and a dead band."""
    tendon = spec.add_tendon(name=name, stiffness=list(stiffness), springlength=list(springlength))
    for wrap in spec.tendon(template).path:
        tendon.wrap_site(wrap.target.name)
    tendon.rgba = [0, 0, 0, 0]


def _rate_actuator(spec: mujoco.MjSpec, name: str, tendon: str, slope: float, forcerange) -> None:
    """An actuator on ``tendon`` with force ``-slope v`` [N] (v the tendon's rate) clamped to ``forcerange`` [N]."""
    act = spec.add_actuator(name=name, trntype=mujoco.mjtTrn.mjTRN_TENDON, target=tendon)
    act.gainprm[0], act.biastype = 0.0, mujoco.mjtBias.mjBIAS_AFFINE
    act.biasprm[:3] = [0.0, 0.0, -slope]
    act.forcelimited = True
    act.forcerange = list(forcerange)


def _write_damper_law(spec: mujoco.MjSpec, c) -> None:
    """Damper law ``-c [rho v + (1 - rho) sat(v, vk)] - b v|v| - clip(F0 v / vf, -F0, F0)`` as tendon damping and
    clamped actuators."""
    law = c.damper
    susp = element("susp", c.name)
    spec.tendon(susp).damping = [0.0, law.quadratic, 0.0]
    knee = min(law.knee, _BIG_FORCE)
    for side, sign, coefficient in zip(("bound", "rebound"), (-1.0, 1.0), law.coefficients(c.cs)):
        for part, slope, reach in (("linear", law.knee_ratio, _BIG_FORCE),
                                   ("knee", 1.0 - law.knee_ratio, knee)):
            gain = coefficient * slope
            if gain == 0.0:
                continue
            limit = min(abs(gain) * reach, _BIG_FORCE)
            _rate_actuator(spec, element(f"damper_{side}_{part}", c.name), susp, gain,
                           sorted([0.0, -np.sign(gain) * sign * limit]))
    if law.friction > 0:
        _rate_actuator(spec, element("damper_friction", c.name), susp, law.friction_slope,
                       (-law.friction, law.friction))


def _write_bars(spec: mujoco.MjSpec, layout: Layout) -> None:
    """Rewrite each anti-roll bar tendon with coefficients ``[1, -1/track, +1/track]`` and stiffness ``k_roll``."""
    corners = {c.name: c for c in layout.corners}
    bars = {(b.left, b.right): b.k_roll for b in layout.bars}
    for tendon in list(spec.tendons):
        if tendon.name.startswith("arb"):
            roll, left, right = (w.target.name for w in tendon.path)
            sides = (left.removeprefix("wheel_"), right.removeprefix("wheel_"))
            track = corners[sides[0]].y - corners[sides[1]].y
            name = tendon.name
            spec.delete(tendon)
            bar = spec.add_tendon(name=name)
            for joint, coef in ((roll, 1.0), (left, -1.0 / track), (right, 1.0 / track)):
                bar.wrap_joint(joint, coef)
            bar.stiffness = [bars.get(sides, 0.0), 0.0, 0.0]
            bar.springlength = [0.0, 0.0]
