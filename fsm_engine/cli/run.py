"""``fsm-engine run``: run a machine on scripted inputs and print its ticks."""

from __future__ import annotations

import argparse
from typing import Any

from ..codes import E502
from ..errors import Diagnostic, Location, ScriptError, clip
from ..interpreter import Interpreter
from ..loader import load_machine
from ..model import Machine
from ..providers import ScriptedInputs, random_from_spec
from ..providers.base import InputProvider
from ..providers.inputs import MAX_SECONDS, seconds_to_ms
from ..schema import shipped_file
from ._console import EXIT_OK, Console
from ._realtime import add_options, check_options, run_realtime, trace_plain_run
from ._tickwriters import make_writer

DEFAULT_MACHINE = "machines/obstacle_avoider.yaml"
DEFAULT_SCENARIO = "machines/scenarios/obstacle_avoider.csv"
DEFAULT_UNTIL_MS = 10_000


def register(subparsers: Any) -> None:
    """Add the ``run`` subcommand."""
    parser = subparsers.add_parser(
        "run",
        help="run a machine and print its ticks",
        description="Run a machine tick by tick on scripted inputs. Without FILE, runs the "
        "shipped obstacle-avoider on its demo scenario.",
    )
    parser.add_argument(
        "file",
        nargs="?",
        metavar="FILE",
        help="machine YAML file (default: the shipped obstacle_avoider)",
    )
    parser.add_argument(
        "--inputs",
        metavar="CSV",
        help="input script: header t,<input>...; each row holds from time t (s) "
        "on (default: the demo scenario without FILE, else the declared defaults)",
    )
    parser.add_argument(
        "--rng",
        default="disabled",
        metavar="SPEC",
        help="random values: disabled (declared values, the default), fixed:V, "
        "sequence:a,b,... (cycled) or seed:N",
    )
    length = parser.add_mutually_exclusive_group()
    length.add_argument(
        "--ticks", type=_non_negative_int, metavar="N", help="run N ticks after tick 0 (ticks 0..N)"
    )
    length.add_argument(
        "--until", metavar="SECONDS", help="run the ticks at times <= SECONDS (default: 10)"
    )
    parser.add_argument(
        "--format",
        choices=("table", "jsonl", "csv"),
        help="output: table (default on a terminal), jsonl (default otherwise), csv",
    )
    add_options(parser)
    parser.set_defaults(handler=handle)


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more: {value}")
    return value


def parse_seconds(text: str, option: str, most_s: int = MAX_SECONDS) -> int:
    """Seconds (``2.5``) as whole milliseconds, from 0 to ``most_s`` seconds; a
    :class:`ScriptError` (E502) for anything else. Every seconds option goes through here."""
    millis = seconds_to_ms(text, most_s)
    if millis is not None:
        return millis
    raise ScriptError(
        [
            Diagnostic(
                E502,
                f"{option} {clip(text)!r} is not a number of seconds from 0 to {most_s} "
                "in whole milliseconds",
                Location(option),
                hint="e.g. 12.5",
            )
        ]
    )


def _machine_and_inputs(
    args: argparse.Namespace,
) -> tuple[Machine, InputProvider | None, str]:
    if args.file is None:
        machine = load_machine(str(shipped_file(DEFAULT_MACHINE)))
        scenario = args.inputs if args.inputs is not None else str(shipped_file(DEFAULT_SCENARIO))
    else:
        machine = load_machine(args.file)
        scenario = args.inputs
    inputs = ScriptedInputs.from_csv(scenario, machine) if scenario is not None else None
    return machine, inputs, "defaults" if scenario is None else f"script:{scenario}"


def handle(args: argparse.Namespace, console: Console) -> int:
    """Run the machine and stream its ticks to stdout (and to ``--trace``)."""
    check_options(args)
    machine, inputs, inputs_label = _machine_and_inputs(args)
    rng = random_from_spec(args.rng)
    until = parse_seconds(args.until, "--until") if args.until is not None else None
    if until is None and args.ticks is None and not (args.realtime and args.wiring):
        until = DEFAULT_UNTIL_MS  # on the robot (--wiring) the run goes on until stopped
    kind = args.format or ("table" if console.out.isatty() else "jsonl")
    writer = make_writer(kind, console.out, machine)
    if args.realtime:
        return run_realtime(args, console, machine, inputs, rng, writer, (args.ticks, until),
                            inputs_label)
    interpreter = Interpreter(machine, inputs=inputs, rng=rng)
    snapshots = interpreter.run(args.ticks, until_ms=until)
    trace_plain_run(args, machine, snapshots, writer, inputs_label)
    return EXIT_OK
