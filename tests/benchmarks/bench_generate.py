"""ns/tick of generated code against the simplest hand-written switch (issue #13).

Run: ``python tests/benchmarks/bench_generate.py [--ticks 200000] [--c-ticks 20000000]
[--repeat 5] [--cc gcc]``

- **Python**: the module ``fsm-engine generate --lang python`` writes, against the minimal
  hand-written switch: one ``step(m, inputs, draw)`` function, an if/elif on the state index,
  the same fields updated (state, time in state, fired, outputs), the same draw callback, the
  inputs read from the same list of per-tick lists. On the spec's robot and on a 10,002-state
  machine (1,667 robots in a ring, ``tests.generate_tools.robot_ring``), whose tick is also
  given as a ratio to the robot's. No hand-written Python switch of 10,000 states exists to
  compare with: CPython nests an ``elif`` chain and cannot compile one that long.
- **C**: the generated ``NAME.c`` against a hand-written ``switch`` doing the same work (state,
  time in state, fired, outputs; the turn drawn from the same PRNG function, called directly);
  each step in its own translation unit, both called per tick by one driver over the same
  input array, all compiled ``-O2`` in a temporary directory. The hand-written 10,002-state
  machine is the robot's switch written once with the copy as a number (:func:`hand_c`).

CPU time (``time.thread_time_ns``; in C ``clock_gettime(CLOCK_THREAD_CPUTIME_ID)``) beside
wall time; every ratio is taken within this one run, median of the repeats. Each pair must end
in the same state after the same number of transitions, or nothing is printed.
"""

from __future__ import annotations

import argparse
import importlib.util
import itertools
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_tick import scenario_list  # noqa: E402

from fsm_engine import Machine, load_machine  # noqa: E402
from fsm_engine.generate import generate_c, generate_python  # noqa: E402
from tests.generate_tools import robot_ring  # noqa: E402

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"
SEED = 7
COPIES = 1667  # 10,002 states

# -- Python -------------------------------------------------------------------------------------

STOP, FORWARD, REVERSE = "Stop", "Forward", "Reverse"
OUTPUTS = ((STOP, STOP), (FORWARD, FORWARD), (REVERSE, REVERSE), (STOP, STOP),
           (REVERSE, FORWARD), (FORWARD, REVERSE))


class HandMachine:
    """The hand-written robot's fields: the same the generated ``Machine`` has."""

    __slots__ = ("fired", "outputs", "state", "time_in_state_ms")

    def __init__(self) -> None:
        self.state = 0
        self.time_in_state_ms = 0
        self.fired: int | None = None
        self.outputs = OUTPUTS[0]


def hand_step(m: HandMachine, inputs: Sequence[bool], draw: Callable[[int], int]) -> None:
    """The spec's robot as someone writes it by hand: one if/elif on the state.

    States in the file's order: Start, Move_forward, Move_back, Obstacle, Turn_left,
    Turn_right; transitions numbered as in the file.
    """
    s = m.state
    t = m.time_in_state_ms + 100
    if s == 0:
        if t >= 3000:
            m.state, m.time_in_state_ms, m.fired, m.outputs = 1, 0, 0, OUTPUTS[1]
            return
    elif s == 1:
        if inputs[0]:
            m.state, m.time_in_state_ms, m.fired, m.outputs = 3, 0, 1, OUTPUTS[3]
            return
    elif s == 2:
        if t >= 500:
            if draw(0) == 1:
                m.state, m.time_in_state_ms, m.fired, m.outputs = 4, 0, 3, OUTPUTS[4]
            else:
                m.state, m.time_in_state_ms, m.fired, m.outputs = 5, 0, 4, OUTPUTS[5]
            return
    elif s == 3:
        if t >= 500:
            m.state, m.time_in_state_ms, m.fired, m.outputs = 2, 0, 2, OUTPUTS[2]
            return
    elif s == 4:
        if t >= 500 and not inputs[0]:
            m.state, m.time_in_state_ms, m.fired, m.outputs = 1, 0, 5, OUTPUTS[1]
            return
    elif s == 5:  # noqa: SIM102 - mirrors the table's rows
        if t >= 500 and not inputs[0]:
            m.state, m.time_in_state_ms, m.fired, m.outputs = 1, 0, 6, OUTPUTS[1]
            return
    m.time_in_state_ms = t
    m.fired = None


def draws(count: int) -> list[int]:
    """The turn directions every implementation draws, in order."""
    rng = random.Random(SEED)  # noqa: S311 - a reproducible benchmark, not security
    return [rng.randrange(2) for _ in range(count)]


def python_module(machine: Machine, name: str, directory: Path) -> ModuleType:
    """The generated module for ``machine``, imported from ``directory``."""
    (generated,) = generate_python(machine, name=name)
    path = directory / generated.name
    path.write_text(generated.text, "utf-8")
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def time_python(step: Callable[..., None], m: Any, inputs: list[list[bool]],
                turns: list[int]) -> tuple[float, float, int, int]:
    """CPU and wall ns per tick of ``step`` over ``inputs``; the final state and the
    transitions taken (counted on a second, untimed pass over a fresh machine)."""
    draw = itertools.cycle(turns).__next__

    def turn(source: int) -> int:
        return draw()

    cpu, wall = time.thread_time_ns(), time.perf_counter_ns()
    for tick_inputs in inputs:
        step(m, tick_inputs, turn)
    cpu, wall = time.thread_time_ns() - cpu, time.perf_counter_ns() - wall
    return cpu / len(inputs), wall / len(inputs), m.state, -1


def count_transitions(step: Callable[..., None], m: Any, inputs: list[list[bool]],
                      turns: list[int]) -> tuple[int, int]:
    """The final state and the number of ticks that fired, on an untimed run."""
    draw = itertools.cycle(turns).__next__
    fired = 0
    for tick_inputs in inputs:
        step(m, tick_inputs, lambda source: draw())
        fired += m.fired is not None
    return m.state, fired


def bench_python(ticks: int, repeat: int) -> list[tuple[str, list[float], list[float]]]:
    """Rows (name, CPU ns samples, wall ns samples) for the Python implementations."""
    robot = load_machine(MACHINE)
    raws = scenario_list(ticks, robot.tick_ms)
    inputs = [[raw == 0] for raw in raws[1:]]  # logical: raw 0 is "obstacle seen"
    turns = draws(997)
    with tempfile.TemporaryDirectory() as directory:
        generated = python_module(robot, "bench_robot", Path(directory))
        ring = python_module(robot_ring(COPIES), "bench_ring", Path(directory))
    runs: dict[str, tuple[Callable[..., None], Callable[[], Any]]] = {
        "hand-written switch": (hand_step, HandMachine),
        "generated": (generated.step, generated.init),
        f"generated, {len(ring.STATES)} states": (ring.step, ring.init),
    }
    outcome = {name: count_transitions(step, make(), inputs, turns)
               for name, (step, make) in runs.items()}
    reference = outcome["hand-written switch"]
    for name, (state, fired) in outcome.items():
        if (state % 6, fired) != reference:  # the ring's copy of the state: index mod 6
            raise SystemExit(f"{name} ends in {state} after {fired} transitions, the "
                             f"hand-written switch in {reference}")
    samples: dict[str, tuple[list[float], list[float]]] = {name: ([], []) for name in runs}
    for _ in range(repeat):
        for name, (step, make) in runs.items():
            cpu, wall, _, _ = time_python(step, make(), inputs, turns)
            samples[name][0].append(cpu)
            samples[name][1].append(wall)
    print(f"Python {sys.version.split()[0]}: {ticks} ticks, median of {repeat}; all end in "
          f"state {reference[0]} after {reference[1]} transitions")
    return [(name, cpu, wall) for name, (cpu, wall) in samples.items()]


# -- C ------------------------------------------------------------------------------------------

HAND_C_HEAD = """#include <stdbool.h>
#include <stdint.h>

enum { STOP, FORWARD, REVERSE };
typedef struct {
    int32_t state;
    uint32_t time_in_state_ms;
    int32_t fired;
    int left, right;
} hand_machine;
int32_t bench_draw(void *ctx, int32_t source);
static const int left_of[6] = {STOP, FORWARD, REVERSE, STOP, REVERSE, FORWARD};
static const int right_of[6] = {STOP, FORWARD, REVERSE, STOP, FORWARD, REVERSE};

static void enter(hand_machine *m, int32_t next, int32_t fired)
{
    m->state = next;
    m->time_in_state_ms = 0;
    m->fired = fired;
    m->left = left_of[next % 6];
    m->right = right_of[next % 6];
}

void hand_init(hand_machine *m) { enter(m, 0, -1); }

void hand_step(hand_machine *m, bool obstacle)
{
    uint32_t t = m->time_in_state_ms + 100;
"""

# The robot's cases, once: state = 6 * copy + the robot's state, transition = 7 * copy + the
# robot's; a turn leads to the next copy's Move_forward (the robot itself: to its own).
HAND_C_CASES = """    int32_t copy = m->state / 6, next = (copy + 1) % {copies};
    switch (m->state % 6) {{
    case 0: if (t >= 3000) {{ enter(m, 6 * copy + 1, 7 * copy); return; }} break;
    case 1: if (obstacle) {{ enter(m, 6 * copy + 3, 7 * copy + 1); return; }} break;
    case 2:
        if (t >= 500) {{
            if (bench_draw(0, 0) == 1) enter(m, 6 * copy + 4, 7 * copy + 3);
            else enter(m, 6 * copy + 5, 7 * copy + 4);
            return;
        }}
        break;
    case 3: if (t >= 500) {{ enter(m, 6 * copy + 2, 7 * copy + 2); return; }} break;
    case 4: if (t >= 500 && !obstacle) {{ enter(m, 6 * next + 1, 7 * copy + 5); return; }} break;
    case 5: if (t >= 500 && !obstacle) {{ enter(m, 6 * next + 1, 7 * copy + 6); return; }} break;
"""

# --literal-ring: one robot's cases per copy, a single switch of 10,002 cases ({k}: the copy,
# {n}: the next one), the robot's code written out 1,667 times as a generator would.
HAND_C_LITERAL = """    case {s0}: if (t >= 3000) {{ enter(m, {s1}, {t0}); return; }} break;
    case {s1}: if (obstacle) {{ enter(m, {s3}, {t1}); return; }} break;
    case {s2}:
        if (t >= 500) {{
            if (bench_draw(0, 0) == 1) enter(m, {s4}, {t3}); else enter(m, {s5}, {t4});
            return;
        }}
        break;
    case {s3}: if (t >= 500) {{ enter(m, {s2}, {t2}); return; }} break;
    case {s4}: if (t >= 500 && !obstacle) {{ enter(m, {n1}, {t5}); return; }} break;
    case {s5}: if (t >= 500 && !obstacle) {{ enter(m, {n1}, {t6}); return; }} break;
"""

HAND_C_TAIL = """    }
    m->time_in_state_ms = t;
    m->fired = -1;
}
"""

DRIVER_C = """#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{name}.h"

typedef struct {{
    int32_t state;
    uint32_t time_in_state_ms;
    int32_t fired;
    int left, right;
}} hand_machine;
void hand_init(hand_machine *m);
void hand_step(hand_machine *m, bool obstacle);

static uint32_t prng;
/* The turn direction, for both: a plain LCG, restarted before each run. */
int32_t bench_draw(void *ctx, int32_t source)
{{
    (void)ctx;
    (void)source;
    prng = prng * 1103515245u + 12345u;
    return (int32_t)((prng >> 16) & 1u);
}}

static double now(clockid_t clock)
{{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}}

static void report(const char *what, double cpu, double wall, long ticks)
{{
    printf("%s %.3f %.3f\\n", what, (now(CLOCK_THREAD_CPUTIME_ID) - cpu) / ticks,
           (now(CLOCK_MONOTONIC) - wall) / ticks);
}}

int main(int argc, char **argv)
{{
    long ticks = atol(argv[1]), k;
    int repeat = atoi(argv[2]), r;
    bool *obstacle = malloc((size_t)ticks);
    /* Obstacles that come and go every 3 to 40 ticks (the same for both). */
    uint32_t x = 7;
    long next = 0;
    bool seen = false;
    for (k = 0; k < ticks; k++) {{
        if (k == next) {{
            x = x * 1664525u + 1013904223u;
            next += 3 + (long)((x >> 8) % 38u);
            seen = !seen;
        }}
        obstacle[k] = seen;
    }}
    for (r = 0; r < repeat; r++) {{
        {name}_machine m;
        {name}_inputs in;
        hand_machine h;
        long fired_gen = 0, fired_hand = 0;
        double cpu, wall;
        prng = 1;
        hand_init(&h);
        cpu = now(CLOCK_THREAD_CPUTIME_ID); wall = now(CLOCK_MONOTONIC);
        for (k = 0; k < ticks; k++) hand_step(&h, obstacle[k]);
        report("hand", cpu, wall, ticks);
        prng = 1;
        {name}_init(&m);
        cpu = now(CLOCK_THREAD_CPUTIME_ID); wall = now(CLOCK_MONOTONIC);
        for (k = 0; k < ticks; k++) {{
            in.Obstacle_detector = obstacle[k];
            {name}_step(&m, &in, bench_draw, NULL);
        }}
        report("generated", cpu, wall, ticks);
        if (r == 0) {{  /* untimed: both end alike after as many transitions */
            prng = 1;
            hand_init(&h);
            for (k = 0; k < ticks; k++) {{
                hand_step(&h, obstacle[k]);
                fired_hand += h.fired >= 0;
            }}
            prng = 1;
            {name}_init(&m);
            for (k = 0; k < ticks; k++) {{
                in.Obstacle_detector = obstacle[k];
                {name}_step(&m, &in, bench_draw, NULL);
                fired_gen += m.fired >= 0;
            }}
            printf("end %ld %ld %ld %ld\\n", (long)h.state, fired_hand, (long)m.state, fired_gen);
        }}
    }}
    free(obstacle);
    return 0;
}}
"""


def hand_c(copies: int, literal: bool = False) -> str:
    """The hand-written C switch for ``copies`` robots in a ring (1: the robot itself).

    The robot's switch written once, the copy a number: a single switch of 10,002 cases is
    what nobody writes by hand, and gcc -O2 takes minutes on one (the generator splits its
    switch into blocks of 256 states for that reason). ``literal``: that single switch all
    the same, one robot's cases per copy.
    """
    if not literal:
        return HAND_C_HEAD + HAND_C_CASES.format(copies=copies) + HAND_C_TAIL
    cases = []
    for k in range(copies):
        n = (k + 1) % copies
        cases.append(HAND_C_LITERAL.format(**{f"s{j}": 6 * k + j for j in range(6)},
                                           n1=6 * n + 1,
                                           **{f"t{j}": 7 * k + j for j in range(7)}))
    return (HAND_C_HEAD + "    switch (m->state) {\n" + "".join(cases) + HAND_C_TAIL)


def bench_c(machine: Machine, copies: int, ticks: int, repeat: int, cc: str,
            directory: Path, literal: bool = False) -> list[tuple[str, list[float], list[float]]]:
    """Build the driver for ``machine`` (``copies`` robots) and time both steps in it."""
    name = "robot" if copies == 1 else "ring"
    for generated in generate_c(machine, name=name):
        (directory / generated.name).write_text(generated.text, "utf-8")
    (directory / f"hand_{name}.c").write_text(hand_c(copies, literal), "utf-8")
    (directory / f"main_{name}.c").write_text(DRIVER_C.format(name=name), "utf-8")
    objects = []
    for unit in (f"{name}.c", f"hand_{name}.c", f"main_{name}.c"):
        obj = directory / (unit + ".o")
        subprocess.run([cc, "-std=c99", "-O2", "-I", str(directory), "-c",
                        str(directory / unit), "-o", str(obj)], check=True)
        objects.append(str(obj))
    binary = directory / f"bench_{name}"
    subprocess.run([cc, "-O2", "-o", str(binary), *objects], check=True)
    out = subprocess.run([str(binary), str(ticks), str(repeat)], capture_output=True, text=True,
                         check=True).stdout
    samples: dict[str, tuple[list[float], list[float]]] = {"hand": ([], []),
                                                          "generated": ([], [])}
    for line in out.splitlines():
        kind, *values = line.split()
        if kind == "end":
            hand_state, hand_fired, gen_state, gen_fired = map(int, values)
            if (hand_state, hand_fired) != (gen_state, gen_fired):
                raise SystemExit(f"C {name}: generated ends in {gen_state} after {gen_fired} "
                                 f"transitions, hand-written in {hand_state} after {hand_fired}")
            print(f"C {name} ({len(machine.states)} states, {cc} -O2): {ticks} ticks, median "
                  f"of {repeat}; both end in state {gen_state} after {gen_fired} transitions")
            continue
        samples[kind][0].append(float(values[0]))
        samples[kind][1].append(float(values[1]))
    label = "" if copies == 1 else f", {len(machine.states)} states"
    label += ", literal" if literal and copies > 1 else ""
    return [(f"hand-written switch{label}", *samples["hand"]),
            (f"generated{label}", *samples["generated"])]


def table(title: str, rows: list[tuple[str, list[float], list[float]]],
          bases: dict[str, str]) -> dict[str, float]:
    """Print the rows with their ratios to ``bases[row]`` (CPU and wall); CPU medians."""
    medians = {name: (statistics.median(cpu), statistics.median(wall)) for name, cpu, wall in rows}
    print(f"{title:<34} {'CPU ns':>8} {'wall ns':>8}  ratio (CPU, wall)")
    for name, (cpu, wall) in medians.items():
        base = bases.get(name)
        ratio = "" if base is None else (f"{cpu / medians[base][0]:.2f}x "
                                         f"{wall / medians[base][1]:.2f}x  vs {base}")
        print(f"  {name:<32} {cpu:>8.2f} {wall:>8.2f}  {ratio}")
    return {name: cpu for name, (cpu, _) in medians.items()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=200_000, help="Python ticks per run")
    parser.add_argument("--c-ticks", type=int, default=20_000_000, help="C ticks per run")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--cc", default="gcc")
    parser.add_argument("--literal-ring", action="store_true",
                        help="the hand-written 10,002 states as one literal switch (gcc -O2 "
                             "compiles it for many minutes)")
    args = parser.parse_args()
    if shutil.which(args.cc) is None:
        raise SystemExit(f"{args.cc} is not installed")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    rows = bench_python(args.ticks, args.repeat)
    ring_row = rows[2][0]
    table("Python", rows, {"generated": "hand-written switch", ring_row: "generated"})
    robot = load_machine(MACHINE)
    with tempfile.TemporaryDirectory() as directory:
        for copies, machine in ((1, robot), (COPIES, robot_ring(COPIES))):
            rows = bench_c(machine, copies, args.c_ticks, args.repeat, args.cc, Path(directory),
                           args.literal_ring)
            table("C", rows, {rows[1][0]: rows[0][0]})
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
