"""The real-time half of ``fsm-engine run``: ``--realtime``, with ``--wiring`` and ``--trace``.

Without ``--wiring`` the run is paced by the wall clock and its outputs are printed (the printed
stream stands in for the actuators); with it, inputs and outputs are gpiozero pins. Whatever
ends the run — its length, a fault, SIGINT, SIGTERM, SIGHUP, SIGPIPE, stdout or the trace
failing — the safe outputs are applied and printed last and the trace's end record says why.
Imported only when ``run --realtime`` runs; never imports another command module.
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
from ..realtime import RealtimeRunner, RunReport, TickRecord, handle_signals
from ..trace import TraceWriter
from ._console import EXIT_OK, EXIT_RUN_FAILED, Console
from ._options import MAX_DEADLINE_S, parse_seconds
from ._tickwriters import TickWriter

__all__ = ["run_realtime"]

DEFAULT_RESUME_AFTER = 10


def _safe_outputs(machine: Machine, wired: bool, console: Console) -> Mapping[str, str]:
    if machine.safe_outputs is not None:
        return machine.safe_outputs
    if wired:
        raise ScriptError([Diagnostic(
            E620, f"machine {machine.name!r} declares no safe_outputs; refusing to drive "
            "hardware without them", Location(machine.source),
            hint="add e.g. safe_outputs: {Left_motor: Stop, Right_motor: Stop}")])
    initial = machine.start_outputs  # a Mealy machine's initial_outputs (S26)
    what = "initial_outputs" if machine.is_mealy else "initial state's outputs"
    console.err.write(f"fsm-engine: warning: {machine.name} declares no safe_outputs; using the "
                      f"{what} ({', '.join(initial.values())}) as safe\n")
    return initial


def _seconds_ms(text: str | None, option: str) -> float | None:
    return None if text is None else float(parse_seconds(text, option, MAX_DEADLINE_S))


class _Sink:
    """Prints each tick (with the outputs actually applied) and writes the trace.

    A failing stdout (``| head`` closed it: SIGPIPE; a full disk) or trace never escapes into
    the runner: it stops the run, which then drives the safe outputs and reports.
    """

    def __init__(self, writer: TickWriter, trace: TraceWriter | None) -> None:
        self.writer: TickWriter | None = writer
        self.trace = trace
        self.last: Snapshot | None = None
        self.runner: RealtimeRunner | None = None
        self.failure: str | None = None

    def _stop(self, reason: str, failure: str | None = None) -> None:
        if failure is not None and self.failure is None:
            self.failure = failure
        if self.runner is not None:
            self.runner.stop(reason)

    def _print(self, snapshot: Snapshot) -> None:
        if self.writer is None:
            return
        try:
            self.writer.write(snapshot)
        except BrokenPipeError:
            self.writer = None  # the reader went away; nothing more to print
            self._stop("SIGPIPE")
        except OSError as exc:
            self.writer = None
            self._stop("output-error", f"cannot write the ticks to stdout: "
                       f"{exc.strerror or exc}")

    def __call__(self, record: TickRecord) -> None:
        shown = dataclasses.replace(record.snapshot, outputs=record.applied)
        self.last = shown
        self._print(shown)
        if self.trace is not None:
            try:
                self.trace.tick(record.snapshot, [f.record() for f in record.faults],
                                wall_tick=record.tick, late_ms=round(record.late_ms, 3),
                                applied=dict(record.applied), stepped=record.stepped,
                                holding=record.holding)
            except OSError as exc:
                self.trace.close_quietly()
                self.trace = None
                self._stop("trace-error", f"cannot write the trace: {exc.strerror or exc}")

    def finish(self, report: RunReport) -> None:
        if self.last is not None:
            self._print(dataclasses.replace(self.last, outputs=report.final_outputs))
        if self.writer is not None:
            try:
                self.writer.close()
            except OSError:
                self.writer = None
        if self.trace is not None:
            self.trace.close_quietly(reason=report.reason,
                                     final_outputs=dict(report.final_outputs),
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


def _check_options(args: argparse.Namespace) -> int:
    # Refused here, before any file is opened or tick 0 runs; run_realtime reads them again.
    _seconds_ms(args.input_deadline, "--input-deadline")
    _seconds_ms(args.overrun_limit, "--overrun-limit")
    resume_after = DEFAULT_RESUME_AFTER if args.resume_after is None else args.resume_after
    if resume_after < 1:
        raise ScriptError([Diagnostic(E503, "--resume-after must be at least 1",
                                      Location("--resume-after"))])
    if args.resume_after is not None and args.policy != "hold-safe":
        raise ScriptError([Diagnostic(E503, "--resume-after needs --policy hold-safe",
                                      Location("--resume-after"),
                                      hint="fsm-engine run --realtime --policy hold-safe "
                                      "--resume-after N ...")])
    return resume_after


def run_realtime(args: argparse.Namespace, console: Console, machine: Machine,
                 inputs: InputProvider | None, rng: RandomProvider, writer: TickWriter,
                 until: tuple[int | None, int | None], providers: dict[str, Any]) -> int:
    """Run ``machine`` in real time; report lateness and faults on stderr; return the status."""
    resume_after = _check_options(args)
    safe = _safe_outputs(machine, args.wiring is not None, console)
    with ExitStack() as stack:
        actuators: list[OutputProvider] = []
        if args.wiring is not None:
            inputs, gpio_outputs = stack.enter_context(_gpio(args, machine))
            actuators.append(gpio_outputs)
            providers = {**providers, "inputs": f"gpio:{args.wiring}"}
        trace = TraceWriter.open(args.trace, machine, providers) if args.trace else None
        sink = _Sink(writer, trace)
        runner = RealtimeRunner(
            machine, inputs=inputs, rng=rng, outputs=actuators, safe_outputs=safe,
            policy=args.policy or "stop", resume_after=resume_after,
            input_deadline_ms=_seconds_ms(args.input_deadline, "--input-deadline"),
            overrun_limit_ms=_seconds_ms(args.overrun_limit, "--overrun-limit"), on_tick=sink)
        sink.runner = runner
        with handle_signals(runner):
            report = runner.run(until[0], until_ms=until[1])
        sink.finish(report)
    for line in report.lines():
        console.err.write(line + "\n")
    if sink.failure is not None:
        console.error(sink.failure)
        return EXIT_RUN_FAILED
    if report.reason == "fault":
        return EXIT_RUN_FAILED
    if report.reason.startswith("SIG"):
        return 128 + int(signal.Signals[report.reason])
    return EXIT_OK
