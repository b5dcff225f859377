"""The layering rules of the README's architecture notes, checked on the imports themselves.

Imports are read with ``ast``, not a regex: ``import kb_agent.world``, ``from kb_agent import
world``, relative imports, imports inside functions, ``importlib.import_module("...")`` and
registries of dotted module names (strings such as ``"kb_agent.commands.plan"``) all count.
Only imports under ``if TYPE_CHECKING:`` are left out: they never run.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import networkx as nx
import pytest

from tests.conftest import ROOT

PACKAGE = ROOT / "kb_agent"
DOTTED = re.compile(r"kb_agent(\.\w+)+")
THIRD_PARTY = {"unified_planning", "up_enhsp", "jpype", "torch", "gymnasium"}

# layer -> layers of kb_agent (and heavy third-party packages) it must never import
FORBIDDEN = {
    "kb": {"pddl", "planning", "world", "agent", "learning", "experiments", "commands", "cli",
           "unified_planning", "up_enhsp", "torch", "gymnasium", "numpy"},
    "pddl": {"planning", "world", "agent", "learning", "experiments", "commands", "cli",
             "unified_planning", "torch", "gymnasium"},
    "planning": {"world", "agent", "learning", "experiments", "commands", "cli", "torch", "gymnasium"},
    "world": {"kb", "pddl", "planning", "agent", "learning", "experiments", "commands", "cli",
              "unified_planning", "torch"},
    "learning": {"kb", "pddl", "planning", "world", "agent", "experiments", "commands", "cli", "unified_planning"},
    "agent": {"world", "experiments", "commands", "cli", "unified_planning", "torch"},
    "experiments": {"commands", "cli", "unified_planning", "torch"},
}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in PACKAGE.rglob("*.py")}


def _resolve(name: str, known: dict[str, Path]) -> str:
    """A dotted name as the module it loads: the longest known prefix (``kb_agent.kb.Atom``
    is ``kb_agent.kb``)."""
    parts = name.split(".")
    for end in range(len(parts), 0, -1):
        candidate = ".".join(parts[:end])
        if candidate in known:
            return candidate
    return name


def _type_checking_only(tree: ast.Module) -> set[int]:
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped |= {id(n) for child in node.body for n in ast.walk(child)}
    return skipped


def imports_of(module: str, path: Path, known: dict[str, Path]) -> set[str]:
    """Everything a module imports: kb_agent modules by name, other packages by top name."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    skipped, found = _type_checking_only(tree), set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}".rstrip(".")
            found |= {f"{base}.{alias.name}" for alias in node.names} | {base}
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and DOTTED.fullmatch(node.value):
            found.add(node.value)  # importlib.import_module("kb_agent...") and dotted registries
    return {_resolve(n, known) if n.startswith("kb_agent") else n.split(".")[0] for n in found} - {module}


def layer_of(name: str) -> str:
    parts = name.split(".")
    return parts[1] if parts[0] == "kb_agent" and len(parts) > 1 else parts[0]


def import_graph() -> nx.DiGraph:
    known = modules()
    graph = nx.DiGraph()
    for module, path in known.items():
        graph.add_node(module)
        graph.add_edges_from((module, target) for target in imports_of(module, path, known))
    return graph


GRAPH = import_graph()


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_layer_imports_only_what_it_may(layer):
    offenders = sorted(f"{source} -> {target}" for source, target in GRAPH.edges
                       if layer_of(source) == layer and layer_of(target) in FORBIDDEN[layer])
    assert offenders == []


def test_heavy_packages_are_imported_in_one_place_each():
    homes = {"unified_planning": {"planning"}, "up_enhsp": {"planning"}, "jpype": {"planning"},
             "torch": {"learning"}}
    for package, allowed in homes.items():
        importers = {layer_of(source) for source, target in GRAPH.edges if target == package}
        assert importers <= allowed, f"{package} imported from {importers - allowed}"


def test_no_import_cycles():
    internal = GRAPH.subgraph(n for n in GRAPH if n.startswith("kb_agent"))
    # a package's __init__ re-exporting its own submodules is not a loop back into it
    loops = [c for c in nx.simple_cycles(internal)
             if not any(b.startswith(a + ".") for a, b in zip(c, c[1:] + c[:1]))]
    assert loops == []


def test_the_reader_sees_every_kind_of_import(tmp_path):
    """The rules would be empty if the reader missed an import: it finds each kind."""
    source = ("from kb_agent import world\nimport kb_agent.planning.planner\nfrom .kb import State\n"
              "import importlib\ndef f():\n    importlib.import_module('kb_agent.learning.dqn')\n"
              "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import kb_agent.experiments\n")
    path = tmp_path / "probe.py"
    path.write_text(source)
    found = imports_of("kb_agent.agent.probe", path, modules())
    assert {"kb_agent.world", "kb_agent.planning.planner", "kb_agent.agent", "kb_agent.learning.dqn"} <= found
    assert "kb_agent.experiments" not in found
