"""``fsm-engine simulate``: drive the machine's robot around an arena and draw its path."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from ..codes import E609
from ..errors import Diagnostic, Location, ScriptError
from ..interpreter import Snapshot
from ..loader import load_machine
from ..providers import SeededRandom, random_from_spec
from ..providers.base import RandomProvider
from ..schema import shipped_file
from ..sim import (
    DEFAULT_ARENA,
    MAX_SIMULATED_SECONDS,
    format_summary,
    load_arena,
    load_robot,
    robot_for,
    shipped_arenas,
    simulate,
    summarize,
)
from ..sim.png import write_png
from ..sim.scene import build_scene
from ..sim.svg import render_svg
from ..trace import TraceWriter
from ._console import EXIT_OK, Console
from ._files import write_file
from .run import parse_seconds

DEFAULT_MACHINE = "machines/obstacle_avoider.yaml"
DEFAULT_OUTPUT = "simulation.svg"
DEFAULT_SECONDS = "120"
_PROGRESS_AFTER_S = 1.0  # wall seconds before a progress bar is worth showing


def register(subparsers: Any) -> None:
    """Add the ``simulate`` subcommand."""
    parser = subparsers.add_parser(
        "simulate", help="drive the machine's robot in a 2D arena and draw its path",
        description="Run the machine on a simulated two-wheeled robot in an arena, write a "
        "picture of its path coloured by state, and print a summary. Without FILE, runs the "
        "shipped obstacle-avoider.")
    parser.add_argument("file", nargs="?", metavar="FILE",
                        help="machine YAML file (default: the shipped obstacle_avoider)")
    parser.add_argument("--arena", default=DEFAULT_ARENA, metavar="NAME|PATH",
                        help=f"a shipped arena ({', '.join(shipped_arenas())}) or an arena "
                        f"file (default: {DEFAULT_ARENA})")
    parser.add_argument("--robot", metavar="FILE",
                        help="robot file binding the machine's outputs to wheels and inputs to "
                        "sensors (default: the one shipped for the machine's name)")
    parser.add_argument("--seconds", default=DEFAULT_SECONDS, metavar="S",
                        help=f"simulated time (default: {DEFAULT_SECONDS})")
    parser.add_argument("--seed", type=int, default=1, metavar="N",
                        help="seed of the machine's random sources (default: 1)")
    parser.add_argument("--rng", metavar="SPEC",
                        help="random values instead of --seed: disabled, fixed:V, "
                        "sequence:a,b,... or seed:N")
    parser.add_argument("-o", "--output", default=DEFAULT_OUTPUT, metavar="OUT",
                        help=f"picture to write, .svg or .png (default: {DEFAULT_OUTPUT})")
    parser.add_argument("--trace", metavar="FILE", help="also write a JSON Lines trace")
    parser.set_defaults(handler=handle)


class _Progress:
    """A one-line bar on a terminal's stderr, shown only once a run takes a while."""

    def __init__(self, console: Console) -> None:
        self.err = console.err
        self.enabled = console.err.isatty()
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
    suffix = Path(output).suffix.lower()
    if suffix in (".svg", ".png"):
        return suffix[1:]
    raise ScriptError([Diagnostic(E609, f"cannot tell the picture format of {output!r}",
                                  Location("--output"), hint="end the name in .svg or .png")])


def _rng(args: argparse.Namespace) -> tuple[RandomProvider, str]:
    if args.rng is not None:
        return random_from_spec(args.rng), f"rng {args.rng}"
    return SeededRandom(args.seed), f"seed {args.seed}"


def handle(args: argparse.Namespace, console: Console) -> int:
    """Simulate, write the picture (and trace), print the summary."""
    kind = _output_kind(args.output)
    seconds_ms = parse_seconds(args.seconds, "--seconds", MAX_SIMULATED_SECONDS)
    machine = load_machine(args.file or str(shipped_file(DEFAULT_MACHINE)))
    arena = load_arena(args.arena)
    robot = load_robot(args.robot) if args.robot else robot_for(machine)
    rng, label = _rng(args)
    trace = (TraceWriter.open(args.trace, machine, {"inputs": f"simulation in {arena.name}",
                                                    "random": label, "clock": "virtual"})
             if args.trace else None)
    progress = _Progress(console)

    def on_tick(snapshot: Snapshot | None, tick: int, last: int) -> None:
        if trace is not None and snapshot is not None:
            trace.tick(snapshot)
        progress.update(tick, last)

    try:
        run = simulate(machine, arena, robot, seconds=seconds_ms / 1000, rng=rng,
                       seed_label=label, on_tick=on_tick, snapshots=trace is not None)
    finally:
        progress.close()
        if trace is not None:
            trace.close()
    summary = summarize(run)
    scene = build_scene(run, summary)
    if kind == "png":
        write_png(scene, args.output)
    else:
        write_file(Path(args.output), render_svg(scene).encode("utf-8"))
    console.out.write(format_summary(run, summary))
    console.out.write(f"  picture              {args.output}\n")
    return EXIT_OK
