"""``vv-mujoco benchmark``: a rerun with the same seeds reproduces every number bit for bit; the JSON, the CSV and the
Markdown table hold the same rows; the JSON is what ``vv-mujoco report --benchmark`` reads; bad options exit 2 with
one line naming the option and what is allowed.

The physics of the scores (the LQR near its analytic optimum, above the tuned skyhook) is asserted on
``envs.benchmark.score`` in ``tests/test_envs.py``.
"""

import csv
import json

import pytest

from vv_mujoco import cli, report

TASK = "vv_mujoco/QuarterCarActiveLQ-v0"


def _run(out) -> dict:
    assert cli.main(["benchmark", "--suite", "quick", "--ids", TASK, "--out", str(out)]) == 0
    return json.loads((out / "benchmark.json").read_text())


def test_a_rerun_reproduces_every_number_and_the_three_files_agree(tmp_path):
    """Asserts two runs of the quick suite give identical rows, the CSV's rows parse to the JSON's values exactly,
    the Markdown table shows each policy's fraction and its half-width to 2 decimals, and report.read_benchmark
    accepts the JSON."""
    first, second = _run(tmp_path / "a"), _run(tmp_path / "b")
    assert first["rows"] == second["rows"]
    rows = first["rows"]
    assert {r["policy"] for r in rows} == {"passive", "skyhook", "hybrid", "groundhook", "lqr"}
    assert {(r["road_class"], r["speed"], r["seeds"]) for r in rows} == {("C", 20.0, 3)}
    with open(tmp_path / "a" / "benchmark.csv", newline="") as handle:
        table = list(csv.DictReader(handle))
    assert [{k: (v if k in ("env_id", "road_class", "policy") else float(v)) for k, v in r.items()} for r in table] \
        == [{k: float(v) if isinstance(v, (int, float)) else v for k, v in r.items()} for r in rows]
    lines = (tmp_path / "a" / "benchmark.md").read_text().splitlines()
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    cells = [c.strip() for c in lines[2].strip("|").split("|")]
    assert header[3:] == [r["policy"] for r in rows] and cells[:3] == [f"`{TASK}`", "C", "20"]
    assert cells[3:] == [f"{r['fraction']:.2f} +- {r['fraction_ci']:.2f}" for r in rows]
    assert report.read_benchmark(tmp_path / "a" / "benchmark.json")["rows"] == rows


@pytest.mark.parametrize("argv, message", [
    (["--seeds", "1"], "--seeds must be"),
    (["--ids", "vv_mujoco/QuarterCarActive-v0"], "--ids: ['vv_mujoco/QuarterCarActive-v0'] are not lq tasks"),
    (["--policy", "model.zip"], "--policy takes NAME=PATH.zip"),
    (["--policy", "ppo=missing.zip", "--ids", TASK], "missing.zip"),
])
def test_bad_options_exit_2_with_one_line(argv, message, tmp_path, capsys):
    """Asserts each bad option exits 2 with one error line naming it, before any file is written."""
    assert cli.main(["benchmark", "--out", str(tmp_path / "out"), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err, err
    assert not (tmp_path / "out" / "benchmark.json").exists()
