"""kb-agent: symbolic-first, knowledge-based agents that keep working when their world changes.

The KnowledgeBase (:mod:`kb_agent.kb`) is the centre; planning, the world, the agent and
the learners all point at it. Importing this package loads nothing heavy.
"""

import functools

__version__ = "0.1.0"


@functools.lru_cache(maxsize=1)
def version() -> str:
    """kb-agent's version and, in a git checkout of it, the commit (and whether kb_agent/
    differs from it): what a run log, a report or a benchmark says made its numbers. Asked of
    git once per process (a report of many runs asked it three times a run): the code running
    is the code imported, whatever is committed since."""
    import subprocess
    from pathlib import Path

    package = Path(__file__).resolve().parent

    def git(*command: str) -> subprocess.CompletedProcess:
        return subprocess.run(["git", "-C", str(package.parent), *command], capture_output=True, text=True, timeout=10)

    try:
        top, commit = git("rev-parse", "--show-toplevel"), git("rev-parse", "--short", "HEAD")
        changed = git("diff", "--quiet", "HEAD", "--", "kb_agent").returncode == 1
    except (OSError, subprocess.SubprocessError):
        return __version__
    if top.returncode or commit.returncode or Path(top.stdout.strip()).resolve() != package.parent:
        return __version__  # installed, not a checkout (or inside some other repository)
    return f"{__version__} (git {commit.stdout.strip()}{', kb_agent/ changed' if changed else ''})"
