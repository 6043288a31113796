"""Parameter objects: validation with clear errors, presets, and the generic layout."""

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vv_mujoco as vv

GOOD_QC = dict(ms=375.0, mu=45.0, ks=20e3, cs=1.5e3, kt=200e3, ct=0.0)


@pytest.mark.parametrize("field, value, match", [
    ("ms", -1.0, r"ms must be a finite number > 0 kg"),
    ("mu", 0.0, r"mu must be a finite number > 0 kg"),
    ("ks", math.nan, r"ks must be a finite number > 0 N/m"),
    ("cs", -5.0, r"cs must be a finite number >= 0 N s/m"),
    ("kt", math.inf, r"kt must be a finite number > 0 N/m"),
    ("ct", -1e-3, r"ct must be a finite number >= 0 N s/m"),
    ("ks", "stiff", r"ks must be a finite number"),
])
def test_quarter_car_rejects_bad_field(field, value, match):
    """Asserts that each invalid quarter-car field raises a ValueError naming the field, its range and unit."""
    with pytest.raises(ValueError, match=match):
        vv.QuarterCar(**{**GOOD_QC, field: value})


@pytest.mark.parametrize("kwargs, match", [
    (dict(m=0.0, k=1e4, c=10.0), r"m must be a finite number > 0 kg"),
    (dict(m=1.0, k=-1e4, c=10.0), r"k must be a finite number > 0 N/m"),
    (dict(m=1.0, k=1e4, c=-1.0), r"c must be a finite number >= 0 N s/m"),
])
def test_one_eighth_car_rejects_bad_field(kwargs, match):
    """Asserts that invalid 1/8-car fields raise naming the field."""
    with pytest.raises(ValueError, match=match):
        vv.OneEighthCar(**kwargs)


bad_numbers = st.one_of(st.just(math.nan), st.just(math.inf), st.just(-math.inf),
                        st.floats(max_value=-1e-9, allow_nan=False), st.just(0.0))


@settings(max_examples=150, deadline=None)
@given(field=st.sampled_from(["ms", "mu", "ks", "kt"]), value=bad_numbers)
def test_random_invalid_positive_fields_raise(field, value):
    """Asserts that any non-finite or non-positive mass or stiffness raises a ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=rf"^{field} must be"):
        vv.QuarterCar(**{**GOOD_QC, field: value})


@settings(max_examples=100, deadline=None)
@given(field=st.sampled_from(["cs", "ct"]),
       value=st.one_of(st.just(math.nan), st.just(math.inf), st.floats(max_value=-1e-9, allow_nan=False)))
def test_random_invalid_damping_raises(field, value):
    """Asserts that negative or non-finite damping raises a ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=rf"^{field} must be"):
        vv.QuarterCar(**{**GOOD_QC, field: value})


def test_parameters_are_frozen_floats():
    """Asserts that parameter objects are immutable and store floats."""
    qc = vv.QuarterCar(ms=375, mu=45, ks=20000, cs=1500, kt=200000)
    assert isinstance(qc.ms, float) and isinstance(qc.ks, float)
    with pytest.raises(AttributeError):
        qc.ms = 1.0


# A citation: an author (or body) with a year, "Author (1992)" or "Author et al. 1986"; a web address; or a standard.
_CITATION = re.compile(r"[A-Z][A-Za-z&.-]*(?: [a-z&.]+| [A-Z][A-Za-z&.-]*)*,? \(?(?:19|20)\d\d\b"
                       r"|https?://[\w.-]+\.\w+|\b(?:ASTM|ISO|SAE) [A-Z]?\d+")

# The source each preset names, typed in from its provenance.
PRESET_SOURCES = {
    "passenger_quarter_car": ("Gillespie (1992)", "Wong (2008)"),
    "mathworks_quarter_car": ("https://www.mathworks.com/help/robust/examples/",),
    "bus_quarter_car": ("https://ctms.engin.umich.edu",),
    "golden_car": ("Sayers et al. 1986", "ASTM E1926"),
    "one_eighth_car": ("Gillespie 1992", "Wong 2008"),
    "jazar_full_car": ("Jazar", "2017", "Example 508"),
    "jazar_bicycle_car": ("Jazar 2017, Example 508",),
    "jazar_half_car": ("Jazar 2017, Example 508",),
}


def test_every_preset_has_a_typed_in_source():
    """Asserts that the source table covers exactly the presets (a new preset needs its source here)."""
    assert set(PRESET_SOURCES) == set(vv.presets.__all__)


@pytest.mark.parametrize("name", vv.presets.__all__)
def test_presets_are_valid_and_cite_their_source(name):
    """Asserts that every preset builds a valid vehicle and that its docstring cites its source: an author-year, a
    web address or a standard, and the source typed in for it in PRESET_SOURCES."""
    factory = getattr(vv.presets, name)
    assert factory().layout().corners
    doc = " ".join((factory.__doc__ or "").split())
    assert _CITATION.search(doc), f"{name} cites no author-year, web address or standard"
    for source in PRESET_SOURCES[name]:
        assert source in doc, f"{name} does not name its source {source!r}"


@pytest.mark.parametrize("doc, cites", [
    ("A typical passenger car with soft springs and a stiff tire.", False),
    ("The quarter car of the project's calibration notes, 375 kg on 20 kN/m.", False),
    ("Inside the ranges of Gillespie (1992) for passenger cars.", True),
    ("The Golden Car (Sayers et al. 1986).", True),
    ("MathWorks example, https://www.mathworks.com/help/robust/examples/x.html.", True),
    ("The IRI reference quarter car of ASTM E1926.", True),
])
def test_citation_pattern_tells_a_source_from_a_description(doc, cites):
    """Asserts that the citation check refuses descriptions without a source and accepts the three citation forms."""
    assert bool(_CITATION.search(doc)) is cites
