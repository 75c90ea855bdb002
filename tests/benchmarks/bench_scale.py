"""Load, tick and check at scale: 100 / 1,000 / 10,000 states and a 10,000-state ring.

Run: ``python tests/benchmarks/bench_scale.py [--sizes 100,1000,10000] [--ring 10000]
[--ticks 20000]``

The machine texts are generated here and written to a temporary directory. A *grid* machine
has N states, 4 transitions each (4N in all), 3 bool inputs and guards with ``after`` on and off
the tick (disjoint, as a careful author writes them); its first transition per state makes a
ring, so every state is reachable. The *ring* has N states and ``S_i -> S_i+1 on go``: every
state waits (I416, a stall witness each), the case that cost 234-313 s when each witness was
its own path.

Per machine it prints wall and CPU seconds (CPU: ``time.thread_time_ns``, this thread only) of:

- ``load``: ``load_machine`` of the file;
- ``tick``: one ``Interpreter.step()`` with ``ScriptedInputs`` (mean over ``--ticks`` ticks of
  random rows), in microseconds;
- ``analyse``: ``fsm_engine.analysis.analyse`` (both RNG modes, every check; no witness built);
- ``cli``: ``fsm-engine check FILE`` in this process (``main``): load, analysis and the text
  report (the first 10 findings per code, with their witnesses);
- ``json``: the JSON report, every finding with its witness;
- ``check``: ``python -m fsm_engine check FILE`` end to end in a child process (start-up, load,
  analysis, text): wall and CPU seconds (user + system, from ``wait4``) and peak resident
  memory (MB).

Before the machines it prints the load average and two references measured in the same run,
so that numbers from a slower or shared machine can be compared with others: ``python -c pass``
in a child process (wall and CPU seconds), and the CPU time of one tick of the minimal
hand-written switch of ``bench_tick.py`` (the robot, 200,000 ticks, best of 3). Issue #10 set
its targets on a machine where that tick took 130 ns; the ``check@130`` column is the child's
``check`` CPU time scaled by 130 ns / the tick measured here (the work is the same Python, so
its time scales with the machine's speed at running Python). The 10,000-state grid (2.6 MB)
fits the 8 MiB machine file limit.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine import Interpreter, Machine, load_machine  # noqa: E402
from fsm_engine.analysis import analyse  # noqa: E402
from fsm_engine.cli import main  # noqa: E402
from fsm_engine.providers import ScriptedInputs  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_tick import MACHINE, run_minimal  # noqa: E402

DISJOINT = ["a and not b", "b and not a and after 300ms", "c and not a and not b",
            "a and b and after 250ms"]
T = TypeVar("T")
REFERENCE_NS = 130.0
"""The minimal switch's tick, CPU ns, on the machine issue #10's targets were set on."""


def grid_text(states: int, seed: int = 1) -> str:
    """A machine of ``states`` states, 4 transitions each, inputs a, b, c."""
    chooser = random.Random(seed)  # noqa: S311 - reproducible benchmark input
    lines = ["format: 1", f"name: grid_{states}", "tick: 100ms", "initial: S0", "inputs:"]
    lines += [f"  {name}: {{type: bool, default: 0}}" for name in "abc"]
    lines += ["outputs:", "  Motor: {values: [Stop, Go]}", "states:"]
    lines += [f"  S{i}: {{outputs: {{Motor: {'Go' if i % 2 else 'Stop'}}}}}"
              for i in range(states)]
    lines.append("transitions:")
    for i in range(states):
        targets = [(i + 1) % states] + [chooser.randrange(states) for _ in range(3)]
        for target, guard in zip(targets, chooser.sample(DISJOINT, 4), strict=True):
            lines.append(f"  - {{from: S{i}, to: S{target}, guard: {guard}}}")
    return "\n".join(lines) + "\n"


def ring_text(states: int) -> str:
    """A ring of ``states`` states on one input: S_i -> S_i+1 when go."""
    lines = ["format: 1", f"name: ring_{states}", "tick: 100ms", "initial: S0", "inputs:",
             "  go: {type: bool, default: 0}", "outputs:", "  Motor: {values: [Stop, Go]}",
             "states:"]
    lines += [f"  S{i}: {{outputs: {{Motor: Stop}}}}" for i in range(states)]
    lines.append("transitions:")
    lines += [f"  - {{from: S{i}, to: S{(i + 1) % states}, guard: go}}" for i in range(states)]
    return "\n".join(lines) + "\n"


def timed(function: Callable[[], T]) -> tuple[T, float, float]:
    """``function()``, its wall seconds and its CPU seconds (this thread)."""
    wall, cpu = time.perf_counter(), time.thread_time_ns()
    result = function()
    return result, time.perf_counter() - wall, (time.thread_time_ns() - cpu) / 1e9


def tick_us(machine: Machine, ticks: int) -> tuple[float, float]:
    """Mean wall and CPU microseconds of one tick over ``ticks`` ticks of random rows."""
    chooser = random.Random(2)  # noqa: S311 - reproducible benchmark input
    rows = [(k * machine.tick_ms, {i.name: chooser.choice(i.raw_values) for i in machine.inputs})
            for k in range(1, ticks + 1)]
    interpreter = Interpreter(machine, inputs=ScriptedInputs(rows))
    _, wall, cpu = timed(lambda: [interpreter.step() for _ in range(ticks)])
    return wall / ticks * 1e6, cpu / ticks * 1e6


def child(arguments: list[str]) -> tuple[float, float, float, int]:
    """Run ``python ARGUMENTS`` in a child process: wall seconds, CPU seconds (user + system),
    peak RSS in MB, exit status."""
    start = time.perf_counter()
    process = subprocess.Popen([sys.executable, *arguments],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    return (time.perf_counter() - start, usage.ru_utime + usage.ru_stime,
            usage.ru_maxrss / 1024, process.returncode)


def child_check(path: Path) -> tuple[float, float, float, int]:
    """``fsm-engine check path`` in a child process (see :func:`child`)."""
    return child(["-m", "fsm_engine", "check", str(path)])


def switch_ns() -> float:
    """CPU ns of one tick of ``bench_tick.py``'s minimal switch: best of 3 runs of 200,000."""
    robot = load_machine(MACHINE)
    return min(run_minimal(robot, 200_000)[0] for _ in range(3))


def measure(kind: str, text: str, ticks: int, directory: Path, scale: float) -> None:
    """Print one line for the machine ``text``."""
    path = directory / f"{kind}.yaml"
    path.write_text(text, encoding="utf-8")
    machine, load_wall, load_cpu = timed(lambda: load_machine(path))
    tick_wall, tick_cpu = tick_us(machine, ticks)
    report, analyse_wall, analyse_cpu = timed(lambda: analyse(machine))
    _, text_wall, text_cpu = timed(lambda: main(["check", str(path)], io.StringIO(),
                                                io.StringIO()))
    _, json_wall, json_cpu = timed(lambda: json.dumps(report.to_json()))
    check_wall, check_cpu, check_mb, status = child_check(path)
    print(f"{kind:>11} {len(machine.states):>6} {len(machine.transitions):>6} "
          f"{len(report.configurations):>7} {len(report.findings):>6} "
          f"{load_wall:>6.2f}/{load_cpu:<5.2f} {tick_wall:>6.2f}/{tick_cpu:<5.2f} "
          f"{analyse_wall:>6.2f}/{analyse_cpu:<5.2f} {text_wall:>5.2f}/{text_cpu:<5.2f} "
          f"{json_wall:>5.2f}/{json_cpu:<5.2f} "
          f"{check_wall:>5.2f}/{check_cpu:<5.2f} {check_cpu * scale:>8.2f} "
          f"{check_mb:>6.0f} {status:>3}")


def main_() -> None:
    """Print one line per machine."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="100,1000,10000")
    parser.add_argument("--ring", type=int, default=10000, help="ring states (0: no ring)")
    parser.add_argument("--ticks", type=int, default=20000)
    args = parser.parse_args()
    print(f"load average {' '.join(f'{n:.1f}' for n in os.getloadavg())}; "
          f"Python {sys.version.split()[0]}")
    wall, cpu, _, _ = min(child(["-c", "pass"]) for _ in range(5))
    print(f"reference: python -c pass, best of 5: {wall:.3f} s wall, {cpu:.3f} s CPU")
    tick = switch_ns()
    scale = REFERENCE_NS / tick
    print(f"reference: minimal switch tick {tick:.0f} ns CPU; check@130 = check CPU x "
          f"{REFERENCE_NS:.0f} / {tick:.0f} = x {scale:.2f}")
    print("times: wall/CPU seconds (tick: wall/CPU microseconds); check: child process wall/CPU "
          "s, peak RSS MB, exit status")
    print(f"{'machine':>11} {'states':>6} {'trans':>6} {'configs':>7} {'finds':>6} "
          f"{'load':>12} {'tick us':>12} {'analyse':>12} {'cli':>11} {'json':>11} "
          f"{'check':>11} {'check@130':>9} {'MB':>6} {'rc':>3}")
    with tempfile.TemporaryDirectory() as directory:
        for size in (int(s) for s in args.sizes.split(",")):
            measure(f"grid_{size}", grid_text(size), args.ticks, Path(directory), scale)
        if args.ring:
            measure(f"ring_{args.ring}", ring_text(args.ring), args.ticks, Path(directory), scale)
    print(f"load average {' '.join(f'{n:.1f}' for n in os.getloadavg())}")


if __name__ == "__main__":
    main_()
