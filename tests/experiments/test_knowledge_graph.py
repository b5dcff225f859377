"""The KB as a graph (kb_agent.experiments.knowledge_graph) and `inspect --graph`."""

from __future__ import annotations

from kb_agent.cli import main
from kb_agent.experiments.knowledge_graph import _layers, draw_knowledge, knowledge_graph, positions
from kb_agent.pddl import read_dir
from kb_agent.pddl.writer import write
from tests.conftest import FIXTURES_DIR

FIRE = FIXTURES_DIR / "learned" / "fire"  # a KB the paper's curriculum wrote, the table on fire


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


def test_an_entity_state_is_a_node_of_its_own_with_what_needs_it_false():
    """A state (the table on fire) is no thing: it is a node (the table stays one too), given
    by the blast, ended by the extinguish, wanted false by the craft."""
    graph = knowledge_graph(read_dir(FIRE), hide=("air",))
    fire = "(on_fire crafting_table)"
    assert graph.nodes[fire]["kind"] == "state" and graph.nodes["crafting_table"]["kind"] == "thing"
    assert graph.edges["observed_blast_3", fire]["role"] == "gives"
    assert graph.edges[fire, "observed_extinguish_1"]["role"] == "consumes"
    assert graph.edges[fire, "observed_craft_pogo_stick_1"]["role"] == "needs not"


def test_a_later_stage_draws_what_changed_with_what_it_touches(tmp_path, monkeypatch):
    """Against the stage before, the drawing is of what changed and its neighbours, not the
    whole KB again (the fire stage's whole graph was 1,485 px wide, its labels unreadable
    at a page's width)."""
    import networkx as nx

    from kb_agent.experiments import knowledge_graph as module

    before, after = read_dir(FIXTURES_DIR / "learned" / "axe_to_break"), read_dir(FIRE)
    drawn = {}
    real = nx.multipartite_layout
    monkeypatch.setattr(nx, "multipartite_layout", lambda g, **kw: drawn.setdefault("nodes", set(g)) and real(g, **kw))
    module.draw_knowledge(after, tmp_path / "fire.png", before, "fire")
    whole = set(knowledge_graph(after, hide=("air",)))
    assert "(on_fire crafting_table)" in drawn["nodes"] and "observed_extinguish_1" in drawn["nodes"]
    assert drawn["nodes"] < whole and "craft_stick" not in drawn["nodes"]  # untouched by the novelty
    drawn.clear()
    module.draw_knowledge(after, tmp_path / "whole.png")  # no stage before: the whole KB
    enabled = knowledge_graph(after, hide=("air",))
    enabled.remove_nodes_from([n for n, d in list(enabled.nodes(data=True)) if d.get("enabled") is False])
    assert drawn["nodes"] == {n for n in enabled if enabled.degree(n)}  # less what was disabled before
