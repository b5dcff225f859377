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
        for thing in sorted(_named(op.precondition) - set(hide)):  # sorted: one drawing whatever the hash seed
            graph.add_node(thing, kind="thing")
            graph.add_edge(thing, name, role="consumes" if thing in lowered else "needs")
        for effect in op.effects:
            if (isinstance(effect, NumericEffect) and effect.op in ("increase", "assign")) or isinstance(effect, Add):
                for thing in sorted(_named(effect.fluent if isinstance(effect, NumericEffect) else effect.atom)
                                    - set(hide)):
                    graph.add_node(thing, kind="thing")
                    graph.add_edge(name, thing, role="gives")
    return graph


def _layers(graph: nx.DiGraph, held: set[str] = frozenset()) -> dict[str, int]:
    """Each node's layer for a drawing from raw things to the goal: the longest
    path to it from what the world holds at the start (``held``) and the things nothing
    gives, so that an operator stands after everything it needs (the goal's craft after its
    ingredients, not beside the entity it is crafted at). Edges that close a cycle (a
    resource used up for something that grows it again, a craft that needs what it gives)
    are left out, as a depth-first search from the sources meets them."""
    sources = [n for n, d in graph.nodes(data=True) if d["kind"] == "thing" and (n in held or not any(
        graph.nodes[p].get("enabled", False) for p in graph.predecessors(n)))] or list(graph)[:1]
    forward = nx.DiGraph()
    forward.add_nodes_from(graph)
    state: dict[str, int] = {}  # 1: on the search's path, 2: done
    for root in [*sources, *graph]:
        if root in state:
            continue
        state[root], stack = 1, [(root, iter(graph.successors(root)))]
        while stack:
            node, children = stack[-1]
            child = next(children, None)
            if child is None:
                state[node] = 2
                stack.pop()
            elif child not in state:
                forward.add_edge(node, child)
                state[child] = 1
                stack.append((child, iter(graph.successors(child))))
            elif state[child] == 2:
                forward.add_edge(node, child)  # a cross or forward edge; one to the path closes a cycle
    layer: dict[str, int] = {}
    for node in nx.topological_sort(forward):
        layer[node] = max((layer[p] + 1 for p in forward.predecessors(node)), default=0)
    return layer


def _ordered_layers(graph: nx.DiGraph) -> dict[int, list[str]]:
    """The nodes of each layer, top to bottom in the order that crosses fewest edges by the
    barycentre heuristic (Sugiyama's: each node at the mean place of its neighbours in the
    layers swept before it, a node with none keeping its place), sweeping down, up and down
    again (one way only, a layer was never ordered by what it leads to: the runs' drawings
    crossed 205 edges, now 185; more sweeps change nothing there); ties in the graph's
    order, so one KB gives one drawing (a layer handed over by name is a set: hash order)."""
    layers: dict[int, list[str]] = {}
    for node, layer in graph.nodes(data="layer"):
        layers.setdefault(layer, []).append(node)
    layers = dict(sorted(layers.items()))
    down = list(layers)
    for sweep in (down, down[::-1], down):
        place: dict[str, float] = {}
        for nodes in (layers[k] for k in sweep):
            mine = {n: i / max(len(nodes) - 1, 1) for i, n in enumerate(nodes)}
            known = {n: [place[m] for m in nx.all_neighbors(graph, n) if m in place] for n in nodes}
            nodes.sort(key=lambda n: sum(known[n]) / len(known[n]) if known[n] else mine[n])
            place.update({n: i / max(len(nodes) - 1, 1) for i, n in enumerate(nodes)})
    return layers


def positions(graph: nx.DiGraph) -> tuple[dict[str, tuple[float, float]], dict[int, list[str]]]:
    """Where each node of a graph with ``layer`` set is drawn, top to bottom, a layer a row (a
    recipe's chain is long and narrow, and reads down the page), and the rows."""
    layers = _ordered_layers(graph)
    placed = nx.multipartite_layout(graph, subset_key=layers, align="horizontal", scale=1.0)
    return {n: (float(x), -float(y)) for n, (x, y) in placed.items()}, layers


def draw_knowledge(kb: KnowledgeBase, path: Path, previous: KnowledgeBase | None = None, title: str = "",
                   hide: tuple[str, ...] | None = None) -> Path:
    """A PNG of ``kb``'s graph: what ``previous`` did not have is highlighted (new things
    orange, new operators green), operators enabled there and disabled here are red and
    dashed, operators disabled before are left out. ``hide``: see :func:`knowledge_graph`
    (None: agent.yaml's default for nothing)."""
    import matplotlib

    from kb_agent.agent.spec import DetectorMap  # here: the agent package is no light import

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hide = (DetectorMap().nothing,) if hide is None else hide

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
    pos, layers = positions(graph)
    widest = max((len(nodes) for nodes in layers.values()), default=1)
    fig, ax = plt.subplots(figsize=(max(7.0, 2.7 * widest), max(4.0, 0.72 * len(layers))))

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
    # labels over the edges, on a white ground: an operator's beside its node, where no arrow ends
    things = {n for n, d in nodes if d["kind"] == "thing"}
    nx.draw_networkx_labels(graph.subgraph(things), pos, ax=ax, font_size=7)
    for node in (n for n in graph if n not in things):
        ax.annotate(node, pos[node], xytext=(10, 0), textcoords="offset points", ha="left", va="center",
                    fontsize=7, bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.85, "pad": 0.6})
    ax.set_title(title or "what the KB's operators need (dotted), consume (solid) and give (green)", fontsize=10)
    ax.axis("off")
    legend = [("known thing", "#d9d9d9"), ("new thing", "#f4a259"), ("operator", "#9fc5e8"),
              ("new operator", "#8fce8f"), ("disabled by this stage", "#e06666")]
    for label, face in legend:
        ax.scatter([], [], color=face, label=label, s=80, edgecolors="#555555")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=5, fontsize=7, frameon=False)  # below: no node under it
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
