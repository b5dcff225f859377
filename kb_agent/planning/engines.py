"""What kb-agent knows of a planning engine beyond its UP name: one profile per engine.

Any one-shot planner UP has installed can plan (``--engine NAME``); an engine with no profile
here gets the plain one: its default search, no Java check, a process per call. ENHSP's
profile says which searches it tries in turn, which of them prune (their "no plan" proves
nothing), that it needs Java, and that it can run warm, in the worker's long-lived JVM.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass

JAVA_FIX = ("install Java 17+, e.g. 'apt-get install -y openjdk-17-jre-headless' (Debian/Ubuntu) "
            "or 'brew install openjdk@17' (macOS)")


@dataclass(frozen=True)
class EngineProfile:
    """How to ask one engine: its searches in the order tried on a timeout ("" is the
    engine's own default), the searches whose "unsolvable" is not believed, whether it needs
    Java, whether it may run in the warm JVM, and whether its plans are optimal."""

    name: str
    searches: tuple[str, ...] = ("",)
    incomplete: frozenset[str] = frozenset()
    needs_java: bool = False
    warm: bool = False
    optimal: bool = False


# ENHSP's searches, a portfolio as planning competitions run: greedy best-first with the MRP
# heuristic and helpful-action pruning (incomplete: its "no plan" is not believed), then
# without the pruning (complete), then with hadd. Which one a plateau traps depends on the
# order the actions are ground in; with the pruned search first the portfolio cost least of
# the six orders on 119 problems runs in four worlds asked, and none timed out (measured
# with `kb-agent bench searches`: docs/planner.md).
PROFILES: dict[str, EngineProfile] = {
    "enhsp": EngineProfile("enhsp", ("-planner sat-hmrph", "-planner sat-hmrp", "-planner sat-hadd"),
                           frozenset({"-planner sat-hmrph"}), needs_java=True, warm=True),
    "enhsp-opt": EngineProfile("enhsp-opt", needs_java=True, warm=True, optimal=True),
    "enhsp-any": EngineProfile("enhsp-any", needs_java=True),
}


def profile(engine: str) -> EngineProfile:
    """The engine's profile (the plain one for an engine kb-agent has none for)."""
    return PROFILES.get(engine, EngineProfile(engine))


def enhsp_jar() -> str:
    """The path of the ENHSP jar up-enhsp ships (what ``java -jar`` runs)."""
    from up_enhsp.enhsp_planner import ENHSP_JAR

    return ENHSP_JAR


def java_problem() -> str | None:
    """Why Java cannot run ENHSP here, or None when it can."""
    if shutil.which("java") is None:
        return f"java not found on PATH; the ENHSP planner needs Java 17+: {JAVA_FIX}"
    try:
        out = subprocess.run(["java", "-version"], capture_output=True, text=True, timeout=20).stderr
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"java does not run ({err}): {JAVA_FIX}"
    version = out.split('"')[1] if '"' in out else ""
    major = version.split(".")[1] if version.startswith("1.") else version.split(".")[0]
    if not major.isdigit() or int(major) < 17:
        return f"java {version or '?'} found, the ENHSP planner needs Java 17+: {JAVA_FIX}"
    return None
