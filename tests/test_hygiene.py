"""Package hygiene, read statically with ``ast``: no module reaches into another module's private names or state, and
nothing in the package cites a file outside the repository.

* Private imports: ``from .x import _y`` (or ``from ..x import _y``, ``from vv_mujoco.x import _y``) of a private
  name of another module. Importing a package-internal *module* (``from . import _checks``) or a public name from one
  (``from ._checks import positive``) is fine.
* Private reaches: ``obj._name`` where ``obj`` is not ``self``, ``cls`` or ``super()`` and ``_name`` is not defined
  (as a function, class, or assigned name or attribute) in the same module; this catches ``lm._outputs``,
  ``env.unwrapped._p`` and ``vv_mujoco.sim._Plant``. It also catches reaches into an object of a private class held
  by another module: ``self.plant = _Plant(...)`` in one module makes ``sim.plant`` from any other module a reach.
* Outside files: a string or comment naming ``shared/refs``, ``../shared``, an absolute ``/work/`` path, or a ``*.md``
  document (a path with its folder, ``docs/x.md``, or an upper-case name, ``README.md``) that does not exist in the
  repository; a bare lower-case name (``benchmark.md``) is a file the code writes, not a citation.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "vv_mujoco"

_ALLOWED_PRIVATE = {"_replace", "_asdict", "_fields", "_make"}  # the documented namedtuple API
_OUTSIDE = re.compile(r"shared/refs|\.\./shared|/work/")
_MARKDOWN = re.compile(r"(?:[\w.-]+/)+[\w.-]*\w\.md\b|\b[A-Z][A-Z0-9_]*\.md\b")


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "_data" not in p.parts)


def _dotted(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(dotted: str) -> bool:
    base = ROOT.joinpath(*dotted.split("."))
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _target(path: Path, node: ast.ImportFrom) -> str | None:
    """The dotted module an ``ImportFrom`` reads from, when it is inside the package."""
    if node.level == 0:
        return node.module if node.module and node.module.split(".")[0] == "vv_mujoco" else None
    package = _dotted(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    base = package[: len(package) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _defined(tree: ast.AST) -> set[str]:
    """Every name a module defines: functions, classes, and assigned names and attributes."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
    return names


def _private_holders(tree: ast.AST) -> set[str]:
    """Attributes a module assigns an instance of one of its own private classes to (``self.plant = _Plant()``)."""
    classes = {n.name for n in ast.walk(tree) if isinstance(n, ast.ClassDef) and _is_private(n.name)}
    holders = set()
    for node in ast.walk(tree):
        if (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and isinstance(node.value.func, ast.Name) and node.value.func.id in classes):
            holders |= {t.attr for t in node.targets if isinstance(t, ast.Attribute) and not _is_private(t.attr)}
    return holders


def _owner_is_self(node: ast.Attribute) -> bool:
    value = node.value
    if isinstance(value, ast.Name) and value.id in ("self", "cls"):
        return True
    return isinstance(value, ast.Call) and isinstance(value.func, ast.Name) and value.func.id == "super"


def _trees() -> dict[Path, ast.AST]:
    return {p: ast.parse(p.read_text(encoding="utf-8"), filename=str(p)) for p in _modules()}


def _offenders() -> set[tuple[str, str, int, str]]:
    """``(file, name, line, kind)`` of every private import and private reach in the package."""
    trees = _trees()
    holders = {path: _private_holders(tree) for path, tree in trees.items()}
    found = set()
    for path, tree in trees.items():
        rel = path.relative_to(PACKAGE).as_posix()
        defined = _defined(tree)
        foreign = set().union(*(h for p, h in holders.items() if p != path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = _target(path, node)
                for alias in node.names if target else ():
                    if _is_private(alias.name) and not _is_module(f"{target}.{alias.name}"):
                        found.add((rel, alias.name, node.lineno, f"imports {alias.name} from {target}"))
            elif isinstance(node, ast.Attribute) and not _owner_is_self(node):
                if _is_private(node.attr) and node.attr not in defined | _ALLOWED_PRIVATE:
                    found.add((rel, node.attr, node.lineno, f"reaches into .{node.attr}"))
                elif node.attr in foreign and node.attr not in defined - foreign:
                    found.add((rel, node.attr, node.lineno, f"reaches into .{node.attr}, a private object"))
    return found


def test_no_module_uses_another_modules_private_names():
    """Asserts that no module imports or reaches into a private name of another module."""
    offenders = sorted(_offenders())
    assert not offenders, "\n".join(f"vv_mujoco/{f}:{line}: {kind}" for f, _, line, kind in offenders)


def _text_files() -> list[Path]:
    files = _modules() + sorted((ROOT / "assets").rglob("*.xml"))
    return files + sorted((ROOT / "scripts").glob("*.py")) + sorted((ROOT / "envs").glob("*.toml"))


@pytest.mark.parametrize("path", _text_files(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_reference_to_files_outside_the_repository(path):
    """Asserts that no docstring, comment or string cites a note outside the repository or a missing *.md file."""
    bad = []
    for lineno, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if _OUTSIDE.search(line):
            bad.append(f"{lineno}: {line.strip()}")
        bad += [f"{lineno}: {name} (no such file in the repository)" for name in _MARKDOWN.findall(line)
                if not (ROOT / name).is_file()]
    assert not bad, "\n".join(bad)


def test_the_document_rule_flags_cited_documents_not_written_files():
    """Asserts the *.md rule picks up documents cited by folder or upper-case name and passes a written file's name."""
    line = "see docs/missing.md and NOTES.md; writes DIR/../x and benchmark.md"
    assert _MARKDOWN.findall(line) == ["docs/missing.md", "NOTES.md"]


def test_the_checker_catches_known_offences(tmp_path):
    """Asserts that the private-name checks flag a private import, a private reach and a private object's holder."""
    source = ("from .linear import _rho\nfrom . import _checks\nimport vv_mujoco.sim\n"
              "def f(lm, env, sim):\n    return lm._outputs, env.unwrapped._p, sim.plant.q_eq, _checks.positive\n"
              "def g(self):\n    return self._own, vv_mujoco.sim._Plant\n")
    tree = ast.parse(source)
    imports = [a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names
               if _is_private(a.name) and not _is_module(f"vv_mujoco.{a.name}")]
    reaches = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and _is_private(n.attr)
               and not _owner_is_self(n) and n.attr not in _defined(tree)}
    holders = _private_holders(ast.parse("class _Plant: pass\nclass S:\n    def __init__(self):\n"
                                         "        self.plant = _Plant()\n"))
    assert imports == ["_rho"] and reaches == {"_outputs", "_p", "_Plant"} and holders == {"plant"}
