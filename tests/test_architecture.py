"""The package's architecture, from its imports (docs/architecture.md): packages in layers,
every import running down them, no import cycle between modules, and every module and class
small enough to be read alone, or saying at its top why it is not.

The imports are read from the source (every ``import`` statement, a function's own included),
so that an import hidden in a function to dodge a cycle counts as the cycle it is.
"""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# bottom to top: a module may import its own layer's modules and those of the layers below
LAYERS = ("kernels", "core", "files", "engine", "butterfly", "scene", "viz", "api", "studies",
          "cli", "top")
MODULE_LINES = 400
CLASS_LINES = 200


def _sources() -> dict[str, Path]:
    """Module name -> file, kernels/ mapped to taichi_flap.kernels as pyproject.toml maps it."""
    out = {}
    for base, prefix in ((ROOT / "taichi_flap", ("taichi_flap",)),
                         (ROOT / "kernels", ("taichi_flap", "kernels"))):
        for f in base.rglob("*.py"):
            parts = prefix + f.relative_to(base).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = f
    return out


SOURCES = _sources()


def _imports(name: str, path: Path) -> set[str]:
    """The package's modules that module ``name`` imports ("taichi_flap" itself for a name
    taken from the top package)."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "taichi_flap"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.split(".")[0] == "taichi_flap":
                target = node.module
            else:
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                found.add(sub if sub in SOURCES else target)
    return {m for m in found if m != name}


GRAPH = {name: _imports(name, path) for name, path in SOURCES.items()}


def layer(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1 or parts[1] == "__main__":
        return "top"
    return parts[1]


def test_every_module_is_in_a_layer():
    assert {layer(m) for m in SOURCES} <= set(LAYERS)


def _upward() -> list[str]:
    """Every import of GRAPH that runs up the layers."""
    return sorted(f"{m} -> {t} ({layer(m)} -> {layer(t)})" for m, ts in GRAPH.items()
                  for t in ts if LAYERS.index(layer(t)) > LAYERS.index(layer(m)))


def test_every_import_runs_down_the_layers():
    upward = _upward()
    assert not upward, "imports that run upward:\n" + "\n".join(upward)


def test_no_module_imports_the_top_package():
    """The top package's __init__ re-exports (run, Result, the version): inside the package
    a module imports what it needs from where it lives."""
    assert not [m for m, ts in GRAPH.items() if "taichi_flap" in ts and layer(m) != "top"]


def _cycle() -> list[str] | None:
    """One import cycle between modules, or None (a depth-first search)."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(m):
        state[m] = 1
        path.append(m)
        for t in sorted(GRAPH.get(m, ())):
            if state.get(t) == 1:
                return path[path.index(t):] + [t]
            if t not in state and (found := visit(t)):
                return found
        state[m] = 2
        path.pop()
        return None

    for m in sorted(GRAPH):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_no_import_cycle():
    cycle = _cycle()
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_walk_sees_a_cycle_and_an_upward_import(monkeypatch):
    """The checks above can fail: a made-up import from the engine up to the scene loader,
    and back, is caught by both."""
    monkeypatch.setitem(GRAPH, "taichi_flap.engine.wing", {"taichi_flap.scene"})
    monkeypatch.setitem(GRAPH, "taichi_flap.scene", GRAPH["taichi_flap.scene"]
                        | {"taichi_flap.engine.wing"})
    assert _cycle() is not None
    assert _upward() == ["taichi_flap.engine.wing -> taichi_flap.scene (engine -> scene)"]


def _has_reason(doc: str | None) -> bool:
    return doc is not None and "Size:" in doc


def test_modules_and_classes_are_small_or_say_why():
    big = []
    for name, path in SOURCES.items():
        text = path.read_text()
        tree = ast.parse(text)
        if len(text.splitlines()) > MODULE_LINES and not _has_reason(ast.get_docstring(tree)):
            big.append(f"{name}: {len(text.splitlines())} lines")
        for node in ast.walk(tree):
            if (isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno > CLASS_LINES
                    and not _has_reason(ast.get_docstring(node))):
                big.append(f"{name}.{node.name}: {node.end_lineno - node.lineno} lines")
    assert not big, "over the size without a 'Size:' reason at the top:\n" + "\n".join(big)


def test_every_package_says_what_it_owns():
    """Each package's docstring says what it owns and what it may import."""
    for name, path in SOURCES.items():
        if path.name == "__init__.py":
            doc = ast.get_docstring(ast.parse(path.read_text())) or ""
            assert len(doc) > 150 and "import" in doc.lower(), f"{name}'s docstring"


def test_pyproject_lists_every_package():
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    packages = {n for n, p in SOURCES.items() if p.name == "__init__.py"}
    assert listed == packages
