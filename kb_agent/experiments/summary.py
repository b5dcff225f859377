"""A run's table in the terminal: a row per stage, fitted to the terminal's width, the learned
operators listed under it (the HTML page of runs: :mod:`report`)."""

from __future__ import annotations

from kb_agent.experiments.rundir import backward_transfer, kept
from kb_agent.experiments.runner import StageResult


def print_summary(results: list[StageResult], forgetting: dict[str, float] | None = None) -> None:
    """The run's table, a row per stage; ``forgetting`` (``forgetting.json``): the success of
    the KB the curriculum ended with back in each earlier stage's world, its own column."""
    from rich.table import Table

    from kb_agent.terminal import console

    methods = sorted({r.method for r in results})
    one = len(methods) == 1
    table = Table(title="knowledge growth, stage by stage" + (f" ({methods[0]})" if one else ""),
                  caption="jump: success at the novelty before learning; RL: env steps of them RL; eval: "
                          f"success after, learning off ({_episodes(results)} episodes); kept: the final KB's "
                          "success in that stage's world")
    columns = ["stage", *([] if one else ["method"]), "jump", "env steps", "RL", "recovered", "eval", "kept",
               "operators", "learned", "time"]
    for column in columns:
        table.add_column(column, no_wrap=True, justify="left" if column in ("stage", "method") else "right")
    for r in results:
        jump = "-" if r.jump_start is None else f"{r.jump_start:.2f}"
        table.add_row(r.stage, *([] if one else [r.method]), jump, f"{r.env_steps:,}", f"{r.learning_steps:,}",
                      "yes" if r.recovered else "NO", f"{r.eval_success:.2f}",
                      kept_here(r, forgetting), str(r.operators), str(len(dict.fromkeys(r.learned))),
                      f"{r.wall_time:.0f} s")
    out = console()
    out.print(table)
    bwt = backward_transfer(results, forgetting)
    if bwt is not None and one:
        out.print(f"backward transfer {bwt:+.2f}: the final KB in each earlier world less that world's own evaluation")
    for r in results:  # the names below the table: in a column they would wrap letter by letter
        if r.learned:
            out.print(f"[bold]{r.stage}[/] learned: {learned_once(r)}")


def _episodes(results: list[StageResult]) -> str:
    """The evaluation episodes of the stages: one number, or each stage's in turn."""
    counts = list(dict.fromkeys(r.eval_episodes for r in results))
    return "/".join(map(str, counts))


def kept_here(r: StageResult, forgetting: dict[str, float] | None) -> str:
    """:func:`kept` as a table shows it ("-" where it was not measured)."""
    value = kept(r, forgetting)
    return "-" if value is None else f"{value:.2f}"


def transfer_matrix(results: list[StageResult], forgetting: dict[str, float] | None) -> list[list[float | None]]:
    """What a run measured of each stage's KB (a row) in each stage's world (a column), learning
    off: on the diagonal the stage's own evaluation; just right of it the next stage's
    jump-start (the KB it began with, this stage's); in the last row the final KB back in each
    earlier world (``forgetting.json``). None where nothing was measured."""
    matrix: list[list[float | None]] = [[None] * len(results) for _ in results]
    for i, r in enumerate(results):
        matrix[i][i] = r.eval_success
        if i + 1 < len(results):
            matrix[i][i + 1] = results[i + 1].jump_start
    for j, r in enumerate(results[:-1]):
        matrix[-1][j] = kept(r, forgetting)
    return matrix


def learned_once(r: StageResult) -> str:
    """The operators a stage learned, each once (one refined later is learned again)."""
    return ", ".join(dict.fromkeys(r.learned)) or "-"
