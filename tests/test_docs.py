"""Documentation: the docstring examples run, every public name is documented with units."""

import doctest
import importlib
import inspect
import pkgutil
import re
import typing

import pytest

import drivetrain_base
import drivetrain_mbs
import housing_models

MODULES = sorted(
    name for package in (drivetrain_base, drivetrain_mbs, housing_models)
    for _, name, _ in pkgutil.walk_packages(package.__path__, package.__name__ + ".")
    if not name.endswith("__main__"))


@pytest.mark.parametrize("module_name", MODULES)
def test_docstring_examples_run(module_name):
    module = importlib.import_module(module_name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0


def _public_members(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isclass(obj) or inspect.isfunction(obj):
            yield name, obj
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if not attr.startswith("_"):
                        yield f"{name}.{attr}", member


def _documented_parameters(doc: str) -> dict[str, str]:
    """name -> (type line + first description line) from the Parameters and Attributes sections."""
    out: dict[str, str] = {}
    for section in ("Parameters", "Attributes"):
        match = re.search(section + r"\n\s*-+\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
        if match:
            _parse_entries(match.group(1).splitlines(), out)
    return out


def _parse_entries(lines: list[str], out: dict[str, str]) -> None:
    for i, line in enumerate(lines):
        head = re.match(r"^\s*([\w*, ]+?)\s*:\s*(.*)$", line)
        if head and not line.startswith(" " * 8):
            detail = head.group(2) + " " + (lines[i + 1].strip() if i + 1 < len(lines) else "")
            for name in head.group(1).split(","):
                out[name.strip().lstrip("*")] = detail


def _cases():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for qualname, obj in _public_members(module):
            yield pytest.param(module_name, qualname, obj, id=f"{module_name}:{qualname}")


@pytest.mark.parametrize("module_name, qualname, obj", list(_cases()))
def test_public_names_are_documented_with_units(module_name, qualname, obj):
    target = obj.fget if isinstance(obj, property) else obj
    if isinstance(obj, (classmethod, staticmethod)):
        target = obj.__func__
    if hasattr(obj, "func") and hasattr(obj, "attrname"):  # functools.cached_property
        target = obj.func
    if not (inspect.isfunction(target) or inspect.isclass(target)):
        return  # plain class attributes (constants, ClassVars) are documented in the class
    doc = inspect.getdoc(target)
    assert doc, f"{module_name}.{qualname} has no docstring"
    if isinstance(obj, property) or target is not obj and hasattr(obj, "attrname"):
        hints = typing.get_type_hints(target)
        if hints.get("return") is float:
            assert re.search(r"\([^()]*\)\.?$", doc.splitlines()[0].strip()) or "(" in doc, doc
        return
    signature = inspect.signature(target)
    params = [p for p in signature.parameters.values() if p.name not in ("self", "cls")]
    if inspect.isclass(target) and not params:
        return
    documented = _documented_parameters(doc)
    for p in params:
        assert p.name in documented, f"{module_name}.{qualname}: parameter {p.name!r} undocumented"
        detail = documented[p.name]
        if re.match(r"(float|array_like|sequence of float)", detail):
            assert re.search(r"\([^()]+\)", detail), (
                f"{module_name}.{qualname}: parameter {p.name!r} states no unit: {detail!r}")


def test_readme_commands_are_what_ci_runs():
    """.ci/run reads its commands from the README's marked blocks; both must be present."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    for marker in ("<!-- main-command -->", "<!-- test-command -->"):
        block = readme.split(marker, 1)[1].split("```", 2)[1]
        command = block.splitlines()[1]
        assert command.startswith("python3 -m venv --clear .venv && .venv/bin/pip install -e ")
    assert "readme_command test-command" in (root / ".ci" / "run").read_text()


def test_readme_quick_start_runs_as_written(tmp_path, monkeypatch):
    """The README's Quick start block runs unchanged (in a scratch folder) and the numbers its
    comments state hold: 17 modes below 3 kHz from 462.6 Hz, the resolved dynamic-factor
    maxima 1.0588 / 1.0392, and the figure it saves is written."""
    from pathlib import Path

    import matplotlib
    matplotlib.use("Agg")
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    code = re.search(r"## Quick start\n.*?```python\n(.*?)```", readme, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(code, "README.md (Quick start)", "exec"), scope)
    modes, response = scope["modes"], scope["response"]
    assert len(modes.frequencies) == 17 and modes.frequencies[0] == pytest.approx(462.6, abs=0.05)
    assert response.maximum["G1-G2"] == pytest.approx(1.0588, abs=5e-5)
    assert response.maximum["G3-G4"] == pytest.approx(1.0392, abs=5e-5)
    assert (tmp_path / "dynamic_factor.png").stat().st_size > 10_000
    assert scope["run"].rms("G1-G2.force") > 0.0
