"""The validation report (``vv-mujoco report``): the quick page is generated once and opened in headless Chromium
(every figure decoded, the screenshot not blank); its rows are those of ``validation_rows`` (names, values and
bars); its eigenvalue and separation-limit tables equal independent computations; a row above its bar is drawn
with the ``miss`` class; bad output folders, benchmark files and a missing matplotlib exit 2 with one line.

References: ``LinearModel.eigenvalues`` and the quarter car's two-mass equations solved here by hand for the tire
force FRF, ``Y_sep(f) = (ms + mu) g / |H_F(f)|`` (Jazar & Marzbani 2024, ch. 14.2.2).
"""

import base64
import json
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from itertools import islice
from pathlib import Path

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco import cli, report
from vv_mujoco.validate import validation_rows

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"]

BENCHMARK = {"machine": "test", "seconds": 1.0, "suite": "full", "seeds": 5,
             "rows": [{"env_id": "vv_mujoco/QuarterCarActiveLQ-v0", "suite": "linear", "road_class": "C",
                       "speed": 20.0, "policy": "skyhook", "cost": 0.5, "cost_ci": 0.05, "fraction": 0.89,
                       "fraction_ci": 0.26, "improvement": 0.29, "improvement_ci": 0.08, "expected": 0.48,
                       "optimum": 0.4, "passive": 0.7, "seeds": 5, "episode_seconds": 10.0, "a_w": 0.5,
                       "accel_rms": 0.6, "vdv": 1.1, "mtvv": 0.7, "travel_rms": 0.01, "travel_use": 0.4,
                       "tire_load": 0.2, "separation": 0.0, "strikes": 0.0, "force_rms": 300.0, "power": 20.0}]}


class _Tables(HTMLParser):
    """Every ``<table id=...>`` of a page: its rows as ``(class, [cell texts])``."""

    def __init__(self):
        super().__init__()
        self.tables, self._rows, self._row, self._cell = {}, None, None, None

    def handle_starttag(self, tag, attrs):
        """Open a table (by id), a row (with its class) or a cell."""
        attrs = dict(attrs)
        if tag == "table":
            self._rows = self.tables.setdefault(attrs.get("id"), [])
        elif tag == "tr" and self._rows is not None:
            self._row = (attrs.get("class"), [])
            self._rows.append(self._row)
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_data(self, data):
        """Collect a cell's text."""
        if self._cell is not None:
            self._cell.append(data)

    def handle_endtag(self, tag):
        """Close a cell or a table."""
        if tag in ("td", "th") and self._cell is not None:
            self._row[1].append("".join(self._cell))
            self._cell = None
        elif tag == "table":
            self._rows = None


def _tables(page: str) -> dict:
    """The page's tables by id, header row dropped."""
    parser = _Tables()
    parser.feed(page)
    return {key: rows[1:] for key, rows in parser.tables.items()}


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    """The quick report with a one-row benchmark table: ``(index.html path, page text, tables by id)``."""
    folder = tmp_path_factory.mktemp("report")
    scores = folder / "benchmark.json"
    scores.write_text(json.dumps(BENCHMARK))
    index = report.write_report(folder / "out", quick=True, benchmark=scores)
    page = index.read_text(encoding="utf-8")
    return index, page, _tables(page)


def _chromium() -> str:
    path = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").is_file() else None)
    if path is None:
        pytest.skip("no Chromium for the browser test: apt-get install chromium")
    return path


def _browse(index: Path, tmp_path, *extra) -> subprocess.CompletedProcess:
    profile = tmp_path / "chromium-profile"
    profile.mkdir(exist_ok=True)
    return subprocess.run([_chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *extra, index.as_uri()],
                          capture_output=True, text=True, timeout=180, check=True)


@pytest.mark.slow
def test_every_figure_loads_in_a_browser_and_the_page_is_not_blank(quick_report, tmp_path):
    """Asserts headless Chromium decodes every <img> of the page (the page's own script counts those complete with
    a natural width) and that a 1280 x 2000 screenshot has contrast (pixel standard deviation > 0.05)."""
    import matplotlib.image

    index, page, _ = quick_report
    images = len(re.findall(r"<img\b", page))
    dom = _browse(index, tmp_path, "--virtual-time-budget=10000", "--dump-dom").stdout
    counted = re.search(r'id="images-loaded" data-loaded="(\d+)" data-total="(\d+)"', dom)
    assert counted, "the page's load script did not run"
    assert images >= 7 and int(counted.group(1)) == int(counted.group(2)) == images
    shot = tmp_path / "page.png"
    _browse(index, tmp_path, f"--screenshot={shot}", "--window-size=1280,2000")
    pixels = matplotlib.image.imread(shot)[..., :3]
    assert pixels.shape[:2] == (2000, 1280) and pixels.std() > 0.05


@pytest.mark.slow
def test_the_page_is_self_contained_with_each_figure_beside_it(quick_report):
    """Asserts every figure is a PNG data URI equal to the file written beside the page, that nothing is fetched
    from elsewhere (no external src, href or style sheet) and that the inline style draws miss rows red."""
    index, page, _ = quick_report
    figures = re.findall(r'<img src="data:image/png;base64,([^"]+)"[^>]*><figcaption>[^<]*\(([^)]+\.png)\)', page)
    assert len(figures) == len(re.findall(r"<img\b", page))
    for data, name in figures:
        assert base64.b64decode(data) == (index.parent / name).read_bytes()
    assert not re.search(r'(src|href)="(?!data:|#)', page) and "<link" not in page
    assert re.search(r"tr\.miss td[^{]*\{[^}]*color: #b00000", page)


@pytest.mark.slow
def test_the_rows_are_those_of_validation_rows(quick_report):
    """Asserts the quick page's check table has the names, bars and values of validation_rows on the same preset
    and frequencies up to its contact statics row (the quick report's light contact check), all marked passing."""
    _, _, tables = quick_report
    page_rows = tables[f"checks-{report.QUICK_PRESET}"]
    car = getattr(vv.presets, report.QUICK_PRESET)()
    expected = list(islice(validation_rows(car, freqs_hz=report.QUICK_FREQS_HZ), len(page_rows)))
    assert expected[-1][0] == page_rows[-1][1][0] == "contact: static deflection in a grid cell"
    for (kind, (name, value, bar, verdict)), (name_v, value_v, bar_v) in zip(page_rows, expected):
        assert name == name_v and float(bar) == bar_v
        assert float(value) == pytest.approx(value_v, rel=1e-3, abs=1e-12)
        assert kind == "pass" and verdict == "meets"


@pytest.mark.slow
def test_the_eigenvalue_table_holds_the_twins_eigenvalues(quick_report):
    """Asserts the twin column of the eigenvalue table equals LinearModel.eigenvalues to its 6 printed digits."""
    _, _, tables = quick_report
    shown = [complex(cells[1].replace(" ", "").replace("i", "j"))
             for _, cells in tables[f"eigenvalues-{report.QUICK_PRESET}"]]
    twin = vv.LinearModel(getattr(vv.presets, report.QUICK_PRESET)()).eigenvalues()
    np.testing.assert_allclose(sorted(shown, key=lambda z: (z.real, z.imag)),
                               sorted(twin, key=lambda z: (z.real, z.imag)), rtol=1e-5)


def _quarter_car_limit(car, freqs_hz) -> np.ndarray:
    """``(ms + mu) g / |H_F|`` with the tire force FRF of the two-mass equations solved here [m]."""
    limit = []
    for f in freqs_hz:
        w = 2 * np.pi * f
        dynamic = np.array([[car.ks - w**2 * car.ms + 1j * w * car.cs, -car.ks - 1j * w * car.cs],
                            [-car.ks - 1j * w * car.cs, car.ks + car.kt - w**2 * car.mu + 1j * w * car.cs]])
        wheel = np.linalg.solve(dynamic, [0.0, car.kt])[1]
        limit.append((car.ms + car.mu) * 9.81 / abs(car.kt * (1.0 - wheel)))
    return np.array(limit)


@pytest.mark.slow
def test_the_separation_limit_is_the_closed_form(quick_report):
    """Asserts the page's Y_sep(f) column equals (ms + mu) g / |H_F(f)| of the quarter car solved by hand."""
    _, _, tables = quick_report
    rows = tables[f"separation-map-{report.QUICK_PRESET}"]
    shown = np.array([float(cells[1]) for _, cells in rows]) * 1e-3
    car = getattr(vv.presets, report.QUICK_PRESET)()
    np.testing.assert_allclose(shown, _quarter_car_limit(car, report.SEPARATION_FREQS_HZ), rtol=1e-5)


@pytest.mark.slow
def test_the_benchmark_rows_are_reported_without_a_bar(quick_report):
    """Asserts the benchmark file's row is on the page, reported (no bar), with its suite, its fraction of the
    optimum and its cost reduction against the passive car."""
    _, _, tables = quick_report
    (kind, cells), = tables["benchmark"]
    assert kind == "reported" and cells[0] == "skyhook" and cells[2] == "linear"
    assert float(cells[8]) == pytest.approx(0.89) and float(cells[-3]) == pytest.approx(0.29)


def test_a_row_above_its_bar_is_drawn_as_a_miss():
    """Asserts row_html gives a value above its bar (and NaN) the class miss, one at or below it pass, and one
    without a bar reported; the page's style sheet draws miss rows red."""
    assert '<tr class="miss">' in report.row_html("FRF magnitude", 0.02, 0.01)
    assert '<tr class="miss">' in report.row_html("FRF magnitude", float("nan"), 0.01)
    assert '<tr class="pass">' in report.row_html("FRF magnitude", 0.01, 0.01)
    assert '<tr class="reported">' in report.row_html("cost", 3.0, None, "skyhook")
    assert "MISSES" in report.row_html("x", 2.0, 1.0) and "2.000e+00" in report.row_html("x", 2.0, 1.0)


def _one_line_error(capsys) -> str:
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and captured.err.startswith("vv-mujoco: error:"), captured.err
    return captured.err


def test_a_file_as_out_folder_exits_2_with_one_line(tmp_path, capsys):
    """Asserts --out naming an existing file exits 2 with one error line naming --out, before any check runs."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert cli.main(["report", "--quick", "--out", str(blocker)]) == 2
    assert "--out" in _one_line_error(capsys)


@pytest.mark.parametrize("content", [None, "{not json", json.dumps({"rows": [{"policy": "x"}]})],
                         ids=["missing", "not_json", "not_scores"])
def test_a_bad_benchmark_file_exits_2_with_one_line(content, tmp_path, capsys):
    """Asserts a missing, unreadable or foreign --benchmark file exits 2 with one error line naming the file, and
    nothing is written."""
    path = tmp_path / "scores.json"
    if content is not None:
        path.write_text(content)
    assert cli.main(["report", "--quick", "--out", str(tmp_path / "out"), "--benchmark", str(path)]) == 2
    assert "scores.json" in _one_line_error(capsys)
    assert not (tmp_path / "out" / "index.html").exists()


def test_without_matplotlib_the_report_names_the_extra(tmp_path, monkeypatch, capsys):
    """Asserts the report without matplotlib exits 2 at once with one line naming pip install 'vv_mujoco[plot]'."""
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    assert cli.main(["report", "--quick", "--out", str(tmp_path / "out")]) == 2
    assert "pip install 'vv_mujoco[plot]'" in _one_line_error(capsys)


def test_report_help_shows_every_default(capsys):
    """Asserts vv-mujoco report --help prints the defaults of its options."""
    with pytest.raises(SystemExit) as exit_:
        cli.main(["report", "--help"])
    assert exit_.value.code == 0 and "(default:" in capsys.readouterr().out
