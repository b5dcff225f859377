"""`kb-agent list`: the shipped domains and novelties, and the methods, each with its one line.

A domain's name goes wherever a DOMAIN is asked for (``kb-agent plan NAME``), a novelty's to
``--novelty``, a method's to ``--method``. ``--json`` prints the same as one JSON document.
"""

from __future__ import annotations

import argparse
import json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON document instead of the lists")


def listing() -> dict[str, list[dict]]:
    """What is shipped and selectable: domains (with their world's description), novelties
    (with the world each patches and its description) and methods (the default marked)."""
    from kb_agent.agent.methods import DEFAULT_METHOD, METHODS
    from kb_agent.resources import domain_dir, shipped_domains, shipped_novelties
    from kb_agent.world import load_novelty, load_world

    domains = [{"name": name, "description": load_world(domain_dir(name)).description, "path": str(domain_dir(name))}
               for name in shipped_domains()]
    novelties = []
    for name in shipped_novelties():
        novelty = load_novelty(name)
        novelties.append({"name": name, "world": novelty.world, "description": novelty.description,
                          "path": novelty.source})
    methods = [{"name": m.name, "description": m.description, "default": m.name == DEFAULT_METHOD}
               for m in METHODS.values()]
    return {"domains": domains, "novelties": novelties, "methods": methods}


def run(args: argparse.Namespace) -> int:
    found = listing()
    if args.json:
        print(json.dumps(found, indent=2))
        return 0
    _section("domains (a DOMAIN argument)", [(d["name"], d["description"]) for d in found["domains"]])
    _section("novelties (--novelty NAME)", [(n["name"], f"[{n['world']}] {n['description']}")
                                           for n in found["novelties"]])
    _section("methods (--method NAME)", [(m["name"] + (" (default)" if m["default"] else ""), m["description"])
                                        for m in found["methods"]])
    return 0


def _section(title: str, rows: list[tuple[str, str]]) -> None:
    """A titled list, one ``name  description`` a line, the descriptions aligned."""
    width = max(len(name) for name, _ in rows)
    print(f"{title}:")
    for name, text in rows:
        print(f"  {name.ljust(width)}  {text}".rstrip())
