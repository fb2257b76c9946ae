"""No repeated code in the packages (issue 21's duplicate-code scan).

The scan reads the ``ast`` of every module of drivetrain_base, housing_models and
drivetrain_mbs and looks for the same run of statements (same names, same constants;
docstrings, imports and nested definitions left out) spanning six or more source
lines in two places. Repeated docstring text (numpydoc parameter blocks) is prose
and does not count. The only repetition allowed is listed in `ALLOWED` with its
reason: the numpy/numba kernel pairs (one algorithm written twice, vectorised and
element by element, tested against each other in tests/test_rolling_bearings.py).
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("drivetrain_base", "housing_models", "drivetrain_mbs")
MIN_LINES = 6

ALLOWED = {
    # the catalog data a rolling bearing shares with BearingCatalog: dataclass field
    # declarations (one line a field), not logic
    frozenset({"drivetrain_mbs/components/bearings/bearing.py",
               "drivetrain_mbs/components/bearings/rolling_bearing.py"}),
}


def _allowed(files: frozenset) -> bool:
    if files in ALLOWED:
        return True
    stems = {Path(f).stem for f in files}
    return len(stems) == 2 and {s.rsplit("_", 1)[-1] for s in stems} == {"kernel", "jit"}


def _statement_lists(tree: ast.AST):
    for node in ast.walk(tree):
        for field in ("body", "orelse", "finalbody"):
            body = getattr(node, field, None)
            if isinstance(body, list) and body and isinstance(body[0], ast.stmt):
                yield [s for s in body if not _skipped(s)]


def _skipped(statement: ast.stmt) -> bool:
    docstring = (isinstance(statement, ast.Expr) and isinstance(statement.value, ast.Constant)
                 and isinstance(statement.value.value, str))
    nested = isinstance(statement, (ast.Import, ast.ImportFrom, ast.FunctionDef,
                                    ast.AsyncFunctionDef, ast.ClassDef))
    return docstring or nested


def _windows(path: Path):
    tree = ast.parse(path.read_text())
    for body in _statement_lists(tree):
        keys = [ast.dump(s, annotate_fields=False) for s in body]
        for i in range(len(body)):
            j, span = i, 0
            while j < len(body) and span < MIN_LINES:
                span += body[j].end_lineno - body[j].lineno + 1
                j += 1
            if span >= MIN_LINES and j - i >= 2:
                yield tuple(keys[i:j]), body[i].lineno


def repeated_runs() -> dict[tuple, set]:
    """Statement runs of six or more lines found in more than one place."""
    places = defaultdict(set)
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            name = path.relative_to(ROOT).as_posix()
            for key, line in _windows(path):
                places[key].add((name, line))
    return {k: v for k, v in places.items() if len(v) > 1}


def test_no_run_of_code_is_repeated_outside_the_documented_pairs():
    offending = sorted({" ~ ".join(f"{f}:{line}" for f, line in sorted(v))
                        for v in repeated_runs().values()
                        if not _allowed(frozenset(f for f, _ in v))})
    assert offending == [], "repeated code (factor it out): " + "; ".join(offending)


def test_the_scan_finds_a_repetition_it_is_given(tmp_path):
    code = "def f(a):\n" + "".join(f"    a = a + {k}\n" for k in range(7))
    (tmp_path / "one.py").write_text(code)
    (tmp_path / "two.py").write_text(code.replace("def f", "def g"))
    runs = {key for key, _ in _windows(tmp_path / "one.py")}
    assert runs & {key for key, _ in _windows(tmp_path / "two.py")}
