"""Ways: where ``approach`` finds no path, one cleared through what only stands in the way.

``approach X`` goes to the nearest X the agent can reach; where none can be reached it does
nothing, and the KB's facts say nothing of paths. An approach that did nothing where its
operator said it would, not facing X and with an X on the map, is walled off. A
*clearer* is what the log saw remove a faced thing and nothing else: an env action after
which the agent, facing a Y, faced a cell of another type, the map one Y fewer and one such
cell more, nothing carried changed. Where it was only ever seen with one item selected,
that item is selected first. :func:`clear` clears the nearest Y it can reach and approaches
X again, Y after Y, each clearer in turn, until X is reached, no Y is left that can be
reached, or the episode ends. The cell a clearer leaves must be one the agent can step
into: where ``forward`` was never seen to enter that type, the agent steps into the first
such cell it clears, and a clearer whose cell it cannot enter changes a thing, not a way.

A thing whose removal gives or takes anything (a source felled for what it drops) is not in the
way: it is a source, and the plan decides when to use it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kb_agent.agent.places import seekable

if TYPE_CHECKING:
    from kb_agent.agent.action_models import TransitionLog
    from kb_agent.agent.session import Session
    from kb_agent.agent.spec import DetectorMap

APPROACH = "approach "


def clearers(log: TransitionLog, names: DetectorMap) -> list[tuple[str, str, str | None, str]]:
    """(what it removes, env action, the item it was always seen with selected or None, the
    type of cell it leaves), for every clearer the log saw (see the module docstring), in
    name order."""
    seen: dict[tuple[str, str, str], set[str | None]] = {}
    for action, table in log.effective.items():
        if not seekable(action) or action.startswith("select "):
            continue
        for state, outcome in table.items():
            adds, deletes, deltas = outcome.effect
            if len(adds) != 1 or len(deletes) != 1:
                continue
            (came,), (gone,) = adds, deletes
            if came.predicate != names.facing or gone.predicate != names.facing:
                continue
            removed, left = gone.args[0], came.args[0]
            if {(ref.fluent, ref.args, d) for ref, d in deltas} != {(names.world, (removed,), -1),
                                                                      (names.world, (left,), 1)}:
                continue
            held = {a.args[0] for a in state.atoms if a.predicate == names.selected} - {names.nothing}
            seen.setdefault((removed, action, left), set()).add(next(iter(held), None))
    return [(removed, action, next(iter(held)) if len(held) == 1 else None, left)
            for (removed, action, left), held in sorted(seen.items())]


def clear(session: Session, approach: str, passable: set[str]) -> bool:
    """After ``approach`` (``approach X``) did nothing: clear a way and approach again (see the
    module docstring); True once X is faced. ``passable``: the cell types the agent was seen
    to step into; one it steps into here joins it."""
    target, names = approach[len(APPROACH):], session.detector.names
    if session.info["facing"] == target or session.info["world"].get(target, 0) <= 0:
        return False  # nothing shuts it off: it is faced already, or the map has none
    for removed, action, held, left in clearers(session.log, names):
        if removed == target:
            continue
        while not session.done and session.info["world"].get(removed, 0) > 0:
            if held is not None and session.info["selected"] != held and not _took(session, f"select {held}"):
                break
            if session.info["facing"] != removed and not _took(session, APPROACH + removed):
                break
            count = session.info["world"].get(removed, 0)
            if not _took(session, action) or session.info["world"].get(removed, 0) >= count:
                break  # it did something else here: not a way cleared
            if left not in passable:  # a way, or a thing changed? step into the cell it left
                # (not evidence of what `forward` does: it faces what lay beyond, by the map)
                if not _took(session, "forward", evidence=False):
                    break
                passable.add(left)
            if _took(session, approach):
                return True
    return False


def _took(session: Session, action: str, evidence: bool = True) -> bool:
    """Whether ``action`` was taken and did something, the episode going on."""
    return session.step(action, evidence) and bool(session.info["action_effect"]) and not session.done
