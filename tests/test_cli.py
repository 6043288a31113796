"""The command line and first contact: help with defaults, output paths checked before any work, validation rows
streamed as computed over every preset, and the headless OpenGL backend chosen before MuJoCo is imported."""

import os
import subprocess
import sys
import time

import pytest

import vv_mujoco as vv
from vv_mujoco import _gl, cli
from vv_mujoco.validate import validation_rows


@pytest.mark.parametrize("command", ["demo", "validate", "rollout", "separation", "hysteresis"])
def test_help_shows_every_default(command, capsys):
    """Asserts each subcommand's --help prints the defaults of its options."""
    with pytest.raises(SystemExit) as exit_:
        cli.main([command, "--help"])
    assert exit_.value.code == 0
    assert "(default:" in capsys.readouterr().out


def test_an_unwritable_output_is_refused_before_any_work(tmp_path, capsys):
    """Asserts a plot path whose folder cannot be made (a file stands in its way) exits 2 naming the option, before
    the command prints any result, and that a missing folder is created."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert cli.main(["hysteresis", "--freqs", "1", "--plot", str(blocker / "loops.png")]) == 2
    captured = capsys.readouterr()
    assert "--plot" in captured.err and "damper:" not in captured.out
    assert cli.main(["hysteresis", "--freqs", "1", "--plot", str(tmp_path / "new" / "folder" / "loops.png")]) == 0
    assert (tmp_path / "new" / "folder" / "loops.png").is_file()


def test_validation_rows_stream_as_they_are_computed():
    """Asserts validation_rows yields the static row before any dynamic check runs (the CLI prints it at once)."""
    rows = validation_rows(vv.presets.one_eighth_car())
    start = time.perf_counter()
    name, value, bar = next(rows)
    assert name.startswith("static") and value < bar and time.perf_counter() - start < 5.0


def test_validate_covers_every_preset():
    """Asserts vv-mujoco validate offers every preset of vv.presets and runs them all by default."""
    assert set(cli.PRESETS) == set(vv.presets.__all__)
    args = cli.build_parser().parse_args(["validate"])
    assert args.model == "all"
    for name in vv.presets.__all__:
        assert cli.build_parser().parse_args(["validate", "--model", name]).model == name


@pytest.mark.parametrize("environ, expected", [
    ({"MUJOCO_GL": "osmesa"}, "osmesa"),
    ({"DISPLAY": ":0"}, None),
    ({"WAYLAND_DISPLAY": "wayland-0"}, None),
])
def test_an_explicit_backend_or_a_display_is_left_alone(environ, expected):
    """Asserts choose_backend keeps a user's MUJOCO_GL and sets nothing in a desktop session."""
    env = dict(environ)
    assert _gl.choose_backend(env) == expected
    assert env.get("MUJOCO_GL") == environ.get("MUJOCO_GL")


@pytest.mark.parametrize("libraries, expected", [
    ({"EGL", "EGL_mesa", "OSMesa"}, "egl"),
    ({"EGL", "OSMesa"}, "osmesa"),  # libEGL without a vendor driver cannot make a context
    ({"OSMesa"}, "osmesa"),
    (set(), None),
])
def test_without_a_display_egl_is_chosen_then_osmesa(libraries, expected, monkeypatch):
    """Asserts a headless Linux session gets EGL when its library and a vendor driver are installed, else OSMesa,
    else nothing."""
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.setattr(_gl.ctypes.util, "find_library", lambda name: f"lib{name}.so" if name in libraries else None)
    env = {}
    assert _gl.choose_backend(env) == expected
    assert env.get("MUJOCO_GL") == expected


def test_a_backend_that_cannot_make_a_context_names_the_packages():
    """Asserts rendering with a backend whose library is missing raises RenderError naming the packages to install
    (run with MUJOCO_GL=osmesa in a fresh process; skipped where OSMesa is installed)."""
    script = ("import vv_mujoco as vv\nfrom vv_mujoco.render import RoadScene\n"
              "RoadScene(vv.presets.passenger_quarter_car(), lambda x: 0 * x, 1.0, timestep=1e-3, width=16, "
              "height=16).close()\nprint('rendered')")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                            env={**os.environ, "MUJOCO_GL": "osmesa"})
    if "rendered" in result.stdout:
        pytest.skip("OSMesa is installed here, so it renders")
    assert "RenderError" in result.stderr and "libosmesa6" in result.stderr and "libegl1" in result.stderr
