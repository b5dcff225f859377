"""Runs on disk: metrics as they go, knowledge per stage, resuming, reports, bad files."""

from __future__ import annotations

import json
import re

import pytest

from kb_agent.agent import QuietReporter
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments import runner
from kb_agent.experiments.curriculum import from_novelties, load_curriculum
from kb_agent.experiments.report import write_report
from kb_agent.experiments.runner import RunConfig, load_results, run_curriculum
from tests.conftest import POGOSTICK

# double_logs breaks nothing: the stages run without learning, so the test is quick
CURRICULUM = from_novelties(POGOSTICK, ["double_logs"], episodes=1)
CONFIG = RunConfig(eval_episodes=2)


def test_run_writes_metrics_knowledge_and_report(tmp_path):
    results = run_curriculum(CURRICULUM, CONFIG, tmp_path, reporter=QuietReporter())
    assert [r.stage for r in results] == ["initial", "double_logs"]
    assert all(r.eval_success == 1.0 for r in results)
    assert [r.jump_start for r in results] == [1.0, 1.0]  # more logs a tree spoils no plan
    lines = (tmp_path / "metrics.jsonl").read_text().splitlines()
    assert [json.loads(line).get("stage") for line in lines] == ["initial", "double_logs", None]
    # the last line is the final KB's check: its success in each earlier world, and the backward transfer
    assert json.loads(lines[-1]) == {"after_curriculum": {"00_initial": 1.0}, "backward_transfer": {"00_initial": 0.0},
                                     "bwt": 0.0}
    assert [r.stage for r in load_results(tmp_path)] == ["initial", "double_logs"]  # stages only
    again = run_curriculum(CURRICULUM, CONFIG, tmp_path, reporter=QuietReporter())  # resumed: nothing is run again
    assert [r.stage for r in again] == ["initial", "double_logs"]
    assert (tmp_path / "metrics.jsonl").read_text().splitlines() == lines  # nor written twice
    knowledge = tmp_path / "knowledge" / "01_double_logs"
    assert {p.name for p in knowledge.iterdir()} >= {"domain.pddl", "problem.pddl", "agent.yaml", "diff.txt",
                                                     "episode.gif"}
    from PIL import Image

    with Image.open(knowledge / "episode.gif") as film:  # the map after each step (PIL merges equal frames)
        # the map, and below it each step's caption and the legend
        assert film.n_frames >= 5 and film.width == 12 * 8 * 3 and film.height > 12 * 8 * 3
    report = write_report([tmp_path], tmp_path / "report.html")
    page = report.read_text()  # self-contained: the plots, graphs and GIFs are in it
    assert "knowledge growth" in page and "src='data:image/gif;base64," in page and "alt='01_double_logs/episode.gif'" in page
    assert "alt='01_double_logs/graph.png'" in page  # drawn by the report, where inspect did not
    assert not (knowledge / "graph.png").exists()  # ... for the page, not into the run
    assert page.count("alt='plot'") == 1  # no RL curve to draw: the steps plot only
    assert "<b>method</b> infogain" in page and "<b>stages</b> initial → double_logs" in page  # the settings
    # forgetting: the final KB (two logs a tree) back in the world before the novelty
    assert json.loads((tmp_path / "forgetting.json").read_text()) == {"00_initial": 1.0}
    assert "each stage's KB in each world" in page
    assert "Backward transfer +0.00" in page  # the final KB back in the first world as well as there
    # a surprise met twice and closed the same way both times is one line, counted
    surprise = {"operator": "break", "args": [], "kind": "unexpected_effect",
                "closed": {"by": "surprise", "steps": 0, "experiments": 0, "learned": {"observed_break_1": "(rule)"}}}
    (knowledge / "diagnoses.json").write_text(json.dumps([surprise, surprise, {**surprise, "kind": "precondition"}]))
    page = write_report([tmp_path], tmp_path / "report.html").read_text()
    assert page.count("diagnosis: (break) failed, unexpected effect (2 times)") == 1
    assert page.count("diagnosis: (break) failed, precondition") == 1 and page.count("(rule)") == 1


def test_learning_episodes_go_on_until_the_novelty_has_shown_itself(tmp_path, monkeypatch):
    """A chest of sticks spoils no plan: the first learning episode succeeds with nothing
    failed or surprising, and the novelty may yet show on another map, so the stage's
    episodes go on (two rooms, seed 3: a first map with every target on the agent's side
    ended learning, and the evaluation was 0.25). With a failure in the stage, a success
    with nothing learned still ends them."""
    from kb_agent.agent import Agent

    learning = []
    real = Agent.run_episode

    def counted(self, env, seed=None, learn=True, surprises=True):
        if learn:
            learning.append(self.label)
        return real(self, env, seed=seed, learn=learn, surprises=surprises)

    monkeypatch.setattr(Agent, "run_episode", counted)
    curriculum = from_novelties(POGOSTICK, ["chest", "axe_to_break"], episodes=3)
    results = run_curriculum(curriculum, RunConfig(eval_episodes=1, extras=False), tmp_path)
    assert [r.learned for r in results[:2]] == [[], []] and results[2].learned
    assert learning[:4] == ["initial", "chest", "chest", "chest"]
    assert learning.count("axe_to_break") < 3  # learned, then a success with nothing new


def test_an_interrupted_run_resumes_where_it_stopped(tmp_path, monkeypatch):
    real = runner.run_stage
    calls = []

    def crash_on_second(agent, env, index, *args, **kwargs):
        calls.append(index)
        if index == 1 and len(calls) == 2:
            raise KeyboardInterrupt
        return real(agent, env, index, *args, **kwargs)

    monkeypatch.setattr(runner, "run_stage", crash_on_second)
    with pytest.raises(KeyboardInterrupt):
        run_curriculum(CURRICULUM, CONFIG, tmp_path)
    assert [r.stage for r in load_results(tmp_path)] == ["initial"]
    results = run_curriculum(CURRICULUM, CONFIG, tmp_path, resume=True)
    assert [r.stage for r in results] == ["initial", "double_logs"]
    assert calls == [0, 1, 1]  # the finished stage was not run again
    # the run's log: both attempts, one after the other, each stage's lines in full, with times
    log = (tmp_path / "run.log").read_text()
    assert log.count(" started ") == 1 and log.count(" resumed ") == 1
    assert log.index(" started ") < log.index("stage initial: evaluation success") < log.index(" resumed ")
    assert re.search(r"^ +\d+\.\d s  stage double_logs: evaluation success 1\.00", log, re.M), log
    assert re.search(r"^ +\d+\.\d s  plan \d+ steps( \(cached\))?: \(approach air tree\) .*\(craft_pogo_stick\)$", log, re.M)


def test_a_run_directory_is_not_silently_reused(tmp_path):
    run_curriculum(from_novelties(POGOSTICK, [], episodes=1), CONFIG, tmp_path)
    with pytest.raises(KBAgentError, match="--resume"):
        run_curriculum(from_novelties(POGOSTICK, [], episodes=1), CONFIG, tmp_path, resume=False)
    with pytest.raises(KBAgentError, match="another configuration"):
        run_curriculum(CURRICULUM, RunConfig(eval_episodes=3), tmp_path, resume=True)


@pytest.mark.parametrize("text, field", [
    ("domain: domains/pogostick\nstages: []\n", "stages"),
    ("domain: domains/pogostick\nstages:\n  - novelty: axe_to_break\n    episodes: 0\n", "stages.0.episodes"),
    ("domain: domains/pogostick\nstages:\n  - novelty: axe_to_break\n    epsiodes: 2\n", "stages.0.epsiodes"),
    ("domain: nowhere\nstages:\n  - novelty: axe_to_break\n", "domain"),
])
def test_bad_curriculum_files_name_file_and_field(tmp_path, text, field):
    path = tmp_path / "curriculum.yaml"
    path.write_text(text)
    with pytest.raises(SourceError) as caught:
        load_curriculum(path)
    assert caught.value.field == field and caught.value.file == str(path)


def test_inspect_and_report_commands(tmp_path, capsys):
    from kb_agent.cli import main

    run_curriculum(CURRICULUM, CONFIG, tmp_path / "run")
    assert main(["inspect", str(tmp_path / "run")]) == 0
    out = capsys.readouterr().out
    assert "00_initial: operators" in out and "01_double_logs: operators" in out
    assert main(["report", str(tmp_path / "run"), "--out", str(tmp_path / "r" / "report.html")]) == 0
    assert (tmp_path / "r" / "report.html").is_file()
    assert main(["report", str(tmp_path)]) == 2  # not a run directory: one clear line


def test_the_example_curriculum_loads():
    from tests.conftest import ROOT

    curriculum = load_curriculum(ROOT / "examples" / "pogostick_curriculum.yaml")
    assert curriculum.novelties_at(3) == ["axe_to_break", "dynamite", "fire"]


def test_a_stage_whose_evaluation_falls_short_is_not_recovered(tmp_path, capsys):
    """From a real env run: fences cut every tree off, and RL alone with 300 steps cannot
    learn the way round. The stage's evaluation falls short, so metrics.jsonl says
    recovered: false beside it, a warning says what was tried, and `run` exits 1."""
    from kb_agent.cli import main

    code = main(["run", str(POGOSTICK), "--novelty", "fence", "--method", "rapid_dqn", "--no-action-models",
                 "--budget", "300", "--episodes", "1", "--eval-episodes", "2", "--run-dir", str(tmp_path), "--quiet"])
    stage = json.loads((tmp_path / "metrics.jsonl").read_text().splitlines()[-2])  # the last: the final KB's check
    assert code == 1 and stage["stage"] == "fence"
    assert stage["recovered"] is False and stage["eval_success"] < 0.99
    assert stage["jump_start"] == 0.0  # the KB the stage began with fails on its maps, before any learning
    out, err = capsys.readouterr()
    assert "not recovered" in err and "NO" in out  # --quiet: the warning on stderr, the table on stdout
    assert "diagnosis" not in out and ":action" not in out  # and nothing else


def test_how_a_gap_was_closed_reads_as_one_clause_with_what_was_written_back(pogostick_kb):
    from kb_agent.agent.records import LearningRecord
    from kb_agent.experiments.report import closed_line

    closed = LearningRecord("axe", "break", None, 1200, 4, True, 1.0, [], operators=["break"], evaluation=0.97)
    d = json.loads(json.dumps(closed.as_dict(pogostick_kb)))  # as diagnoses.json keeps it
    assert d["operator"] == "break" and d["closed"]["learned"]["break"].strip().startswith("(:action break")
    assert closed_line(d) == "closed by RL in 1,200 steps (executor 0.97 greedy): break"
    short = LearningRecord("axe", "break", None, 5000, 9, False, 1.0, [], evaluation=float("nan"))
    assert closed_line(short.as_dict(pogostick_kb)) == \
        "not closed: RL used 5,000 steps without reaching the threshold"


def test_a_diagnosis_reads_as_one_sentence():
    from kb_agent.experiments.report import diagnosis_line

    d = {"operator": "break", "args": [], "kind": "precondition", "reason": "no rule applies",
         "unknown": {"entities": ["axe"], "states": [], "actions": ["approach axe", "select axe"]}}
    assert diagnosis_line(d) == ("diagnosis: (break) failed, precondition (no rule applies); new entities: axe; "
                                 "new actions: approach axe, select axe")
    assert diagnosis_line({"operator": None, "args": [], "kind": None, "unknown": {"entities": ["pine"]}}) == \
        "diagnosis: no plan; new entities: pine"


def test_an_executor_learned_by_rl_is_put_to_use_before_the_evaluation(tmp_path, monkeypatch):
    """An RL executor passed its greedy test from its failure's starts only; plans on other
    maps reach it otherwise (trade at arm's length, seed 0: 9 of 100 evaluation maps failed
    where its MDP's greedy test passed 99 of 100). A stage where RL learned one runs
    ``confirm`` more learning episodes, on maps of their own, that learn from failures but
    replan from surprises; one closed without RL does not, nor one where RL fell short and
    wrote nothing back (it had run 20 more attempts, each its whole budget, confirming nothing).
    A confirming episode whose repair by RL falls short ends them (an executor refined 20
    times, each attempt its whole budget short, had cost 10,000 RL steps).
    (double_logs surprises in its first episode, so its second ends the learning episodes.)"""
    from kb_agent import seeds
    from kb_agent.agent import Agent
    from kb_agent.agent.records import LearningRecord

    played, real = [], Agent.run_episode

    def watched(self, env, seed=None, learn=True, surprises=True):
        if learn and self.label == "double_logs":
            played.append((seed, surprises))
            if rl is not None and len(played) == 1:  # as if RL had closed a gap here, or fallen short
                self.recovery.records.append(LearningRecord("double_logs", "break", None, 0, 0, bool(rl), 0.0, [],
                                                            operators=["break"] if rl else []))
            if rl == "short" and len(played) == 4:  # the second confirming one's repair falls short
                self.recovery.records.append(LearningRecord("double_logs", "break", None, 500, 1, False, 0.0, []))
        return real(self, env, seed=seed, learn=learn, surprises=surprises)

    monkeypatch.setattr(Agent, "run_episode", watched)
    curriculum = from_novelties(POGOSTICK, ["double_logs"], episodes=2, confirm=3)
    for rl, episodes in ((True, 2 + 3), (False, 2), (None, 2), ("short", 2 + 2)):
        played.clear()
        run_curriculum(curriculum, CONFIG, tmp_path / str(rl))
        # the confirming ones replan from a surprise, as the evaluation does, and learn from failures
        assert played == [(seeds.learning_episode(0, 1, k), k < 2) for k in range(episodes)]


def test_the_curriculum_curve_leaves_out_a_method_with_no_stage_after_the_first():
    """A method whose runs stopped after the base world has nothing to draw: the curve is
    drawn for the others (it raised in matplotlib's step before)."""
    from kb_agent.experiments.report import _plot_curriculum
    from kb_agent.experiments.rundir import StageResult

    def stage(index, method, steps=0):
        return StageResult(index, "axe" if index else "initial", [], method, 0, 0, 0, True, [], 1.0, 10, 0.1,
                           [], 9, "", env_steps=steps)

    runs = {"a": [stage(0, "infogain"), stage(1, "infogain", 50)], "b": [stage(0, "rapid_her")]}
    assert _plot_curriculum(runs).startswith(b"\x89PNG")
    assert _plot_curriculum({"b": runs["b"]}) is None


def test_bench_refused_judges_a_run_on_the_maps_where_an_action_does_nothing(tmp_path, capsys):
    """The probes' maps where the action, taken at the start, does nothing; the run's KB is
    judged on them with learning off; an action the world lacks is one clear line."""
    from kb_agent.cli import main
    from kb_agent.experiments.probes import refused_maps
    from kb_agent.world import make_env

    run_curriculum(CURRICULUM, CONFIG, tmp_path / "run")
    env = make_env(POGOSTICK, ["double_logs"])
    maps = refused_maps(env, "break", 3)
    assert len(set(maps)) == 3
    for seed in maps:
        _, info = env.reset(seed=seed)
        assert not env.step(info["action_names"].index("break"))[4]["action_effect"]
    assert main(["bench", "refused", str(tmp_path / "run"), "--action", "break", "--maps", "3"]) == 0
    assert "3/3" in capsys.readouterr().out  # a pogo stick made on each, learning off
    assert main(["bench", "refused", str(tmp_path / "run"), "--action", "fly", "--maps", "3"]) == 2
    assert "no action 'fly'" in capsys.readouterr().err
