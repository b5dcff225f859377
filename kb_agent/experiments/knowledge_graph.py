"""The KB as a graph of what its operators need and give, and a drawing of it per stage.

Nodes are the things the operators name (items, entities: the constants of their
preconditions and effects) and the operators themselves; an edge runs from a thing to an
operator whose precondition names it (it needs it, or consumes it when the effect lowers its
count), and from an operator to a thing its effect adds or raises (it gives it). Operators
with parameters name no thing until bound (``approach ?to``) and stay out: they connect
everything to everything. Disabled operators are kept, marked, so that a stage's drawing
shows what a novelty switched off beside what it added.
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx

from kb_agent.kb import Add, Atom, FluentRef, KnowledgeBase, NumericEffect, walk


def _named(formula) -> set[str]:
    """The constants a formula names (atoms' and fluents' arguments)."""
    return {a for node in walk(formula) if isinstance(node, Atom | FluentRef) for a in node.args
            if not a.startswith("?")}


def knowledge_graph(kb: KnowledgeBase, hide: tuple[str, ...] = ()) -> nx.DiGraph:
    """Things and ground operators of ``kb`` (see the module docstring); each node has a
    ``kind`` ("thing" or "operator"), operators ``enabled`` and ``origin``, and each edge a
    ``role`` ("needs", "consumes" or "gives"). Things in ``hide`` are left out (what stands for
    nothing, faced or held everywhere, would tie every operator to every other)."""
    graph = nx.DiGraph()
    for name, op in kb.operators.items():
        if op.params:
            continue
        graph.add_node(name, kind="operator", enabled=op.enabled, origin=op.provenance.origin)
        lowered = {a for e in op.effects if isinstance(e, NumericEffect) and e.op == "decrease"
                   for a in e.fluent.args}
        for thing in _named(op.precondition) - set(hide):
            graph.add_node(thing, kind="thing")
            graph.add_edge(thing, name, role="consumes" if thing in lowered else "needs")
        for effect in op.effects:
            if (isinstance(effect, NumericEffect) and effect.op in ("increase", "assign")) or isinstance(effect, Add):
                for thing in _named(effect.fluent if isinstance(effect, NumericEffect) else effect.atom) - set(hide):
                    graph.add_node(thing, kind="thing")
                    graph.add_edge(name, thing, role="gives")
    return graph


def _layers(graph: nx.DiGraph, held: set[str] = frozenset()) -> dict[str, int]:
    """Each node's distance from what the world holds at the start (``held``) and the things
    nothing gives, for a left-to-right drawing from raw things to the goal (a cycle, trees
    felled for saplings that grow trees, starts where the world has some)."""
    sources = [n for n, d in graph.nodes(data=True) if d["kind"] == "thing" and (n in held or not any(
        graph.nodes[p].get("enabled", False) for p in graph.predecessors(n)))] or list(graph)[:1]
    depth = nx.multi_source_dijkstra_path_length(graph, sources) if sources else {}
    last = max(depth.values(), default=0) + 1
    return {n: depth.get(n, last) for n in graph}


def draw_knowledge(kb: KnowledgeBase, path: Path, previous: KnowledgeBase | None = None, title: str = "",
                   hide: tuple[str, ...] = ("air",)) -> Path:
    """A PNG of ``kb``'s graph: what ``previous`` did not have is highlighted (new things
    orange, new operators green), operators enabled there and disabled here are red and
    dashed, operators disabled before are left out. ``hide``: see :func:`knowledge_graph`
    (the default is agent.yaml's default for nothing)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    graph = knowledge_graph(kb, hide)
    before = knowledge_graph(previous, hide) if previous is not None else nx.DiGraph()
    was_enabled = {n for n, d in before.nodes(data=True) if d.get("enabled")}
    gone = [n for n, d in graph.nodes(data=True) if d["kind"] == "operator" and not d["enabled"] and n in was_enabled]
    graph.remove_nodes_from([n for n, d in list(graph.nodes(data=True))
                             if d["kind"] == "operator" and not d["enabled"] and n not in gone])
    graph.remove_nodes_from([n for n in list(graph) if graph.degree(n) == 0])
    init = kb.task.init
    held = {a for ref, value in init.values.items() if value for a in ref.args} | {a for atom in init.atoms
                                                                                  for a in atom.args}
    for node, layer in _layers(graph, held - set(hide)).items():
        graph.nodes[node]["layer"] = layer
    pos = nx.multipartite_layout(graph, subset_key="layer", align="vertical", scale=1.0)
    fig, ax = plt.subplots(figsize=(max(8, 1.8 * (1 + max(nx.get_node_attributes(graph, "layer").values(),
                                                                          default=1))), 7))

    def colour(node: str, data: dict) -> str:
        if data["kind"] == "thing":
            return "#f4a259" if previous is not None and node not in before else "#d9d9d9"
        if node in gone:
            return "#e06666"
        return "#8fce8f" if previous is not None and node not in before else "#9fc5e8"

    nodes = list(graph.nodes(data=True))
    nx.draw_networkx_nodes(graph, pos, ax=ax, node_color=[colour(n, d) for n, d in nodes],
                           node_shape="o", node_size=[900 if d["kind"] == "thing" else 600 for _, d in nodes],
                           edgecolors=["#555555" if n not in gone else "#990000" for n, _ in nodes])
    styles = {"needs": ("#777777", "dotted"), "consumes": ("#444444", "solid"), "gives": ("#2a7a2a", "solid")}
    for role, (edge_colour, style) in styles.items():
        edges = [(u, v) for u, v, d in graph.edges(data=True) if d["role"] == role]
        edges_gone = [(u, v) for u, v in edges if u in gone or v in gone]
        nx.draw_networkx_edges(graph, pos, edgelist=[e for e in edges if e not in edges_gone], ax=ax,
                               edge_color=edge_colour, style=style, arrows=True, arrowsize=12, node_size=800)
        nx.draw_networkx_edges(graph, pos, edgelist=edges_gone, ax=ax, edge_color="#e06666", style="dashed",
                               arrows=True, arrowsize=12, node_size=800)
    nx.draw_networkx_labels(graph, pos, ax=ax, font_size=7)
    ax.set_title(title or "what the KB's operators need (dotted), consume (solid) and give (green)", fontsize=10)
    ax.axis("off")
    legend = [("known thing", "#d9d9d9"), ("new thing", "#f4a259"), ("operator", "#9fc5e8"),
              ("new operator", "#8fce8f"), ("disabled by this stage", "#e06666")]
    for label, face in legend:
        ax.scatter([], [], color=face, label=label, s=80, edgecolors="#555555")
    ax.legend(loc="lower left", fontsize=7, frameon=False)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def draw_stages(folders: list[Path]) -> list[Path]:
    """``graph.png`` in each KB folder of a run, in stage order, each against the one before."""
    from kb_agent.pddl import read_dir

    drawn, previous = [], None
    for folder in folders:
        kb = read_dir(folder)
        drawn.append(draw_knowledge(kb, folder / "graph.png", previous, folder.name))
        previous = kb
    return drawn


__all__ = ["draw_knowledge", "draw_stages", "knowledge_graph"]
