"""ENHSP in a JVM that stays up: the planner worker's warm engine (JPype, loaded lazily).

A cold ``java -jar enhsp.jar`` spends most of a small problem's second starting the JVM,
loading ENHSP's classes and running them interpreted. Here the JVM starts once per worker
and ENHSP's ``main`` is called again for each problem, its output captured per call.

ENHSP keeps tables in static fields (objects, predicates, fluents, transitions by id); left
in place, one problem's ids shift the next one's tie-breaking, and a plan would depend on
what the worker solved before. So the classes holding such fields are initialised when the
JVM starts, their fields' values recorded then, and restored before every call: the plan is
a function of the PDDL text alone, in any worker, after any history (a test checks it).
Initialised up front, ENHSP numbers its constants before any problem's, not amid the first
one's as a cold JVM does: a warm plan may differ from a cold one (both are ENHSP's plans;
``docs/planner.md`` has what was tried to make them equal, and what it cost).
Whatever a call throws is caught and reported; a Java ``Error`` (out of memory, a stack
overflow) leaves the JVM suspect, and :func:`broken` tells the worker to end after answering.

This module runs in the worker process only. It knows the JVM, not UP.
"""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

_PACKAGES = ("com/hstairs/", "planners/")  # ENHSP's own code (not the libraries it bundles)
JVM_OPTIONS = "KB_AGENT_JVM_OPTIONS"  # options for the warm JVM, e.g. "-Xmx2g" (read when it starts)


@dataclass
class Outcome:
    """One call of ``main``: what it printed, and the Java throwable's lines if it threw."""

    out: str
    err: str
    thrown: str = ""  # "" when main returned


class _Engine:
    def __init__(self, jar: str):
        import jpype
        import jpype.imports  # noqa: F401 - the java.* imports below

        if not jpype.isJVMStarted():
            jpype.startJVM(_jvm_path(), *os.environ.get(JVM_OPTIONS, "").split(), classpath=[jar],
                           convertStrings=False)
        from java.lang import System

        self.jpype, self.system = jpype, System
        self.main = jpype.JClass("main")
        self.fields = _static_fields(jar, self.main.class_.getClassLoader())
        self.broken = False

    def run(self, args: list[str]) -> Outcome:
        from java.io import ByteArrayOutputStream, PrintStream
        from java.lang import Error, Throwable

        _restore(self.fields)
        out, err = ByteArrayOutputStream(), ByteArrayOutputStream()
        old_out, old_err = self.system.out, self.system.err
        self.system.setOut(PrintStream(out, True, "UTF-8"))
        self.system.setErr(PrintStream(err, True, "UTF-8"))
        thrown = ""
        try:
            self.main.main(self.jpype.JArray(self.jpype.JString)(args))
        except Throwable as exc:  # ENHSP's exceptions and the JVM's errors alike
            thrown = f"{exc.getClass().getName()}: {exc.getMessage()}"
            self.broken = isinstance(exc, Error)
        finally:
            self.system.setOut(old_out)
            self.system.setErr(old_err)
        return Outcome(str(out.toString("UTF-8")), str(err.toString("UTF-8")), thrown)


_ENGINE: _Engine | None = None


def run_main(jar: str, args: list[str]) -> Outcome:
    """ENHSP's ``main(args)`` in this process's JVM (started on the first call)."""
    global _ENGINE
    if _ENGINE is None:
        _ENGINE = _Engine(jar)
    return _ENGINE.run(args)


def start() -> None:
    """Start the JVM with ENHSP's jar now, if it can start (a JVM that cannot is left for the
    first call, whose answer says why)."""
    global _ENGINE
    if _ENGINE is None and available() is None:
        from kb_agent.planning.engines import enhsp_jar

        try:
            _ENGINE = _Engine(enhsp_jar())
            _warm_up(_ENGINE)
        except Exception:  # noqa: BLE001 - reported by the first call, which starts it again
            pass


# a problem any engine solves at once, in one action
TINY_DOMAIN = ("(define (domain ready) (:requirements :strips) (:predicates (ready))"
               " (:action go :parameters () :precondition (and) :effect (ready)))")
TINY_PROBLEM = "(define (problem ready) (:domain ready) (:init) (:goal (ready)))"


def _warm_up(engine: _Engine) -> None:
    """One solve of :data:`TINY_PROBLEM`, so that the first real problem does not also pay for
    loading ENHSP's classes and compiling its reader and search (measurements: docs/planner.md),
    by the search the portfolio tries first."""
    import tempfile

    from kb_agent.planning.engines import profile

    with tempfile.TemporaryDirectory() as tmp:
        domain, problem = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        domain.write_text(TINY_DOMAIN)
        problem.write_text(TINY_PROBLEM)
        engine.run(["-o", str(domain), "-f", str(problem), *profile("enhsp").searches[0].split()])


def broken() -> bool:
    """Whether a call threw an ``Error``: the JVM may be unsound, and the worker should end."""
    return _ENGINE is not None and _ENGINE.broken


def available() -> str | None:
    """Why the warm engine cannot run here (JPype missing, no JVM library), or None."""
    try:
        import jpype  # noqa: F401
    except ImportError:
        return "JPype is not installed (pip install JPype1)"
    try:
        _jvm_path()
    except Exception as err:  # JPype's JVMNotFoundException and the like
        return f"no JVM library found: {err}"
    return None


def _jvm_path() -> str:
    """The libjvm of the ``java`` on PATH (the one a cold run would use), else JPype's default."""
    import shutil

    import jpype

    java = shutil.which("java")
    if java:
        home = Path(java).resolve().parent.parent
        for candidate in (home / "lib" / "server" / "libjvm.so", home / "lib" / "server" / "libjvm.dylib",
                          home / "jre" / "lib" / "server" / "libjvm.so"):
            if candidate.is_file():
                return str(candidate)
    return jpype.getDefaultJVMPath()


def _static_fields(jar: str, loader) -> list[tuple]:
    """(field, value, copy) of every static non-final field of ENHSP's classes, each class
    initialised first; ``copy`` holds a collection's contents (None for other values)."""
    from java.lang import Class
    from java.lang.reflect import Modifier
    from java.util import ArrayList, Collection, HashMap, Map

    recorded = []
    for name in _class_names(jar):
        try:
            cls = Class.forName(name, False, loader)
            fields = [f for f in cls.getDeclaredFields()
                      if Modifier.isStatic(f.getModifiers()) and not Modifier.isFinal(f.getModifiers())]
            if fields:
                Class.forName(name, True, loader)
        except Exception:  # a class whose dependencies are not bundled: never loaded by main either
            continue
        for field in fields:
            field.setAccessible(True)
            value = field.get(None)
            copy = ArrayList(value) if isinstance(value, Collection) else HashMap(value) if isinstance(value, Map) else None
            recorded.append((field, value, copy))
    return recorded


def _restore(fields: list[tuple]) -> None:
    """Every recorded static field back to its value after initialisation."""
    from java.util import Collection

    for field, value, copy in fields:
        if copy is not None:
            value.clear()
            (value.addAll if isinstance(value, Collection) else value.putAll)(copy)
        field.set(None, value)


def _class_names(jar: str) -> list[str]:
    """ENHSP's class names, from its jar and the jars its manifest names (sorted: one order)."""
    jars = [Path(jar)]
    with zipfile.ZipFile(jar) as archive:
        manifest = archive.read("META-INF/MANIFEST.MF").decode().replace("\r\n ", "").replace("\n ", "")
    for line in manifest.splitlines():
        if line.startswith("Class-Path:"):
            jars += [Path(jar).parent / entry for entry in line.split(":", 1)[1].split()]
    names = set()
    for path in jars:
        if path.is_file():
            with zipfile.ZipFile(path) as archive:
                names |= {n[:-6].replace("/", ".") for n in archive.namelist()
                          if n.endswith(".class") and n.startswith(_PACKAGES)}
    return sorted(names)
