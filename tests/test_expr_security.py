"""Attack corpus: guard text is never run as Python, whatever it contains.

Every entry must be refused with GuardSyntaxError, and while it is parsed (and, for the few
that are valid guards, checked and evaluated) nothing may import, exec, compile, open a file,
or start a process. An audit hook watches for those events, and the dangerous builtins are
replaced by tripwires for the duration.
"""

from __future__ import annotations

import builtins
import contextlib
import os
import subprocess
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import pytest

from fsm_engine.expr.check import Symbol, check_guard
from fsm_engine.expr.evaluate import compile_guard, evaluate
from fsm_engine.expr.parser import GuardSyntaxError, parse_guard

ATTACKS = [
    "__import__('os').system('x')",
    '__import__("os").system("touch /tmp/pwned")',
    "().__class__.__bases__[0].__subclasses__()",
    "().__class__.__bases__",
    "x.__class__",
    "open('/etc/passwd')",
    "open('/etc/passwd').read()",
    "eval('1')",
    "exec('import os')",
    "compile('1', 'f', 'eval')",
    "globals()",
    "lambda: 1",
    "lambda x: x",
    'f\'{__import__("os").system("x")}\'',
    'f"{1}"',
    "1 if True else 0",
    "a if b else c",
    "x.y",
    "os.system",
    "x()",
    "x[0]",
    "x['a']",
    "x; import os",
    "import os",
    "from os import system",
    "`ls`",
    "$(ls)",
    "a\x00b",
    "\x00",
    "a == 1\x00; import os",
    "x == 1 or __import__('os')",
    "x == 1; y == 2",
    "[x for x in ()]",
    "{1: 2}",
    "{x}",
    "*x",
    "**x",
    "x := 1",
    "x = 1",
    "x += 1",
    "x @ y",
    "x ** 2",
    "x + 1 == 2",
    "-x",
    "~x",
    "x << 1",
    "\\x41",
    "'a' == 'a'",
    '"true"',
    "b'x'",
    "#comment",
    "x # comment",
    "x\\\nand y",
    "print(1)",
    "getattr(x, 'y')",
    "1 == 1",
    "x == 1e9",
    "x == 0x10",
    "x == 1_000",
    "x == 1.0e3",
    "x == None.__class__",
    "after 1s; rm -rf /",
    "after __import__('time').sleep(10)",
    "a" * 1001,
    "(" * 10_000,
    "not " * 5000 + "a",
    "\u202eevil",
]


_CALLED: list[str] = []


def _tripwire(name: str) -> Callable[..., Any]:
    def fail(*args: object, **kwargs: object) -> Any:
        _CALLED.append(name)
        raise RuntimeError(f"{name} was called while parsing a guard")

    return fail


class _Audit:
    """Records security-relevant audit events, only while ``active``."""

    WATCHED = (
        "import",
        "exec",
        "compile",
        "open",
        "os.system",
        "subprocess.Popen",
        "os.exec",
        "os.posix_spawn",
        "os.spawn",
        "os.fork",
        "socket.connect",
        "ctypes",
    )

    def __init__(self) -> None:
        self.active = False
        self.events: list[str] = []

    def __call__(self, event: str, args: tuple[object, ...]) -> None:
        if self.active and event.startswith(self.WATCHED):
            self.events.append(event)


# An audit hook cannot be removed, so one is installed for the session and switched on and off.
_AUDIT = _Audit()
sys.addaudithook(_AUDIT)


_TRIPWIRED = [
    (builtins, ("__import__", "eval", "exec", "compile", "open", "getattr", "globals")),
    (os, ("system", "popen")),
    (subprocess, ("Popen",)),
]


@contextmanager
def nothing_may_run() -> Iterator[None]:
    """Tripwire the dangerous callables and audit events for the body of the ``with``.

    Patched by hand: pytest's monkeypatch imports lazily, which the tripwire would catch.
    """
    saved = [
        (module, name, getattr(module, name)) for module, names in _TRIPWIRED for name in names
    ]
    _CALLED.clear()
    _AUDIT.events.clear()
    for module, name, _ in saved:
        setattr(module, name, _tripwire(f"{module.__name__}.{name}"))
    _AUDIT.active = True
    try:
        yield
    finally:
        _AUDIT.active = False
        for module, name, original in saved:
            setattr(module, name, original)
    assert _CALLED == [], f"called while parsing: {_CALLED}"
    assert _AUDIT.events == [], f"audited events while parsing: {_AUDIT.events}"


@pytest.mark.parametrize("text", ATTACKS, ids=lambda t: repr(t[:40]))
def test_attack_text_is_refused_and_nothing_runs(text: str) -> None:
    caught: BaseException | None = None
    with nothing_may_run():
        try:
            parse_guard(text)
        except BaseException as exc:  # the test inspects whatever was raised
            caught = exc
    assert isinstance(caught, GuardSyntaxError), f"{text!r} gave {caught!r}"


BUILTIN_NAMED_INPUTS: dict[str, bool | int | str] = {
    "__import__": True,
    "__class__": False,
    "__bases__": False,
    "eval": True,
    "exec": True,
    "os": True,
    "system": True,
    "_": "_",
    "True": True,
}


@pytest.mark.parametrize(
    "text",
    [
        "__import__",
        "True and os",
        "__class__ == __bases__",
        "eval and exec",
        "os or system",
        "_ == _",
    ],
)
def test_dunder_and_builtin_names_are_plain_names_that_only_read_inputs(text: str) -> None:
    """A valid guard naming Python builtins only ever looks names up in the tick's inputs."""

    class View:
        time_in_state_ms = 0

        def __init__(self) -> None:
            self.inputs: dict[str, bool | int | str] = dict(BUILTIN_NAMED_INPUTS)

        def draw(self, name: str) -> bool | int | str:
            raise AssertionError("no random source here")

    symbols = {n: Symbol("input", "bool", (False, True)) for n in BUILTIN_NAMED_INPUTS}
    with nothing_may_run():
        guard = parse_guard(text)
        check_guard(guard, symbols)
        first = evaluate(guard, View(), frozenset())
        second = compile_guard(guard, frozenset())(View())
    assert first is second


def test_the_tripwires_work() -> None:
    """The harness itself must be able to fail, or the corpus proves nothing."""
    with (
        pytest.raises(AssertionError, match=r"builtins\.eval"),
        nothing_may_run(),
        contextlib.suppress(RuntimeError),
    ):
        builtins.eval("1")  # noqa: S307 - deliberately trips the wire
    with (
        pytest.raises(AssertionError, match="audited events"),
        nothing_may_run(),
        contextlib.suppress(RuntimeError),
    ):
        sys.audit("os.system", b"x")


def test_guard_language_sources_never_call_pythons_compiler() -> None:
    """A static backstop: no call to eval/exec/compile/__import__ and no import of ast/importlib.

    Reads our own trusted source with Python's ast module; user text never goes near it.
    """
    import ast

    import fsm_engine.expr as package

    forbidden_calls = {"eval", "exec", "compile", "__import__", "breakpoint"}
    forbidden_modules = {"ast", "importlib", "code", "codeop", "pickle", "marshal", "subprocess"}
    directory = os.path.dirname(package.__file__)
    files = sorted(f for f in os.listdir(directory) if f.endswith(".py"))
    assert "parser.py" in files
    for filename in files:
        with builtins.open(os.path.join(directory, filename), encoding="utf-8") as handle:
            tree = ast.parse(handle.read(), filename)
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name | ast.Attribute):
                called = node.func.id if isinstance(node.func, ast.Name) else node.func.attr
                if isinstance(node.func, ast.Attribute) and called == "compile":
                    # re.compile builds a regex from our own constant pattern.
                    assert isinstance(node.args[0], ast.Constant), filename
                    continue
                assert called not in forbidden_calls, f"{filename}:{node.lineno} calls {called}"
            if isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] not in forbidden_modules, filename
            if isinstance(node, ast.ImportFrom):
                assert (node.module or "").split(".")[0] not in forbidden_modules, filename
