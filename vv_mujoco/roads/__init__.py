"""Roads: ISO 8608 random roads, discrete events, measured profiles, their analysis, and the road under each corner.

Pure numpy/scipy (never imports MuJoCo). SI units: distances and heights [m], spatial frequency ``n`` [cycle/m],
displacement PSDs [m^3] (m^2 per cycle/m).

* :mod:`~vv_mujoco.roads.spectra`: :class:`RoadPSD`, the ISO 8608 displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w``
  with its classes and random-phase synthesis; the two-track coherence :func:`coherence_model`,
  :func:`track_ratio` and a vehicle's :func:`track_model`.
* :mod:`~vv_mujoco.roads.events`: exact height functions ``z(x)`` with exact ``slope(x)`` (:class:`CosineBump`,
  :class:`HalfSineBump`, :class:`SpeedHump`, :class:`Pothole`, :class:`Step`, :class:`Ramp`, :class:`Sine`,
  :class:`SweptSine`) and their sum (:func:`compose`, :class:`Composite`).
* :mod:`~vv_mujoco.roads.profiles`: :class:`Profile`, a sampled piecewise-linear surface (one or two wheel tracks);
  :func:`sampled`, :func:`taper`, :func:`envelope`; measured data with :func:`load_profile`.
* :mod:`~vv_mujoco.roads.analysis`: :func:`welch_psd`, the International Roughness Index :func:`iri` and the ISO
  8608 class :func:`iso8608_class`.
* :mod:`~vv_mujoco.roads.input`: the road height and rate under every corner at a (possibly time-varying) speed,
  as the simulator and the reference solution read it.

References
----------
ISO 8608:2016, *Mechanical vibration - Road surface profiles - Reporting of measured data*; Sayers (1995),
Transportation Research Record 1501, 1-12 and ASTM E1926 (IRI); Kamash & Robson (1978), J. Sound Vib. 57(1),
89-100 (isotropic two-track roads).
"""

from .analysis import IRI_SPEED, iri, iso8608_class, welch_psd
from .events import Composite, CosineBump, HalfSineBump, Pothole, Ramp, Sine, SpeedHump, Step, SweptSine, compose
from .profiles import Profile, envelope, load_profile, sampled, taper
from .spectra import (ISO8608_BAND, ISO8608_CLASSES, RoadPSD, check_psd, coherence_model, track_model,
                      track_ratio)

__all__ = [
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "IRI_SPEED",
    "RoadPSD",
    "check_psd",
    "Profile",
    "CosineBump",
    "HalfSineBump",
    "SpeedHump",
    "Pothole",
    "Step",
    "Ramp",
    "Sine",
    "SweptSine",
    "Composite",
    "coherence_model",
    "track_model",
    "track_ratio",
    "compose",
    "sampled",
    "taper",
    "envelope",
    "load_profile",
    "welch_psd",
    "iri",
    "iso8608_class",
]
