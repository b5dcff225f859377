"""IPC-style PDDL read as unified-planning's reader and ENHSP read it: glued type markers,
requirement flags checked where they are written, metrics UP refuses read as written."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest

from kb_agent.errors import SourceError
from kb_agent.kb import Arith, Compare, FluentRef, Metric, Num, Quantified
from kb_agent.kb.requirements import KNOWN_REQUIREMENTS
from kb_agent.pddl import Source, format_domain, format_problem, metric_functions, read, read_dir, round_trip
from tests.conftest import FIXTURES_DIR

IPC = FIXTURES_DIR / "pddl_ipc_style"
GLUED = IPC / "glued_types"


def up_problem(domain: Path, problem: Path):
    """The problem as UP's own PDDLReader reads it."""
    from unified_planning.io import PDDLReader

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return PDDLReader().parse_problem(str(domain), str(problem))


def up_signature(problem) -> dict:
    """Type parents, object types, and the typed parameters of fluents and actions, in UP's view."""
    return {
        "types": {t.name: t.father.name if t.father else "object" for t in problem.user_types},
        "objects": {o.name: o.type.name for o in problem.all_objects},
        "fluents": {f.name: [p.type.name for p in f.signature] for f in problem.fluents},
        "actions": {a.name: [(p.name, p.type.name) for p in a.parameters] for a in problem.actions},
    }


def kb_signature(kb) -> dict:
    """The same, in the KB's view."""
    symbols = {**kb.predicates, **kb.fluents}
    return {
        "types": {t.name: t.parent for t in kb.types.values()},
        "objects": {e.name: e.type for e in kb.entities.values()},
        "fluents": {s.name: [t for _, t in s.params] for s in symbols.values()},
        "actions": {op.name: [(v.lstrip("?"), t) for v, t in op.params] for op in kb.operators.values()},
    }


# --- glued type markers ----------------------------------------------------------


GLUED_EXPECTED = {
    "glued_types": ({"place": "object", "locatable": "object", "level": "object", "depot": "place",
                     "market": "place", "truck": "locatable", "goods": "locatable"},
                    {"home": "depot", "market1": "market", "market2": "market", "truck1": "truck", "bread": "goods"}),
    "glued_hierarchy": ({"depot": "place", "market": "place", "truck": "locatable", "goods": "locatable",
                         "place": "object", "locatable": "object"},
                        {"home": "depot", "shop": "market", "van": "truck"}),
}


@pytest.mark.parametrize("folder", GLUED_EXPECTED)
def test_glued_markers_are_read_as_ups_reader_reads_them(folder):
    kb = read_dir(IPC / folder)
    ours = kb_signature(kb)
    assert ours == up_signature(up_problem(IPC / folder / "domain.pddl", IPC / folder / "problem.pddl"))
    assert (ours["types"], ours["objects"]) == GLUED_EXPECTED[folder]


def test_glued_marker_in_a_quantifier_types_its_variable():
    forall = read_dir(GLUED).operators["unload"].precondition.parts[-1]
    assert isinstance(forall, Quantified)
    assert forall.params == (("?m", "market"),)


def test_negative_numbers_subtraction_and_hyphenated_names_stay_what_they_are():
    kb = read_dir(GLUED)
    assert set(kb.fluents) == {"on-sale", "loaded", "fuel-left"}
    assert kb.task.init.values[FluentRef("on-sale", ("bread", "market2"))] == -1
    assert kb.operators["drive"].precondition.parts[-1] == Compare(">=", FluentRef("fuel-left", ("?t",)), Num(-1.5))
    difference = kb.operators["buy"].precondition.parts[-1].left
    assert difference == Arith("-", (FluentRef("on-sale", ("?g", "?m")), FluentRef("loaded", ("?g",))))


@pytest.mark.parametrize("folder", GLUED_EXPECTED)
def test_glued_markers_are_written_spaced_and_up_reads_the_same_hierarchy_back(folder, tmp_path):
    kb = read_dir(IPC / folder)
    assert round_trip(kb) == kb
    domain, problem = format_domain(kb), format_problem(kb)
    assert not re.search(r"\s-[a-z]", domain.split("(:action")[0] + problem)
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    assert up_signature(up_problem(tmp_path / "domain.pddl", tmp_path / "problem.pddl")) == kb_signature(kb)


def test_an_undefined_glued_type_is_named_at_its_own_column():
    text = "(define (domain d)\n  (:requirements :typing)\n  (:types thing)\n  (:predicates (p ?x -gadget)))\n"
    with pytest.raises(SourceError) as caught:
        read(Source(text, "d.pddl"))
    assert (caught.value.line, caught.value.column) == (4, 23)
    assert "undefined type 'gadget'" in str(caught.value)


# --- requirement flags -------------------------------------------------------------


def test_an_unknown_requirement_is_refused_where_it_is_written_with_the_close_flag():
    domain = IPC / "unknown_requirement" / "domain.pddl"
    with pytest.raises(SourceError) as caught:
        read(domain, IPC / "unknown_requirement" / "problem.pddl")
    assert str(caught.value) == (f"{domain}:4:18: unknown requirement flag ':numeric-fluentz'; "
                                 "did you mean ':numeric-fluents'?")


def test_an_unknown_requirement_with_no_close_flag_gets_no_suggestion():
    text = "(define (domain d)\n  (:requirements :strips :frobnicate)\n  (:predicates (p)))\n"
    with pytest.raises(SourceError) as caught:
        read(Source(text, "d.pddl"))
    assert str(caught.value) == "d.pddl:2:26: unknown requirement flag ':frobnicate'"


def test_an_unknown_requirement_in_the_problem_is_refused_too():
    domain = Source("(define (domain d) (:requirements :strips) (:predicates (p)))", "d.pddl")
    problem = Source("(define (problem q) (:domain d)\n (:requirements :adll) (:init) (:goal (p)))", "q.pddl")
    with pytest.raises(SourceError) as caught:
        read(domain, problem)
    assert str(caught.value) == "q.pddl:2:17: unknown requirement flag ':adll'; did you mean ':adl'?"


def test_every_flag_ups_reader_accepts_is_known():
    import unified_planning.io.pddl_reader as up_reader

    source = Path(up_reader.__file__).read_text()
    listed = re.search(r'":requirements"\s*\+\s*OneOrMore\(\s*one_of\(\s*"([^"]+)"', source)
    assert listed, "UP's grammar no longer lists its flags where this test looks"
    assert set(listed.group(1).split()) <= KNOWN_REQUIREMENTS


# --- metrics UP refuses ------------------------------------------------------------


@pytest.mark.parametrize("folder, metric, functions", [
    ("total_time_metric", Metric("minimize", "(total-time)"), {"total-time"}),
    ("undeclared_metric", Metric("minimize", "(+ (total-cost) (value c1))"), {"total-cost", "value"}),
])
def test_a_metric_over_an_undeclared_function_is_read_as_written(folder, metric, functions):
    kb = read_dir(IPC / folder)
    assert kb.task.metric == metric
    assert metric_functions(kb.task.metric) == functions
    assert round_trip(kb) == kb


def test_ups_reader_refuses_the_undeclared_metric():
    with pytest.raises(SyntaxError, match="total-cost"):
        up_problem(IPC / "undeclared_metric" / "domain.pddl", IPC / "undeclared_metric" / "problem.pddl")


def test_a_metric_over_declared_functions_is_still_checked():
    folder = IPC / "undeclared_metric"
    text = (folder / "problem.pddl").read_text().replace("(+ (total-cost) (value c1))", "(value c9)")
    with pytest.raises(SourceError, match=r"q.pddl:7:\d+: undefined object 'c9'"):
        read(folder / "domain.pddl", Source(text, "q.pddl"))
