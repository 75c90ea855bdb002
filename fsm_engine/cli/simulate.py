"""``fsm-engine simulate``: drive the machine's robot around an arena and draw its path."""

from __future__ import annotations

import argparse
import os
import time
from typing import TYPE_CHECKING, Any

from ..codes import E609
from ._console import EXIT_OK, EXIT_RUN_FAILED, Console
from ._options import RNG_FORMS, SIMULATED_SECONDS_HELP, default_machine_file, parse_seconds

if TYPE_CHECKING:
    from ..interpreter import Snapshot
    from ..model import Machine
    from ..providers.base import RandomProvider
    from ..sim import Run, Summary

DEFAULT_ARENA = "clutter"  # sim.DEFAULT_ARENA; a test keeps the two equal
_ARENAS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "sim",
                       "arenas")
DEFAULT_OUTPUT = "simulation.svg"
DEFAULT_SECONDS = "120"
_PROGRESS_AFTER_S = 1.0  # wall seconds before a progress bar is worth showing


def register(subparsers: Any) -> None:
    """Add the ``simulate`` subcommand."""
    parser = subparsers.add_parser(
        "simulate", help="drive the machine's robot in a 2D arena and draw its path",
        description="Run the machine on a simulated two-wheeled robot in an arena, write a "
        "picture of its path coloured by state, and print a summary. Without FILE, runs the "
        "shipped obstacle-avoider. On a terminal, a run that takes more than a second shows "
        "a progress line on stderr.")
    parser.add_argument("file", nargs="?", metavar="FILE",
                        help="machine YAML file (default: the shipped obstacle_avoider)")
    parser.add_argument("--arena", default=DEFAULT_ARENA, metavar="NAME|PATH",
                        help=f"a shipped arena ({', '.join(shipped_arena_names())}) or an arena "
                        f"file (default: {DEFAULT_ARENA})")
    parser.add_argument("--robot", metavar="FILE",
                        help="robot file binding the machine's outputs to wheels and inputs to "
                        "sensors (default: the one shipped for the machine's name)")
    parser.add_argument("--seconds", default=DEFAULT_SECONDS, metavar="S",
                        help=f"simulated time, {SIMULATED_SECONDS_HELP} "
                        f"(default: {DEFAULT_SECONDS})")
    parser.add_argument("--seed", type=int, default=1, metavar="N",
                        help="seed of the machine's random sources (default: 1; the same as "
                        "--rng seed:N)")
    parser.add_argument("--rng", metavar="SPEC",
                        help=f"the RNG of the random sources instead of --seed: {RNG_FORMS}")
    parser.add_argument("-o", "--output", default=DEFAULT_OUTPUT, metavar="OUT",
                        help=f"picture to write, .svg or .png (default: {DEFAULT_OUTPUT})")
    parser.add_argument("--trace", metavar="FILE", help="also write a JSON Lines trace")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="the summary on stdout: text (default) or json")
    parser.set_defaults(handler=handle)


def shipped_arena_names() -> list[str]:
    """The shipped arenas, for ``--help`` without importing the simulation (a test keeps this
    equal to :func:`fsm_engine.sim.shipped_arenas`)."""
    return sorted(name.removesuffix(".yaml") for name in os.listdir(_ARENAS)
                  if name.endswith(".yaml"))


class _Progress:
    """A one-line bar on a terminal's stderr, shown only once a run takes a while."""

    def __init__(self, console: Console) -> None:
        self.err = console.err
        self.enabled = console.err.isatty() and not console.quiet
        self.started = time.monotonic()
        self.drawn = 0.0

    def update(self, tick: int, last: int) -> None:
        if not self.enabled or tick % 50:
            return
        now = time.monotonic()
        if now - self.started < _PROGRESS_AFTER_S or now - self.drawn < 0.1:
            return
        self.drawn = now
        done = tick / last if last else 1.0
        bar = "#" * int(30 * done)
        self.err.write(f"\rsimulating [{bar:<30}] {100 * done:3.0f} %")
        self.err.flush()

    def close(self) -> None:
        if self.drawn:
            self.err.write("\r" + " " * 50 + "\r")


def _output_kind(output: str) -> str:
    from ..errors import Diagnostic, Location, ScriptError

    suffix = os.path.splitext(output)[1].lower()
    if suffix in (".svg", ".png"):
        return suffix[1:]
    raise ScriptError([Diagnostic(E609, f"cannot tell the picture format of {output!r}",
                                  Location("--output"), hint="end the name in .svg or .png")])


def _rng(args: argparse.Namespace, machine: Machine) -> tuple[RandomProvider, str, str]:
    """The RNG, its title label (``seed 1``) and its spec for the trace header (``seed:1``)."""
    from ..providers import SeededRandom
    from ._options import rng_for

    if args.rng is not None:
        return rng_for(args.rng, machine), f"rng {args.rng}", args.rng
    return SeededRandom(args.seed), f"seed {args.seed}", f"seed:{args.seed}"


def _inputs(args: argparse.Namespace, machine: Machine) -> list[str | None]:
    arena = args.arena if os.path.isfile(args.arena) else None
    return [machine.source, arena, args.robot]


def handle(args: argparse.Namespace, console: Console) -> int:
    """Simulate, write the picture (and trace), print the summary."""
    from ..loader import load_machine
    from ..output import refuse_input, write_output_file
    from ..sim import format_summary, load_arena, load_robot, robot_for, simulate, summarize
    from ..sim.scene import build_scene
    from ..sim.svg import render_svg
    from ..trace import TraceWriter

    kind = _output_kind(args.output)
    from ..sim import MAX_SIMULATED_SECONDS

    seconds_ms = parse_seconds(args.seconds, "--seconds", MAX_SIMULATED_SECONDS)
    machine = load_machine(default_machine_file(args.file))
    arena = load_arena(args.arena)
    robot = load_robot(args.robot) if args.robot else robot_for(machine)
    rng, label, spec = _rng(args, machine)
    inputs = _inputs(args, machine)
    refuse_input(args.output, inputs, "picture")
    if args.trace is not None:
        refuse_input(args.trace, inputs, "trace")
    trace = (TraceWriter.open(args.trace, machine, {"inputs": f"simulation in {arena.name}",
                                                    "rng": spec, "clock": "virtual"})
             if args.trace else None)
    progress = _Progress(console)

    failure: list[str] = []

    def on_tick(snapshot: Snapshot | None, tick: int, last: int) -> None:
        nonlocal trace
        if trace is not None and snapshot is not None:
            try:
                trace.tick(snapshot)
            except OSError as exc:  # a full disk: the picture and summary still follow
                trace.close_quietly()
                trace = None
                failure.append(f"cannot write the trace {args.trace}: {exc.strerror or exc}")
        progress.update(tick, last)

    try:
        run = simulate(machine, arena, robot, seconds=seconds_ms / 1000, rng=rng,
                       seed_label=label, on_tick=on_tick, snapshots=trace is not None)
    finally:
        progress.close()
        if trace is not None:
            trace.close_quietly()
    summary = summarize(run)
    scene = build_scene(run, summary)
    if kind == "png":
        from ..sim.png import render_png

        write_output_file(args.output, render_png(scene))
    else:
        write_output_file(args.output, render_svg(scene).encode("utf-8"))
    if args.format == "json":
        import json

        console.out.write(json.dumps(_summary_json(run, summary, args.output), indent=2,
                                     ensure_ascii=False) + "\n")
    elif not console.quiet:
        console.out.write(format_summary(run, summary))
        console.out.write(f"  picture              {args.output}\n")
    if failure:
        console.error(failure[0])
        return EXIT_RUN_FAILED
    return EXIT_OK


def _summary_json(run: Run, summary: Summary, picture: str) -> dict[str, Any]:
    return {"machine": run.machine.name, "arena": run.arena.name, "seconds": summary.seconds,
            "rng": run.seed_label, "distance_m": summary.distance,
            "time_in_state_s": dict(summary.time_in_state),
            "collisions": summary.collisions, "contact_s": summary.contact_seconds,
            "stuck_s": summary.stuck_seconds, "encounters": summary.encounters,
            "picture": picture}
