"""``vv-mujoco benchmark``: a rerun with the same seeds reproduces every number bit for bit; the JSON, the CSV and the
Markdown tables hold the same rows; the JSON is what ``vv-mujoco report --benchmark`` reads; the envelope figure is
written; bad options exit 2 with one line naming the option and what is allowed.

The physics of the scores (the LQR near its analytic optimum, above the tuned skyhook) is asserted on
``envs.benchmark.score`` in ``tests/test_envs.py``.
"""

import csv
import json

import pytest
from matplotlib.image import imread

from vv_mujoco import cli, report

TASK = "vv_mujoco/QuarterCarActiveLQ-v0"


def _run(out) -> dict:
    assert cli.main(["benchmark", "--suite", "quick", "--ids", TASK, "--out", str(out)]) == 0
    return json.loads((out / "benchmark.json").read_text())


def test_a_rerun_reproduces_every_number_and_the_three_files_agree(tmp_path):
    """Asserts two runs of the quick suite give identical rows on one condition of each suite, the CSV's rows parse
    to the JSON's values exactly, the Markdown tables show the fraction of the optimum on the linear suite and the
    cost reduction on the nonlinear ones to 2 decimals with their half-widths, report.read_benchmark accepts the
    JSON, and the envelope figure decodes to a picture that is not blank."""
    first, second = _run(tmp_path / "a"), _run(tmp_path / "b")
    assert first["rows"] == second["rows"]
    rows = first["rows"]
    assert {r["policy"] for r in rows} == {"passive", "skyhook", "hybrid", "groundhook", "lqr", "clipped_optimal"}
    assert {(r["suite"], r["road_class"], r["speed"], r["seeds"]) for r in rows} == {
        ("linear", "C", 20.0, 3), ("events", "B", 10.0, 3), ("rough", "E", 20.0, 3)}
    with open(tmp_path / "a" / "benchmark.csv", newline="") as handle:
        table = list(csv.DictReader(handle))
    text = ("env_id", "suite", "road_class", "policy")
    assert [{k: v if k in text else None if v == "" else float(v) for k, v in r.items()} for r in table] \
        == [{k: float(v) if isinstance(v, (int, float)) else v for k, v in r.items()} for r in rows]
    assert all(r["fraction"] is None and r["optimum"] is None for r in rows if r["suite"] != "linear")
    fraction, reduction = (tmp_path / "a" / "benchmark.md").read_text().split("Cost reduction")
    cells = [[[c.strip() for c in line.strip("|").split("|")] for line in part.splitlines() if line.startswith("| `")]
             for part in (fraction, reduction)]
    for row, suite, key in ((cells[0][0], "linear", "fraction"), (cells[1][0], "events", "improvement"),
                            (cells[1][1], "rough", "improvement")):
        mine = [r for r in rows if r["suite"] == suite]
        assert row[:4] == [f"`{TASK}`", suite, mine[0]["road_class"], f"{mine[0]['speed']:g}"]
        assert row[4] == f"{mine[0]['separation']:.3f}"  # the passive car's lift-off share
        assert row[5:] == [f"{r[key]:.2f} +- {r[key + '_ci']:.2f}" for r in mine]
    assert report.read_benchmark(tmp_path / "a" / "benchmark.json")["rows"] == rows
    image = imread(tmp_path / "a" / "envelope_QuarterCarActiveLQ-v0.png")  # the envelope figure decodes, not blank
    assert image.shape[0] > 300 and image[..., :3].std() > 0.05


@pytest.mark.parametrize("argv, message", [
    (["--seeds", "1"], "--seeds must be"),
    (["--ids", "vv_mujoco/QuarterCarActive-v0"], "--ids: ['vv_mujoco/QuarterCarActive-v0'] are not lq tasks"),
    (["--policy", "model.zip"], "--policy takes NAME=PATH"),
    (["--policy", "ppo=missing.zip", "--ids", TASK], "missing.zip"),
])
def test_bad_options_exit_2_with_one_line(argv, message, tmp_path, capsys):
    """Asserts each bad option exits 2 with one error line naming it, before any file is written."""
    assert cli.main(["benchmark", "--out", str(tmp_path / "out"), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err
    assert not (tmp_path / "out" / "benchmark.json").exists()
