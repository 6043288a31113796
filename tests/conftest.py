"""Shared parameter sets: published presets plus seeded random sets from passenger-car ranges (refs/params.md)."""

import numpy as np
import pytest

import vv_mujoco as vv  # first: it picks a headless OpenGL backend before MuJoCo is imported


def random_quarter_cars(count, seed):
    """Quarter cars drawn from the typical ranges: ms 250-450 kg, mu 30-60 kg, body 1-1.5 Hz, zeta 0.2-0.4,
    kt 150-250 kN/m."""
    rng = np.random.default_rng(seed)
    cars = []
    for _ in range(count):
        ms, mu = rng.uniform(250, 450), rng.uniform(30, 60)
        ks = ms * (2 * np.pi * rng.uniform(1.0, 1.5)) ** 2
        cs = 2 * rng.uniform(0.2, 0.4) * np.sqrt(ks * ms)
        cars.append(vv.QuarterCar(ms=ms, mu=mu, ks=ks, cs=cs, kt=rng.uniform(150e3, 250e3)))
    return cars


QUARTER_CARS = {
    "passenger": vv.presets.passenger_quarter_car(),
    "mathworks": vv.presets.mathworks_quarter_car(),
    "tire_damped": vv.QuarterCar(ms=320.0, mu=40.0, ks=22e3, cs=1.8e3, kt=180e3, ct=150.0),
    **{f"random{i}": car for i, car in enumerate(random_quarter_cars(2, seed=2024))},
}

ONE_EIGHTH_CARS = {
    "preset": vv.presets.one_eighth_car(),
    "light": vv.OneEighthCar(m=250.0, k=15e3, c=1.2e3),
}


@pytest.fixture(params=list(QUARTER_CARS), ids=list(QUARTER_CARS))
def quarter_car(request):
    return QUARTER_CARS[request.param]


@pytest.fixture(params=list(ONE_EIGHTH_CARS), ids=list(ONE_EIGHTH_CARS))
def one_eighth_car(request):
    return ONE_EIGHTH_CARS[request.param]


@pytest.fixture(scope="session")
def offscreen_gl():
    """Skips the test where no OpenGL context can be made for offscreen rendering (no display and neither EGL nor
    OSMesa installed), with the error that names the packages to install."""
    from vv_mujoco.render import RenderError, RoadScene

    try:
        RoadScene(vv.presets.passenger_quarter_car(), lambda x: 0.0 * x, 1.0, timestep=1e-3, width=16,
                  height=16).close()
    except RenderError as error:
        pytest.skip(f"no offscreen rendering here: {error}")


_MEASURED = []  # (test module, check, value, bar, test id) of every measure() call of the session


@pytest.fixture
def measure(request):
    """``measure(check, value, bar)`` asserts ``value < bar`` and records the measured value; the session ends with
    a table of the worst value of each check beside its bar (what the README's validation tables quote)."""

    def check(name: str, value, bar: float, detail=None):
        value = float(value)
        _MEASURED.append((request.node.module.__name__, name, value, float(bar), request.node.name))
        assert value < bar, f"{name}: measured {value:.4g}, bar {bar:g}" + (f" ({detail})" if detail else "")

    return check


def pytest_terminal_summary(terminalreporter):
    """Print the worst measured value of every check of this session beside its bar."""
    if not _MEASURED:
        return
    worst = {}
    for module, name, value, bar, test in _MEASURED:
        key = (module, name)
        if key not in worst or value > worst[key][0]:
            worst[key] = (value, bar, test)
    terminalreporter.section("measured against the bars (worst case of each check)")
    for (module, name), (value, bar, test) in sorted(worst.items()):
        terminalreporter.write_line(f"{module:<18} {name:<58} {value:>10.3e} < {bar:<8.3g} {test}")
