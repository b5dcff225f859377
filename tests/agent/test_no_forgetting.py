"""Knowledge held with its context: a version superseded by a later novelty is kept, and the
agent plans with it where the current operators give no plan (a world it passed through).

The paper's curriculum, seed 0: the final KB scored 0.0 back in every earlier world, since a
novelty's operators replaced what they superseded (``break`` needs an axe in a world with none).
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from kb_agent.agent import Agent, QuietReporter
from kb_agent.agent.action_models.closing import apply_rules
from kb_agent.agent.eras import chronology, hypotheses
from kb_agent.agent.writeback import Evidence, learn_operator, remodel
from kb_agent.kb import Atom, FluentRef, Not, Provenance, conjuncts, operator_era
from kb_agent.pddl import format_domain, round_trip, write
from kb_agent.world import make_env
from tests.conftest import POGOSTICK, ROOT


def test_a_revision_in_a_later_novelty_keeps_the_old_version_beside_the_new(pogostick_kb):
    kb = pogostick_kb
    old = kb.operators["break"]
    new = replace(old, precondition=Not(Atom("facing", ("air",))))
    kept = kb.revise_operator("break", new, Provenance("observed", "later"))
    assert kept == "break_initial_1" and kb.operators["break"].precondition == new.precondition
    version = kb.operators[kept]
    assert not version.enabled and (version.precondition, version.effects) == (old.precondition, old.effects)
    assert (version.meta.retired, version.meta.successor, operator_era(version)) == ("later", "break", "initial")
    assert operator_era(kb.operators["break"]) == "later"
    # refined again in the same novelty: in place, no second copy
    assert kb.revise_operator("break", replace(new, precondition=Atom("facing", ("tree",))), "observed:later") is None
    assert sorted(n for n in kb.operators if n.startswith("break")) == ["break", "break_initial_1"]
    # visible in the PDDL as a disabled action, and read back with its meta
    assert ";;| (:action break_initial_1" in format_domain(kb)
    again = round_trip(kb)
    assert not again.operators[kept].enabled and again.operators[kept].meta == version.meta


def test_a_revision_in_its_own_novelty_refines_in_place(pogostick_kb):
    kb = pogostick_kb
    before = set(kb.operators)
    new = replace(kb.operators["break"], precondition=Atom("facing", ("tree",)))
    assert kb.revise_operator("break", new, "observed:initial") is None
    assert set(kb.operators) == before and kb.operators["break"].precondition == new.precondition


def test_a_disabled_operator_says_which_novelty_retired_it(pogostick_kb):
    kb = pogostick_kb
    kb.disable_operator("break", Provenance("learned", "later"))
    kb.disable_operator("break", Provenance("learned", "latest"))
    assert kb.operators["break"].meta.retired == "later"
    assert ";;@ meta operator break retired later" in format_domain(kb)


def test_a_rule_narrowed_by_a_later_novelty_keeps_its_old_version(pogostick_kb):
    """apply_rules narrowing the failed operator away from a scope (what a gap closed by
    action models does to an operator that fails only somewhere) used to rewrite it in place."""
    kb = pogostick_kb
    old = kb.operators["approach"]
    apply_rules(kb, [], "approach", None, Provenance("observed", "later"), spared={"approach": ({"?to": "tree"},)})
    assert any(isinstance(c, Not) for c in conjuncts(kb.operators["approach"].precondition))
    kept = kb.operators["approach_initial_1"]
    assert not kept.enabled and kept.precondition == old.precondition and kept.meta.successor == "approach"


def test_a_learned_operator_remodelled_in_a_later_novelty_keeps_its_old_model(pogostick_kb):
    kb = pogostick_kb
    start = kb.task.init.with_changes(add=[Atom("facing", ("tree",))],
                                      delete=[a for a in kb.task.init.atoms if a.predicate == "facing"])
    end = kb.apply("break", (), start)
    plank = FluentRef("inventory", ("plank",))
    side = end.with_changes(values={plank: end.values.get(plank, 0) + 1})  # a side effect of the first run
    op = learn_operator(kb, kb.operators["break"], (), Evidence([(start, side)]), "learned_break_1",
                        Provenance("learned", "early"))
    kb.add_operator(op)
    remodel(kb, "learned_break_1", (), Evidence([(start, side), (start, side)]), Provenance("learned", "early"))
    assert [n for n in kb.operators if n.startswith("learned_break_1_")] == []  # unchanged: nothing kept
    new = remodel(kb, "learned_break_1", (), Evidence([(start, side), (start, end)]), Provenance("learned", "later"))
    assert new.effects != op.effects  # the side effect is dropped from the model
    kept = kb.operators["learned_break_1_early_1"]
    assert (kept.effects, kept.enabled, kept.meta.retired, kept.meta.successor) == (
        op.effects, False, "later", "learned_break_1")


def test_the_hypotheses_are_one_era_at_a_time_most_recent_first_then_all(pogostick_kb):
    kb = pogostick_kb
    kb.disable_operator("break", "learned:second")  # held in the initial world
    refuted = replace(kb.operators["craft_plank"], name="observed_craft_plank_1", provenance=Provenance.parse("observed:first"))
    kb.add_operator(refuted)
    kb.disable_operator("observed_craft_plank_1", "observed:first")  # refuted in its own novelty: no hypothesis
    old = replace(kb.operators["craft_stick"], name="observed_craft_stick_1", provenance=Provenance.parse("observed:first"),
                  precondition=Atom("facing", ("tree",)))
    kb.add_operator(old)
    kb.disable_operator("observed_craft_stick_1", "observed:second")  # held in the first novelty
    twin = replace(old, name="craft_stick_twin")
    kb.add_operator(twin)
    kb.disable_operator("craft_stick_twin", "observed:second")  # the same model again: adds nothing
    kb.disable_operator("craft_plank", "observed:second")
    kb.add_operator(replace(kb.operators["craft_plank"], name="craft_plank_again", enabled=True))  # a current twin
    assert chronology(kb) == ["initial", "first"]
    assert hypotheses(kb, lambda name: True) == [("first", ["observed_craft_stick_1"]), ("initial", ["break"]),
                                                 ("all", ["observed_craft_stick_1", "break"])]
    assert hypotheses(kb, lambda name: name != "break") == [("first", ["observed_craft_stick_1"])]


@pytest.mark.parametrize("label", ["axe_to_break"])
def test_the_final_kb_of_a_two_stage_run_acts_in_the_first_world(label, tmp_path, planner):
    """Initial, then one novelty, learning on; the KB it ends with, loaded fresh, learning
    off, in the world before the novelty: it plans with the version the novelty superseded."""
    agent = Agent.from_domain(POGOSTICK, planner=planner, seed=0)
    assert agent.run_episode(make_env(POGOSTICK), seed=0).success
    agent.enter_novelty(label)
    env = make_env(POGOSTICK, [label])
    assert any(agent.run_episode(env, seed=1 + k).success for k in range(3))
    agent.save(tmp_path)
    write(agent.kb, tmp_path)
    (tmp_path / "agent.yaml").write_text((POGOSTICK / "agent.yaml").read_text())
    assert agent.eras.superseded(), "nothing superseded was kept"
    fresh = Agent.from_domain(tmp_path, planner=planner, seed=0, reporter=QuietReporter())
    first = make_env(POGOSTICK)
    results = [fresh.run_episode(first, seed=500 + k, learn=False) for k in range(3)]
    assert all(r.success for r in results), [r.events for r in results]
    assert fresh.records == []
    assert any("with those of initial" in str(payload) for _, payload in fresh.reporter.events)


def test_a_current_version_the_world_refuses_is_set_aside_for_the_ones_held_there(tmp_path):
    """From a real run: axe, the axe gone, dynamite, dynamite gone. The break model the run
    ends with was revised in the worlds without the axe; back in the axe world (learning
    off) it is refused where the trees need the axe, and the agent, which scored 0.00 there,
    plans without it, with the versions held in that world."""
    from kb_agent.experiments.curriculum import Curriculum, Stage
    from kb_agent.experiments.probes import read_forgetting
    from kb_agent.experiments.runner import RunConfig, run_curriculum

    stages = [Stage(episodes=1), Stage(novelty="axe_to_break"), Stage(remove="axe_to_break"),
              Stage(novelty="dynamite"), Stage(remove="dynamite")]
    results = run_curriculum(Curriculum(domain=str(POGOSTICK), stages=stages), RunConfig(eval_episodes=5), tmp_path,
                             reporter=QuietReporter())
    assert all(r.recovered and r.learning_steps == 0 for r in results)
    assert read_forgetting(tmp_path)["01_axe_to_break"] == 1.0


def test_a_surprise_an_earlier_version_explains_brings_it_back_at_once(tmp_path):
    """From a real env run: the KB's craft_plank was revised in a novelty (3 planks a log),
    its base version kept. Back in the base world, learning on, the first craft gives 1 plank:
    that one transition is what the kept version says, so it is back in its place, the
    revision kept disabled as the version of its own world; nothing is learned anew, no
    experiment is made, and the episode reaches the goal."""
    agent = Agent.from_domain(POGOSTICK, seed=0)
    kb = agent.kb
    plank = FluentRef("inventory", ("plank",))
    revised = replace(kb.operators["craft_plank"], effects=tuple(
        replace(e, value=type(e.value)(3)) if getattr(e, "fluent", None) == plank else e
        for e in kb.operators["craft_plank"].effects))
    kept = kb.revise_operator("craft_plank", revised, "observed:more_planks")
    agent.enter_novelty("fewer_planks")
    result = agent.run_episode(make_env(POGOSTICK), seed=0)
    assert result.success and result.learned == [] and result.recalled == [kept]
    assert kb.operators[kept].enabled and not kb.operators["craft_plank"].enabled
    assert operator_era(kb.operators["craft_plank"]) == "more_planks" and not agent.records and not agent.experiments
    assert any(f"{kept} is back in its place" in str(p) for _, p in agent.reporter.events)
    # written out and loaded again (the next stage, a probe, a resumed run): carried out as before
    agent.save(tmp_path)
    write(kb, tmp_path)
    (tmp_path / "agent.yaml").write_text((POGOSTICK / "agent.yaml").read_text())
    fresh = Agent.from_domain(tmp_path, seed=0)
    assert fresh.kb.operators[kept].enabled and fresh.run_episode(make_env(POGOSTICK), seed=1, learn=False).success


def test_learning_off_a_superseded_version_gets_the_allowance_for_chance_a_current_one_gets():
    """From a real run: the KB six stacked novelties ended with (seed 1; its fence stage fell
    short, so it holds no executor of RL), back in the world with the axe. No plan with its
    current operators; the versions of earlier eras are planned with, and one lifted version's
    step missed once, as a step may by chance: dropped at once, the rest gave no plan, and
    the final KB scored 0.00 there (20 of 20 maps failed). Learning off, a version tried as a
    hypothesis is now dropped only past the retries a current one gets."""
    kb_dir = ROOT / "tests" / "fixtures" / "learned" / "six_novelties"
    agent = Agent.from_domain(kb_dir, seed=1, reporter=QuietReporter())
    env = make_env(POGOSTICK, ["axe_to_break"])
    from kb_agent import seeds

    maps = [seeds.evaluation_episode(1, 1, k) for k in range(2)]  # the run's evaluation maps of that world
    results = [agent.run_episode(env, seed=seed, learn=False) for seed in maps]
    assert all(r.success for r in results), [r.events for r in results]


def test_learning_off_a_version_whose_action_the_world_lacks_is_set_aside_from_the_start():
    """The same KB back in the world with fire and no rubber tree or scraping (its stage 3):
    its current plank and rubber operators are carried out by actions this world has none
    of. Each was tried until refused, and then every earlier era searched, some to the
    timeout: 0 of 20 maps, 11 s an episode. The env's ``action_names`` say so at the start:
    they are set aside, and the versions held there planned with."""
    kb_dir = ROOT / "tests" / "fixtures" / "learned" / "six_novelties"
    agent = Agent.from_domain(kb_dir, seed=1, reporter=QuietReporter())
    env = make_env(POGOSTICK, ["axe_to_break", "dynamite", "fire"])
    lacking = agent.store.unavailable(agent.kb, agent.start(env, 0).info["action_names"])
    assert {"observed_scrape_1", "observed_scrape_2"} <= lacking and "craft_plank" not in lacking
    from kb_agent import seeds

    result = agent.run_episode(env, seed=seeds.evaluation_episode(1, 3, 0), learn=False)
    assert result.success, result.events


def test_a_step_that_contradicts_a_superseded_version_counts_against_it():
    """An env step whose action carries out a version held in an earlier world, where its
    precondition held, and after which what it says it changes did not change: that
    version is contradicted there (and not one the step agrees with)."""
    from kb_agent.agent.eras import Refutations
    from kb_agent.agent.session import Transition
    from kb_agent.kb import State

    kb_dir = ROOT / "tests" / "fixtures" / "learned" / "six_novelties"
    agent = Agent.from_domain(kb_dir, seed=1, reporter=QuietReporter())
    assert not agent.kb.operators["craft_plank"].enabled
    logs, planks = FluentRef("inventory", ("tree_log",)), FluentRef("inventory", ("plank",))
    before = State(frozenset(), {logs: 1, planks: 0})
    refuted = Refutations(agent.kb, agent.store)
    refuted.read([Transition("craft_plank", before, before, False)])
    assert refuted.beyond(0) == {"craft_plank"}
    refuted.read([Transition("craft_plank", before, before, False),
                  Transition("craft_plank", before, State(frozenset(), {logs: 0, planks: 4}), True)])
    assert refuted.count["craft_plank"] == 1, "a step read before is not read again; one that agrees counts nothing"
    assert refuted.beyond(1) == set()
