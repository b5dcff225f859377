"""The KB as a graph of what its operators need and give, and a drawing of it per stage.

Nodes are the things the operators name (items, entities: the constants of their
preconditions and effects), the entity states they name (an atom of any predicate but the
positional ones, ``facing`` and ``holding``) and the operators themselves; an edge runs from
a thing or state to an operator whose precondition names it (it needs it, needs it false, or
consumes it when the effect lowers its count or ends the state), and from an operator to a
thing or state its effect adds or raises (it gives it). Operators
with parameters name no thing until bound (``approach ?to``) and stay out: they connect
everything to everything. Disabled operators are kept, marked, so that a stage's drawing
shows what a novelty switched off beside what it added.
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx

from kb_agent.kb import Add, Atom, Delete, FluentRef, KnowledgeBase, Not, NumericEffect, walk


def _mentioned(formula, positional: set[str]) -> dict[str, tuple[str, bool]]:
    """What a formula names, each as a node: ``name -> (kind, negated)``. A fluent's or a
    positional atom's (``facing``, ``holding``) constants are things; any other atom is a state
    of its arguments, a node of its own (``(p c)``); ``negated``: only under a ``not``."""
    negated = {a for n in walk(formula) if isinstance(n, Not) for a in walk(n.body) if isinstance(a, Atom)}
    named: dict[str, tuple[str, bool]] = {}
    for node in walk(formula):
        if isinstance(node, Atom) and node.predicate not in positional:
            if not any(a.startswith("?") for a in node.args):
                named.setdefault(str(node), ("state", node in negated))
        elif isinstance(node, Atom | FluentRef):
            for a in node.args:
                if not a.startswith("?"):
                    named[a] = ("thing", False)
    return named


def knowledge_graph(kb: KnowledgeBase, hide: tuple[str, ...] = (),
                    positional: tuple[str, ...] = ("facing", "holding")) -> nx.DiGraph:
    """Things, entity states and ground operators of ``kb`` (see the module docstring); each
    node has a ``kind`` ("thing", "state" or "operator"), operators ``enabled`` and
    ``origin``, and each edge a ``role``: "needs", "needs not" (a state the precondition
    wants false), "consumes" (a count lowered, a state ended) or "gives". Things in ``hide``
    are left out (what stands for nothing, faced or held everywhere, would tie every operator
    to every other); ``positional``: the predicates that say where the agent is and what it
    holds, whose arguments are things, not states."""
    graph = nx.DiGraph()
    positional_set = set(positional)
    for name, op in kb.operators.items():
        if op.params:
            continue
        graph.add_node(name, kind="operator", enabled=op.enabled, origin=op.provenance.origin)
        lowered = {a for e in op.effects if isinstance(e, NumericEffect) and e.op == "decrease"
                   for a in e.fluent.args} | {str(e.atom) for e in op.effects if isinstance(e, Delete)}
        needed = _mentioned(op.precondition, positional_set)
        for node in sorted(set(needed) - set(hide)):  # sorted: one drawing whatever the hash seed
            kind, negated = needed[node]
            graph.add_node(node, kind=kind)
            graph.add_edge(node, name, role="needs not" if negated else "consumes" if node in lowered else "needs")
        for effect in op.effects:
            if isinstance(effect, NumericEffect) and effect.op in ("increase", "assign") or isinstance(effect, Add):
                given = _mentioned(effect.fluent if isinstance(effect, NumericEffect) else effect.atom, positional_set)
                for node in sorted(set(given) - set(hide)):
                    graph.add_node(node, kind=given[node][0])
                    graph.add_edge(name, node, role="gives")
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


def _changed(graph: nx.DiGraph, before: nx.DiGraph, previous: KnowledgeBase | None) -> tuple[set[str], list[str]]:
    """What ``graph`` has that ``before`` had not (nothing when there was no before), and the
    operators enabled before and disabled here."""
    was_enabled = {n for n, d in before.nodes(data=True) if d.get("enabled")}
    gone = [n for n, d in graph.nodes(data=True) if d["kind"] == "operator" and not d["enabled"] and n in was_enabled]
    if previous is None:
        return set(), gone
    edges = lambda g, n: (set(g.in_edges(n, data="role")), set(g.out_edges(n, data="role")))  # noqa: E731
    # new, enabled again (a version brought back), or the same name with another model
    new = {n for n, d in graph.nodes(data=True) if n not in before or (
        d["kind"] == "operator" and d["enabled"] and (n not in was_enabled or edges(graph, n) != edges(before, n)))}
    return new, gone


# the drawing's fills, one per role, shared by the nodes and the legend that names them
FILL = {"thing": "#d9d9d9", "state": "#d5c6e8", "operator": "#9fc5e8", "new thing": "#f4a259",
        "new operator": "#8fce8f", "gone": "#e06666"}


def draw_knowledge(kb: KnowledgeBase, path: Path, previous: KnowledgeBase | None = None, title: str = "",
                   hide: tuple[str, ...] | None = None) -> Path:
    """A PNG of ``kb``'s graph, top to bottom from the raw things: things as circles, entity
    states as diamonds, operators as squares. Against ``previous``, what it did not have is
    highlighted (new things and states orange, new operators green), operators enabled there
    and disabled here are red and dashed, operators disabled before are left out, and only
    what changed is drawn, with what it touches (the rest was drawn at the stage before, so a
    late stage stays legible at a page's width). ``hide``: see :func:`knowledge_graph` (None:
    agent.yaml's default for nothing)."""
    import matplotlib

    from kb_agent.agent.spec import DetectorMap  # here: the agent package is no light import

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    names = DetectorMap()
    hide = (names.nothing,) if hide is None else hide
    positional = (names.facing, names.selected)
    graph = knowledge_graph(kb, hide, positional)
    before = knowledge_graph(previous, hide, positional) if previous is not None else nx.DiGraph()
    new, gone = _changed(graph, before, previous)
    graph.remove_nodes_from([n for n, d in list(graph.nodes(data=True))
                             if d["kind"] == "operator" and not d["enabled"] and n not in gone])
    graph.remove_nodes_from([n for n in list(graph) if graph.degree(n) == 0])
    operators = sum(d["kind"] == "operator" for _, d in graph.nodes(data=True))
    changed = (new | set(gone)) & set(graph)
    if changed:  # what changed, and what it touches
        graph = graph.subgraph(changed | {m for n in changed for m in nx.all_neighbors(graph, n)}).copy()
    init = kb.task.init
    held = {a for ref, value in init.values.items() if value for a in ref.args} | {
        a if atom.predicate in positional else str(atom) for atom in init.atoms for a in atom.args}
    for node, layer in _layers(graph, held - set(hide)).items():
        graph.nodes[node]["layer"] = layer
    pos, layers = positions(graph)
    widest = max((len(nodes) for nodes in layers.values()), default=1)
    fig, ax = plt.subplots(figsize=(min(16.0, max(7.0, 2.4 * widest)), max(4.0, 0.72 * len(layers))))

    def colour(node: str, data: dict) -> str:
        if node in gone:
            return FILL["gone"]
        if data["kind"] == "operator":
            return FILL["new operator"] if node in new else FILL["operator"]
        return FILL["new thing"] if node in new else FILL[data["kind"]]

    nodes = list(graph.nodes(data=True))
    for kind, shape, size in (("thing", "o", 900), ("state", "D", 500), ("operator", "s", 420)):
        members = [(n, d) for n, d in nodes if d["kind"] == kind]
        nx.draw_networkx_nodes(graph, pos, ax=ax, nodelist=[n for n, _ in members], node_shape=shape,
                               node_color=[colour(n, d) for n, d in members], node_size=size,
                               edgecolors=["#990000" if n in gone else "#555555" for n, _ in members])
    styles = {"needs": ("#777777", "dotted"), "needs not": ("#8e44ad", "dotted"), "consumes": ("#444444", "solid"),
              "gives": ("#2a7a2a", "solid")}
    for role, (edge_colour, style) in styles.items():
        edges = [(u, v) for u, v, d in graph.edges(data=True) if d["role"] == role]
        edges_gone = [(u, v) for u, v in edges if u in gone or v in gone]
        nx.draw_networkx_edges(graph, pos, edgelist=[e for e in edges if e not in edges_gone], ax=ax,
                               edge_color=edge_colour, style=style, arrows=True, arrowsize=12, node_size=800)
        nx.draw_networkx_edges(graph, pos, edgelist=edges_gone, ax=ax, edge_color=FILL["gone"], style="dashed",
                               arrows=True, arrowsize=12, node_size=800)
    # a thing's name on it; an operator's and a state's beside it, over the edges on a white ground
    things = {n for n, d in nodes if d["kind"] == "thing"}
    nx.draw_networkx_labels(graph.subgraph(things), pos, ax=ax, font_size=8)
    for node in (n for n in graph if n not in things):
        ax.annotate(node, pos[node], xytext=(10, 0), textcoords="offset points", ha="left", va="center",
                    fontsize=8, bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.85, "pad": 0.6})
    shown = sum(d["kind"] == "operator" for _, d in graph.nodes(data=True))
    heading = title or "the KB's operators and what they need, consume and give"
    ax.set_title(heading + (f": what changed, with what it touches ({shown} of {operators} operators)"
                            if changed else ""), fontsize=10)
    ax.axis("off")
    marker = lambda shape, face: Line2D([], [], marker=shape, color="none", markerfacecolor=face,  # noqa: E731
                                        markeredgecolor="#555555", markersize=8)
    legend = [(marker("o", FILL["thing"]), "thing"), (marker("D", FILL["state"]), "entity state"),
              (marker("s", FILL["operator"]), "operator"), (marker("o", FILL["new thing"]), "new thing or state"),
              (marker("s", FILL["new operator"]), "new operator"), (marker("s", FILL["gone"]), "disabled by this stage")]
    legend += [(Line2D([], [], color=c, linestyle=style), role) for role, (c, style) in styles.items()]
    ax.legend([h for h, _ in legend], [label for _, label in legend], loc="upper center",
              bbox_to_anchor=(0.5, 0.0), ncol=5, fontsize=8, frameon=False)  # below: no node under it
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
