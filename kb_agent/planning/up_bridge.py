"""The one place that calls unified-planning: PDDL text in, an engine's answer out."""

from __future__ import annotations

import io
import tempfile
import warnings
from pathlib import Path

from kb_agent.planning.result import PlanStatus

_UNSOLVABLE = ("UNSOLVABLE_PROVEN", "UNSOLVABLE_INCOMPLETELY")


def _quiet_environment():
    from unified_planning.shortcuts import get_environment

    env = get_environment()
    env.credits_stream = None  # engines print credits on every call otherwise
    env.error_used_name = False
    return env


def solve(domain: str, problem: str, engine: str, timeout: float) -> tuple[PlanStatus, list, str]:
    """(status, [(action name, (arg, ...)), ...], message) for PDDL text."""
    import unified_planning.exceptions as up_errors
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner

    env = _quiet_environment()
    tmp, domain_path, problem_path = write_temp(domain, problem)
    with tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # UP warns about reused names; the outcome says it all
        try:
            up_problem = PDDLReader(env).parse_problem(str(domain_path), str(problem_path))
        except Exception as err:  # UP's reader raises many kinds; all mean "UP cannot read this"
            return PlanStatus.UNSUPPORTED, [], f"unified-planning cannot read the PDDL: {err}"
        try:
            with OneshotPlanner(name=engine, problem_kind=up_problem.kind) as planner:
                result = planner.solve(up_problem, timeout=timeout, output_stream=io.StringIO())
        except up_errors.UPNoRequestedEngineAvailableException as err:
            return PlanStatus.UNAVAILABLE, [], f"planner engine {engine!r} is not available: {err}"
        except (up_errors.UPUnsupportedProblemTypeError, up_errors.UPProblemDefinitionError) as err:
            return PlanStatus.UNSUPPORTED, [], f"engine {engine!r} cannot handle this problem: {err}"
        except FileNotFoundError as err:  # java itself missing at call time
            return PlanStatus.UNAVAILABLE, [], f"planner could not start: {err}"
    return _outcome(result, engine, timeout)


def _outcome(result, engine: str, timeout: float) -> tuple[PlanStatus, list, str]:
    status = result.status.name
    if result.plan is not None and status.startswith("SOLVED"):
        steps = [(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in result.plan.actions]
        return PlanStatus.SOLVED, steps, ""
    if status in _UNSOLVABLE:
        return PlanStatus.UNSOLVABLE, [], "the planner found no plan: the goal cannot be reached"
    if status == "TIMEOUT":
        return PlanStatus.TIMEOUT, [], f"no plan within the {timeout:g} s timeout"
    logs = " ".join(str(log.message) for log in (result.log_messages or []))[-500:]
    return PlanStatus.ERROR, [], f"{engine} ended with {status}: {logs}".strip()


def write_temp(domain: str, problem: str) -> tuple[tempfile.TemporaryDirectory, Path, Path]:
    tmp = tempfile.TemporaryDirectory(prefix="kb-agent-")
    d, p = Path(tmp.name) / "domain.pddl", Path(tmp.name) / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return tmp, d, p
