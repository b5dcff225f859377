"""The shipped domains, novelties and curricula, found as package data wherever kb-agent is
installed.

A domain or novelty is named by a path (a folder with ``domain.pddl``, a ``.yaml`` file) or
by a bare name of a shipped one (``pogostick``, or a file stem of ``novelties/``); a novelty's name is looked
up in the domain folder's own ``novelties/`` first (:data:`NOVELTY_RULE`). In a source checkout,
``domains/`` and ``novelties/`` at the top are links to the same folders, so the paths the
docs show (``domains/pogostick``) work from there, and from anywhere else as names.
"""

from __future__ import annotations

import os
import re
from importlib.resources import files
from pathlib import Path

from kb_agent.errors import SourceError

DATA = Path(str(files("kb_agent") / "data"))
DOMAINS, NOVELTIES, CURRICULA = DATA / "domains", DATA / "novelties", DATA / "curricula"
DEFAULT_CURRICULUM = CURRICULA / "paper.yaml"  # what demo and bench agent run without --novelty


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


NOVELTY_RULE = (
    "a novelty: a path when it holds a '/' or ends in .yaml (.yml), or names a file here that no "
    "novelty is named after; else a novelty's name, looked up in the domain folder's own novelties/ "
    "first, then among the shipped ones (a name both of a file here and of a novelty is refused "
    "as ambiguous: write ./NAME for the file)")


def is_novelty_path(text: str) -> bool:
    """Whether a novelty argument is written as a path (a separator or a YAML suffix), not a name."""
    return text.endswith((".yaml", ".yml")) or "/" in text or os.sep in text


def novelty_name(text: str) -> str:
    """The name a novelty argument gives its stage (knowledge folder, provenance): a path's file
    stem, or the name, with every character but letters, digits, ``_`` and ``-`` made ``_`` so
    it is one safe folder name (no separator, no ``..``)."""
    name = Path(text).stem if is_novelty_path(text) else text
    return re.sub(r"[^A-Za-z0-9_-]", "_", name) or "_"


def local_novelties(domain: str | Path | None) -> Path | None:
    """A domain folder's own ``novelties/`` folder, where it has one."""
    folder = None if domain is None else Path(domain) / "novelties"
    return folder if folder is not None and folder.is_dir() else None


def novelty_file(name_or_path: str | Path, domain: str | Path | None = None) -> Path:
    """The file of a novelty, by :data:`NOVELTY_RULE`: a path is taken as given (except
    ``novelties/<name>.yaml`` as the docs write it, which is the shipped one where no such file
    exists); a name is ``<domain>/novelties/<name>.yaml`` when there is one, else the shipped
    novelty of that name. ``domain`` is the domain folder of the run, if any."""
    text = str(name_or_path)
    if not text.strip():
        raise SourceError("expected a novelty's name or the path of a .yaml file, got an empty name",
                          file=repr(text))
    local = local_novelties(domain)
    folders = [folder for folder in (local, NOVELTIES) if folder is not None]
    named = [folder / f"{Path(text).stem if is_novelty_path(text) else text}.yaml" for folder in folders]
    found = next((path for path in named if path.is_file()), None)
    if is_novelty_path(text):
        return _novelty_path(text, found)
    if Path(text).is_file():
        if found is not None:
            raise SourceError(f"ambiguous: a file here and a novelty ({found}) have this name; "
                              f"write ./{text} for the file", file=text)
        return Path(text)
    if found is None:
        own = f" in {local}/ ({', '.join(sorted(p.stem for p in local.glob('*.yaml')))})" if local is not None else ""
        raise SourceError(f"no such novelty{own}; shipped novelties: {', '.join(shipped_novelties())} "
                          "(or give the path of a .yaml file)", file=text)
    return found


def _novelty_path(text: str, named: Path | None) -> Path:
    """A novelty given as a path; ``named`` is the novelty its file stem names, if any."""
    path = Path(text)
    if path.exists():
        return path
    if path.parent == Path("novelties") and (NOVELTIES / path.name).is_file():
        return NOVELTIES / path.name
    if named is not None:  # a name written as a path by mistake: say how to give the name
        raise SourceError(f"file not found (taken as a path: it holds a '/' or ends in .yaml; the "
                          f"novelty {named} is given by its name alone, {path.stem})", file=text)
    return path  # whoever reads it says when it is missing, naming it as the user wrote it
