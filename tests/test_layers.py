"""The layering, read from the modules' own imports: aircraft <- qdomain <- sim <- ground <- montecarlo <- validation
<- skijump, one way, and no import cycle between modules.

Every module of the project is imported in a fresh interpreter (so nothing is cached) and its source parsed
for ``import`` statements, at the top and inside functions alike.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ["aircraft", "qdomain", "sim", "ground", "optimal", "montecarlo", "validation", "skijump"]
ALLOWED = {name: set(LAYERS[: i + 1]) for i, name in enumerate(LAYERS)}


def modules():
    for pkg in LAYERS:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            yield ".".join(parts), path


def imported(name: str, path: Path) -> set[str]:
    """Project modules imported by ``name`` (absolute names; relative imports resolved)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            out.add(mod)
            out |= {f"{mod}.{a.name}" for a in node.names}
    return {n for n in out if n.split(".")[0] in LAYERS}


MODULES = dict(modules())


@pytest.mark.parametrize("name", sorted(MODULES))
def test_module_imports_only_lower_layers(name):
    own = name.split(".")[0]
    bad = sorted(m for m in imported(name, MODULES[name]) if m.split(".")[0] not in ALLOWED[own])
    assert not bad, f"{name} ({own}) imports {bad}: allowed {sorted(ALLOWED[own])}"


def test_no_import_cycle_between_modules():
    """Depth-first search of the module graph (a package's edge is to its __init__): no cycle at all."""
    graph = {name: {m for m in imported(name, path) if m in MODULES and m != name} for name, path in MODULES.items()}
    state = {}

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                raise AssertionError(f"import cycle: {' -> '.join(stack[stack.index(nxt):] + [nxt])}")
            if nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])


def test_every_module_imports_in_a_fresh_interpreter():
    code = "import importlib, sys\nfor m in sys.argv[1:]:\n    importlib.import_module(m)\n"
    r = subprocess.run([sys.executable, "-c", code, *sorted(n for n in MODULES if not n.endswith("__main__"))],
                       capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
