"""``fsm-engine run``: run a machine on scripted inputs and print its ticks.

The plain (virtual-clock) run loop is here; ``--realtime`` hands over to :mod:`._realtime`.
Heavy modules are imported in :func:`handle`, so registering the command costs nothing.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from ..codes import E503
from ._console import EXIT_OK, EXIT_RUN_FAILED, Console
from ._options import (
    MAX_DEADLINE_S,
    RNG_FORMS,
    default_machine_file,
    non_negative_int,
    parse_seconds,
)

if TYPE_CHECKING:
    from ..interpreter import Snapshot
    from ..model import Machine
    from ..providers.base import InputProvider
    from ..trace import TraceWriter
    from ._tickwriters import TickWriter

DEFAULT_SCENARIO = "machines/scenarios/obstacle_avoider.csv"
DEFAULT_UNTIL_MS = 10_000
REALTIME_ONLY = ("wiring", "input_deadline", "overrun_limit", "policy", "resume_after")
"""Options that mean something only with ``--realtime``: refused without it."""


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
        help=f"the RNG of the random sources: {RNG_FORMS} (disabled, the default: each "
        "takes its declared disabled value; sequence is cycled)",
    )
    length = parser.add_mutually_exclusive_group()
    length.add_argument(
        "--ticks", type=non_negative_int, metavar="N", help="run N ticks after tick 0 (ticks 0..N)"
    )
    length.add_argument(
        "--until", metavar="SECONDS", help="run the ticks at times <= SECONDS (default: 10)"
    )
    parser.add_argument(
        "--format",
        choices=("table", "jsonl", "csv"),
        help="output: table (default on a terminal), jsonl (default otherwise), csv",
    )
    group = parser.add_argument_group("real time and traces")
    group.add_argument("--realtime", action="store_true",
                       help="tick by the wall clock at the machine's period; Ctrl-C, SIGTERM, "
                       "SIGHUP or SIGPIPE stops with the safe outputs")
    group.add_argument("--wiring", metavar="YAML",
                       help="with --realtime: read inputs from and drive outputs on the GPIO pins "
                       "of this wiring file (needs robot-fsm-engine[gpio])")
    group.add_argument("--trace", metavar="FILE",
                       help="also write a JSONL trace (header, one line per tick) to FILE")
    group.add_argument("--policy", choices=("stop", "hold-safe"),
                       help="with --realtime, after a fault: stop (default), or hold-safe until "
                       "inputs are sane for --resume-after ticks")
    group.add_argument("--resume-after", type=int, metavar="N",
                       help="with --policy hold-safe: sane ticks in a row before resuming "
                       "(default 10)")
    group.add_argument("--input-deadline", metavar="SECONDS",
                       help="with --realtime: a read slower than this is a fault (default: half "
                       f"a tick; at most {MAX_DEADLINE_S})")
    group.add_argument("--overrun-limit", metavar="SECONDS",
                       help="with --realtime: outputs ready later than this after the tick's "
                       f"deadline are a fault (default: one tick; at most {MAX_DEADLINE_S})")
    parser.set_defaults(handler=handle)


def _refuse_realtime_options(args: argparse.Namespace) -> None:
    from ..errors import Diagnostic, Location, ScriptError

    if args.realtime:
        return
    for option in REALTIME_ONLY:
        if getattr(args, option) is not None:
            name = "--" + option.replace("_", "-")
            raise ScriptError([Diagnostic(E503, f"{name} needs --realtime", Location(name),
                                          hint=f"fsm-engine run --realtime {name} ...")])


def _machine_and_inputs(
    args: argparse.Namespace,
) -> tuple[Machine, InputProvider | None, str]:
    from ..documents import shipped_file
    from ..loader import load_machine
    from ..providers import ScriptedInputs

    machine = load_machine(default_machine_file(args.file))
    scenario = args.inputs
    if args.file is None and scenario is None:
        scenario = str(shipped_file(DEFAULT_SCENARIO))
    inputs = ScriptedInputs.from_csv(scenario, machine) if scenario is not None else None
    return machine, inputs, "defaults" if scenario is None else f"script:{scenario}"


def trace_providers(args: argparse.Namespace, inputs_label: str) -> dict[str, Any]:
    """The ``providers`` object of the trace header: inputs, rng, clock, policy."""
    return {"inputs": inputs_label, "rng": args.rng,
            "clock": "monotonic" if args.realtime else "virtual",
            "policy": (args.policy or "stop") if args.realtime else None}


def input_files(args: argparse.Namespace, machine: Machine) -> list[str | None]:
    """The files ``run`` reads: an output must not be written over any of them."""
    return [machine.source, args.inputs, args.wiring]


def handle(args: argparse.Namespace, console: Console) -> int:
    """Run the machine and stream its ticks to stdout (and to ``--trace``)."""
    from ..interpreter import Interpreter
    from ._options import rng_for
    from ._signals import stop_on_signals
    from ._tickwriters import make_writer

    _refuse_realtime_options(args)
    machine, inputs, inputs_label = _machine_and_inputs(args)
    rng = rng_for(args.rng, machine)
    until = parse_seconds(args.until, "--until") if args.until is not None else None
    if until is None and args.ticks is None and not (args.realtime and args.wiring):
        until = DEFAULT_UNTIL_MS  # on the robot (--wiring) the run goes on until stopped
    if args.trace is not None:
        from ..output import refuse_input

        refuse_input(args.trace, input_files(args, machine), "trace")
    kind = args.format or ("table" if console.out.isatty() else "jsonl")
    writer = make_writer(kind, console.out, machine)
    providers = trace_providers(args, inputs_label)
    if args.realtime:
        from ._realtime import run_realtime

        return run_realtime(args, console, machine, inputs, rng, writer, (args.ticks, until),
                            providers)
    with stop_on_signals():
        interpreter = Interpreter(machine, inputs=inputs, rng=rng)
        return _plain_run(args, console, machine, interpreter.run(args.ticks, until_ms=until),
                          writer, providers)


def _plain_run(args: argparse.Namespace, console: Console, machine: Machine,
               snapshots: Iterator[Snapshot], writer: TickWriter,
               providers: dict[str, Any]) -> int:
    """Write ``snapshots`` to ``writer`` and to ``--trace``; the trace's end record says why the
    run ended: ``done``, ``final`` (a final state), the signal that stopped it, or the output
    that could not be written."""
    import signal

    from ..trace import TraceWriter
    from ._signals import SignalStop

    trace: TraceWriter | None = (TraceWriter.open(args.trace, machine, providers)
                                 if args.trace else None)
    reason = "done"
    failure: str | None = None
    try:
        for snapshot in snapshots:
            try:
                writer.write(snapshot)
            except BrokenPipeError:
                reason = "SIGPIPE"  # `run | head`: the reader is gone; main() exits quietly
                raise
            except OSError as exc:
                failure = f"cannot write the ticks to stdout: {exc.strerror or exc}"
                reason = "output-error"
                break
            if trace is not None:
                try:
                    trace.tick(snapshot)
                except OSError as exc:
                    failure = f"cannot write the trace {args.trace}: {exc.strerror or exc}"
                    reason = "trace-error"  # the end record is still tried: it may fit
                    break
            if snapshot.final:
                reason = "final"  # S16: the run ends at the tick that enters a final state
        if failure is None:
            writer.close()
    except KeyboardInterrupt:
        reason = "SIGINT"
    except SignalStop as stop:
        reason = stop.name
    finally:
        if trace is not None:
            trace.close_quietly(reason=reason)
    if failure is not None:
        console.error(failure)
        return EXIT_RUN_FAILED
    if reason not in ("done", "final"):
        console.error(f"interrupted by {reason}")
        return 128 + int(signal.Signals[reason])
    return EXIT_OK
