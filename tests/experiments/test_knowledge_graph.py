"""The KB as a graph (kb_agent.experiments.knowledge_graph) and `inspect --graph`."""

from __future__ import annotations

from kb_agent.cli import main
from kb_agent.experiments.knowledge_graph import draw_knowledge, knowledge_graph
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
