"""The validation report: one self-contained HTML page of the cross-validation checks, their figures and their bars.

``vv-mujoco report --out DIR [--quick] [--benchmark PATH.json]`` (:func:`write_report`) writes ``DIR/index.html``
with every figure embedded as a base64 PNG (each also written beside it as ``DIR/<name>.png``); the page needs no
network, external script or style sheet. Per vehicle of :mod:`vv_mujoco.presets` it shows the parameters and modes,
the rows of :func:`vv_mujoco.validate.validation_rows` (same names, values and bars, so the page and
``vv-mujoco validate`` never disagree), and the data behind them: eigenvalues of MuJoCo beside the twin's, FRFs of
body acceleration, travel and tire force (MuJoCo's sine dwells on the twin's curves, with their errors), the bump
response against the ``solve_ivp`` reference, random-road RMS against the twin, the separation map with its
analytic limit ``Y_sep(f)`` (one-corner models, Jazar & Marzbani 2024, ch. 14), the damper hysteresis loops
(ch. 2.3) and the contact-mode checks; then the generated ISO 8608 roads against their PSD, and optionally the
suspension benchmark's table (the ``benchmark.json`` of ``vv-mujoco benchmark --out DIR``).

Every checked number stands beside its bar; a row that misses it has the CSS class ``miss`` (red), one that meets
it ``pass``, and a row without a bar is ``reported`` only. Each check runs once: ``validation_rows`` yields the
rows and keeps every check's full result (its ``data`` argument), from which the figures and detail tables are
drawn. The quick mode (CI) checks one preset, :data:`QUICK_PRESET`, with the point tire, the contact tire's statics
and fewer FRF frequencies.
"""

from __future__ import annotations

import base64
import dataclasses
import html
import json
import math
import os
import time
import warnings
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from . import plots, presets
from ._checks import ParameterError, writable_path
from .linear import LinearModel
from .roads import RoadPSD, welch_psd
from .separation import separation_map
from .validate import CROSS_COUPLED, NEAR_ZERO, contact_versus_point, road_rows, validation_rows

__all__ = ["QUICK_PRESET", "QUICK_FREQS_HZ", "FULL_FREQS_HZ", "ModelReport", "check_model", "read_benchmark",
           "verdict", "row_html", "write_report"]

QUICK_PRESET = "passenger_quarter_car"
"""The preset of the quick report (``--quick``, the one CI runs)."""

QUICK_FREQS_HZ = (0.5, 1.0, 2.0, 5.0, 11.0, 20.0)
"""Sine-dwell frequencies of the quick report [Hz] (the same 0.5-20 Hz span, the wheel hop included)."""

FULL_FREQS_HZ = (0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0)
"""Sine-dwell frequencies of the full report [Hz]: those of :func:`~vv_mujoco.validate.validation_rows`."""

FRF_SPEED = 10.0
"""Speed of the sine dwells [m/s] (:func:`~vv_mujoco.validate.check_frf`'s default)."""

SEPARATION_FREQS_HZ = np.geomspace(1.0, 25.0, 7)
SEPARATION_RATIOS = np.geomspace(0.5, 2.0, 7)
"""The separation map's grid: road frequencies [Hz] and amplitudes as multiples of ``Y_sep(f)`` [-]."""

HYSTERESIS = (0.03, (0.5, 1.0, 2.0, 4.0))
"""Travel amplitude [m] and frequencies [Hz] of the hysteresis loops (``vv-mujoco hysteresis``'s defaults)."""


@dataclasses.dataclass
class ModelReport:
    """One vehicle's checks: its ``rows`` ``(check, value, bar)`` as :func:`~vv_mujoco.validate.validation_rows`,
    the check results behind them and the figures (``data``), and the warnings raised meanwhile (``notes``)."""

    name: str
    vehicle: object
    rows: list
    data: dict
    notes: list


def check_model(name: str, *, quick: bool = False, progress=None, start: float | None = None) -> ModelReport:
    """Run every check of the preset ``name`` once (plus its separation map for a one-corner model).

    ``progress(line)`` receives one line per row as it is computed (with the time since ``start``, a
    ``time.perf_counter()`` value); the warnings raised (long flights, say) are kept as the report's notes.
    """
    vehicle = getattr(presets, name)()
    start = time.perf_counter() if start is None else start
    say = progress or (lambda line: None)
    data, rows = {}, []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for row in validation_rows(vehicle, freqs_hz=QUICK_FREQS_HZ if quick else FULL_FREQS_HZ,
                                   contact="statics" if quick else True, data=data):
            rows.append(row)
            say(_progress_line(*row, start))
        if len(vehicle.layout().corners) == 1:
            data["separation_map"] = separation_map(vehicle, SEPARATION_FREQS_HZ, SEPARATION_RATIOS, relative=True)
            say(f"  {'separation map (figure)':<52} {time.perf_counter() - start:39.1f}s")
    notes = sorted({f"{w.category.__name__}: {w.message}" for w in caught})
    return ModelReport(name, vehicle, rows, data, notes)


def _progress_line(name: str, value: float, bar: float | None, start: float) -> str:
    limit = f"{'-':>9}" if bar is None else f"{bar:>9.1e}"
    return (f"  {name:<52} {value:>11.3e} {limit}  {_VERDICTS[verdict(value, bar)]:<8} "
            f"{time.perf_counter() - start:7.1f}s")


def read_benchmark(path) -> dict:
    """The ``benchmark.json`` that ``vv-mujoco benchmark --out DIR`` writes: ``machine``, ``seconds``, ``suite``,
    ``seeds`` and ``rows`` (each a :class:`vv_mujoco.envs.benchmark.Score` as a dict); a
    ParameterError when the file is missing or is not that JSON."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"benchmark file {str(path)!r} not found (write it with "
                             "vv-mujoco benchmark --out DIR: DIR/benchmark.json)")
    try:
        scores = json.loads(path.read_text(encoding="utf-8"))
        fields = {f.name for f in dataclasses.fields(_score_class())}
        if not all(fields <= set(row) for row in scores["rows"]):
            raise KeyError(f"rows need {sorted(fields)}")
    except (ValueError, KeyError, TypeError) as error:
        raise ParameterError(f"benchmark file {str(path)!r} is not the benchmark.json of vv-mujoco "
                             f"benchmark: {error}") from None
    return scores


def _score_class():
    from .envs.benchmark import Score  # the environments (gymnasium) load only for a benchmark table

    return Score


_VERDICTS = {"pass": "meets", "miss": "MISSES", "reported": "reported"}


def verdict(value: float, bar: float | None) -> str:
    """``"pass"`` when ``value <= bar``, ``"miss"`` when not (NaN misses), ``"reported"`` without a bar: the CSS
    class of the value's row."""
    if bar is None:
        return "reported"
    return "pass" if bool(value <= bar) else "miss"


def row_html(name: str, value: float, bar: float | None, *details) -> str:
    """One table row: ``name``, the ``details`` cells (text or numbers), the measured ``value``, its ``bar`` and
    the verdict; the row's class is :func:`verdict` (``miss`` is drawn red)."""
    kind = verdict(value, bar)
    cells = [name, *(_text(d) for d in details), f"{value:.3e}", "-" if bar is None else f"{bar:.1e}",
             _VERDICTS[kind]]
    return f'<tr class="{kind}">' + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>"


def _text(value) -> str:
    """A detail cell: numbers to 6 significant digits (complex as ``a + bi``), anything else as text."""
    if isinstance(value, (complex, np.complexfloating)):
        return f"{value.real:.6g} {'-' if value.imag < 0 else '+'} {abs(value.imag):.6g}i"
    if isinstance(value, (float, np.floating)):
        return "-" if np.isnan(value) else f"{value:.6g}"
    return str(value)


def _table(table_id: str, headers, rows) -> str:
    """A table of :func:`row_html` rows under ``headers`` (the last three: value, bar, verdict)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in (*headers, "bar", "verdict"))
    return f'<table id="{table_id}"><thead><tr>{head}</tr></thead><tbody>{"".join(rows)}</tbody></table>'


def _plain_table(headers, rows) -> str:
    """A table of text cells without bars (parameters, modes)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_text(c))}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _figure(out_dir: Path, stem: str, caption: str, draw) -> str:
    """Draw a figure of :mod:`vv_mujoco.plots`, write it as ``out_dir/<stem>.png`` and return its ``<figure>``
    with the PNG embedded as a data URI."""
    path = out_dir / f"{stem}.png"
    plots.save(draw(), path)
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    text = html.escape(caption)
    return (f'<figure><img src="data:image/png;base64,{data}" alt="{text}">'
            f"<figcaption>{text} ({html.escape(path.name)})</figcaption></figure>")


def _bar(model: ModelReport, name: str) -> float | None:
    """The bar of the row ``name`` of ``model`` (the detail tables hold each entry to its row's bar)."""
    return next(bar for row, _, bar in model.rows if row == name)


_UNITS = {"m": "kg", "ms": "kg", "mu": "kg", "Ix": "kg m^2", "Iy": "kg m^2", "k": "N/m", "ks": "N/m", "kt": "N/m",
          "c": "N s/m", "cs": "N s/m", "ct": "N s/m", "ks3": "N/m^3", "a1": "m", "a2": "m", "b1": "m", "b2": "m",
          "k_roll": "N m/rad", "k_roll_front": "N m/rad", "k_roll_rear": "N m/rad"}


def _parameters(obj, prefix: str = "") -> list:
    """``(name, value, unit)`` of every set field of a parameter object, nested ones (corners) by dotted name."""
    rows = []
    for field in dataclasses.fields(obj):
        value = getattr(obj, field.name)
        if dataclasses.is_dataclass(value):
            rows += _parameters(value, f"{prefix}{field.name}.")
        elif value is not None:
            rows.append((prefix + field.name, value, _UNITS.get(field.name, "")))
    return rows


def _parameters_html(model: ModelReport, figure) -> str:
    modes = LinearModel(model.vehicle).modes()
    return (f"<p>{html.escape(type(model.vehicle).__name__)}: {html.escape(_first_line(model.name))}</p>"
            + _plain_table(["parameter", "value", "unit"], _parameters(model.vehicle))
            + "<p>Modes of the analytic twin:</p>"
            + _plain_table(["mode", "undamped frequency [Hz]", "damping ratio [-]", "eigenvalue [1/s]"],
                           [(m.name, m.freq_hz, m.damping_ratio, m.eigenvalue) for m in modes]))


def _first_line(name: str) -> str:
    return " ".join(getattr(presets, name).__doc__.split("\n\n")[0].split())


def _checks_html(model: ModelReport, figure) -> str:
    return _table(f"checks-{model.name}", ["check", "measured"], [row_html(*row) for row in model.rows])


def _eigen_html(model: ModelReport, figure) -> str:
    check, bar = model.data["eigenvalues"], _bar(model, "damped eigenvalues, rel. error")
    rows = [row_html(str(i + 1), float(e), bar, complex(a), complex(m))
            for i, (a, m, e) in enumerate(zip(check["analytic"], check["mujoco"], check["rel_error"]))]
    return (figure("eigenvalues", "damped eigenvalues: MuJoCo's mjd_transitionFD linearization beside the twin's",
                   lambda: plots.plot_eigenvalues(check, bar=bar))
            + _table(f"eigenvalues-{model.name}", ["#", "twin [1/s]", "MuJoCo [1/s]", "rel. error"], rows))


def _frf_html(model: ModelReport, figure) -> str:
    lm, parts = LinearModel(model.vehicle), []
    for tracks, frf in model.data["frf"].items():
        label = "FRF 0.5-20 Hz" + (" roll input" if tracks == "opposite" else "")
        bars = (_bar(model, f"{label}: magnitude rel. error"), _bar(model, f"{label}: phase error [deg]"))
        parts.append(figure(f"frf_{tracks}", f"FRFs per metre of road, {tracks} tracks at {FRF_SPEED:g} m/s: the "
                            f"twin's curves and MuJoCo's sine dwells at {', '.join(f'{f:g}' for f in frf['freqs_hz'])}"
                            " Hz; squares: near a zero, |error| / peak",
                            lambda frf=frf, tracks=tracks: plots.plot_frf_check(
                                lm, frf, speed=FRF_SPEED, bars=bars, near_zero=NEAR_ZERO,
                                excluded=CROSS_COUPLED[tracks])))
    return "".join(parts)


def _bump_html(model: ModelReport, figure) -> str:
    parts, skip = [], CROSS_COUPLED["identical"]
    for tire, run in model.data["bump"].items():
        prefix = "contact: " if tire == "contact" else ""
        bar = _bar(model, f"{prefix}bump 5 cm x 1 m at 10 m/s, max error / peak")
        title = f"{tire} tire: cosine bump 5 cm x 1 m at 10 m/s, MuJoCo (dashed) vs solve_ivp (solid)"
        parts.append(figure(f"bump_{tire}", title, lambda run=run, bar=bar, title=title: plots.plot_bump_check(
            run, bar=bar, excluded=skip, title=title)))
        parts.append(_table(f"bump-{tire}-{model.name}", ["output", "max |error| / peak"],
                            [row_html(n, e, None if n in skip else bar)
                             for n, e in run["max_error_over_peak"].items()]))
        parts.append(f"<p>{tire} tire: a separating bump (10 cm x 0.5 m at 15 m/s) against solve_ivp's contact "
                     "events:</p>" + _separating_bump_html(model, tire))
    return "".join(parts)


def _separating_bump_html(model: ModelReport, tire: str) -> str:
    prefix = "contact: " if tire == "contact" else ""
    rows = []
    for corner, v in model.data["separation"][tire].items():
        where = corner or "the corner"
        rows.append(row_html(f"{where}: airborne time [s]", abs(v["airborne_error"]),
                             _bar(model, f"{prefix}separating bump: airborne time, rel. error"), v["airborne_s"],
                             v["reference_airborne_s"]))
        rows.append(row_html(f"{where}: peak lift [m]", abs(v["lift_error"]),
                             _bar(model, f"{prefix}separating bump: peak lift, rel. error"), v["lift_m"],
                             v["reference_lift_m"]))
    return _table(f"separation-{tire}-{model.name}", ["quantity", "MuJoCo", "solve_ivp", "|rel. error|"], rows)


def _rms_html(model: ModelReport, figure) -> str:
    parts = []
    for tire, rms in model.data["rms"].items():
        name = ("contact: class C RMS vs analytic" if tire == "contact" else "class C road at 20 m/s, RMS rel. error")
        bar = _bar(model, name)
        title = f"{tire} tire: ISO 8608 class C at 20 m/s, {rms['record_s']:g} s record"
        parts.append(figure(f"rms_{tire}", f"random road RMS, {title}", lambda rms=rms, bar=bar, title=title:
                            plots.plot_rms_check(rms, bar=bar, title=title)))
        rows = [row_html(n, abs(rms["rel_error"][n]), bar, rms["simulated"][n], rms["analytic"][n],
                         rms["realization"][n], rms["rel_error_realization"][n]) for n in rms["simulated"]]
        if tire == "contact":
            versus = _bar(model, "contact: class C RMS vs point tire")
            rows += [row_html(f"{n}: contact / point tire - 1", abs(contact_versus_point(model.data["rms"], n)), versus,
                              rms["simulated"][n], model.data["rms"]["point"]["simulated"][n], "", "")
                     for n in rms["simulated"]]
        parts.append(f"<p>Airborne share of the samples: {rms['airborne_fraction']:.3g}.</p>" + _table(
            f"rms-{tire}-{model.name}", ["output", "MuJoCo RMS", "twin RMS (ensemble)", "twin RMS (realization)",
                                         "vs realization, rel.", "|rel. error| vs ensemble"], rows))
    return "".join(parts)


def _separation_html(model: ModelReport, figure) -> str:
    result = model.data["separation_map"]
    hit = result.separated.any(axis=1)
    first = np.where(hit, result.amplitudes[np.arange(result.freqs.size), np.argmax(result.separated, axis=1)],
                     np.nan)
    rows = [row_html(f"{f:.4g} Hz", float(onset / limit), None, 1e3 * limit, 1e3 * onset)
            for f, limit, onset in zip(result.freqs, result.limit, first)]
    return (figure("separation_map", "steady harmonic roads at 20 m/s: airborne time fraction over the (frequency, "
                   "amplitude) grid and the analytic onset Y_sep(f) = F_0 / |H_F(f)| (Jazar & Marzbani 2024, "
                   "ch. 14.2.2)", lambda: plots.plot_separation_map(result))
            + f"<p>Grid amplitudes {SEPARATION_RATIOS[0]:g}-{SEPARATION_RATIOS[-1]:g} x Y_sep(f), "
              f"{SEPARATION_RATIOS.size} log-spaced: the first that separates bounds the onset (reported).</p>"
            + _table(f"separation-map-{model.name}", ["frequency", "Y_sep(f) [mm]", "first separating amplitude "
                                                      "[mm]", "first / Y_sep"], rows))


def _damper_laws(vehicle) -> dict:
    """One corner per distinct damper law (damping, law, semi-active damper), by the names of the corners that
    share it; the 1/8 car's only damper is its element ``c`` (the layout's ``ct``)."""
    groups = {}
    for corner in vehicle.layout().corners:
        law = corner if corner.cs is not None else dataclasses.replace(corner, cs=corner.ct)
        groups.setdefault((law.cs, law.damper, law.semi_active), []).append(law)
    return {", ".join(c.name or "the corner" for c in group): group[0] for group in groups.values()}


def _hysteresis_html(model: ModelReport, figure) -> str:
    amplitude, freqs = HYSTERESIS
    parts = []
    for i, (names, corner) in enumerate(_damper_laws(model.vehicle).items()):
        parts.append(figure(f"hysteresis_{i}", f"damper force against travel of {names} ({corner.cs:g} N s/m), "
                            f"amplitude {amplitude:g} m: an ellipse for a linear damper (Jazar & Marzbani 2024, "
                            "ch. 2.3, eq. 2.36), energy per cycle pi c omega A^2 (eq. 4.13)",
                            lambda corner=corner: plots.plot_hysteresis(corner, amplitude, freqs)))
    return "".join(parts)


def _contact_html(model: ModelReport, figure) -> str:
    cell = model.data.get("contact_static")
    if cell is None:
        return "<p>Not run.</p>"
    bar = _bar(model, "contact: static deflection in a grid cell")
    rows = [row_html(f"{offset:g} dx: {key.replace('_', ' ')}", value, bar)
            for offset, errors in cell.items() for key, value in errors.items()]
    extra = ("" if "contact" in model.data["bump"] else " The quick report runs the contact tire's statics only; "
             "the full report adds its bumps and random road.")
    return (f"<p>The hfield contact tire standing at offsets within a 5 cm grid cell (fractions of dx), creeping at "
            f"1 mm/s: tire deflection against F_static / kt and load against the analytic statics.{extra}</p>"
            + _table(f"contact-{model.name}", ["offset: quantity", "|rel. error|"], rows))


def _notes_html(model: ModelReport, figure) -> str:
    if not model.notes:
        return "<p>No warnings.</p>"
    return "<ul>" + "".join(f"<li>{html.escape(note)}</li>" for note in model.notes) + "</ul>"


_SECTIONS = (("parameters and modes", _parameters_html), ("checks", _checks_html), ("eigenvalues", _eigen_html),
             ("frequency responses", _frf_html), ("bump responses", _bump_html), ("random road", _rms_html),
             ("tire-road separation", _separation_html), ("damper hysteresis", _hysteresis_html),
             ("contact mode", _contact_html), ("warnings", _notes_html))
"""The sections of a vehicle's part of the page, in order (separation for one-corner models only)."""


def _model_html(model: ModelReport, out_dir: Path) -> tuple[str, str]:
    """A vehicle's table of contents entry and its section of the page (figures written to ``out_dir``)."""
    def figure(stem, caption, draw):
        """:func:`_figure` with the vehicle's name before the file's stem."""
        return _figure(out_dir, f"{model.name}_{stem}", caption, draw)

    sections = [(title, render) for title, render in _SECTIONS
                if title != "tire-road separation" or "separation_map" in model.data]
    anchors = [f"{model.name}-{title.split()[0]}" for title, _ in sections]
    toc = (f'<li><a href="#{model.name}">{model.name}</a> {_count_html(model.rows)}<ol>'
           + "".join(f'<li><a href="#{a}">{t}</a></li>' for a, (t, _) in zip(anchors, sections)) + "</ol></li>")
    body = f'<section id="{model.name}"><h2>{model.name}</h2>' + "".join(
        f'<h3 id="{a}">{t}</h3>{render(model, figure)}' for a, (t, render) in zip(anchors, sections))
    return toc, body + "</section>"


def _count_html(rows) -> str:
    """``n meet, m miss, k reported`` of rows ``(check, value, bar)``, the misses in red."""
    kinds = [verdict(value, bar) for _, value, bar in rows]
    miss = kinds.count("miss")
    return (f'<span class="pass">{kinds.count("pass")} meet their bar</span>, '
            f'<span class="{"miss" if miss else "pass"}">{miss} miss</span>, {kinds.count("reported")} reported')


ROAD_BAND = (0.011, 2.83)
"""The ISO 8608 classification band [cycle/m] of the generated roads (:func:`~vv_mujoco.validate.check_road_psd`'s
default)."""


def _road_html(rows, out_dir: Path) -> str:
    """The generated roads' rows and a class C profile's Welch PSD against its ISO 8608 target (20 km, seed 0)."""
    psd = RoadPSD.iso8608("C", n_min=ROAD_BAND[0], n_max=ROAD_BAND[1])
    n, welch = welch_psd(psd.sample(20000.0, 0.1, 0))
    keep = (n >= ROAD_BAND[0]) & (n <= ROAD_BAND[1])
    title = "ISO 8608 class C, 20 km at dx 0.1 m, seed 0"
    caption = (f"{title}: Welch PSD of the generated profile against G_d(n) (ISO 8608) "
               f"over the synthesized band {ROAD_BAND[0]:g}-{ROAD_BAND[1]:g} cycle/m")
    return (_table("roads", ["check", "measured"], [row_html(*row) for row in rows])
            + _figure(out_dir, "road_psd", caption, lambda: plots.plot_road_psd(
                n[keep], welch[keep], psd.psd(n[keep]), band=ROAD_BAND, title=title)))


def _benchmark_html(scores: dict) -> str:
    """The suspension benchmark's rows (no bars: reported)."""
    keys = ("env_id", "suite", "road_class", "speed", "cost", "cost_ci", "expected", "fraction", "fraction_ci",
            "improvement_ci", "separation", "strikes")
    rows = [row_html(r["policy"], _number(r["improvement"]), None, *(_number(r[k]) for k in keys))
            for r in scores["rows"]]
    return (f"<p>From vv-mujoco benchmark: {scores.get('seeds', '?')} held-out roads per condition. Mean cost per "
            "step [m^2/s^4], the fraction of the optimal improvement [-] (linear suite only) and the cost reduction "
            "against the passive car, 1 - J / J_passive [-], with their 95 % confidence half-widths; the twin's "
            "expected cost of the linear controllers; the largest corner's lift-off share and the bump-stop "
            "strikes. Reported without bars.</p>"
            + _table("benchmark", ["policy", "task", "suite", "class", "speed [m/s]", "cost", "cost +-95%",
                                   "twin's cost", "fraction", "fraction +-95%", "improvement +-95%", "lift-off",
                                   "strikes", "improvement"], rows))


def _number(value):
    """A benchmark.json value, its null (no optimum, no twin) as NaN."""
    return math.nan if value is None else value


_STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1400px; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
tr.miss td, span.miss { color: #b00000; font-weight: bold; } tr.miss td { background: #fde8e8; }
span.pass, tr.pass td:last-child { color: #106010; } tr.reported td { color: #555; }
figure { margin: 0.8em 0; } img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
"""

_SCRIPT = """
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (im) { return im.complete && im.naturalWidth > 0; }).length;
  var out = document.getElementById("images-loaded");
  out.textContent = loaded + " of " + images.length + " figures loaded";
  out.setAttribute("data-loaded", String(loaded));
  out.setAttribute("data-total", String(images.length));
});
"""
"""Counts the figures the browser decoded into ``#images-loaded`` (read back by ``tests/test_report.py``)."""


def _page(parts: dict, rows, *, quick: bool, seconds: float) -> str:
    """The whole page: summary, table of contents and the ``parts`` (title -> (toc entry, body))."""
    import mujoco

    from . import __version__

    misses = "".join(f'<li class="miss"><span class="miss">{html.escape(where)}: {html.escape(name)}: '
                     f"{value:.3e} &gt; {bar:.1e}</span></li>" for where, (name, value, bar) in rows
                     if verdict(value, bar) == "miss")
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    mode = f"quick ({QUICK_PRESET}, point tire and contact statics)" if quick else "full (every preset)"
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vv_mujoco validation report"
            f"</title><style>{_STYLE}</style><script>{_SCRIPT}</script></head><body>"
            "<h1>vv_mujoco: MuJoCo against the analytic twins and solve_ivp</h1>"
            f"<p>{mode}; {stamp}; vv_mujoco {__version__}, MuJoCo {mujoco.__version__}; computed in {seconds:.0f} s. "
            '<span id="images-loaded">figures not loaded yet</span></p>'
            f"<p><strong>Summary:</strong> {_count_html([row for _, row in rows])} (of {len(rows)} checks; a row "
            "passes when its value is at most its bar, rows without a bar are reported only).</p>"
            + (f"<ul>{misses}</ul>" if misses else "")
            + "<nav><h2>Contents</h2><ol>" + "".join(toc for toc, _ in parts.values()) + "</ol></nav>"
            + "".join(body for _, body in parts.values()) + "</body></html>\n")


def _part(anchor: str, title: str, body: str) -> tuple[str, str]:
    return (f'<li><a href="#{anchor}">{html.escape(title)}</a></li>',
            f'<section id="{anchor}"><h2>{html.escape(title)}</h2>{body}</section>')


def write_report(out_dir, *, quick: bool = False, benchmark=None, progress=None) -> Path:
    """Run the checks and write the self-contained page ``out_dir/index.html`` with its figures beside it.

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder of the page (created if missing); each figure is also written there as a PNG.
    quick : bool
        Check :data:`QUICK_PRESET` only (point tire, the contact tire's statics, :data:`QUICK_FREQS_HZ`; about
        20 s), instead of every preset with every check of ``vv-mujoco validate``.
    benchmark : str or os.PathLike, optional
        The ``benchmark.json`` of ``vv-mujoco benchmark --out DIR``, shown as a table (:func:`read_benchmark`).
    progress : callable, optional
        ``progress(line)`` receives a line per computed row.

    Returns
    -------
    pathlib.Path
        The page's path. Raises ParameterError (before any check runs) for an unwritable folder, a bad benchmark
        file or a missing matplotlib (``pip install 'vv_mujoco[plot]'``).
    """
    if not isinstance(out_dir, (str, os.PathLike)):
        raise ParameterError(f"out_dir must be a folder path (str or os.PathLike), got {out_dir!r}")
    index = writable_path("out_dir", Path(out_dir) / "index.html")
    scores = None if benchmark is None else read_benchmark(benchmark)
    try:
        plots.require_pyplot()
    except ImportError as error:
        raise ParameterError(str(error)) from None
    say, start = progress or (lambda line: None), time.perf_counter()
    names = [QUICK_PRESET] if quick else list(presets.__all__)
    say("generated ISO 8608 profiles vs their PSD")
    road = road_rows("C", (0,)) if quick else road_rows()
    for row in road:
        say(_progress_line(*row, start))
    rows, parts = [("roads", row) for row in road], {}
    for i, name in enumerate(names, 1):
        say(f"[{i}/{len(names)}] {name}")
        model = check_model(name, quick=quick, progress=say, start=start)
        rows += [(name, row) for row in model.rows]
        parts[name] = _model_html(model, index.parent)
    parts["roads"] = _part("roads", "generated ISO 8608 roads", _road_html(road, index.parent))
    if scores is not None:
        parts["benchmark"] = _part("benchmark", "suspension benchmark", _benchmark_html(scores))
    index.write_text(_page(parts, rows, quick=quick, seconds=time.perf_counter() - start), encoding="utf-8")
    return index
