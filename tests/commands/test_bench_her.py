"""`kb-agent bench her` runs end to end on a tiny budget (its numbers are measured, not asserted)."""

from __future__ import annotations

import argparse
import re

from kb_agent.commands.bench import her as bench


def test_bench_prints_a_row_per_learner_and_n(capsys):
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    args = parser.parse_args(["--bits", "3", "--steps", "600", "--eval-episodes", "5", "--jobs", "1"])
    assert bench.run(args) == 0
    out = capsys.readouterr().out
    assert re.search(r"3 .*DQN", out) and re.search(r"3 .*HER", out)

