"""Option values shared by several commands: seconds, counts, ``--rng``, the default machine.

Kept free of heavy imports (no loader, no YAML, no jsonschema): every command module imports
this at start-up, before argparse knows which command runs.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ..codes import E502, E541
from ..errors import Diagnostic, Location, ScriptError

if TYPE_CHECKING:
    from ..model import Machine
    from ..providers.random import RandomSpecProvider

DEFAULT_MACHINE = "machines/obstacle_avoider.yaml"
"""The shipped machine ``run`` and ``simulate`` use without FILE."""

RNG_FORMS = "disabled, fixed:V, sequence:a,b,... or seed:N"

MAX_DEADLINE_S = 60
"""Most seconds ``--input-deadline`` and ``--overrun-limit`` accept (E502): a read allowed to
hang longer leaves the motors on their last command for that long."""

SIMULATED_SECONDS_HELP = "at most 3600"
"""How ``simulate --help`` states :data:`fsm_engine.sim.MAX_SIMULATED_SECONDS` without importing
the simulator at start-up (a test holds the two equal)."""


def non_negative_int(text: str) -> int:
    """argparse type: a whole number >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more: {value}")
    return value


def parse_seconds(text: str, option: str, most_s: int | None = None) -> int:
    """Seconds (``2.5``) as whole milliseconds, from 0 to ``most_s`` seconds (default
    :data:`fsm_engine.providers.inputs.MAX_SECONDS`); a :class:`ScriptError` (E502) for anything
    else. Every seconds option goes through here."""
    from ..errors import clip
    from ..providers.inputs import MAX_SECONDS, seconds_to_ms

    most = MAX_SECONDS if most_s is None else most_s
    millis = seconds_to_ms(text, most)
    if millis is not None:
        return millis
    raise ScriptError([Diagnostic(
        E502, f"{option} {clip(text)!r} is not a number of seconds from 0 to {most} in whole "
        "milliseconds", Location(option), hint="e.g. 12.5")])


def default_machine_file(file: str | None) -> str:
    """``file``, or the shipped obstacle-avoider's path when it is ``None``."""
    if file is not None:
        return file
    from ..documents import shipped_file

    return str(shipped_file(DEFAULT_MACHINE))


def rng_for(spec: str, machine: Machine, option: str = "--rng") -> RandomSpecProvider:
    """The RNG ``spec`` names, checked against ``machine``'s random sources before tick 0.

    Raises:
        ScriptError: E501 for a spec of none of the forms; E541 for a ``fixed``/``sequence``
            value that no random source of ``machine`` can take.
    """
    from ..providers.random import random_from_spec, undeclared_values

    rng = random_from_spec(spec, source=option)
    problem = undeclared_values(rng, machine)
    if problem is not None:
        raise ScriptError([Diagnostic(E541, f"{option} {spec}: {problem}", Location(option),
                                      hint=f"use {RNG_FORMS} with declared values")])
    return rng
