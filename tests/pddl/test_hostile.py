"""Hostile PDDL (deep nesting, odd numbers and names, huge files) is bad input: one line naming
file, line, column and what is wrong, exit 2, never a traceback or an answer from the planner."""

from __future__ import annotations

import pytest

from kb_agent.cli import main
from kb_agent.commands import plan as plan_command
from kb_agent.errors import SourceError
from kb_agent.kb.reachability import contradiction
from kb_agent.pddl import Source, read, reader, round_trip
from kb_agent.pddl.scope import Scope
from kb_agent.pddl.sexpr import MAX_DEPTH, Token
from kb_agent.planning import Planner
from kb_agent.planning.result import PlanResult, PlanStatus, PlanStep

DOMAIN = ("(define (domain d) (:requirements :typing :numeric-fluents) (:types thing)\n"
          "  (:predicates (p) (q ?x - thing)) (:functions (f))\n{body})\n")
PROBLEM = "(define (problem pr) (:domain d) (:objects a - thing)\n  (:init {init})\n  (:goal {goal}))\n"


def write(tmp_path, body: str = "", init: str = "(p)", goal: str = "(p)", objects: str = "a - thing"):
    (tmp_path / "domain.pddl").write_text(DOMAIN.format(body=body))
    (tmp_path / "problem.pddl").write_text(PROBLEM.format(init=init, goal=goal).replace("a - thing", objects))
    return tmp_path / "domain.pddl", tmp_path / "problem.pddl"


def refused(tmp_path, **parts) -> SourceError:
    with pytest.raises(SourceError) as caught:
        read(*write(tmp_path, **parts))
    return caught.value


def nested(head: str, depth: int, inner: str = "(p)") -> str:
    return f"({head} " * depth + inner + ")" * depth


# --- 1. nesting, and a list where a name belongs -----------------------------------------


@pytest.mark.parametrize("head", ["and", "not"])
def test_a_goal_nested_ten_thousand_deep_is_one_error_line(tmp_path, capsys, head):
    write(tmp_path, goal=nested(head, 10_000))
    assert main(["plan", str(tmp_path)]) == 2
    # the goal starts at column 10 of line 3, inside (define and (:goal: its list at depth
    # MAX_DEPTH + 1 is refused
    column = 10 + (MAX_DEPTH - 2) * (len(head) + 2)
    assert capsys.readouterr().err == (f"kb-agent: {tmp_path / 'problem.pddl'}:3:{column}: "
                                       f"lists nested more than {MAX_DEPTH} deep\n")


def test_nesting_up_to_the_limit_reads_and_round_trips(tmp_path):
    depth = MAX_DEPTH - 3  # (define, (:goal and the atom itself are lists too
    kb = read(*write(tmp_path, goal=nested("and", depth)))
    assert round_trip(kb) == kb
    assert refused(tmp_path, goal=nested("and", depth + 1)).message == f"lists nested more than {MAX_DEPTH} deep"


def test_a_section_headed_by_a_list(tmp_path):
    err = refused(tmp_path, body="(())" * 10_000)
    assert (err.line, err.column) == (3, 2)
    assert err.message == "expected a domain section such as (:action ...), found a list where its keyword should be"
    write(tmp_path)
    (tmp_path / "problem.pddl").write_text(PROBLEM.format(init="(p)", goal="(p)").replace("(:init", "((x)"))
    with pytest.raises(SourceError, match=r"problem.pddl:2:4: expected a problem section .*found a list"):
        read(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def test_a_list_where_an_action_name_belongs(tmp_path):
    err = refused(tmp_path, body="  (:action (go) :parameters () :effect (p))")
    assert (err.line, err.column, err.message) == (3, 12, "expected an action name, found a list")


# --- 2. numbers ----------------------------------------------------------------------------


@pytest.mark.parametrize("value, message", [
    ("nan", "'nan' is not a PDDL number (a finite decimal such as 3 or -2.5)"),
    ("inf", "'inf' is not a PDDL number (a finite decimal such as 3 or -2.5)"),
    ("-Infinity", "'-Infinity' is not a PDDL number (a finite decimal such as 3 or -2.5)"),
    ("1_0", "'1_0' is not a PDDL number (a finite decimal such as 3 or -2.5)"),
    ("1e309", "number 1e309 is out of range (not finite as a 64-bit float)"),
    ("9" * 400, f"number {'9' * 400} is out of range (not finite as a 64-bit float)"),
])
def test_an_initial_value_that_is_not_a_finite_decimal(tmp_path, value, message):
    err = refused(tmp_path, init=f"(p) (= (f) {value})")
    assert (err.file, err.line, err.column, err.message) == (str(tmp_path / "problem.pddl"), 2, 21, message)


def test_check_refuses_them_before_planning(tmp_path, capsys):
    write(tmp_path, init="(p) (= (f) nan)")
    assert main(["check", str(tmp_path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "problem.pddl:2:21: 'nan' is not a PDDL number" in err


def test_an_effect_constant_that_overflows(tmp_path):
    err = refused(tmp_path, body="  (:action go :parameters () :effect (increase (f) 1e309))")
    assert (err.line, err.column, err.message) == (3, 52, "number 1e309 is out of range (not finite as a 64-bit float)")


def test_decimals_and_exponents_still_read(tmp_path):
    kb = read(*write(tmp_path, init="(p) (= (f) -2.5)", goal="(and (>= (f) 1e-3) (< (f) 10))"))
    assert list(kb.task.init.values.values()) == [-2.5]


# --- 3. names ------------------------------------------------------------------------------


@pytest.mark.parametrize("name, shown, bad", [
    ("a\u00e9", r"a\xe9", r"\xe9"),
    ("a\u200bb", r"a\u200bb", r"\u200b"),  # a zero-width space
    ("a\u00a0b", r"a\xa0b", r"\xa0"),  # a no-break space is not a separator
])
def test_a_name_with_a_character_outside_ascii(tmp_path, capsys, name, shown, bad):
    write(tmp_path, objects=f"{name} - thing", goal=f"(q {name})")
    assert main(["plan", str(tmp_path)]) == 2
    assert capsys.readouterr().err == (f"kb-agent: {tmp_path / 'problem.pddl'}:1:44: '{shown}' holds '{bad}', "
                                       "which PDDL cannot hold outside a comment (names are ASCII: a letter, "
                                       "then letters, digits, '-' and '_')\n")


def test_characters_outside_ascii_in_comments_are_fine(tmp_path):
    (tmp_path / "domain.pddl").write_text("; caf\u00e9 \u200b\n" + DOMAIN.format(body=""))
    (tmp_path / "problem.pddl").write_text(PROBLEM.format(init="(p)", goal="(p)"))
    assert read(tmp_path / "domain.pddl", tmp_path / "problem.pddl").domain == "d"


@pytest.mark.parametrize("parts, line, column, message", [
    ({"objects": "1a - thing"}, 1, 44, "object '1a' is not a PDDL name"),
    ({"objects": "a.b - thing"}, 1, 44, "object 'a.b' is not a PDDL name"),
    ({"body": "  (:action go! :parameters () :effect (p))"}, 3, 12, "action 'go!' is not a PDDL name"),
    ({"body": "  (:action go :parameters (?x.y) :effect (p))"}, 3, 28, "parameter '?x.y' is not a PDDL name"),
])
def test_a_defined_name_must_follow_the_grammar(tmp_path, parts, line, column, message):
    err = refused(tmp_path, **parts)
    assert (err.line, err.column) == (line, column) and err.message.startswith(message), str(err)


# --- 4. size -------------------------------------------------------------------------------


class CountedScans(dict):
    """A KB table that counts how often it is scanned whole."""

    scans = 0

    def __iter__(self):
        CountedScans.scans += 1
        return super().__iter__()

    def keys(self):
        CountedScans.scans += 1
        return super().keys()

    def items(self):
        CountedScans.scans += 1
        return super().items()

    def values(self):
        CountedScans.scans += 1
        return super().values()


def test_reading_names_does_not_scan_the_kb_per_name(tmp_path, monkeypatch):
    """Each object defined and each name referred to is one dict lookup: the tables are
    scanned a few times whatever their size (once per name made 20k constants take 39 s)."""
    n = 2_000
    domain, problem = write(tmp_path, objects=" ".join(f"o{i}" for i in range(n)) + " - thing",
                            init=" ".join(f"(q o{i})" for i in range(n)), goal="(q o1)")
    kb = reader.parse_domain(Source(domain.read_text(), str(domain)))
    for table in ("entities", "types", "predicates", "fluents"):
        setattr(kb, table, CountedScans(getattr(kb, table)))
    monkeypatch.setattr(CountedScans, "scans", 0)
    reader.parse_problem(Source(problem.read_text(), str(problem)), kb)
    assert len(kb.entities) == n and len(kb.task.init.atoms) == n
    assert CountedScans.scans < 20


def test_a_scope_sees_what_was_defined_through_it(tmp_path):
    kb = read(*write(tmp_path))
    scope = Scope(Source(""), kb)
    inner = scope.with_variables({}, {})
    assert inner.entity_name("A") == "a" and inner.type_name("THING") == "thing"
    assert inner.symbol(Token("Q", 1, 1)) == ("predicate", "q")


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(reader, "MAX_BYTES", 2**20)
    write(tmp_path, body="  (:constants " + " ".join(f"c{i}" for i in range(200_000)) + ")")
    assert main(["plan", str(tmp_path)]) == 2
    assert capsys.readouterr().err == (f"kb-agent: {tmp_path / 'domain.pddl'}: the file is 1.4 MB; "
                                       "PDDL files of up to 1 MB are read\n")


# --- 6. what `plan` prints where -------------------------------------------------------------


class Solved:
    """A planner that answers without an engine: the plan (go) (q a)."""

    engine_runs, seconds = 1, 0.5

    def __init__(self, engine, timeout, deadline=None):
        pass

    def solve(self, kb):
        return PlanResult(PlanStatus.SOLVED, (PlanStep("go"), PlanStep("go", ("a",))), "stub", 0.5)


class TimedOut(Solved):
    engine_runs, seconds = 3, 15.2

    def solve(self, kb):
        return PlanResult(PlanStatus.TIMEOUT, (), "stub", 5.0, "no plan within the 5 s timeout")


def test_plan_prints_the_plan_in_ipc_format_on_stdout_and_the_outcome_on_stderr(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(plan_command, "Planner", Solved)
    write(tmp_path)
    assert main(["plan", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    assert out == "(go)\n(go a)\n; cost = 2 (unit cost)\n"
    assert err == "plan length 2, planning time 0.50 s, engine stub\n"


def test_plan_out_writes_the_plan_file(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(plan_command, "Planner", Solved)
    write(tmp_path)
    assert main(["plan", str(tmp_path), "--out", str(tmp_path / "plan.txt")]) == 0
    assert (tmp_path / "plan.txt").read_text() == "(go)\n(go a)\n; cost = 2 (unit cost)\n"
    assert capsys.readouterr().out == ""


def test_no_plan_is_said_on_stderr_and_nothing_is_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(plan_command, "Planner", TimedOut)
    write(tmp_path)
    assert main(["plan", str(tmp_path), "--out", str(tmp_path / "plan.txt")]) == 3
    out, err = capsys.readouterr()
    assert out == "" and err == "timeout: no plan within the 5 s timeout (3 searches, 15.20 s in all)\n"
    assert not (tmp_path / "plan.txt").exists()


class ClosedPipe:
    """A stdout whose reader has gone (``plan ... | head -0``)."""

    def __init__(self, path):
        self.file = open(path, "w")

    def write(self, text):
        raise BrokenPipeError(32, "Broken pipe")

    flush = write

    def fileno(self):
        return self.file.fileno()


def test_a_closed_stdout_ends_plan_quietly(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(plan_command, "Planner", Solved)
    write(tmp_path)
    pipe = ClosedPipe(tmp_path / "stdout")
    monkeypatch.setattr("sys.stdout", pipe)
    status = main(["plan", str(tmp_path)])
    monkeypatch.undo()
    pipe.file.close()
    assert status == 0  # as the Python docs recommend for a reader gone: quiet, not an error
    assert capsys.readouterr().err == ""


# --- 7. a goal that contradicts itself ---------------------------------------------------------


class NoEngine:
    """A planner backend that fails the test if the engine is asked."""

    name = "none"

    def solve(self, *args):
        raise AssertionError("the engine was asked")


@pytest.mark.parametrize("goal, reason", [
    ("(and (p) (not (p)))", "contradictory goal: (p) and (not (p))"),
    ("(and (q a) (and (p) (not (q a))))", "contradictory goal: (q a) and (not (q a))"),
    ("(or)", "contradictory goal: (or) holds in no state"),
    ("(and (p) (> 1 2))", "contradictory goal: (> 1 2) is false"),
])
def test_a_contradictory_goal_is_unsolvable_without_the_engine(tmp_path, goal, reason):
    """UP simplifies such a goal to false and its writer then fails: it was an 'error' (exit 6)."""
    kb = read(*write(tmp_path, body="  (:action go :parameters () :effect (p))", goal=goal))
    result = Planner(timeout=5, backend=NoEngine()).solve(kb)
    assert (result.status, result.message) == (PlanStatus.UNSOLVABLE, reason)


def test_a_goal_that_can_hold_is_not_called_contradictory(tmp_path):
    kb = read(*write(tmp_path, goal="(and (p) (not (q a)) (or (p)) (< 1 2))"))
    assert contradiction(kb.task.goal) is None
