"""Fuzzing the readers at the boundary: random and mutated PDDL, world files, novelty files and
metrics records. Whatever they are fed, they either read it or refuse it as bad input (an
error the command line reports as one line with exit 2): never an internal error (exit 70).
The examples are derandomized, so a failure shows again on the next run."""

from __future__ import annotations

import json
import shutil
from dataclasses import asdict
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kb_agent.errors import describe
from kb_agent.pddl import read
from kb_agent.pddl.sexpr import Source
from tests.conftest import DOMAINS, FIXTURES, ROOT

FUZZ = settings(max_examples=150, derandomize=True, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
PDDL_ALPHABET = "()-:?;= \n\tabcdefxyz0123456789.+*/<>_é\u200b"
YAML_ALPHABET = " :-{}[]#&*!|>'\",\n0123456789.abcdeflnorstuy_~\t"
NOVELTIES = sorted((ROOT / "kb_agent" / "data" / "novelties").glob("*.yaml"))


@st.composite
def mutated(draw, texts: list[str], alphabet: str) -> str:
    """One of ``texts`` with a few spans deleted, replaced by random characters, or repeated."""
    text = draw(st.sampled_from(texts))
    for _ in range(draw(st.integers(1, 4))):
        start = draw(st.integers(0, len(text)))
        end = min(len(text), start + draw(st.integers(0, 40)))
        kind = draw(st.sampled_from(["delete", "insert", "repeat"]))
        payload = {"delete": "", "repeat": text[start:end] * 2,
                   "insert": draw(st.text(alphabet, max_size=12))}[kind]
        text = text[:start] + payload + text[start if kind == "insert" else end:]
    return text


def assert_no_internal_error(call) -> None:
    """``call`` returns, or raises what the command line reports as bad input."""
    try:
        call()
    except Exception as err:  # noqa: BLE001 - any error is classified, as the CLI does
        status, line = describe(err)
        assert status != 70, line


DOMAIN_TEXTS = [(d / "domain.pddl").read_text() for d in [*DOMAINS, *FIXTURES]]
PROBLEM_TEXTS = [(d / "problem.pddl").read_text() for d in [*DOMAINS, *FIXTURES]]


@FUZZ
@given(domain=mutated(DOMAIN_TEXTS, PDDL_ALPHABET), problem_index=st.integers(0, len(PROBLEM_TEXTS) - 1))
def test_mutated_pddl_domains_are_read_or_refused(domain, problem_index):
    assert_no_internal_error(lambda: read(Source(domain, "domain.pddl"), Source(PROBLEM_TEXTS[problem_index],
                                                                                 "problem.pddl")))


@FUZZ
@given(pair=st.integers(0, len(PROBLEM_TEXTS) - 1).flatmap(
    lambda i: st.tuples(st.just(DOMAIN_TEXTS[i]), mutated([PROBLEM_TEXTS[i]], PDDL_ALPHABET))))
def test_mutated_pddl_problems_are_read_or_refused(pair):
    domain, problem = pair
    assert_no_internal_error(lambda: read(Source(domain, "domain.pddl"), Source(problem, "problem.pddl")))


@FUZZ
@given(text=st.text(PDDL_ALPHABET, max_size=300))
def test_random_text_as_pddl_is_refused_cleanly(text):
    assert_no_internal_error(lambda: read(Source(text, "domain.pddl")))


WORLD_TEXTS = [(d / "world.yaml").read_text() for d in DOMAINS if (d / "world.yaml").is_file()]


@FUZZ
@given(text=mutated(WORLD_TEXTS, YAML_ALPHABET))
def test_mutated_world_files_are_loaded_or_refused(text, tmp_path_factory):
    from kb_agent.world import make_env

    folder = tmp_path_factory.mktemp("world")
    (folder / "world.yaml").write_text(text)
    shutil.copy(DOMAINS[0] / "domain.pddl", folder / "domain.pddl")

    def build_and_draw():
        env = make_env(folder, render_mode="rgb_array")
        env.reset(seed=0)
        env.render()

    assert_no_internal_error(build_and_draw)


NOVELTY_TEXTS = [p.read_text() for p in NOVELTIES]


@FUZZ
@given(text=mutated(NOVELTY_TEXTS, YAML_ALPHABET))
def test_mutated_novelty_files_are_loaded_and_applied_or_refused(text, tmp_path_factory):
    from kb_agent.world import build_world

    path = tmp_path_factory.mktemp("novelty") / "novelty.yaml"
    path.write_text(text)
    assert_no_internal_error(lambda: build_world("pogostick", [path]))


def _record() -> dict:
    from kb_agent.experiments.rundir import StageResult

    return asdict(StageResult(index=0, stage="initial", novelties=[], method="infogain", seed=0, learning_steps=0,
                              learning_episodes=0, recovered=True, learned=[], eval_success=1.0, eval_episodes=1,
                              wall_time=1.0, curves=[], operators=3, diff=""))


JSON_VALUES = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
                           lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner,
                                                                                      max_size=3), max_leaves=6)


@FUZZ
@given(changes=st.dictionaries(st.sampled_from(sorted(_record())), JSON_VALUES, max_size=3),
       cut=st.integers(0, 400))
def test_metrics_records_with_wrong_values_or_torn_are_read_or_refused(changes, cut, tmp_path_factory):
    from kb_agent.experiments.rundir import load_results

    run_dir = tmp_path_factory.mktemp("run")
    line = json.dumps({**_record(), **changes})
    (run_dir / "metrics.jsonl").write_text(line + "\n" + line[:cut] + "\n")
    assert_no_internal_error(lambda: load_results(Path(run_dir)))
