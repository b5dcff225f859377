"""Plan with a real planner: the KB as PDDL through unified-planning, ENHSP by default.

This package is the only place that imports unified_planning. Every call has a wall-clock
timeout (UP's reading and grounding, the JVM and the search all count: see ``backends``),
returns a typed :class:`PlanResult` instead of raising for planner outcomes, and goes
through a plan cache keyed by the PDDL text, so asking twice asks the engine once. Before
the engine, the KB's relaxed reachability answers "unsolvable" where it proves it
(:mod:`kb_agent.kb.reachability`): a goal no operator can reach costs no search. With
$KB_AGENT_RECORD_PROBLEMS set, the texts the engine is asked about are kept as files
(:mod:`kb_agent.planning.recording`).
"""

from __future__ import annotations

import hashlib
import time
from collections import Counter
from contextlib import contextmanager
from dataclasses import replace
from typing import Callable, Iterator

from kb_agent.kb import KnowledgeBase, State
from kb_agent.kb.reachability import refutation
from kb_agent.pddl import format_domain, format_problem, metric_functions
from kb_agent.planning.backends import PlanningBackend, backend_for
from kb_agent.planning.cache import DomainTexts, PlanCache, uncommented
from kb_agent.planning.engines import java_problem, profile
from kb_agent.planning.projection import held_static
from kb_agent.planning.recording import ProblemRecorder
from kb_agent.planning.result import PlanResult, PlanStatus, PlanStep

TIMED_SECTIONS = (":durative-action", ":process", ":event")  # where (total-time) means something


class Planner:
    """A one-shot planner over a KnowledgeBase.

    ``timeout`` is a wall-clock limit per engine call. A call that times out is made again
    with the engine's next search (its profile's ``searches``: a plateau that traps one rarely
    traps all). With ``patience`` above the timeout, when every search timed out, the first
    is run again with twice the limit, until it answers or the limit reaches ``patience``:
    what the agent learns then does not depend on how busy the machine was (a problem the
    engine solves in 2 s is solved, on a loaded machine too), and only a problem hard at
    ``patience`` seconds is reported as a timeout. Before that, the KB is planned once more
    with the counts that only gate actions held static (``projection``), and that plan is the
    answer if the full model confirms it; the projection is planned first from then on for
    the same domain. Not for an optimal engine: its plan of the projection need not be optimal.

    ``engine`` is any one-shot planner UP has; ``backend`` how it is run (None: the warm JVM
    where the engine's profile allows it, see :mod:`kb_agent.planning.backends`). Calls are
    counted by ``purpose`` (what the caller planned for: :meth:`purpose`). With
    $KB_AGENT_RECORD_PROBLEMS naming a directory, each distinct domain and problem text the
    engine is asked about (neither a cached answer nor a refutation) is written there once
    (:mod:`kb_agent.planning.recording`).

    >>> planner = Planner(engine="enhsp", timeout=10)  # doctest: +SKIP
    >>> result = planner.solve(kb)                      # doctest: +SKIP
    """

    def __init__(self, engine: str = "enhsp", timeout: float = 10.0, cache: PlanCache | None = None,
                 patience: float | None = None, retry_timeouts: bool = True,
                 backend: PlanningBackend | str | None = None, deadline: float | None = None):
        if timeout <= 0:
            raise ValueError("the planner timeout must be positive")
        self.engine, self.timeout = engine, float(timeout)
        self.profile = profile(engine)
        self.backend = backend if hasattr(backend, "solve") else backend_for(engine, backend)
        self.patience = max(self.timeout, float(patience or 0.0))
        self.deadline = deadline  # a time.perf_counter() no engine call runs past (None: none)
        self.cache = cache if cache is not None else PlanCache()
        self._domains = DomainTexts()
        self.calls = 0  # plans asked for (cached answers included)
        self.engine_runs = self.timeouts = 0  # calls to the engine; of them, calls that timed out
        self.refuted = 0  # plans asked for that the relaxation proved unsolvable, no engine asked
        self.seconds = 0.0  # wall time spent in engine calls
        self.asked: Counter[str] = Counter()  # plans asked for, by purpose
        self.searched: Counter[str] = Counter()  # of them, those the engine was asked for
        self._purpose = "plan"
        self._java_checked: str | None | bool = False
        # False: a problem that timed out times out again without a run (a probe's hundred
        # episodes must not each wait out a problem no plan comes for); kept apart from the
        # cache, which holds answers only
        self.retry_timeouts = retry_timeouts
        self._timed_out: set[str] = set()
        self._hurried = False  # inside hurried(): the patience cut short
        self._timed_out_hurried: set[str] = set()  # problems that timed out in this hurried stretch
        self._projecting: set[str] = set()  # domains whose projection answered where they timed out
        self.recorder = ProblemRecorder.from_environment()

    @property
    def current_purpose(self) -> str:
        """What the calls made now are counted as made for."""
        return self._purpose

    @contextmanager
    def purpose(self, name: str) -> Iterator[None]:
        """Count the calls made inside as made for ``name`` (plan, replan, recovery, evaluation ...)."""
        before, self._purpose = self._purpose, name
        try:
            yield
        finally:
            self._purpose = before

    @contextmanager
    def hurried(self) -> Iterator[None]:
        """Inside, the patience is at most twice the timeout, and a problem that timed out
        there times out again without a run. For a caller to whom "no plan yet" is an answer:
        at an impasse the experiments go on, and what they teach changes the problem (what
        timed out is forgotten when the next hurried stretch begins). A problem the engine
        solves within the timeout on a quiet machine is still solved on one twice as slow
        (what is learned does not depend on the load, to that factor); one harder is not
        waited for up to the patience. Outside, such a problem is searched again with the
        whole patience."""
        before, self._hurried = self._hurried, True
        if not before:  # one stretch's "not yet" (an impasse's), forgotten at the next
            self._timed_out_hurried.clear()
        try:
            yield
        finally:
            self._hurried = before

    def solve(self, kb: KnowledgeBase, init: State | None = None) -> PlanResult:
        """A plan for the KB's task, from ``init`` when given (the KB is not changed). A metric
        UP cannot take is left out of the problem text, and the result warns that it was."""
        warning = metric_warning(kb)
        start = kb.task.init if init is None else init
        domain, problem = self._domains.text(kb), format_problem(kb, init, metric=warning is None)
        # an optimal engine's answer on the projection need not be optimal on the model
        projecting = not self.profile.optimal
        alternative = (lambda: self._projected(kb, problem, start)) if projecting else None
        result = self.solve_text(domain, problem, kb, alternative, refute=lambda: refutation(kb, start),
                                 finish=lambda found: replace(found, plan=shortened(kb, start, found.plan)))
        return result if warning is None else replace(result, warnings=(warning, *result.warnings))

    def _projected(self, kb: KnowledgeBase, problem: str, start: State) -> PlanResult | None:
        """A plan of the KB with the counts that only gate actions held static (see
        ``projection``) when the full model confirms it, else None; one search, within the
        timeout."""
        projection = held_static(kb)
        if projection is None:
            return None
        projected, static = projection
        status, steps, _ = self._engine(format_domain(projected), problem, self.timeout, self.profile.searches[0])
        plan = tuple(PlanStep(*_kb_names(kb, name, args)) for name, args in steps)
        if status is not PlanStatus.SOLVED or not kb.validate_plan([(s.operator, s.args) for s in plan], start):
            return None
        note = f"planned with {', '.join(sorted(static))} held static, the full model confirming the plan"
        return PlanResult(status, plan, self.engine, warnings=(note,))

    def solve_text(self, domain: str, problem: str, kb: KnowledgeBase,
                   alternative: Callable[[], PlanResult | None] | None = None,
                   refute: Callable[[], str | None] | None = None,
                   finish: Callable[[PlanResult], PlanResult] | None = None) -> PlanResult:
        """Plan for PDDL text whose names are ``kb``'s (used to map the plan back).

        ``refute``, asked before the engine, says why no plan exists where it can prove it
        (the answer is then UNSOLVABLE with that reason). ``alternative`` is asked when the
        engine timed out at the patience, and first of all for a domain where it answered so
        before; its plan, when it gives one, is the answer. ``finish`` turns a new plan into
        the answer kept and given (the text decides it, so a cached answer is given as kept)."""
        self.calls += 1
        self.asked[self._purpose] += 1
        # other searches or another backend may answer otherwise: each has its own entries
        engine = " | ".join((self.engine, self.backend.name, *self.profile.searches))
        key = hashlib.sha256("\0".join((engine, uncommented(domain), uncommented(problem))).encode()).hexdigest()
        cached = self.cache.get(key)
        if cached is not None:
            return replace(cached, seconds=0.0, cached=True)
        if key in self._timed_out or (self._hurried and key in self._timed_out_hurried):
            return PlanResult(PlanStatus.TIMEOUT, (), self.engine, 0.0, "timed out before on this problem", cached=True)
        reason = refute() if refute is not None else None
        if reason is not None:
            self.refuted += 1
            result = PlanResult(PlanStatus.UNSOLVABLE, (), self.engine, 0.0, reason)
        else:
            self.searched[self._purpose] += 1
            result = self._run(domain, problem, kb, alternative)
            if result.solved and finish is not None:
                result = finish(result)
        if result.status is PlanStatus.TIMEOUT and self._hurried:
            self._timed_out_hurried.add(key)
        elif result.status is PlanStatus.TIMEOUT and not self.retry_timeouts:
            self._timed_out.add(key)
        if result.status in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
            self.cache.put(key, result)
        return result

    def _run(self, domain: str, problem: str, kb: KnowledgeBase,
             alternative: Callable[[], PlanResult | None] | None = None) -> PlanResult:
        """Ask the engine (after the one Java check), within ``self.timeout`` s of wall clock."""
        if self.profile.needs_java:
            if self._java_checked is False:
                self._java_checked = java_problem()
            if self._java_checked:
                return PlanResult(PlanStatus.UNAVAILABLE, engine=self.engine, message=self._java_checked)
        start = time.perf_counter()
        result = self._search(domain, problem, kb, alternative)
        seconds = time.perf_counter() - start
        self.seconds += seconds
        return replace(result, seconds=seconds)

    def _engine(self, domain: str, problem: str, limit: float, search: str):
        """One engine run by the backend, counted; within what is left before ``deadline``
        (none once it has passed), a timeout then told as the whole limit's."""
        left = None if self.deadline is None else self.deadline - time.perf_counter()
        cut = left is not None and left < limit
        if cut:
            limit = left
            if limit <= 0:
                self.timeouts += 1
                return PlanStatus.TIMEOUT, [], self._past_deadline()
        self.engine_runs += 1
        if self.recorder is not None:
            self.recorder.record(domain, problem)
        answer = self.backend.solve(domain, problem, self.engine, limit, search)
        self.timeouts += answer[0] is PlanStatus.TIMEOUT
        if answer[0] is PlanStatus.TIMEOUT and cut and time.perf_counter() >= self.deadline:
            return PlanStatus.TIMEOUT, [], self._past_deadline()  # the command's limit, not the search's, ran out
        return answer

    def _past_deadline(self) -> str:
        spent = time.perf_counter() - (self.deadline - self.timeout)
        return f"no plan within the {self.timeout:g} s timeout (stopped after {spent:.2f} s)"

    def _search(self, domain: str, problem: str, kb: KnowledgeBase,
                alternative: Callable[[], PlanResult | None] | None) -> PlanResult:
        """The portfolio, then the patience, then ``alternative`` (first of all where it
        answered for this domain before; it is asked once either way)."""
        domain_key = hashlib.sha256(uncommented(domain).encode()).hexdigest()
        asked = alternative is not None and domain_key in self._projecting
        found = alternative() if asked else None
        if found is not None:
            return found
        limit, portfolio = self.timeout, self.profile.searches
        for search in portfolio:  # each search once within the timeout
            status, steps, message = self._engine(domain, problem, limit, search)
            if status is not PlanStatus.TIMEOUT:
                break
        patience = min(self.patience, 2 * self.timeout) if self._hurried else self.patience
        while status is PlanStatus.TIMEOUT and limit < patience:  # then the first, with more time
            limit = min(2 * limit, patience)
            status, steps, message = self._engine(domain, problem, limit, portfolio[0])
        if status is PlanStatus.TIMEOUT and alternative is not None and not asked:
            found = alternative()
            if found is not None:
                self._projecting.add(domain_key)
                return found
        plan = tuple(PlanStep(*_kb_names(kb, name, args)) for name, args in steps)
        return PlanResult(status, plan, self.engine, 0.0, message)


def metric_warning(kb: KnowledgeBase) -> str | None:
    """Why the task's metric is dropped from the problem UP is given, or None to keep it.

    Real IPC problems carry metrics UP will not take: ``(total-time)`` without durative
    actions, processes or events (UP reads it as makespan, which ENHSP does not support),
    and a metric over a function the domain never declares (UP's reader refuses it).
    ENHSP plans such problems without them; so do we, saying so.
    """
    metric = kb.task.metric
    if metric is None:
        return None
    names = metric_functions(metric)
    declared = {f.lower() for f in kb.fluents}
    undeclared = sorted(n for n in names if n.lower() not in declared and n.lower() != "total-time")
    dropped = f"metric '{metric.direction} {metric.expression}' dropped, planning without it"
    if undeclared:
        return f"{dropped}: the domain declares no function {', '.join(undeclared)}"
    timed = any(s.keyword in TIMED_SECTIONS for s in kb.raw_sections)
    if any(n.lower() == "total-time" for n in names) and not timed:
        return f"{dropped}: total-time needs durative actions, processes or events, and the domain has none"
    return None


def _kb_names(kb: KnowledgeBase, name: str, args: tuple[str, ...]) -> tuple[str, tuple[str, ...]]:
    """Map names as the planner returned them (UP lowercases) back to the KB's spelling."""
    ops = {n.lower(): n for n in kb.operators}
    entities = {n.lower(): n for n in kb.entities}
    return ops.get(name.lower(), name), tuple(entities.get(a.lower(), a) for a in args)


def shortened(kb: KnowledgeBase, init: State, plan: tuple[PlanStep, ...]) -> tuple[PlanStep, ...]:
    """The plan without the steps it reaches the goal without (greedy action elimination:
    each step, first to last, is dropped if the rest still applies, in the KB's semantics,
    and reaches the goal). A plan the KB's semantics do not confirm is kept as it is."""
    pairs = [(s.operator, s.args) for s in plan]
    if not kb.validate_plan(pairs, init):
        return plan
    kept, state, rest = [], init, list(plan)  # ``state``: where the steps kept so far lead
    while rest:
        step, rest = rest[0], rest[1:]
        if not kb.validate_plan([(s.operator, s.args) for s in rest], state):
            kept.append(step)
            state = kb.apply(step.operator, step.args, state)
    return tuple(kept)
