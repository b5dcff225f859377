"""The session: an episode in progress, the env's last observation and info, and what was seen.

Every env step the agent takes goes through :meth:`Session.step`: the transition in KB terms
is kept, told to the transition log (action-model learning) and, with the LiDAR cells round
the agent, to the places (:mod:`kb_agent.agent.places`). A scripted action that did nothing
where its outcome hangs on what the KB's facts cannot say is repaired on the spot
(:meth:`Session.seek`): an approach walled off clears its way (:mod:`kb_agent.agent.ways`),
an action done on the spot is tried where the LiDAR says it worked before.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import gymnasium as gym

from kb_agent.agent.detector import Detector
from kb_agent.agent.places import MOVES, Places, face, local, seek, seekable
from kb_agent.agent.ways import APPROACH, clear
from kb_agent.kb import State

if TYPE_CHECKING:
    from kb_agent.agent.action_models import TransitionLog


@dataclass(frozen=True)
class Transition:
    """One env step in KB terms."""

    action: str
    before: State
    after: State
    effect: bool  # info["action_effect"]
    walked: bool = False  # a repair's step or turn (Session.seek): where the map led it, not the plan


@dataclass
class Session:
    """An episode in progress: the env, its last observation and info, and what was seen."""

    env: gym.Env
    detector: Detector
    obs: Any = None
    info: dict[str, Any] = field(default_factory=dict)
    steps: int = 0
    max_steps: int = 1000
    done: bool = False  # the world ended the episode (goal or step limit)
    transitions: list[Transition] = field(default_factory=list)
    log: TransitionLog | None = None  # every step is also told to it (action-model learning)
    places: Places | None = None  # and where each one that worked was taken (kb_agent.agent.places)
    unfound: set[tuple[str, State]] = field(default_factory=set)  # (action, state) a seek found no place from
    _last: tuple | None = field(default=None, repr=False, compare=False)  # the last step: action, cells, before, worked
    _repairing: bool = field(default=False, repr=False, compare=False)  # inside seek (see step)

    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        self.obs, self.info = self.env.reset(seed=seed, options=options)
        self.steps, self.done = 0, False
        self.unfound, self._last = set(), None

    _read: tuple | None = field(default=None, repr=False, compare=False)  # (info, KB names, its state)

    @property
    def state(self) -> State:
        """The symbolic state of the last info, read once per info and the KB's names (the KB
        may learn a name between two reads of one info)."""
        kb = self.detector.kb
        names = (tuple(kb.entities), tuple(kb.predicates), tuple(kb.fluents))
        if self._read is None or self._read[0] is not self.info or self._read[1] != names:
            self._read = (self.info, names, self.detector.state(self.info))
        return self._read[2]

    def step(self, action: str, evidence: bool = True) -> bool:
        """Take a named action; False when this world has no such action. Without
        ``evidence`` the transition log is not told it (a step whose outcome the agent chose
        for what the map holds, not for what the action does)."""
        names = self.info["action_names"]
        if action not in names:
            return False
        before = self.state
        cells = local(self.obs, self.info) if self.places is not None and self.obs is not None else None
        self.obs, _, terminated, truncated, self.info = self.env.step(names.index(action))
        self.steps += 1
        self.done = terminated or truncated or self.steps >= self.max_steps
        after = self.state
        self.transitions.append(Transition(action, before, after, bool(self.info["action_effect"]),
                                           self._repairing and action in MOVES))
        if self.log is not None and evidence:
            self.log.add(action, before, after)
        if cells is not None:
            step = (action, cells, before, bool(self.info["action_effect"]))
            self.places.again(step, self._last, self.era)
            self._last = step
            if step[3]:
                self.places.add(action, self.era, cells)
        return True

    @property
    def era(self) -> int:
        return self.log.era if self.log is not None else 0

    def seek(self, action: str) -> bool:
        """After ``action`` did nothing here, where its operator said it would: an approach
        clears a way (:func:`~kb_agent.agent.ways.clear`); an action done on the spot, where
        its outcome was seen to vary from one KB state, or it worked in this novelty from the
        same facts but the map's counts, is tried where its successes' surroundings say it
        works (:func:`~kb_agent.agent.places.seek`). True when it worked after all."""
        if self.places is None or self.log is None:
            return False
        start = (action, self.state)
        if start in self.unfound:  # sought from here already this episode: a try again goes the same way
            return False
        if action.startswith(APPROACH):
            repair = lambda: clear(self, action, self.places.passable())  # noqa: E731
        elif seekable(action) and (action in self.log.chance
                                   or worked_alike(self.log, action, self.state, self.detector.names.world)):
            repair = lambda: seek(self, action, self.places, self.era)  # noqa: E731
        else:
            return False
        found = self._repair(repair)
        if not found:
            self.unfound.add(start)
        return found

    def face(self, kind: str) -> bool:
        """Face a cell of ``kind`` beside the agent by turning, where the world's ``approach``
        does not serve it (:func:`~kb_agent.agent.places.face`); only where places are kept."""
        return self.places is not None and self._repair(lambda: face(self, kind))

    def _repair(self, repair) -> bool:
        # a repair's steps and turns are marked (Transition.walked): they follow the map, not
        # the facts, and a rule of `forward` read from one is no step on the way to the goal
        self._repairing = True
        try:
            return repair()
        finally:
            self._repairing = False


def worked_alike(log: TransitionLog, action: str, state: State, world: str) -> bool:
    """Whether ``action`` worked in the log's current era from a state with the same facts as
    ``state`` but the map's counts (the ``world`` fluent): what is faced, held and carried
    alike. On another map the KB's facts then tell nothing apart but where the agent stands."""
    carried = {ref: v for ref, v in state.values.items() if ref.fluent != world}
    return any(seen.era == log.era and before.atoms == state.atoms
               and {ref: v for ref, v in before.values.items() if ref.fluent != world} == carried
               for before, seen in log.effective.get(action, {}).items())

