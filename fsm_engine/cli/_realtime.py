"""The real-time half of ``fsm-engine run``: ``--realtime``, ``--wiring``, ``--trace``.

Without ``--wiring`` the run is paced by the wall clock and its outputs are printed (the printed
stream stands in for the actuators); with it, inputs and outputs are gpiozero pins. Either way
SIGINT/SIGTERM end the run with the safe outputs applied and printed last.
"""

from __future__ import annotations

import argparse
import dataclasses
import signal
from collections.abc import Iterator, Mapping
from contextlib import ExitStack, contextmanager
from typing import Any

from ..codes import E503, E620
from ..errors import Diagnostic, Location, ScriptError
from ..interpreter import Snapshot
from ..model import Machine
from ..providers.base import InputProvider, OutputProvider, RandomProvider
from ..realtime import Policy, RealtimeRunner, RunReport, TickRecord, handle_signals
from ..trace import TraceWriter
from ._console import EXIT_OK, EXIT_RUN_FAILED, Console
from ._tickwriters import TickWriter

__all__ = ["MAX_DEADLINE_S", "add_options", "check_options", "run_realtime", "trace_plain_run"]


def add_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--realtime``, ``--wiring``, ``--trace`` and the fail-safe options to ``run``."""
    group = parser.add_argument_group("real time and traces")
    group.add_argument("--realtime", action="store_true",
                       help="tick by the wall clock at the machine's period; Ctrl-C or SIGTERM "
                       "stops with the safe outputs")
    group.add_argument("--wiring", metavar="YAML",
                       help="with --realtime: read inputs from and drive outputs on the GPIO pins "
                       "of this wiring file (needs robot-fsm-engine[gpio])")
    group.add_argument("--trace", metavar="FILE",
                       help="also write a JSONL trace (header, one line per tick) to FILE")
    group.add_argument("--policy", choices=[p.value for p in Policy], default="stop",
                       help="after a fault: stop (default), or hold-safe until inputs are sane "
                       "for --resume-after ticks")
    group.add_argument("--resume-after", type=int, default=10, metavar="N",
                       help="hold-safe: sane ticks in a row before resuming (default 10)")
    group.add_argument("--input-deadline", metavar="SECONDS",
                       help="a read slower than this is a fault (default: half a tick)")
    group.add_argument("--overrun-limit", metavar="SECONDS",
                       help="outputs ready later than this after the tick's deadline are a fault "
                       "(default: one tick)")


def _providers(args: argparse.Namespace, inputs_label: str) -> dict[str, Any]:
    return {"inputs": inputs_label, "rng": args.rng,
            "clock": "monotonic" if args.realtime else "virtual",
            "policy": args.policy if args.realtime else None}


def trace_plain_run(args: argparse.Namespace, machine: Machine, snapshots: Iterator[Snapshot],
                    writer: TickWriter, inputs_label: str) -> None:
    """Write ``snapshots`` to ``writer`` and, with ``--trace``, to the trace file."""
    trace = TraceWriter.open(args.trace, machine, _providers(args, inputs_label)) \
        if args.trace else None
    reason = "done"
    try:
        for snapshot in snapshots:
            writer.write(snapshot)
            if trace is not None:
                trace.tick(snapshot)
            if snapshot.final:
                reason = "final"
    finally:
        writer.close()
        if trace is not None:
            trace.close(reason=reason)


def _safe_outputs(machine: Machine, wired: bool, console: Console) -> Mapping[str, str]:
    if machine.safe_outputs is not None:
        return machine.safe_outputs
    if wired:
        raise ScriptError([Diagnostic(
            E620, f"machine {machine.name!r} declares no safe_outputs; refusing to drive "
            "hardware without them", Location(machine.source),
            hint="add e.g. safe_outputs: {Left_motor: Stop, Right_motor: Stop}")])
    initial = machine.state(machine.initial).outputs
    console.err.write(f"fsm-engine: warning: {machine.name} declares no safe_outputs; using the "
                      f"initial state's outputs ({', '.join(initial.values())}) as safe\n")
    return initial


MAX_DEADLINE_S = 60
"""Most seconds ``--input-deadline`` and ``--overrun-limit`` accept (E502): a read allowed to
hang longer leaves the motors on their last command for that long."""


def _seconds_ms(text: str | None, option: str) -> float | None:
    from .run import parse_seconds

    return None if text is None else float(parse_seconds(text, option, MAX_DEADLINE_S))


class _Sink:
    """Prints each tick (with the outputs actually applied) and writes the trace."""

    def __init__(self, writer: TickWriter, trace: TraceWriter | None) -> None:
        self.writer = writer
        self.trace = trace
        self.last: Snapshot | None = None

    def __call__(self, record: TickRecord) -> None:
        shown = dataclasses.replace(record.snapshot, outputs=record.applied)
        self.last = shown
        self.writer.write(shown)
        if self.trace is not None:
            self.trace.tick(record.snapshot, [f.record() for f in record.faults],
                            wall_tick=record.tick, late_ms=round(record.late_ms, 3),
                            applied=dict(record.applied), stepped=record.stepped,
                            holding=record.holding)

    def finish(self, report: RunReport) -> None:
        if self.last is not None:
            self.writer.write(dataclasses.replace(self.last, outputs=report.final_outputs))
        self.writer.close()
        if self.trace is not None:
            self.trace.close(reason=report.reason, final_outputs=dict(report.final_outputs),
                             report=_report_record(report))


def _report_record(report: RunReport) -> dict[str, Any]:
    return {"ticks": report.ticks, "steps": report.steps, "overruns": report.overruns,
            "lateness_ms": dataclasses.asdict(report.lateness),
            "faults": [f.record() for f in report.faults]}


@contextmanager
def _gpio(args: argparse.Namespace, machine: Machine) -> Iterator[
        tuple[InputProvider, OutputProvider]]:
    from ..gpio import GpioInputs, GpioOutputs
    from ..wiring import load_wiring

    wiring = load_wiring(args.wiring, machine)
    with ExitStack() as stack:
        inputs = GpioInputs(wiring)
        stack.callback(inputs.close)
        outputs = GpioOutputs(wiring)
        stack.callback(outputs.close)
        yield inputs, outputs


def run_realtime(args: argparse.Namespace, console: Console, machine: Machine,
                 inputs: InputProvider | None, rng: RandomProvider, writer: TickWriter,
                 until: tuple[int | None, int | None], inputs_label: str) -> int:
    """Run ``machine`` in real time; report lateness and faults on stderr; return the status."""
    safe = _safe_outputs(machine, args.wiring is not None, console)
    with ExitStack() as stack:
        actuators: list[OutputProvider] = []
        if args.wiring is not None:
            inputs, gpio_outputs = stack.enter_context(_gpio(args, machine))
            actuators.append(gpio_outputs)
            inputs_label = f"gpio:{args.wiring}"
        trace = TraceWriter.open(args.trace, machine, _providers(args, inputs_label)) \
            if args.trace else None
        sink = _Sink(writer, trace)
        runner = RealtimeRunner(
            machine, inputs=inputs, rng=rng, outputs=actuators, safe_outputs=safe,
            policy=args.policy, resume_after=args.resume_after,
            input_deadline_ms=_seconds_ms(args.input_deadline, "--input-deadline"),
            overrun_limit_ms=_seconds_ms(args.overrun_limit, "--overrun-limit"), on_tick=sink)
        with handle_signals(runner):
            report = runner.run(until[0], until_ms=until[1])
        sink.finish(report)
    for line in report.lines():
        console.err.write(line + "\n")
    if report.reason == "fault":
        return EXIT_RUN_FAILED
    if report.reason in ("SIGINT", "SIGTERM"):
        return 128 + int(signal.Signals[report.reason])
    return EXIT_OK


def check_options(args: argparse.Namespace) -> None:
    """Refuse real-time options without ``--realtime``."""
    if args.realtime:
        if args.resume_after < 1:
            raise ScriptError([Diagnostic(E503, "--resume-after must be at least 1",
                                          Location("--resume-after"))])
        # Refused here, before any file is opened or tick 0 runs; run_realtime reads them again.
        _seconds_ms(args.input_deadline, "--input-deadline")
        _seconds_ms(args.overrun_limit, "--overrun-limit")
        return
    for option in ("wiring", "input_deadline", "overrun_limit"):
        if getattr(args, option) is not None:
            name = "--" + option.replace("_", "-")
            raise ScriptError([Diagnostic(E503, f"{name} needs --realtime", Location(name),
                                          hint=f"fsm-engine run --realtime {name} ...")])
