"""The world's command-line hooks: `kb-agent play` and `kb-agent bench env`."""

from __future__ import annotations

import io

from world_helpers import ROOT, make
from kb_agent import cli
from kb_agent.world import play


def test_play_runs_a_scripted_sequence(capsys):
    code = cli.main(["play", str(ROOT / "domains/pogostick"), "--novelty", "axe_to_break", "--seed", "2",
                     "--actions", "approach axe; break; select axe"])
    out = capsys.readouterr().out
    assert code == 0 and "a axe" in out and "selected 'axe'" in out and out.count("action_effect True") == 4


def test_play_records_the_episode(tmp_path, capsys):
    gif = tmp_path / "episode.gif"
    code = cli.main(["play", str(ROOT / "domains/bakery"), "--actions", "approach wheat; harvest",
                     "--record", str(gif)])
    assert code == 0 and gif.stat().st_size > 0 and "episode saved" in capsys.readouterr().out


def test_play_refuses_unknown_action(capsys):
    code = cli.main(["play", str(ROOT / "domains/bakery"), "--actions", "fly"])
    assert code == 2 and "unknown action 'fly'" in capsys.readouterr().err  # bad input: on stderr


def test_play_interactive_loop():
    env = make("bakery", render_mode="ansi")
    env.reset(seed=0)
    out = io.StringIO()
    assert play.interact(env, io.StringIO("?\napproach wheat\n0\nreset\nquit\n"), out) == 0
    text = out.getvalue()
    assert "0:forward" in text and "approach wheat -> reward" in text and "forward -> reward" in text


def test_play_says_an_unknown_action_on_stderr(capsys):
    env = make("bakery", render_mode="ansi")
    env.reset(seed=0)
    out = io.StringIO()
    assert play.interact(env, io.StringIO("fly\nquit\n"), out) == 0
    assert "unknown action 'fly'" in capsys.readouterr().err and "unknown" not in out.getvalue()


def test_bench_prints_figures(capsys):
    assert cli.main(["bench", "env", "--steps", "2000", "--envs", "2", "--resets", "20"]) == 0
    out = capsys.readouterr().out
    assert "steps/s" in out and "SyncVectorEnv x2" in out and "reset:" in out
