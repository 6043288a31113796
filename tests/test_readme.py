"""The README and the pages of docs/ run as written: every ```python block executes (blocks in doctest form have
their printed results checked), and every ``vv-mujoco`` command of a ```bash block exits 0 in a fresh folder.

The ``pip install`` lines are what runs this suite, and the ``scripts/`` commands are long measurements (the
documented training run takes minutes); ``tests/test_train.py`` runs both scripts on short settings.
"""

import doctest
import io
import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]


def _blocks(language: str) -> list[str]:
    return [block for page in PAGES
            for block in re.findall(rf"^```{language}\n(.*?)^```", page.read_text(), flags=re.S | re.M)]


def _commands() -> list[str]:
    """The ``vv-mujoco`` commands of the bash blocks (continued lines joined, ``&&`` chains split)."""
    commands = []
    for block in _blocks("bash"):
        for line in block.replace("\\\n", " ").splitlines():
            commands += [part.strip() for part in line.split("&&") if part.strip().startswith("vv-mujoco ")]
    return commands


PYTHON, COMMANDS = _blocks("python"), _commands()


def test_the_readme_has_code_to_run():
    """Asserts the README's code blocks were found (the extraction itself can fail)."""
    assert len(PYTHON) >= 3 and len(COMMANDS) >= 4, (len(PYTHON), COMMANDS)


@pytest.mark.parametrize("index", range(len(PYTHON)))
def test_python_block_runs_and_prints_what_it_states(index, tmp_path, monkeypatch, request):
    """Asserts the README's Python block runs; in doctest form, every stated result is what it prints."""
    monkeypatch.chdir(tmp_path)
    block = PYTHON[index]
    if "render" in block:
        request.getfixturevalue("offscreen_gl")
    if ">>>" not in block:
        exec(compile(block, f"python block {index} of README.md and docs/", "exec"), {"__name__": "__readme__"})
        return
    test = doctest.DocTestParser().get_doctest(block, {}, f"python block {index} of README.md and docs/", str(README), 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    report = io.StringIO()
    runner.run(test, out=report.write)
    assert runner.failures == 0, report.getvalue()


@pytest.mark.parametrize("command", COMMANDS)
def test_readme_command_exits_zero(command, tmp_path, monkeypatch, request):
    """Asserts the README's vv-mujoco command, run as written in an empty folder, exits 0."""
    from vv_mujoco import cli

    if "--video" in command:
        request.getfixturevalue("offscreen_gl")
    monkeypatch.chdir(tmp_path)
    assert cli.main(shlex.split(command)[1:]) == 0
