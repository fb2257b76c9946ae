"""The layer rules of docs/architecture.md, checked on the real import graph.

The graph is read from the source (the ``ast`` of every module of drivetrain_base,
housing_models and drivetrain_mbs), not from what happens to be imported at run
time, so an import inside a rarely called function counts as much as one at the top.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TOPS = ("drivetrain_base", "housing_models", "drivetrain_mbs")
DOC = ROOT / "docs" / "architecture.md"
MAX_LOCAL_IMPORTS = 19


@dataclass(frozen=True)
class Import:
    """One import statement of a module, resolved to in-package target modules."""

    source: str
    targets: tuple[str, ...]
    external: tuple[str, ...]
    line: int
    local: bool
    reason: bool


@lru_cache(maxsize=None)
def modules() -> dict[str, Path]:
    out = {}
    for top in TOPS:
        for path in sorted((ROOT / top).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def _owner(name: str) -> str | None:
    """The module a dotted name refers to (the name itself or its longest module prefix)."""
    mods = modules()
    while name not in mods and "." in name:
        name = name.rsplit(".", 1)[0]
    return name if name in mods else None


def _resolve(source: str, node: ast.ImportFrom | ast.Import) -> tuple[list[str], list[str]]:
    """(in-package target modules, external top-level names) of one import statement."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        base = node.module or ""
        if node.level:
            package = source.split(".")
            if modules()[source].name != "__init__.py":
                package = package[:-1]
            package = package[: len(package) - node.level + 1]
            base = ".".join(package + ([base] if base else []))
        names = [f"{base}.{alias.name}" if _owner(f"{base}.{alias.name}") == f"{base}.{alias.name}"
                 else base for alias in node.names]
    inside = [_owner(n) for n in names if n.split(".")[0] in TOPS]
    return ([t for t in inside if t and t != source],
            [n.split(".")[0] for n in names if n.split(".")[0] not in TOPS])


class _Collector(ast.NodeVisitor):
    def __init__(self, source: str, lines: list[str]) -> None:
        self.source, self.lines, self.found = source, lines, []
        self.depth, self.type_only = 0, 0

    def visit_FunctionDef(self, node) -> None:
        self.depth += 1
        self.generic_visit(node)
        self.depth -= 1

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_If(self, node: ast.If) -> None:
        checking = "TYPE_CHECKING" in ast.unparse(node.test)
        self.type_only += checking
        for child in node.body:
            self.visit(child)
        self.type_only -= checking
        for child in node.orelse:
            self.visit(child)

    def _record(self, node) -> None:
        if self.type_only:
            return
        targets, external = _resolve(self.source, node)
        above = self.lines[node.lineno - 2] if node.lineno > 1 else ""
        reason = "# local:" in self.lines[node.lineno - 1] or above.strip().startswith("# local:")
        self.found.append(Import(self.source, tuple(targets), tuple(external), node.lineno,
                                 self.depth > 0, reason))

    visit_Import = _record
    visit_ImportFrom = _record


@lru_cache(maxsize=None)
def imports() -> tuple[Import, ...]:
    out = []
    for name, path in modules().items():
        text = path.read_text()
        collector = _Collector(name, text.splitlines())
        collector.visit(ast.parse(text, str(path)))
        out.extend(collector.found)
    return tuple(out)


def module_edges() -> dict[str, set[str]]:
    edges = {name: set() for name in modules()}
    for imp in imports():
        if not imp.local:
            edges[imp.source].update(imp.targets)
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []
    for start in edges:
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        out.append(sorted(component))
            elif child not in index:
                index[child] = low[child] = len(index)
                stack.append(child)
                on_stack.add(child)
                work.append((child, iter(sorted(edges[child]))))
            elif child in on_stack:
                low[node] = min(low[node], index[child])
    return out


def _doc_block(marker: str) -> list[str]:
    match = re.search(rf"<!-- {marker} -->\s*```text\n(.*?)```", DOC.read_text(), re.S)
    assert match, f"docs/architecture.md has no '{marker}' block"
    return [line for line in match.group(1).splitlines() if line.strip()]


@lru_cache(maxsize=None)
def layers() -> tuple[tuple[str, tuple[str, ...]], ...]:
    """(layer, listed module names), bottom up, from docs/architecture.md."""
    return tuple((line.split()[0], tuple(line.split()[1:])) for line in _doc_block("layers"))


def layer_of(module: str) -> int | None:
    """Index of the layer of a module: its longest listed name (the facade only exactly)."""
    best, level = "", None
    for i, (_, names) in enumerate(layers()):
        for listed in names:
            exact_only = listed == "drivetrain_mbs"  # the facade: the package's __init__ only
            hit = module == listed or (not exact_only and module.startswith(listed + "."))
            if hit and len(listed) > len(best):
                best, level = listed, i
    return level


def test_the_graph_sees_known_imports():
    """The scanner finds imports that certainly exist (else every rule below would pass empty)."""
    edges = module_edges()
    assert "drivetrain_mbs.gearbox" in edges["drivetrain_mbs"]
    assert "drivetrain_base.errors" in edges["drivetrain_base.validation"]
    assert any("drivetrain_base.errors" in targets for source, targets in edges.items()
               if source.startswith("housing_models."))
    assert any(imp.local for imp in imports() if imp.external)  # e.g. matplotlib, lazily
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_module_level_import_cycle():
    assert cycles(module_edges()) == []


def test_housing_models_imports_no_drivetrain_mbs_module():
    bad = sorted({(imp.source, t) for imp in imports() if imp.source.startswith("housing_models")
                  for t in imp.targets if t.split(".")[0] == "drivetrain_mbs"})
    assert bad == []


def test_drivetrain_base_imports_neither_package():
    bad = sorted({(imp.source, t) for imp in imports() if imp.source.startswith("drivetrain_base")
                  for t in imp.targets if t.split(".")[0] != "drivetrain_base"})
    assert bad == []


def test_only_the_listed_modules_import_exudyn():
    allowed = tuple(_doc_block("exudyn-importers")[0].split())
    users = sorted({imp.source for imp in imports() if "exudyn" in imp.external})
    assert users, "nothing imports exudyn: the scanner is broken"
    bad = [m for m in users if not any(m == a or m.startswith(a + ".") for a in allowed)]
    assert bad == []


def test_every_module_belongs_to_a_documented_layer():
    assert [m for m in modules() if layer_of(m) is None] == []


def layer_violations(found) -> list[tuple[str, str]]:
    """Module-level imports of a module in a higher layer: (source (layer), target (layer))."""
    names = [name for name, _ in layers()]
    return sorted({(f"{imp.source} ({names[layer_of(imp.source)]})", f"{t} ({names[layer_of(t)]})")
                   for imp in found if not imp.local and layer_of(imp.source) is not None
                   for t in imp.targets
                   if layer_of(t) is not None and layer_of(t) > layer_of(imp.source)})


def test_layers_are_read_in_order_and_violations_found():
    names = [name for name, _ in layers()]
    assert names[:2] == ["base", "housing"] and names[-1] == "facade"
    assert (layer_of("drivetrain_base.validation") < layer_of("housing_models.reduced")
            < layer_of("drivetrain_mbs.components.gearing.gear") < layer_of("drivetrain_mbs.gearbox")
            < layer_of("drivetrain_mbs.exudyn_model.model") < layer_of("drivetrain_mbs.analyses.modal")
            < layer_of("drivetrain_mbs.studies.study") < layer_of("drivetrain_mbs"))
    upward = Import("drivetrain_mbs.components.gearing.gear", ("drivetrain_mbs.analyses.modal",), (),
                    1, False, False)
    downward = Import("drivetrain_mbs.analyses.modal", ("drivetrain_mbs.components.gearing.gear",), (),
                      1, False, False)
    assert len(layer_violations([upward, downward])) == 1


def test_module_level_imports_follow_the_layers():
    assert layer_violations(imports()) == []


def test_function_local_imports_are_few_and_each_explained():
    local = [imp for imp in imports() if imp.local and imp.targets]
    unexplained = [f"{imp.source}:{imp.line}" for imp in local if not imp.reason]
    assert unexplained == []
    assert len(local) <= MAX_LOCAL_IMPORTS, f"{len(local)} function-local in-package imports"


def _top_level_names(path: Path) -> set[str]:
    names = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target]):
                names.update(n.id for n in ast.walk(target) if isinstance(n, ast.Name))
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update((a.asname or a.name).split(".")[0] for a in node.names)
    return names


def test_every_module_named_in_architecture_md_exists():
    text = DOC.read_text()
    dotted = set(re.findall(r"\b(?:%s)(?:\.[A-Za-z_]\w*)*" % "|".join(TOPS), text))
    paths = set(re.findall(r"\b(?:%s)(?:/\w+)+\.py\b" % "|".join(TOPS), text))
    assert len(dotted) > 20  # the page does name the modules
    missing = []
    for name in sorted(dotted):
        owner = _owner(name)
        rest = name[len(owner) + 1:].split(".")[0] if owner and owner != name else ""
        if owner is None or (rest and rest not in _top_level_names(modules()[owner])
                             and f"{owner}.{rest}" not in modules()):
            missing.append(name)
    missing += [p for p in sorted(paths) if not (ROOT / p).is_file()]
    assert missing == []


def test_readme_links_the_architecture_and_nothing_outside_the_repository():
    readme = (ROOT / "README.md").read_text()
    targets = re.findall(r"\]\(([^)\s]+)\)", readme)
    assert "docs/architecture.md" in targets
    local = [t.split("#")[0] for t in targets if not re.match(r"[a-z]+://", t) and t[0] != "#"]
    outside = [t for t in local if not (ROOT / t).resolve().is_relative_to(ROOT)
               or not (ROOT / t).exists()]
    assert outside == []


def test_public_reexports_are_the_base_objects():
    import drivetrain_base.errors
    import drivetrain_base.units
    import drivetrain_mbs as dm

    assert dm.errors.ModelError is drivetrain_base.errors.ModelError is dm.ModelError
    assert dm.errors.SolverError is drivetrain_base.errors.SolverError
    assert dm.units.__all__ == drivetrain_base.units.__all__
    assert all(getattr(dm.units, n) == getattr(drivetrain_base.units, n) for n in dm.units.__all__)
    import housing_models.catalog

    try:
        housing_models.catalog.path("no_such_housing")
    except dm.errors.ModelError as exc:  # a housing error is caught by drivetrain_mbs's class
        assert exc.path == "housing_model"
    else:
        raise AssertionError("an unknown catalog name was accepted")


def test_importing_housing_models_loads_no_drivetrain_mbs_module():
    code = ("import sys, housing_models, housing_models.catalog, housing_models.housing_plots; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'drivetrain_mbs'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         check=True)
    assert out.stdout.strip() == "[]"
