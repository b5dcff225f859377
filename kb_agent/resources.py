"""The shipped domains and novelties, found as package data wherever kb-agent is installed.

A domain or novelty is named by a path (a folder with ``domain.pddl``, a ``.yaml`` file) or
by a bare name of a shipped one (``pogostick``, ``axe_to_break``). In a source checkout,
``domains/`` and ``novelties/`` at the top are links to the same folders, so the paths the
docs show (``domains/pogostick``) work from there, and from anywhere else as names.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from kb_agent.errors import SourceError

DATA = Path(str(files("kb_agent") / "data"))
DOMAINS, NOVELTIES = DATA / "domains", DATA / "novelties"


def shipped_domains() -> list[str]:
    return sorted(p.name for p in DOMAINS.iterdir() if (p / "domain.pddl").is_file())


def shipped_novelties() -> list[str]:
    return sorted(p.stem for p in NOVELTIES.glob("*.yaml"))


def domain_dir(name_or_path: str | Path) -> Path:
    """The folder of a domain: a path as given when it exists, else the shipped domain of that
    name (``pogostick``, or ``domains/pogostick`` as the docs write it)."""
    path = Path(name_or_path)
    if path.exists():
        return path
    shipped = DOMAINS / path.name
    if (len(path.parts) == 1 or path.parent.name == "domains") and (shipped / "domain.pddl").is_file():
        return shipped
    raise SourceError(f"no such domain folder; shipped domains: {', '.join(shipped_domains())}", file=str(path))


def novelty_file(name_or_path: str | Path) -> Path:
    """The file of a novelty: a bare name is a shipped novelty (``axe_to_break``); a path
    (``my/novelty.yaml``) is taken as given, except ``novelties/<name>.yaml`` as the docs
    write it, which is the shipped one where no such file exists."""
    text = str(name_or_path)
    path = Path(text)
    if not (text.endswith((".yaml", ".yml")) or "/" in text):
        if not (NOVELTIES / f"{text}.yaml").is_file():
            raise SourceError(f"no such novelty; shipped novelties: {', '.join(shipped_novelties())} "
                              "(or give the path of a .yaml file)", file=text)
        return NOVELTIES / f"{text}.yaml"
    shipped = NOVELTIES / path.name
    if not path.exists() and path.parent.name == "novelties" and shipped.is_file():
        return shipped
    return path  # whoever reads it says when it is missing, naming it as the user wrote it
