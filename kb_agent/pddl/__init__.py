"""PDDL in and out of the KnowledgeBase: a reader with positioned errors and a pure writer.

Pure Python; the UP bridge lives in :mod:`kb_agent.planning`.
"""

from kb_agent.pddl.reader import metric_functions, parse_domain, parse_problem, read
from kb_agent.pddl.sexpr import Source
from kb_agent.pddl.writer import format_domain, format_operator, format_problem, write


def read_dir(directory) -> "KnowledgeBase":  # noqa: F821
    """The KnowledgeBase of a domain folder holding ``domain.pddl`` and ``problem.pddl`` (or
    of a shipped domain, by name: ``read_dir("pogostick")``)."""
    from kb_agent.resources import domain_dir

    directory = domain_dir(directory)
    return read(directory / "domain.pddl", directory / "problem.pddl")


def round_trip(kb):
    """``read(write(kb))``: the KB parsed back from its own PDDL text."""
    return read(Source(format_domain(kb), "<written domain>"), Source(format_problem(kb), "<written problem>"))


__all__ = ["Source", "format_domain", "format_operator", "format_problem", "metric_functions", "parse_domain",
           "parse_problem", "read", "read_dir", "round_trip", "write"]
