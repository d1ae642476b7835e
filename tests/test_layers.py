"""The package's import structure: no import circle inside ``src/pushpath``, and layers one
way (the lower ones never import the higher ones).

The graph is read from the source with :mod:`ast`: every ``import`` counts, those inside
functions and ``if TYPE_CHECKING:`` blocks too (a circle closed by a late import is still a
circle a reader has to untangle). ``from a import b`` is an edge to module ``a.b`` when that
is a module, else to ``a`` (its ``__init__``).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "pushpath"


def module_name(path: Path, src: Path = SRC) -> str:
    parts = path.relative_to(src).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(src: Path = SRC) -> dict[str, Path]:
    """Every module of the package: dotted name -> file."""
    return {module_name(p, src): p for p in sorted((src / PACKAGE).rglob("*.py"))}


def imported(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that module ``name`` (file ``path``) imports."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")
            base = base[: len(base) - node.level + 1] if node.level else []
            stem = ".".join([*base, *([node.module] if node.module else [])])
            targets = [f"{stem}.{alias.name}" for alias in node.names]
            targets = [t if t in known else stem for t in targets]
        else:
            continue
        for target in targets:
            while target and target not in known:  # `import a.b.c` of a name: its module
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def import_graph(src: Path = SRC) -> dict[str, set[str]]:
    """Module -> the package's modules it imports."""
    files = modules(src)
    return {name: imported(name, path, set(files)) for name, path in files.items()}


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The graph's strongly connected components of more than one module (Tarjan), each
    sorted; a circle of imports is one of them."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in sorted(graph.get(node, ())):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def within(module: str, area: str) -> bool:
    return module == area or module.startswith(area + ".")


LAYERS = {
    "pushpath.config": ("pushpath.",),  # the bottom: config imports only config
    "pushpath.scene": ("pushpath.agents", "pushpath.steps", "pushpath.pipeline"),
    "pushpath.tasks": ("pushpath.agents", "pushpath.steps", "pushpath.pipeline"),
    "pushpath.agents": ("pushpath.steps", "pushpath.pipeline", "pushpath.readings"),
    "pushpath.metrics": ("pushpath.steps", "pushpath.pipeline"),
    "pushpath.surrogate": ("pushpath.steps", "pushpath.pipeline", "pushpath.agents"),
    "pushpath.pathstudy": ("pushpath.steps", "pushpath.pipeline"),
    "pushpath.refinement": ("pushpath.steps", "pushpath.pipeline"),
}
"""Area -> the areas it must not import (``pushpath.`` alone: anything outside itself)."""
LEAVES = ("pushpath.vocabulary",)
"""Modules that import nothing of the package, so that every layer, config included, may
import them (the study's terms, defined once)."""


def layer_breaks(graph: dict[str, set[str]]) -> list[str]:
    """Every import that runs against :data:`LAYERS` or imports the command line."""
    breaks = []
    for source, targets in sorted(graph.items()):
        for target in sorted(targets):
            if source in LEAVES:
                breaks.append(f"{source} imports {target} (a leaf imports nothing)")
            if target in LEAVES:
                continue
            if within(target, "pushpath.cli"):
                breaks.append(f"{source} imports {target} (nothing imports the command line)")
            for area, banned in LAYERS.items():
                if not within(source, area) or within(target, area):
                    continue
                if any(within(target, b.rstrip(".")) or b == "pushpath." for b in banned):
                    breaks.append(f"{source} imports {target} ({area} must not)")
    return breaks


def test_the_package_has_no_import_circle():
    found = circles(import_graph())
    assert found == [], "import circles: " + "; ".join(" <-> ".join(c) for c in found)


def test_layers_import_one_way():
    assert layer_breaks(import_graph()) == []


def test_config_may_import_a_leaf_and_a_leaf_nothing():
    graph = {
        "pushpath.config.schema": {"pushpath.vocabulary", "pushpath.scene.push"},
        "pushpath.vocabulary": {"pushpath.config"},
    }
    assert layer_breaks(graph) == [
        "pushpath.config.schema imports pushpath.scene.push (pushpath.config must not)",
        "pushpath.vocabulary imports pushpath.config (a leaf imports nothing)",
    ]


def write(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / PACKAGE / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


@pytest.mark.parametrize(
    "late_import",
    ["from .a import A\n", "def f():\n    from . import a\n", "if False:\n    import pushpath.a\n"],
)
def test_a_circle_is_found_however_it_is_closed(tmp_path, late_import):
    src = write(
        tmp_path,
        {"__init__.py": "", "a.py": "from .b import B\n", "b.py": late_import, "c.py": ""},
    )
    assert circles(import_graph(src)) == [["pushpath.a", "pushpath.b"]]


def test_a_longer_circle_through_a_subpackage_is_one_circle(tmp_path):
    src = write(
        tmp_path,
        {
            "__init__.py": "",
            "top.py": "from .sub.low import X\n",
            "sub/__init__.py": "",
            "sub/low.py": "from ..mid import Y\n",
            "mid.py": "import pushpath.top\n",
            "apart.py": "from .top import Z\n",
        },
    )
    graph = import_graph(src)
    assert graph["pushpath.apart"] == {"pushpath.top"}
    assert circles(graph) == [["pushpath.mid", "pushpath.sub.low", "pushpath.top"]]


def test_a_lower_layer_importing_a_higher_one_is_a_break(tmp_path):
    src = write(
        tmp_path,
        {
            "__init__.py": "",
            "cli.py": "",
            "config/__init__.py": "from ..scene import world\n",
            "scene/__init__.py": "",
            "scene/world.py": "def f():\n    from ..agents import app\n",
            "agents/__init__.py": "",
            "agents/app.py": "from ..cli import main\n",
        },
    )
    assert layer_breaks(import_graph(src)) == [
        "pushpath.agents.app imports pushpath.cli (nothing imports the command line)",
        "pushpath.config imports pushpath.scene.world (pushpath.config must not)",
        "pushpath.scene.world imports pushpath.agents.app (pushpath.scene must not)",
    ]


def test_every_test_folder_mirrors_a_package_of_src():
    """tests/<a>/<b>/ holds the tests of pushpath.<a>.<b>: a folder of tests named after no
    package sends a reader looking for code that is not there."""
    tests = Path(__file__).resolve().parent
    folders = {p.parent.relative_to(tests) for p in tests.rglob("test_*.py")} - {Path(".")}
    astray = [str(f) for f in sorted(folders) if not (SRC / PACKAGE / f / "__init__.py").is_file()]
    assert astray == [], f"test folders with no package of that name under src/pushpath: {astray}"
