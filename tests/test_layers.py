"""The import graph of every package against the layers (docs/architecture.md): library (primitives, learning,
perception, logs) below sim below skill below experiments, figures and bench; no module cycle; no import of the
project inside a function; ``import rskills.sim`` imports nothing else, and no module twice."""

import ast
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAYERS = {"rskills.primitives": 0, "rskills.learning": 0, "rskills.perception": 0, "rskills.logs": 0,
          "rskills.sim": 1, "rskills.skill": 2, "experiments": 3, "rskills.figures": 3, "rskills.bench": 3}
"""A module may import its own layer's packages and those below (``rskills`` itself is layer 0)."""


def modules() -> dict[str, Path]:
    found = {}
    for top in ("rskills", "experiments"):
        for path in sorted((ROOT / top).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            found[name] = path
    return found


MODULES = modules()


def target(name: str) -> str | None:
    """The project module ``name`` refers to (a submodule, else its package), or None if outside the project."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports(name: str, path: Path) -> list[tuple[str, bool]]:
    """(imported project module, inside a function) of every import statement of a module."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []

    def visit(node, in_function: bool):
        for child in ast.iter_child_nodes(node):
            inside = in_function or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda)
            if isinstance(child, ast.Import):
                out.extend((t, inside) for t in (target(a.name) for a in child.names) if t)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    anchor = package.rsplit(".", child.level - 1)[0] if child.level > 1 else package
                    base = f"{anchor}.{base}" if base else anchor
                for alias in child.names:
                    t = target(f"{base}.{alias.name}") if f"{base}.{alias.name}" in MODULES else target(base)
                    if t:
                        out.append((t, inside))
            visit(child, inside)

    visit(tree, False)
    return [(t, inside) for t, inside in out if t != name]


GRAPH = {name: imports(name, path) for name, path in MODULES.items()}


def layer(name: str) -> int:
    for package, level in LAYERS.items():
        if name == package or name.startswith(package + "."):
            return level
    return 0


def test_no_arrow_points_up():
    upward = [f"{a} (layer {layer(a)}) imports {b} (layer {layer(b)})"
              for a, edges in GRAPH.items() for b, _ in edges if layer(b) > layer(a)]
    assert upward == []
    assert ("rskills.sim", False) not in {e for a, edges in GRAPH.items() if a.startswith("rskills.logs")
                                          for e in edges}


def test_the_library_does_not_import_the_project_inside_functions():
    hidden = [f"{a} imports {b} inside a function" for a, edges in GRAPH.items() if layer(a) <= LAYERS["rskills.skill"]
              for b, inside in edges if inside]
    assert hidden == []


def test_no_two_modules_import_each_other_directly_or_around_a_cycle():
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def strongconnect(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w, _ in GRAPH.get(v, ()):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    sys.setrecursionlimit(10_000)
    for v in GRAPH:
        if v not in index:
            strongconnect(v)
    assert cycles == []


def test_the_graph_sees_the_project():
    """The checks above are not vacuous: the graph has the edges it should."""
    assert len(MODULES) > 100
    assert ("rskills.sim.simulator", False) in GRAPH["rskills.sim.flight"]
    assert ("rskills.sim.trial", False) in GRAPH["rskills.skill.strike"]
    assert any(b.startswith("rskills.skill") for b, _ in GRAPH["experiments.striker"])


TWICE = ("import collections, sys; files = collections.defaultdict(list); "
         "[files[m.__file__].append(n) for n, m in list(sys.modules.items()) "
         "if n.startswith(('rskills', 'experiments', 'tracking', 'striker', 'sim')) and getattr(m, '__file__', 0)]; "
         "print(sorted(v for v in files.values() if len(v) > 1))")
"""Prints the project's files loaded as more than one module (a module imported twice, under two names)."""


def test_importing_rskills_sim_imports_nothing_else_and_no_module_twice():
    code = ("import sys; before = set(sys.modules); import rskills.sim; "
            "print(sorted(m for m in set(sys.modules) - before if m.startswith(('rskills', 'experiments'))))")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, "-c", code + "; " + TWICE], capture_output=True, text=True, cwd=ROOT,
                            env=env, timeout=120, check=True)
    assert result.stdout.split("\n")[:2] == ["['rskills', 'rskills.sim']", "[]"]  # a lazy __init__, nothing twice
    everything = ("import rskills.sim; rskills.sim.Simulator; rskills.sim.make_env; import rskills.skill.loop, "
                  "rskills.skill.composer, experiments.run; " + TWICE)
    result = subprocess.run([sys.executable, "-c", everything], capture_output=True, text=True, cwd=ROOT, env=env,
                            timeout=120, check=True)
    assert result.stdout.strip() == "[]"


CONFIG_MODULES = ("__init__.py", "schema.py", "validate.py", "run.py")
"""The config layer and the entry point (its schemas, their validation, the Hydra main), not experiment runners."""


def test_no_experiment_module_holds_a_loop_and_each_is_short():
    """Experiments read their config, build library objects and call them (docs/architecture.md)."""
    runners = [p for p in sorted((ROOT / "experiments").glob("*.py")) if p.name not in CONFIG_MODULES]
    assert {p.stem for p in runners} >= {"imitation", "learning", "striker", "tracking"}
    for path in runners:
        tree = ast.parse(path.read_text())
        loops = [node.lineno for node in ast.walk(tree) if isinstance(node, ast.For | ast.While | ast.AsyncFor)]
        assert loops == [], f"{path.name} loops at lines {loops}"
        assert len(path.read_text().splitlines()) <= 80, path.name
