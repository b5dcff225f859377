"""Action models learned from every transition the agent sees (beyond the paper).

The paper closes a novelty's gap with RL alone. Here every env step the agent takes, while
executing plans and while exploring for an executor, is also evidence of what its action
does, in the KB's terms. From that evidence each env action gets *rules*:

- transitions are grouped by their **effect**: the atoms added and deleted and the numeric
  changes (e.g. ``(inventory X)`` +1);
- for each effect a **sequential-covering** learner (as in CN2 / FOIL) finds conjunctions of
  conditions, atoms true or false and thresholds ``(>= f v)`` / ``(<= f v)``, that hold in
  the states the action had that effect from and in none of those it had another (or no)
  effect from. Conditions are chosen greedily by FOIL's gain, atoms before counts; a rule
  stops growing as soon as it excludes every counter-example, so it is the most general
  one the evidence allows, and execution monitoring adds the counter-examples that refine
  it. A count an effect decreases is always required to be at least the decrease; a count
  the effect does not change is tested only for presence (``>= 1`` / ``<= 0``): a threshold
  on it would tell states apart by the map they were seen on (how many free cells, how
  many of a resource left), and the next map would contradict it;
- an action seen to work and to miss from one state is *chance*: its rules are read from
  where it worked, and from where it missed more often than its luck allows
  (:mod:`kb_agent.agent.luck`), blocked by what the KB cannot see;
- an action whose outcome is not a function of the KB state (``forward`` lands on whatever
  the map holds) shows conflicting outcomes from one state and gets no rule;
- a novelty can change what an action does, so each transition carries its *era* (the
  novelty the agent was in), and the era is one more feature a rule may test. A rule that
  holds only in a past era (an action that worked without a tool before a novelty made
  the tool a precondition) is dropped; a test that the current era passes is left out of the operator;
- a state is described in the words the KB had when it was seen. A fact about a predicate
  or entity the KB learned of later *in the same era* (a new entity state, seen before the
  novelty's diagnosis named it) is *unknown* there, not false, and no condition holds on an
  unknown value; in an earlier era, the novelty had not happened, so such facts are false.

Each rule becomes a ground operator ``observed_<action>_<n>`` carried out by that one action,
so the planner can chain what exploration found (e.g. collect a container, fill it over
several steps, use it to clear an entity state, then the blocked action) where RL would need
a far longer horizon. Positives that an
enabled operator of the KB already predicts are left out: only new knowledge makes rules.

The package has one module per part: :mod:`.log` (the transitions, per action, with their
eras and vocabularies), :mod:`.covering` (conditions, and sequential covering over a table
of states), :mod:`.rules` (the rules of each action from the log: eras, outcomes re-read
with the words learned since, and what covering is asked to keep) and :mod:`.closing`
(rules put into a KB, and the planner asked whether they close a gap).

>>> log = TransitionLog()
>>> log.add("an_action", before, after)      # doctest: +SKIP
>>> rules = learn_rules(log)                    # doctest: +SKIP
"""

from kb_agent.agent.action_models.closing import ModelCheck, ModelGaps
from kb_agent.agent.action_models.log import Effect, Seen, TransitionLog, effect_of
from kb_agent.agent.action_models.rules import Condition, Rule, learn_rules, operator_base

__all__ = ["Condition", "Effect", "ModelCheck", "ModelGaps", "Rule", "Seen", "TransitionLog", "effect_of",
           "learn_rules", "operator_base"]
