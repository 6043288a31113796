"""Tests of ``vv-mujoco design ...`` (vv_mujoco.design.cli, registered on the parser of vv_mujoco.cli).

Each command's printed optimum is checked against an independent closed form; the figures are drawn to files.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from vv_mujoco import ParameterError
from vv_mujoco.cli import build_parser, main


def _run(argv, capsys):
    args = build_parser().parse_args(["design", *argv])
    code = args.func(args)
    return code, capsys.readouterr().out


def test_help_shows_every_default_with_its_unit(capsys):
    """Asserts `design rms --help` lists the defaults (ArgumentDefaultsHelpFormatter) and the units of the options."""
    with pytest.raises(SystemExit):
        build_parser().parse_args(["design", "rms", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for fragment in ("(default: 20.0)", "speed [m/s]", "suspension stiffness range [N/m]", "damping range [N s/m]",
                     "natural frequency range [Hz]", "travel budget to report the optimum at [mm]"):
        assert fragment in text, fragment


def test_rms_command_prints_the_closed_form_optimum_and_draws_the_chart(capsys, tmp_path):
    """Asserts `design rms` on an unbounded white road prints, at a 12 mm budget, the softest spring and
    cs = q (ms + mu) / (2 s^2) with q = 2 pi^2 n0^2 Gd(n0) v, and writes the chart."""
    path = tmp_path / "rms.png"
    code, out = _run(["rms", "--road", "white", "--f-max", "0", "--travel", "12", "--plot", str(path)], capsys)
    assert code == 0 and path.stat().st_size > 10_000
    q = 2 * np.pi**2 * 0.1**2 * 256e-6 * 20.0
    expected = q * 420.0 / (2 * 0.012**2)
    line = next(line for line in out.splitlines() if line.startswith("optimum at"))
    assert "ks = 12000 N/m" in line
    assert float(re.search(r"cs = ([0-9.]+) N s/m", line).group(1)) == pytest.approx(expected, rel=1e-4)


@pytest.mark.slow
def test_rms_command_simulates_the_chart_on_realizations_of_the_iso_road(capsys):
    """Asserts `design rms --simulate` on a 2 x 2 grid (4 road seeds x 60 s) prints MuJoCo's RMS acceleration and
    travel within 2 % of the analytic chart's (the random-road bar) and the analytic grid's optimum at the budget;
    with a white road it is refused, naming the option."""
    code, out = _run(["rms", "--simulate", "--grid", "2", "2", "--ks-range", "14e3", "28e3", "--cs-range", "640",
                      "1800", "--seeds", "4", "--duration", "60", "--travel", "12"], capsys)
    assert code == 0
    worst = re.search(r"worst accel ([0-9.]+) %, travel ([0-9.]+) %", out)
    assert float(worst.group(1)) < 2.0 and float(worst.group(2)) < 2.0
    optima = [line.split(": ", 1)[1].split(", ", 1)[1] for line in out.splitlines() if "grid optimum at" in line]
    assert len(optima) == 2 and optima[0] == optima[1] and "ks = 14000 N/m" in optima[0], optima
    with pytest.raises(ParameterError, match="--simulate .* --road iso"):
        _run(["rms", "--simulate", "--road", "white"], capsys)


def test_absorber_command_prints_den_hartogs_tuning(capsys, tmp_path):
    """Asserts `design absorber --mass-ratio 0.1` prints f = 1/1.1, the peak sqrt(21) and k2 = m2 (w1/1.1)^2."""
    code, out = _run(["absorber", "--mass-ratio", "0.1", "--plot", str(tmp_path / "a.png")], capsys)
    assert code == 0 and (tmp_path / "a.png").exists()
    assert f"{1 / 1.1:.5f}" in out and f"{np.sqrt(21):.4f}" in out
    assert f"{37.5 * 20e3 / 375 / 1.1**2:.5g} N/m" in out


def test_invariant_spring_and_flat_ride_commands(capsys, tmp_path):
    """Asserts `design invariant` prints the body invariant point sqrt(kt/mu) with |H| = w^2 mu/ms, `design spring
    coil` the rate G d^4/(8 n D^3), and `design flat-ride` the Olley table and a flat-ride speed."""
    code, out = _run(["invariant", "--output", "body_accel", "--plot", str(tmp_path / "i.png")], capsys)
    w = np.sqrt(200e3 / 45.0)
    assert code == 0 and f"{w / (2 * np.pi):.4f} Hz |H| = {w**2 * 45 / 375:.5g}" in out
    code, out = _run(["spring", "coil", "--wire-diameter", "0.012", "--coil-diameter", "0.1", "--coils", "8"], capsys)
    assert code == 0 and f"{80e9 * 0.012**4 / (8 * 8 * 0.1**3):.6g} N/m" in out
    code, out = _run(["flat-ride", "--plot", str(tmp_path / "f.png")], capsys)
    assert code == 0 and "Olley:" in out and re.search(r"flat-ride speed \(linear twin\): [0-9.]+ m/s", out)
    code, out = _run(["bump", "--model", "one_eighth_car", "--grid", "7", "9"], capsys)
    assert code == 0 and "optimum at" in out


def test_bad_input_exits_2_with_one_line(capsys):
    """Asserts a refused input exits with status 2 and one error line naming the field."""
    assert main(["design", "spring", "series", "--", "-5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rates[0]" in err[0]


def test_the_design_package_imports_neither_mujoco_nor_matplotlib():
    """Asserts importing vv_mujoco.design and vv_mujoco.mdof loads neither mujoco nor matplotlib (the analytic tools
    stay MuJoCo-free; matplotlib is imported only when a function of vv_mujoco.plots draws)."""
    import subprocess
    import sys

    code = ("import sys, vv_mujoco.design, vv_mujoco.mdof; "
            "print('mujoco' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]
