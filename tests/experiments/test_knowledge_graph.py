"""The KB as a graph (kb_agent.experiments.knowledge_graph) and `inspect --graph`."""

from __future__ import annotations

from kb_agent.cli import main
from kb_agent.experiments.knowledge_graph import _layers, draw_knowledge, knowledge_graph, positions
from kb_agent.pddl import read_dir
from kb_agent.pddl.writer import write


def test_the_graph_says_what_each_operator_needs_consumes_and_gives():
    graph = knowledge_graph(read_dir("pogostick"), hide=("air",))
    assert graph.edges["tree_log", "craft_plank"]["role"] == "consumes"
    assert graph.edges["craft_plank", "plank"]["role"] == "gives"
    assert graph.edges["crafting_table", "craft_pogo_stick"]["role"] == "needs"
    assert "approach" not in graph and "air" not in graph  # parameters name no thing; nothing is hidden


def test_inspect_draws_each_stage_with_what_it_disabled(tmp_path):
    before = read_dir("pogostick")
    after = before.snapshot()
    after.disable_operator("craft_plank", "test")
    write(before, tmp_path / "run" / "knowledge" / "00_initial")
    write(after, tmp_path / "run" / "knowledge" / "01_change")
    assert main(["inspect", str(tmp_path / "run"), "--graph"]) == 0
    for stage in ("00_initial", "01_change"):
        png = tmp_path / "run" / "knowledge" / stage / "graph.png"
        assert png.read_bytes()[:4] == b"\x89PNG"
    drawn = draw_knowledge(after, tmp_path / "one.png", before)
    assert drawn.stat().st_size > 10_000


def test_the_recipe_is_drawn_in_order_top_to_bottom():
    """An operator's layer is after everything it needs (the pogo stick's craft after the
    planks and sticks it consumes, not beside the table), a layer a row from the top, each
    row in the graph's order where nothing else decides (a layer given to networkx by name
    is a set, whose order moved with the hash seed)."""
    graph = knowledge_graph(read_dir("pogostick"), hide=("air",))
    layer = _layers(graph, {"tree", "crafting_table"})
    assert layer["tree"] < layer["break"] < layer["tree_log"] < layer["craft_plank"] < layer["plank"]
    assert layer["stick"] < layer["craft_pogo_stick"] < layer["pogo_stick"]
    assert all(layer[u] < layer[v] for u, v in graph.edges if not (graph.has_edge(v, u)))
    for node, k in layer.items():
        graph.nodes[node]["layer"] = k
    pos, rows = positions(graph)
    assert all(pos[n][1] > pos[m][1] for n in graph for m in graph if layer[n] < layer[m])  # top to bottom
    assert [n for row in rows.values() for n in row if n in ("tree", "crafting_table")] == ["tree", "crafting_table"]
